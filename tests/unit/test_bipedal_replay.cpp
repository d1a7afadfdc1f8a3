// BipedalWalker episodes as pure functions of (seed, actions): replaying a recorded prefix from reset
// reaches exactly the recorded state (the mechanism of mid-episode starts, tpg-semantics.md section 5),
// and evaluation gives identical results with 1 and 2 threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "tpg/envs/bipedal/bipedal_replay.hpp"
#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/eval/backend.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/variation.hpp"
#include "tpg/io/files.hpp"
#include "tpg/rng/streams.hpp"

using namespace tpg;

namespace {

void expect_same_bodies(const BipedalWalkerBase& a, const BipedalWalkerBase& b) {
  for (std::size_t i = 0; i < 5; ++i) {
    const BipedalBodyState s = a.body_state(i), t = b.body_state(i);
    EXPECT_EQ(s.x, t.x) << "body " << i;
    EXPECT_EQ(s.y, t.y) << "body " << i;
    EXPECT_EQ(s.angle, t.angle) << "body " << i;
    EXPECT_EQ(s.vx, t.vx) << "body " << i;
    EXPECT_EQ(s.vy, t.vy) << "body " << i;
    EXPECT_EQ(s.omega, t.omega) << "body " << i;
  }
}

}  // namespace

TEST(BipedalReplay, ReplayingAPrefixReachesExactlyTheRecordedState) {
  for (bool hardcore : {false, true}) {
    std::unique_ptr<BipedalWalkerBase> a, b;
    if (hardcore) {
      a = std::make_unique<BipedalWalkerHardcore>();
      b = std::make_unique<BipedalWalkerHardcore>();
    } else {
      a = std::make_unique<BipedalWalker>();
      b = std::make_unique<BipedalWalker>();
    }
    std::vector<double> obs_a(24), obs_b(24);
    Rng rng = make_stream(5, Purpose::kEnvAction, 0, 0);
    a->reset(11, obs_a);
    std::vector<double> actions;
    const int k = 150;
    for (int t = 0; t < k; ++t) {
      double act[4];
      for (double& v : act) v = rng.uniform(-1.0, 1.0);
      actions.insert(actions.end(), act, act + 4);
      Action x;
      x.continuous = std::span<const double>(act, 4);
      a->step(x, obs_a);
    }
    // A different episode first, so the replaying instance has history of its own.
    b->reset(3, obs_b);
    for (int t = 0; t < 20; ++t) {
      const double zero[4] = {0.5, -0.5, 0.5, -0.5};
      Action x;
      x.continuous = std::span<const double>(zero, 4);
      b->step(x, obs_b);
    }
    b->reset(11, obs_b);
    for (int t = 0; t < k; ++t) {
      Action x;
      x.continuous = std::span<const double>(actions.data() + 4 * t, 4);
      b->step(x, obs_b);
    }
    EXPECT_EQ(obs_a, obs_b) << (hardcore ? "hardcore" : "normal");
    expect_same_bodies(*a, *b);
    EXPECT_EQ(a->elapsed_steps(), b->elapsed_steps());
  }
}

TEST(BipedalReplay, EvaluationIsIdenticalWithOneAndTwoThreads) {
  const RunConfig cfg = parse_config(
      "env = \"BipedalWalker-v3\"\naction = \"program\"\nN = 6\nprog_maxInit = 32\nactProg_maxInit = 32\n", "t.toml");
  const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
  Graph g;
  initial_population(g, v, 8);
  std::vector<Policy> policies;
  for (TeamId r : g.roots()) policies.push_back(agent_policy(g, r, cfg));
  std::vector<EvalJob> jobs;
  for (std::uint32_t a = 0; a < policies.size(); ++a)
    for (std::uint64_t s = 0; s < 3; ++s) {
      EvalJob j;
      j.job_id = jobs.size();
      j.agent.index = a;
      j.env = cfg.env;
      j.seed = 100 + s;
      j.max_steps = 300;
      j.record_actions = true;
      jobs.push_back(j);
    }
  std::vector<EvalResult> one(jobs.size()), two(jobs.size());
  make_tbb_backend(1)->evaluate(policies, jobs, one);
  make_tbb_backend(2)->evaluate(policies, jobs, two);
  EXPECT_EQ(one, two);
  // And against a plain sequential runner.
  auto runner = make_runner(cfg.env);
  for (std::size_t i = 0; i < jobs.size(); ++i) EXPECT_EQ(runner->run(policies[jobs[i].agent.index], jobs[i]), one[i]);
}

// Open-loop replay of the 24 champion episodes recorded in the original (Gymnasium on pybox2d 2.3;
// tests/data/bipedal/champion_replay.json holds their first 300 steps, written by
// scripts/make_bipedal_replay_data.py). The figures are pinned so that neither physics can get worse
// unnoticed: under "2.4.1" exactly (it is frozen), under "2.3" as lower bounds on how long the hull
// stays within 1 cm and 10 cm of the recording. `tpg bipedal-replay` prints the same table.
namespace {

const BipedalTraces& champion_traces() {
  static const BipedalTraces t = read_bipedal_traces(std::string(TPG_TEST_DATA_DIR) + "/bipedal/champion_replay.json");
  return t;
}

// Four main-job champions' episodes in the original (seeds 0, 1, 2; issue 33), first 300 steps.
const BipedalTraces& main_job_traces() {
  static const BipedalTraces t = read_bipedal_traces(std::string(TPG_TEST_DATA_DIR) + "/bipedal/main_job_replay.json");
  return t;
}

struct DriftSummary {
  std::vector<std::uint32_t> first_1cm, first_10cm, first_divergence;
  double mean_1cm = 0, mean_10cm = 0;
};

DriftSummary replay_all(double physics, const BipedalTraces& t = champion_traces()) {
  DriftSummary s;
  for (const BipedalTraceEpisode& e : t.episodes) {
    const BipedalReplayDrift d = replay_open_loop(t, e, {{"physics", physics}});
    const std::uint32_t a = d.first_1cm ? d.first_1cm : d.steps + 1, b = d.first_10cm ? d.first_10cm : d.steps + 1;
    s.first_1cm.push_back(a);
    s.first_10cm.push_back(b);
    s.first_divergence.push_back(d.first_divergence);
    s.mean_1cm += static_cast<double>(a) / t.episodes.size();
    s.mean_10cm += static_cast<double>(b) / t.episodes.size();
    std::printf("[bipedal] replay physics %g %s seed %llu: 1 cm at %u, 10 cm at %u, first divergence %u (%s %+.4f)\n",
                physics, e.run.c_str(), static_cast<unsigned long long>(e.seed), a, b, d.first_divergence,
                d.quantity.c_str(), d.difference);
  }
  std::printf("[bipedal] replay physics %g: mean first step off by 1 cm %.1f, by 10 cm %.1f\n", physics, s.mean_1cm,
              s.mean_10cm);
  return s;
}

}  // namespace

TEST(BipedalReplay, ChampionTracesLoad) {
  const BipedalTraces& t = champion_traces();
  ASSERT_EQ(t.episodes.size(), 24u);
  EXPECT_EQ(t.internal_names.front(), "hull_x");
  for (const BipedalTraceEpisode& e : t.episodes) {
    EXPECT_EQ(e.steps(), std::min<std::size_t>(300, e.length));
    EXPECT_EQ(e.internals.size(), e.steps() * t.internal_names.size());
  }
}

// Physics "2.4.1" is frozen (the port before issue 12): its drift is pinned exactly. Measured with the
// full 1600-step traces too (`tpg bipedal-replay`): mean first step off by 1 cm 12.2, by 10 cm 37.3,
// and every episode's pose already differs by more than 1e-3 after step 1.
TEST(BipedalReplay, OpenLoopDriftUnder241IsPinned) {
  const std::vector<std::uint32_t> first_1cm{21, 19, 19, 24, 23, 24, 1, 1, 1, 17, 17, 17,
                                             23, 23, 23, 1,  1,  1,  1, 1, 1, 11, 11, 11};
  const std::vector<std::uint32_t> first_10cm{53, 53, 52, 105, 54, 139, 11, 12, 12, 36, 70, 35,
                                              41, 40, 41, 4,   4,  4,   12, 12, 12, 31, 31, 31};
  const DriftSummary s = replay_all(kBipedalPhysics241);
  EXPECT_EQ(s.first_1cm, first_1cm);
  EXPECT_EQ(s.first_10cm, first_10cm);
}

// Physics "2.3" (the default before "2.3.10"): pinned as bounds, so it cannot get worse. Measured: mean first step off
// by 1 cm 22.8 (2.4.1: 12.2), by 10 cm 59.0 (37.3); no episode diverges at step 1 any more (first
// pose difference above 1e-3 at steps 2..24, mean 11.5; 2.4.1: all at step 1), and the joint angles there are
// within 0.11 rad of the recording (2.4.1: up to 1.62, the knees at step 1).
TEST(BipedalReplay, OpenLoopDriftUnder23IsPinned) {
  const DriftSummary s = replay_all(kBipedalPhysics23);
  EXPECT_GE(s.mean_1cm, 22.5);
  EXPECT_GE(s.mean_10cm, 58.5);
  const BipedalTraces& t = champion_traces();
  double mean_div = 0.0, worst_joint = 0.0;
  for (const BipedalTraceEpisode& e : t.episodes) {
    const BipedalReplayDrift d = replay_open_loop(t, e, {{"physics", kBipedalPhysics23}});
    EXPECT_GE(d.first_divergence, 2u) << e.run << " seed " << e.seed;
    mean_div += static_cast<double>(d.first_divergence) / t.episodes.size();
    for (std::size_t j = 0; j < 4; ++j)
      worst_joint = std::max(worst_joint, std::fabs(d.port_joint_angles[j] - d.original_joint_angles[j]));
  }
  std::printf("[bipedal] replay physics 2.3: mean first divergence step %.1f, joint angles there within %.3f\n",
              mean_div, worst_joint);
  EXPECT_GE(mean_div, 11.5);
  EXPECT_LE(worst_joint, 0.11);
}

// Physics "2.3.10" (the default; docs/fidelity.md, mechanism 4: 2.3's end of the position iterations
// on top of "2.3"): pinned as bounds. Measured: mean first step off by 1 cm 31.7 ("2.3": 22.8), by
// 10 cm 66.5 (59.0) on these 300-step episodes; still no episode diverges at step 1.
TEST(BipedalReplay, OpenLoopDriftUnder2310IsPinned) {
  const DriftSummary s = replay_all(kBipedalPhysics2310);
  EXPECT_GE(s.mean_1cm, 31.5);
  EXPECT_GE(s.mean_10cm, 66.0);
  for (std::uint32_t d : s.first_divergence) EXPECT_GE(d, 2u);
}

// The four main-job champions of issue 33 (trained under "2.3"). Under "2.3" the first pose
// difference above 1e-3 comes at step 8 (main_seed1: the knee that overshot its upper limit in the air
// is put back to exactly upper + b2_angularSlop = -0.0651 in the original, short of it by 2.4.1's test
// in ours), 21-28 (main_seed2, a knee at rest at lower - slop) and 15 (main_seed15, the same); "2.3"
// is frozen, so these are exact. Under "2.3.10" those come at the next mechanism (main_seed1: the
// landing at step 32; main_seed2: 44-56; main_seed15: 32-52), pinned as bounds so they cannot get
// worse. main_seed12 still parts at step 3 (a knee 0.0014 rad off, no limit near: not mechanism 4).
TEST(BipedalReplay, MainJobChampionsFirstDivergencesArePinned) {
  const BipedalTraces& t = main_job_traces();
  ASSERT_EQ(t.episodes.size(), 12u);
  const DriftSummary v23 = replay_all(kBipedalPhysics23, t);
  EXPECT_EQ(v23.first_divergence, (std::vector<std::uint32_t>{8, 8, 8, 21, 28, 28, 3, 3, 3, 15, 15, 15}));
  EXPECT_EQ(v23.first_1cm, (std::vector<std::uint32_t>{49, 37, 38, 81, 57, 37, 42, 43, 43, 45, 45, 48}));
  const DriftSummary v2310 = replay_all(kBipedalPhysics2310, t);
  const std::vector<std::uint32_t> divergence{32, 37, 36, 56, 44, 47, 3, 3, 3, 52, 50, 32};
  const std::vector<std::uint32_t> off_1cm{49, 37, 38, 83, 71, 83, 45, 48, 46, 53, 52, 47};
  for (std::size_t i = 0; i < t.episodes.size(); ++i) {
    EXPECT_GE(v2310.first_divergence[i], divergence[i]) << t.episodes[i].run << " seed " << t.episodes[i].seed;
    EXPECT_GE(v2310.first_1cm[i], off_1cm[i]) << t.episodes[i].run << " seed " << t.episodes[i].seed;
  }
}

// Mechanism 4 itself: main_seed1's knee 0 overshoots its upper limit (-0.1) in the air at step 7 and
// at step 8 the original puts it at exactly upper + b2_angularSlop; "2.3.10" does too, "2.3" stops
// short (2.4.1's test: within 2 b2_angularSlop).
TEST(BipedalReplay, KneeAtItsLimitComesToRestAtTheSlopAsIn23) {
  const BipedalTraces& t = main_job_traces();
  const BipedalTraceEpisode& e = t.episodes.front();
  ASSERT_EQ(e.run, "main_seed1");
  const std::size_t knee0 = static_cast<std::size_t>(
      std::find(t.internal_names.begin(), t.internal_names.end(), "knee0_angle") - t.internal_names.begin());
  ASSERT_LT(knee0, t.internal_names.size());
  const float recorded = e.internals[7 * t.internal_names.size() + knee0];  // after step 8
  const double slop = 2.0 / 180.0 * 3.14159265359;  // Box2D's b2_angularSlop
  EXPECT_NEAR(recorded, -0.1 + slop, 1e-6);
  for (const double physics : {kBipedalPhysics23, kBipedalPhysics2310}) {
    BipedalWalker env({{"physics", physics}});
    std::vector<double> obs(24);
    env.reset(e.seed, obs);
    for (std::size_t k = 0; k < 8; ++k) {
      std::array<double, 4> act{};
      for (std::size_t i = 0; i < 4; ++i) act[i] = static_cast<double>(e.commands[k][i]) / 80.0;
      Action a;
      a.continuous = std::span<const double>(act.data(), 4);
      env.step(a, obs);
    }
    const double knee = env.joint_state(1)[0];
    if (physics == kBipedalPhysics2310)
      EXPECT_NEAR(knee, recorded, 1e-5);
    else
      EXPECT_GT(std::fabs(knee - recorded), 4e-4) << "2.3 is frozen: it stops short of the slop";
  }
}

// Champion files written before the physics parameter existed (no `physics` in their config) load as
// "2.4.1", the physics they were trained in, and reproduce their recorded training episodes exactly;
// --env-param physics=2.3 (set_env_param) plays them under the faithful physics instead.
TEST(BipedalReplay, OlderChampionFilesPlayUnderThePhysicsTheyWereTrainedIn) {
  AgentFile f = read_agent_file(std::string(TPG_TEST_DATA_DIR) + "/bipedal/legacy_champion_sbbr_seed5.json");
  ASSERT_EQ(f.config.env.params.at("physics"), kBipedalPhysics241);
  const Policy p = agent_policy(f.graph, f.root, f.config);
  const Team& root = f.graph.team(f.root);
  ASSERT_TRUE(root.fitness.has_value());
  ASSERT_EQ(root.episodes.size(), 3u);
  auto runner = make_runner(f.config.env);
  double mean = 0.0;
  for (const auto& ep : root.episodes) {
    EvalJob job;
    job.env = f.config.env;
    job.seed = ep.seed;
    job.max_steps = f.config.frames;
    const EvalResult r = runner->run(p, job);
    EXPECT_EQ(r.episode_return, ep.episode_return) << "seed " << ep.seed;
    mean += r.episode_return / 3.0;
  }
  EXPECT_NEAR(mean, *root.fitness, 1e-9);
  EXPECT_EQ(set_env_param(f.config.env, "physics=2.3"), "2.4.1");
  EXPECT_EQ(f.config.env.params.at("physics"), kBipedalPhysics23);
  EXPECT_THROW(set_env_param(f.config.env, "physics=2.4"), std::invalid_argument);
}
