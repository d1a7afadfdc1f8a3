#pragma once
// MountainCarContinuous-v0, as gymnasium/envs/classic_control/continuous_mountain_car.py
// (goal_velocity = 0) under gymnasium.make's TimeLimit(max_episode_steps=999).
//
// State (position, velocity). Gymnasium keeps it as float64 right after reset
// (np.array([uniform(-0.6, -0.4), 0])) and stores it as float32 after every step
// (np.array([position, velocity], dtype=np.float32)); we round at the same places, so steps after the
// first start from float32 values. Observation: the state rounded to float32. Action: Box([-1], [1]),
// the force is the action clipped to [-1, 1]; the reward is -0.1 * action^2 computed on the action as
// given (unclipped, as in Gymnasium), plus 100 on the step that reaches position >= 0.45 with
// velocity >= 0 (which terminates). No parameters.
//
// Arithmetic follows numpy 1.x scalar promotion, under which every step operation on the float32
// state is carried out in float64. Under numpy 2 (NEP 50 promotion) Gymnasium instead computes
// `3 * position` in float32 on every step after the first, adds a clipped (Python float) velocity to
// a float32 position in float32, and compares float32 positions with float32(0.6) and float32(0.45);
// trajectories then differ from ours in the last float32 bits.

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>

#include "tpg/envs/env.hpp"

namespace tpg {

class MountainCarContinuous {
 public:
  static constexpr const char* kId = "MountainCarContinuous-v0";
  static constexpr std::uint32_t kMaxEpisodeSteps = 999;

  /// Accepts no parameters; throws std::invalid_argument for any.
  explicit MountainCarContinuous(const std::map<std::string, double>& params = {});

  const EnvInfo& info() const { return info_; }
  void reset(std::uint64_t seed, std::span<double> obs);
  /// Reads a.continuous[0]. Never allocates.
  StepResult step(const Action& a, std::span<double> obs);

  /// (position, velocity).
  std::span<const double> state() const { return state_; }
  std::uint32_t elapsed_steps() const { return elapsed_; }

 private:
  void observe(std::span<double> obs) const;

  EnvInfo info_;
  std::array<double, 2> state_{};
  std::uint32_t elapsed_ = 0;
};

}  // namespace tpg
