// Resume never refuses what train wrote (issue 31, item 1): small TPGr+SBBr runs that cross several
// SBBr phase starts and ends (thesis 4.2, Algorithms 8-9) are stopped after every generation g, resumed
// from the checkpoint they left, and finished; every file of the run folder must then equal the
// uninterrupted run's byte for byte (log.csv up to its timing columns). Before the fix, a checkpoint
// written after a phase had ended still named that phase's champion, which TPG generations had since
// made a sub-team (or deleted), and the reader refused it.
//
// Fixed size: 3 seeds x (G + 1) runs of G = 18 generations of a 12-root Pendulum run of 30 frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "test_util.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/config.hpp"
#include "tpg/io/files.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

// g_fail = 1 and G_sbb = 3 make phases start and end every few generations; g_hh = 3 removes
// hitchhikers between them (the other mechanism that rewrites the TPG population).
const char* kSweep = R"(
algorithm = "tpg"
action = "program"
env = "Pendulum-v1"
frames = 30
N = 12
G = 18
e = 2
rampancy = [3, 1, 2]
prog_maxInit = 10
actProg_maxInit = 10
checkpoint_every = 1
g_hh = 3
G_sbb = 3
g_fail = 1
n_sbb = 4
)";

// Every file under `dir` by its relative path; log.csv without its timing columns.
std::map<std::string, std::string> folder(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    files[rel] = rel == "log.csv" ? test::log_without_timing(e.path()) : test::read_text(e.path());
  }
  return files;
}

}  // namespace

TEST(ResumeSweep, StopAtEveryGenerationOfATpgrSbbrRunThenResumeGivesTheSameFiles) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    RunConfig cfg = parse_config(kSweep, "sweep.toml");
    cfg.seed = seed;
    const std::uint32_t G = cfg.evo.G;
    const fs::path whole = test::fresh_dir("resume_sweep", "whole");
    {
      Trainer t(cfg, whole, 1);
      t.run();
    }
    const std::map<std::string, std::string> expected = folder(whole);
    ASSERT_TRUE(expected.count("checkpoint.json"));
    // The states the sweep stops in: inside a phase, between phases after one has ended (the case
    // that was refused), and how many phases have started.
    std::uint32_t stops_in_phase = 0, stops_after_a_phase = 0, phases = 0;
    for (std::uint32_t g = 1; g < G; ++g) {
      SCOPED_TRACE("stopped at generation " + std::to_string(g));
      const fs::path part = test::fresh_dir("resume_sweep", "part");
      {
        // Stopped as `tpg train` stops on SIGINT: the stop flag is seen after generation g - 1, and
        // run() writes the checkpoint (config.toml keeps G, as in the uninterrupted run).
        std::atomic<bool> stop{false};
        Trainer t(cfg, part, 1);
        t.run(&stop, [&](const GenerationStats& st) {
          if (st.generation + 1 == g) stop = true;
        });
      }
      const CheckpointData c = read_checkpoint(part / "checkpoint.json");  // throws if refused
      stops_in_phase += c.sbb.active;
      stops_after_a_phase += !c.sbb.active && c.sbb.phase > 0;
      phases = std::max(phases, c.sbb.phase);
      {
        auto t = Trainer::resume(part, 1);
        t->set_total_generations(G);
        t->run();
      }
      EXPECT_EQ(folder(part), expected);
      fs::remove_all(part);
    }
    EXPECT_GE(phases, 2u);
    EXPECT_GT(stops_in_phase, 0u);
    EXPECT_GT(stops_after_a_phase, 0u);
    fs::remove_all(whole);
  }
}

// The reader's side of the rule: a phase champion in a checkpoint with no active phase is refused
// (the writer never writes one: Trainer::end_phase clears it), named with the field and what it holds.
TEST(ResumeSweep, APhaseChampionWithoutAnActivePhaseIsRefused) {
  RunConfig cfg = parse_config(kSweep, "sweep.toml");
  const fs::path dir = test::fresh_dir("resume_sweep", "stale");
  std::atomic<bool> stop{false};
  Trainer t(cfg, dir, 1);
  // Stop at the first generation boundary after a phase has ended.
  t.run(&stop, [&](const GenerationStats&) {
    if (!t.sbb_phase().active && t.sbb_phase().phase > 0) stop = true;
  });
  ASSERT_TRUE(stop.load());
  const std::string text = test::read_text(dir / "checkpoint.json");
  nlohmann::json doc = nlohmann::json::parse(text);
  ASSERT_TRUE(doc["sbb"]["champion"].is_null());  // what the writer records between phases
  const CheckpointData c = parse_checkpoint(text, "ok.json");
  doc["sbb"]["champion"] = c.graph.roots().front();  // a root, so only the phase rule can refuse it
  try {
    parse_checkpoint(doc.dump(1), "stale.json");
    FAIL() << "a phase champion outside a phase was accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(fmt::format("stale.json: field 'sbb.champion' = {} but no SBBr phase is "
                                                     "active (sbb.active = false); expected null",
                                                     c.graph.roots().front())),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}
