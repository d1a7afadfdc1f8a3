// Gait figures of BipedalWalker episodes (tpg/envs/bipedal/bipedal_gait.hpp; issue 33, item 3): what
// they say of known walkers, that the replay of recorded actions measures what was played, and that
// `tpg eval --json` reports them per episode.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "tpg/envs/bipedal/bipedal_gait.hpp"
#include "tpg/envs/bipedal/heuristic.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/io/files.hpp"

namespace {

using tpg::BipedalGait;

const std::string kAgents = std::string(TPG_TEST_DATA_DIR) + "/bipedal/main_job_agents/";

// The agent's episode on `seed` under `physics`, and its gait from the replayed actions.
BipedalGait agent_gait(const std::string& file, std::uint64_t seed, double physics, double* episode_return = nullptr) {
  tpg::AgentFile f = tpg::read_agent_file(kAgents + file);
  f.config.env.params["physics"] = physics;
  const tpg::Policy p = tpg::agent_policy(f.graph, f.root, f.config);
  auto runner = tpg::make_runner(f.config.env);
  tpg::EvalJob job;
  job.env = f.config.env;
  job.seed = seed;
  job.max_steps = f.config.frames;
  job.record_actions = true;
  const tpg::EvalResult r = runner->run(p, job);
  if (episode_return) *episode_return = r.episode_return;
  const BipedalGait g = tpg::bipedal_gait(f.config.env, seed, r.actions);
  EXPECT_EQ(g.steps, r.length) << file << " seed " << seed;
  return g;
}

}  // namespace

// Zero torque: the walker collapses, and its hull touches the ground within a few seconds (a fall,
// under every physics), about 2.4 m on, its shins on the ground most of the time.
TEST(BipedalGait, ZeroTorqueCollapsesIntoAFall) {
  const std::vector<double> actions(4 * 1600, 0.0);
  const BipedalGait g = tpg::bipedal_gait({"BipedalWalker-v3", {}}, 3, actions);
  EXPECT_TRUE(g.fell);
  EXPECT_GT(g.steps, 50u);
  EXPECT_LT(g.steps, 200u);
  EXPECT_GT(g.distance, 1.0);
  EXPECT_LT(g.distance, 4.0);
  EXPECT_GT(g.shin_ground[0], 0.5);
  EXPECT_GT(g.shin_ground[1], 0.5);
}

// The replay of the recorded actions measures what a meter beside the live episode measures.
TEST(BipedalGait, ReplayMeasuresThePlayedEpisode) {
  tpg::BipedalWalker env;
  std::vector<double> obs(24);
  env.reset(7, obs);
  tpg::BipedalHeuristic heuristic;
  tpg::BipedalGaitMeter live;
  live.reset(env, tpg::BipedalGaitMeter::contacts_of(obs));
  std::vector<double> actions;
  for (int t = 0; t < 1600; ++t) {
    const std::array<double, 4> a = heuristic(obs);
    actions.insert(actions.end(), a.begin(), a.end());
    tpg::Action act;
    act.continuous = std::span<const double>(a.data(), 4);
    const tpg::StepResult s = env.step(act, obs);
    live.step(env, tpg::BipedalGaitMeter::contacts_of(obs));
    if (s.terminated || s.truncated) break;
  }
  const BipedalGait a = live.result(), b = tpg::bipedal_gait({"BipedalWalker-v3", {}}, 7, actions);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.hull_height, b.hull_height);
  EXPECT_EQ(a.hull_angle, b.hull_angle);
  EXPECT_EQ(a.shin_flat, b.shin_flat);
  EXPECT_EQ(a.shin_ground, b.shin_ground);
  EXPECT_EQ(a.fell, b.fell);
  EXPECT_EQ(a.distance, b.distance);
  EXPECT_GT(a.distance, 5.0) << "the heuristic walks";
}

// What the figures are for: the main job's default-seed champion scoots on its rear shin (lying within
// 20 degrees of horizontal most of the time) where the heuristic walks on its feet, hull higher.
TEST(BipedalGait, TellsAScootFromAWalk) {
  const double physics = tpg::kBipedalPhysics23;  // what main_seed1 was trained under
  const BipedalGait scoot = agent_gait("main_seed1.json", 0, physics);
  EXPECT_FALSE(scoot.fell);
  EXPECT_GT(std::max(scoot.shin_flat[0], scoot.shin_flat[1]), 0.5);
  tpg::BipedalWalker env({{"physics", physics}});
  std::vector<double> obs(24);
  env.reset(0, obs);
  tpg::BipedalHeuristic heuristic;
  std::vector<double> actions;
  for (int t = 0; t < 1600; ++t) {
    const std::array<double, 4> a = heuristic(obs);
    actions.insert(actions.end(), a.begin(), a.end());
    tpg::Action act;
    act.continuous = std::span<const double>(a.data(), 4);
    const tpg::StepResult s = env.step(act, obs);
    if (s.terminated || s.truncated) break;
  }
  const BipedalGait walk = tpg::bipedal_gait({"BipedalWalker-v3", {{"physics", physics}}}, 0, actions);
  EXPECT_LT(std::max(walk.shin_flat[0], walk.shin_flat[1]), 0.2);
  EXPECT_GT(walk.hull_height, 1.2 * scoot.hull_height);
  EXPECT_LT(walk.hull_angle, scoot.hull_angle);
}

// A fall is reported as one: main_seed1 falls early on seed 1 under "2.3.10" (as it does in the
// original in about a quarter of its episodes), not under "2.3".
TEST(BipedalGait, FallsAreFalls) {
  double ret = 0;
  const BipedalGait fell = agent_gait("main_seed1.json", 1, tpg::kBipedalPhysics2310, &ret);
  EXPECT_TRUE(fell.fell);
  EXPECT_LT(ret, -50.0);
  EXPECT_LT(fell.steps, 200u);
  const BipedalGait held = agent_gait("main_seed1.json", 1, tpg::kBipedalPhysics23, &ret);
  EXPECT_FALSE(held.fell);
  EXPECT_GT(ret, 50.0);
}

TEST(BipedalGait, EvalJsonReportsThemPerEpisode) {
  const auto out = tpg::test::run_tpg("eval " + kAgents + "main_seed1.json --episodes 3 --seed 0 --json");
  ASSERT_EQ(out.status, 0) << out.text;
  const nlohmann::json j = nlohmann::json::parse(out.text);
  ASSERT_EQ(j.at("gait").size(), 3u);
  int falls = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const nlohmann::json& g = j.at("gait")[i];
    for (const char* key : {"hull_height", "hull_angle", "distance"}) EXPECT_TRUE(g.at(key).is_number()) << key;
    EXPECT_EQ(g.at("shin_flat").size(), 2u);
    EXPECT_EQ(g.at("shin_ground").size(), 2u);
    falls += g.at("fell").get<bool>();
    // A fall ends the episode early with the -100.
    if (g.at("fell").get<bool>()) {
      EXPECT_LT(j.at("lengths")[i].get<int>(), 1600);
    }
  }
  EXPECT_EQ(j.at("gait_mean").at("falls").get<int>(), falls);
}

// The training penalty shin_flat_penalty (not the original's) changes the reward and nothing else:
// the same actions give the same observations, and each step's reward is the plain one minus the
// penalty for each lower leg lying flat then (a fall's -100 stays -100). Bad values are refused.
TEST(BipedalGait, ShinFlatPenaltyChargesFlatShinsOnly) {
  tpg::BipedalWalker a({{"physics", tpg::kBipedalPhysics23}});
  tpg::BipedalWalker b({{"physics", tpg::kBipedalPhysics23}, {"shin_flat_penalty", 0.25}});
  std::vector<double> oa(24), ob(24);
  a.reset(0, oa);
  b.reset(0, ob);
  // main_seed1's recorded actions scoot on a flat shin; zero torque ends in a fall.
  tpg::AgentFile f = tpg::read_agent_file(kAgents + "main_seed1.json");
  f.config.env.params["physics"] = tpg::kBipedalPhysics23;
  const tpg::Policy p = tpg::agent_policy(f.graph, f.root, f.config);
  auto runner = tpg::make_runner(f.config.env);
  tpg::EvalJob job;
  job.env = f.config.env;
  job.seed = 0;
  job.max_steps = 400;
  job.record_actions = true;
  const tpg::EvalResult r = runner->run(p, job);
  std::size_t charged = 0;
  for (std::size_t t = 0; t + 1 < r.length; ++t) {
    tpg::Action act;
    act.continuous = std::span<const double>(r.actions.data() + 4 * t, 4);
    const tpg::StepResult sa = a.step(act, oa), sb = b.step(act, ob);
    ASSERT_EQ(oa, ob) << "step " << t;
    std::size_t flat = 0;
    for (std::size_t leg : {2u, 4u}) flat += tpg::bipedal_lies_flat(a.body_state(leg).angle);
    EXPECT_DOUBLE_EQ(sb.reward, sa.reward - 0.25 * static_cast<double>(flat)) << "step " << t;
    charged += flat;
    if (sa.terminated) break;
  }
  EXPECT_GT(charged, 100u) << "main_seed1 scoots on a flat shin";
  tpg::BipedalWalker c({{"shin_flat_penalty", 1.0}}), d;
  c.reset(3, oa);
  d.reset(3, ob);
  const std::vector<double> zero(4, 0.0);
  tpg::Action act;
  act.continuous = zero;
  for (int t = 0; t < 400; ++t) {
    const tpg::StepResult sc = c.step(act, oa), sd = d.step(act, ob);
    if (sd.terminated) {
      EXPECT_EQ(sc.reward, -100.0);
      EXPECT_EQ(sd.reward, -100.0);
      break;
    }
  }
  EXPECT_THROW(tpg::BipedalWalker({{"shin_flat_penalty", -1.0}}), std::invalid_argument);
}

// shin_flat_end_steps (training shaping, not the original's): the episode ends, terminated with the
// step's own reward, at the first step where a lower leg has lain flat for k steps in a row, counted
// independently here from the plain walker's body angles; until then everything is the same.
TEST(BipedalGait, ShinFlatEndStepsEndsTheEpisodeOnAFlatRun) {
  constexpr std::uint32_t k = 25;
  tpg::AgentFile f = tpg::read_agent_file(kAgents + "main_seed1.json");
  f.config.env.params["physics"] = tpg::kBipedalPhysics23;
  const tpg::Policy p = tpg::agent_policy(f.graph, f.root, f.config);
  tpg::EvalJob job;
  job.env = f.config.env;
  job.seed = 0;
  job.max_steps = 600;
  job.record_actions = true;
  const tpg::EvalResult r = tpg::make_runner(f.config.env)->run(p, job);
  tpg::BipedalWalker a({{"physics", tpg::kBipedalPhysics23}});
  tpg::BipedalWalker b({{"physics", tpg::kBipedalPhysics23}, {"shin_flat_end_steps", double{k}}});
  std::vector<double> oa(24), ob(24);
  a.reset(0, oa);
  b.reset(0, ob);
  std::array<std::uint32_t, 2> run{};
  std::int64_t ended = -1;
  for (std::size_t t = 0; t + 1 < r.length; ++t) {
    tpg::Action act;
    act.continuous = std::span<const double>(r.actions.data() + 4 * t, 4);
    const tpg::StepResult sa = a.step(act, oa), sb = b.step(act, ob);
    ASSERT_EQ(oa, ob) << "step " << t;
    EXPECT_EQ(sa.reward, sb.reward) << "step " << t;
    bool flat_run = false;
    for (std::size_t side = 0; side < 2; ++side) {
      run[side] = tpg::bipedal_lies_flat(a.body_state(2 + 2 * side).angle) ? run[side] + 1 : 0;
      flat_run = flat_run || run[side] >= k;
    }
    EXPECT_EQ(sb.terminated, sa.terminated || flat_run) << "step " << t;
    if (flat_run) {
      ended = static_cast<std::int64_t>(t);
      break;
    }
    if (sa.terminated) break;
  }
  EXPECT_GT(ended, 0) << "main_seed1 lies on a flat shin for 25 steps in a row within 600 steps";
  // Reset clears the count: the same episode again ends at the same step.
  b.reset(0, ob);
  std::int64_t again = -1;
  for (std::size_t t = 0; t + 1 < r.length; ++t) {
    tpg::Action act;
    act.continuous = std::span<const double>(r.actions.data() + 4 * t, 4);
    if (b.step(act, ob).terminated) {
      again = static_cast<std::int64_t>(t);
      break;
    }
  }
  EXPECT_EQ(again, ended);
  EXPECT_THROW(tpg::BipedalWalker({{"shin_flat_end_steps", 2.5}}), std::invalid_argument);
  EXPECT_THROW(tpg::BipedalWalker({{"shin_flat_end_steps", -1.0}}), std::invalid_argument);
}

// shin_flat_end_window W with shin_flat_end_steps k: the episode ends at the first step where a lower
// leg has lain flat in k of its last W steps, counted here independently over the plain walker's body
// angles (a deque per leg); a gait that lies flat often but never k steps in a row is caught too.
TEST(BipedalGait, ShinFlatEndWindowCountsFlatStepsOverTheLastW) {
  constexpr std::uint32_t k = 40, w = 100;
  tpg::AgentFile f = tpg::read_agent_file(kAgents + "main_seed1.json");
  f.config.env.params["physics"] = tpg::kBipedalPhysics23;
  const tpg::Policy p = tpg::agent_policy(f.graph, f.root, f.config);
  tpg::EvalJob job;
  job.env = f.config.env;
  job.seed = 0;
  job.max_steps = 600;
  job.record_actions = true;
  const tpg::EvalResult r = tpg::make_runner(f.config.env)->run(p, job);
  tpg::BipedalWalker a({{"physics", tpg::kBipedalPhysics23}});
  tpg::BipedalWalker b(
      {{"physics", tpg::kBipedalPhysics23}, {"shin_flat_end_steps", double{k}}, {"shin_flat_end_window", double{w}}});
  tpg::BipedalWalker in_a_row({{"physics", tpg::kBipedalPhysics23}, {"shin_flat_end_steps", double{k}}});
  std::vector<double> oa(24), ob(24), oc(24);
  a.reset(0, oa);
  b.reset(0, ob);
  in_a_row.reset(0, oc);
  std::array<std::deque<bool>, 2> last;
  std::int64_t ended = -1, ended_in_a_row = -1;
  for (std::size_t t = 0; t + 1 < r.length && ended < 0; ++t) {
    tpg::Action act;
    act.continuous = std::span<const double>(r.actions.data() + 4 * t, 4);
    const tpg::StepResult sa = a.step(act, oa), sb = b.step(act, ob);
    if (ended_in_a_row < 0 && in_a_row.step(act, oc).terminated) ended_in_a_row = static_cast<std::int64_t>(t);
    ASSERT_EQ(oa, ob) << "step " << t;
    EXPECT_EQ(sa.reward, sb.reward) << "step " << t;
    bool caught = false;
    for (std::size_t side = 0; side < 2; ++side) {
      last[side].push_back(tpg::bipedal_lies_flat(a.body_state(2 + 2 * side).angle));
      if (last[side].size() > w) last[side].pop_front();
      caught = caught || std::count(last[side].begin(), last[side].end(), true) >= std::ptrdiff_t{k};
    }
    EXPECT_EQ(sb.terminated, sa.terminated || caught) << "step " << t;
    if (caught) ended = static_cast<std::int64_t>(t);
    if (sa.terminated) break;
  }
  EXPECT_GT(ended, 0) << "main_seed1 lies on a flat shin in 40 of 100 steps within 600 steps";
  // k of the last W is never later than k in a row.
  if (ended_in_a_row >= 0) {
    EXPECT_LE(ended, ended_in_a_row);
  }
  // Reset clears the window: the same episode ends at the same step again.
  b.reset(0, ob);
  std::int64_t again = -1;
  for (std::size_t t = 0; t + 1 < r.length; ++t) {
    tpg::Action act;
    act.continuous = std::span<const double>(r.actions.data() + 4 * t, 4);
    if (b.step(act, ob).terminated) {
      again = static_cast<std::int64_t>(t);
      break;
    }
  }
  EXPECT_EQ(again, ended);
  EXPECT_THROW(tpg::BipedalWalker({{"shin_flat_end_steps", 50.0}, {"shin_flat_end_window", 20.0}}),
               std::invalid_argument);
  EXPECT_THROW(tpg::BipedalWalker({{"shin_flat_end_window", 20.0}}), std::invalid_argument);
}
