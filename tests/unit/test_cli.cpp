// The `tpg` command as a user runs it: errors on bad input, output formats, SIGINT checkpointing.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>
#include <map>
#include "tpg/envs/registry.hpp"
#include "tpg/io/files.hpp"

#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {

using tpg::test::CliOutput;
using tpg::test::log_without_timing;
using tpg::test::read_text;
using tpg::test::run_tpg;
using tpg::test::write_text;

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
    const CliOutput o = run_tpg(std::string(sub) + " --help");
    EXPECT_EQ(o.status, 0) << sub;
    EXPECT_NE(o.text.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, BadConfigNamesFileKeyAndValue) {
  const fs::path dir = tpg::test::empty_dir("cli", "badcfg");
  write_text(dir / "bad.toml", "env = \"CartPole-v1\"\nlrnr_dell = 0.3\n");
  CliOutput o = run_tpg("train " + (dir / "bad.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("bad.toml"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("lrnr_dell"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("did you mean 'lrnr_del'"), std::string::npos) << o.text;
  write_text(dir / "range.toml", "gap = 1.5\n");
  o = run_tpg("train " + (dir / "range.toml").string() + " --out " + (dir / "run2").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("'gap' = 1.5"), std::string::npos) << o.text;
  fs::remove_all(dir);
}

TEST(Cli, BadCommandLinesAreRejected) {
  EXPECT_NE(run_tpg("train").status, 0);
  EXPECT_NE(run_tpg("eval /nonexistent/champion.json").status, 0);
  EXPECT_NE(run_tpg("play CartPole-v1 --episodes 0").status, 0);
  const CliOutput o = run_tpg("play CartPol-v1");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("did you mean 'CartPole-v1'"), std::string::npos) << o.text;
}

TEST(Cli, TrainEvalPlayInspect) {
  const fs::path dir = tpg::test::empty_dir("cli", "flow");
  write_text(dir / "c.toml", kConfig);
  ASSERT_EQ(run_tpg("train " + (dir / "c.toml").string() + " --out " + (dir / "run").string() + " --threads 2").status,
            0);
  for (const char* f : {"config.toml", "log.csv", "champion.json", "checkpoint.json"})
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
  EXPECT_EQ(log_rows(dir / "run" / "log.csv"), 5u);
  const std::string champ = (dir / "run" / "champion.json").string();
  CliOutput o = run_tpg("eval " + champ + " --episodes 7 --seed 3 --json");
  ASSERT_EQ(o.status, 0) << o.text;
  const auto j = nlohmann::json::parse(o.text);
  EXPECT_EQ(j["returns"].size(), 7u);
  EXPECT_EQ(j["lengths"].size(), 7u);
  for (const char* k : {"mean", "std", "median", "min", "max"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(run_tpg("play CartPole-v1 --policy " + champ + " --episodes 7 --seed 3 --json").text, o.text);
  o = run_tpg("eval " + champ + " --episodes 3");
  EXPECT_NE(o.text.find("median"), std::string::npos);
  o = run_tpg("inspect " + champ + " --dot " + (dir / "g.dot").string());
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("reachable"), std::string::npos);
  EXPECT_NE(o.text.find(" of the 4 observation entries"), std::string::npos) << o.text;  // CartPole
  EXPECT_TRUE(fs::exists(dir / "g.dot"));
  o = run_tpg("play Pendulum-v1 --policy " + champ);
  EXPECT_EQ(o.status, 2);  // trained on another env
  // A second train into the same folder is refused instead of overwriting the run.
  o = run_tpg("train " + (dir / "c.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("--resume"), std::string::npos);
  // A truncated champion is rejected with a clear error.
  const std::string text = read_text(champ);
  write_text(dir / "cut.json", text.substr(0, text.size() / 3));
  o = run_tpg("eval " + (dir / "cut.json").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("cut.json"), std::string::npos);
  fs::remove_all(dir);
}

// A curriculum (thesis 4.3) as a user runs one: train, then `tpg eval` reports every task on the same
// seeds, `tpg play` plays the task named on the command line, and a task outside it is refused.
TEST(Cli, CurriculumTrainsAndEvalReportsEveryTask) {
  const fs::path dir = tpg::test::empty_dir("cli", "curriculum");
  write_text(dir / "c.toml",
             "N = 10\nG = 4\ne = 2\ntau = 2\nframes = 50\nseed = 5\nprog_maxInit = 8\nactProg_maxInit = 8\n"
             "[[tasks]]\nenv = \"Pendulum-v1\"\nenv_params = { g = 10.0 }\n"
             "[[tasks]]\nenv = \"Pendulum-v1\"\nenv_params = { g = 2.0 }\n");
  ASSERT_EQ(run_tpg("train " + (dir / "c.toml").string() + " --out " + (dir / "run").string()).status, 0);
  const std::string champ = (dir / "run" / "champion.json").string();
  CliOutput o = run_tpg("eval " + champ + " --episodes 3 --seed 1");
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("task 0: Pendulum-v1 (g=10)"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("task 1: Pendulum-v1 (g=2)"), std::string::npos) << o.text;
  o = run_tpg("eval " + champ + " --episodes 3 --seed 1 --json");
  ASSERT_EQ(o.status, 0) << o.text;
  const auto j = nlohmann::json::parse(o.text);
  ASSERT_EQ(j["tasks"].size(), 2u);
  EXPECT_EQ(j["tasks"][1]["env"], "Pendulum-v1");
  EXPECT_EQ(j["tasks"][1]["returns"].size(), 3u);
  // Two gravities, one agent: the scores differ.
  EXPECT_NE(j["tasks"][0]["returns"], j["tasks"][1]["returns"]);
  // `tpg play` plays the first task with that id, and its summary is eval's task 0.
  o = run_tpg("play Pendulum-v1 --policy " + champ + " --episodes 3 --seed 1 --json");
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_EQ(nlohmann::json::parse(o.text)["returns"], j["tasks"][0]["returns"]);
  o = run_tpg("play CartPole-v1 --policy " + champ);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("was trained on the tasks Pendulum-v1, Pendulum-v1, not CartPole-v1"), std::string::npos)
      << o.text;
  // `tpg inspect` traces every task of a curriculum champion (task 0 first, then the others).
  o = run_tpg("inspect " + champ + " --seed 1");
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("seed 1, task 0 (Pendulum-v1): return "), std::string::npos) << o.text;
  const auto one = nlohmann::json::parse(run_tpg("eval " + champ + " --episodes 1 --seed 1 --json").text);
  EXPECT_NE(o.text.find(fmt::format("task 1      Pendulum-v1: return {:.4f}, ",
                                    one["tasks"][1]["returns"][0].get<double>())),
            std::string::npos)
      << o.text;  // the episode `tpg eval` plays on task 1
  // The single-task analysis refuses a curriculum run instead of scoring it on its first task.
  o = run_tpg("analyze " + (dir / "run").string() + " --out " + (dir / "analysis").string());
  EXPECT_EQ(o.status, 2) << o.text;
  EXPECT_NE(o.text.find("a curriculum run (2 tasks)"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("use `tpg generalize`"), std::string::npos) << o.text;
  // The multi-task protocol (thesis 5.5.2): every top agent on every task on the same seeds. Rank 1 is
  // the champion, so its rows are eval's numbers; the run alone is its own TPGr group.
  o = run_tpg("generalize " + (dir / "run").string() + " --out " + (dir / "gen").string() +
              " --episodes 3 --seed 1 --top 2 --threads 2");
  ASSERT_EQ(o.status, 0) << o.text;
  const std::string scores = read_text(dir / "gen" / "scores.csv");
  EXPECT_EQ(scores.rfind("run,type,seed,rank,training_fitness,task,env,episodes,mean,sd,median,min,max\n", 0), 0u);
  EXPECT_EQ(std::count(scores.begin(), scores.end(), '\n'), 1 + 2 * 2) << scores;  // 2 agents x 2 tasks
  for (int t = 0; t < 2; ++t)
    EXPECT_NE(scores.find(fmt::format(",{},Pendulum-v1,3,{},", t, j["tasks"][t]["mean"].get<double>())), std::string::npos)
        << scores;
  const std::string returns = read_text(dir / "gen" / "returns.csv");
  EXPECT_EQ(std::count(returns.begin(), returns.end(), '\n'), 1 + 2 * 2 * 3);
  // Two tasks have no combination of 3: the table is its header alone.
  EXPECT_EQ(read_text(dir / "gen" / "table.csv"), "group,tasks,type,agents,mean,best\n");
  const auto g = nlohmann::json::parse(read_text(dir / "gen" / "generalization.json"));
  EXPECT_EQ(g["format"], "tpg-generalization");
  EXPECT_EQ(g["runs"][0]["type"], "tpgr");
  EXPECT_EQ(g["runs"][0]["agents"].size(), 2u);
  // The same numbers with one thread.
  o = run_tpg("generalize " + (dir / "run").string() + " --out " + (dir / "gen1").string() +
              " --episodes 3 --seed 1 --top 2 --threads 1");
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_EQ(read_text(dir / "gen1" / "scores.csv"), scores);
  // Packed agents (the committed study runs) get a hint, not a missing-file error.
  fs::rename(dir / "run" / "top", dir / "top_aside");
  fs::rename(dir / "run" / "champion.json", dir / "champion_aside.json");
  write_text(dir / "run" / "agents.tar.xz", "x");
  o = run_tpg("generalize " + (dir / "run").string() + " --out " + (dir / "gen2").string());
  EXPECT_EQ(o.status, 2) << o.text;
  EXPECT_NE(o.text.find("unpack them first (scripts/vizdoom_agents.sh unpack"), std::string::npos) << o.text;
  fs::remove_all(dir);
}

// The held-out memory condition of `tpg generalize` (issue 35 item 4): a population-memory run's top
// agents start every held-out episode from a cold memory (the default) or from the memory training
// left (--memory trained, chain 0 of RUN/memory.json); rank 1 is the champion, so its scores are
// `tpg eval`'s without and with `--memory RUN/memory.json`.
TEST(Cli, GeneralizeHeldOutMemoryColdOrTrained) {
  const fs::path dir = tpg::test::empty_dir("cli", "generalize_memory");
  write_text(dir / "c.toml",
             "N = 20\nG = 6\ne = 2\ntau = 2\nframes = 50\nseed = 5\nprog_maxInit = 48\nactProg_maxInit = 48\n"
             "ops = \"memory\"\nmemory_scope = \"population\"\nmemory_columns = 8\n"
             "[[tasks]]\nenv = \"Pendulum-v1\"\nenv_params = { g = 10.0 }\n"
             "[[tasks]]\nenv = \"Pendulum-v1\"\nenv_params = { g = 2.0 }\n");
  ASSERT_EQ(run_tpg("train " + (dir / "c.toml").string() + " --out " + (dir / "run").string()).status, 0);
  ASSERT_TRUE(fs::exists(dir / "run" / "memory.json"));
  const std::string champ = (dir / "run" / "champion.json").string();
  const std::string run = (dir / "run").string();
  std::vector<std::string> both;
  for (const char* memory : {"cold", "trained"}) {
    SCOPED_TRACE(memory);
    const bool trained = std::string(memory) == "trained";
    const CliOutput e = run_tpg("eval " + champ + " --episodes 3 --seed 1 --json" +
                                (trained ? " --memory " + (dir / "run" / "memory.json").string() : std::string()));
    ASSERT_EQ(e.status, 0) << e.text;
    const auto j = nlohmann::json::parse(e.text.substr(e.text.find('{')));
    const fs::path out = dir / (std::string("gen_") + memory);
    const CliOutput o = run_tpg("generalize " + run + " --out " + out.string() + " --episodes 3 --seed 1 --top 3 --memory " +
                                memory);
    ASSERT_EQ(o.status, 0) << o.text;
    const std::string scores = read_text(out / "scores.csv");
    both.push_back(scores);
    for (int t = 0; t < 2; ++t)
      EXPECT_NE(scores.find(fmt::format(",{},Pendulum-v1,3,{},", t, j["tasks"][t]["mean"].get<double>())),
                std::string::npos)
          << scores << e.text;
    EXPECT_EQ(nlohmann::json::parse(read_text(out / "generalization.json"))["options"]["memory"], memory);
  }
  ASSERT_EQ(both.size(), 2u);
  EXPECT_NE(both[0], both[1]) << "an agent that reads the memory scores otherwise from the trained one";
  // --memory trained needs the memory training left.
  fs::remove(dir / "run" / "memory.json");
  const CliOutput o = run_tpg("generalize " + run + " --out " + (dir / "gen_x").string() + " --memory trained");
  EXPECT_EQ(o.status, 2) << o.text;
  EXPECT_NE(o.text.find("memory.json: not found; --memory trained"), std::string::npos) << o.text;
  EXPECT_NE(run_tpg("generalize " + run + " --out " + (dir / "gen_y").string() + " --memory warm").status, 0);
  fs::remove_all(dir);
}

// Candidates ranked on every task (issue 35 item 3): every root of the final population plays every
// task on the ranking seeds; ranking.csv holds the population with each task's mean, its eq. 4.2 F
// (recomputed here from the means) and their sum, best first; the candidates generalized are the
// first --top of it, each scoring what `tpg eval` gives the same agent.
// TPGd acting over every combination of buttons (atomic_actions, which only decodes its atomic
// actions) is assessed beside TPGr on the same tasks (issue 35's fixed protocol); tasks that differ
// otherwise (a timeout) are still refused.
TEST(Cli, GeneralizeComparesTpgdCombinationsWithTpgr) {
  const fs::path dir = tpg::test::empty_dir("cli", "generalize_atomic");
  const std::string base = "N = 6\nG = 2\ne = 1\ntau = 1\nframes = 12\nseed = 2\nprog_maxInit = 8\nactProg_maxInit = 8\n";
  const auto tasks = [](const std::string& extra, int timeout) {
    return "[[tasks]]\nenv = \"VizdoomBasic-v0\"\nenv_params = { timeout = " + std::to_string(timeout) + extra +
           " }\n[[tasks]]\nenv = \"VizdoomDefendCenter-v0\"\nenv_params = { timeout = 300" + extra + " }\n";
  };
  write_text(dir / "d.toml", base + "action = \"discrete\"\n" + tasks(", atomic_actions = \"combinations\"", 300));
  write_text(dir / "r.toml", base + "action = \"program\"\nactProg_regs = 7\n" + tasks("", 300));
  write_text(dir / "t.toml", base + "action = \"program\"\nactProg_regs = 7\n" + tasks("", 200));
  for (const char* k : {"d", "r", "t"})
    ASSERT_EQ(run_tpg("train " + (dir / (std::string(k) + ".toml")).string() + " --out " + (dir / k).string()).status, 0)
        << k;
  CliOutput o = run_tpg("generalize " + (dir / "d").string() + " " + (dir / "r").string() + " --out " +
                        (dir / "gen").string() + " --episodes 1 --top 2");
  EXPECT_EQ(o.status, 0) << o.text;
  o = run_tpg("generalize " + (dir / "r").string() + " " + (dir / "t").string() + " --out " + (dir / "gen2").string() +
              " --episodes 1 --top 2");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("its tasks differ from those of"), std::string::npos) << o.text;
  fs::remove_all(dir);
}

TEST(Cli, GeneralizeCandidatesRankedOnEveryTask) {
  const fs::path dir = tpg::test::empty_dir("cli", "generalize_every_task");
  write_text(dir / "c.toml",
             "N = 12\nG = 3\ne = 2\ntau = 1\nframes = 40\nseed = 3\nprog_maxInit = 24\nactProg_maxInit = 24\n"
             "curriculum_norm = \"minmax\"\n"
             "[[tasks]]\nenv = \"Pendulum-v1\"\nenv_params = { g = 10.0 }\n"
             "[[tasks]]\nenv = \"Pendulum-v1\"\nenv_params = { g = 2.0 }\n"
             "[[tasks]]\nenv = \"Pendulum-v1\"\nenv_params = { g = 5.0 }\n");
  ASSERT_EQ(run_tpg("train " + (dir / "c.toml").string() + " --out " + (dir / "run").string()).status, 0);
  const fs::path out = dir / "gen";
  const CliOutput o = run_tpg("generalize " + (dir / "run").string() + " --out " + out.string() +
                              " --episodes 2 --seed 1 --top 3 --candidates every-task --rank-episodes 2");
  ASSERT_EQ(o.status, 0) << o.text;
  // ranking.csv: the assessed population, 3 rows each, best first.
  std::istringstream in(read_text(out / "ranking.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "run,rank,team,training_fitness,task,env,mean,F,sum");
  std::map<int, std::vector<double>> mean, F;
  std::map<int, double> sum;
  std::map<int, long> team;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    ASSERT_EQ(c.size(), 9u) << line;
    const int rank = std::stoi(c[1]);
    mean[rank].push_back(std::stod(c[6]));
    F[rank].push_back(std::stod(c[7]));
    sum[rank] = std::stod(c[8]);
    team[rank] = std::stol(c[2]);
  }
  // The roots training assessed (with a fitness), not the children of the last refill.
  const tpg::CheckpointData cp = tpg::read_checkpoint(dir / "run" / "checkpoint.json");
  std::size_t assessed = 0;
  for (const tpg::TeamId r : cp.graph.roots()) assessed += cp.graph.team(r).fitness.has_value();
  ASSERT_LT(assessed, cp.graph.roots().size());
  ASSERT_EQ(mean.size(), assessed);
  for (const auto& [r, t] : team) EXPECT_TRUE(cp.graph.team(static_cast<tpg::TeamId>(t)).fitness.has_value()) << t;
  for (int g = 0; g < 3; ++g) {
    double lo = 1e300, hi = -1e300;
    for (const auto& [r, m] : mean) {
      lo = std::min(lo, m[static_cast<std::size_t>(g)]);
      hi = std::max(hi, m[static_cast<std::size_t>(g)]);
    }
    for (const auto& [r, m] : mean)
      EXPECT_NEAR(F[r][static_cast<std::size_t>(g)], hi > lo ? (m[static_cast<std::size_t>(g)] - lo) / (hi - lo) : 1.0,
                  1e-9);
  }
  for (int r = 1; r <= static_cast<int>(assessed); ++r) {
    EXPECT_NEAR(sum[r], F[r][0] + F[r][1] + F[r][2], 1e-9) << r;
    if (r > 1) {
      EXPECT_GE(sum[r - 1], sum[r]) << r;
    }
  }
  // The candidates are ranking's first three, named by the checkpoint's team; each plays what
  // `tpg eval` of the same agent gives (its agent file written from the checkpoint here).
  const auto j = nlohmann::json::parse(read_text(out / "generalization.json"));
  EXPECT_EQ(j["options"]["candidates"], "every-task");
  const auto& agents = j["runs"][0]["agents"];
  ASSERT_EQ(agents.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NE(agents[k]["file"].get<std::string>().find(fmt::format("checkpoint.json#team{}", team[k + 1])),
              std::string::npos)
        << agents[k];
    EXPECT_NEAR(agents[k]["rank_sum"].get<double>(), sum[k + 1], 1e-9);
  }
  tpg::AgentFile best;
  best.config = cp.config;
  best.graph = tpg::extract_agent(cp.graph, static_cast<tpg::TeamId>(team[1]));
  best.root = static_cast<tpg::TeamId>(team[1]);
  tpg::EnvInfo info = tpg::env_info(cp.config.env);
  write_text(dir / "best.json", tpg::agent_file_json(best, info));
  const CliOutput e = run_tpg("eval " + (dir / "best.json").string() + " --episodes 2 --seed 1 --json");
  ASSERT_EQ(e.status, 0) << e.text;
  const auto je = nlohmann::json::parse(e.text.substr(e.text.find('{')));
  EXPECT_NEAR(agents[0]["tasks"][1]["mean"].get<double>(), je["tasks"][1]["mean"].get<double>(), 1e-12);
  // Without the checkpoint there is no population to rank.
  fs::remove(dir / "run" / "checkpoint.json");
  const CliOutput m = run_tpg("generalize " + (dir / "run").string() + " --out " + (dir / "gen2").string() +
                              " --candidates every-task");
  EXPECT_EQ(m.status, 2) << m.text;
  EXPECT_NE(m.text.find("checkpoint.json: not found; --candidates every-task"), std::string::npos) << m.text;
  fs::remove_all(dir);
}

TEST(Cli, SigintCheckpointsAndResumeMatchesAnUninterruptedRun) {
  const fs::path dir = tpg::test::empty_dir("cli", "sigint");
  write_text(
      dir / "c.toml",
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
  ASSERT_EQ(run_tpg("train --resume " + run_dir.string() + " --generations " + G).status, 0);
  EXPECT_EQ(log_rows(run_dir / "log.csv"), done + 3);
  ASSERT_EQ(run_tpg("train " + (dir / "c.toml").string() + " --out " + (dir / "whole").string() + " --generations " + G)
                .status,
            0);
  EXPECT_EQ(read_text(run_dir / "champion.json"), read_text(dir / "whole" / "champion.json"));
  EXPECT_EQ(read_text(run_dir / "checkpoint.json"), read_text(dir / "whole" / "checkpoint.json"));
  fs::remove_all(dir);
}

TEST(Cli, PlayVizdoomScenarios) {
  // Built-in policies print the usual summary; --render writes frames, the contact sheet and the GIF.
  const fs::path dir = tpg::test::fresh_dir("cli", "vizdoom");
  CliOutput o = run_tpg("play VizdoomBasic-v0 --policy idle --episodes 3 --seed 0 --json");
  ASSERT_EQ(o.status, 0) << o.text;
  auto j = nlohmann::json::parse(o.text);
  EXPECT_EQ(j["returns"], nlohmann::json::array({-300.0, -300.0, -300.0}));
  EXPECT_EQ(j["lengths"], nlohmann::json::array({75, 75, 75}));
  // --env-param reaches the built-in policies' environment: frame skip 1 is 300 decisions.
  o = run_tpg("play VizdoomBasic-v0 --policy idle --episodes 1 --seed 0 --json --env-param frame_skip=1");
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("\"lengths\":[300]"), std::string::npos) << o.text;
  o = run_tpg("play VizdoomBasic-v0 --policy scripted --episodes 2 --seed 0 --render " + dir.string());
  ASSERT_EQ(o.status, 0) << o.text;
  for (const char* ep : {"episode_0", "episode_1"})
    for (const char* f : {"frame_00000.png", "frame_00001.png", "sheet.png", "episode.gif"})
      EXPECT_TRUE(fs::exists(dir / ep / f)) << ep << "/" << f;
  o = run_tpg("play VizdoomTakeCover-v0 --policy heuristic");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("idle, random, scripted or a CHAMPION"), std::string::npos) << o.text;
  o = run_tpg("play VizdoomDefendLine --policy idle");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("did you mean 'VizdoomDefendLine-v0'"), std::string::npos) << o.text;
  fs::remove_all(dir);
}

// --env-param on eval and play: a champion recorded without `physics` (an older file) plays as
// "2.4.1"; --env-param physics=2.3 overrides it and says so; a wrong value is rejected by name.
TEST(Cli, EnvParamOverridesARecordedEnvParameter) {
  const std::string champion = std::string(TPG_TEST_DATA_DIR) + "/bipedal/legacy_champion_sbbr_seed5.json";
  const CliOutput plain = run_tpg("eval " + champion + " --episodes 1 --json");
  EXPECT_EQ(plain.status, 0) << plain.text;
  EXPECT_EQ(plain.text.find("--env-param"), std::string::npos);
  const CliOutput over = run_tpg("eval " + champion + " --episodes 1 --json --env-param physics=2.3");
  EXPECT_EQ(over.status, 0) << over.text;
  EXPECT_NE(over.text.find("env parameter physics = 2.3 (--env-param; was 2.4.1)"), std::string::npos) << over.text;
  EXPECT_NE(plain.text, over.text);
  const CliOutput play = run_tpg("play BipedalWalker-v3 --policy heuristic --episodes 1 --env-param physics=2.4.1");
  EXPECT_EQ(play.status, 0) << play.text;
  EXPECT_NE(play.text.find("env parameter physics = 2.4.1 (--env-param; the default was 2.3.10)"), std::string::npos)
      << play.text;
  // A parameter no default names (ViZDoom's atomic_actions is 0 unless set).
  const CliOutput doom = run_tpg("play VizdoomBasic-v0 --policy idle --episodes 1 --env-param atomic_actions=combinations");
  EXPECT_EQ(doom.status, 0) << doom.text;
  EXPECT_NE(doom.text.find("env parameter atomic_actions = combinations (--env-param; was the environment's default)"),
            std::string::npos)
      << doom.text;
  const CliOutput bad = run_tpg("eval " + champion + " --episodes 1 --env-param physics=2.4");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.text.find("expected one of \"2.3\", \"2.4.1\""), std::string::npos) << bad.text;
}

namespace {

// A kill point as the failure messages list it: " fresh+120" (SIGKILL 120 ms after a fresh start) or " resume+120".
std::string fmt_point(double ms, bool resume) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s%.0f", resume ? " resume+" : " fresh+", ms);
  return buf;
}

}  // namespace

// Issue 11 item 2: numbers from the command line are range-checked, never wrapped.
TEST(Cli, SeedsAndCountsAreRangeCheckedNotWrapped) {
  const fs::path dir = tpg::test::empty_dir("cli", "wrap");
  write_text(dir / "c.toml", kConfig);
  const std::string cfg = (dir / "c.toml").string();
  for (const std::string& args : std::vector<std::string>{"train " + cfg + " --out " + (dir / "r").string() + " --seed -1",
        "train " + cfg + " --out " + (dir / "r").string() + " --seed 9223372036854775808", "play CartPole-v1 --seed -1",
        "play CartPole-v1 --seed 18446744073709551615", "play CartPole-v1 --seed 1e3"}) {
    const CliOutput o = run_tpg(args);
    EXPECT_NE(o.status, 0) << args;
    EXPECT_NE(o.text.find("--seed: "), std::string::npos) << args << "\n" << o.text;
    EXPECT_NE(o.text.find("is not an integer in [0, 9223372036854775807]"), std::string::npos) << args << "\n" << o.text;
  }
  EXPECT_FALSE(fs::exists(dir / "r"));
  CliOutput o = run_tpg("play CartPole-v1 --episodes -1");
  EXPECT_NE(o.text.find("--episodes: '-1' is not an integer in [1, 4294967295]"), std::string::npos) << o.text;
  o = run_tpg("train " + cfg + " --out " + (dir / "r").string() + " --generations 4294967296");
  EXPECT_NE(o.text.find("--generations: '4294967296' is not an integer in [1, 4294967295]"), std::string::npos)
      << o.text;
  o = run_tpg("train " + cfg + " --out " + (dir / "r").string() + " --threads -1");
  EXPECT_NE(o.text.find("--threads: '-1' is not an integer in [0, 1024]"), std::string::npos) << o.text;
  // The largest seed trains and is read back from config.toml by --resume.
  ASSERT_EQ(
      run_tpg("train " + cfg + " --out " + (dir / "r").string() + " --seed 9223372036854775807 --generations 2").status,
      0);
  EXPECT_NE(read_text(dir / "r" / "config.toml").find("seed = 9223372036854775807\n"), std::string::npos);
  o = run_tpg("train --resume " + (dir / "r").string() + " --generations 3");
  EXPECT_EQ(o.status, 0) << o.text;
  // --generations below the checkpoint's generation is refused, not run as nothing.
  o = run_tpg("train --resume " + (dir / "r").string() + " --generations 1");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("--generations 1 is below the checkpoint's generation 3"), std::string::npos) << o.text;
  o = run_tpg("eval " + (dir / "r" / "champion.json").string() + " --seed -1");
  EXPECT_NE(o.text.find("--seed: '-1' is not an integer"), std::string::npos) << o.text;
  o = run_tpg("inspect " + (dir / "r" / "champion.json").string() + " --seed -1");
  EXPECT_NE(o.text.find("--seed: '-1' is not an integer"), std::string::npos) << o.text;
  // Issue 31: the seeds of analyze, generalize and bipedal-replay were still read wrapped.
  const std::string run_dir = (dir / "r").string(), out = " --out " + (dir / "a").string();
  for (const auto& [args, option] : std::vector<std::pair<std::string, std::string>>{
           {"analyze " + run_dir + out + " --select-seed -1", "--select-seed"},
           {"analyze " + run_dir + out + " --test-seed 18446744073709551615", "--test-seed"},
           {"generalize " + run_dir + out + " --seed -1", "--seed"},
           {"bipedal-replay --data " + cfg + " --seed -1", "--seed"}}) {
    o = run_tpg(args);
    EXPECT_NE(o.status, 0) << args;
    EXPECT_NE(o.text.find(option + ": "), std::string::npos) << args << "\n" << o.text;
    EXPECT_NE(o.text.find("is not an integer in [0, 9223372036854775807]"), std::string::npos) << args << "\n"
                                                                                               << o.text;
  }
  o = run_tpg("bipedal-champions --agents " + dir.string() + " --data " + cfg + " --episodes 0");
  EXPECT_NE(o.text.find("--episodes: '0' is not an integer in [1, 4294967295]"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(dir / "a"));
  fs::remove_all(dir);
}

// Issue 11 items 3-5: messages that name the file or the choices; files of the wrong kind.
TEST(Cli, WrongKindsOfFilesAndPoliciesAreNamed) {
  const fs::path dir = tpg::test::empty_dir("cli", "kinds");
  write_text(dir / "c.toml", kConfig);
  const fs::path r = dir / "r";
  ASSERT_EQ(run_tpg("train " + (dir / "c.toml").string() + " --out " + r.string()).status, 0);
  CliOutput o = run_tpg("play CartPole-v1 --policy scripted");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("--policy for CartPole-v1 is random or a CHAMPION file; there is no file 'scripted'"),
            std::string::npos)
      << o.text;
  fs::create_directories(dir / "dotdir");
  o = run_tpg("inspect " + (r / "champion.json").string() + " --dot " + (dir / "dotdir").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("cannot write " + (dir / "dotdir").string() + ": it is a directory"), std::string::npos)
      << o.text;
  EXPECT_FALSE(fs::exists(dir / "dotdir.tmp"));
  write_text(dir / "afile", "x");
  o = run_tpg("train " + (dir / "c.toml").string() + " --out " + (dir / "afile" / "run").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("tpg: error: " + (dir / "afile" / "run").string() + ": cannot create directories: Not a directory"),
            std::string::npos)
      << o.text;
  write_text(dir / "empty.toml", "");
  o = run_tpg("train " + (dir / "empty.toml").string() + " --out " + (dir / "e").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("empty.toml: key 'env' is missing"), std::string::npos) << o.text;
  write_text(dir / "bogus.toml", std::string(kConfig) + "[env_params]\nbogus = 1.0\n");
  o = run_tpg("train " + (dir / "bogus.toml").string() + " --out " + (dir / "b").string());
  EXPECT_NE(o.text.find("bogus.toml: key 'env_params': CartPole-v1: unknown parameter 'bogus'"), std::string::npos)
      << o.text;
  // A checkpoint whose config names another env than the run's config.toml.
  const std::string good = read_text(r / "checkpoint.json");
  std::string other = good;
  const std::string from = "env = \\\"CartPole-v1\\\"", to = "env = \\\"Acrobot-v1\\\"";
  ASSERT_NE(other.find(from), std::string::npos);
  other.replace(other.find(from), from.size(), to);
  write_text(r / "checkpoint.json", other);
  o = run_tpg("train --resume " + r.string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("config_toml disagrees with " + (r / "config.toml").string() +
                        ": `env = \"Acrobot-v1\"` in the checkpoint, `env = \"CartPole-v1\"` in config.toml"),
            std::string::npos)
      << o.text;
  write_text(r / "checkpoint.json", good);
  // log.csv or top/ of the wrong kind.
  fs::rename(r / "log.csv", r / "log.keep");
  fs::create_directories(r / "log.csv");
  o = run_tpg("train --resume " + r.string() + " --generations 6");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find((r / "log.csv").string() + ": cannot read: it is a directory"), std::string::npos) << o.text;
  fs::remove(r / "log.csv");
  fs::rename(r / "log.keep", r / "log.csv");
  fs::rename(r / "top", r / "top.keep");
  write_text(r / "top", "not a folder");
  o = run_tpg("train --resume " + r.string() + " --generations 6");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("cannot write " + (r / "top").string() + ": it is not a directory"), std::string::npos)
      << o.text;
  fs::remove(r / "top");
  fs::rename(r / "top.keep", r / "top");
  // Issue 31: a log.csv of another schema (a renamed column, schema 1's shorter header, another
  // schema line) would get rows that do not fit its header.
  const std::string log = read_text(r / "log.csv");
  const std::string log_path = (r / "log.csv").string();
  auto resume_with_log = [&](const std::string& from, const std::string& to) {
    std::string edited = log;
    edited.replace(edited.find(from), from.size(), to);
    write_text(r / "log.csv", edited);
    return run_tpg("train --resume " + r.string() + " --generations 6");
  };
  o = resume_with_log(",fit_mean,", ",fit_avg,");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find(log_path + ": line 2: header column 6 is 'fit_avg' where the log of this run (schema 2, 32 "
                                   "columns) has 'fit_mean'; expected that schema's header"),
            std::string::npos)
      << o.text;
  o = resume_with_log(",population,phase,phase_generation,stall,sbb_best,sbb_teams,sbb_learners,external_teams\n",
                      "\n");
  EXPECT_NE(o.text.find(log_path + ": line 2: header column 25 is missing (the header has 24 columns) where the log of "
                                   "this run (schema 2, 32 columns) has 'population'"),
            std::string::npos)
      << o.text;
  o = resume_with_log("external_teams\n", "external_teams,extra\n");
  EXPECT_NE(o.text.find(log_path + ": line 2: header column 33 is 'extra' where the log of this run (schema 2, 32 "
                                   "columns) has none"),
            std::string::npos)
      << o.text;
  o = resume_with_log("# tpg log.csv schema 2\n", "# tpg log.csv schema 4\n");
  EXPECT_NE(o.text.find(log_path + ": line 1: schema 4; expected schema 2, the log of this run"), std::string::npos)
      << o.text;
  write_text(r / "log.csv", log);
  // Issue 31: a top agent of another run (another seed, another env) would be written back as this
  // run's ranking and champion.
  const std::string checkpoint = read_text(r / "checkpoint.json"), agent2 = read_text(r / "top" / "agent_2.json");
  std::string acrobot = kConfig;
  acrobot.replace(acrobot.find("CartPole-v1"), 11, "Acrobot-v1");
  write_text(dir / "acrobot.toml", acrobot);
  ASSERT_EQ(run_tpg("train " + (dir / "c.toml").string() + " --out " + (dir / "s7").string() + " --seed 7").status, 0);
  ASSERT_EQ(
      run_tpg("train " + (dir / "acrobot.toml").string() + " --out " + (dir / "acro").string() + " --generations 1")
          .status,
      0);
  const std::string top2 = (r / "top" / "agent_2.json").string();
  write_text(r / "top" / "agent_2.json", read_text(dir / "s7" / "top" / "agent_2.json"));
  o = run_tpg("train --resume " + r.string() + " --generations 6");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find(top2 + ": config_toml disagrees with the run in " + r.string() +
                        ": `seed = 7` in the agent, `seed = 4` in the run's config; top/ holds only the run's own "
                        "agents"),
            std::string::npos)
      << o.text;
  write_text(r / "top" / "agent_2.json", read_text(dir / "acro" / "top" / "agent_1.json"));
  o = run_tpg("train --resume " + r.string() + " --generations 6");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find(top2 + ": config_toml disagrees with the run in " + r.string() +
                        ": `env = \"Acrobot-v1\"` in the agent, `env = \"CartPole-v1\"` in the run's config"),
            std::string::npos)
      << o.text;
  EXPECT_EQ(read_text(r / "log.csv"), log);  // refused before anything was written
  EXPECT_EQ(read_text(r / "checkpoint.json"), checkpoint);
  write_text(r / "top" / "agent_2.json", agent2);
  EXPECT_EQ(run_tpg("train --resume " + r.string() + " --generations 6").status, 0);
  fs::remove_all(dir);
}

// Issue 11 item 5: a missing log.csv is re-created with its header; a partial last line (an
// interrupted append) and rows after the checkpoint are dropped; champion.json is top/agent_1.json.
TEST(Cli, ResumeRepairsTheLogAndChampionIsTopAgentOne) {
  const fs::path dir = tpg::test::empty_dir("cli", "logfix");
  write_text(dir / "c.toml", kConfig);  // G = 5, checkpoint_every = 2
  const fs::path r = dir / "r", whole = dir / "whole";
  ASSERT_EQ(run_tpg("train " + (dir / "c.toml").string() + " --out " + whole.string()).status, 0);
  EXPECT_EQ(read_text(whole / "champion.json"), read_text(whole / "top" / "agent_1.json"));
  ASSERT_EQ(run_tpg("train " + (dir / "c.toml").string() + " --out " + r.string() + " --generations 4").status, 0);
  // The checkpoint is at generation 4; add what an interruption during generation 4 would leave.
  std::string log = read_text(r / "log.csv");
  const std::string row4 = log.substr(log.rfind('\n', log.size() - 2) + 1);
  std::ofstream(r / "log.csv", std::ios::app) << "4" << row4.substr(1) << "5,0.0";
  ASSERT_EQ(run_tpg("train --resume " + r.string() + " --generations 5").status, 0);
  EXPECT_EQ(log_without_timing(r / "log.csv"), log_without_timing(whole / "log.csv"));
  EXPECT_EQ(read_text(r / "champion.json"), read_text(whole / "champion.json"));
  EXPECT_EQ(read_text(r / "champion.json"), read_text(r / "top" / "agent_1.json"));
  // A missing log is re-created with its two header lines.
  fs::remove(r / "log.csv");
  ASSERT_EQ(run_tpg("train --resume " + r.string() + " --generations 6").status, 0);
  const std::string fresh = read_text(r / "log.csv");
  EXPECT_EQ(fresh.rfind("# tpg log.csv schema 2\ngeneration,wall_s,", 0), 0u) << fresh;
  EXPECT_EQ(log_rows(r / "log.csv"), 1u);
  // A log row that is not one is refused with the file and line.
  write_text(r / "log.csv",
             read_text(whole / "log.csv").substr(0, read_text(whole / "log.csv").find('\n', 30) + 1) + "x,1,2\n");
  const CliOutput o = run_tpg("train --resume " + r.string() + " --generations 7");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find((r / "log.csv").string() + ": line 3: generation 'x' is not an integer"), std::string::npos)
      << o.text;
  fs::remove_all(dir);
}

// Issue 11 tests: SIGKILL at points drawn from a fixed, printed seed, resume after each, and the end
// files are byte-identical to an uninterrupted run's (log.csv up to its timing columns).
TEST(Cli, SigkillAtSeededPointsThenResumeGivesByteIdenticalFiles) {
  const std::uint64_t seed = 11;
  const fs::path dir = tpg::test::empty_dir("cli", "sigkill");
  write_text(dir / "c.toml",
             "env = \"CartPole-v1\"\naction = \"discrete\"\nN = 20\nG = 16\ne = 2\nseed = 5\ncheckpoint_every = 3\n");
  const fs::path whole = dir / "whole", part = dir / "part";
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_tpg("train " + (dir / "c.toml").string() + " --out " + whole.string() + " --threads 2").status, 0);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> when(0.0, ms / 2);  // several kills land inside the run
  std::string points;
  int kills = 0;
  for (int attempt = 0; attempt < 40; ++attempt) {
    const bool resume = fs::exists(part / "checkpoint.json");
    const double delay = attempt < 8 ? when(rng) : 1e9;  // 8 kills at most, then run to the end
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int devnull = ::open("/dev/null", O_WRONLY);
      ::dup2(devnull, 1);
      ::dup2(devnull, 2);
      if (resume)
        ::execl(TPG_BINARY, TPG_BINARY, "train", "--resume", part.c_str(), "--threads", "2", nullptr);
      else
        ::execl(TPG_BINARY, TPG_BINARY, "train", (dir / "c.toml").c_str(), "--out", part.c_str(), "--threads", "2",
                nullptr);
      ::_exit(127);
    }
    const auto start = std::chrono::steady_clock::now();
    int st = 0;
    pid_t done = 0;
    while ((done = ::waitpid(pid, &st, WNOHANG)) == 0 &&
           std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() < delay)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (done == 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &st, 0);
      ++kills;
      points += fmt_point(delay, resume);
      continue;
    }
    ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "attempt " << attempt << " failed; kill points " << points;
    break;
  }
  std::printf("[sigkill] seed %llu, whole run %.0f ms, %d kills at (ms after start): %s\n",
              static_cast<unsigned long long>(seed), ms, kills, points.c_str());
  EXPECT_GE(kills, 1);
  for (const char* f : {"config.toml", "checkpoint.json", "champion.json"})
    EXPECT_EQ(read_text(part / f), read_text(whole / f)) << f << "; kill points " << points;
  for (int k = 1; k <= 5; ++k) {
    const std::string f = "top/agent_" + std::to_string(k) + ".json";
    EXPECT_EQ(read_text(part / f), read_text(whole / f)) << f << "; kill points " << points;
  }
  EXPECT_EQ(log_without_timing(part / "log.csv"), log_without_timing(whole / "log.csv")) << "kill points " << points;
  fs::remove_all(dir);
}

// Issue 31: an output path that is empty (`--out ''`: CLI11 takes it as given, and it meant the
// default folder, no file at all or a failed rename of ".tmp") is refused by option.
TEST(Cli, EmptyOutputPathsAreRefused) {
  const fs::path dir = tpg::test::empty_dir("cli", "emptyout");
  write_text(dir / "emptyout.toml", kConfig);
  const fs::path r = dir / "r";
  ASSERT_EQ(run_tpg("train " + (dir / "emptyout.toml").string() + " --out " + r.string() + " --generations 1").status,
            0);
  const std::string champ = (r / "champion.json").string();
  for (const auto& [args, option] : std::vector<std::pair<std::string, std::string>>{
           {"train " + (dir / "emptyout.toml").string() + " --out ''", "--out"},
           {"inspect " + champ + " --dot ''", "--dot"},
           {"export " + champ + " -o ''", "--out"},
           {"export " + champ + " -o " + (dir / "p.c").string() + " --header ''", "--header"},
           {"play CartPole-v1 --render ''", "--render"},
           {"analyze " + r.string() + " --out ''", "--out"},
           {"generalize " + r.string() + " --out ''", "--out"}}) {
    const CliOutput o = run_tpg(args);
    EXPECT_NE(o.status, 0) << args;
    EXPECT_NE(o.text.find(option + ": an empty path; expected a file or folder name"), std::string::npos)
        << args << "\n"
        << o.text;
  }
  EXPECT_FALSE(fs::exists("runs/emptyout-s4"));  // the default folder train used to fall back to
  fs::remove_all("runs/emptyout-s4");
  EXPECT_FALSE(fs::exists(dir / "p.c"));
  fs::remove_all(dir);
}

// Issue 31: `--resume DIR` continues the run in DIR with its own seed; --seed and --out were ignored
// without a word, and are refused now, before anything is written.
TEST(Cli, ResumeRefusesSeedAndOut) {
  const fs::path dir = tpg::test::empty_dir("cli", "resumeargs");
  write_text(dir / "c.toml", kConfig);
  const fs::path r = dir / "r";
  ASSERT_EQ(run_tpg("train " + (dir / "c.toml").string() + " --out " + r.string() + " --generations 2").status, 0);
  const std::string checkpoint = read_text(r / "checkpoint.json");
  CliOutput o = run_tpg("train --resume " + r.string() + " --seed 5 --generations 3");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("--seed: not with --resume: the run in " + r.string() +
                        " keeps the seed of its config.toml; expected --resume DIR without --seed"),
            std::string::npos)
      << o.text;
  o = run_tpg("train --resume " + r.string() + " --out " + (dir / "other").string() + " --generations 3");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("--out: not with --resume: a resumed run writes into its own folder " + r.string()),
            std::string::npos)
      << o.text;
  EXPECT_FALSE(fs::exists(dir / "other"));
  EXPECT_EQ(read_text(r / "checkpoint.json"), checkpoint);
  fs::remove_all(dir);
}

// Issue 31: an output that is one of the command's inputs would replace it; refused before anything
// is written, however the path is spelled ("d/./x", "d/../d/x").
TEST(Cli, OutputsThatAreInputsAreRefused) {
  const fs::path dir = tpg::test::fresh_dir("cli", "inout");
  fs::create_directories(dir / "cfg");
  write_text(dir / "cfg" / "config.toml", kConfig);
  const fs::path r = dir / "r";
  ASSERT_EQ(
      run_tpg("train " + (dir / "cfg" / "config.toml").string() + " --out " + r.string() + " --generations 1").status,
      0);
  const std::string champ = (r / "champion.json").string(), text = read_text(champ);
  const std::string dotted = (r / "." / "champion.json").string(), around = (r / ".." / "r" / "champion.json").string();
  CliOutput o = run_tpg("inspect " + champ + " --dot " + dotted);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("--dot: '" + dotted + "' is the agent file being inspected (" + champ +
                        "); expected another file for the DOT drawing"),
            std::string::npos)
      << o.text;
  o = run_tpg("export " + champ + " -o " + around);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("-o: '" + around + "' is the champion being exported (" + champ + ")"), std::string::npos)
      << o.text;
  o = run_tpg("export " + champ + " -o " + (dir / "p.c").string() + " --header " + champ);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("--header: '" + champ + "' is the champion being exported"), std::string::npos) << o.text;
  o = run_tpg("export " + champ + " -o " + (dir / "p.c").string() + " --header " + (dir / "." / "p.c").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("--header: '" + (dir / "." / "p.c").string() + "' is also the -o file (" +
                        (dir / "p.c").string() + "); expected another file for the header"),
            std::string::npos)
      << o.text;
  EXPECT_FALSE(fs::exists(dir / "p.c"));
  EXPECT_EQ(read_text(champ), text);
  // The run's config.toml would replace the config it was trained from.
  o = run_tpg("train " + (dir / "cfg" / "config.toml").string() + " --out " + (dir / "cfg" / ".").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("--out: '" + (dir / "cfg" / ".").string() + "' holds the config file " +
                        (dir / "cfg" / "config.toml").string() +
                        ", which the run would replace with its resolved config.toml; expected another folder"),
            std::string::npos)
      << o.text;
  EXPECT_EQ(read_text(dir / "cfg" / "config.toml"), kConfig);
  // Frames rendered over the policy file.
  const fs::path walker = dir / "walker.json";
  fs::copy_file(std::string(TPG_TEST_DATA_DIR) + "/bipedal/legacy_champion_sbbr_seed5.json", walker);
  o = run_tpg("play BipedalWalker-v3 --policy " + walker.string() + " --episodes 1 --render " + walker.string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("--render: '" + walker.string() + "' is the --policy file"), std::string::npos) << o.text;
  fs::remove_all(dir);
}

// Issue 31: CLI11 answered `tpg trian` with "A subcommand is required".
TEST(Cli, UnknownSubcommandIsNamedWithASuggestion) {
  CliOutput o = run_tpg("trian c.toml");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("tpg: error: unknown subcommand 'trian'; expected one of train, eval, play, inspect, export, "
                        "analyze, generalize"),
            std::string::npos)
      << o.text;
  EXPECT_NE(o.text.find("; did you mean 'train'?"), std::string::npos) << o.text;
  o = run_tpg("inspekt x.json");
  EXPECT_NE(o.text.find("did you mean 'inspect'?"), std::string::npos) << o.text;
  o = run_tpg("xyzzyqwerty");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.text.find("unknown subcommand 'xyzzyqwerty'"), std::string::npos) << o.text;
  EXPECT_EQ(o.text.find("did you mean"), std::string::npos) << o.text;
  EXPECT_EQ(run_tpg("--version").status, 0);
}
