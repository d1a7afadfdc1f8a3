// Physics profile "2.3" (env parameter `physics`, the default; docs/fidelity.md, section "BipedalWalker
// physics "2.3""): the walker of gymnasium/envs/box2d/bipedal_walker.py (BipedalWalker-v3) behaving, on
// Debian's Box2D 2.4.1, like the original's pybox2d 2.3.10 (Box2D 2.3). Three mechanisms by which 2.3
// differs where the walker lives, emulated in our own code around b2World::Step: revolute limits
// decided once per step (mechanism 1), a body's contacts in 2.3's order (mechanism 2), and Box2D 2.3's
// edge-polygon manifolds (mechanism 3), the last computed with Box2D 2.3's float operations, in its order.

#include <algorithm>
#include <cfloat>
#include <cstdint>
#include <utility>

#include "bipedal_physics.hpp"

namespace tpg::bipedal_detail {
namespace {

/// Far enough that the open side of a one-sided 2.4.1 limit never acts: its speculative speed bound
/// (far - angle) / dt is about 5e5 rad/s.
constexpr float kFarAngle = 1.0e4f;

/// The terrain creation index + 1 of a contact's terrain fixture (the walker's fixtures carry 0).
std::uintptr_t terrain_index(b2Contact* c) {
  return c->GetFixtureA()->GetUserData().pointer + c->GetFixtureB()->GetUserData().pointer;
}

/// Physics "2.3", edge-versus-polygon contact (docs/fidelity.md, mechanism 3): the manifold Box2D
/// 2.3's b2CollideEdgeAndPolygon gives for a two-sided edge without neighbours (our terrain edges),
/// computed in the edge's frame from the same float operations. Differences from 2.4.1's rewrite:
/// the side of the edge is the polygon centroid's side (2.4.1: the side of larger separation); the
/// polygon axis wins when its separation exceeds 0.98 x the edge's + 0.001 (2.4.1 compares the
/// separations minus the radius); and when a polygon face is the reference, the incident segment
/// runs v1 -> v2 and both clip points carry the same feature id (2.4.1: v2 -> v1, distinct ids),
/// which changes the point order and which stored impulse warm-starts which point.
void edge_polygon_manifold_23(b2Manifold& m, const b2EdgeShape& edge, const b2Transform& xf_edge,
                              const b2PolygonShape& poly, const b2Transform& xf_poly) {
  m.pointCount = 0;
  const b2Transform xf = b2MulT(xf_edge, xf_poly);
  const b2Vec2 centroid = b2Mul(xf, poly.m_centroid);
  const b2Vec2 v1 = edge.m_vertex1, v2 = edge.m_vertex2;
  b2Vec2 along = v2 - v1;
  along.Normalize();
  const b2Vec2 n1(along.y, -along.x);
  const bool front = b2Dot(n1, centroid - v1) >= 0.0f;
  const b2Vec2 normal = front ? n1 : -n1;
  const b2Vec2 limit = -normal;  // 2.3's lower and upper normal limits without neighbouring edges
  const int count = poly.m_count;
  std::array<b2Vec2, b2_maxPolygonVertices> vs, ns;
  for (int i = 0; i < count; ++i) {
    vs[static_cast<std::size_t>(i)] = b2Mul(xf, poly.m_vertices[i]);
    ns[static_cast<std::size_t>(i)] = b2Mul(xf.q, poly.m_normals[i]);
  }
  const float radius = 2.0f * b2_polygonRadius;

  float edge_sep = FLT_MAX;
  for (int i = 0; i < count; ++i) edge_sep = std::min(edge_sep, b2Dot(normal, vs[static_cast<std::size_t>(i)] - v1));
  if (edge_sep > radius) return;

  int face = -1;
  float face_sep = -FLT_MAX;
  for (int i = 0; i < count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const b2Vec2 n = -ns[k];
    const float s = b2Min(b2Dot(n, vs[k] - v1), b2Dot(n, vs[k] - v2));
    if (s > radius) return;  // separated along this face normal
    if (b2Dot(n - limit, normal) < -b2_angularSlop) continue;
    if (s > face_sep) {
      face = i;
      face_sep = s;
    }
  }
  const bool polygon_reference = face >= 0 && face_sep > 0.98f * edge_sep + 0.001f;

  b2ClipVertex incident[2];
  int ref1 = 0, ref2 = 1;
  b2Vec2 rv1, rv2, rnormal;
  if (!polygon_reference) {
    m.type = b2Manifold::e_faceA;
    int best = 0;
    float best_dot = b2Dot(normal, ns[0]);
    for (int i = 1; i < count; ++i) {
      const float d = b2Dot(normal, ns[static_cast<std::size_t>(i)]);
      if (d < best_dot) {
        best_dot = d;
        best = i;
      }
    }
    const int i2 = best + 1 < count ? best + 1 : 0;
    for (int k = 0; k < 2; ++k) {
      const int iv = k == 0 ? best : i2;
      incident[k].v = vs[static_cast<std::size_t>(iv)];
      incident[k].id.cf.indexA = 0;
      incident[k].id.cf.indexB = static_cast<std::uint8_t>(iv);
      incident[k].id.cf.typeA = b2ContactFeature::e_face;
      incident[k].id.cf.typeB = b2ContactFeature::e_vertex;
    }
    if (front) {
      rv1 = v1, rv2 = v2, rnormal = n1;
    } else {
      ref1 = 1, ref2 = 0, rv1 = v2, rv2 = v1, rnormal = -n1;
    }
  } else {
    m.type = b2Manifold::e_faceB;
    for (int k = 0; k < 2; ++k) {
      incident[k].v = k == 0 ? v1 : v2;
      incident[k].id.cf.indexA = 0;
      incident[k].id.cf.indexB = static_cast<std::uint8_t>(face);
      incident[k].id.cf.typeA = b2ContactFeature::e_vertex;
      incident[k].id.cf.typeB = b2ContactFeature::e_face;
    }
    ref1 = face;
    ref2 = face + 1 < count ? face + 1 : 0;
    rv1 = vs[static_cast<std::size_t>(ref1)];
    rv2 = vs[static_cast<std::size_t>(ref2)];
    rnormal = ns[static_cast<std::size_t>(ref1)];
  }
  const b2Vec2 side1(rnormal.y, -rnormal.x);
  const b2Vec2 side2 = -side1;
  b2ClipVertex clip1[2], clip2[2];
  if (b2ClipSegmentToLine(clip1, incident, side1, b2Dot(side1, rv1), ref1) < b2_maxManifoldPoints) return;
  if (b2ClipSegmentToLine(clip2, clip1, side2, b2Dot(side2, rv2), ref2) < b2_maxManifoldPoints) return;
  if (!polygon_reference) {
    m.localNormal = rnormal;
    m.localPoint = rv1;
  } else {
    m.localNormal = poly.m_normals[ref1];
    m.localPoint = poly.m_vertices[ref1];
  }
  int n = 0;
  for (int i = 0; i < b2_maxManifoldPoints; ++i) {
    if (b2Dot(rnormal, clip2[i].v - rv1) > radius) continue;
    b2ManifoldPoint& p = m.points[n++];
    if (!polygon_reference) {
      p.localPoint = b2MulT(xf, clip2[i].v);
      p.id = clip2[i].id;
    } else {
      p.localPoint = clip2[i].v;
      p.id.cf.typeA = clip2[i].id.cf.typeB;
      p.id.cf.typeB = clip2[i].id.cf.typeA;
      p.id.cf.indexA = clip2[i].id.cf.indexB;
      p.id.cf.indexB = clip2[i].id.cf.indexA;
    }
  }
  m.pointCount = n;
}

}  // namespace

/// The stored impulses are matched by feature id as b2Contact::Update does. Where 2.3 finds no point,
/// the contact sits this step out (a manifold cannot be emptied here). The reverse, 2.3 touching
/// where 2.4.1 does not, cannot be reached from a listener (PreSolve is not called then).
void presolve_edge_manifold_23(b2Contact* contact, const b2Manifold* old) {
  const b2Fixture* fa = contact->GetFixtureA();
  const b2Fixture* fb = contact->GetFixtureB();
  if (fa->GetType() != b2Shape::e_edge || fb->GetType() != b2Shape::e_polygon) return;
  b2Manifold m;
  edge_polygon_manifold_23(m, *static_cast<const b2EdgeShape*>(fa->GetShape()), fa->GetBody()->GetTransform(),
                           *static_cast<const b2PolygonShape*>(fb->GetShape()), fb->GetBody()->GetTransform());
  b2Manifold* out = contact->GetManifold();
  if (m.pointCount == 0) {
    for (int i = 0; i < out->pointCount; ++i) out->points[i].normalImpulse = out->points[i].tangentImpulse = 0.0f;
    contact->SetEnabled(false);
    return;
  }
  for (int i = 0; i < m.pointCount; ++i) {
    b2ManifoldPoint& p = m.points[i];
    p.normalImpulse = p.tangentImpulse = 0.0f;
    for (int j = 0; j < old->pointCount; ++j)
      if (old->points[j].id.key == p.id.key) {
        p.normalImpulse = old->points[j].normalImpulse;
        p.tangentImpulse = old->points[j].tangentImpulse;
        break;
      }
  }
  *out = m;
}

Physics23::Physics23() {
  edge_records_.reserve(256);  // no allocation per step
  order_nodes_.reserve(64);
  order_items_.reserve(64);
  island_bodies_.reserve(64);
  island_saved_.reserve(64);
  island_contacts_.reserve(64);
  island_joints_.reserve(8);
  island_stack_.reserve(64);
  island_seen_.reserve(64);
}

void Physics23::attach(const WalkerParts& parts) {
  parts_ = parts;
  for (std::size_t j = 0; j < 4; ++j) {
    lower_limit_[j] = parts.joints[j]->GetLowerLimit();
    upper_limit_[j] = parts.joints[j]->GetUpperLimit();
  }
  limit_state_.fill(LimitState::kInactive);
  // The inverse mass and rotational inertia the solver uses (b2Body's m_invMass, m_invI, which the
  // API does not give), by b2Body::ResetMassData's own operations.
  for (std::size_t i = 0; i < 5; ++i) {
    float mass = 0, inertia = 0;
    b2Vec2 center(0, 0);
    for (const b2Fixture* f = parts.bodies[i]->GetFixtureList(); f; f = f->GetNext()) {
      if (f->GetDensity() == 0.0f) continue;
      b2MassData md;
      f->GetMassData(&md);
      mass += md.mass;
      center += md.mass * md.center;
      inertia += md.I;
    }
    inv_mass_[i] = 0;
    inv_i_[i] = 0;
    if (mass > 0.0f) {
      inv_mass_[i] = 1.0f / mass;
      center *= inv_mass_[i];
    }
    if (inertia > 0.0f && !parts.bodies[i]->IsFixedRotation()) {
      inertia -= mass * b2Dot(center, center);
      inv_i_[i] = 1.0f / inertia;
    }
  }
}

void Physics23::before_step() {
  apply_limit_rule();
  order_contacts();
}

/// Physics "2.3", revolute limits (docs/fidelity.md, mechanism 1). Box2D 2.3 decides at the start
/// of each step, from the joint angle then, whether a limit acts in that step: equal limits if
/// |upper - lower| < 2 b2_angularSlop, at the lower limit if angle <= lower, at the upper if
/// angle >= upper, otherwise inactive, and then neither the velocity nor the position iterations
/// look at it (so a joint inside its limits can overshoot within the step). Its limit impulse is
/// reset when the state changes and warm-starts the next step while it stays. 2.4.1 always treats
/// both limits, speculatively. We reproduce 2.3's rule with 2.4.1's per-step controls: no limit
/// when inactive, only the active side otherwise (the other pushed out of reach); 2.4.1's
/// EnableLimit and SetLimits reset the limit impulses exactly when they change something, that is
/// on a change of state, so a direct lower-to-upper switch resets them as 2.3 does.
void Physics23::apply_limit_rule() {
  for (std::size_t j = 0; j < 4; ++j) {
    b2RevoluteJoint* joint = parts_.joints[j];
    const float lo = lower_limit_[j], hi = upper_limit_[j];
    const float angle = joint->GetJointAngle();
    LimitState s = LimitState::kInactive;
    if (b2Abs(hi - lo) < 2.0f * b2_angularSlop)
      s = LimitState::kEqual;
    else if (angle <= lo)
      s = LimitState::kAtLower;
    else if (angle >= hi)
      s = LimitState::kAtUpper;
    if (s == limit_state_[j]) continue;
    limit_state_[j] = s;
    switch (s) {
      case LimitState::kInactive:
        joint->EnableLimit(false);
        break;
      case LimitState::kAtLower:
        joint->SetLimits(lo, kFarAngle);
        joint->EnableLimit(true);
        break;
      case LimitState::kAtUpper:
        joint->SetLimits(-kFarAngle, hi);
        joint->EnableLimit(true);
        break;
      case LimitState::kEqual:
        joint->SetLimits(lo, hi);
        joint->EnableLimit(true);
        break;
    }
  }
}

/// Box2D 2.3 sorts the broad phase's new pairs by proxy id before it creates their contacts; the
/// terrain's proxies come first, in creation order, so a body's contacts created in one step are
/// listed from the last-created terrain fixture to the first (contacts are prepended). 2.4.1
/// creates them in the order of its tree queries. The solver takes a body's contacts in its list
/// order, and with two feet on two edges each the order changes the result. We permute which
/// contact each of a walker body's list nodes stands for, for the duration of one b2World::Step,
/// and restore the nodes afterwards. Only contacts whose shapes' AABBs overlap now are moved: those
/// cannot be destroyed by the step's broad phase (a destroyed contact unlinks its own node).
void Physics23::order_contacts() {
  edge_records_.clear();
  for (std::size_t i = 0; i < 5; ++i) {
    order_nodes_.clear();
    order_items_.clear();
    for (b2ContactEdge* ce = parts_.bodies[i]->GetContactList(); ce; ce = ce->next) {
      b2Fixture* fa = ce->contact->GetFixtureA();
      b2Fixture* fb = ce->contact->GetFixtureB();
      b2AABB a, c;
      fa->GetShape()->ComputeAABB(&a, fa->GetBody()->GetTransform(), 0);
      fb->GetShape()->ComputeAABB(&c, fb->GetBody()->GetTransform(), 0);
      if (!b2TestOverlap(a, c)) continue;
      order_nodes_.push_back(ce);
      order_items_.push_back({ce, ce->contact, ce->other});
    }
    edge_records_.insert(edge_records_.end(), order_items_.begin(), order_items_.end());
    // A stable insertion sort (a body has a handful of contacts; std::stable_sort may allocate).
    for (std::size_t k = 1; k < order_items_.size(); ++k)
      for (std::size_t m = k;
           m > 0 && terrain_index(order_items_[m - 1].contact) < terrain_index(order_items_[m].contact); --m)
        std::swap(order_items_[m - 1], order_items_[m]);
    for (std::size_t k = 0; k < order_nodes_.size(); ++k) {
      order_nodes_[k]->contact = order_items_[k].contact;
      order_nodes_[k]->other = order_items_[k].other;
    }
  }
}

/// The body's index in the island being built, adding it (with its position and masses) if new.
std::size_t Physics23::island_index(b2Body* body) {
  for (std::size_t i = 0; i < island_bodies_.size(); ++i)
    if (island_bodies_[i].body == body) return i;
  float inv_mass = 0, inv_i = 0;
  for (std::size_t i = 0; i < 5; ++i)
    if (parts_.bodies[i] == body) {
      inv_mass = inv_mass_[i];
      inv_i = inv_i_[i];
    }
  island_bodies_.push_back({body, body->GetWorldCenter(), body->GetAngle(), inv_mass, inv_i, body->GetLocalCenter()});
  return island_bodies_.size() - 1;
}

/// The island the step solved, as b2World::Solve builds it: a depth-first search from the first awake
/// dynamic body of the world's body list through each body's contact list (touching, enabled,
/// non-sensor contacts) and joint list, in their order, not through static bodies. The contacts
/// become b2ContactPositionConstraints (from their manifolds, which PreSolve made 2.3's).
void Physics23::build_island() {
  island_bodies_.clear();
  island_contacts_.clear();
  island_joints_.clear();
  island_stack_.clear();
  island_seen_.clear();
  b2Body* seed = nullptr;
  for (b2Body* b = parts_.bodies[0]->GetWorld()->GetBodyList(); b && !seed; b = b->GetNext())
    if (b->GetType() != b2_staticBody && b->IsAwake() && b->IsEnabled()) seed = b;
  if (!seed) return;
  island_index(seed);
  island_stack_.push_back(seed);
  std::array<bool, 4> joint_seen{};
  while (!island_stack_.empty()) {
    b2Body* b = island_stack_.back();
    island_stack_.pop_back();
    if (b->GetType() == b2_staticBody) continue;
    for (b2ContactEdge* ce = b->GetContactList(); ce; ce = ce->next) {
      b2Contact* c = ce->contact;
      if (std::find(island_seen_.begin(), island_seen_.end(), c) != island_seen_.end()) continue;
      if (!c->IsEnabled() || !c->IsTouching()) continue;
      if (c->GetFixtureA()->IsSensor() || c->GetFixtureB()->IsSensor()) continue;
      island_seen_.push_back(c);
      const std::size_t known = island_bodies_.size();
      const b2Manifold* m = c->GetManifold();
      PositionContact pc{};
      for (int k = 0; k < m->pointCount; ++k) pc.local_points[static_cast<std::size_t>(k)] = m->points[k].localPoint;
      pc.local_normal = m->localNormal;
      pc.local_point = m->localPoint;
      pc.a = island_index(c->GetFixtureA()->GetBody());
      pc.b = island_index(c->GetFixtureB()->GetBody());
      pc.radius_a = c->GetFixtureA()->GetShape()->m_radius;
      pc.radius_b = c->GetFixtureB()->GetShape()->m_radius;
      pc.type = m->type;
      pc.point_count = m->pointCount;
      island_contacts_.push_back(pc);
      if (island_bodies_.size() > known) island_stack_.push_back(ce->other);
    }
    for (b2JointEdge* je = b->GetJointList(); je; je = je->next) {
      std::size_t j = 0;
      while (j < 4 && parts_.joints[j] != je->joint) ++j;
      if (j == 4 || joint_seen[j]) continue;
      joint_seen[j] = true;
      island_joints_.push_back(j);
      const std::size_t known = island_bodies_.size();
      island_index(je->other);
      if (island_bodies_.size() > known) island_stack_.push_back(je->other);
      // Looked up once here, not in every iteration's solve_joint_position.
      joint_bodies_[j] = {island_index(je->joint->GetBodyA()), island_index(je->joint->GetBodyB())};
    }
  }
}

/// One of b2Island::Solve's position iterations: the contacts, then each joint, by version v's test.
bool Physics23::solve_positions_once(Version v) {
  const bool contacts_ok = solve_contact_positions();
  bool joints_ok = true;
  for (std::size_t j : island_joints_) {
    const bool ok = solve_joint_position(j, v);
    joints_ok = joints_ok && ok;
  }
  return contacts_ok && joints_ok;
}

/// Physics "2.3.10", the end of the position iterations (docs/fidelity.md, mechanism 4). Box2D stops a
/// step's position iterations (60 here) once every contact and joint reports itself solved. A
/// revolute joint at a limit is solved in 2.3 once its angle is within b2_angularSlop of the limit
/// (where the limit's correction puts it), in 2.4.1 once the correction left after the slop is
/// within b2_angularSlop, so up to 2 b2_angularSlop past the limit; 2.3 goes on iterating where 2.4.1
/// stops (the recorded knees come to rest exactly at lower - b2_angularSlop, ours short of it). The
/// formulas of an iteration are the same in both (b2ContactSolver::SolvePositionConstraints;
/// b2RevoluteJoint::SolvePositionConstraints but for the test), so where 2.4.1 stopped by its test,
/// the state is 2.3's at that iteration, and 2.3's further iterations can be run here: when one more
/// iteration would find the island solved by 2.4.1's test (it stopped early, rather than running out
/// of iterations) but not by 2.3's, the iterations go on by 2.3's test, at most `more` of them, and
/// the bodies are moved to the result. The velocities are not changed, as in Box2D. Not the same as
/// 2.3: how many iterations 2.4.1 did is not known (so 2.3's cap of 60 in all is `more`, an upper
/// bound), and the step has already moved the fixtures in the broad phase and run its continuous
/// collision from the positions before these iterations, where 2.3 did both after them.
void Physics23::continue_positions_23(int more) {
  build_island();
  if (island_bodies_.empty()) return;
  // Whether 2.4.1's test and 2.3's would find the island solved now, without moving anything.
  island_saved_.assign(island_bodies_.begin(), island_bodies_.end());
  const bool solved_241 = solve_positions_once(Version::k241);
  std::copy(island_saved_.begin(), island_saved_.end(), island_bodies_.begin());
  const bool solved_23 = solve_positions_once(Version::k23);
  std::copy(island_saved_.begin(), island_saved_.end(), island_bodies_.begin());
  if (solved_23 || !solved_241) return;
  for (int i = 0; i < more; ++i)
    if (solve_positions_once(Version::k23)) break;
  for (const IslandBody& ib : island_bodies_) {
    if (ib.body->GetType() == b2_staticBody) continue;
    const b2Rot q(ib.a);
    ib.body->SetTransform(ib.c - b2Mul(q, ib.local_center), ib.a);
  }
}

/// b2ContactSolver::SolvePositionConstraints (Box2D 2.3 and 2.4.1 alike), with
/// b2PositionSolverManifold::Initialize inline.
bool Physics23::solve_contact_positions() {
  float min_separation = 0.0f;
  for (const PositionContact& pc : island_contacts_) {
    IslandBody& A = island_bodies_[pc.a];
    IslandBody& B = island_bodies_[pc.b];
    const float mA = A.inv_mass, iA = A.inv_i, mB = B.inv_mass, iB = B.inv_i;
    b2Vec2 cA = A.c, cB = B.c;
    float aA = A.a, aB = B.a;
    for (int j = 0; j < pc.point_count; ++j) {
      b2Transform xfA, xfB;
      xfA.q.Set(aA);
      xfB.q.Set(aB);
      xfA.p = cA - b2Mul(xfA.q, A.local_center);
      xfB.p = cB - b2Mul(xfB.q, B.local_center);
      b2Vec2 normal, point;
      float separation = 0;
      const b2Vec2 local = pc.local_points[static_cast<std::size_t>(j)];
      switch (pc.type) {
        case b2Manifold::e_circles: {
          const b2Vec2 pointA = b2Mul(xfA, pc.local_point);
          const b2Vec2 pointB = b2Mul(xfB, local);
          normal = pointB - pointA;
          normal.Normalize();
          point = 0.5f * (pointA + pointB);
          separation = b2Dot(pointB - pointA, normal) - pc.radius_a - pc.radius_b;
          break;
        }
        case b2Manifold::e_faceA: {
          normal = b2Mul(xfA.q, pc.local_normal);
          const b2Vec2 plane = b2Mul(xfA, pc.local_point);
          const b2Vec2 clip = b2Mul(xfB, local);
          separation = b2Dot(clip - plane, normal) - pc.radius_a - pc.radius_b;
          point = clip;
          break;
        }
        case b2Manifold::e_faceB: {
          normal = b2Mul(xfB.q, pc.local_normal);
          const b2Vec2 plane = b2Mul(xfB, pc.local_point);
          const b2Vec2 clip = b2Mul(xfA, local);
          separation = b2Dot(clip - plane, normal) - pc.radius_a - pc.radius_b;
          point = clip;
          normal = -normal;
          break;
        }
      }
      const b2Vec2 rA = point - cA;
      const b2Vec2 rB = point - cB;
      min_separation = b2Min(min_separation, separation);
      const float C = b2Clamp(b2_baumgarte * (separation + b2_linearSlop), -b2_maxLinearCorrection, 0.0f);
      const float rnA = b2Cross(rA, normal);
      const float rnB = b2Cross(rB, normal);
      const float K = mA + mB + iA * rnA * rnA + iB * rnB * rnB;
      const float impulse = K > 0.0f ? -C / K : 0.0f;
      const b2Vec2 P = impulse * normal;
      cA -= mA * P;
      aA -= iA * b2Cross(rA, P);
      cB += mB * P;
      aB += iB * b2Cross(rB, P);
    }
    A.c = cA;
    A.a = aA;
    B.c = cB;
    B.a = aB;
  }
  return min_separation >= -3.0f * b2_linearSlop;
}

/// b2RevoluteJoint::SolvePositionConstraints: the limit, then the point constraint. Version k23 is
/// Box2D 2.3's (the limit in the state decided at the step's start, solved within b2_angularSlop of
/// the limit); k241 is 2.4.1's, on the limits the joint has in this step (apply_limit_rule).
bool Physics23::solve_joint_position(std::size_t j, Version v) {
  b2RevoluteJoint* joint = parts_.joints[j];
  IslandBody& A = island_bodies_[joint_bodies_[j][0]];
  IslandBody& B = island_bodies_[joint_bodies_[j][1]];
  b2Vec2 cA = A.c, cB = B.c;
  float aA = A.a, aB = B.a;
  const float mA = A.inv_mass, mB = B.inv_mass, iA = A.inv_i, iB = B.inv_i;
  float angular_error = 0.0f, position_error = 0.0f;
  const bool fixed_rotation = iA + iB == 0.0f;
  float axial_mass = iA + iB;  // 2.3's m_motorMass, 2.4.1's m_axialMass
  if (axial_mass > 0.0f) axial_mass = 1.0f / axial_mass;
  const float angle = aB - aA - joint->GetReferenceAngle();
  if (v == Version::k241 && joint->IsLimitEnabled() && !fixed_rotation) {
    const float lo = joint->GetLowerLimit(), hi = joint->GetUpperLimit();
    float C = 0.0f;
    if (b2Abs(hi - lo) < 2.0f * b2_angularSlop)
      C = b2Clamp(angle - lo, -b2_maxAngularCorrection, b2_maxAngularCorrection);
    else if (angle <= lo)
      C = b2Clamp(angle - lo + b2_angularSlop, -b2_maxAngularCorrection, 0.0f);
    else if (angle >= hi)
      C = b2Clamp(angle - hi - b2_angularSlop, 0.0f, b2_maxAngularCorrection);
    const float limit_impulse = -axial_mass * C;
    aA -= iA * limit_impulse;
    aB += iB * limit_impulse;
    angular_error = b2Abs(C);
  } else if (v == Version::k23 && limit_state_[j] != LimitState::kInactive && !fixed_rotation) {
    float limit_impulse = 0.0f;
    if (limit_state_[j] == LimitState::kEqual) {
      const float C = b2Clamp(angle - lower_limit_[j], -b2_maxAngularCorrection, b2_maxAngularCorrection);
      limit_impulse = -axial_mass * C;
      angular_error = b2Abs(C);
    } else if (limit_state_[j] == LimitState::kAtLower) {
      float C = angle - lower_limit_[j];
      angular_error = -C;
      C = b2Clamp(C + b2_angularSlop, -b2_maxAngularCorrection, 0.0f);
      limit_impulse = -axial_mass * C;
    } else {
      float C = angle - upper_limit_[j];
      angular_error = C;
      C = b2Clamp(C - b2_angularSlop, 0.0f, b2_maxAngularCorrection);
      limit_impulse = -axial_mass * C;
    }
    aA -= iA * limit_impulse;
    aB += iB * limit_impulse;
  }
  {
    const b2Rot qA(aA), qB(aB);
    const b2Vec2 rA = b2Mul(qA, joint->GetLocalAnchorA() - A.local_center);
    const b2Vec2 rB = b2Mul(qB, joint->GetLocalAnchorB() - B.local_center);
    const b2Vec2 C = cB + rB - cA - rA;
    position_error = C.Length();
    b2Mat22 K;
    K.ex.x = mA + mB + iA * rA.y * rA.y + iB * rB.y * rB.y;
    K.ex.y = -iA * rA.x * rA.y - iB * rB.x * rB.y;
    K.ey.x = K.ex.y;
    K.ey.y = mA + mB + iA * rA.x * rA.x + iB * rB.x * rB.x;
    const b2Vec2 impulse = -K.Solve(C);
    cA -= mA * impulse;
    aA -= iA * b2Cross(rA, impulse);
    cB += mB * impulse;
    aB += iB * b2Cross(rB, impulse);
  }
  A.c = cA;
  A.a = aA;
  B.c = cB;
  B.a = aB;
  return position_error <= b2_linearSlop && angular_error <= b2_angularSlop;
}

/// Puts back what order_contacts moved. The moved nodes' contacts survive the step (see above),
/// so the nodes are still there; nodes of contacts destroyed or created in the step were not moved.
void Physics23::after_step() {
  for (const EdgeRecord& r : edge_records_) {
    r.edge->contact = r.contact;
    r.edge->other = r.other;
  }
  edge_records_.clear();
}

}  // namespace tpg::bipedal_detail
