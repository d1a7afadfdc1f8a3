#pragma once
// Playing one episode: the loop is a template over the environment type, so neither the env step nor
// the agent's decision goes through a virtual call; only the per-episode entry point is virtual.

#include <functional>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "tpg/envs/env.hpp"
#include "tpg/eval/job.hpp"
#include "tpg/eval/output_mapping.hpp"
#include "tpg/graph/policy.hpp"
#include "tpg/graph/tracer.hpp"
#include "tpg/util/step_profile.hpp"

namespace tpg {

/// Builds an Action from `dim` stored values (the encoding of EvalJob::prefix_actions).
inline Action action_from_values(const ActionSpace& space, const double* v) {
  Action a;
  switch (space.kind) {
    case SpaceKind::kBox:
      a.continuous = std::span<const double>(v, space.dim);
      break;
    case SpaceKind::kDiscrete:
      a.discrete = static_cast<std::int64_t>(v[0]);
      break;
    case SpaceKind::kMultiButton:
      a.buttons = static_cast<std::uint64_t>(v[0]);
      break;
  }
  return a;
}
/// Number of stored values per action in prefixes and recordings.
inline std::size_t action_values(const ActionSpace& space) { return space.kind == SpaceKind::kBox ? space.dim : 1; }

/// The default per-step hook of run_episode: nothing.
struct NoStepHook {
  template <class E>
  void operator()(const E&) const {}
};

/// What an episode counts once the agent has taken over (after any prefix): the return, the length,
/// the no-progress early end (EvalJob::progress_steps) and, at the end, the progress and how it
/// ended. run_episode and shared episodes (play_shared_group) both count with it, so they agree.
template <Environment E>
struct AgentCount {
  bool no_progress = false;
  double mark = 0.0;  ///< the progress at the last step that moved it d beyond the previous mark
  std::uint32_t mark_step = 0;
  double start = 0.0;  ///< progress at the hand-over: EvalResult::progress counts from here

  void begin(const E& env, const EvalJob& job, const EvalResult& res) {
    mark_step = res.length;
    if constexpr (ReportsProgress<E>) {
      start = env.progress();
      if (job.progress_steps) mark = start;
    }
  }
  /// Counts one agent step whose outcome is `s`; true when the episode ends with it (the time limit
  /// aside, which the caller's loop checks).
  bool after_step(const E& env, const EvalJob& job, const StepResult& s, EvalResult& res) {
    res.episode_return += s.reward;
    ++res.length;
    if (s.terminated || s.truncated) return true;
    // Environments without progress() never get no-progress jobs (the config refuses them), so the
    // check compiles away for them.
    if constexpr (ReportsProgress<E>) {
      if (job.progress_steps) {
        const double x = env.progress();
        if (x >= mark + job.progress_distance) {
          mark = x;
          mark_step = res.length;
        } else if (res.length - mark_step >= job.progress_steps) {
          no_progress = true;
          res.episode_return += job.progress_reward;
          return true;
        }
      }
    }
    return false;
  }
  void finish(const E& env, const StepResult& s, std::uint32_t cap, EvalResult& res) const {
    if constexpr (ReportsProgress<E>) res.progress = env.progress() - start;
    res.terminated = s.terminated;
    if constexpr (ReportsFalls<E>) res.fell = s.terminated && env.fallen();
    res.truncated = no_progress || s.truncated || (!s.terminated && res.length >= cap);
  }
};

/// The step cap of a job: its max_steps, else the environment's time limit.
inline std::uint32_t step_cap(const EnvInfo& info, const EvalJob& job) {
  return job.max_steps ? job.max_steps : info.max_episode_steps;
}

/// Plays `job` with `policy` on `env`. `on_step(env)` is called after the reset and after every step,
/// prefix steps included (the renderer draws each frame from it); the default does nothing and costs
/// nothing.
template <Environment E, class Tracer, class OnStep = NoStepHook>
EvalResult run_episode(E& env, const Policy& policy, ExecutionContext& ctx, std::span<double> obs, const EvalJob& job,
                       Tracer& tracer, OnStep&& on_step = {}) {
  const EnvInfo& info = env.info();
  const std::size_t nv = action_values(info.action);
  OutputMapping mapping(info.action, job.action_mask);
  EvalResult res;
  res.job_id = job.job_id;
  const bool prof = step_profile::on();
  std::uint64_t env_ns = 0, agent_ns = 0, t0 = 0, t1 = 0;
  auto flush_profile = [&] {
    if (!prof) return;
    step_profile::Totals& tot = step_profile::totals();
    tot.env_ns += env_ns;
    tot.agent_ns += agent_ns;
    tot.physics_ns += step_profile::pending_physics_ns;
    tot.render_ns += step_profile::pending_render_ns;
    tot.memory_ns += step_profile::pending_memory_ns;
    tot.fill_ns += step_profile::pending_fill_ns;
    step_profile::pending_physics_ns = step_profile::pending_render_ns = step_profile::pending_memory_ns = 0;
    step_profile::pending_fill_ns = 0;
    tot.steps += res.length;
    tot.decisions += ctx.decision_count();
    tot.episodes += 1;
  };
  if (prof) t0 = step_profile::now_ns();
  env.reset(job.seed, obs);  // a fresh world: part of the environment's time
  if (prof) env_ns += step_profile::now_ns() - t0;
  on_step(std::as_const(env));
  ctx.bind(policy);
  const std::uint32_t cap = step_cap(info, job);
  StepResult s;
  // Replay the recorded prefix (tpg-semantics.md section 5: a state is reached only by replay).
  for (std::uint32_t t = 0; t < job.handover_step && res.length < cap; ++t) {
    const Action a = action_from_values(info.action, job.prefix_actions.data() + t * nv);
    if (prof) t0 = step_profile::now_ns();
    s = env.step(a, obs);
    if (prof) env_ns += step_profile::now_ns() - t0;
    on_step(std::as_const(env));
    ++res.length;
    if (job.record_actions)
      res.actions.insert(res.actions.end(), job.prefix_actions.data() + t * nv,
                         job.prefix_actions.data() + (t + 1) * nv);
    if (s.terminated || s.truncated) {
      res.terminated = s.terminated;
      res.truncated = s.truncated;
      if constexpr (ReportsFalls<E>) res.fell = s.terminated && env.fallen();
      flush_profile();
      return res;
    }
  }
  AgentCount<E> count;
  count.begin(env, job, res);
  while (res.length < cap) {
    if (prof) t0 = step_profile::now_ns();
    const Decision d = ctx.decide(policy, obs.data(), tracer);
    const Action a = mapping.map(d);
    if (prof) t1 = step_profile::now_ns();
    if (job.record_actions) {
      switch (info.action.kind) {
        case SpaceKind::kBox:
          res.actions.insert(res.actions.end(), a.continuous.begin(), a.continuous.end());
          break;
        case SpaceKind::kDiscrete:
          res.actions.push_back(static_cast<double>(a.discrete));
          break;
        case SpaceKind::kMultiButton:
          res.actions.push_back(static_cast<double>(a.buttons));
          break;
      }
    }
    s = env.step(a, obs);
    if (prof) {
      const std::uint64_t t2 = step_profile::now_ns();
      agent_ns += t1 - t0;
      env_ns += t2 - t1;
    }
    on_step(std::as_const(env));
    if (count.after_step(env, job, s, res)) break;
  }
  count.finish(env, s, cap, res);
  res.decisions = ctx.decision_count();
  flush_profile();
  return res;
}

/// Agents that have taken the same actions so far in one episode (shared episodes, issue 19): the
/// jobs they play (indices into the batch; all the same episode), each one's execution state after
/// those decisions, and the actions themselves, as bit patterns (action_values(space) per step), from
/// which a group that splits off replays the episode up to where its actions differ.
struct SharedGroup {
  std::vector<std::uint32_t> members;
  std::vector<ExecutionContext> contexts;  ///< empty until the group's first decision
  std::vector<std::uint64_t> actions;      ///< the agents' steps so far, after the prefix
};

/// Plays episodes on one environment instance it owns. Not thread-safe: one per thread.
class EpisodeRunner {
 public:
  virtual ~EpisodeRunner() = default;
  virtual const EnvInfo& info() const = 0;
  virtual const EnvSpec& spec() const = 0;
  /// Plays one job; `memory` (nullptr: none) is the indexed memory its programs read and write.
  virtual EvalResult run(const Policy& policy, const EvalJob& job, MemoryView* memory = nullptr) = 0;
  virtual EvalResult run_traced(const Policy& policy, const EvalJob& job, RecordingTracer& tracer,
                                MemoryView* memory = nullptr) = 0;
  /// Plays group `g` of a shared episode (no memory, no recording): replays its actions, then steps
  /// the environment once for all its members for as long as they choose the same action. Where they
  /// part, the first member's action goes on here and each other distinct action becomes a new group
  /// handed to `spawn`. Writes the result of every member that stays to the end into out[member]
  /// (jobs[member].job_id, its own decision count); returns the environment steps it simulated,
  /// replayed steps included.
  virtual std::uint64_t play_shared_group(SharedGroup& g, std::span<const Policy> policies,
                                          std::span<const EvalJob> jobs, std::span<EvalResult> out,
                                          const std::function<void(SharedGroup&&)>& spawn) = 0;
};

/// A runner for the environment named by `spec` (throws std::invalid_argument for an unknown id).
std::unique_ptr<EpisodeRunner> make_runner(const EnvSpec& spec);

}  // namespace tpg
