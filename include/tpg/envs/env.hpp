#pragma once
// The environment interface. Environments are concrete classes with non-virtual reset/step (so an
// episode loop templated on the type has no virtual call per step) that also satisfy the `Env`
// polymorphic interface through `EnvAdapter<T>` for tools, bindings and tests.

#include <concepts>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "tpg/envs/spaces.hpp"

namespace tpg {

/// Static facts about an environment instance.
struct EnvInfo {
  std::string id;  ///< Gymnasium id, e.g. "CartPole-v1"
  ObservationSpace observation;
  ActionSpace action;
  std::uint32_t max_episode_steps;  ///< Gymnasium's TimeLimit; step() reports truncated when reached
};

/// What a concrete environment class provides. reset(seed) re-seeds numpy's
/// Generator(PCG64(SeedSequence(seed))) exactly like Gymnasium's reset(seed=seed); step() never
/// allocates. Observations are written into caller-owned buffers of info().observation.dim doubles.
template <class E>
concept Environment = requires(E e, const E ce, std::uint64_t seed, const Action& a, std::span<double> obs) {
  { ce.info() } -> std::same_as<const EnvInfo&>;
  {e.reset(seed, obs)};
  { e.step(a, obs) } -> std::same_as<StepResult>;
};

/// An environment that can say how far the agent has come (training's no-progress early end, issue
/// 19): a number that grows as the task is achieved. BipedalWalker: the hull's x in world units.
template <class E>
concept ReportsProgress = requires(const E ce) {
  { ce.progress() } -> std::convertible_to<double>;
};

/// An environment that can say whether the episode it just terminated ended in a failure of the
/// agent's own making (BipedalWalker: the hull touched the ground or left the terrain's start, the
/// -100 step), as opposed to success. Read at termination only (EvalResult::fell).
template <class E>
concept ReportsFalls = requires(const E ce) {
  { ce.fallen() } -> std::convertible_to<bool>;
};

/// An environment that can write part of its observation only (issue 34): after observe_only(inputs)
/// (sorted, distinct indices) reset and step must write those entries exactly as a full observation
/// would and may leave the others as they were; observe_all() goes back to full observations. The
/// episode runner names the inputs the agent's effective code reads (tpg/eval/observed_inputs.hpp),
/// so results are the same either way. ViZDoom renders only the named pixels.
template <class E>
concept ObservesSparsely = requires(E e, std::span<const std::uint32_t> inputs) {
  e.observe_only(inputs);
  e.observe_all();
};

/// An environment whose observation can be drawn on demand (issue 34): after observe_on_demand(),
/// reset and step prepare the observation and write none of its entries (ViZDoom: the frame's set-up
/// without its fills); fill(inputs) then writes those entries (any order, repeats are free) into the
/// observation span the last reset or step was given, exactly as a full observation has them.
/// observe_all() and observe_only() end it. The episode runner asks for what each step of a
/// decision reads (InputSource, tpg/graph/policy.hpp), so a decision pays for a few hundred pixels.
template <class E>
concept ObservesOnDemand = ObservesSparsely<E> && requires(E e, std::span<const std::uint32_t> inputs) {
  e.observe_on_demand();
  e.fill(inputs);
};

/// Polymorphic environment, for code outside the hot path.
class Env {
 public:
  virtual ~Env() = default;
  virtual const EnvInfo& info() const = 0;
  virtual void reset(std::uint64_t seed, std::span<double> obs) = 0;
  virtual StepResult step(const Action& action, std::span<double> obs) = 0;
};

template <Environment E>
class EnvAdapter final : public Env {
 public:
  template <class... Args>
  explicit EnvAdapter(Args&&... args) : env_(std::forward<Args>(args)...) {}
  const EnvInfo& info() const override { return env_.info(); }
  void reset(std::uint64_t seed, std::span<double> obs) override { env_.reset(seed, obs); }
  StepResult step(const Action& action, std::span<double> obs) override { return env_.step(action, obs); }
  E& get() { return env_; }

 private:
  E env_;
};

}  // namespace tpg
