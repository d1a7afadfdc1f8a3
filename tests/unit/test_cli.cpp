// The `tpg` command as a user runs it: errors on bad input, output formats, SIGINT checkpointing.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

namespace fs = std::filesystem;

namespace {

struct Output {
  int status;
  std::string text;  // stdout + stderr
};

Output run(const std::string& args) {
  const std::string cmd = std::string(TPG_BINARY) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string text;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  const int st = ::pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, text};
}

fs::path temp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tpg_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::size_t log_rows(const fs::path& log) {
  std::ifstream in(log);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) n += !line.empty() && line[0] != '#' && line.rfind("generation", 0) != 0;
  return n;
}

const char* kConfig =
    "env = \"CartPole-v1\"\naction = \"discrete\"\nN = 20\nG = 5\ne = 2\nseed = 4\ncheckpoint_every = 2\n";

}  // namespace

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"train", "eval", "play", "inspect"}) {
    const Output o = run(std::string(sub) + " --help");
    EXPECT_EQ(o.status, 0) << sub;
    EXPECT_NE(o.text.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, BadConfigNamesFileKeyAndValue) {
  const fs::path dir = temp("badcfg");
  fs::create_directories(dir);
  write(dir / "bad.toml", "env = \"CartPole-v1\"\nlrnr_dell = 0.3\n");
  Output o = run("train " + (dir / "bad.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("bad.toml"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("lrnr_dell"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("did you mean 'lrnr_del'"), std::string::npos) << o.text;
  write(dir / "range.toml", "gap = 1.5\n");
  o = run("train " + (dir / "range.toml").string() + " --out " + (dir / "run2").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("'gap' = 1.5"), std::string::npos) << o.text;
  fs::remove_all(dir);
}

TEST(Cli, BadCommandLinesAreRejected) {
  EXPECT_NE(run("train").status, 0);
  EXPECT_NE(run("eval /nonexistent/champion.json").status, 0);
  EXPECT_NE(run("play CartPole-v1 --episodes 0").status, 0);
  const Output o = run("play CartPol-v1");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("did you mean 'CartPole-v1'"), std::string::npos) << o.text;
}

TEST(Cli, TrainEvalPlayInspect) {
  const fs::path dir = temp("flow");
  fs::create_directories(dir);
  write(dir / "c.toml", kConfig);
  ASSERT_EQ(run("train " + (dir / "c.toml").string() + " --out " + (dir / "run").string() + " --threads 2").status, 0);
  for (const char* f : {"config.toml", "log.csv", "champion.json", "checkpoint.json"})
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
  EXPECT_EQ(log_rows(dir / "run" / "log.csv"), 5u);
  const std::string champ = (dir / "run" / "champion.json").string();
  Output o = run("eval " + champ + " --episodes 7 --seed 3 --json");
  ASSERT_EQ(o.status, 0) << o.text;
  const auto j = nlohmann::json::parse(o.text);
  EXPECT_EQ(j["returns"].size(), 7u);
  EXPECT_EQ(j["lengths"].size(), 7u);
  for (const char* k : {"mean", "std", "median", "min", "max"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(run("play CartPole-v1 --policy " + champ + " --episodes 7 --seed 3 --json").text, o.text);
  o = run("eval " + champ + " --episodes 3");
  EXPECT_NE(o.text.find("median"), std::string::npos);
  o = run("inspect " + champ + " --dot " + (dir / "g.dot").string());
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("reachable"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "g.dot"));
  o = run("play Pendulum-v1 --policy " + champ);
  EXPECT_EQ(o.status, 2);  // trained on another env
  // A second train into the same folder is refused instead of overwriting the run.
  o = run("train " + (dir / "c.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("--resume"), std::string::npos);
  // A truncated champion is rejected with a clear error.
  const std::string text = [&] {
    std::ifstream in(champ);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  write(dir / "cut.json", text.substr(0, text.size() / 3));
  o = run("eval " + (dir / "cut.json").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("cut.json"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Cli, SigintCheckpointsAndResumeMatchesAnUninterruptedRun) {
  const fs::path dir = temp("sigint");
  fs::create_directories(dir);
  write(dir / "c.toml",
        "env = \"Pendulum-v1\"\naction = \"program\"\nN = 40\nG = 400\ne = 2\nseed = 9\ncheckpoint_every = 1000\n");
  const fs::path run_dir = dir / "run";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 2);
    ::execl(TPG_BINARY, TPG_BINARY, "train", (dir / "c.toml").c_str(), "--out", run_dir.c_str(), "--threads", "1",
            nullptr);
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (log_rows(run_dir / "log.csv") < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGINT);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
  ASSERT_TRUE(fs::exists(run_dir / "checkpoint.json"));
  const std::size_t done = log_rows(run_dir / "log.csv");
  ASSERT_LT(done, 400u) << "the run finished before the signal";
  const std::string G = std::to_string(done + 3);
  ASSERT_EQ(run("train --resume " + run_dir.string() + " --generations " + G).status, 0);
  EXPECT_EQ(log_rows(run_dir / "log.csv"), done + 3);
  ASSERT_EQ(
      run("train " + (dir / "c.toml").string() + " --out " + (dir / "whole").string() + " --generations " + G).status,
      0);
  auto read = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(read(run_dir / "champion.json"), read(dir / "whole" / "champion.json"));
  EXPECT_EQ(read(run_dir / "checkpoint.json"), read(dir / "whole" / "checkpoint.json"));
  fs::remove_all(dir);
}

TEST(Cli, PlayVizdoomScenarios) {
  // Built-in policies print the usual summary; --render writes frames, the contact sheet and the GIF.
  const fs::path dir = temp("vizdoom");
  Output o = run("play VizdoomBasic-v0 --policy idle --episodes 3 --seed 0 --json");
  ASSERT_EQ(o.status, 0) << o.text;
  auto j = nlohmann::json::parse(o.text);
  EXPECT_EQ(j["returns"], nlohmann::json::array({-300.0, -300.0, -300.0}));
  EXPECT_EQ(j["lengths"], nlohmann::json::array({75, 75, 75}));
  o = run("play VizdoomBasic-v0 --policy scripted --episodes 2 --seed 0 --render " + dir.string());
  ASSERT_EQ(o.status, 0) << o.text;
  for (const char* ep : {"episode_0", "episode_1"})
    for (const char* f : {"frame_00000.png", "frame_00001.png", "sheet.png", "episode.gif"})
      EXPECT_TRUE(fs::exists(dir / ep / f)) << ep << "/" << f;
  o = run("play VizdoomTakeCover-v0 --policy heuristic");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("idle, random, scripted or a CHAMPION"), std::string::npos) << o.text;
  o = run("play VizdoomDefendLine --policy idle");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("did you mean 'VizdoomDefendLine-v0'"), std::string::npos) << o.text;
  fs::remove_all(dir);
}

// --env-param on eval and play: a champion recorded without `physics` (an older file) plays as
// "2.4.1"; --env-param physics=2.3 overrides it and says so; a wrong value is rejected by name.
TEST(Cli, EnvParamOverridesARecordedEnvParameter) {
  const std::string champion = std::string(TPG_TEST_DATA_DIR) + "/bipedal/legacy_champion_sbbr_seed5.json";
  const Output plain = run("eval " + champion + " --episodes 1 --json");
  EXPECT_EQ(plain.status, 0) << plain.text;
  EXPECT_EQ(plain.text.find("--env-param"), std::string::npos);
  const Output over = run("eval " + champion + " --episodes 1 --json --env-param physics=2.3");
  EXPECT_EQ(over.status, 0) << over.text;
  EXPECT_NE(over.text.find("env parameter physics = 2.3 (--env-param; was 2.4.1)"), std::string::npos) << over.text;
  EXPECT_NE(plain.text, over.text);
  const Output play = run("play BipedalWalker-v3 --policy heuristic --episodes 1 --env-param physics=2.4.1");
  EXPECT_EQ(play.status, 0) << play.text;
  EXPECT_NE(play.text.find("env parameter physics = 2.4.1 (--env-param; not set before)"), std::string::npos);
  const Output bad = run("eval " + champion + " --episodes 1 --env-param physics=2.4");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.text.find("expected one of \"2.3\", \"2.4.1\""), std::string::npos) << bad.text;
}
