#pragma once
// Reference policies for the five scenarios (issue 5 item 3): simple hand-written controllers that
// read the game state directly (privileged information). They are yardsticks for the simulator's
// rules, not agents: their mean scores over 100 seeds are recorded in docs/fidelity.md next to the
// spec's expected values. Each returns the buttons to hold for the next step.

#include <cstdint>

#include "tpg/envs/vizdoom/scenario.hpp"

namespace tpg::vizdoom {

class DoomGame;

/// Basic: strafe until the Cacodemon is in line (allowing for the coasting distance), then fire.
/// Defend the Center / Defend the Line: turn toward the nearest monster (Defend the Line: imps
/// first, whose fireballs are what kills), fire when the shot would hit it. Health Gathering: walk forward, turning toward
/// the nearest medikit. Take Cover: strafe away from the fireball that will pass closest.
class ScriptedPolicy {
 public:
  /// `frame_skip`: the tics each decision is held (VizdoomEnv::frame_skip()); the aim plans with it.
  explicit ScriptedPolicy(Scenario s, std::uint32_t frame_skip = 4) : scenario_(s), frame_skip_(frame_skip) {}
  /// Buttons (bits of Button) for the next step of `game`.
  std::uint32_t operator()(const DoomGame& game) const;

 private:
  Scenario scenario_;
  std::uint32_t frame_skip_;
};

}  // namespace tpg::vizdoom
