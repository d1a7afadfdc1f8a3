#pragma once
// Pendulum-v1, as gymnasium/envs/classic_control/pendulum.py under gymnasium.make's
// TimeLimit(max_episode_steps=200). Never terminates; truncates at step 200.
//
// State (theta, theta_dot) in float64; observation [cos theta, sin theta, theta_dot] rounded to
// float32. Action: Box([-2], [2]), the torque (clipped to [-2, 2] again inside step, as in
// Gymnasium). Reward -(angle_normalize(theta)^2 + 0.1 theta_dot^2 + 0.001 u^2) on the state before
// the step. Parameter "g" (gravity, default 10.0), as gymnasium.make("Pendulum-v1", g=...).

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>

#include "tpg/envs/env.hpp"

namespace tpg {

class Pendulum {
 public:
  static constexpr const char* kId = "Pendulum-v1";
  static constexpr std::uint32_t kMaxEpisodeSteps = 200;

  /// Accepts "g" (finite); throws std::invalid_argument for any other parameter.
  explicit Pendulum(const std::map<std::string, double>& params = {});

  const EnvInfo& info() const { return info_; }
  /// np_random.uniform(low=[-pi, -1], high=[pi, 1]): theta, then theta_dot.
  void reset(std::uint64_t seed, std::span<double> obs);
  /// Reads a.continuous[0]. Never allocates.
  StepResult step(const Action& a, std::span<double> obs);

  /// (theta, theta_dot); theta is not wrapped.
  std::span<const double> state() const { return state_; }
  std::uint32_t elapsed_steps() const { return elapsed_; }
  double gravity() const { return g_; }

 private:
  void observe(std::span<double> obs) const;

  EnvInfo info_;
  double g_ = 10.0;
  std::array<double, 2> state_{};
  std::uint32_t elapsed_ = 0;
};

}  // namespace tpg
