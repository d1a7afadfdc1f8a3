#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "tpg/eval/backend.hpp"

namespace tpg {
namespace {

class TbbBackend final : public EvaluationBackend {
 public:
  explicit TbbBackend(int threads)
      : arena_(threads > 0 ? threads : tbb::task_arena::automatic),
        threads_(threads > 0 ? threads : tbb::this_task_arena::max_concurrency()) {}

  void evaluate(std::span<const Policy> policies, std::span<const EvalJob> jobs, std::span<EvalResult> out) override {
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
  tbb::task_arena arena_;
  int threads_;
  tbb::enumerable_thread_specific<std::unique_ptr<EpisodeRunner>> runners_;
};

}  // namespace

std::unique_ptr<EvaluationBackend> make_tbb_backend(int threads) { return std::make_unique<TbbBackend>(threads); }

}  // namespace tpg
