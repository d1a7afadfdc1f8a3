// Learning tests: fixed-seed trainings from configs/learning/, each well under a minute, scored on
// 100 held-out Gymnasium seeds (0..99, disjoint from the training seeds >= 2^31).
#include <gtest/gtest.h>

#include <filesystem>

#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/trainer.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

double train_and_score(const std::string& name) {
  const RunConfig cfg = load_config(fs::path(TPG_CONFIGS_DIR) / "learning" / (name + ".toml"));
  const fs::path dir = fs::temp_directory_path() / ("tpg_learning_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Trainer t(cfg, dir, 2);
  t.run();
  const AgentFile f = read_agent_file(dir / "champion.json");
  const Policy p = agent_policy(f.graph, f.root, f.config);
  auto runner = make_runner(f.config.env);
  std::vector<double> returns;
  for (std::uint64_t s = 0; s < 100; ++s) {
    EvalJob job;
    job.env = f.config.env;
    job.seed = s;
    job.max_steps = f.config.frames;
    returns.push_back(runner->run(p, job).episode_return);
  }
  fs::remove_all(dir);
  const double mean = summarize(returns).mean;
  std::printf("%s: mean return over 100 held-out episodes %.3f\n", name.c_str(), mean);
  return mean;
}

}  // namespace

TEST(Learning, TpgdBalancesCartPole) { EXPECT_GE(train_and_score("cartpole_tpgd"), 475.0); }

TEST(Learning, TpgrReachesTheMountainCarGoal) { EXPECT_GT(train_and_score("mountaincar_tpgr"), 90.0); }

TEST(Learning, TpgrSwingsUpThePendulum) { EXPECT_GT(train_and_score("pendulum_tpgr"), -400.0); }
