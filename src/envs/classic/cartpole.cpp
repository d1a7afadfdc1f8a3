// CartPole-v1. Constants and equations: gymnasium/envs/classic_control/cartpole.py (Gymnasium 1.x).
// Every expression keeps Gymnasium's operation order (left-to-right Python evaluation), so that with
// -ffp-contract=off the IEEE double operations are the same ones numpy performs.

#include "tpg/envs/classic/cartpole.hpp"

#include <cassert>
#include <cmath>
#include <limits>

#include "classic_common.hpp"
#include "tpg/rng/numpy_random.hpp"

namespace tpg {
namespace {
using classic_detail::kPi;
using classic_detail::to_f32;

constexpr double kGravity = 9.8;
constexpr double kMassCart = 1.0;
constexpr double kMassPole = 0.1;
constexpr double kTotalMass = kMassPole + kMassCart;
constexpr double kLength = 0.5;  // half the pole's length
constexpr double kPoleMassLength = kMassPole * kLength;
constexpr double kForceMag = 10.0;
constexpr double kTau = 0.02;                           // seconds between state updates
constexpr double kThetaThreshold = 12 * 2 * kPi / 360;  // 12 degrees, evaluated as in Python
constexpr double kXThreshold = 2.4;
constexpr double kResetBound = 0.05;
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

CartPole::CartPole(const std::map<std::string, double>& params) {
  classic_detail::check_params(kId, params, {});
  info_.id = kId;
  // Box(-high, high, float32) with high = [2 * x_threshold, inf, 2 * theta_threshold, inf].
  const std::array<double, 4> high{to_f32(kXThreshold * 2), kInf, to_f32(kThetaThreshold * 2), kInf};
  info_.observation.dim = 4;
  for (double h : high) {
    info_.observation.low.push_back(-h);
    info_.observation.high.push_back(h);
  }
  info_.action = ActionSpace::discrete(2);
  info_.max_episode_steps = kMaxEpisodeSteps;
}

void CartPole::observe(std::span<double> obs) const {
  assert(obs.size() == state_.size());
  for (std::size_t i = 0; i < state_.size(); ++i) obs[i] = to_f32(state_[i]);
}

void CartPole::reset(std::uint64_t seed, std::span<double> obs) {
  NumpyGenerator rng(seed);
  // np_random.uniform(low=-0.05, high=0.05, size=(4,)): four doubles drawn in order.
  for (double& s : state_) s = rng.uniform(-kResetBound, kResetBound);
  elapsed_ = 0;
  fell_ = false;
  observe(obs);
}

StepResult CartPole::step(const Action& a, std::span<double> obs) {
  assert(a.discrete == 0 || a.discrete == 1);
  auto& [x, x_dot, theta, theta_dot] = state_;
  const double force = a.discrete == 1 ? kForceMag : -kForceMag;
  const double costheta = std::cos(theta);
  const double sintheta = std::sin(theta);

  // np.square(v) is v * v (not pow).
  const double temp = (force + kPoleMassLength * (theta_dot * theta_dot) * sintheta) / kTotalMass;
  const double thetaacc = (kGravity * sintheta - costheta * temp) /
                          (kLength * (4.0 / 3.0 - kMassPole * (costheta * costheta) / kTotalMass));
  const double xacc = temp - kPoleMassLength * thetaacc * costheta / kTotalMass;

  // kinematics_integrator == "euler": positions advance with the old velocities.
  x = x + kTau * x_dot;
  x_dot = x_dot + kTau * xacc;
  theta = theta + kTau * theta_dot;
  theta_dot = theta_dot + kTau * thetaacc;

  StepResult r;
  r.terminated = x < -kXThreshold || x > kXThreshold || theta < -kThetaThreshold || theta > kThetaThreshold;
  if (!r.terminated) {
    r.reward = 1.0;
  } else if (!fell_) {
    fell_ = true;  // the pole just fell: this step is still rewarded
    r.reward = 1.0;
  } else {
    r.reward = 0.0;  // stepping a terminated episode (Gymnasium warns; undefined behaviour there)
  }
  // TimeLimit: truncated once the elapsed step count reaches the limit, whatever terminated says.
  r.truncated = ++elapsed_ >= kMaxEpisodeSteps;
  observe(obs);
  return r;
}

}  // namespace tpg
