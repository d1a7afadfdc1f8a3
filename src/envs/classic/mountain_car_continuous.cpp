// MountainCarContinuous-v0. Constants and equations: gymnasium/envs/classic_control/
// continuous_mountain_car.py (Continuous_MountainCarEnv.step / reset). The step uses math.cos and
// math.pow (the C library's cos and pow) on float64 values; the state is rounded to float32 at the end
// of every step, exactly where Gymnasium builds its float32 state array.

#include "tpg/envs/classic/mountain_car_continuous.hpp"

#include <cassert>
#include <cmath>

#include "classic_common.hpp"
#include "tpg/rng/numpy_random.hpp"

namespace tpg {
namespace {
using classic_detail::clamp_py;
using classic_detail::py_pow2;
using classic_detail::to_f32;

constexpr double kMinAction = -1.0;
constexpr double kMaxAction = 1.0;
constexpr double kMinPosition = -1.2;
constexpr double kMaxPosition = 0.6;
constexpr double kMaxSpeed = 0.07;
constexpr double kGoalPosition = 0.45;  // 0.5 in the discrete MountainCar
constexpr double kGoalVelocity = 0.0;
constexpr double kPower = 0.0015;
constexpr double kResetLow = -0.6;
constexpr double kResetHigh = -0.4;
}  // namespace

MountainCarContinuous::MountainCarContinuous(const std::map<std::string, double>& params) {
  classic_detail::check_params(kId, params, {});
  info_.id = kId;
  // Box(low_state, high_state, float32).
  info_.observation.dim = 2;
  info_.observation.low = {to_f32(kMinPosition), to_f32(-kMaxSpeed)};
  info_.observation.high = {to_f32(kMaxPosition), to_f32(kMaxSpeed)};
  info_.action = ActionSpace::box({kMinAction}, {kMaxAction});
  info_.max_episode_steps = kMaxEpisodeSteps;
}

void MountainCarContinuous::observe(std::span<double> obs) const {
  assert(obs.size() == 2);
  obs[0] = to_f32(state_[0]);
  obs[1] = to_f32(state_[1]);
}

void MountainCarContinuous::reset(std::uint64_t seed, std::span<double> obs) {
  NumpyGenerator rng(seed);
  // np.array([uniform(-0.6, -0.4), 0]) is a float64 array: no float32 rounding of the reset state.
  state_ = {rng.uniform(kResetLow, kResetHigh), 0.0};
  elapsed_ = 0;
  observe(obs);
}

StepResult MountainCarContinuous::step(const Action& a, std::span<double> obs) {
  assert(a.continuous.size() == 1);
  const double action = a.continuous[0];
  double position = state_[0];
  double velocity = state_[1];
  const double force = clamp_py(action, kMinAction, kMaxAction);

  velocity += force * kPower - 0.0025 * std::cos(3 * position);
  if (velocity > kMaxSpeed) velocity = kMaxSpeed;
  if (velocity < -kMaxSpeed) velocity = -kMaxSpeed;
  position += velocity;
  if (position > kMaxPosition) position = kMaxPosition;
  if (position < kMinPosition) position = kMinPosition;
  if (position == kMinPosition && velocity < 0) velocity = 0;  // inelastic left wall

  StepResult r;
  r.terminated = position >= kGoalPosition && velocity >= kGoalVelocity;
  double reward = 0;
  if (r.terminated) reward = 100.0;
  reward -= py_pow2(action) * 0.1;  // math.pow(action[0], 2) * 0.1 on the unclipped action
  r.reward = reward;

  // self.state = np.array([position, velocity], dtype=np.float32)
  state_ = {to_f32(position), to_f32(velocity)};
  r.truncated = ++elapsed_ >= kMaxEpisodeSteps;  // TimeLimit
  observe(obs);
  return r;
}

}  // namespace tpg
