// Pendulum-v1. Constants and equations: gymnasium/envs/classic_control/pendulum.py (PendulumEnv.step,
// angle_normalize). Operation order as in the source; `x ** 2` on numpy float64 values is C pow.

#include "tpg/envs/classic/pendulum.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>

#include "classic_common.hpp"
#include "tpg/rng/numpy_random.hpp"

namespace tpg {
namespace {
using classic_detail::clamp_py;
using classic_detail::kPi;
using classic_detail::py_mod;
using classic_detail::py_pow2;
using classic_detail::to_f32;

constexpr double kMaxSpeed = 8;
constexpr double kMaxTorque = 2.0;
constexpr double kDt = 0.05;
constexpr double kM = 1.0;
constexpr double kL = 1.0;
constexpr double kDefaultG = 10.0;
constexpr double kResetTheta = kPi;     // DEFAULT_X
constexpr double kResetThetaDot = 1.0;  // DEFAULT_Y

/// ((x + pi) % (2 pi)) - pi with Python's (sign-of-divisor) modulo.
double angle_normalize(double x) { return py_mod(x + kPi, 2 * kPi) - kPi; }
}  // namespace

Pendulum::Pendulum(const std::map<std::string, double>& params) {
  classic_detail::check_params(kId, params, {"g"});
  g_ = kDefaultG;
  if (auto it = params.find("g"); it != params.end()) {
    if (!std::isfinite(it->second)) throw std::invalid_argument(std::string(kId) + ": parameter 'g' must be finite");
    g_ = it->second;
  }
  info_.id = kId;
  info_.observation.dim = 3;
  info_.observation.low = {-1.0, -1.0, -kMaxSpeed};
  info_.observation.high = {1.0, 1.0, kMaxSpeed};
  info_.action = ActionSpace::box({-kMaxTorque}, {kMaxTorque});
  info_.max_episode_steps = kMaxEpisodeSteps;
}

void Pendulum::observe(std::span<double> obs) const {
  assert(obs.size() == 3);
  obs[0] = to_f32(std::cos(state_[0]));
  obs[1] = to_f32(std::sin(state_[0]));
  obs[2] = to_f32(state_[1]);
}

void Pendulum::reset(std::uint64_t seed, std::span<double> obs) {
  NumpyGenerator rng(seed);
  // uniform(low=-high, high=high) with high = [pi, 1]: element i is low[i] + (high[i] - low[i]) * random().
  state_[0] = rng.uniform(-kResetTheta, kResetTheta);
  state_[1] = rng.uniform(-kResetThetaDot, kResetThetaDot);
  elapsed_ = 0;
  observe(obs);
}

StepResult Pendulum::step(const Action& a, std::span<double> obs) {
  assert(a.continuous.size() == 1);
  const double th = state_[0];
  const double thdot = state_[1];
  const double u = clamp_py(a.continuous[0], -kMaxTorque, kMaxTorque);  // np.clip(u, -2, 2)[0]

  const double costs = py_pow2(angle_normalize(th)) + 0.1 * py_pow2(thdot) + 0.001 * py_pow2(u);

  // 3 * g / (2 * l) and 3.0 / (m * l**2) evaluated as Python does (l**2 = 1 exactly).
  double newthdot = thdot + (3 * g_ / (2 * kL) * std::sin(th) + 3.0 / (kM * (kL * kL)) * u) * kDt;
  newthdot = clamp_py(newthdot, -kMaxSpeed, kMaxSpeed);
  const double newth = th + newthdot * kDt;
  state_ = {newth, newthdot};

  StepResult r;
  r.reward = -costs;
  r.terminated = false;
  r.truncated = ++elapsed_ >= kMaxEpisodeSteps;  // TimeLimit
  observe(obs);
  return r;
}

}  // namespace tpg
