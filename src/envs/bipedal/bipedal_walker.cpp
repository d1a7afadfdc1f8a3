// BipedalWalker-v3 / BipedalWalkerHardcore-v3 on Box2D 2.4.1. Section numbers refer to the
// bipedal-walker.md spec; constants and formulas follow gymnasium/envs/box2d/bipedal_walker.py, with
// Python's operation order kept wherever it changes a double's rounding.

#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/util/step_profile.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cassert>
#include <cfloat>
#include <cmath>
#include <stdexcept>

#include "../classic/classic_common.hpp"
#include "tpg/rng/numpy_random.hpp"

namespace tpg {
namespace {
using classic_detail::to_f32;

// Section 1. Pixel constants are divided by SCALE in double, as Python does.
constexpr double kFps = 50.0;
constexpr double kScale = 30.0;
constexpr double kMotorsTorque = 80.0;
constexpr double kSpeedHip = 4.0;
constexpr double kSpeedKnee = 6.0;
constexpr double kLidarRange = 160.0 / kScale;
constexpr double kInitialRandom = 5.0;
constexpr double kLegDown = -8.0 / kScale;
constexpr double kLegW = 8.0 / kScale;
constexpr double kLegH = 34.0 / kScale;
constexpr double kViewportW = 600.0;
constexpr double kViewportH = 400.0;
constexpr double kTerrainStep = 14.0 / kScale;
constexpr int kTerrainLength = 200;
constexpr double kTerrainHeight = kViewportH / kScale / 4.0;
constexpr int kTerrainGrass = 10;
constexpr int kTerrainStartpad = 20;
constexpr double kFriction = 2.5;
constexpr int kLidarCount = 10;
constexpr std::array<std::array<double, 2>, 5> kHullPoly{{{-30, +9}, {+6, +9}, {+34, +1}, {+34, -8}, {-30, -8}}};
constexpr double kPi = classic_detail::kPi;

enum TerrainState { kGrass = 0, kStump = 1, kStairs = 2, kPit = 3, kStates = 4 };

/// np.sign for the finite doubles used here: sign(0) = 0.
double np_sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }
/// np.clip(np.abs(a), 0, 1).
double clip_abs(double a) { return std::fmin(std::fabs(a), 1.0); }

/// The v3 lidar callback (sections 6 and 8): ignore non-terrain fixtures (-1), otherwise clip the ray
/// at this hit (return the fraction), so the last report is the closest hit. No allocation.
class LidarCallback final : public b2RayCastCallback {
 public:
  float ReportFixture(b2Fixture* fixture, const b2Vec2& point, const b2Vec2& /*normal*/, float fraction) override {
    if ((fixture->GetFilterData().categoryBits & 1) == 0) return -1.0f;
    p2 = point;
    this->fraction = fraction;
    return fraction;
  }
  b2Vec2 p1{0.0f, 0.0f};
  b2Vec2 p2{0.0f, 0.0f};
  float fraction = 1.0f;
};

/// Physics "2.3", edge-versus-polygon contact (docs/fidelity.md, mechanism 2): the manifold Box2D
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

/// Section 5: hull contact ends the episode; the lower legs' contact flag is a plain boolean set on
/// begin and cleared on end (not a counter, as in the original).
class ContactDetector final : public b2ContactListener {
 public:
  /// Physics "2.3": replaces 2.4.1's edge-polygon manifold by 2.3's before the solver sees it, with
  /// the stored impulses matched by feature id as b2Contact::Update does. Where 2.3 finds no point,
  /// the contact sits this step out (a manifold cannot be emptied here). The reverse, 2.3 touching
  /// where 2.4.1 does not, cannot be reached from a listener (PreSolve is not called then).
  void PreSolve(b2Contact* contact, const b2Manifold* old) override {
    if (!edge_manifold_23) return;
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
  bool edge_manifold_23 = false;
};

BipedalPolygon polygon_from(const b2Shape* shape) {
  BipedalPolygon p;
  if (shape->GetType() == b2Shape::e_edge) {
    const auto* e = static_cast<const b2EdgeShape*>(shape);
    p.n = 2;
    p.v[0] = {e->m_vertex1.x, e->m_vertex1.y};
    p.v[1] = {e->m_vertex2.x, e->m_vertex2.y};
  } else if (shape->GetType() == b2Shape::e_polygon) {
    const auto* poly = static_cast<const b2PolygonShape*>(shape);
    p.n = static_cast<std::size_t>(poly->m_count);
    for (std::size_t i = 0; i < p.n; ++i) p.v[i] = {poly->m_vertices[i].x, poly->m_vertices[i].y};
  }
  return p;
}

/// Box2D 2.3's revolute limit state (b2RevoluteJoint::InitVelocityConstraints in 2.3), decided once
/// per step from the angle at its start.
enum class LimitState : std::uint8_t { kInactive, kAtLower, kAtUpper, kEqual };

/// Far enough that the open side of a one-sided 2.4.1 limit never acts: its speculative speed bound
/// (far - angle) / dt is about 5e5 rad/s.
constexpr float kFarAngle = 1.0e4f;

}  // namespace

struct BipedalWalkerBase::Impl {
  std::unique_ptr<b2World> world;
  ContactDetector contacts;
  std::vector<b2Body*> static_bodies;  // creation order
  b2Body* hull = nullptr;
  std::array<b2Body*, 4> legs{};             // upper0, lower0, upper1, lower1
  std::array<b2RevoluteJoint*, 4> joints{};  // hip0, knee0, hip1, knee1
  // Physics "2.3": each joint's limits and its 2.3 limit state (every joint starts inactive).
  BipedalPhysics physics = BipedalPhysics::k23;
  std::array<float, 4> lower_limit{}, upper_limit{};
  std::array<LimitState, 4> limit_state{};
  std::array<LidarCallback, kLidarCount> lidar;
  std::array<double, kLidarCount> lidar_fraction{};

  std::vector<double> terrain_x, terrain_y;
  std::vector<BipedalPolygon> obstacles;
  std::vector<BipedalRngDraw> draws;
  double force_x = 0.0;
  bool has_prev_shaping = false;
  double prev_shaping = 0.0;

  b2Body* body(std::size_t i) const { return i == 0 ? hull : legs.at(i - 1); }

  // Recording wrappers around the numpy generator (section 7), so tests can compare every draw.
  NumpyGenerator rng;
  double uniform(double lo, double hi) {
    const double v = rng.uniform(lo, hi);
    draws.push_back({BipedalRngDraw::Kind::kUniform, lo, hi, v});
    return v;
  }
  std::int64_t integers(std::int64_t lo, std::int64_t hi) {
    const std::int64_t v = rng.integers(lo, hi);
    draws.push_back(
        {BipedalRngDraw::Kind::kIntegers, static_cast<double>(lo), static_cast<double>(hi), static_cast<double>(v)});
    return v;
  }
  double random() {
    const double v = rng.random();
    draws.push_back({BipedalRngDraw::Kind::kRandom, 0.0, 0.0, v});
    return v;
  }

  void add_static_polygon(const std::array<std::array<double, 2>, 4>& pts) {
    b2Vec2 v[4];
    for (int k = 0; k < 4; ++k) v[k].Set(static_cast<float>(pts[k][0]), static_cast<float>(pts[k][1]));
    b2PolygonShape shape;
    shape.Set(v, 4);  // convex hull, same vertex order as 2.3's Set (rightmost-lowest first, CCW)
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.friction = static_cast<float>(kFriction);
    fd.restitution = 0.0f;
    b2BodyDef bd;                                    // static, at the origin
    fd.userData.pointer = static_bodies.size() + 1;  // creation index + 1 (physics "2.3", contact order)
    b2Body* b = world->CreateBody(&bd);
    b->CreateFixture(&fd);
    static_bodies.push_back(b);
    obstacles.push_back(polygon_from(&shape));
  }

  // Section 3, branch by branch.
  void generate_terrain(bool hardcore) {
    int state = kGrass;
    double velocity = 0.0;
    double y = kTerrainHeight;
    std::int64_t counter = kTerrainStartpad;
    bool oneshot = false;
    std::int64_t stair_steps = 0, stair_width = 0, stair_height = 0;
    double original_y = 0.0;
    terrain_x.clear();
    terrain_y.clear();
    for (int i = 0; i < kTerrainLength; ++i) {
      const double x = i * kTerrainStep;
      terrain_x.push_back(x);
      if (state == kGrass && !oneshot) {
        velocity = 0.8 * velocity + 0.01 * np_sign(kTerrainHeight - y);
        if (i > kTerrainStartpad) velocity += uniform(-1, 1) / kScale;
        y += velocity;
      } else if (state == kPit && oneshot) {
        counter = integers(3, 5);
        const std::array<std::array<double, 2>, 4> poly{
            {{x, y}, {x + kTerrainStep, y}, {x + kTerrainStep, y - 4 * kTerrainStep}, {x, y - 4 * kTerrainStep}}};
        add_static_polygon(poly);
        std::array<std::array<double, 2>, 4> shifted = poly;
        for (auto& p : shifted) p[0] = p[0] + kTerrainStep * static_cast<double>(counter);
        add_static_polygon(shifted);
        counter += 2;
        original_y = y;
      } else if (state == kPit && !oneshot) {
        y = original_y;
        if (counter > 1) y -= 4 * kTerrainStep;
      } else if (state == kStump && oneshot) {
        counter = integers(1, 3);
        const double c = static_cast<double>(counter);
        add_static_polygon({{{x, y},
                             {x + c * kTerrainStep, y},
                             {x + c * kTerrainStep, y + c * kTerrainStep},
                             {x, y + c * kTerrainStep}}});
      } else if (state == kStairs && oneshot) {
        stair_height = random() > 0.5 ? 1 : -1;
        stair_width = integers(4, 5);  // range of one: numpy returns 4 and draws nothing (section 3)
        stair_steps = integers(3, 5);
        original_y = y;
        for (std::int64_t s = 0; s < stair_steps; ++s) {
          // Integer products first, then times TERRAIN_STEP, as in the Python expressions.
          const double x0 = x + static_cast<double>(s * stair_width) * kTerrainStep;
          const double x1 = x + static_cast<double>((1 + s) * stair_width) * kTerrainStep;
          const double y0 = y + static_cast<double>(s * stair_height) * kTerrainStep;
          const double y1 = y + static_cast<double>(-1 + s * stair_height) * kTerrainStep;
          add_static_polygon({{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}});
        }
        counter = stair_steps * stair_width;
      } else if (state == kStairs && !oneshot) {
        const std::int64_t s = stair_steps * stair_width - counter - stair_height;
        const double n = static_cast<double>(s) / static_cast<double>(stair_width);  // true division
        y = original_y + (n * static_cast<double>(stair_height)) * kTerrainStep;
      }
      oneshot = false;
      terrain_y.push_back(y);
      counter -= 1;
      if (counter == 0) {
        counter = integers(kTerrainGrass / 2, kTerrainGrass);  // drawn first, even when overwritten
        state = (state == kGrass && hardcore) ? static_cast<int>(integers(1, kStates)) : kGrass;
        oneshot = true;
      }
    }
    // The 199 two-sided terrain edges, each on its own static body at the origin.
    for (int i = 0; i + 1 < kTerrainLength; ++i) {
      b2EdgeShape edge;
      edge.SetTwoSided(b2Vec2(static_cast<float>(terrain_x[i]), static_cast<float>(terrain_y[i])),
                       b2Vec2(static_cast<float>(terrain_x[i + 1]), static_cast<float>(terrain_y[i + 1])));
      b2FixtureDef fd;
      fd.shape = &edge;
      fd.friction = static_cast<float>(kFriction);
      fd.filter.categoryBits = 0x0001;
      fd.userData.pointer = static_bodies.size() + 1;
      b2BodyDef bd;
      b2Body* b = world->CreateBody(&bd);
      b->CreateFixture(&fd);
      static_bodies.push_back(b);
    }
  }

  // Section 3, "clouds matter for the RNG stream": draw exactly what _generate_clouds draws.
  void consume_cloud_draws() {
    for (int c = 0; c < kTerrainLength / 20; ++c) {
      uniform(0, kTerrainLength);
      for (int a = 0; a < 5; ++a) {
        uniform(0, 5 * kTerrainStep);
        uniform(0, 5 * kTerrainStep);
      }
    }
  }

  // Section 2.
  void create_walker() {
    const double init_x = kTerrainStep * kTerrainStartpad / 2;
    const double init_y = kTerrainHeight + 2 * kLegH;

    b2PolygonShape hull_shape;
    b2Vec2 hv[5];
    for (int k = 0; k < 5; ++k)
      hv[k].Set(static_cast<float>(kHullPoly[k][0] / kScale), static_cast<float>(kHullPoly[k][1] / kScale));
    hull_shape.Set(hv, 5);
    b2FixtureDef hull_fd;
    hull_fd.shape = &hull_shape;
    hull_fd.density = 5.0f;
    hull_fd.friction = 0.1f;
    hull_fd.filter.categoryBits = 0x0020;
    hull_fd.filter.maskBits = 0x0001;
    hull_fd.restitution = 0.0f;

    b2BodyDef hull_bd;
    hull_bd.type = b2_dynamicBody;
    hull_bd.position.Set(static_cast<float>(init_x), static_cast<float>(init_y));
    hull = world->CreateBody(&hull_bd);
    hull->CreateFixture(&hull_fd);
    force_x = uniform(-kInitialRandom, kInitialRandom);
    hull->ApplyForceToCenter(b2Vec2(static_cast<float>(force_x), 0.0f), true);

    // Upper legs keep Box2D's default friction 0.2 (the original's fixtureDef does not set it).
    b2PolygonShape upper_shape;
    upper_shape.SetAsBox(static_cast<float>(kLegW / 2), static_cast<float>(kLegH / 2));
    b2PolygonShape lower_shape;
    lower_shape.SetAsBox(static_cast<float>(0.8 * kLegW / 2), static_cast<float>(kLegH / 2));
    auto leg_fd = [](const b2PolygonShape* shape) {
      b2FixtureDef fd;
      fd.shape = shape;
      fd.density = 1.0f;
      fd.restitution = 0.0f;
      fd.filter.categoryBits = 0x0020;
      fd.filter.maskBits = 0x0001;
      return fd;
    };
    const b2FixtureDef upper_fd = leg_fd(&upper_shape);
    const b2FixtureDef lower_fd = leg_fd(&lower_shape);

    for (int side = 0; side < 2; ++side) {
      const double i = side == 0 ? -1.0 : 1.0;
      b2BodyDef ubd;
      ubd.type = b2_dynamicBody;
      // Quirk 2: "- LEG_DOWN" puts the upper leg 16 px too high; the reset step snaps it into place.
      ubd.position.Set(static_cast<float>(init_x), static_cast<float>(init_y - kLegH / 2 - kLegDown));
      ubd.angle = static_cast<float>(i * 0.05);
      b2Body* upper = world->CreateBody(&ubd);
      upper->CreateFixture(&upper_fd);

      b2RevoluteJointDef hip;
      hip.bodyA = hull;
      hip.bodyB = upper;
      hip.localAnchorA.Set(0.0f, static_cast<float>(kLegDown));
      hip.localAnchorB.Set(0.0f, static_cast<float>(kLegH / 2));
      // Quirk 1: pybox2d sets referenceAngle = bodyB.angle - bodyA.angle (from the float angles).
      hip.referenceAngle =
          static_cast<float>(static_cast<double>(upper->GetAngle()) - static_cast<double>(hull->GetAngle()));
      hip.enableMotor = true;
      hip.enableLimit = physics == BipedalPhysics::k241;  // "2.3": decided before each step
      hip.maxMotorTorque = static_cast<float>(kMotorsTorque);
      hip.motorSpeed = static_cast<float>(i);
      hip.lowerAngle = -0.8f;
      hip.upperAngle = 1.1f;
      legs[2 * side] = upper;
      joints[2 * side] = static_cast<b2RevoluteJoint*>(world->CreateJoint(&hip));
      lower_limit[2 * side] = hip.lowerAngle;
      upper_limit[2 * side] = hip.upperAngle;

      b2BodyDef lbd;
      lbd.type = b2_dynamicBody;
      lbd.position.Set(static_cast<float>(init_x), static_cast<float>(init_y - kLegH * 3 / 2 - kLegDown));
      lbd.angle = static_cast<float>(i * 0.05);
      b2Body* lower = world->CreateBody(&lbd);
      lower->CreateFixture(&lower_fd);

      b2RevoluteJointDef knee;
      knee.bodyA = upper;
      knee.bodyB = lower;
      knee.localAnchorA.Set(0.0f, static_cast<float>(-kLegH / 2));
      knee.localAnchorB.Set(0.0f, static_cast<float>(kLegH / 2));
      knee.referenceAngle =
          static_cast<float>(static_cast<double>(lower->GetAngle()) - static_cast<double>(upper->GetAngle()));
      knee.enableMotor = true;
      knee.enableLimit = physics == BipedalPhysics::k241;
      knee.maxMotorTorque = static_cast<float>(kMotorsTorque);
      knee.motorSpeed = 1.0f;
      knee.lowerAngle = -1.6f;
      knee.upperAngle = -0.1f;
      legs[2 * side + 1] = lower;
      joints[2 * side + 1] = static_cast<b2RevoluteJoint*>(world->CreateJoint(&knee));
      lower_limit[2 * side + 1] = knee.lowerAngle;
      upper_limit[2 * side + 1] = knee.upperAngle;
    }
    limit_state.fill(LimitState::kInactive);
    contacts.hull = hull;
    contacts.lower = {legs[1], legs[3]};
    contacts.ground_contact = {false, false};
  }

  // Section 6, motors.
  void apply_action(std::span<const double> a) {
    for (std::size_t k = 0; k < 4; ++k) {
      const double speed = (k % 2 == 0) ? kSpeedHip : kSpeedKnee;
      joints[k]->SetMotorSpeed(static_cast<float>(speed * np_sign(a[k])));
      joints[k]->SetMaxMotorTorque(static_cast<float>(kMotorsTorque * clip_abs(a[k])));
    }
  }

  // Section 6, lidar, observation, reward and termination after the world step.
  /// sin(ang) * LIDAR_RANGE and cos(ang) * LIDAR_RANGE of each ray.
  struct LidarOffsets {
    std::array<double, kLidarCount> dx{}, dy{};
    LidarOffsets() {
      for (int i = 0; i < kLidarCount; ++i) {
        // math.sin(1.5 * i / 10.0) in the original: keep that expression (not 0.15 * i) for the rounding.
        const double ang = 1.5 * i / 10.0;
        dx[static_cast<std::size_t>(i)] = std::sin(ang) * kLidarRange;
        dy[static_cast<std::size_t>(i)] = std::cos(ang) * kLidarRange;
      }
    }
  };

  StepResult finish(std::span<const double> a, std::span<double> obs) {
    assert(obs.size() == kObsDim);
    const b2Vec2 pos = hull->GetPosition();
    const double px = pos.x;
    const double py = pos.y;
    // The rays' offsets are the same every step: sin/cos computed once (the same doubles, so the
    // endpoints are bit-identical to computing them here, as the original does every step).
    static const LidarOffsets offsets;
    for (std::size_t i = 0; i < kLidarCount; ++i) {
      LidarCallback& l = lidar[i];
      l.fraction = 1.0f;
      l.p1 = pos;
      l.p2.Set(static_cast<float>(px + offsets.dx[i]), static_cast<float>(py - offsets.dy[i]));
      world->RayCast(&l, l.p1, l.p2);
    }
    const b2Vec2 vel = hull->GetLinearVelocity();
    const double hull_angle = hull->GetAngle();
    obs[0] = to_f32(hull_angle);
    obs[1] = to_f32(2.0 * static_cast<double>(hull->GetAngularVelocity()) / kFps);
    obs[2] = to_f32(0.3 * static_cast<double>(vel.x) * (kViewportW / kScale) / kFps);
    obs[3] = to_f32(0.3 * static_cast<double>(vel.y) * (kViewportH / kScale) / kFps);
    for (std::size_t side = 0; side < 2; ++side) {
      const b2RevoluteJoint* hip = joints[2 * side];
      const b2RevoluteJoint* knee = joints[2 * side + 1];
      const std::size_t o = 4 + 5 * side;
      obs[o + 0] = to_f32(hip->GetJointAngle());
      obs[o + 1] = to_f32(static_cast<double>(hip->GetJointSpeed()) / kSpeedHip);
      obs[o + 2] = to_f32(static_cast<double>(knee->GetJointAngle()) + 1.0);
      obs[o + 3] = to_f32(static_cast<double>(knee->GetJointSpeed()) / kSpeedKnee);
      obs[o + 4] = contacts.ground_contact[side] ? 1.0 : 0.0;
    }
    for (std::size_t i = 0; i < kLidarCount; ++i) {
      lidar_fraction[i] = lidar[i].fraction;
      obs[14 + i] = lidar_fraction[i];
    }

    StepResult r;
    double shaping = 130 * px / kScale;
    shaping -= 5.0 * std::fabs(hull_angle);
    double reward = has_prev_shaping ? shaping - prev_shaping : 0.0;
    prev_shaping = shaping;
    has_prev_shaping = true;
    for (std::size_t k = 0; k < 4; ++k) reward -= 0.00035 * kMotorsTorque * clip_abs(a[k]);
    if (contacts.game_over || px < 0) {
      reward = -100;
      r.terminated = true;
    }
    if (px > (kTerrainLength - kTerrainGrass) * kTerrainStep) r.terminated = true;
    r.reward = reward;
    return r;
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
  void apply_limit_rule_23() {
    for (std::size_t j = 0; j < 4; ++j) {
      b2RevoluteJoint* joint = joints[j];
      const float lo = lower_limit[j], hi = upper_limit[j];
      const float angle = joint->GetJointAngle();
      LimitState s = LimitState::kInactive;
      if (b2Abs(hi - lo) < 2.0f * b2_angularSlop)
        s = LimitState::kEqual;
      else if (angle <= lo)
        s = LimitState::kAtLower;
      else if (angle >= hi)
        s = LimitState::kAtUpper;
      if (s == limit_state[j]) continue;
      limit_state[j] = s;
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

  // Physics "2.3", contact order (mechanism 3): the walker bodies' contact lists, permuted for one step.
  struct EdgeRecord {
    b2ContactEdge* edge;
    b2Contact* contact;
    b2Body* other;
  };
  std::vector<EdgeRecord> edge_records;
  std::vector<b2ContactEdge*> order_nodes;
  std::vector<EdgeRecord> order_items;

  static std::uintptr_t terrain_index(b2Contact* c) {
    return c->GetFixtureA()->GetUserData().pointer + c->GetFixtureB()->GetUserData().pointer;
  }

  /// Box2D 2.3 sorts the broad phase's new pairs by proxy id before it creates their contacts; the
  /// terrain's proxies come first, in creation order, so a body's contacts created in one step are
  /// listed from the last-created terrain fixture to the first (contacts are prepended). 2.4.1
  /// creates them in the order of its tree queries. The solver takes a body's contacts in its list
  /// order, and with two feet on two edges each the order changes the result. We permute which
  /// contact each of a walker body's list nodes stands for, for the duration of one b2World::Step,
  /// and restore the nodes afterwards. Only contacts whose shapes' AABBs overlap now are moved: those
  /// cannot be destroyed by the step's broad phase (a destroyed contact unlinks its own node).
  void order_contacts_23() {
    edge_records.clear();
    for (std::size_t i = 0; i < 5; ++i) {
      order_nodes.clear();
      order_items.clear();
      for (b2ContactEdge* ce = body(i)->GetContactList(); ce; ce = ce->next) {
        b2Fixture* fa = ce->contact->GetFixtureA();
        b2Fixture* fb = ce->contact->GetFixtureB();
        b2AABB a, c;
        fa->GetShape()->ComputeAABB(&a, fa->GetBody()->GetTransform(), 0);
        fb->GetShape()->ComputeAABB(&c, fb->GetBody()->GetTransform(), 0);
        if (!b2TestOverlap(a, c)) continue;
        order_nodes.push_back(ce);
        order_items.push_back({ce, ce->contact, ce->other});
      }
      edge_records.insert(edge_records.end(), order_items.begin(), order_items.end());
      // A stable insertion sort (a body has a handful of contacts; std::stable_sort may allocate).
      for (std::size_t k = 1; k < order_items.size(); ++k)
        for (std::size_t m = k;
             m > 0 && terrain_index(order_items[m - 1].contact) < terrain_index(order_items[m].contact); --m)
          std::swap(order_items[m - 1], order_items[m]);
      for (std::size_t k = 0; k < order_nodes.size(); ++k) {
        order_nodes[k]->contact = order_items[k].contact;
        order_nodes[k]->other = order_items[k].other;
      }
    }
  }

  /// Puts back what order_contacts_23 moved. The moved nodes' contacts survive the step (see above),
  /// so the nodes are still there; nodes of contacts destroyed or created in the step were not moved.
  void restore_contact_order() {
    for (const EdgeRecord& r : edge_records) {
      r.edge->contact = r.contact;
      r.edge->other = r.other;
    }
    edge_records.clear();
  }

  /// Section 6, physics. Before the step, wake every sleeping body: 2.3's motor setters woke both
  /// bodies on every call, 2.4.1's only when the value changes (section 10, item 4).
  void physics_step() {
    for (std::size_t i = 0; i < 5; ++i)
      if (!body(i)->IsAwake()) body(i)->SetAwake(true);
    const bool v23 = physics == BipedalPhysics::k23;
    if (v23) {
      apply_limit_rule_23();
      order_contacts_23();
    }
    // Timed only when a benchmark switches step_profile on (one predictable branch otherwise).
    if (step_profile::on()) {
      const std::uint64_t t0 = step_profile::now_ns();
      world->Step(static_cast<float>(1.0 / kFps), 6 * 30, 2 * 30);
      step_profile::pending_physics_ns += step_profile::now_ns() - t0;
      if (v23) restore_contact_order();
      return;
    }
    world->Step(static_cast<float>(1.0 / kFps), 6 * 30, 2 * 30);
    if (v23) restore_contact_order();
  }
};

BipedalWalkerBase::BipedalWalkerBase(const char* id, bool hardcore, std::uint32_t max_episode_steps,
                                     const std::map<std::string, double>& params)
    : hardcore_(hardcore), impl_(std::make_unique<Impl>()) {
  classic_detail::check_params(id, params, {"physics"});
  if (const auto it = params.find("physics"); it != params.end()) {
    if (it->second == kBipedalPhysics23)
      physics_ = BipedalPhysics::k23;
    else if (it->second == kBipedalPhysics241)
      physics_ = BipedalPhysics::k241;
    else
      throw std::invalid_argument(std::string(id) +
                                  ": parameter 'physics' is \"2.3\" or \"2.4.1\" (codes 23, 241), not " +
                                  std::to_string(it->second));
  }
  impl_->physics = physics_;
  info_.id = id;
  // Section 6, spaces (float32 bounds).
  const double pi = to_f32(kPi);
  const std::array<double, 14> high{pi, 5, 5, 5, pi, 5, pi, 5, 5, pi, 5, pi, 5, 5};
  info_.observation.dim = kObsDim;
  info_.observation.low.assign(kObsDim, -1.0);
  info_.observation.high.assign(kObsDim, 1.0);
  for (std::size_t k = 0; k < high.size(); ++k) {
    info_.observation.high[k] = high[k];
    info_.observation.low[k] = (k == 8 || k == 13) ? -0.0 : -high[k];
  }
  info_.action = ActionSpace::box(std::vector<double>(kActionDim, -1.0), std::vector<double>(kActionDim, 1.0));
  info_.max_episode_steps = max_episode_steps;
  impl_->draws.reserve(512);
  impl_->terrain_x.reserve(kTerrainLength);
  impl_->terrain_y.reserve(kTerrainLength);
  impl_->static_bodies.reserve(512);
  impl_->edge_records.reserve(256);  // physics "2.3": no allocation per step
  impl_->order_nodes.reserve(64);
  impl_->order_items.reserve(64);
}

BipedalWalkerBase::~BipedalWalkerBase() = default;
BipedalWalkerBase::BipedalWalkerBase(BipedalWalkerBase&&) noexcept = default;
BipedalWalkerBase& BipedalWalkerBase::operator=(BipedalWalkerBase&&) noexcept = default;

void BipedalWalkerBase::reset(std::uint64_t seed, std::span<double> obs) {
  Impl& m = *impl_;
  m.rng = NumpyGenerator(seed);
  m.draws.clear();
  m.static_bodies.clear();
  m.obstacles.clear();
  m.world = std::make_unique<b2World>(b2Vec2(0.0f, -10.0f));  // fresh world (section 11.1)
  m.contacts = ContactDetector{};
  m.contacts.edge_manifold_23 = physics_ == BipedalPhysics::k23;
  m.world->SetContactListener(&m.contacts);
  m.has_prev_shaping = false;
  m.prev_shaping = 0.0;
  m.generate_terrain(hardcore_);
  m.consume_cloud_draws();
  m.create_walker();
  elapsed_ = 0;
  // Section 4.6: the observation of step([0, 0, 0, 0]), not counted by the time limit.
  static constexpr std::array<double, 4> kZero{};
  m.apply_action(kZero);
  m.physics_step();
  m.finish(kZero, obs);
}

StepResult BipedalWalkerBase::step(const Action& a, std::span<double> obs) {
  assert(a.continuous.size() == kActionDim);
  Impl& m = *impl_;
  m.apply_action(a.continuous);
  m.physics_step();
  StepResult r = m.finish(a.continuous, obs);
  r.truncated = ++elapsed_ >= info_.max_episode_steps;
  return r;
}

void BipedalWalkerBase::physics_step_only(std::span<const double> action) {
  impl_->apply_action(action);
  impl_->physics_step();
}

std::span<const double> BipedalWalkerBase::terrain_x() const { return impl_->terrain_x; }
std::span<const double> BipedalWalkerBase::terrain_y() const { return impl_->terrain_y; }
std::span<const BipedalRngDraw> BipedalWalkerBase::rng_draws() const { return impl_->draws; }
double BipedalWalkerBase::initial_force_x() const { return impl_->force_x; }
bool BipedalWalkerBase::game_over() const { return impl_->contacts.game_over; }

std::vector<BipedalStaticFixture> BipedalWalkerBase::static_fixtures() const {
  std::vector<BipedalStaticFixture> out;
  for (const b2Body* b : impl_->static_bodies) {
    for (const b2Fixture* f = b->GetFixtureList(); f; f = f->GetNext()) {
      BipedalStaticFixture s;
      s.edge = f->GetShape()->GetType() == b2Shape::e_edge;
      s.vertices = polygon_from(f->GetShape());
      s.friction = f->GetFriction();
      s.category_bits = f->GetFilterData().categoryBits;
      s.mask_bits = f->GetFilterData().maskBits;
      out.push_back(s);
    }
  }
  return out;
}

BipedalMassData BipedalWalkerBase::mass_data(std::size_t i) const {
  const b2Body* b = impl_->body(i);
  return {b->GetMass(), b->GetInertia(), b->GetLocalCenter().x, b->GetLocalCenter().y};
}

BipedalBodyState BipedalWalkerBase::body_state(std::size_t i) const {
  const b2Body* b = impl_->body(i);
  return {b->GetPosition().x,       b->GetPosition().y,      b->GetAngle(), b->GetLinearVelocity().x,
          b->GetLinearVelocity().y, b->GetAngularVelocity(), b->IsAwake()};
}

double BipedalWalkerBase::progress() const { return impl_->body(0)->GetPosition().x; }
bool BipedalWalkerBase::fallen() const { return impl_->contacts.game_over || progress() < 0; }

std::array<double, 2> BipedalWalkerBase::joint_state(std::size_t j) const {
  const b2RevoluteJoint* joint = impl_->joints.at(j);
  return {joint->GetJointAngle(), joint->GetJointSpeed()};
}

std::span<const double> BipedalWalkerBase::lidar_fractions() const { return impl_->lidar_fraction; }

BipedalScene BipedalWalkerBase::scene() const {
  const Impl& m = *impl_;
  BipedalScene s;
  s.terrain_x = m.terrain_x;
  s.terrain_y = m.terrain_y;
  s.obstacles = m.obstacles;
  for (std::size_t i = 0; i < 5; ++i) {
    s.body_shapes[i] = polygon_from(m.body(i)->GetFixtureList()->GetShape());
    s.bodies[i] = body_state(i);
  }
  for (std::size_t i = 0; i < kLidarCount; ++i) {
    s.lidar_from[i] = {m.lidar[i].p1.x, m.lidar[i].p1.y};
    s.lidar_to[i] = {m.lidar[i].p2.x, m.lidar[i].p2.y};
    s.lidar_fraction[i] = m.lidar[i].fraction;
  }
  s.ground_contact = m.contacts.ground_contact;
  s.game_over = m.contacts.game_over;
  return s;
}

StepResult BipedalWalkerBase::observe_synced(const std::array<BipedalBodyState, 5>& bodies,
                                             std::array<bool, 2> ground_contact, std::span<const double> action,
                                             std::span<double> obs) {
  Impl& m = *impl_;
  for (std::size_t i = 0; i < 5; ++i) {
    b2Body* b = m.body(i);
    const BipedalBodyState& st = bodies[i];
    b->SetTransform(b2Vec2(static_cast<float>(st.x), static_cast<float>(st.y)), static_cast<float>(st.angle));
    b->SetLinearVelocity(b2Vec2(static_cast<float>(st.vx), static_cast<float>(st.vy)));
    b->SetAngularVelocity(static_cast<float>(st.omega));
  }
  m.contacts.ground_contact = ground_contact;
  return m.finish(action, obs);
}

}  // namespace tpg
