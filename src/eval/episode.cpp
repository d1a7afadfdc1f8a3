#include "tpg/eval/episode.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "tpg/envs/all_envs.hpp"
#include "tpg/eval/observed_inputs.hpp"

namespace tpg {
namespace {

template <Environment E>
class RunnerImpl final : public EpisodeRunner {
 public:
  template <class... Args>
  explicit RunnerImpl(const EnvSpec& spec, Args&&... args)
      : spec_(spec), env_(std::forward<Args>(args)...), obs_(env_.info().observation.dim) {
    source_.env = &env_;
  }
  const EnvInfo& info() const override { return env_.info(); }
  const EnvSpec& spec() const override { return spec_; }
  EvalResult run(const Policy& policy, const EvalJob& job, MemoryView* memory) override {
    NullTracer t;
    observe_for(policy);
    return with_memory(memory, [&] { return run_episode(env_, policy, ctx_, obs_, job, t); });
  }
  EvalResult run_traced(const Policy& policy, const EvalJob& job, RecordingTracer& tracer,
                        MemoryView* memory) override {
    observe_for(policy);
    return with_memory(memory, [&] { return run_episode(env_, policy, ctx_, obs_, job, tracer); });
  }

  std::uint64_t play_shared_group(SharedGroup& g, std::span<const Policy> policies, std::span<const EvalJob> jobs,
                                  std::span<EvalResult> out, const std::function<void(SharedGroup&&)>& spawn) override {
    const EvalJob& job = jobs[g.members.front()];
    const EnvInfo& info = env_.info();
    const std::size_t nv = action_values(info.action);
    const std::uint32_t cap = step_cap(info, job);
    ctx_.set_memory(nullptr);
    // Every member decides on the group's observations: the union of their inputs. A group that
    // splits off plays on its own runner call with its own members' union.
    // With frames on demand each member's decisions draw what they read (issue 34).
    bool on_demand = false;
    if constexpr (ObservesOnDemand<E>) {
      on_demand = sparse_observations();
      for (const std::uint32_t m : g.members) on_demand = on_demand && policies[jobs[m].agent.index].inputs_known;
      if (on_demand) env_.observe_on_demand();
    }
    if constexpr (ObservesSparsely<E>) {
      if (!on_demand && sparse_observations()) {
        inputs_.clear();
        for (const std::uint32_t m : g.members) append_observed_inputs(policies[jobs[m].agent.index], inputs_);
        sort_distinct(inputs_);
        env_.observe_only(inputs_);
      } else if (!on_demand) {
        env_.observe_all();
      }
    }
    std::uint64_t steps = 0;
    EvalResult res;
    StepResult s;
    auto finish = [&](bool decided) {
      for (std::size_t m = 0; m < g.members.size(); ++m) {
        EvalResult& r = out[g.members[m]];
        r = res;
        r.job_id = jobs[g.members[m]].job_id;
        r.decisions = decided ? g.contexts[m].decision_count() : 0;
      }
      return steps;
    };
    env_.reset(job.seed, obs_);
    // The prefix, as run_episode plays it.
    for (std::uint32_t t = 0; t < job.handover_step && res.length < cap; ++t) {
      s = env_.step(action_from_values(info.action, job.prefix_actions.data() + t * nv), obs_);
      ++steps;
      ++res.length;
      if (s.terminated || s.truncated) {
        res.terminated = s.terminated;
        res.truncated = s.truncated;
        if constexpr (ReportsFalls<E>) res.fell = s.terminated && env_.fallen();
        return finish(false);
      }
    }
    AgentCount<E> count;
    count.begin(env_, job, res);
    if (g.contexts.empty()) {
      g.contexts.resize(g.members.size());
      for (std::size_t m = 0; m < g.members.size(); ++m) g.contexts[m].bind(policies[jobs[g.members[m]].agent.index]);
    }
    // A group that split off may come from another runner: its contexts ask this one's environment.
    for (ExecutionContext& c : g.contexts) c.set_input_source(on_demand ? &source_ : nullptr);
    act_.resize(nv);
    // The steps the group's members took together before it split off (the last is its own action).
    bool ended = false;
    for (std::size_t t = 0; t * nv < g.actions.size() && !ended; ++t) {
      s = env_.step(action_of(info.action, g.actions.data() + t * nv), obs_);
      ++steps;
      ended = count.after_step(env_, job, s, res);
    }
    OutputMapping mapping(info.action, job.action_mask);
    NullTracer tracer;
    while (!ended && res.length < cap) {
      // Every member decides on the same observation; members are grouped by the action's bits.
      const std::size_t n = g.members.size();
      member_bits_.resize(n * nv);
      for (std::size_t m = 0; m < n; ++m) {
        const Decision d = g.contexts[m].decide(policies[jobs[g.members[m]].agent.index], obs_.data(), tracer);
        store_bits(info.action, mapping.map(d), member_bits_.data() + m * nv);
      }
      // Only a group that can still split needs its actions (a group that splits off replays them).
      if (n > 1) split(g, nv, spawn);
      if (g.members.size() > 1)
        g.actions.insert(g.actions.end(), member_bits_.begin(), member_bits_.begin() + static_cast<std::ptrdiff_t>(nv));
      s = env_.step(action_of(info.action, member_bits_.data()), obs_);
      ++steps;
      ended = count.after_step(env_, job, s, res);
    }
    count.finish(env_, s, cap, res);
    return finish(true);
  }

  ~RunnerImpl() override = default;

 private:
  // Environments that can draw their observation on demand draw what each step of a decision reads
  // (issue 34); those that can write part of it get the inputs the agent can read
  // (tpg/eval/observed_inputs.hpp). The environment instance outlives the job, so every job sets it.
  void observe_for(const Policy& policy) {
    ctx_.set_input_source(nullptr);
    if constexpr (ObservesOnDemand<E>) {
      if (sparse_observations() && policy.inputs_known) {
        env_.observe_on_demand();
        ctx_.set_input_source(&source_);
        return;
      }
    }
    if constexpr (ObservesSparsely<E>) {
      if (sparse_observations())
        env_.observe_only(observed_inputs(policy, inputs_));
      else
        env_.observe_all();
    }
  }

  // The episode's memory writes are deferred into the runner's record (tpg/core/memory.hpp) and
  // applied when it ends, so the caller's cells are exactly what writes done at once would leave.
  template <class F>
  EvalResult with_memory(MemoryView* memory, F&& play) {
    ctx_.set_memory(memory);
    if (memory == nullptr) return play();
    pending_.clear();
    memory->pending = &pending_;
    struct Detach {
      MemoryView* m;
      ~Detach() { m->pending = nullptr; }
    } detach{memory};
    EvalResult r = play();
    memory_flush(*memory);
    return r;
  }

  // An action as bit patterns: Box values after clipping, the discrete action, the buttons.
  static void store_bits(const ActionSpace& space, const Action& a, std::uint64_t* out) {
    switch (space.kind) {
      case SpaceKind::kBox:
        for (std::size_t i = 0; i < space.dim; ++i) out[i] = std::bit_cast<std::uint64_t>(a.continuous[i]);
        break;
      case SpaceKind::kDiscrete:
        out[0] = static_cast<std::uint64_t>(a.discrete);
        break;
      case SpaceKind::kMultiButton:
        out[0] = a.buttons;
        break;
    }
  }
  Action action_of(const ActionSpace& space, const std::uint64_t* bits) {
    Action a;
    switch (space.kind) {
      case SpaceKind::kBox:
        for (std::size_t i = 0; i < space.dim; ++i) act_[i] = std::bit_cast<double>(bits[i]);
        a.continuous = std::span<const double>(act_.data(), space.dim);
        break;
      case SpaceKind::kDiscrete:
        a.discrete = static_cast<std::int64_t>(bits[0]);
        break;
      case SpaceKind::kMultiButton:
        a.buttons = bits[0];
        break;
    }
    return a;
  }
  // Members whose action differs from the first member's leave the group: one new group per distinct
  // action, in the order of its first member, with the group's actions so far and that action. The
  // first member's action stays first in member_bits_.
  void split(SharedGroup& g, std::size_t nv, const std::function<void(SharedGroup&&)>& spawn) {
    const std::size_t n = g.members.size();
    auto same = [&](std::size_t a, std::size_t b) {
      return std::equal(member_bits_.begin() + static_cast<std::ptrdiff_t>(a * nv),
                        member_bits_.begin() + static_cast<std::ptrdiff_t>((a + 1) * nv),
                        member_bits_.begin() + static_cast<std::ptrdiff_t>(b * nv));
    };
    std::size_t m = 1;
    while (m < n && same(0, m)) ++m;
    if (m == n) return;
    leader_.assign(n, 0);
    std::vector<std::size_t> leaders;  // the first member of each distinct action but the first's
    for (std::size_t k = 1; k < n; ++k) {
      if (same(0, k)) continue;
      std::size_t l = 0;
      while (l < leaders.size() && !same(leaders[l], k)) ++l;
      if (l == leaders.size()) leaders.push_back(k);
      leader_[k] = l + 1;
    }
    SharedGroup stay;
    std::vector<SharedGroup> leave(leaders.size());
    for (std::size_t l = 0; l < leaders.size(); ++l) {
      leave[l].actions = g.actions;
      leave[l].actions.insert(leave[l].actions.end(), member_bits_.begin() + static_cast<std::ptrdiff_t>(leaders[l] * nv),
                              member_bits_.begin() + static_cast<std::ptrdiff_t>((leaders[l] + 1) * nv));
    }
    for (std::size_t k = 0; k < n; ++k) {
      SharedGroup& to = leader_[k] == 0 ? stay : leave[leader_[k] - 1];
      to.members.push_back(g.members[k]);
      to.contexts.push_back(std::move(g.contexts[k]));
    }
    g.members = std::move(stay.members);
    g.contexts = std::move(stay.contexts);
    for (SharedGroup& h : leave) spawn(std::move(h));
  }

  // The decision's requests for pixels, answered by the environment (frames on demand).
  struct FillFromEnv final : InputSource {
    E* env = nullptr;
    void need(std::span<const std::uint32_t> inputs) override {
      if constexpr (ObservesOnDemand<E>) env->fill(inputs);
    }
  };

  EnvSpec spec_;
  E env_;
  FillFromEnv source_;
  std::vector<double> obs_;
  ExecutionContext ctx_;
  PendingWrites pending_;
  std::vector<std::uint64_t> member_bits_;
  std::vector<double> act_;
  std::vector<std::size_t> leader_;
  std::vector<std::uint32_t> inputs_;
};

// An environment behind the polymorphic interface (external environments: tpg/envs/registry.hpp),
// for the runner template; one virtual call per step, which a Python environment's cost dwarfs.
struct DynamicEnv {
  explicit DynamicEnv(std::unique_ptr<Env> e) : env(std::move(e)) {}
  const EnvInfo& info() const { return env->info(); }
  void reset(std::uint64_t seed, std::span<double> obs) { env->reset(seed, obs); }
  StepResult step(const Action& a, std::span<double> obs) { return env->step(a, obs); }
  std::unique_ptr<Env> env;
};

}  // namespace

std::unique_ptr<EpisodeRunner> make_runner(const EnvSpec& spec) {
  if (is_external_env_id(spec.id)) return std::make_unique<RunnerImpl<DynamicEnv>>(spec, make_env(spec));
#define TPG_RUNNER_CASE(T)                                                                                 \
  if (spec.id == T::kId) {                                                                                 \
    if (spec.periodic_inputs != PeriodicInputs::kNone)                                                     \
      return std::make_unique<RunnerImpl<WithPeriodicInputs<T>>>(spec, spec.periodic_inputs, spec.params); \
    return std::make_unique<RunnerImpl<T>>(spec, spec.params);                                             \
  }
  TPG_FOR_EACH_ENV(TPG_RUNNER_CASE)
#undef TPG_RUNNER_CASE
  make_env(spec);  // throws the registry's message (known ids, did-you-mean)
  throw std::invalid_argument("unknown environment '" + spec.id + "'");
}

}  // namespace tpg
