#pragma once
// How a walker walks (issue 33, item 3): figures of one BipedalWalker episode that its return does not
// show, for telling an upright gait from a crouched scoot on the rear shin. Measured after reset and
// after every step from the environment's own state; `tpg eval` and `tpg play` report them, and the
// render strip prints them. Not the thesis's: it reports returns only.

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/params/run_config.hpp"

namespace tpg {

struct BipedalGait {
  std::uint32_t steps = 0;
  /// Mean over the states (reset and every step) of the hull's height above the terrain under its
  /// centre (world units; the terrain's polyline interpolated at the hull's x).
  double hull_height = 0.0;
  /// Mean |hull angle| (radians; 0 = level).
  double hull_angle = 0.0;
  /// Per lower leg (0, 1): the fraction of states with the shin within 20 degrees of horizontal.
  std::array<double, 2> shin_flat{};
  /// Per lower leg: the fraction of states with the shin touching the ground (the observation's
  /// contact flag).
  std::array<double, 2> shin_ground{};
  /// The episode ended in a fall (the -100 of step(): hull contact or x < 0).
  bool fell = false;
  /// Hull x at the end minus at reset (world units).
  double distance = 0.0;
};

/// Accumulates BipedalGait over one episode: reset() after env.reset, step() after every env.step,
/// each with the lower legs' ground contact then (the observation's flags, or the scene's).
class BipedalGaitMeter {
 public:
  void reset(const BipedalWalkerBase& env, std::array<bool, 2> ground_contact);
  void step(const BipedalWalkerBase& env, std::array<bool, 2> ground_contact);
  /// The figures so far.
  BipedalGait result() const;
  /// The lower legs' contact flags of a BipedalWalker observation (values 8 and 13).
  static std::array<bool, 2> contacts_of(std::span<const double> obs);

 private:
  void sample(const BipedalWalkerBase& env, std::array<bool, 2> ground_contact);
  std::uint32_t states_ = 0, steps_ = 0;
  double height_ = 0, angle_ = 0, start_x_ = 0, last_x_ = 0;
  std::array<std::uint32_t, 2> flat_{}, ground_{};
  bool fell_ = false;
};

/// Replays an episode from reset(seed) with its actions (4 per step, as EvalResult::actions records
/// them; episodes are pure functions of seed and actions) and measures its gait. `env` must be
/// BipedalWalker-v3 or BipedalWalkerHardcore-v3 (its params give the physics); observation wrappers
/// do not change the physics and are ignored.
BipedalGait bipedal_gait(const EnvSpec& env, std::uint64_t seed, std::span<const double> actions);

/// Whether `id` is one of the walkers bipedal_gait measures.
bool has_bipedal_gait(const std::string& id);

/// One line for a person: "hull 1.12 above the terrain, |angle| 0.08 rad; shins flat 2 % / 31 % of
/// steps, on the ground 55 % / 61 %; 38.4 m; fell".
std::string gait_text(const BipedalGait& g);

}  // namespace tpg
