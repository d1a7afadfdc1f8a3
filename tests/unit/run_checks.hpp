#pragma once
// Checks shared by the tests of training options (step saving, progress elites): a walker's hull x
// replayed from recorded actions, and the determinism every run must keep.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/files.hpp"

namespace tpg::test {

/// The hull's x after reset and after each of the first `n` recorded actions, on a bare walker: an
/// independent reading of the progress the engine reports. `last` (if given) receives the last step's
/// result.
inline std::vector<double> walker_hull_x(std::uint64_t seed, const std::vector<double>& actions, std::uint32_t n,
                                         StepResult* last = nullptr) {
  BipedalWalker env;
  std::vector<double> obs(BipedalWalker::kObsDim);
  env.reset(seed, obs);
  std::vector<double> x{env.progress()};
  for (std::uint32_t t = 0; t < n; ++t) {
    Action a;
    a.continuous = std::span<const double>(actions.data() + t * 4, 4);
    const StepResult s = env.step(a, obs);
    if (last) *last = s;
    x.push_back(env.progress());
  }
  return x;
}

/// Trains `cfg` with 1 and with 2 threads, and to generation 2 then resumed with 1 thread to its G:
/// champion, checkpoint and log (timing aside) must be byte-identical. `more` sees the 1-thread run's
/// folder before the folders are removed.
inline void expect_thread_and_resume_identical(RunConfig cfg, const std::string& suite,
                                               const std::function<void(const std::filesystem::path&)>& more = {}) {
  namespace fs = std::filesystem;
  const fs::path a = fresh_dir(suite, "thr1"), b = fresh_dir(suite, "thr2"), part = fresh_dir(suite, "part");
  auto run_to_end = [](const RunConfig& c, const fs::path& dir, int threads) {
    Trainer t(c, dir, threads);
    t.run();
  };
  run_to_end(cfg, a, 1);
  run_to_end(cfg, b, 2);
  EXPECT_EQ(read_file(a / "champion.json"), read_file(b / "champion.json"));
  EXPECT_EQ(read_file(a / "checkpoint.json"), read_file(b / "checkpoint.json"));
  EXPECT_EQ(log_without_timing(a / "log.csv"), log_without_timing(b / "log.csv"));
  EXPECT_EQ(read_file(a / "config.toml"), read_file(b / "config.toml"));
  const std::uint32_t G = cfg.evo.G;
  cfg.evo.G = 2;
  run_to_end(cfg, part, 2);
  {
    auto t = Trainer::resume(part, 1);
    t->set_total_generations(G);
    t->run();
  }
  EXPECT_EQ(read_file(a / "champion.json"), read_file(part / "champion.json"));
  EXPECT_EQ(read_file(a / "checkpoint.json"), read_file(part / "checkpoint.json"));
  EXPECT_EQ(log_without_timing(a / "log.csv"), log_without_timing(part / "log.csv"));
  if (more) more(a);
  for (const fs::path& d : {a, b, part}) fs::remove_all(d);
}

}  // namespace tpg::test
