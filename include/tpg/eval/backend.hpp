#pragma once
// Evaluation backends: run a batch of jobs against a table of policies. Results depend only on the
// jobs, never on how they are scheduled, so any backend gives byte-identical results.

#include <memory>
#include <span>

#include "tpg/eval/episode.hpp"

namespace tpg {

class EvaluationBackend {
 public:
  virtual ~EvaluationBackend() = default;
  /// out[i] = the result of jobs[i]; jobs[i].agent.index selects policies[...].
  virtual void evaluate(std::span<const Policy> policies, std::span<const EvalJob> jobs, std::span<EvalResult> out) = 0;
  virtual int threads() const = 0;
};

/// oneTBB work-stealing pool limited to `threads` workers (0 = all cores).
std::unique_ptr<EvaluationBackend> make_tbb_backend(int threads);

}  // namespace tpg
