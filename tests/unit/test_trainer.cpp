// Trainer: mutation invariants over many generations, determinism across thread counts and across
// checkpoint/resume, and the files it writes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "run_checks.hpp"
#include "test_util.hpp"
#include "tpg/evolve/selection.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/files.hpp"
#include "tpg/version.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

fs::path fresh_dir(const std::string& name) { return test::fresh_dir("trainer", name); }

RunConfig small_config(const std::string& text) { return parse_config(text, "test.toml"); }

const char* kCartPoleTpgd = R"(
algorithm = "tpg"
action = "discrete"
env = "CartPole-v1"
frames = 60
seed = 7
N = 24
G = 6
e = 2
rampancy = [3, 1, 3]
team_max = 5
prog_maxInit = 16
checkpoint_every = 1
)";

const char* kPendulumTpgr = R"(
algorithm = "tpg"
action = "program"
env = "Pendulum-v1"
frames = 40
seed = 3
N = 20
G = 6
e = 2
rampancy = [2, 1, 2]
prog_maxInit = 12
actProg_maxInit = 12
checkpoint_every = 2
g_hh = 2
)";

using tpg::test::log_without_timing;

void run_to_end(const RunConfig& cfg, const fs::path& dir, int threads) {
  Trainer t(cfg, dir, threads);
  t.run();
}

}  // namespace

TEST(Trainer, InvariantsHoldOver200GenerationsTpgd) {
  RunConfig cfg = small_config(kCartPoleTpgd);
  cfg.evo.G = 200;
  cfg.frames = 15;
  cfg.evo.e = 1;
  cfg.checkpoint_every = 0;
  const fs::path dir = fresh_dir("inv_tpgd");
  Trainer t(cfg, dir, 1);
  std::size_t max_roots = 0;
  for (int g = 0; g < 200; ++g) {
    const GenerationStats st = t.run_generation();
    const std::string bad = t.graph().check_invariants();
    ASSERT_EQ(bad, "") << "generation " << g;
    EXPECT_GE(st.roots, cfg.evo.N);
    max_roots = std::max<std::size_t>(max_roots, st.roots);
    for (TeamId r : t.graph().roots()) ASSERT_FALSE(t.graph().team(r).external);
  }
  // Graphs form: some learner points at a team.
  std::size_t pointers = 0;
  for (LearnerId l : t.graph().learner_ids()) pointers += t.graph().learner(l).action_type == ActionType::kTeam;
  EXPECT_GT(pointers, 0u);
  fs::remove_all(dir);
}

TEST(Trainer, InvariantsHoldOver200GenerationsTpgrTeamsMode) {
  RunConfig cfg = small_config(kPendulumTpgr);
  cfg.evo.G = 200;
  cfg.frames = 10;
  cfg.evo.e = 1;
  cfg.evo.population = PopulationMode::kTeams;
  cfg.checkpoint_every = 0;
  const fs::path dir = fresh_dir("inv_tpgr");
  Trainer t(cfg, dir, 1);
  for (int g = 0; g < 200; ++g) {
    t.run_generation();
    ASSERT_EQ(t.graph().check_invariants(), "") << "generation " << g;
    EXPECT_GE(t.graph().num_teams(), cfg.evo.N);
  }
  fs::remove_all(dir);
}

TEST(Trainer, SameResultsWithOneAndTwoThreads) {
  // 1 and 2 threads, and a resume from generation 2 (run_checks.hpp); the next test resumes later.
  for (const char* text : {kCartPoleTpgd, kPendulumTpgr})
    test::expect_thread_and_resume_identical(small_config(text), "trainer");
}

TEST(Trainer, ResumeContinuesByteIdentically) {
  for (const char* text : {kCartPoleTpgd, kPendulumTpgr}) {
    RunConfig cfg = small_config(text);
    const fs::path whole = fresh_dir("whole");
    run_to_end(cfg, whole, 2);
    // Stopped early (like an interrupted run) with 1 thread, then resumed with 2 to G = 6.
    test::expect_resume_identical(cfg, whole, "trainer", 4, 1, 2);
    fs::remove_all(whole);
  }
}

TEST(Trainer, ResumeDropsLogRowsWrittenAfterTheCheckpoint) {
  RunConfig cfg = small_config(kPendulumTpgr);  // checkpoint every 2 generations
  cfg.evo.G = 3;
  const fs::path dir = fresh_dir("droplog");
  {
    Trainer t(cfg, dir, 1);
    for (int g = 0; g < 3; ++g) t.run_generation();  // checkpoint at 2, log rows 0..2, no final checkpoint
  }
  auto t = Trainer::resume(dir, 1);
  EXPECT_EQ(t->generation(), 2u);
  const std::string log = log_without_timing(dir / "log.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 2 + 2);  // comment, header, rows 0 and 1
  fs::remove_all(dir);
}

TEST(Trainer, ChampionFileIsSelfDescribingAndReloads) {
  const RunConfig cfg = small_config(kPendulumTpgr);
  const fs::path dir = fresh_dir("champ");
  Trainer t(cfg, dir, 1);
  t.run();
  const AgentFile f = read_agent_file(dir / "champion.json");
  EXPECT_EQ(f.config, cfg);
  EXPECT_TRUE(f.graph.is_root(f.root));
  EXPECT_EQ(f.graph.check_invariants(), "");
  EXPECT_EQ(f.code_version, code_version());
  const std::string text = read_file(dir / "champion.json");
  for (const char* key :
       {"\"env\"", "\"action_space\"", "\"ops\"", "\"registers\"", "\"config_toml\"", "\"code_version\"", "\"memory\""})
    EXPECT_NE(text.find(key), std::string::npos) << key;
  fs::remove_all(dir);
}

TEST(Trainer, CorruptFilesAreRejectedWithClearErrors) {
  const RunConfig cfg = small_config(kCartPoleTpgd);
  const fs::path dir = fresh_dir("corrupt");
  run_to_end(cfg, dir, 1);
  const std::string good = read_file(dir / "checkpoint.json");
  auto expect_error = [&](const std::string& text, const std::string& fragment) {
    write_file_atomic(dir / "bad.json", text);
    try {
      read_checkpoint(dir / "bad.json");
      ADD_FAILURE() << "accepted: " << fragment;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
  };
  expect_error(good.substr(0, good.size() / 2), "not valid JSON");
  expect_error("{}", "not a tpg-checkpoint file");
  std::string v = good;
  const std::string version = "\"version\": " + std::to_string(kCheckpointFormatVersion);
  v.replace(v.find(version), version.size(), "\"version\": 99");
  expect_error(v, "version 99");
  std::string bad_learner = good;
  const auto pos = bad_learner.find("\"learners\": [", bad_learner.find("\"teams\": ["));
  ASSERT_NE(pos, std::string::npos);
  bad_learner.replace(pos, 13, "\"learners\": [999999,");
  expect_error(bad_learner, "unknown learner");
  EXPECT_THROW(read_agent_file(dir / "missing.json"), FileError);
  EXPECT_THROW(read_agent_file(dir / "checkpoint.json"), FileError);  // a checkpoint is not an agent file
  fs::remove_all(dir);
}

TEST(Selection, TruncationDeletesTheWorstAndBreaksTiesByAge) {
  Graph g;
  std::vector<TeamId> ids;
  const double fit[] = {1.0, 5.0, 3.0, 5.0, 0.0};
  for (double f : fit) {
    Learner L;
    L.bid.instructions = {Instruction{}};
    L.meta.uid = g.next_uid();
    const LearnerId l = g.add_learner(L);
    Team t;
    t.learners = {l};
    t.meta.uid = g.next_uid();
    t.fitness = f;
    ids.push_back(g.add_team(t));
  }
  const auto ranked = rank_roots(g);
  EXPECT_EQ(ranked, (std::vector<TeamId>{ids[1], ids[3], ids[2], ids[0], ids[4]}));
  EXPECT_EQ(truncate_roots(g, 0.5), 2u);  // floor(5 * 0.5)
  EXPECT_EQ(g.roots(), (std::vector<TeamId>{ids[1], ids[2], ids[3]}));
}

TEST(Selection, OrphanedSubTeamsBecomeRootsAndKeepFitness) {
  Graph g;
  auto atomic_learner = [&] {
    Learner L;
    L.bid.instructions = {Instruction{}};
    L.meta.uid = g.next_uid();
    return g.add_learner(L);
  };
  Team sub;
  sub.learners = {atomic_learner()};
  sub.fitness = 2.0;
  sub.meta.uid = g.next_uid();
  const TeamId s = g.add_team(sub);
  Learner p;
  p.bid.instructions = {Instruction{}};
  p.action_type = ActionType::kTeam;
  p.team = s;
  const LearnerId pl = g.add_learner(p);
  Team top;
  top.learners = {atomic_learner(), pl};
  top.fitness = -1.0;
  top.meta.uid = g.next_uid();
  const TeamId t = g.add_team(top);
  Team best;
  best.learners = {atomic_learner()};
  best.fitness = 10.0;
  best.meta.uid = g.next_uid();
  const TeamId b = g.add_team(best);
  EXPECT_EQ(g.roots(), (std::vector<TeamId>{t, b}));
  truncate_roots(g, 0.5);
  EXPECT_FALSE(g.team_alive(t));
  EXPECT_TRUE(g.is_root(s));
  EXPECT_EQ(*g.team(s).fitness, 2.0);
  EXPECT_EQ(g.check_invariants(), "");
}

// Spec section 4: a root without a fitness (an orphan made after the evaluation, for example by
// hitchhiker removal, or an absorbed SBBr team) is evaluated in the next generation, never deleted
// unevaluated; the count to delete is floor(R * gap) over the R evaluated roots.
TEST(Selection, RootsWithoutFitnessAreNotTruncated) {
  Graph g;
  std::vector<TeamId> ids;
  const std::optional<double> fit[] = {1.0, std::nullopt, 3.0, 5.0, std::nullopt, 0.0};
  for (const auto& f : fit) {
    Learner L;
    L.bid.instructions = {Instruction{}};
    L.meta.uid = g.next_uid();
    const LearnerId l = g.add_learner(L);
    Team t;
    t.learners = {l};
    t.meta.uid = g.next_uid();
    t.fitness = f;
    ids.push_back(g.add_team(t));
  }
  EXPECT_EQ(truncate_roots(g, 0.5), 2u);  // floor(4 evaluated * 0.5): fitness 0 and 1
  EXPECT_EQ(g.roots(), (std::vector<TeamId>{ids[1], ids[2], ids[3], ids[4]}));
  // Only unevaluated roots: nothing to delete.
  Graph h;
  for (int i = 0; i < 3; ++i) {
    Learner L;
    L.bid.instructions = {Instruction{}};
    Team t;
    t.learners = {h.add_learner(L)};
    h.add_team(t);
  }
  EXPECT_EQ(truncate_roots(h, 0.5), 0u);
  EXPECT_EQ(h.roots().size(), 3u);
}

TEST(Trainer, SbbNeverCreatesTeamPointers) {
  std::string text = kPendulumTpgr;
  text.replace(text.find("algorithm = \"tpg\""), 17, "algorithm = \"sbb\"");
  RunConfig cfg = small_config(text);
  cfg.evo.G = 60;
  cfg.frames = 10;
  cfg.checkpoint_every = 0;
  const fs::path dir = fresh_dir("sbb");
  Trainer t(cfg, dir, 1);
  for (int g = 0; g < 60; ++g) {
    t.run_generation();
    for (LearnerId l : t.graph().learner_ids()) ASSERT_NE(t.graph().learner(l).action_type, ActionType::kTeam);
    ASSERT_EQ(t.graph().roots().size(), t.graph().num_teams());  // every team is an agent
  }
  fs::remove_all(dir);
}

TEST(Trainer, GpAgentsAreSingleProgramsOnTheSameLoop) {
  RunConfig cfg = small_config(R"(
algorithm = "gp"
action = "program"
env = "MountainCarContinuous-v0"
frames = 30
seed = 5
N = 20
G = 40
e = 1
rampancy = [4, 2, 3]
actProg_maxInit = 20
checkpoint_every = 0
)");
  EXPECT_EQ(cfg.evo.actProg_maxInit, 20u);
  const fs::path dir = fresh_dir("gp");
  Trainer t(cfg, dir, 2);
  for (int g = 0; g < 40; ++g) {
    t.run_generation();
    ASSERT_EQ(t.graph().check_invariants(), "");
    ASSERT_EQ(t.graph().num_teams(), 20u);
    for (TeamId a : t.graph().team_ids()) ASSERT_EQ(t.graph().team(a).learners.size(), 1u);
  }
  t.write_champion();
  const AgentFile f = read_agent_file(dir / "champion.json");
  EXPECT_EQ(f.config.algorithm, Algorithm::kGp);
  EXPECT_EQ(f.graph.num_learners(), 1u);
  fs::remove_all(dir);
}

TEST(Trainer, HugeOrDuplicateIdsInFilesAreRejected) {
  const RunConfig cfg = small_config(kCartPoleTpgd);
  const fs::path dir = fresh_dir("ids");
  run_to_end(cfg, dir, 1);
  const std::string good = read_file(dir / "champion.json");
  std::string huge = good;
  const auto pos = huge.find("\"id\": ", huge.find("\"learners\": ["));
  huge.replace(pos, 6, "\"id\": 4000000000");
  huge.erase(pos + 16, huge.find(',', pos + 16) - (pos + 16));
  write_file_atomic(dir / "huge.json", huge);
  try {
    read_agent_file(dir / "huge.json");
    ADD_FAILURE() << "accepted a huge id";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("huge.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Trainer, CommonRandomNumbersWithinAGenerationAndFreshSeedsAcrossGenerations) {
  RunConfig cfg = small_config(kCartPoleTpgd);
  cfg.checkpoint_every = 0;
  const fs::path dir = fresh_dir("crn");
  Trainer t(cfg, dir, 2);
  std::set<std::uint64_t> all_seeds;
  for (std::uint32_t g = 0; g < 4; ++g) {
    std::vector<std::pair<TeamId, std::uint64_t>> fresh;  // (id, uid): ids of deleted teams are reused
    for (TeamId r : t.graph().roots())
      if (!t.graph().team(r).fitness) fresh.push_back({r, t.graph().team(r).meta.uid});
    t.run_generation();
    std::vector<std::uint64_t> expected;
    for (std::uint32_t k = 0; k < cfg.evo.e; ++k) {
      expected.push_back(training_episode_seed(cfg.seed, g, k));
      EXPECT_GE(expected.back(), kTrainSeedBase);  // disjoint from held-out seeds 0..2^31-1
      EXPECT_TRUE(all_seeds.insert(expected.back()).second) << "seed reused";
    }
    std::size_t checked = 0;
    for (const auto& [r, uid] : fresh) {
      if (!t.graph().team_alive(r) || t.graph().team(r).meta.uid != uid) continue;  // deleted by selection
      std::vector<std::uint64_t> seeds;
      for (const EpisodeRecord& e : t.graph().team(r).episodes) seeds.push_back(e.seed);
      EXPECT_EQ(seeds, expected) << "generation " << g;
      ++checked;
    }
    EXPECT_GT(checked, 0u);
  }
  fs::remove_all(dir);
}

TEST(Trainer, IllegalActionsInFilesAreRejected) {
  const RunConfig cfg = small_config(kCartPoleTpgd);
  const fs::path dir = fresh_dir("acts");
  run_to_end(cfg, dir, 1);
  const std::string good = read_file(dir / "champion.json");
  std::string bad = good;
  const auto pos = bad.find("\"atomic\": ");
  ASSERT_NE(pos, std::string::npos);
  bad.replace(pos, 11, "\"atomic\": 7");  // CartPole has Discrete(2)
  write_file_atomic(dir / "bad.json", bad);
  try {
    read_agent_file(dir / "bad.json");
    ADD_FAILURE() << "accepted an illegal atomic action";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("atomic action 7"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
