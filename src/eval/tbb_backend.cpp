#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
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
                          std::vector<double>& cold = cold_.local();
                          for (std::size_t i = r.begin(); i != r.end(); ++i)
                            out[i] = run_job(policies[jobs[i].agent.index], jobs[i], MemoryBank{}, runner, cold);
                        });
    });
  }
  int threads() const override { return threads_; }

 private:
  void evaluate_with_memory(std::span<const Policy> policies, std::span<const EvalJob> jobs, std::span<EvalResult> out,
                            const MemoryBank& memory) {
    const std::vector<std::vector<std::size_t>> groups = memory_groups(jobs, memory);
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, groups.size(), 1),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          std::unique_ptr<EpisodeRunner>& runner = runners_.local();
                          std::vector<double>& cold = cold_.local();
                          for (std::size_t g = r.begin(); g != r.end(); ++g) {
                            for (std::size_t i : groups[g])
                              out[i] = run_job(policies[jobs[i].agent.index], jobs[i], memory, runner, cold);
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

std::vector<std::vector<std::size_t>> memory_groups(std::span<const EvalJob> jobs, const MemoryBank& memory) {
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
    if (group_of_chain[static_cast<std::size_t>(c)] < 0) {
      group_of_chain[static_cast<std::size_t>(c)] = static_cast<std::int64_t>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<std::size_t>(group_of_chain[static_cast<std::size_t>(c)])].push_back(i);
  }
  return groups;
}

EvalResult run_job(const Policy& policy, const EvalJob& job, const MemoryBank& memory,
                   std::unique_ptr<EpisodeRunner>& runner, std::vector<double>& cold) {
  if (!runner || !(runner->spec() == job.env)) runner = make_runner(job.env);
  MemoryView view;
  MemoryView* m = nullptr;
  if (memory.layout) {
    const std::size_t cells = memory.layout->cells();
    view.layout = memory.layout;
    if (job.memory_chain >= 0) {
      std::vector<double>& chain = (*memory.chains)[static_cast<std::size_t>(job.memory_chain)];
      chain.resize(cells, 0.0);
      view.cells = chain.data();
    } else {
      if (memory.start)
        cold = *memory.start;
      else
        cold.assign(cells, 0.0);
      cold.resize(cells, 0.0);
      view.cells = cold.data();
    }
    view.rng = memory_stream(job.memory_key);
    m = &view;
  }
  if (!job.record_trace) return runner->run(policy, job, m);
  RecordingTracer tr;
  EvalResult r = runner->run_traced(policy, job, tr, m);
  r.visited = tr.visits;
  std::sort(r.visited.begin(), r.visited.end());
  r.visited.erase(std::unique(r.visited.begin(), r.visited.end()), r.visited.end());
  for (const RecordingTracer::Win& w : tr.wins) r.won.emplace_back(w.team, w.learner);
  std::sort(r.won.begin(), r.won.end());
  r.won.erase(std::unique(r.won.begin(), r.won.end()), r.won.end());
  return r;
}

std::unique_ptr<EvaluationBackend> make_tbb_backend(int threads) { return std::make_unique<TbbBackend>(threads); }

}  // namespace tpg
