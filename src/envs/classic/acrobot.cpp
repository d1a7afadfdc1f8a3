// Acrobot-v1. Constants and equations: gymnasium/envs/classic_control/acrobot.py (AcrobotEnv._dsdt
// with book_or_nips = "book", rk4, wrap, bound). Expressions keep the source's operation order; `**2`
// on numpy float64 values is the C library's pow (py_pow2), as numpy's scalar power calls it.

#include "tpg/envs/classic/acrobot.hpp"

#include <cassert>
#include <cmath>

#include "classic_common.hpp"
#include "tpg/rng/numpy_random.hpp"

namespace tpg {
namespace {
using classic_detail::clamp_py;
using classic_detail::kPi;
using classic_detail::py_pow2;
using classic_detail::to_f32;

constexpr double kDt = 0.2;
constexpr double kL1 = 1.0;   // LINK_LENGTH_1 [m]
constexpr double kM1 = 1.0;   // LINK_MASS_1 [kg]
constexpr double kM2 = 1.0;   // LINK_MASS_2 [kg]
constexpr double kLc1 = 0.5;  // LINK_COM_POS_1 [m]
constexpr double kLc2 = 0.5;  // LINK_COM_POS_2 [m]
constexpr double kI1 = 1.0;   // LINK_MOI
constexpr double kI2 = 1.0;
constexpr double kG = 9.8;
// Python evaluates l1**2, lc1**2, lc2**2 on float constants with pow(); the results (1, 0.25, 0.25)
// are exact, so plain products give the same doubles.
constexpr double kL1Sq = kL1 * kL1;
constexpr double kLc1Sq = kLc1 * kLc1;
constexpr double kLc2Sq = kLc2 * kLc2;
constexpr double kMaxVel1 = 4 * kPi;
constexpr double kMaxVel2 = 9 * kPi;
constexpr double kResetBound = 0.1;

using Vec4 = std::array<double, 4>;

/// AcrobotEnv._dsdt for state s under torque a (the augmented fifth component's derivative is 0).
Vec4 dsdt(const Vec4& s, double a) {
  const double theta1 = s[0];
  const double theta2 = s[1];
  const double dtheta1 = s[2];
  const double dtheta2 = s[3];
  const double cos_t2 = std::cos(theta2);
  const double sin_t2 = std::sin(theta2);
  const double d1 = kM1 * kLc1Sq + kM2 * (kL1Sq + kLc2Sq + 2 * kL1 * kLc2 * cos_t2) + kI1 + kI2;
  const double d2 = kM2 * (kLc2Sq + kL1 * kLc2 * cos_t2) + kI2;
  const double phi2 = kM2 * kLc2 * kG * std::cos(theta1 + theta2 - kPi / 2.0);
  const double phi1 = -kM2 * kL1 * kLc2 * py_pow2(dtheta2) * sin_t2 -
                      2 * kM2 * kL1 * kLc2 * dtheta2 * dtheta1 * sin_t2 +
                      (kM1 * kLc1 + kM2 * kL1) * kG * std::cos(theta1 - kPi / 2) + phi2;
  // "book" (and Java implementation) form of the second joint's acceleration.
  const double ddtheta2 = (a + d2 / d1 * phi1 - kM2 * kL1 * kLc2 * py_pow2(dtheta1) * sin_t2 - phi2) /
                          (kM2 * kLc2Sq + kI2 - py_pow2(d2) / d1);
  const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
  return {dtheta1, dtheta2, ddtheta1, ddtheta2};
}

/// acrobot.wrap: shifts x by whole periods (hi - lo) into [lo, hi].
double wrap(double x, double lo, double hi) {
  const double diff = hi - lo;
  while (x > hi) x = x - diff;
  while (x < lo) x = x + diff;
  return x;
}
}  // namespace

Acrobot::Acrobot(const std::map<std::string, double>& params) {
  classic_detail::check_params(kId, params, {});
  info_.id = kId;
  const std::array<double, 6> high{1.0, 1.0, 1.0, 1.0, to_f32(kMaxVel1), to_f32(kMaxVel2)};  // float32 Box
  info_.observation.dim = 6;
  for (double h : high) {
    info_.observation.low.push_back(-h);
    info_.observation.high.push_back(h);
  }
  info_.action = ActionSpace::discrete(3);
  info_.max_episode_steps = kMaxEpisodeSteps;
}

void Acrobot::observe(std::span<double> obs) const {
  assert(obs.size() == 6);
  const auto& s = state_;
  obs[0] = to_f32(std::cos(s[0]));
  obs[1] = to_f32(std::sin(s[0]));
  obs[2] = to_f32(std::cos(s[1]));
  obs[3] = to_f32(std::sin(s[1]));
  obs[4] = to_f32(s[2]);
  obs[5] = to_f32(s[3]);
}

void Acrobot::reset(std::uint64_t seed, std::span<double> obs) {
  NumpyGenerator rng(seed);
  // uniform(low=-0.1, high=0.1, size=(4,)).astype(np.float32): the reset state itself is float32.
  for (double& s : state_) s = to_f32(rng.uniform(-kResetBound, kResetBound));
  elapsed_ = 0;
  observe(obs);
}

StepResult Acrobot::step(const Action& a, std::span<double> obs) {
  assert(a.discrete >= 0 && a.discrete <= 2);
  // AVAIL_TORQUE = [-1.0, 0.0, +1]; np.append promotes the (float32 or float64) state and the torque
  // to float64, so everything below is double arithmetic.
  const double torque = static_cast<double>(a.discrete - 1);

  // rk4(self._dsdt, s_augmented, [0, dt]): one classical Runge-Kutta step of length dt.
  const double dt = kDt - 0;
  const double dt2 = dt / 2.0;
  const Vec4& y0 = state_;
  Vec4 y;
  const Vec4 k1 = dsdt(y0, torque);
  for (std::size_t i = 0; i < 4; ++i) y[i] = y0[i] + dt2 * k1[i];
  const Vec4 k2 = dsdt(y, torque);
  for (std::size_t i = 0; i < 4; ++i) y[i] = y0[i] + dt2 * k2[i];
  const Vec4 k3 = dsdt(y, torque);
  for (std::size_t i = 0; i < 4; ++i) y[i] = y0[i] + dt * k3[i];
  const Vec4 k4 = dsdt(y, torque);
  Vec4 ns;
  for (std::size_t i = 0; i < 4; ++i) ns[i] = y0[i] + dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);

  ns[0] = wrap(ns[0], -kPi, kPi);
  ns[1] = wrap(ns[1], -kPi, kPi);
  ns[2] = clamp_py(ns[2], -kMaxVel1, kMaxVel1);  // acrobot.bound
  ns[3] = clamp_py(ns[3], -kMaxVel2, kMaxVel2);
  state_ = ns;

  StepResult r;
  r.terminated = -std::cos(state_[0]) - std::cos(state_[1] + state_[0]) > 1.0;
  r.reward = r.terminated ? 0.0 : -1.0;
  r.truncated = ++elapsed_ >= kMaxEpisodeSteps;  // TimeLimit
  observe(obs);
  return r;
}

}  // namespace tpg
