#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <stdexcept>
#include <string>

#include "tpg/eval/backend.hpp"

namespace tpg {
namespace {

class TbbBackend final : public EvaluationBackend {
 public:
  explicit TbbBackend(int threads)
      : arena_(threads > 0 ? threads : tbb::task_arena::automatic),
        threads_(threads > 0 ? threads : tbb::this_task_arena::max_concurrency()) {}

  void evaluate(std::span<const Policy> policies, std::span<const EvalJob> jobs, std::span<EvalResult> out,
                const MemoryBank& memory) override {
    if (memory.layout) return evaluate_with_memory(policies, jobs, out, memory);
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, jobs.size(), 1),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          std::unique_ptr<EpisodeRunner>& runner = runners_.local();
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                            const EvalJob& job = jobs[i];
                            if (!runner || !(runner->spec() == job.env)) runner = make_runner(job.env);
                            out[i] = runner->run(policies[job.agent.index], job);
                          }
                        });
    });
  }
  int threads() const override { return threads_; }

 private:
  // Groups: each chain's jobs in job order, and every chain -1 job alone with a cold memory. A group
  // runs on one thread from start to end, so a chain's memory passes from job to job in a fixed order
  // whatever the thread count.
  void evaluate_with_memory(std::span<const Policy> policies, std::span<const EvalJob> jobs, std::span<EvalResult> out,
                            const MemoryBank& memory) {
    std::vector<std::vector<std::size_t>> groups;
    std::vector<std::int64_t> group_of_chain(memory.chains ? memory.chains->size() : 0, -1);
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const std::int32_t c = jobs[i].memory_chain;
      if (c < 0) {
        groups.push_back({i});
        continue;
      }
      if (!memory.chains || static_cast<std::size_t>(c) >= memory.chains->size())
        throw std::invalid_argument("evaluation job " + std::to_string(jobs[i].job_id) + " names memory chain " +
                                    std::to_string(c) + ", which the batch does not have");
      if (group_of_chain[c] < 0) {
        group_of_chain[c] = static_cast<std::int64_t>(groups.size());
        groups.emplace_back();
      }
      groups[static_cast<std::size_t>(group_of_chain[c])].push_back(i);
    }
    const std::size_t cells = memory.layout->cells();
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, groups.size(), 1),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          std::unique_ptr<EpisodeRunner>& runner = runners_.local();
                          std::vector<double>& cold = cold_.local();
                          for (std::size_t g = r.begin(); g != r.end(); ++g) {
                            for (std::size_t i : groups[g]) {
                              const EvalJob& job = jobs[i];
                              if (!runner || !(runner->spec() == job.env)) runner = make_runner(job.env);
                              MemoryView view;
                              view.layout = memory.layout;
                              if (job.memory_chain >= 0) {
                                std::vector<double>& chain = (*memory.chains)[static_cast<std::size_t>(job.memory_chain)];
                                chain.resize(cells, 0.0);
                                view.cells = chain.data();
                              } else {
                                cold.assign(cells, 0.0);
                                view.cells = cold.data();
                              }
                              view.rng = memory_stream(job.memory_key);
                              out[i] = runner->run(policies[job.agent.index], job, &view);
                            }
                          }
                        });
    });
  }

  tbb::enumerable_thread_specific<std::vector<double>> cold_;
  tbb::task_arena arena_;
  int threads_;
  tbb::enumerable_thread_specific<std::unique_ptr<EpisodeRunner>> runners_;
};

}  // namespace

std::unique_ptr<EvaluationBackend> make_tbb_backend(int threads) { return std::make_unique<TbbBackend>(threads); }

}  // namespace tpg
