// The generalization protocol of thesis 5.5.2: eq. 5.2's normalisation, eq. 5.3's combinations and
// sums, and the pooled / per-seed tables, against hand-computed values.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tpg/analysis/generalization.hpp"

namespace tpg {
namespace {

TEST(Generalization, CombinationsOfThreeToFiveTasksAreTable52s16InLexicographicOrder) {
  const auto c = task_combinations(5);
  ASSERT_EQ(c.size(), 16u);  // thesis 5.5.2: 10 of 3, 5 of 4, 1 of 5
  EXPECT_EQ(c.front(), (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(c[1], (std::vector<std::uint32_t>{0, 1, 3}));
  EXPECT_EQ(c[9], (std::vector<std::uint32_t>{2, 3, 4}));
  EXPECT_EQ(c[10], (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(c[14], (std::vector<std::uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(c.back(), (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(task_combinations(3).size(), 1u);
  EXPECT_EQ(task_combinations(4, 2).size(), 11u);  // 6 + 4 + 1
  EXPECT_TRUE(task_combinations(2).empty());
}

TEST(Generalization, NormalizationMapsEachTaskOntoZeroToHundredOverTheAgentsGiven) {
  // Eq. 5.2 per column; a column with no range (every agent equal) gives 0.
  const std::vector<std::vector<double>> s = {{0, 10, 7}, {5, 10, 7}, {10, -5, 7}, {2.5, 0, 7}};
  const auto n = normalize_scores(s);
  const std::vector<std::vector<double>> want = {{0, 100, 0}, {50, 100, 0}, {100, 0, 0}, {25, 100.0 / 3, 0}};
  ASSERT_EQ(n.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i)
    for (std::size_t g = 0; g < 3; ++g) EXPECT_DOUBLE_EQ(n[i][g], want[i][g]) << i << "," << g;
  EXPECT_THROW(normalize_scores({{1, 2}, {3}}), std::invalid_argument);
}

TEST(Generalization, CombinationSumsAddTheNormalisedScoresOfTheirTasks) {
  const auto sums = combination_sums({{10, 20, 30, 40}}, task_combinations(4));
  // {0,1,2} {0,1,3} {0,2,3} {1,2,3} {0,1,2,3}
  EXPECT_EQ(sums.front(), (std::vector<double>{60, 70, 80, 90, 100}));
}

RunGeneralization fake_run(const std::string& name, const std::string& type, std::uint64_t seed,
                           const std::vector<std::vector<double>>& means) {
  RunGeneralization r;
  r.name = name;
  r.type = type;
  r.seed = seed;
  r.tasks.resize(means.front().size());
  std::uint32_t rank = 0;
  for (const auto& row : means) {
    AgentGeneralization a;
    a.rank = ++rank;
    for (double m : row) {
      ReturnSummary s;
      s.mean = m;
      a.summary.push_back(s);
    }
    r.agents.push_back(a);
  }
  return r;
}

TEST(Generalization, TableNormalisesBothTypesTogetherPooledAndPerSeed) {
  // Three tasks: one combination {0,1,2}. Seed 1: tpgd agents (0,0,0) (10,0,10); tpgr (10,10,0) (5,5,5).
  // Seed 2: tpgd (20,20,20); tpgr (0,0,0).
  const std::vector<RunGeneralization> runs = {fake_run("d1", "tpgd", 1, {{0, 0, 0}, {10, 0, 10}}),
                                               fake_run("r1", "tpgr", 1, {{10, 10, 0}, {5, 5, 5}}),
                                               fake_run("d2", "tpgd", 2, {{20, 20, 20}}),
                                               fake_run("r2", "tpgr", 2, {{0, 0, 0}})};
  const auto rows = generalization_table(runs);
  ASSERT_EQ(rows.size(), 6u);  // (pooled, seed1, seed2) x (tpgd, tpgr)
  auto find = [&](const std::string& g, const std::string& t) {
    for (const CombinationRow& r : rows)
      if (r.group == g && r.type == t) return r;
    ADD_FAILURE() << g << " " << t;
    return CombinationRow{};
  };
  // Seed 1, each task's range is 0..10: tpgd sums 0 and 200, tpgr 200 and 150.
  EXPECT_EQ(find("seed1", "tpgd").agents, 2u);
  EXPECT_DOUBLE_EQ(find("seed1", "tpgd").mean, 100);
  EXPECT_DOUBLE_EQ(find("seed1", "tpgd").best, 200);
  EXPECT_DOUBLE_EQ(find("seed1", "tpgr").mean, 175);
  EXPECT_DOUBLE_EQ(find("seed1", "tpgr").best, 200);
  // Seed 2 alone: 300 against 0.
  EXPECT_DOUBLE_EQ(find("seed2", "tpgd").mean, 300);
  EXPECT_DOUBLE_EQ(find("seed2", "tpgr").best, 0);
  // Pooled, ranges 0..20: tpgd 0, 100, 300 (mean 400/3); tpgr 100, 75, 0.
  EXPECT_EQ(find("pooled", "tpgd").agents, 3u);
  EXPECT_DOUBLE_EQ(find("pooled", "tpgd").mean, 400.0 / 3);
  EXPECT_DOUBLE_EQ(find("pooled", "tpgd").best, 300);
  EXPECT_DOUBLE_EQ(find("pooled", "tpgr").mean, 175.0 / 3);
  EXPECT_DOUBLE_EQ(find("pooled", "tpgr").best, 100);
  EXPECT_EQ(generalization_table_csv({rows.front()}), "group,tasks,type,agents,mean,best\npooled,0-1-2,tpgd,3," +
                                                         fmt::format("{},{}", 400.0 / 3, 300.0) + "\n");
}

TEST(Generalization, OptionsRefuseEmptyCountsAndTrainingSeeds) {
  GeneralizationOptions o;
  EXPECT_NO_THROW(validate(o));
  o.episodes = 0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.top = 0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.seed = (1ull << 31) - 10;
  EXPECT_THROW(validate(o), std::invalid_argument);
}

}  // namespace
}  // namespace tpg
