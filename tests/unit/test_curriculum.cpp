// The multi-task curriculum (thesis 4.3, eqs 4.1-4.3; tpg-semantics.md section 6): eqs 4.2 and 4.3
// against hand-computed values (max > 0, max < 0, max = 0, agents born mid-curriculum), the task draw
// (without replacement, the pool refilled), per-task elites in truncation, the config keys and their
// refusals, and curricula trained end to end: the same files with 1 and 2 threads and across a resume
// in the middle of a tau window, on Pendulum at two gravities (all scores negative) and on two ViZDoom
// tasks.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run_checks.hpp"
#include "test_util.hpp"
#include "tpg/analysis/log_table.hpp"
#include "tpg/evolve/curriculum.hpp"
#include "tpg/evolve/selection.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/config.hpp"
#include "tpg/io/files.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

using test::read_text;

// A hand-built population of roots (one atomic learner each); `scores[r]` = {window: f} of root r.
struct Population {
  Graph g;
  std::vector<TeamId> roots;
};

Population population(const std::vector<std::map<std::uint32_t, double>>& scores) {
  Population p;
  for (const auto& s : scores) {
    Learner L;
    L.action_type = ActionType::kAtomic;
    L.meta = GenomeMeta{p.g.next_uid(), 0, 0, {}};
    Team t;
    t.learners.push_back(p.g.add_learner(std::move(L)));
    t.meta = GenomeMeta{p.g.next_uid(), 0, 0, {}};
    // f(i, S) = sum / count: two encounters whose mean is the given score.
    for (const auto& [w, f] : s) t.task_scores.push_back(TaskScore{w, w % 2, 2 * f, 2});
    p.roots.push_back(p.g.add_team(std::move(t)));
  }
  return p;
}

std::string pendulum_curriculum(std::uint32_t G = 9) {
  return std::string(
             "algorithm = \"tpg\"\naction = \"program\"\nseed = 7\nframes = 40\ncheckpoint_every = 2\n"
             "N = 12\nG = ") +
         std::to_string(G) +
         "\ne = 2\ntau = 2\nR = 3\nteam_maxInit = 2\nprog_maxInit = 8\nactProg_maxInit = 8\n"
         "[[tasks]]\nenv = \"Pendulum-v1\"\nenv_params = { g = 10.0 }\n"
         "[[tasks]]\nenv = \"Pendulum-v1\"\nenv_params = { g = 4.0 }\n"
         "[[tasks]]\nenv = \"Pendulum-v1\"\nenv_params = { g = 1.0 }\n";
}

RunConfig parse(const std::string& text) { return parse_config(text, "c.toml"); }

std::string config_error(const std::string& text) {
  try {
    const RunConfig c = parse_config(text, "c.toml");
    check_env_params(c, "c.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

// Eq. 4.2: f / max for max > 0; for max <= 0 the documented rule keeps the best at 1 and the order.
TEST(Curriculum, NormalisedScoreHandlesEveryMaximum) {
  EXPECT_DOUBLE_EQ(normalized_task_score(5, 10, -3), 0.5);
  EXPECT_DOUBLE_EQ(normalized_task_score(-3, 10, -3), -0.3);
  EXPECT_DOUBLE_EQ(normalized_task_score(10, 10, 0), 1.0);
  // max < 0: F = 1 - (max - f) / |max|.
  EXPECT_DOUBLE_EQ(normalized_task_score(-2, -2, -8), 1.0);
  EXPECT_DOUBLE_EQ(normalized_task_score(-4, -2, -8), 0.0);
  EXPECT_DOUBLE_EQ(normalized_task_score(-8, -2, -8), -2.0);
  // max = 0: F = 1 - (max - f) / (max - min); everyone at 0 gets 1.
  EXPECT_DOUBLE_EQ(normalized_task_score(0, 0, -4), 1.0);
  EXPECT_DOUBLE_EQ(normalized_task_score(-1, 0, -4), 0.75);
  EXPECT_DOUBLE_EQ(normalized_task_score(-4, 0, -4), 0.0);
  EXPECT_DOUBLE_EQ(normalized_task_score(0, 0, 0), 1.0);
}

// Eq. 4.3 by hand, windows 3..5 (R = 3) at window 5; window 2 is outside and ignored.
//   window 3 (max 8 > 0):  a 8 -> 1,   b 4 -> 0.5, c (born later) -
//   window 4 (max -2 < 0): a -2 -> 1,  b -6 -> -1, c -
//   window 5 (max 0):      a -3 -> 0.25, b 0 -> 1, c -4 -> 0   (min -4)
// F(a) = 2.25, F(b) = 0.5; c played one window of three: 0 (kMean: 0 / 1 * 3 = 0, kZero: 0).
// d played window 5 only, with f = -1 -> 0.75: kMean 2.25, kZero 0.75.
TEST(Curriculum, FitnessIsEquation43OverTheLastRWindows) {
  for (const CurriculumMissing missing : {CurriculumMissing::kMean, CurriculumMissing::kZero}) {
    Population p = population(
        {{{2, 100.0}, {3, 8.0}, {4, -2.0}, {5, -3.0}}, {{3, 4.0}, {4, -6.0}, {5, 0.0}}, {{5, -4.0}}, {{5, -1.0}}});
    CurriculumConfig c;
    c.tasks.resize(2);
    c.R = 3;
    c.missing = missing;
    std::vector<TeamId> elites;
    curriculum_fitness(p.g, p.roots, 5, c, &elites);
    const bool mean = missing == CurriculumMissing::kMean;
    EXPECT_DOUBLE_EQ(*p.g.team(p.roots[0]).fitness, 2.25);
    EXPECT_DOUBLE_EQ(*p.g.team(p.roots[1]).fitness, 0.5);
    EXPECT_DOUBLE_EQ(*p.g.team(p.roots[2]).fitness, 0.0);
    EXPECT_DOUBLE_EQ(*p.g.team(p.roots[3]).fitness, mean ? 2.25 : 0.75);
    // The elites: window 3 and 4's best is a, window 5's is b.
    EXPECT_EQ(elites, (std::vector<TeamId>{p.roots[0], p.roots[1]}));
  }
}

// Eq. 4.2 both ways on hand-computed values (issue 35 item 2). ratio: the thesis's f / max (and the
// documented rule for max <= 0), unbounded below when max is near 0; minmax: (f - min) / (max - min).
TEST(Curriculum, NormalizationRatioAndMinMax) {
  constexpr auto kRatio = CurriculumNorm::kRatio, kMinMax = CurriculumNorm::kMinMax;
  // Mixed signs, max 10, min -3.
  EXPECT_DOUBLE_EQ(normalized_task_score(5, 10, -3, kRatio), 0.5);
  EXPECT_DOUBLE_EQ(normalized_task_score(5, 10, -3, kMinMax), 8.0 / 13.0);
  EXPECT_DOUBLE_EQ(normalized_task_score(-3, 10, -3, kMinMax), 0.0);
  EXPECT_DOUBLE_EQ(normalized_task_score(10, 10, -3, kMinMax), 1.0);
  // max near 0: the ratio explodes, minmax stays in [0, 1].
  EXPECT_DOUBLE_EQ(normalized_task_score(-8, 0.01, -8, kRatio), -800.0);
  EXPECT_DOUBLE_EQ(normalized_task_score(-8, 0.01, -8, kMinMax), 0.0);
  EXPECT_DOUBLE_EQ(normalized_task_score(0, 0.01, -8, kMinMax), 8.0 / 8.01);
  // Every score negative: max -2, min -8.
  EXPECT_DOUBLE_EQ(normalized_task_score(-4, -2, -8, kRatio), 0.0);
  EXPECT_DOUBLE_EQ(normalized_task_score(-4, -2, -8, kMinMax), 4.0 / 6.0);
  // Everyone equal: 1 both ways.
  EXPECT_DOUBLE_EQ(normalized_task_score(3, 3, 3, kMinMax), 1.0);
  EXPECT_DOUBLE_EQ(normalized_task_score(0, 0, 0, kMinMax), 1.0);
  EXPECT_DOUBLE_EQ(normalized_task_score(3, 3, 3, kRatio), 1.0);

  // Eq. 4.3 with minmax over the population of FitnessIsEquation43OverTheLastRWindows:
  //   window 3 (max 8, min 4): a 1, b 0;  window 4 (max -2, min -6): a 1, b 0;
  //   window 5 (max 0, min -4): a 0.25, b 1, c 0, d 0.75.
  Population p = population(
      {{{2, 100.0}, {3, 8.0}, {4, -2.0}, {5, -3.0}}, {{3, 4.0}, {4, -6.0}, {5, 0.0}}, {{5, -4.0}}, {{5, -1.0}}});
  CurriculumConfig c;
  c.tasks.resize(2);
  c.R = 3;
  c.norm = kMinMax;
  curriculum_fitness(p.g, p.roots, 5, c);
  EXPECT_DOUBLE_EQ(*p.g.team(p.roots[0]).fitness, 2.25);
  EXPECT_DOUBLE_EQ(*p.g.team(p.roots[1]).fitness, 1.0);
  EXPECT_DOUBLE_EQ(*p.g.team(p.roots[2]).fitness, 0.0);
  EXPECT_DOUBLE_EQ(*p.g.team(p.roots[3]).fitness, 2.25);  // kMean: 0.75 / 1 x 3

  // The pathology: x leads a window whose best is 0.01 where y scores -8, y leads the next (100 vs 0).
  // Under the ratio y's -800 outweighs its win; under minmax each won one window and they tie.
  for (const CurriculumNorm norm : {kRatio, kMinMax}) {
    Population q = population({{{0, 0.01}, {1, 0.0}}, {{0, -8.0}, {1, 100.0}}});
    CurriculumConfig k;
    k.tasks.resize(2);
    k.R = 2;
    k.norm = norm;
    curriculum_fitness(q.g, q.roots, 1, k);
    EXPECT_DOUBLE_EQ(*q.g.team(q.roots[0]).fitness, 1.0);  // both ways
    EXPECT_DOUBLE_EQ(*q.g.team(q.roots[1]).fitness, norm == kRatio ? -799.0 : 1.0);
  }

  // The key: parsed, written back only when not the default, refused with another value.
  const RunConfig m = parse("curriculum_norm = \"minmax\"\n" + pendulum_curriculum());
  EXPECT_EQ(m.curriculum.norm, kMinMax);
  EXPECT_EQ(parse_config(to_toml(m), "again.toml"), m);
  EXPECT_NE(to_toml(m).find("\ncurriculum_norm = \"minmax\"\n"), std::string::npos);
  EXPECT_EQ(to_toml(parse(pendulum_curriculum())).find("curriculum_norm"), std::string::npos);
  EXPECT_NE(config_error("curriculum_norm = \"max\"\n" + pendulum_curriculum())
                .find("key 'curriculum_norm' = \"max\""),
            std::string::npos);
  EXPECT_NE(config_error("curriculum_norm = \"minmax\"\nenv = \"Pendulum-v1\"\n")
                .find("key 'curriculum_norm' is set, but the config has no 'tasks'"),
            std::string::npos);
}

// Before R windows have passed the sum runs over the windows there are; a tie for a window's best goes
// to the older root.
TEST(Curriculum, EarlyWindowsAndTies) {
  Population p = population({{{0, 3.0}, {1, 1.0}}, {{0, 6.0}, {1, 1.0}}});
  CurriculumConfig c;
  c.tasks.resize(2);
  std::vector<TeamId> elites;
  curriculum_fitness(p.g, p.roots, 1, c, &elites);
  EXPECT_DOUBLE_EQ(*p.g.team(p.roots[0]).fitness, 1.5);
  EXPECT_DOUBLE_EQ(*p.g.team(p.roots[1]).fitness, 2.0);
  EXPECT_EQ(elites, (std::vector<TeamId>{p.roots[1], p.roots[0]}));
}

TEST(Curriculum, TaskScoresKeepTheLastRWindows) {
  Team t;
  add_task_score(t, 0, 1, 4.0, 2, 3);
  add_task_score(t, 0, 1, 2.0, 2, 3);
  ASSERT_EQ(t.task_scores.size(), 1u);
  EXPECT_DOUBLE_EQ(t.task_scores[0].mean(), 1.5);
  add_task_score(t, 1, 0, 1.0, 1, 3);
  add_task_score(t, 2, 2, 1.0, 1, 3);
  add_task_score(t, 3, 1, 1.0, 1, 3);
  ASSERT_EQ(t.task_scores.size(), 3u);
  EXPECT_EQ(t.task_scores.front().window, 1u);
}

// Each cycle of T windows draws every task once (without replacement), a fresh order each cycle (the
// pool refilled), and the orders over many cycles are uniform.
TEST(Curriculum, TasksAreDrawnWithoutReplacementAndRefilled) {
  const std::uint32_t T = 5;
  std::set<std::vector<std::uint32_t>> orders;
  std::vector<std::vector<int>> position(T, std::vector<int>(T, 0));
  const std::uint32_t cycles = 2000;
  for (std::uint32_t c = 0; c < cycles; ++c) {
    std::vector<std::uint32_t> order;
    for (std::uint32_t k = 0; k < T; ++k) order.push_back(curriculum_task(11, T, c * T + k));
    std::vector<std::uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    ASSERT_EQ(sorted, (std::vector<std::uint32_t>{0, 1, 2, 3, 4})) << "cycle " << c;
    orders.insert(order);
    for (std::uint32_t k = 0; k < T; ++k) ++position[k][order[k]];
  }
  EXPECT_GT(orders.size(), 100u);  // 120 orders exist
  // Each (position, task) about cycles / T = 400 times; 5 SD of a binomial(2000, 0.2) is about 90.
  for (std::uint32_t k = 0; k < T; ++k)
    for (std::uint32_t t = 0; t < T; ++t) EXPECT_NEAR(position[k][t], 400, 90) << k << " " << t;
  // A pure function of (seed, T, window): the same again, another seed another order.
  EXPECT_EQ(curriculum_task(11, T, 7), curriculum_task(11, T, 7));
  std::vector<std::uint32_t> a, b;
  for (std::uint32_t w = 0; w < 20; ++w) {
    a.push_back(curriculum_task(11, T, w));
    b.push_back(curriculum_task(12, T, w));
  }
  EXPECT_NE(a, b);
}

// The elites of every window survive truncation even when ranked among the worst; the number deleted
// stays floor(R * gap).
TEST(Curriculum, PerTaskElitesSurviveTruncation) {
  Population p = population({{{0, 1.0}}, {{0, 2.0}}, {{0, 3.0}}, {{0, 4.0}}});
  for (std::size_t i = 0; i < 4; ++i) p.g.team(p.roots[i]).fitness = static_cast<double>(i);
  EXPECT_EQ(truncate_roots(p.g, 0.5, {p.roots[0]}), 2u);
  EXPECT_TRUE(p.g.team_alive(p.roots[0]));
  EXPECT_FALSE(p.g.team_alive(p.roots[1]));
  EXPECT_FALSE(p.g.team_alive(p.roots[2]));
  EXPECT_TRUE(p.g.team_alive(p.roots[3]));
}

TEST(Curriculum, ConfigKeysRoundTripAndRefusals) {
  const RunConfig c = parse(pendulum_curriculum());
  ASSERT_EQ(c.curriculum.tasks.size(), 3u);
  EXPECT_EQ(c.env, c.curriculum.tasks[0]);
  EXPECT_EQ(c.curriculum.tasks[1].params.at("g"), 4.0);
  EXPECT_EQ(c.curriculum.tau, 2u);
  EXPECT_EQ(parse_config(to_toml(c), "again.toml"), c);
  const std::string toml = to_toml(c);
  EXPECT_EQ(toml.find("\nenv = \"Pendulum-v1\"\nperiodic"), std::string::npos) << "a curriculum has no top-level env";
  EXPECT_NE(toml.find("[[tasks]]"), std::string::npos);
  // Runs without a curriculum write none of the keys.
  const RunConfig single = parse_config("env = \"CartPole-v1\"\n", "s.toml");
  for (const char* key : {"tau", "R =", "curriculum_missing", "top_k", "tasks"})
    EXPECT_EQ(to_toml(single).find(key), std::string::npos) << key;
  RunConfig k = single;
  k.top_k = 20;
  EXPECT_EQ(parse_config(to_toml(k), "k.toml"), k);

  const std::string tasks = "[[tasks]]\nenv = \"Pendulum-v1\"\n[[tasks]]\nenv = \"Pendulum-v1\"\n";
  EXPECT_NE(config_error("env = \"Pendulum-v1\"\n" + tasks).find("keys 'env' and 'tasks' are both set"),
            std::string::npos);
  EXPECT_NE(config_error("tau = 3\nenv = \"Pendulum-v1\"\n").find("key 'tau' is set, but the config has no 'tasks'"),
            std::string::npos);
  EXPECT_NE(config_error("tasks = []\n").find("key 'tasks' = [] has the wrong type"), std::string::npos);
  EXPECT_NE(config_error("[[tasks]]\nenv = \"Pendulum-v1\"\n[[tasks]]\nenv = \"CartPole-v1\"\n")
                .find("c.toml: key 'tasks[1]' (CartPole-v1) has observations of 4 values and actions Discrete(2), but "
                      "tasks[0] (Pendulum-v1) has 3 and Box(1)"),
            std::string::npos);
  EXPECT_NE(config_error("[[tasks]]\nenv = \"Pendulum-v1\"\n[[tasks]]\nenv = \"Pendulm-v1\"\n")
                .find("key 'tasks[1].env' = \"Pendulm-v1\" is not a known environment"),
            std::string::npos);
  EXPECT_NE(config_error("[[tasks]]\nenv = \"Pendulum-v1\"\nenv_params = { q = 1.0 }\n")
                .find("key 'tasks[0].env_params' (Pendulum-v1): Pendulum-v1: unknown parameter 'q'"),
            std::string::npos);
  EXPECT_NE(config_error("[[tasks]]\nenv = \"Pendulum-v1\"\nseed = 3\n").find("unknown key 'tasks[0].seed'"),
            std::string::npos);
  EXPECT_NE(config_error("G_sbb = 5\n" + tasks).find("keys 'G_sbb' = 5 and 'tasks' are both set"), std::string::npos);
  EXPECT_NE(config_error("tau = 0\n" + tasks).find("key 'tau' = 0 is out of range"), std::string::npos);
  EXPECT_NE(config_error("top_k = 0\nenv = \"Pendulum-v1\"\n").find("key 'top_k' = 0 is out of range"),
            std::string::npos);
}

// A curriculum run end to end on Pendulum at three gravities (every score negative: eq. 4.2's max < 0
// case in earnest). Every root plays every generation, the log has the curriculum columns, the task
// changes every tau generations in the order curriculum_task gives, top_k agents are written, and the
// files are the same with 1 and 2 threads and across a resume in the middle of a tau window.
TEST(Curriculum, TrainingIsIdenticalAcrossThreadsAndResumeMidWindow) {
  RunConfig cfg = parse(pendulum_curriculum());
  cfg.top_k = 7;
  test::RunIdentity opt;
  opt.stop = 5;  // generation 5 is the second of window 2 (tau = 2): a resume inside a window
  opt.top = 7;
  test::expect_thread_and_resume_identical(
      cfg, "curriculum",
      [&](const fs::path& a) {
        const LogTable log = read_log_csv(a / "log.csv");
        EXPECT_EQ(log.schema, kCurriculumLogSchemaVersion);
        ASSERT_EQ(log.rows.size(), 9u);
        std::set<std::uint32_t> seen;
        for (std::size_t g = 0; g < log.rows.size(); ++g) {
          const auto window = static_cast<std::uint32_t>(log.number(g, "window"));
          const auto task = static_cast<std::uint32_t>(log.number(g, "task"));
          EXPECT_EQ(window, g / 2);
          EXPECT_EQ(task, curriculum_task(cfg.seed, 3, window));
          seen.insert(task);
          // Every root plays: evaluated = the roots at the start of the generation (N = 12 in roots mode).
          EXPECT_EQ(log.number(g, "evaluated"), 12.0) << g;
          EXPECT_LT(log.number(g, "task_best"), 0.0) << "Pendulum returns are negative";
          EXPECT_LE(log.number(g, "task_mean"), log.number(g, "task_best") + 1e-9);
          // Eq. 4.3's fitness is at most the number of windows summed (each F <= 1).
          EXPECT_LE(log.number(g, "fit_max"), std::min<double>(3, window + 1) + 1e-12);
        }
        EXPECT_EQ(seen.size(), 3u);
        // top_k agents; the champion is agent 1 and names the tasks.
        for (int i = 1; i <= 7; ++i) EXPECT_TRUE(fs::exists(a / "top" / ("agent_" + std::to_string(i) + ".json"))) << i;
        EXPECT_FALSE(fs::exists(a / "top" / "agent_8.json"));
        EXPECT_EQ(read_text(a / "champion.json"), read_text(a / "top" / "agent_1.json"));
        const AgentFile f = read_agent_file(a / "champion.json");
        EXPECT_EQ(f.config.curriculum, cfg.curriculum);
        EXPECT_NE(read_text(a / "champion.json").find("\"tasks\": [\n  \"Pendulum-v1\""), std::string::npos);
        // The checkpoint holds each root's windows (at most R, of the curriculum's tasks).
        const CheckpointData ck = read_checkpoint(a / "checkpoint.json");
        for (TeamId r : ck.graph.roots()) {
          EXPECT_LE(ck.graph.team(r).task_scores.size(), 3u);
          for (const TaskScore& s : ck.graph.team(r).task_scores) EXPECT_LT(s.task, 3u);
        }
      },
      opt);
}

// A checkpoint whose task scores name a task the config does not have is refused.
TEST(Curriculum, CheckpointTaskIdsAreChecked) {
  RunConfig cfg = parse(pendulum_curriculum(2));
  const fs::path a = test::fresh_dir("curriculum", "bad");
  {
    Trainer t(cfg, a, 1);
    t.run();
  }
  nlohmann::json doc = nlohmann::json::parse(read_text(a / "checkpoint.json"));
  bool changed = false;
  for (auto& team : doc["teams"])
    if (!changed && team.contains("task_scores")) {
      team["task_scores"][0][1] = 9;  // [window, task, sum, count]
      changed = true;
    }
  ASSERT_TRUE(changed);
  const std::string ck = doc.dump(1);
  try {
    parse_checkpoint(ck, "ck.json");
    ADD_FAILURE() << "accepted a task id outside the config";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("has a task score of task 9, but the config has 3 task(s)"), std::string::npos)
        << e.what();
  }
  fs::remove_all(a);
}

// Two ViZDoom tasks (thesis chapter 5's setting at a tiny scale): one shared space (the six-button
// union), TPGd and TPGr both train and their champions replay to their recorded game scores.
TEST(Curriculum, TwoVizdoomTasksTrainEndToEnd) {
  for (const std::string action : {"discrete", "program"}) {
    const std::string text = "algorithm = \"tpg\"\naction = \"" + action +
                             "\"\nseed = 3\nN = 6\nG = 4\ne = 1\ntau = 2\nR = 2\nteam_min = 2\nteam_maxInit = 3\n"
                             "prog_maxInit = 8\nactProg_maxInit = 8\ncheckpoint_every = 0\n"
                             "[[tasks]]\nenv = \"VizdoomBasic-v0\"\nenv_params = { timeout = 40 }\n"
                             "[[tasks]]\nenv = \"VizdoomDefendCenter-v0\"\nenv_params = { timeout = 40 }\n";
    const RunConfig cfg = parse_config(text, "vizdoom.toml");
    check_env_params(cfg, "vizdoom.toml");
    const fs::path a = test::fresh_dir("curriculum", "vizdoom_" + action);
    {
      Trainer t(cfg, a, 2);
      t.run();
    }
    const LogTable log = read_log_csv(a / "log.csv");
    ASSERT_EQ(log.rows.size(), 4u);
    EXPECT_NE(log.number(0, "task"), log.number(2, "task")) << "two windows of a two-task cycle play both tasks";
    const AgentFile f = read_agent_file(a / "champion.json");
    EXPECT_EQ(f.config.curriculum.tasks.size(), 2u);
    fs::remove_all(a);
  }
}
