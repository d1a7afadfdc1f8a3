#pragma once
// Evaluation backends: run a batch of jobs against a table of policies. Results depend only on the
// jobs, never on how they are scheduled, so any backend gives byte-identical results.

#include <memory>
#include <span>
#include <vector>

#include "tpg/eval/episode.hpp"

namespace tpg {

/// The indexed memory of a batch (tpg-semantics.md section 7). Without a layout the batch has no
/// memory. With one, the jobs of chain c (memory_chain = c >= 0) run one after the other in job
/// order on (*chains)[c], which they leave as the chain's next state; a job with memory_chain = -1
/// gets a cold memory of its own. Chains run in parallel with each other, never their jobs.
struct MemoryBank {
  const MemoryLayout* layout = nullptr;
  std::vector<std::vector<double>>* chains = nullptr;
  /// Chain -1 jobs start from a copy of these cells instead of a cold memory (hitchhiker traces start
  /// from the population's memory); nullptr: cold.
  const std::vector<double>* start = nullptr;
};

class EvaluationBackend {
 public:
  virtual ~EvaluationBackend() = default;
  /// out[i] = the result of jobs[i]; jobs[i].agent.index selects policies[...].
  virtual void evaluate(std::span<const Policy> policies, std::span<const EvalJob> jobs, std::span<EvalResult> out,
                        const MemoryBank& memory) = 0;
  void evaluate(std::span<const Policy> policies, std::span<const EvalJob> jobs, std::span<EvalResult> out) {
    evaluate(policies, jobs, out, MemoryBank{});
  }
  virtual int threads() const = 0;
  /// Shared episodes (RunConfig share_episodes; no memory, no recording): the same results as
  /// evaluate(), but agents that play the same episode (jobs equal but for job_id and agent) are
  /// stepped together while they choose the same actions, so each distinct course of the episode is
  /// simulated once (SharedGroup). Returns the environment steps simulated, replays included: a
  /// number fixed by the jobs and the agents, whatever the backend or the thread count. This default
  /// plays the groups one after another on the calling thread.
  virtual std::uint64_t evaluate_shared(std::span<const Policy> policies, std::span<const EvalJob> jobs,
                                        std::span<EvalResult> out);
  /// Whether evaluate runs jobs on other processes (the MPI backend), where evaluate_shared's default
  /// would play everything on this one.
  virtual bool distributed() const { return false; }
};

/// The first groups of a shared evaluation: jobs equal but for job_id and agent, in order of first
/// appearance, each group's members in job order. Throws std::invalid_argument for a job that
/// records actions or a trace (shared episodes return neither).
std::vector<SharedGroup> shared_episode_groups(std::span<const EvalJob> jobs);

/// The units a batch with a memory runs as, each on one thread from start to end: each chain's jobs
/// in job order, and every chain -1 job alone (with a cold memory). So a chain's memory passes from
/// job to job in a fixed order whatever the thread or rank count. Throws for a chain the bank lacks.
std::vector<std::vector<std::size_t>> memory_groups(std::span<const EvalJob> jobs, const MemoryBank& memory);

/// Plays one job as every backend does: on `runner` (replaced when the job's environment differs),
/// with the memory of its chain (memory.chains, which it updates) or a cold one in `cold`, or none.
EvalResult run_job(const Policy& policy, const EvalJob& job, const MemoryBank& memory,
                   std::unique_ptr<EpisodeRunner>& runner, std::vector<double>& cold);

/// oneTBB work-stealing pool limited to `threads` workers (0 = all cores).
std::unique_ptr<EvaluationBackend> make_tbb_backend(int threads);

}  // namespace tpg
