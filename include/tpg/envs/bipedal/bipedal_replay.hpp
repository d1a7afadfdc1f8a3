#pragma once
// Open-loop replay of episodes recorded in the original BipedalWalker-v3 (Gymnasium on pybox2d 2.3):
// the port is stepped with the recorded actions and its hull and joints are compared with the
// recorded ones step by step, to find where the two physics part (issue 12, docs/fidelity.md).
// The data files are written by scripts/make_bipedal_replay_data.py.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace tpg {

class BipedalWalkerBase;

/// One recorded episode (a prefix of it): per step the motor commands sign(a) * float32(80 min(|a|, 1))
/// and the recorded internals after the step.
struct BipedalTraceEpisode {
  std::string run;
  std::uint64_t seed = 0;
  std::uint32_t length = 0;  ///< of the whole recorded episode
  double episode_return = 0.0;
  bool terminated = false;
  std::vector<std::array<float, 4>> commands;  ///< one per step held in the file
  std::vector<float> internals;                ///< steps x BipedalTraces::internal_names.size()
  std::vector<std::uint8_t> contacts;          ///< the observation's foot contacts: bit 0 leg 0, bit 1 leg 1
  std::size_t steps() const { return commands.size(); }
};

struct BipedalTraces {
  /// Among hull_x, hull_y, hull_angle, {hip,knee}{0,1}_{angle,speed}; hull_x and hull_y always first.
  std::vector<std::string> internal_names;
  std::vector<BipedalTraceEpisode> episodes;
};

/// Reads a file written by scripts/make_bipedal_replay_data.py; throws std::runtime_error naming the
/// file and what is wrong.
BipedalTraces read_bipedal_traces(const std::filesystem::path& path);

/// Where an open-loop replay leaves the recording. Steps count from 1 (the first env.step after
/// reset); 0 means "not within the steps compared".
struct BipedalReplayDrift {
  std::uint32_t steps = 0;       ///< steps compared
  std::uint32_t first_1cm = 0;   ///< first step with the hull origin more than 1 cm from the recorded one
  std::uint32_t first_10cm = 0;  ///< ... more than 10 cm
  /// First step where a recorded pose quantity (hull x, y, angle, a joint angle) differs by more than
  /// 1e-3 (m or rad), the quantity that differs most there, and by how much (port - original).
  std::uint32_t first_divergence = 0;
  std::string quantity;
  double difference = 0.0;
  std::array<double, 4> port_joint_angles{};  ///< hip0, knee0, hip1, knee1 at first_divergence
  std::array<double, 4> original_joint_angles{};
  std::uint32_t first_contact_mismatch = 0;  ///< first step whose foot-contact flags differ
};

/// Per-step hook for reports: (step, the env after the step, the recorded internals of the step).
using BipedalReplayHook = std::function<void(std::uint32_t, const BipedalWalkerBase&, std::span<const float>)>;

/// Replays `episode` open loop in a BipedalWalker-v3 built with `env_params` and compares it with the
/// recording over its steps (or the first `max_steps`, if fewer).
BipedalReplayDrift replay_open_loop(const BipedalTraces& traces, const BipedalTraceEpisode& episode,
                                    const std::map<std::string, double>& env_params,
                                    std::uint32_t max_steps = 0xFFFFFFFFu, const BipedalReplayHook& hook = {});

}  // namespace tpg
