// Every agent and checkpoint file the repository ships loads under today's checks (issue 31, item 1):
// results/ (the committed runs, including the chapter 5 runs' agents.tar.xz archives) and tests/data
// (but its malformed/ cases, which must be refused: test_malformed.cpp; their valid base_*.json files
// load) and the fuzzers' seed corpus (fuzz/corpus/agent). A committed file that a new
// check refuses is either re-made or named in docs/robustness.md and in kRefused below, with the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_util.hpp"
#include "tpg/analysis/run_folder.hpp"
#include "tpg/io/config.hpp"
#include "tpg/io/files.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

const fs::path kRoot = fs::path(TPG_CONFIGS_DIR).parent_path();

// Committed files that today's readers refuse on purpose, relative to the repository root, with the
// reason (also in docs/robustness.md). Empty: every committed file loads.
const std::vector<std::string> kRefused = {};

// "tpg-agent", "tpg-checkpoint", or "" for any other file (analysis tables, memory snapshots ...). A
// quote inside a JSON string is escaped, so the unescaped pair below occurs only as a real field.
std::string format_of(const std::string& text) {
  for (const char* f : {"tpg-agent", "tpg-checkpoint"})
    for (const char* sep : {": ", ":"})
      if (text.find(std::string("\"format\"") + sep + "\"" + f + "\"") != std::string::npos) return f;
  return "";
}

struct Loaded {
  std::size_t agents = 0, checkpoints = 0;
  std::vector<std::string> refused;  ///< "path: message"
};

// Loads every agent / checkpoint under `dir` (`shown` is its name in messages), two threads at a time.
void load_all(const fs::path& dir, const fs::path& shown, Loaded& out) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".json" &&
        (e.path().string().find("/malformed/") == std::string::npos ||
         e.path().filename().string().starts_with("base_")))
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::atomic<std::size_t> next{0};
  std::mutex m;
  auto work = [&] {
    for (std::size_t i; (i = next++) < files.size();) {
      const fs::path rel = shown / fs::relative(files[i], dir);
      const std::string text = read_file(files[i]);
      const std::string format = format_of(text);
      if (format.empty()) continue;
      const bool expected_refusal = std::find(kRefused.begin(), kRefused.end(), rel.string()) != kRefused.end();
      try {
        if (format == "tpg-agent")
          parse_agent_file(text, rel.string());
        else
          parse_checkpoint(text, rel.string());
        std::lock_guard lock(m);
        (format == "tpg-agent" ? out.agents : out.checkpoints) += 1;
        if (expected_refusal) out.refused.push_back(rel.string() + ": listed in kRefused but loads");
      } catch (const std::exception& e) {
        std::lock_guard lock(m);
        if (!expected_refusal) out.refused.push_back(e.what());
      }
    }
  };
  std::thread a(work), b(work);
  a.join();
  b.join();
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "\n  " + x;
  return s;
}

}  // namespace

TEST(CommittedFiles, EveryAgentAndCheckpointUnderResultsAndTestDataLoads) {
  Loaded l;
  load_all(kRoot / "results", "results", l);
  load_all(fs::path(TPG_TEST_DATA_DIR), "tests/data", l);
  load_all(kRoot / "fuzz" / "corpus" / "agent", "fuzz/corpus/agent", l);
  EXPECT_TRUE(l.refused.empty()) << l.refused.size() << " committed files refused:" << joined(l.refused);
  // Hundreds of agents are committed (results/ alone had 800 in session 13); a count far below that
  // means the walk or format_of missed them.
  EXPECT_GT(l.agents, 700u);
  EXPECT_GT(l.checkpoints, 0u);
}

// The chapter 5 runs keep their agents packed (scripts/vizdoom_agents.sh). Unpacked with tar + xz (both
// in Debian's base system); under the sanitizers only each archive's champion.json, to keep the
// sanitizer suite's time.
TEST(CommittedFiles, EveryAgentInTheChapter5ArchivesLoads) {
  std::vector<fs::path> archives;
  for (const auto& e : fs::recursive_directory_iterator(kRoot / "results"))
    if (e.is_regular_file() && e.path().filename() == "agents.tar.xz") archives.push_back(e.path());
  std::sort(archives.begin(), archives.end());
  ASSERT_FALSE(archives.empty());
#if defined(TPG_SANITIZED)
  const std::string members = " champion.json";
#else
  const std::string members;
#endif
  Loaded l;
  for (const fs::path& a : archives) {
    const fs::path dir = test::fresh_dir("committed_files", "unpacked");
    fs::create_directories(dir);
    const std::string cmd = "tar -xJf '" + a.string() + "' -C '" + dir.string() + "'" + members;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    load_all(dir, fs::relative(a, kRoot), l);
    fs::remove_all(dir);
  }
  EXPECT_TRUE(l.refused.empty()) << l.refused.size() << " archived agents refused:" << joined(l.refused);
  EXPECT_GE(l.agents, archives.size());
}

// A run folder's config.toml is a recorded file: a run made before `sim` existed (the committed
// chapter 5 runs) reads as sim 1, as its agent files do, so that `tpg generalize` and resume accept
// its agents (they were refused as "its tasks differ from the curriculum" when config.toml was read
// with today's defaults).
TEST(CommittedFiles, PreSimRunFolderReadsAsItsAgents) {
  const fs::path run = kRoot / "results" / "vizdoom" / "runs" / "tpgd_seed1";
  const fs::path dir = test::fresh_dir("committed_files", "pre_sim_run");
  fs::create_directories(dir);
  fs::copy_file(run / "config.toml", dir / "config.toml");
  fs::copy_file(run / "log.csv", dir / "log.csv");
  const std::string cmd = "tar -xJf '" + (run / "agents.tar.xz").string() + "' -C '" + dir.string() + "' champion.json";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const RunFolder folder = read_run_folder(dir);
  const AgentFile champion = read_agent_file(dir / "champion.json");
  ASSERT_EQ(folder.config.curriculum.tasks.size(), 5u);
  for (const EnvSpec& t : folder.config.curriculum.tasks) EXPECT_EQ(t.params.at("sim"), 1.0) << t.id;
  EXPECT_TRUE(folder.config.curriculum.tasks == champion.config.curriculum.tasks);
  // Read as a user's config, the same file gets today's simulator.
  EXPECT_EQ(load_config(dir / "config.toml").curriculum.tasks[0].params.at("sim"), 2.0);
  fs::remove_all(dir);
}
