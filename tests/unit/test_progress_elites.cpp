// Progress elites (RunConfig::niche, issue 19): an episode's forward progress as the walker's own hull
// x says, the ranking and the truncation that passes over the elites, checked against independent
// readings of the rule; runs with them stay deterministic across thread counts and resume.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "run_checks.hpp"
#include "test_util.hpp"
#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/selection.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/evolve/variation.hpp"
#include "tpg/io/files.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

const char* kWalkerElites = R"(
algorithm = "tpg"
action = "program"
env = "BipedalWalker-v3"
periodic_inputs = "harness"
frames = 200
seed = 6
N = 16
G = 4
e = 2
rampancy = [2, 1, 2]
prog_maxInit = 16
actProg_maxInit = 16
checkpoint_every = 2
g_hh = 2
no_progress_steps = 40
no_progress_distance = 0.2
progress_elites = 4
)";

}  // namespace

TEST(ProgressElites, EpisodeProgressIsTheHullsMoveFromTheHandOver) {
  const RunConfig cfg = parse_config(
      "env = \"BipedalWalker-v3\"\naction = \"program\"\nN = 12\nperiodic_inputs = \"harness\"\n", "t.toml");
  const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
  Graph g;
  initial_population(g, v, 5);
  auto runner = make_runner(cfg.env);
  std::uint32_t moved = 0, fell = 0;
  for (TeamId r : g.roots()) {
    const Policy p = agent_policy(g, r, cfg);
    EvalJob full;
    full.env = cfg.env;
    full.seed = 3;
    full.max_steps = 250;
    full.record_actions = true;
    const EvalResult whole = runner->run(p, full);
    StepResult last;
    const std::vector<double> x = test::walker_hull_x(full.seed, whole.actions, whole.length, &last);
    EXPECT_EQ(whole.progress, x.back() - x.front());
    // A fall is the -100 step that terminates the episode (hull down, or behind the start).
    EXPECT_EQ(whole.fell, last.terminated && last.reward == -100.0);
    EXPECT_EQ(whole.terminated, last.terminated);
    fell += whole.fell;
    moved += std::fabs(whole.progress) > 0.1;
    if (whole.length <= 60) continue;
    // Handed over after 50 recorded steps: only the agent's part counts.
    EvalJob handed = full;
    handed.handover_step = 50;
    handed.prefix_actions.assign(whole.actions.begin(), whole.actions.begin() + 50 * 4);
    const EvalResult part = runner->run(p, handed);
    ASSERT_GT(part.length, 50u);
    const std::vector<double> xh = test::walker_hull_x(full.seed, part.actions, part.length);
    EXPECT_EQ(xh[50], x[50]);  // the same prefix
    EXPECT_EQ(part.progress, xh.back() - xh[50]);
  }
  EXPECT_GT(moved, 0u);  // the check saw hulls that moved
  EXPECT_GT(fell, 0u);   // and falls
  // Environments without progress() report none.
  const RunConfig cart = parse_config("env = \"CartPole-v1\"\naction = \"discrete\"\nN = 4\n", "c.toml");
  Graph gc;
  initial_population(gc, make_variation_context(cart, env_info(cart.env)), 5);
  EvalJob j;
  j.env = cart.env;
  j.seed = 1;
  const EvalResult cr = make_runner(cart.env)->run(agent_policy(gc, gc.roots().front(), cart), j);
  EXPECT_EQ(cr.progress, 0.0);
  EXPECT_TRUE(cr.terminated);  // the pole fell, but CartPole does not say what a fall is
  EXPECT_FALSE(cr.fell);
}

TEST(ProgressElites, RankByProgressThenUidAndTruncationPassesOverThem) {
  const RunConfig cfg = parse_config("env = \"BipedalWalker-v3\"\naction = \"program\"\nN = 20\n", "t.toml");
  const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
  Graph g;
  initial_population(g, v, 8);
  std::vector<TeamId> roots = g.roots();
  ASSERT_EQ(roots.size(), 20u);
  // Fitness rises with the index, progress falls (with a tie): the elites are the least fit roots.
  for (std::size_t i = 0; i < roots.size(); ++i) {
    Team& T = g.team(roots[i]);
    T.fitness = static_cast<double>(i);
    T.progress = i == 1 ? 100.0 : 100.0 - static_cast<double>(i);
  }
  g.team(roots[19]).progress.reset();  // no progress: never an elite
  const std::vector<TeamId> elites = progress_elites(g, 3);
  // Independent reading: sort by (progress desc, uid asc) over the roots that have both.
  std::vector<TeamId> expected;
  for (TeamId r : roots)
    if (g.team(r).progress) expected.push_back(r);
  std::stable_sort(expected.begin(), expected.end(), [&](TeamId a, TeamId b) {
    if (*g.team(a).progress != *g.team(b).progress) return *g.team(a).progress > *g.team(b).progress;
    return g.team(a).meta.uid < g.team(b).meta.uid;
  });
  expected.resize(3);
  EXPECT_EQ(elites, expected);
  EXPECT_EQ(progress_elites(g, 50).size(), 19u);
  EXPECT_TRUE(progress_elites(g, 0).empty());
  const std::set<std::uint64_t> elite_uids{g.team(elites[0]).meta.uid, g.team(elites[1]).meta.uid,
                                           g.team(elites[2]).meta.uid};
  std::map<std::uint64_t, double> fitness_of;
  for (TeamId r : roots) fitness_of[g.team(r).meta.uid] = *g.team(r).fitness;
  EXPECT_EQ(truncate_roots(g, 0.5, elites), 10u);  // floor(20 * 0.5), as without elites
  std::set<std::uint64_t> alive;
  for (TeamId r : g.roots()) alive.insert(g.team(r).meta.uid);
  ASSERT_EQ(alive.size(), 10u);
  for (std::uint64_t u : elite_uids) EXPECT_TRUE(alive.count(u)) << "elite " << u << " deleted";
  // The other survivors are the 7 fittest non-elites: fitness 13..19.
  for (const auto& [uid, f] : fitness_of)
    if (!elite_uids.count(uid)) {
      EXPECT_EQ(alive.count(uid) == 1, f >= 13.0) << "uid " << uid << " fitness " << f;
    }
}

TEST(ProgressElites, RunsAreThreadIndependentResumeAndKeepTheFurthest) {
  test::expect_thread_and_resume_identical(parse_config(kWalkerElites, "test.toml"), "elites", [](const fs::path& a) {
    EXPECT_NE(read_file(a / "checkpoint.json").find("\"progress\""), std::string::npos);
    EXPECT_NE(read_file(a / "config.toml").find("\nprogress_elites = 4\n"), std::string::npos);
  });

  // Generation 0 with and without the elites: the same roots play the same episodes (uids and
  // fitness agree), and as many survive; those that survive only with the elites are among the 4
  // furthest survivors (the generation's 4 furthest all survive), and those they displaced
  // were the least fit of the survivors without them.
  RunConfig on = parse_config(kWalkerElites, "test.toml");
  on.checkpoint_every = 0;
  on.evo.g_hh = 0;
  RunConfig off = on;
  off.niche.progress_elites = 0;
  const fs::path don = test::fresh_dir("elites", "on"), doff = test::fresh_dir("elites", "off");
  Trainer ton(on, don, 2), toff(off, doff, 2);
  ton.run_generation();
  toff.run_generation();
  // Survivors: the teams with a fitness (a child's learner may point at one, so it is not a root now).
  auto survivors = [](const Graph& g) {
    std::map<std::uint64_t, const Team*> s;
    for (TeamId r : g.team_ids())
      if (g.team(r).fitness) s[g.team(r).meta.uid] = &g.team(r);
    return s;
  };
  const auto s_on = survivors(ton.graph()), s_off = survivors(toff.graph());
  EXPECT_EQ(s_on.size(), s_off.size());
  // The 4 furthest survivors (the generation's 4 furthest all survived).
  std::vector<const Team*> by_progress;
  for (const auto& [uid, T] : s_on) by_progress.push_back(T);
  std::sort(by_progress.begin(), by_progress.end(), [](const Team* x, const Team* y) {
    if (*x->progress != *y->progress) return *x->progress > *y->progress;
    return x->meta.uid < y->meta.uid;
  });
  std::set<std::uint64_t> elite_uids;
  for (std::size_t i = 0; i < 4 && i < by_progress.size(); ++i) elite_uids.insert(by_progress[i]->meta.uid);
  double max_lost_fitness = -INFINITY, min_kept_fitness = INFINITY;
  std::uint32_t gained = 0;
  for (const auto& [uid, T] : s_on) {
    ASSERT_TRUE(T->progress.has_value());
    if (s_off.count(uid)) {
      EXPECT_EQ(*T->fitness, *s_off.at(uid)->fitness);
      min_kept_fitness = std::min(min_kept_fitness, *T->fitness);
    } else {
      ++gained;
      EXPECT_TRUE(elite_uids.count(uid)) << "uid " << uid << " survived only with the elites but is not one";
    }
  }
  for (const auto& [uid, T] : s_off) {
    EXPECT_FALSE(T->progress.has_value());  // kept only with the elites on
    if (!s_on.count(uid)) max_lost_fitness = std::max(max_lost_fitness, *T->fitness);
  }
  EXPECT_GT(gained, 0u) << "the elites changed nothing on this config";
  EXPECT_LE(max_lost_fitness, min_kept_fitness);
  fs::remove_all(don);
  fs::remove_all(doff);
}

TEST(ProgressElites, NoFallsCountsAFallenEpisodeAsNoProgress) {
  // Generation 0 with progress_elites_no_falls: every survivor's progress is the mean over its
  // training episodes, replayed here, of the hull's move, with 0 for the episodes that ended in a fall.
  // Every survivor is an elite here (12 = N - floor(N gap)), and the initial agents' programs are
  // long enough for many of them to fall within 250 steps.
  RunConfig cfg = parse_config(R"(
algorithm = "tpg"
action = "program"
env = "BipedalWalker-v3"
periodic_inputs = "harness"
frames = 250
seed = 3
N = 24
e = 2
progress_elites = 12
progress_elites_no_falls = true
checkpoint_every = 0
g_hh = 0
)",
                               "test.toml");
  const fs::path dir = test::fresh_dir("elites", "nofalls");
  Trainer t(cfg, dir, 2);
  t.run_generation();
  auto runner = make_runner(cfg.env);
  std::uint32_t checked = 0, with_falls = 0;
  for (TeamId r : t.graph().team_ids()) {
    const Team& T = t.graph().team(r);
    if (!T.fitness) continue;
    ASSERT_TRUE(T.progress.has_value());
    const Policy p = agent_policy(t.graph(), r, cfg);
    double x = 0, all = 0;
    for (const EpisodeRecord& ep : T.episodes) {
      EvalJob job;
      job.env = cfg.env;
      job.seed = ep.seed;
      job.max_steps = cfg.frames;
      job.progress_steps = cfg.saving.no_progress_steps;
      job.progress_distance = cfg.saving.no_progress_distance;
      const EvalResult res = runner->run(p, job);
      ASSERT_EQ(res.episode_return, ep.episode_return);  // the training episode, replayed
      x += res.fell ? 0.0 : res.progress;
      all += res.progress;
    }
    EXPECT_EQ(*T.progress, x / static_cast<double>(T.episodes.size()));
    with_falls += x != all;
    ++checked;
  }
  EXPECT_GT(checked, 0u);
  EXPECT_GT(with_falls, 0u) << "no survivor fell: the rule was not exercised";
  fs::remove_all(dir);
}
