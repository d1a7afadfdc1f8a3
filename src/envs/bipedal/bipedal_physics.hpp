#pragma once
// Internal to src/envs/bipedal (not installed): what the environment (bipedal_walker.cpp) and the two
// physics profiles share, behind the env parameter `physics` (BipedalPhysics, docs/fidelity.md):
// * the contact listener of Gymnasium's BipedalWalker-v3 (ContactDetector, spec section 5);
// * WalkerPhysics, one env step's physics for either profile (bipedal_physics.cpp). Profile "2.4.1"
//   is that step alone, plain Box2D 2.4.1 (Debian's libbox2d), with the joints' limits enabled at
//   creation;
// * Physics23, what profiles "2.3" and "2.3.10" add around b2World::Step so that the walker behaves
//   like pybox2d 2.3.10's Box2D 2.3, the original's (bipedal_physics_2_3.cpp).
// Section numbers refer to the bipedal-walker.md spec.

#include <box2d/box2d.h>

#include <array>
#include <cstdint>
#include <vector>

#include "tpg/envs/bipedal/bipedal_walker.hpp"

namespace tpg::bipedal_detail {

constexpr double kFps = 50.0;

/// Physics "2.3", edge-versus-polygon contact (docs/fidelity.md, mechanism 3): called from
/// ContactDetector::PreSolve, replaces 2.4.1's manifold of an edge-polygon contact by 2.3's.
void presolve_edge_manifold_23(b2Contact* contact, const b2Manifold* old);

/// Section 5: hull contact ends the episode; the lower legs' contact flag is a plain boolean set on
/// begin and cleared on end (not a counter, as in the original).
class ContactDetector final : public b2ContactListener {
 public:
  void PreSolve(b2Contact* contact, const b2Manifold* old) override {
    if (edge_manifold_23) presolve_edge_manifold_23(contact, old);
  }
  void BeginContact(b2Contact* contact) override {
    const b2Body* a = contact->GetFixtureA()->GetBody();
    const b2Body* b = contact->GetFixtureB()->GetBody();
    if (a == hull || b == hull) game_over = true;
    for (int k = 0; k < 2; ++k)
      if (a == lower[k] || b == lower[k]) ground_contact[k] = true;
  }
  void EndContact(b2Contact* contact) override {
    const b2Body* a = contact->GetFixtureA()->GetBody();
    const b2Body* b = contact->GetFixtureB()->GetBody();
    for (int k = 0; k < 2; ++k)
      if (a == lower[k] || b == lower[k]) ground_contact[k] = false;
  }
  const b2Body* hull = nullptr;
  std::array<const b2Body*, 2> lower{};
  bool game_over = false;
  std::array<bool, 2> ground_contact{};
  bool edge_manifold_23 = false;  ///< physics "2.3"
};

/// The walker's dynamic parts, in the scene order: bodies hull, upper0, lower0, upper1, lower1;
/// joints hip0, knee0, hip1, knee1.
struct WalkerParts {
  std::array<b2Body*, 5> bodies{};
  std::array<b2RevoluteJoint*, 4> joints{};
};

/// Physics "2.3": the mechanisms by which Box2D 2.3 differs from 2.4.1 where the walker lives,
/// emulated in our own code around b2World::Step (docs/fidelity.md, mechanisms 1 and 2; 3 is
/// presolve_edge_manifold_23; "2.3.10" adds 4, continue_positions_23). Allocates nothing per step: its buffers are reserved at construction.
class Physics23 {
 public:
  Physics23();
  /// After the walker is built in a fresh world, with its joints' limits disabled: remembers the
  /// parts and each joint's limits; every joint starts with its 2.3 limit state inactive.
  void attach(const WalkerParts& parts);
  /// Sets the joints' limits by 2.3's rule and puts the walker's contacts in 2.3's order.
  void before_step();
  /// Physics "2.3.10" (docs/fidelity.md, mechanism 4): after b2World::Step, goes on with the step's
  /// position iterations, at most `more` of them, where 2.4.1 stopped them by its test of when they
  /// are done and 2.3's stricter test would not have. Before after_step: the island is rebuilt from
  /// the contact lists in the order the step saw them.
  void continue_positions_23(int more);
  /// Puts back the contact list nodes that before_step moved.
  void after_step();

 private:
  /// Box2D 2.3's revolute limit state (b2RevoluteJoint::InitVelocityConstraints in 2.3), decided
  /// once per step from the angle at its start.
  enum class LimitState : std::uint8_t { kInactive, kAtLower, kAtUpper, kEqual };
  struct EdgeRecord {
    b2ContactEdge* edge;
    b2Contact* contact;
    b2Body* other;
  };

  /// One body of the island in the position iterations: Box2D's b2Position plus what the
  /// constraints read of the body (zero masses for static bodies).
  struct IslandBody {
    b2Body* body;
    b2Vec2 c;
    float a;
    float inv_mass, inv_i;
    b2Vec2 local_center;
  };
  /// A contact's b2ContactPositionConstraint.
  struct PositionContact {
    std::array<b2Vec2, b2_maxManifoldPoints> local_points;
    b2Vec2 local_normal, local_point;
    std::size_t a, b;  ///< island body indices
    float radius_a, radius_b;
    b2Manifold::Type type;
    int point_count;
  };

  /// Which version's test of a solved joint limit solve_joint_position applies.
  enum class Version : std::uint8_t { k23, k241 };

  void apply_limit_rule();
  void order_contacts();
  void build_island();
  std::size_t island_index(b2Body* body);
  bool solve_contact_positions();
  bool solve_joint_position(std::size_t j, Version v);
  bool solve_positions_once(Version v);

  WalkerParts parts_;
  std::array<float, 5> inv_mass_{}, inv_i_{};  ///< the walker bodies', as b2Body::ResetMassData computes them
  std::vector<IslandBody> island_bodies_, island_saved_;
  std::vector<PositionContact> island_contacts_;
  std::vector<std::size_t> island_joints_;  ///< indices into parts_.joints, in island order
  std::array<std::array<std::size_t, 2>, 4> joint_bodies_{};  ///< island indices of each joint's bodies A, B
  std::vector<b2Body*> island_stack_;
  std::vector<b2Contact*> island_seen_;
  std::array<float, 4> lower_limit_{}, upper_limit_{};
  std::array<LimitState, 4> limit_state_{};
  std::vector<EdgeRecord> edge_records_;
  std::vector<b2ContactEdge*> order_nodes_;
  std::vector<EdgeRecord> order_items_;
};

/// One env step's physics (section 6): wakes the walker, then b2World::Step(1/50, 180, 60), with
/// profile "2.3"'s hooks before and after it, and under "2.3.10" Physics23::continue_positions_23
/// after it.
class WalkerPhysics {
 public:
  explicit WalkerPhysics(BipedalPhysics profile) : profile_(profile) {}
  BipedalPhysics profile() const { return profile_; }
  /// Whether the joints are created with Box2D's own limits enabled ("2.4.1"); under "2.3" the limits
  /// are decided before each step.
  bool native_limits() const { return profile_ == BipedalPhysics::k241; }
  /// Whether Box2D 2.3's edge-polygon manifolds replace 2.4.1's (every profile but "2.4.1").
  bool manifolds_23() const { return profile_ != BipedalPhysics::k241; }
  /// After the walker is built in a fresh world (every reset).
  void attach(const WalkerParts& parts);
  void step(b2World& world);

 private:
  BipedalPhysics profile_;
  WalkerParts parts_;
  Physics23 v23_;
};

}  // namespace tpg::bipedal_detail
