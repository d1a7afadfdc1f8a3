// The walker's physics step, shared by both profiles of the env parameter `physics`: the step of
// gymnasium/envs/box2d/bipedal_walker.py (BipedalWalker-v3, spec section 6) on Debian's Box2D 2.4.1.
// Profile "2.4.1" is this file alone: Box2D 2.4.1's b2World::Step as it is, with the joints' limits
// enabled at creation. Profile "2.3" adds the hooks of bipedal_physics_2_3.cpp before and after the
// Step, so that the walker behaves like the original's pybox2d 2.3.10 (Box2D 2.3); profile "2.3.10"
// adds to those the end of 2.3's position iterations (mechanism 4).

#include "bipedal_physics.hpp"

#include "tpg/util/step_profile.hpp"

namespace tpg::bipedal_detail {

void WalkerPhysics::attach(const WalkerParts& parts) {
  parts_ = parts;
  if (profile_ != BipedalPhysics::k241) v23_.attach(parts);
}

/// Before the step, wake every sleeping body: 2.3's motor setters woke both bodies on every call,
/// 2.4.1's only when the value changes (section 10, item 4). Both profiles do this.
void WalkerPhysics::step(b2World& world) {
  for (b2Body* b : parts_.bodies)
    if (!b->IsAwake()) b->SetAwake(true);
  const bool v23 = profile_ != BipedalPhysics::k241;
  if (v23) v23_.before_step();
  // Timed only when a benchmark switches step_profile on (one predictable branch otherwise).
  const bool timed = step_profile::on();
  const std::uint64_t t0 = timed ? step_profile::now_ns() : 0;
  constexpr int kPositionIterations = 2 * 30;
  world.Step(static_cast<float>(1.0 / kFps), 6 * 30, kPositionIterations);
  // 2.4.1 has done at least one of the step's iterations, so 2.3 would do at most this many more.
  if (profile_ == BipedalPhysics::k2310) v23_.continue_positions_23(kPositionIterations - 1);
  if (timed) step_profile::pending_physics_ns += step_profile::now_ns() - t0;
  if (v23) v23_.after_step();
}

}  // namespace tpg::bipedal_detail
