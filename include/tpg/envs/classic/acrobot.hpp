#pragma once
// Acrobot-v1, as gymnasium/envs/classic_control/acrobot.py (book dynamics, torque_noise_max = 0)
// under gymnasium.make's TimeLimit(max_episode_steps=500).
//
// State (theta1, theta2, dtheta1, dtheta2). Gymnasium keeps it as float32 right after reset
// (uniform(-0.1, 0.1, size=4).astype(float32)) and as float64 after every step (the rk4 output);
// we do the same. Observation [cos t1, sin t1, cos t2, sin t2, dt1, dt2] rounded to float32.
// Action: Discrete(3), torque -1, 0, +1. Reward -1 per step, 0 on the terminating step. Terminates
// when -cos(t1) - cos(t1 + t2) > 1. No parameters.
//
// Not bit-exact with Gymnasium in one place: at reset Gymnasium takes cos/sin of float32 angles
// with numpy's float32 sin/cos, which is not correctly rounded (up to ~1.5 ulp); we compute them in
// double and round to float32, so the first observation's four trigonometric entries can differ by
// one float32 ulp (the state, and therefore the whole trajectory, is unaffected).

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>

#include "tpg/envs/env.hpp"

namespace tpg {

class Acrobot {
 public:
  static constexpr const char* kId = "Acrobot-v1";
  static constexpr std::uint32_t kMaxEpisodeSteps = 500;

  /// Accepts no parameters; throws std::invalid_argument for any.
  explicit Acrobot(const std::map<std::string, double>& params = {});

  const EnvInfo& info() const { return info_; }
  void reset(std::uint64_t seed, std::span<double> obs);
  /// Reads a.discrete (0, 1 or 2). Never allocates.
  StepResult step(const Action& a, std::span<double> obs);

  /// (theta1, theta2, dtheta1, dtheta2).
  std::span<const double> state() const { return state_; }
  std::uint32_t elapsed_steps() const { return elapsed_; }

 private:
  void observe(std::span<double> obs) const;

  EnvInfo info_;
  std::array<double, 4> state_{};
  std::uint32_t elapsed_ = 0;
};

}  // namespace tpg
