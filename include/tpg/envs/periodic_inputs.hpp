#pragma once
// The thesis's observation augmentation for BipedalWalker (tpg-semantics.md section 9; thesis 6.3):
// six periodic inputs appended to the environment's observation, so that a walker's programs have a
// clock to build a gait on. Two forms exist, one per profile:
//   harness (the code behind the thesis's numbers, profile pytpg): at decision i
//     2 sin(0.2 pi i), 2 cos(0.2 pi i), 2 sin(0.1 pi i), 2 cos(0.1 pi i), 2 sin(0.05 pi i), 2 cos(0.05 pi i)
//   text (as chapter 6 writes it, profile thesis-text): sin(t), cos(t), sin(t)/2, cos(t)/2, sin(t)/3,
//     cos(t)/3 with t = i.
// i = 0 for the observation returned by reset and counts environment steps from the episode's true
// start, so an agent handed over part-way through an episode (intermittent SBBr, section 5) sees the
// clock of that step, not a restarted one: the prefix is replayed through this wrapper as well.
//
// The wrapper is a template over the environment type, so the episode loop stays free of virtual calls;
// the six values cost six sin/cos calls per step (~0.1 us against the ~35 us of a BipedalWalker step).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <span>
#include <string>
#include <string_view>

#include "tpg/envs/env.hpp"
#include "tpg/params/run_config.hpp"

namespace tpg {

inline constexpr std::size_t kPeriodicInputCount = 6;

/// "none", "harness", "text".
constexpr std::string_view to_string(PeriodicInputs p) {
  switch (p) {
    case PeriodicInputs::kHarness:
      return "harness";
    case PeriodicInputs::kText:
      return "text";
    case PeriodicInputs::kNone:
      break;
  }
  return "none";
}
/// The inverse of to_string; false for an unknown name.
constexpr bool parse_periodic_inputs(std::string_view s, PeriodicInputs& out) {
  for (PeriodicInputs p : {PeriodicInputs::kNone, PeriodicInputs::kHarness, PeriodicInputs::kText})
    if (s == to_string(p)) {
      out = p;
      return true;
    }
  return false;
}

/// Writes the six inputs of decision `i` into out[0..6). The products are evaluated left to right as
/// the harness's numpy expression `2 * np.sin(0.2 * np.pi * i)` is, so the arguments are the same
/// doubles; sin and cos are glibc's (correctly rounded in practice, numpy's may differ by 1 ulp).
inline void periodic_inputs(PeriodicInputs form, std::uint64_t i, double* out) {
  const double x = static_cast<double>(i);
  constexpr double pi = std::numbers::pi;
  if (form == PeriodicInputs::kHarness) {
    const double a = 0.2 * pi * x, b = 0.1 * pi * x, c = 0.05 * pi * x;
    out[0] = 2.0 * std::sin(a);
    out[1] = 2.0 * std::cos(a);
    out[2] = 2.0 * std::sin(b);
    out[3] = 2.0 * std::cos(b);
    out[4] = 2.0 * std::sin(c);
    out[5] = 2.0 * std::cos(c);
  } else {
    const double s = std::sin(x), c = std::cos(x);
    out[0] = s;
    out[1] = c;
    out[2] = s / 2.0;
    out[3] = c / 2.0;
    out[4] = s / 3.0;
    out[5] = c / 3.0;
  }
}

/// `E` with the six periodic inputs appended to its observation (dimension dim(E) + 6). Rewards,
/// actions, termination and the time limit are E's.
template <Environment E>
class WithPeriodicInputs {
 public:
  WithPeriodicInputs(PeriodicInputs form, const std::map<std::string, double>& params) : form_(form), env_(params) {
    info_ = env_.info();
    base_dim_ = info_.observation.dim;
    const double bound = form == PeriodicInputs::kHarness ? 2.0 : 1.0;
    info_.observation.dim += kPeriodicInputCount;
    info_.observation.low.resize(base_dim_, -INFINITY);
    info_.observation.high.resize(base_dim_, INFINITY);
    info_.observation.low.insert(info_.observation.low.end(), kPeriodicInputCount, -bound);
    info_.observation.high.insert(info_.observation.high.end(), kPeriodicInputCount, bound);
  }

  const EnvInfo& info() const { return info_; }
  void reset(std::uint64_t seed, std::span<double> obs) {
    env_.reset(seed, obs.first(base_dim_));
    step_ = 0;
    periodic_inputs(form_, step_, obs.data() + base_dim_);
  }
  StepResult step(const Action& a, std::span<double> obs) {
    const StepResult r = env_.step(a, obs.first(base_dim_));
    periodic_inputs(form_, ++step_, obs.data() + base_dim_);
    return r;
  }

  /// The inner environment's sparse observations; the periodic inputs are always written.
  void observe_only(std::span<const std::uint32_t> inputs)
    requires ObservesSparsely<E>
  {
    const auto end = std::lower_bound(inputs.begin(), inputs.end(), static_cast<std::uint32_t>(base_dim_));
    env_.observe_only(inputs.first(static_cast<std::size_t>(end - inputs.begin())));
  }
  void observe_all()
    requires ObservesSparsely<E>
  {
    env_.observe_all();
  }
  /// The inner environment's observation on demand; the periodic inputs are always written.
  void observe_on_demand()
    requires ObservesOnDemand<E>
  {
    env_.observe_on_demand();
  }
  void fill(std::span<const std::uint32_t> inputs)
    requires ObservesOnDemand<E>
  {
    env_.fill(inputs);  // indices past the inner observation (the periodic inputs) are ignored there
  }

  double progress() const
    requires ReportsProgress<E>
  {
    return env_.progress();
  }
  bool fallen() const
    requires ReportsFalls<E>
  {
    return env_.fallen();
  }

  PeriodicInputs form() const { return form_; }
  std::uint64_t steps() const { return step_; }  ///< steps since reset = the i of the last observation
  E& inner() { return env_; }
  const E& inner() const { return env_; }

 private:
  PeriodicInputs form_;
  E env_;
  EnvInfo info_;
  std::size_t base_dim_ = 0;
  std::uint64_t step_ = 0;
};

}  // namespace tpg
