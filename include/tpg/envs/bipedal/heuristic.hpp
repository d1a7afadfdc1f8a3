#pragma once
// The hand-written controller bundled with BipedalWalker (BipedalWalkerHeuristics.step_heuristic in
// gymnasium/envs/box2d/bipedal_walker.py; bipedal-walker.md section 9): a three-state gait machine
// with PD terms on the hip and knee angles. Deterministic, with its own small state.

#include <array>
#include <span>

namespace tpg {

class BipedalHeuristic {
 public:
  enum State : int { kStayOnOneLeg = 1, kPutOtherDown = 2, kPushOff = 3 };

  /// The action for observation `s` (24 values); updates the gait state. Double arithmetic, as the
  /// original under NumPy 1.x, including its one float32 subtraction (see the .cpp).
  std::array<double, 4> operator()(std::span<const double> s);

  int state() const { return state_; }
  int moving_leg() const { return moving_leg_; }
  double supporting_knee_angle() const { return ska_; }

 private:
  int state_ = kStayOnOneLeg;
  int moving_leg_ = 0;
  int supporting_leg_ = 1;
  double ska_ = 0.1;
  bool ska_is_f32_ = false;  // true while ska holds a float32 taken from the observation
};

}  // namespace tpg
