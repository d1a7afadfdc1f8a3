// Survivor episodes (RunConfig::survivors, issue 33): a surviving root plays survivor_episodes more
// episodes each generation, up to a record of survivor_episodes_max, and its fitness is the mean of
// its whole record. Checked against an independent reading: every recorded episode replayed alone
// gives its recorded return, the records grow by exactly the rule, fitness is their mean, the seeds
// are the generations' slots; runs stay deterministic across thread counts and resume.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "run_checks.hpp"
#include "test_util.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/files.hpp"
#include "tpg/rng/streams.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

const char* kCartPoleSurvivors = R"(
algorithm = "tpg"
action = "discrete"
env = "CartPole-v1"
frames = 200
seed = 11
N = 24
G = 7
e = 3
rampancy = [3, 1, 3]
prog_maxInit = 16
checkpoint_every = 2
racing_episodes = 1
survivor_episodes = 2
survivor_episodes_max = 8
)";

const char* kWalkerSurvivors = R"(
algorithm = "tpg"
action = "program"
env = "BipedalWalker-v3"
periodic_inputs = "harness"
frames = 200
seed = 6
N = 16
G = 5
e = 2
rampancy = [2, 1, 2]
prog_maxInit = 16
actProg_maxInit = 16
checkpoint_every = 2
no_progress_steps = 40
no_progress_distance = 0.2
racing_episodes = 1
progress_elites = 3
progress_elites_no_falls = true
share_episodes = true
survivor_episodes = 1
survivor_episodes_max = 4
)";

// What a team's record must hold: the (generation, slot) of each of its episodes, in order.
using Expected = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

}  // namespace

TEST(SurvivorEpisodes, RecordsGrowByTheRuleAndFitnessIsTheirMean) {
  RunConfig cfg = parse_config(kCartPoleSurvivors, "test.toml");
  cfg.checkpoint_every = 0;
  const fs::path dir = test::fresh_dir("survivors", "rule");
  Trainer t(cfg, dir, 2);
  auto runner = make_runner(cfg.env);
  // Every team with a record, by uid, and the roots that the next generation evaluates (a root can
  // stop being one when a child's learner points at it, and become one again later).
  std::map<std::uint64_t, Expected> expected;
  std::set<std::uint64_t> roots;
  std::uint32_t grew = 0, full = 0, replayed = 0;
  const std::uint32_t cap = cfg.survivors.survivor_episodes_max;
  for (TeamId r : t.graph().roots()) roots.insert(t.graph().team(r).meta.uid);
  for (std::uint32_t g = 0; g < cfg.evo.G; ++g) {
    const GenerationStats st = t.run_generation();
    replayed += st.replayed;
    if (g == 0) {
      EXPECT_EQ(st.replayed, 0u);  // nobody has survived yet
    }
    // The rule, applied to what the previous generation left: a root without a record plays the e
    // slots; a root with one plays slots 0 and 1 until its record holds `cap`; other teams keep theirs.
    for (const std::uint64_t uid : roots) {
      Expected& x = expected[uid];
      if (x.empty()) {
        for (std::uint32_t k = 0; k < cfg.evo.e; ++k) x.emplace_back(g, k);
      } else {
        const std::size_t was = x.size();
        for (std::uint32_t k = 0; k < 2 && x.size() < cap; ++k) x.emplace_back(g, k);
        grew += x.size() > was;
      }
    }
    roots.clear();
    for (TeamId r : t.graph().roots()) roots.insert(t.graph().team(r).meta.uid);
    for (TeamId r : t.graph().team_ids()) {
      const Team& T = t.graph().team(r);
      if (!T.fitness) continue;  // a child of this generation's refill, evaluated in the next
      ASSERT_TRUE(expected.count(T.meta.uid)) << "uid " << T.meta.uid << " has a record it never played for";
      const Expected& x = expected.at(T.meta.uid);
      ASSERT_EQ(T.episodes.size(), x.size()) << "generation " << g << " uid " << T.meta.uid;
      full += T.episodes.size() == cap;
      // The fitness is the mean of the whole record, and each episode replayed alone gives its return.
      double sum = 0;
      std::set<std::uint64_t> seeds;
      for (std::size_t i = 0; i < T.episodes.size(); ++i) {
        const EpisodeRecord& e = T.episodes[i];
        EXPECT_EQ(e.seed, training_episode_seed(cfg.seed, x[i].first, x[i].second))
            << "uid " << T.meta.uid << " record " << i;
        seeds.insert(e.seed);
        sum += e.episode_return;
        EvalJob job;
        job.env = cfg.env;
        job.seed = e.seed;
        job.max_steps = cfg.frames;
        const EvalResult alone = runner->run(agent_policy(t.graph(), r, cfg), job);
        EXPECT_EQ(alone.episode_return, e.episode_return) << "uid " << T.meta.uid << " record " << i;
        EXPECT_EQ(alone.length, e.length);
      }
      EXPECT_EQ(seeds.size(), T.episodes.size());
      EXPECT_EQ(*T.fitness, sum / static_cast<double>(T.episodes.size())) << "uid " << T.meta.uid;
    }
    // Deleted teams leave the books.
    std::set<std::uint64_t> live;
    for (TeamId r : t.graph().team_ids()) live.insert(t.graph().team(r).meta.uid);
    std::erase_if(expected, [&](const auto& kv) { return !live.count(kv.first); });
  }
  EXPECT_GT(grew, 0u);
  EXPECT_GT(full, 0u) << "no root reached the cap in this run";
  EXPECT_GT(replayed, 0u);
  fs::remove_all(dir);
}

TEST(SurvivorEpisodes, OffTheFirstGenerationIsTheSameAndLaterOnesDiffer) {
  RunConfig on = parse_config(kCartPoleSurvivors, "test.toml");
  on.checkpoint_every = 0;
  RunConfig off = on;
  off.survivors = {};
  const fs::path don = test::fresh_dir("survivors", "on"), doff = test::fresh_dir("survivors", "off");
  Trainer ton(on, don, 1), toff(off, doff, 1);
  // Generation 0 has no survivors: the same evaluation; from generation 1 on, survivors' fitness is
  // over more episodes with the option and over their first e without it.
  ton.run_generation();
  toff.run_generation();
  auto fitness = [](const Trainer& t) {
    std::map<std::uint64_t, double> f;
    for (TeamId r : t.graph().roots()) f[t.graph().team(r).meta.uid] = *t.graph().team(r).fitness;
    return f;
  };
  EXPECT_EQ(fitness(ton), fitness(toff));
  ton.run_generation();
  toff.run_generation();
  std::uint32_t longer = 0;
  for (TeamId r : toff.graph().roots()) EXPECT_LE(toff.graph().team(r).episodes.size(), off.evo.e);
  for (TeamId r : ton.graph().roots()) longer += ton.graph().team(r).episodes.size() > on.evo.e;
  EXPECT_GT(longer, 0u);
  EXPECT_NE(read_file(don / "config.toml").find("\nsurvivor_episodes = 2\nsurvivor_episodes_max = 8\n"),
            std::string::npos);
  EXPECT_EQ(read_file(doff / "config.toml").find("survivor_episodes"), std::string::npos);
  fs::remove_all(don);
  fs::remove_all(doff);
}

// survivor_episodes_from_steps: until the run has spent that many steps it is the run without
// survivor episodes, generation for generation (every root's fitness and record the same); the
// first generation that starts at or past it grows survivors' records, and the config round-trips.
TEST(SurvivorEpisodes, LateStartIsTheRunWithoutThemUntilItsStepCount) {
  RunConfig late = parse_config(kCartPoleSurvivors, "test.toml");
  late.checkpoint_every = 0;
  late.saving.max_env_steps = 1'000'000;
  RunConfig off = late;
  off.survivors = {};
  // Past generation 2's steps: found by playing the run without them.
  const fs::path dprobe = test::fresh_dir("survivors", "probe");
  {
    Trainer probe(off, dprobe, 1);
    probe.run_generation();
    probe.run_generation();
    late.survivors.survivor_episodes_from_steps = probe.env_steps() + 1;
  }
  const fs::path dl = test::fresh_dir("survivors", "late"), doff = test::fresh_dir("survivors", "off2");
  Trainer tl(late, dl, 1), toff(off, doff, 1);
  auto records = [](const Trainer& t) {
    std::map<std::uint64_t, std::pair<double, std::size_t>> f;
    for (TeamId r : t.graph().roots())
      f[t.graph().team(r).meta.uid] = {*t.graph().team(r).fitness, t.graph().team(r).episodes.size()};
    return f;
  };
  std::uint32_t g = 0;
  for (; g < 4 && tl.env_steps() < late.survivors.survivor_episodes_from_steps; ++g) {
    tl.run_generation();
    toff.run_generation();
    ASSERT_EQ(records(tl), records(toff)) << "generation " << g;
    ASSERT_EQ(tl.env_steps(), toff.env_steps());
  }
  ASSERT_EQ(g, 3u);  // generations 0-2 start below the step count, generation 3 at or past it
  tl.run_generation();
  toff.run_generation();
  std::uint32_t longer = 0;
  for (TeamId r : tl.graph().roots()) longer += tl.graph().team(r).episodes.size() > late.evo.e;
  EXPECT_GT(longer, 0u);
  EXPECT_NE(records(tl), records(toff));
  EXPECT_EQ(parse_config(read_file(dl / "config.toml"), "config.toml"), late);
  EXPECT_NE(read_file(dl / "config.toml").find("\nsurvivor_episodes_from_steps = "), std::string::npos);
  fs::remove_all(dl);
  fs::remove_all(doff);
  fs::remove_all(dprobe);
}

TEST(SurvivorEpisodes, RunsAreThreadIndependentAndResumeByteIdentically) {
  for (const char* text : {kCartPoleSurvivors, kWalkerSurvivors}) {
    const RunConfig cfg = parse_config(text, "test.toml");
    test::expect_thread_and_resume_identical(cfg, "survivors", [&](const fs::path& a) {
      EXPECT_EQ(parse_config(read_file(a / "config.toml"), "config.toml"), cfg);
    }, {.stop = 3, .stop_from = {}, .after_first = {}, .on_resume = {}, .top = 5});
  }
}
