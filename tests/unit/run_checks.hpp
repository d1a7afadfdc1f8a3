#pragma once
// Checks shared by the tests of training: a walker's hull x replayed from recorded actions, and the
// determinism every run must keep (the same files with 1 and 2 threads and across a resume).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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

/// The files two runs that must be the same run wrote: champion, checkpoint and log (timing aside);
/// with `top`, also top/agent_<k>.json for k = 1..top.
inline void expect_same_run_files(const std::filesystem::path& a, const std::filesystem::path& b,
                                  std::uint32_t top = 0) {
  EXPECT_EQ(read_file(a / "champion.json"), read_file(b / "champion.json")) << b;
  EXPECT_EQ(read_file(a / "checkpoint.json"), read_file(b / "checkpoint.json")) << b;
  // The teams and learners are written straight as text (graph_json.cpp), in the layout of
  // nlohmann's dump(1) that the files have always had: each file is its own document's dump.
  for (const char* f : {"champion.json", "checkpoint.json"}) {
    const std::string text = read_file(a / f);
    EXPECT_EQ(text, nlohmann::json::parse(text).dump(1) + "\n") << a / f;
  }
  EXPECT_EQ(log_without_timing(a / "log.csv"), log_without_timing(b / "log.csv")) << b;
  for (std::uint32_t k = 1; k <= top; ++k) {
    const std::string agent = "agent_" + std::to_string(k) + ".json";
    EXPECT_EQ(read_file(a / "top" / agent), read_file(b / "top" / agent)) << b << " top/" << agent;
  }
  // Snapshots (snapshot_env_steps): every file of each, logs timing aside.
  EXPECT_EQ(std::filesystem::exists(a / "snapshots"), std::filesystem::exists(b / "snapshots")) << b;
  if (std::filesystem::exists(a / "snapshots"))
    for (const auto& e : std::filesystem::recursive_directory_iterator(a / "snapshots")) {
      if (!e.is_regular_file()) continue;
      const std::filesystem::path other = b / std::filesystem::relative(e.path(), a);
      ASSERT_TRUE(std::filesystem::exists(other)) << other;
      if (e.path().filename() == "log.csv")
        EXPECT_EQ(log_without_timing(e.path()), log_without_timing(other)) << other;
      else
        EXPECT_EQ(read_file(e.path()), read_file(other)) << other;
    }
}

/// Trains `cfg` to `stop` generations with `part_threads` threads in a fresh folder, resumes it with
/// `resume_threads` threads to cfg's G, and compares its files with those of `whole`, the run
/// uninterrupted. `on_resume` sees the resumed trainer before it runs.
inline void expect_resume_identical(const RunConfig& cfg, const std::filesystem::path& whole, const std::string& suite,
                                    std::uint32_t stop, int part_threads = 2, int resume_threads = 1,
                                    const std::function<void(Trainer&)>& on_resume = {}) {
  const std::filesystem::path part = fresh_dir(suite, "part");
  {
    RunConfig c = cfg;
    c.evo.G = stop;
    Trainer t(c, part, part_threads);
    t.run();
  }
  {
    auto t = Trainer::resume(part, resume_threads);
    EXPECT_EQ(t->generation(), stop);
    if (on_resume) on_resume(*t);
    t->set_total_generations(cfg.evo.G);
    t->run();
  }
  expect_same_run_files(whole, part);
  std::filesystem::remove_all(part);
}

/// What expect_thread_and_resume_identical does besides its comparisons.
struct RunIdentity {
  /// Where the interrupted run stops: `stop`, or what stop_from reads from the 1-thread run's folder.
  std::uint32_t stop = 2;
  std::function<std::uint32_t(const std::filesystem::path&)> stop_from;
  /// The 1-thread run's trainer once it has run, with its folder.
  std::function<void(Trainer&, const std::filesystem::path&)> after_first;
  std::function<void(Trainer&)> on_resume;
  /// top/agent_1..top of the 1- and 2-thread runs are compared too.
  std::uint32_t top = 0;
};

/// Trains `cfg` with 1 and with 2 threads, and to generation `opt.stop` with 2 threads then resumed
/// with 1 to its G: champion, checkpoint and log (timing aside) must be byte-identical, and the
/// config.toml of the 1- and 2-thread runs. `more` sees the 1-thread run's folder before the folders
/// are removed.
inline void expect_thread_and_resume_identical(RunConfig cfg, const std::string& suite,
                                               const std::function<void(const std::filesystem::path&)>& more = {},
                                               const RunIdentity& opt = {}) {
  namespace fs = std::filesystem;
  const fs::path a = fresh_dir(suite, "thr1"), b = fresh_dir(suite, "thr2");
  {
    Trainer t(cfg, a, 1);
    t.run();
    if (opt.after_first) opt.after_first(t, a);
  }
  {
    Trainer t(cfg, b, 2);
    t.run();
  }
  expect_same_run_files(a, b, opt.top);
  EXPECT_EQ(read_file(a / "config.toml"), read_file(b / "config.toml"));
  const std::uint32_t stop = opt.stop_from ? opt.stop_from(a) : opt.stop;
  expect_resume_identical(cfg, a, suite, stop, 2, 1, opt.on_resume);
  if (more) more(a);
  for (const fs::path& d : {a, b}) fs::remove_all(d);
}

}  // namespace tpg::test
