// BipedalWalker episodes as pure functions of (seed, actions): replaying a recorded prefix from reset
// reaches exactly the recorded state (the mechanism of mid-episode starts, tpg-semantics.md section 5),
// and evaluation gives identical results with 1 and 2 threads.
#include <gtest/gtest.h>

#include <vector>

#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/eval/backend.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/variation.hpp"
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
