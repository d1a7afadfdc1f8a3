// The simulator against real ViZDoom 1.2.5 (issue 34): tests/data/vizdoom/real_vizdoom_reference.json
// holds the return statistics of idle, random and held-button policies on the five scenarios in real
// ViZDoom (each scenario's own .cfg, frame skip 4, seeds 0..999; read its `about`). The simulator plays
// the same policies (random: each of the task's buttons with p = 1/2 per decision, from the stream
// (seed, kEnvAction); ViZDoom's draws are Doom's P_Random, so the means are compared, not episodes):
// every mean within 3 combined standard errors, exactly where both standard errors are 0, apart
// from the differences still open (below, with the issue item that explains them).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "tpg/envs/vizdoom/game_maps.hpp"
#include "tpg/envs/vizdoom/vizdoom_env.hpp"
#include "tpg/rng/streams.hpp"

namespace {

using namespace tpg;

// Differences real ViZDoom showed that are not mended yet (issue 34, docs/fidelity.md): item 5, turning
// while firing scores fewer kills here. (Item 4, ZDoom's wall slide, is mended under sim 2: idle Take
// Cover lived 165.8 tics under sim 1, 157.3 in ViZDoom; this test fails with sim 1's slide.)
const std::set<std::string> kOpen{"VizdoomDefendCenter-v0 seq_TURN_LEFT+ATTACK",
                                  "VizdoomDefendLine-v0 seq_TURN_LEFT+ATTACK"};

vizdoom::Scenario scenario_of(const std::string& id) {
  for (std::size_t k = 0; k < vizdoom::kScenarioCount; ++k) {
    const auto s = static_cast<vizdoom::Scenario>(k);
    if (vizdoom::scenario_config(s).id == id) return s;
  }
  throw std::invalid_argument("no scenario " + id);
}

std::uint32_t held_buttons(const std::string& policy) {
  std::uint32_t mask = 0;
  std::size_t p = 4;  // after "seq_"
  while (p <= policy.size()) {
    const std::size_t q = std::min(policy.find('+', p), policy.size());
    const std::string name = policy.substr(p, q - p);
    bool found = false;
    for (std::size_t i = 0; i < vizdoom::kButtonCount; ++i)
      if (vizdoom::kButtonNames[i] == name) mask |= 1u << i, found = true;
    if (!found) throw std::invalid_argument("no button " + name);
    p = q + 1;
  }
  return mask;
}

}  // namespace

TEST(VizdoomReference, MeansAgreeWithRealVizdoom) {
  std::ifstream in(std::string(TPG_TEST_DATA_DIR) + "/vizdoom/real_vizdoom_reference.json");
  ASSERT_TRUE(in) << "tests/data/vizdoom/real_vizdoom_reference.json";
  const nlohmann::json ref = nlohmann::json::parse(in);
#if defined(TPG_SANITIZED)
  const int take_cover_seeds = 100, other_seeds = 20;  // the sanitizers check the code, not the statistics
#else
  // Take Cover episodes are about 40 decisions: 1,000 seeds tell held MOVE_RIGHT with the start freeze
  // (173.4 there) from without it (165.1); the other entries' means are compared on 200.
  const int take_cover_seeds = 1000, other_seeds = 200;
#endif
  int compared = 0;
  for (const nlohmann::json& e : ref.at("entries")) {
    if (e.at("capped_2100").is_boolean() && !e.at("capped_2100").get<bool>()) continue;  // our cap is 2100 tics
    const std::string id = e.at("scenario"), policy = e.at("policy");
    const std::string name = id + " " + policy;
    VizdoomEnv env(scenario_of(id), {});
    const std::uint32_t hold = policy.rfind("seq_", 0) == 0 ? held_buttons(policy) : 0;
    const int n = std::min(e.at("n").get<int>(), id == "VizdoomTakeCover-v0" ? take_cover_seeds : other_seeds);
    std::vector<double> obs(env.info().observation.dim);
    double sum = 0, sum2 = 0;
    for (int seed = 0; seed < n; ++seed) {
      Rng rng = make_stream(static_cast<std::uint64_t>(seed), Purpose::kEnvAction, 0, 0);
      env.reset(static_cast<std::uint64_t>(seed), obs);
      double ret = 0;
      for (std::uint32_t t = 0; t < env.info().max_episode_steps; ++t) {
        Action a;
        a.buttons = policy == "random" ? rng.next_uint64() & env.config().buttons : hold;
        const StepResult r = env.step(a, obs);
        ret += r.reward;
        if (r.terminated || r.truncated) break;
      }
      sum += ret;
      sum2 += ret * ret;
    }
    const double mean = sum / n;
    const double var = n > 1 ? std::max(0.0, (sum2 - n * mean * mean) / (n - 1)) : 0.0;
    const double se = std::sqrt(var / n), real = e.at("mean"), real_se = e.at("se");
    const double combined = std::sqrt(se * se + real_se * real_se);
    const double z = combined > 0 ? (mean - real) / combined : 0.0;
    std::printf("[vizdoom] %-44s n %4d  ours %9.3f (se %.3f)  real %9.3f (se %.3f)  z %+6.2f%s\n", name.c_str(), n, mean,
                se, real, real_se, z, kOpen.count(name) ? "  (open)" : "");
    if (kOpen.count(name)) continue;
    ++compared;
    if (combined == 0)
      EXPECT_EQ(mean, real) << name;
    else
      EXPECT_LE(std::fabs(mean - real), 3 * combined) << name << ": z = " << z;
  }
  EXPECT_EQ(compared, 20);
}

// `tpg play Vizdoom* --policy hold:B1+B2` plays a held-button policy of the reference: Basic with
// MOVE_LEFT held never hits the monster (-300, as real ViZDoom on every seed), Health Gathering with
// nothing to hold is idle (284); an unknown button is refused naming the buttons.
TEST(VizdoomReference, PlayHoldsTheNamedButtons) {
  const auto basic = tpg::test::run_tpg("play VizdoomBasic-v0 --policy hold:MOVE_LEFT --episodes 3 --seed 0 --json");
  ASSERT_EQ(basic.status, 0) << basic.text;
  EXPECT_EQ(nlohmann::json::parse(basic.text).at("mean").get<double>(), -300.0);
  const auto both = tpg::test::run_tpg("play VizdoomDefendCenter-v0 --policy hold:TURN_LEFT+ATTACK --episodes 2 --json");
  ASSERT_EQ(both.status, 0) << both.text;
  EXPECT_GT(nlohmann::json::parse(both.text).at("mean").get<double>(), 0.0) << "turning and firing kills";
  // TPGd's random baseline: a uniform atomic action of the environment's set (issue 35).
  for (const char* set : {"buttons", "combinations"}) {
    const auto r = tpg::test::run_tpg(std::string("play VizdoomTakeCover-v0 --policy random-atomic --episodes 5 --json ") +
                                      "--env-param atomic_actions=" + set);
    ASSERT_EQ(r.status, 0) << r.text;
    EXPECT_EQ(nlohmann::json::parse(r.text.substr(r.text.find('{'))).at("returns").size(), 5u) << set;
  }
  const auto bad = tpg::test::run_tpg("play VizdoomTakeCover-v0 --policy hold:MOVE_RIGTH --episodes 1");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.text.find("'MOVE_RIGTH' is not a button; expected MOVE_LEFT, MOVE_RIGHT"), std::string::npos)
      << bad.text;
}

// Defend the Center's walls under sim 2 are the WAD's (tests/data/vizdoom/defend_the_center_sidedefs.json:
// its linedefs' vertices and front-sidedef x-offsets, read from ViZDoom's defend_the_center.wad):
// every wall is one of the file's lines, with its offset, and every line is a wall.
TEST(VizdoomReference, DefendTheCenterWallsAreTheWadsUnderSim2) {
  std::ifstream in(std::string(TPG_TEST_DATA_DIR) + "/vizdoom/defend_the_center_sidedefs.json");
  ASSERT_TRUE(in) << "tests/data/vizdoom/defend_the_center_sidedefs.json";
  const nlohmann::json lines = nlohmann::json::parse(in).at("lines");
  for (std::uint32_t sim : {1u, 2u}) {
    const vizdoom::DoomMap m = vizdoom::build_map(vizdoom::Scenario::kDefendCenter, sim);
    ASSERT_EQ(m.walls.size(), lines.size());
    std::size_t same_offset = 0;
    std::set<std::size_t> matched;
    for (const vizdoom::DoomWall& w : m.walls) {
      std::size_t found = lines.size();
      for (std::size_t k = 0; k < lines.size(); ++k) {
        const auto& a = lines[k].at("from");
        const auto& b = lines[k].at("to");
        const double tol = sim >= 2 ? 0.0 : 0.05;  // sim 1 rounded -150.646 to -150.6
        if (std::abs(w.a.x - a[0].get<double>()) <= tol && std::abs(w.a.y - a[1].get<double>()) <= tol &&
            std::abs(w.b.x - b[0].get<double>()) <= tol && std::abs(w.b.y - b[1].get<double>()) <= tol)
          found = k;
      }
      ASSERT_LT(found, lines.size()) << "sim " << sim << ": wall (" << w.a.x << ", " << w.a.y << ") -> (" << w.b.x
                                     << ", " << w.b.y << ") is none of the WAD's lines";
      matched.insert(found);
      same_offset += w.x_offset == lines[found].at("offsetx").get<double>();
    }
    EXPECT_EQ(matched.size(), lines.size()) << "sim " << sim;
    // sim 1 kept its guess (7 of the 18 offsets agree, issue 34 item 6) for the committed study.
    EXPECT_EQ(same_offset, sim >= 2 ? 18u : 7u) << "sim " << sim;
  }
}
