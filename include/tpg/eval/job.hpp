#pragma once
// The one evaluation job / result schema (serialisable; an MPI backend ships these as they are).

#include <cstdint>
#include <utility>
#include <vector>

#include "tpg/envs/registry.hpp"

namespace tpg {

/// Which agent of the current population snapshot a job plays.
struct AgentRef {
  std::uint32_t index = 0;  ///< into the backend's policy table for this batch
  bool operator==(const AgentRef&) const = default;
};

/// One episode to play.
struct EvalJob {
  std::uint64_t job_id = 0;
  AgentRef agent;
  EnvSpec env;
  std::uint64_t seed = 0;       ///< Gymnasium reset seed
  std::uint32_t max_steps = 0;  ///< cap counted from the true start; 0 = env's time limit
  /// Mid-episode start (intermittent SBBr phases): the recorded actions of another agent, replayed
  /// from reset; the agent takes over at `handover_step` and only reward after it counts.
  std::vector<double> prefix_actions;  ///< handover_step * action dim values (discrete as integers)
  std::uint32_t handover_step = 0;
  std::uint32_t task = 0;                         ///< curriculum task id
  std::uint64_t action_mask = ~std::uint64_t{0};  ///< multi-button mask of the task
  /// Indexed memory (section 7): the chain whose memory the job reads and writes, in job order
  /// (-1 = a cold memory of its own, when the batch has a memory at all), and the key of the
  /// job's write stream.
  std::int32_t memory_chain = -1;
  std::uint64_t memory_key = 0;
  /// No-progress early end (training only, opt-in; issue 19): with progress_steps = k > 0 the episode
  /// ends, counted as truncated, once the environment's progress() has not risen by
  /// progress_distance = d over k agent steps (counted from the hand-over; the prefix is not the
  /// agent's). 0 = off, as in every evaluation outside training.
  std::uint32_t progress_steps = 0;
  double progress_distance = 0.0;
  double progress_reward = 0.0;  ///< added to the return when the no-progress rule ends the episode
  bool record_actions = false;                    ///< return the actions taken (for later prefixes)
  /// Trace the episode (hitchhiker removal): return the teams visited and the (team, learner) wins.
  /// Never stored in files (traces are made and used within one generation).
  bool record_trace = false;
  bool operator==(const EvalJob&) const = default;
};

/// The outcome of one job.
struct EvalResult {
  std::uint64_t job_id = 0;
  double episode_return = 0.0;  ///< reward after the hand-over
  std::uint32_t length = 0;     ///< steps from the true start
  bool terminated = false;
  bool truncated = false;
  std::uint64_t decisions = 0;
  /// Forward progress over the agent's part of the episode: the environment's progress() at the end
  /// minus at the hand-over (BipedalWalker: hull x, world units); 0 for environments without it.
  /// Read by the progress elites (NicheConfig).
  double progress = 0.0;
  /// The episode terminated in a fall (ReportsFalls: BipedalWalker's -100), not by success or a limit;
  /// false for environments that do not say. Read by the progress elites' no_falls rule.
  bool fell = false;
  std::vector<double> actions;  ///< when record_actions: every action from the true start
  /// When record_trace: the policy's local team indices visited, and its (team, learner) local
  /// index pairs that won, each set once, ascending.
  std::vector<std::uint32_t> visited;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> won;
  bool operator==(const EvalResult&) const = default;
};

}  // namespace tpg
