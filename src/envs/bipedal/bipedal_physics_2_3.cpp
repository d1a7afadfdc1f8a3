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
}

void Physics23::attach(const WalkerParts& parts) {
  parts_ = parts;
  for (std::size_t j = 0; j < 4; ++j) {
    lower_limit_[j] = parts.joints[j]->GetLowerLimit();
    upper_limit_[j] = parts.joints[j]->GetUpperLimit();
  }
  limit_state_.fill(LimitState::kInactive);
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
