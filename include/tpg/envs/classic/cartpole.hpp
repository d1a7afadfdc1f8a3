#pragma once
// CartPole-v1, as gymnasium/envs/classic_control/cartpole.py (Gymnasium 1.x, default
// sutton_barto_reward=False) under gymnasium.make's TimeLimit(max_episode_steps=500).
//
// State (x, x_dot, theta, theta_dot) is float64 as in Gymnasium; observations are the state rounded
// to float32 (Gymnasium returns np.array(state, dtype=np.float32)). Action: Discrete(2), 0 pushes
// left, 1 pushes right. Reward 1 on every step including the terminating one; 0 on steps taken after
// termination (Gymnasium's steps_beyond_terminated branch). No parameters.
//
// Gymnasium 0.29 computed the same equations with math.cos and `theta_dot ** 2` / `costheta ** 2`
// (C pow); 1.x uses np.cos and np.square (x * x). We follow 1.x: where glibc's pow(x, 2) is not the
// correctly rounded x * x (about 1 square in 1000) a 0.29 trajectory differs in the last bit.

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>

#include "tpg/envs/env.hpp"

namespace tpg {

class CartPole {
 public:
  static constexpr const char* kId = "CartPole-v1";
  static constexpr std::uint32_t kMaxEpisodeSteps = 500;

  /// Accepts no parameters; throws std::invalid_argument for any.
  explicit CartPole(const std::map<std::string, double>& params = {});

  const EnvInfo& info() const { return info_; }
  /// np_random = Generator(PCG64(SeedSequence(seed))); state = uniform(-0.05, 0.05, size=4).
  void reset(std::uint64_t seed, std::span<double> obs);
  /// Reads a.discrete (0 or 1). Never allocates.
  StepResult step(const Action& a, std::span<double> obs);

  /// The float64 state (x, x_dot, theta, theta_dot).
  std::span<const double> state() const { return state_; }
  std::uint32_t elapsed_steps() const { return elapsed_; }

 private:
  void observe(std::span<double> obs) const;

  EnvInfo info_;
  std::array<double, 4> state_{};
  std::uint32_t elapsed_ = 0;
  bool fell_ = false;  // Gymnasium: steps_beyond_terminated is not None
};

}  // namespace tpg
