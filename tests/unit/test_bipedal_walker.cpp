// BipedalWalker-v3 / BipedalWalkerHardcore-v3 against golden data recorded from Gymnasium's env on
// pybox2d 2.3.10 (tests/data/bipedal/golden_*_subset.json, extracted by
// tests/reference/extract_bipedal_golden.py; the spec is bipedal-walker.md).
//
// Exact (bit for bit): RNG draws, initial force, terrain, static fixtures, masses and inertias, and the
// lidar/observation/reward assembly when the five bodies are set to the recorded states. With
// tolerance: everything that runs Box2D's solver, since 2.4.1 differs from 2.3 (spec section 10).
// The tests that pin figures of the port's plain Box2D 2.4.1 physics (measured before issue 12 made
// physics = "2.3" the default) build it with physics = "2.4.1"; the "2.3" emulation has tests of its
// own below and in test_bipedal_replay.cpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/envs/bipedal/heuristic.hpp"

namespace {

using nlohmann::json;

static_assert(tpg::Environment<tpg::BipedalWalker>);
static_assert(tpg::Environment<tpg::BipedalWalkerHardcore>);

const json& golden(bool hardcore) {
  static const auto load = [](const char* name) {
    const std::string path = std::string(TPG_TEST_DATA_DIR) + "/bipedal/" + name;
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    return json::parse(in);
  };
  static const json normal = load("golden_normal_subset.json");
  static const json hard = load("golden_hardcore_subset.json");
  return hardcore ? hard : normal;
}

std::unique_ptr<tpg::BipedalWalkerBase> make(bool hardcore, double physics = tpg::kBipedalPhysics241) {
  const std::map<std::string, double> params{{"physics", physics}};
  if (hardcore) return std::make_unique<tpg::BipedalWalkerHardcore>(params);
  return std::make_unique<tpg::BipedalWalker>(params);
}

struct Case {
  bool hardcore;
  int seed;
};
std::string name(const Case& c) {
  return std::string(c.hardcore ? "hardcore" : "normal") + " seed " + std::to_string(c.seed);
}
const std::vector<Case> kCases{{false, 0}, {false, 1}, {false, 2}, {true, 0}, {true, 1}, {true, 2}};

const json& seed_data(const Case& c) { return golden(c.hardcore).at("seeds").at(std::to_string(c.seed)); }

tpg::BipedalBodyState body_from(const json& b) {
  // traceA layout: [x, y, angle, vx, vy, omega, awake]
  return {b[0].get<double>(), b[1].get<double>(), b[2].get<double>(),       b[3].get<double>(),
          b[4].get<double>(), b[5].get<double>(), b[6].get<double>() != 0.0};
}

tpg::BipedalBodyState body_from_reset(const json& b) {
  return {b.at("position")[0],       b.at("position")[1],     b.at("angle"), b.at("linearVelocity")[0],
          b.at("linearVelocity")[1], b.at("angularVelocity"), true};
}

// (1) Every RNG draw, the initial force, the terrain and the static bodies in creation order.
TEST(BipedalWalker, RngTerrainAndStaticBodiesMatchExactly) {
  std::vector<double> obs(24);
  for (const Case& c : kCases) {
    SCOPED_TRACE(name(c));
    const json& g = seed_data(c);
    auto env = make(c.hardcore);
    env->reset(static_cast<std::uint64_t>(c.seed), obs);

    const auto draws = env->rng_draws();
    const json& gd = g.at("rng_draws");
    ASSERT_EQ(draws.size(), gd.size());
    for (std::size_t i = 0; i < draws.size(); ++i) {
      const json& d = gd[i];
      const std::string kind = d[0];
      SCOPED_TRACE("draw " + std::to_string(i) + " " + kind);
      if (kind == "random") {
        EXPECT_EQ(draws[i].kind, tpg::BipedalRngDraw::Kind::kRandom);
        EXPECT_EQ(draws[i].value, d[1].get<double>());
      } else {
        EXPECT_EQ(draws[i].kind,
                  kind == "uniform" ? tpg::BipedalRngDraw::Kind::kUniform : tpg::BipedalRngDraw::Kind::kIntegers);
        EXPECT_EQ(draws[i].lo, d[1].get<double>());
        EXPECT_EQ(draws[i].hi, d[2].get<double>());
        EXPECT_EQ(draws[i].value, d[3].get<double>());
      }
    }
    EXPECT_EQ(env->initial_force_x(), g.at("initial_force_x").get<double>());

    const auto tx = env->terrain_x();
    const auto ty = env->terrain_y();
    ASSERT_EQ(tx.size(), 200u);
    ASSERT_EQ(ty.size(), 200u);
    for (std::size_t i = 0; i < 200; ++i) {
      EXPECT_EQ(tx[i], g.at("terrain_x")[i].get<double>()) << "terrain_x " << i;
      EXPECT_EQ(ty[i], g.at("terrain_y")[i].get<double>()) << "terrain_y " << i;
    }

    const auto fixtures = env->static_fixtures();
    const json& gs = g.at("static_bodies_in_creation_order");
    ASSERT_EQ(fixtures.size(), gs.size());
    for (std::size_t i = 0; i < fixtures.size(); ++i) {
      SCOPED_TRACE("static body " + std::to_string(i));
      const json& s = gs[i];
      EXPECT_EQ(fixtures[i].edge, s.at("type") == "b2EdgeShape");
      ASSERT_EQ(fixtures[i].vertices.n, s.at("vertices").size());
      for (std::size_t k = 0; k < fixtures[i].vertices.n; ++k) {
        EXPECT_EQ(fixtures[i].vertices.v[k].x, s.at("vertices")[k][0].get<double>());
        EXPECT_EQ(fixtures[i].vertices.v[k].y, s.at("vertices")[k][1].get<double>());
      }
      EXPECT_EQ(fixtures[i].friction, s.at("friction").get<double>());
      EXPECT_EQ(fixtures[i].category_bits, s.at("categoryBits").get<int>());
      EXPECT_EQ(fixtures[i].mask_bits, s.at("maskBits").get<int>());
    }
  }
}

// (2) Masses, inertias about the origin and centres of mass. Same shapes and densities, but 2.4.1's
// b2PolygonShape::ComputeMass fans its triangles from the first vertex where 2.3 fanned them from the
// origin, so the float sums round differently: equal to a few float ulps (relative 1e-6, and 1e-6 m
// for the centre, which is 0 for the boxes in 2.3 and ~1e-8 in 2.4.1).
TEST(BipedalWalker, MassesAndInertiasMatch) {
  std::vector<double> obs(24);
  double worst_rel = 0.0;
  for (const Case& c : kCases) {
    SCOPED_TRACE(name(c));
    const json& g = seed_data(c).at("bodies_after_reset");
    auto env = make(c.hardcore);
    env->reset(static_cast<std::uint64_t>(c.seed), obs);
    for (std::size_t i = 0; i < 5; ++i) {
      const json& b = i == 0 ? g.at("hull") : g.at("legs")[i - 1];
      const tpg::BipedalMassData m = env->mass_data(i);
      const double mass = b.at("mass"), inertia = b.at("inertia");
      worst_rel = std::max({worst_rel, std::fabs(m.mass / mass - 1), std::fabs(m.inertia / inertia - 1)});
      EXPECT_NEAR(m.mass, mass, 1e-6 * mass) << "body " << i;
      EXPECT_NEAR(m.inertia, inertia, 1e-6 * inertia) << "body " << i;
      EXPECT_NEAR(m.local_center_x, b.at("localCenter")[0].get<double>(), 1e-6) << "body " << i;
      EXPECT_NEAR(m.local_center_y, b.at("localCenter")[1].get<double>(), 1e-6) << "body " << i;
    }
  }
  std::printf("[bipedal] mass / inertia max relative diff %.3g\n", worst_rel);
  // The spec's reference values (section 1).
  tpg::BipedalWalker env;
  env.reset(0, obs);
  EXPECT_NEAR(env.mass_data(0).mass, 5.422223, 1e-6);
  EXPECT_NEAR(env.mass_data(0).inertia, 2.001745, 1e-6);
  EXPECT_NEAR(env.mass_data(1).mass, 0.302222, 1e-6);
  EXPECT_NEAR(env.mass_data(2).mass, 0.241778, 1e-6);
}

// (3) The observation after reset runs one world step (with the quirks of spec section 2: knee outside
// its limit, hip anchors 0.53 m apart). 2.4.1's joint-limit solver is different (section 10.1), so
// this is compared with a tolerance, and the figure is printed. Measured: at most 1.9e-6 (a few float32
// ulps of the joint entries) and the hull position within 5e-7 m, so the bound is 1e-5.
TEST(BipedalWalker, ObservationAfterResetIsClose) {
  std::vector<double> obs(24);
  for (const double physics : {tpg::kBipedalPhysics241, tpg::kBipedalPhysics23})
    for (const Case& c : kCases) {
      SCOPED_TRACE(name(c) + " physics " + std::to_string(physics));
      const json& g = seed_data(c);
      auto env = make(c.hardcore, physics);
      env->reset(static_cast<std::uint64_t>(c.seed), obs);
      double worst = 0.0;
      std::size_t worst_k = 0;
      for (std::size_t k = 0; k < 24; ++k) {
        const double d = std::fabs(obs[k] - g.at("obs_after_reset")[k].get<double>());
        if (d > worst) worst = d, worst_k = k;
      }
      const tpg::BipedalBodyState hull = env->body_state(0);
      const double dx = hull.x - g.at("bodies_after_reset").at("hull").at("position")[0].get<double>();
      const double dy = hull.y - g.at("bodies_after_reset").at("hull").at("position")[1].get<double>();
      std::printf("[bipedal] %s: reset obs max |diff| %.3g (index %zu), hull position diff (%.3g, %.3g)\n",
                  name(c).c_str(), worst, worst_k, dx, dy);
      EXPECT_LT(worst, 1e-5);
      EXPECT_LT(std::fabs(dx), 1e-5);
      EXPECT_LT(std::fabs(dy), 1e-5);
    }
}

// (3) Not only the observation: all five bodies (pose and velocities) and the four joints (angle and
// speed) after the reset step equal the recorded ones. So both versions start the first real step
// from the same state, including the residue of quirk 2 that the reset step leaves: the knee anchors
// still about 0.2 m apart and the knees at -0.140 / -0.146 rad, just inside the -0.1 upper limit.
// Measured: at most 1.9e-6 (positions, angles, velocities, joint angles and speeds) over the six
// cases; the bound is 1e-5.
TEST(BipedalWalker, BodiesAndJointsAfterResetMatch) {
  std::vector<double> obs(24);
  double worst = 0.0;
  for (const double physics : {tpg::kBipedalPhysics241, tpg::kBipedalPhysics23})
    for (const Case& c : kCases) {
      SCOPED_TRACE(name(c) + " physics " + std::to_string(physics));
      const json& g = seed_data(c);
      auto env = make(c.hardcore, physics);
      env->reset(static_cast<std::uint64_t>(c.seed), obs);
      for (std::size_t i = 0; i < 5; ++i) {
        const tpg::BipedalBodyState want = body_from_reset(i == 0 ? g.at("bodies_after_reset").at("hull")
                                                                  : g.at("bodies_after_reset").at("legs")[i - 1]);
        const tpg::BipedalBodyState got = env->body_state(i);
        const double d =
            std::max({std::fabs(got.x - want.x), std::fabs(got.y - want.y), std::fabs(got.angle - want.angle),
                      std::fabs(got.vx - want.vx), std::fabs(got.vy - want.vy), std::fabs(got.omega - want.omega)});
        worst = std::max(worst, d);
        EXPECT_LT(d, 1e-5) << "body " << i;
      }
      for (std::size_t j = 0; j < 4; ++j) {
        const std::array<double, 2> js = env->joint_state(j);
        const json& want = g.at("joints_after_reset")[j];
        const double d = std::max(std::fabs(js[0] - want.at("angle").get<double>()),
                                  std::fabs(js[1] - want.at("speed").get<double>()));
        worst = std::max(worst, d);
        EXPECT_LT(d, 1e-5) << "joint " << j;
      }
      // Both knees start strictly inside [-1.6, -0.1], which is what makes the first step version-dependent.
      for (std::size_t j : {1u, 3u}) {
        EXPECT_GT(env->joint_state(j)[0], -0.16);
        EXPECT_LT(env->joint_state(j)[0], -0.13);
      }
    }
  std::printf("[bipedal] bodies and joints after reset: max |diff| %.3g\n", worst);
}

// (3) The fixed-action trace, stepped with our physics: report how far it drifts from the original.
// Measured: the very first step already differs by up to 1.53 in the knee-angle entries (knee at
// -0.80 rad here, +0.72 rad past its -0.1 upper limit in the 2.3 recording; the cause is pinned by
// FirstStepKneeLimitIsVersionDependent below), while the hull stays within 0.031 m after 1 step,
// 0.054 m after 10 and 0.85 m after 50. The bounds are regression guards around those figures, not a
// claim of agreement.
TEST(BipedalWalker, FixedActionTraceDrift) {
  std::vector<double> obs(24);
  for (const Case& c : kCases) {
    SCOPED_TRACE(name(c));
    const json& trace = seed_data(c).at("traceA_fixed_actions");
    auto env = make(c.hardcore);
    env->reset(static_cast<std::uint64_t>(c.seed), obs);
    std::vector<double> a(4);
    std::vector<double> drift;
    std::vector<double> hull_drift;
    for (const json& s : trace) {
      for (std::size_t k = 0; k < 4; ++k) a[k] = s.at("action")[k];
      tpg::Action act;
      act.continuous = a;
      env->step(act, obs);
      double worst = 0.0;
      for (std::size_t k = 0; k < 24; ++k) worst = std::max(worst, std::fabs(obs[k] - s.at("obs")[k].get<double>()));
      drift.push_back(worst);
      const tpg::BipedalBodyState hull = env->body_state(0);
      hull_drift.push_back(
          std::hypot(hull.x - s.at("hull_pos")[0].get<double>(), hull.y - s.at("hull_pos")[1].get<double>()));
    }
    std::size_t first_big = drift.size();
    for (std::size_t k = 0; k < drift.size(); ++k)
      if (drift[k] > 0.1) {
        first_big = k;
        break;
      }
    std::printf(
        "[bipedal] %s: traceA obs max|diff| after steps 1,2,5,10,25,50: %.3g %.3g %.3g %.3g %.3g %.3g; "
        "hull position diff %.3g %.3g %.3g %.3g %.3g %.3g m; first step with obs diff > 0.1: %zu\n",
        name(c).c_str(), drift[0], drift[1], drift[4], drift[9], drift[24], drift[49], hull_drift[0], hull_drift[1],
        hull_drift[4], hull_drift[9], hull_drift[24], hull_drift[49], first_big + 1);
    EXPECT_LT(hull_drift[0], 0.05);
    EXPECT_LT(hull_drift[9], 0.1);
    EXPECT_LT(hull_drift[49], 1.5);
  }
}

// (3) Why traceA's first step differs (docs/fidelity.md, "Physics drift"). Its first action drives
// both knee motors at +6 rad/s, towards the -0.1 upper limit that the knees start 0.04-0.05 rad
// short of. Box2D 2.3 decides a revolute limit's state once per step, from the angle at the start
// (b2RevoluteJoint::InitVelocityConstraints): inside the limits the state is inactive and neither
// the velocity nor the position iterations enforce the limit during that step. So the knees spin at
// the motor speed (recorded: 6.17 and 5.95 rad/s) and the position iterations, closing the 0.2 m knee
// gap left by the reset step, carry them to +0.72 rad. Box2D 2.4.1's limit is stateless: the upper
// limit's speculative term caps the knee speed at (upper - angle) / dt and every position iteration
// clamps the angle, so the gap closes by bending the knee the other way (-0.80 rad). Pinned here: the
// recorded speed is the motor's, ours is the speculative bound (1.98 and 2.30 rad/s, measured within
// 1 %; asserted within 2 %), ours stays inside the limits and 2.3's does not.
TEST(BipedalWalker, FirstStepKneeLimitIsVersionDependent) {
  std::vector<double> obs(24);
  for (const Case& c : kCases) {
    SCOPED_TRACE(name(c));
    const json& g = seed_data(c);
    const json& step1 = g.at("traceA_fixed_actions")[0];
    auto env = make(c.hardcore);
    env->reset(static_cast<std::uint64_t>(c.seed), obs);
    std::array<double, 2> knee_at_reset{env->joint_state(1)[0], env->joint_state(3)[0]};
    std::vector<double> a(4);
    for (std::size_t k = 0; k < 4; ++k) a[k] = step1.at("action")[k];
    ASSERT_GT(a[1], 0.0);
    ASSERT_GT(a[3], 0.0);
    tpg::Action act;
    act.continuous = a;
    env->step(act, obs);
    for (std::size_t side = 0; side < 2; ++side) {
      const std::size_t j = 2 * side + 1;
      const double golden_angle = step1.at("joints")[j][0];
      const double golden_speed = step1.at("joints")[j][1];
      const std::array<double, 2> ours = env->joint_state(j);
      const double bound = (-0.1 - knee_at_reset[side]) * 50.0;
      std::printf(
          "[bipedal] %s knee%zu step 1: 2.3 angle %+.3f speed %.2f; 2.4.1 angle %+.3f speed %.3f "
          "(speculative bound %.3f)\n",
          name(c).c_str(), side, golden_angle, golden_speed, ours[0], ours[1], bound);
      EXPECT_NEAR(golden_speed, 6.0, 0.25) << "2.3 knee runs at the motor speed";
      EXPECT_GT(golden_angle, 0.5) << "2.3 knee far past its -0.1 upper limit";
      EXPECT_NEAR(ours[1], bound, 0.02 * bound) << "2.4.1 knee speed capped by the speculative limit";
      EXPECT_GT(ours[0], -1.6);
      EXPECT_LT(ours[0], -0.1);
    }
  }
}

// (3) Under physics = "2.3" the limit rule of Box2D 2.3 is emulated (docs/fidelity.md, mechanism 1):
// the knees start the step inside their limits, so the limit is off for the step and the knee motors
// run at their speed (recorded 6.17 and 5.95 rad/s; measured here within 0.25 of 6, as 2.3), and the
// knees end the step past the upper limit (2.3: +0.72; here about +0.46, the rest being the position
// iterations, which 2.4.1 runs with other contact manifolds and exit tests: mechanisms 2 to 4).
TEST(BipedalWalker, FirstStepKneeOvershootsItsLimitUnder23) {
  std::vector<double> obs(24);
  for (const Case& c : kCases) {
    SCOPED_TRACE(name(c));
    const json& step1 = seed_data(c).at("traceA_fixed_actions")[0];
    auto env = make(c.hardcore, tpg::kBipedalPhysics23);
    env->reset(static_cast<std::uint64_t>(c.seed), obs);
    std::vector<double> a(4);
    for (std::size_t k = 0; k < 4; ++k) a[k] = step1.at("action")[k];
    tpg::Action act;
    act.continuous = a;
    env->step(act, obs);
    for (std::size_t j : {1u, 3u}) {
      const std::array<double, 2> ours = env->joint_state(j);
      std::printf("[bipedal] %s knee%zu step 1 under physics 2.3: angle %+.3f speed %.2f (2.3: %+.3f, %.2f)\n",
                  name(c).c_str(), j / 2, ours[0], ours[1], step1.at("joints")[j][0].get<double>(),
                  step1.at("joints")[j][1].get<double>());
      EXPECT_NEAR(ours[1], 6.0, 0.25);
      EXPECT_GT(ours[0], 0.3);
    }
  }
}

// (3) Where no limit is approached, the first step agrees: the heuristic episode starts with a zero
// action (the knees fold forward: to -0.87 rad here, -0.88 in 2.3), and there the observation after
// step 1 is within 0.036 and the hull within 1.9 mm. Fed back through the heuristic, our episode then
// keeps the hull within 1 cm of the recorded one for 68 steps in all six cases (measured: more than
// 1 cm first at step 69 or 70, more than 10 cm at steps 115..168), so the later divergence of returns
// is the growth of these small differences, not a wrong start.
TEST(BipedalWalker, HeuristicEpisodeStartIsClose) {
  std::vector<double> obs(24);
  for (const Case& c : kCases) {
    SCOPED_TRACE(name(c));
    const json& trace = seed_data(c).at("traceB_heuristic");
    auto env = make(c.hardcore);
    env->reset(static_cast<std::uint64_t>(c.seed), obs);
    tpg::BipedalHeuristic h;
    std::array<double, 4> a{};
    double first_obs = 0.0, first_hull = 0.0, worst_hull = 0.0;
    constexpr std::size_t kSteps = 68;
    for (std::size_t k = 0; k < kSteps; ++k) {
      tpg::Action act;
      act.continuous = a;
      env->step(act, obs);
      const tpg::BipedalBodyState hull = env->body_state(0);
      const double d =
          std::hypot(hull.x - trace[k].at("hull")[0].get<double>(), hull.y - trace[k].at("hull")[1].get<double>());
      worst_hull = std::max(worst_hull, d);
      if (k == 0) {
        first_hull = d;
        for (std::size_t i = 0; i < 24; ++i)
          first_obs = std::max(first_obs, std::fabs(obs[i] - trace[0].at("obs")[i].get<double>()));
      }
      a = h(obs);
    }
    std::printf(
        "[bipedal] %s: heuristic episode step 1 obs max |diff| %.3g, hull %.3g m; hull max diff over %zu steps %.3g "
        "m\n",
        name(c).c_str(), first_obs, first_hull, kSteps, worst_hull);
    EXPECT_LT(first_obs, 0.05);
    EXPECT_LT(first_hull, 0.003);
    EXPECT_LT(worst_hull, 0.01);
  }
}

// (4) Lidar, observation and reward assembled from the recorded body states: exact up to the float32
// the original also rounds to. Contact flags are not part of the body state, so they are taken from
// the recorded observation.
TEST(BipedalWalker, ObservationFromSyncedStatesMatches) {
  std::vector<double> obs(24);
  for (const Case& c : kCases) {
    SCOPED_TRACE(name(c));
    const json& g = seed_data(c);
    auto env = make(c.hardcore);
    env->reset(static_cast<std::uint64_t>(c.seed), obs);
    // Sync the reset state first, so that prev_shaping is the original's.
    std::array<tpg::BipedalBodyState, 5> bodies;
    bodies[0] = body_from_reset(g.at("bodies_after_reset").at("hull"));
    for (std::size_t i = 0; i < 4; ++i) bodies[i + 1] = body_from_reset(g.at("bodies_after_reset").at("legs")[i]);
    const std::array<double, 4> zero{};
    env->observe_synced(bodies, {g.at("obs_after_reset")[8] != 0.0, g.at("obs_after_reset")[13] != 0.0}, zero, obs);
    for (std::size_t k = 0; k < 24; ++k)
      EXPECT_EQ(obs[k], g.at("obs_after_reset")[k].get<double>()) << "reset obs " << k;

    std::size_t step = 0;
    double worst_reward = 0.0;
    for (const json& s : g.at("traceA_fixed_actions")) {
      SCOPED_TRACE("step " + std::to_string(step++));
      for (std::size_t i = 0; i < 5; ++i) bodies[i] = body_from(s.at("bodies")[i]);
      std::array<double, 4> a{};
      for (std::size_t k = 0; k < 4; ++k) a[k] = s.at("action")[k];
      const tpg::StepResult r = env->observe_synced(bodies, {s.at("obs")[8] != 0.0, s.at("obs")[13] != 0.0}, a, obs);
      for (std::size_t k = 0; k < 24; ++k) EXPECT_EQ(obs[k], s.at("obs")[k].get<double>()) << "obs " << k;
      const tpg::BipedalScene scene = env->scene();
      for (std::size_t i = 0; i < 10; ++i) {
        // Hit points are float32 in both; misses are the double far end in Python and float here.
        EXPECT_FLOAT_EQ(scene.lidar_to[i].x, s.at("lidar_p2")[i][0].get<double>()) << "lidar " << i;
        EXPECT_FLOAT_EQ(scene.lidar_to[i].y, s.at("lidar_p2")[i][1].get<double>()) << "lidar " << i;
      }
      if (!s.at("terminated").get<bool>()) {
        worst_reward = std::max(worst_reward, std::fabs(r.reward - s.at("reward").get<double>()));
        EXPECT_NEAR(r.reward, s.at("reward").get<double>(), 1e-12);
      }
    }
    std::printf("[bipedal] %s: synced reward max |diff| %.3g\n", name(c).c_str(), worst_reward);
  }
}

double run_episode(tpg::BipedalWalkerBase& env, std::uint64_t seed, std::size_t max_steps, bool* terminated,
                   double* last_reward, std::vector<double>* last_obs = nullptr) {
  std::vector<double> obs(24);
  env.reset(seed, obs);
  double ret = 0.0;
  std::array<double, 4> a{};
  for (std::size_t t = 0; t < max_steps; ++t) {
    // A fixed, open-loop gait-like pattern: deterministic and quick to fall.
    const double ph = 0.1 * static_cast<double>(t);
    a = {std::sin(ph), std::cos(1.3 * ph), -std::sin(0.7 * ph), 0.5};
    tpg::Action act;
    act.continuous = a;
    const tpg::StepResult r = env.step(act, obs);
    ret += r.reward;
    *last_reward = r.reward;
    *terminated = r.terminated;
    if (r.terminated || r.truncated) break;
  }
  if (last_obs) *last_obs = obs;
  return ret;
}

// (5) Same seed and actions give identical returns and observations, also across env instances,
// under both physics.
TEST(BipedalWalker, DeterministicGivenSeedAndActions) {
  for (const double physics : {tpg::kBipedalPhysics241, tpg::kBipedalPhysics23})
    for (bool hardcore : {false, true}) {
      auto e1 = make(hardcore, physics);
      auto e2 = make(hardcore, physics);
      bool t1 = false, t2 = false, t3 = false;
      double r1 = 0, r2 = 0, r3 = 0;
      std::vector<double> o1, o2, o3;
      const double ret1 = run_episode(*e1, 7, 400, &t1, &r1, &o1);
      const double ret2 = run_episode(*e1, 7, 400, &t2, &r2, &o2);  // same instance: fresh world per reset
      const double ret3 = run_episode(*e2, 7, 400, &t3, &r3, &o3);
      EXPECT_EQ(ret1, ret2);
      EXPECT_EQ(ret1, ret3);
      EXPECT_EQ(o1, o2);
      EXPECT_EQ(o1, o3);
    }
}

// (5) Falling: the hull touching the ground gives -100 and terminates; so does x < 0.
TEST(BipedalWalker, FallingGivesMinus100AndTerminates) {
  tpg::BipedalWalker env;
  std::vector<double> obs(24);
  env.reset(0, obs);
  // Knees bent hard and hips pushed back until the hull hits the ground.
  const std::array<double, 4> a{-1.0, 1.0, -1.0, 1.0};
  tpg::Action act;
  act.continuous = a;
  tpg::StepResult r;
  int t = 0;
  for (; t < 1000 && !r.terminated; ++t) r = env.step(act, obs);
  ASSERT_TRUE(r.terminated) << "never fell";
  EXPECT_EQ(r.reward, -100.0);
  EXPECT_TRUE(env.game_over());
  // Stepping after termination keeps returning -100.
  r = env.step(act, obs);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, -100.0);

  // Hull at x < 0 (set directly): -100 and terminated.
  env.reset(0, obs);
  std::array<tpg::BipedalBodyState, 5> bodies;
  for (std::size_t i = 0; i < 5; ++i) bodies[i] = env.body_state(i);
  for (auto& b : bodies) b.x -= 5.0;
  r = env.observe_synced(bodies, {false, false}, a, obs);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, -100.0);
}

// (5) Walking past x = (200 - 10) * STEP terminates without a bonus.
TEST(BipedalWalker, PassingTheEndTerminates) {
  tpg::BipedalWalker env;
  std::vector<double> obs(24);
  env.reset(1, obs);
  std::array<tpg::BipedalBodyState, 5> bodies;
  for (std::size_t i = 0; i < 5; ++i) bodies[i] = env.body_state(i);
  const std::array<double, 4> zero{};
  bodies[0].x = 88.0;
  tpg::StepResult r = env.observe_synced(bodies, {false, false}, zero, obs);
  EXPECT_FALSE(r.terminated);
  bodies[0].x = 88.7;  // 130 * 0.7 / 30 of shaping, no bonus
  r = env.observe_synced(bodies, {false, false}, zero, obs);
  EXPECT_TRUE(r.terminated);
  EXPECT_GT(r.reward, 0.0);
  EXPECT_LT(r.reward, 5.0);
}

// (5) Hardcore terrain holds every obstacle kind over a few seeds; normal terrain holds none.
TEST(BipedalWalker, HardcoreTerrainHasStumpsStairsAndPits) {
  std::vector<double> obs(24);
  std::map<int, int> kinds;
  tpg::BipedalWalkerHardcore hard;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    hard.reset(seed, obs);
    EXPECT_GT(hard.scene().obstacles.size(), 0u);
    // The obstacle kind is the integers(1, 4) draw right after an integers(5, 10) counter draw.
    const auto d = hard.rng_draws();
    for (std::size_t i = 0; i + 1 < d.size(); ++i)
      if (d[i].kind == tpg::BipedalRngDraw::Kind::kIntegers && d[i].lo == 5 && d[i + 1].lo == 1 && d[i + 1].hi == 4)
        ++kinds[static_cast<int>(d[i + 1].value)];
  }
  EXPECT_GT(kinds[1], 0) << "stumps";
  EXPECT_GT(kinds[2], 0) << "stairs";
  EXPECT_GT(kinds[3], 0) << "pits";
  tpg::BipedalWalker normal;
  normal.reset(0, obs);
  EXPECT_EQ(normal.scene().obstacles.size(), 0u);
}

TEST(BipedalWalker, InfoTimeLimitsAndParams) {
  tpg::BipedalWalker normal;
  EXPECT_EQ(normal.info().id, "BipedalWalker-v3");
  EXPECT_EQ(normal.info().max_episode_steps, 1600u);
  EXPECT_EQ(normal.info().observation.dim, 24u);
  EXPECT_EQ(normal.info().action.dim, 4u);
  EXPECT_EQ(tpg::BipedalWalkerHardcore().info().max_episode_steps, 2000u);
  try {
    tpg::BipedalWalker bad({{"hardcore", 1.0}});
    FAIL() << "accepted a parameter";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hardcore"), std::string::npos);
  }
  // physics: "2.3.10" (code 2310, the default), "2.3" (code 23) or "2.4.1" (code 241); nothing else.
  EXPECT_EQ(normal.physics(), tpg::BipedalPhysics::k2310);
  EXPECT_EQ(tpg::BipedalWalker({{"physics", tpg::kBipedalPhysics2310}}).physics(), tpg::BipedalPhysics::k2310);
  EXPECT_EQ(tpg::BipedalWalker({{"physics", tpg::kBipedalPhysics241}}).physics(), tpg::BipedalPhysics::k241);
  EXPECT_EQ(tpg::BipedalWalkerHardcore({{"physics", tpg::kBipedalPhysics23}}).physics(), tpg::BipedalPhysics::k23);
  EXPECT_THROW(tpg::BipedalWalker({{"physics", 2.4}}), std::invalid_argument);
  // Truncation at the time limit, if the episode gets there (zero torque: the walker collapses, and its hull
  // touches the ground after about 115 steps, BipedalGait.ZeroTorqueCollapsesIntoAFall).
  tpg::BipedalWalker w;
  std::vector<double> obs(24);
  w.reset(3, obs);
  const std::array<double, 4> zero{};
  tpg::Action act;
  act.continuous = zero;
  tpg::StepResult r;
  std::uint32_t t = 0;
  while (!r.truncated && !r.terminated && t < 5000) r = w.step(act, obs), ++t;
  if (!r.terminated) {
    EXPECT_EQ(t, 1600u);
  }
}

}  // namespace

// The bundled heuristic fed the recorded observations reproduces the recorded actions exactly (spec
// section 11.3): a[k + 1] = h(obs[k]), and the recorded gait state after each call.

namespace {

TEST(BipedalHeuristic, ReproducesRecordedActionsExactly) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(name(c));
    const json& trace = seed_data(c).at("traceB_heuristic");
    tpg::BipedalHeuristic h;
    std::vector<double> s(24);
    for (std::size_t k = 0; k + 1 < trace.size(); ++k) {
      for (std::size_t i = 0; i < 24; ++i) s[i] = trace[k].at("obs")[i];
      const std::array<double, 4> a = h(s);
      const json& want = trace[k + 1].at("a");
      for (std::size_t i = 0; i < 4; ++i) ASSERT_EQ(a[i], want[i].get<double>()) << "step " << k + 1 << " a" << i;
      ASSERT_EQ(h.state(), trace[k + 1].at("state").get<int>()) << "step " << k + 1;
      ASSERT_EQ(h.moving_leg(), trace[k + 1].at("moving_leg").get<int>()) << "step " << k + 1;
    }
  }
}

}  // namespace

namespace {

// Closed loop: the heuristic on our physics versus the recorded return on 2.3 (spec section 10.5:
// expected to differ by tens of points). Printed, not asserted, apart from a finite return.
TEST(BipedalHeuristic, ClosedLoopReturnsAreReported) {
  for (const Case& c : kCases) {
    auto env = make(c.hardcore);
    std::vector<double> obs(24);
    env->reset(static_cast<std::uint64_t>(c.seed), obs);
    tpg::BipedalHeuristic h;
    std::array<double, 4> a{};  // the demo loop's first action is zero
    double ret = 0.0;
    std::uint32_t steps = 0;
    for (;;) {
      tpg::Action act;
      act.continuous = a;
      const tpg::StepResult r = env->step(act, obs);
      ret += r.reward;
      ++steps;
      if (r.terminated || r.truncated) break;
      a = h(obs);
    }
    std::printf("[bipedal] %s: heuristic return %.2f in %u steps (original on Box2D 2.3: %.2f in %zu)\n",
                name(c).c_str(), ret, steps, seed_data(c).at("traceB_return").get<double>(),
                seed_data(c).at("traceB_heuristic").size());
    EXPECT_TRUE(std::isfinite(ret));
  }
}

// physics = "2.4.1" is the port as it was before issue 12, bit for bit: the heuristic's returns on the
// golden normal seeds as that port gave them (also checked against its binary over seeds 0..19).
TEST(BipedalHeuristic, Physics241IsThePortBeforeIssue12) {
  const double before[3] = {310.00342178864435, 73.96758675888884, 314.0941644164988};
  for (int seed = 0; seed < 3; ++seed) {
    auto env = make(false, tpg::kBipedalPhysics241);
    std::vector<double> obs(24);
    env->reset(static_cast<std::uint64_t>(seed), obs);
    tpg::BipedalHeuristic h;
    std::array<double, 4> a{};
    double ret = 0.0;
    for (;;) {
      tpg::Action act;
      act.continuous = a;
      const tpg::StepResult r = env->step(act, obs);
      ret += r.reward;
      if (r.terminated || r.truncated) break;
      a = h(obs);
    }
    EXPECT_EQ(ret, before[seed]) << "seed " << seed;
  }
}

}  // namespace
