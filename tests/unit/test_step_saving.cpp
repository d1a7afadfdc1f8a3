// The opt-in step-saving options of training (issue 19, RunConfig::saving): the no-progress early end
// of an episode and racing. Each is checked against an independent reading of its rule, and runs with
// them stay deterministic across thread counts and resume.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "run_checks.hpp"
#include "test_util.hpp"
#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/evolve/variation.hpp"
#include "tpg/io/files.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

// The step at which the rule "the hull has not moved forward by d in k steps" ends an episode whose
// hull x after reset is x[0] and after step t is x[t], or 0 if it never does within x's steps.
std::uint32_t expected_stop(const std::vector<double>& x, std::uint32_t k, double d) {
  double mark = x[0];
  std::uint32_t mark_step = 0;
  for (std::uint32_t t = 1; t < x.size(); ++t) {
    if (x[t] >= mark + d) {
      mark = x[t];
      mark_step = t;
    } else if (t - mark_step >= k) {
      return t;
    }
  }
  return 0;
}

std::vector<std::string> log_column(const fs::path& log, const std::string& name) {
  std::ifstream in(log);
  std::string line;
  std::vector<std::string> out;
  int col = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (col < 0) {
      col = static_cast<int>(std::find(cells.begin(), cells.end(), name) - cells.begin());
      if (col == static_cast<int>(cells.size())) return {};
      continue;
    }
    out.push_back(cells.at(static_cast<std::size_t>(col)));
  }
  return out;
}

}  // namespace

TEST(NoProgress, EndsEpisodesExactlyWhereTheRuleSaysAndKeepsTheirPrefix) {
  for (const char* periodic : {"none", "harness"}) {
    SCOPED_TRACE(periodic);
    const RunConfig cfg =
        parse_config(std::string("env = \"BipedalWalker-v3\"\naction = \"program\"\nN = 40\n") +
                         "prog_maxInit = 24\nactProg_maxInit = 24\nperiodic_inputs = \"" + periodic + "\"\n",
                     "t.toml");
    const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
    Graph g;
    initial_population(g, v, 11);
    auto runner = make_runner(cfg.env);
    const std::uint32_t k = 40;
    const double d = 0.2;
    std::uint32_t stopped = 0, kept = 0;
    for (TeamId r : g.roots()) {
      const Policy p = agent_policy(g, r, cfg);
      EvalJob full;
      full.env = cfg.env;
      full.seed = 5;
      full.max_steps = 400;
      full.record_actions = true;
      const EvalResult whole = runner->run(p, full);
      // The hull's x over the whole episode, replayed from its actions on a bare walker.
      const std::vector<double> x = test::walker_hull_x(full.seed, whole.actions, whole.length);
      EvalJob cut = full;
      cut.progress_steps = k;
      cut.progress_distance = d;
      const EvalResult short_run = runner->run(p, cut);
      // no_progress_reward: the same episode, with the reward added only where the rule ended it.
      EvalJob charged = cut;
      charged.progress_reward = -100.0;
      EvalResult charged_run = runner->run(p, charged);
      const std::uint32_t stop = expected_stop(x, k, d);
      if (stop != 0 && (stop < whole.length || !whole.terminated)) {
        ++stopped;
        EXPECT_EQ(short_run.length, stop);
        EXPECT_TRUE(short_run.truncated);
        EXPECT_FALSE(short_run.terminated);
        // The same steps as the whole episode's first `stop`: actions and reward.
        EXPECT_TRUE(std::equal(short_run.actions.begin(), short_run.actions.end(), whole.actions.begin()));
        EvalJob capped = full;
        capped.max_steps = stop;
        EXPECT_EQ(short_run.episode_return, runner->run(p, capped).episode_return);
        EXPECT_EQ(charged_run.episode_return, short_run.episode_return - 100.0);
        charged_run.episode_return = short_run.episode_return;
        EXPECT_EQ(charged_run, short_run);
      } else {
        // The rule never fires before the episode ends by itself: nothing changes.
        ++kept;
        EXPECT_EQ(short_run, whole);
        EXPECT_EQ(charged_run, whole);
      }
    }
    // The initial population has agents of both kinds (standing or shuffling, and falling or moving).
    EXPECT_GT(stopped, 5u);
    EXPECT_GT(kept, 0u);
  }
}

TEST(NoProgress, OffMeansTheWholeEpisodeAndCountsFromTheHandOver) {
  const RunConfig cfg =
      parse_config("env = \"BipedalWalker-v3\"\naction = \"program\"\nN = 6\nregisters = \"decision\"\n"
                   "[env_params]\nphysics = \"2.3\"\n",  // an agent of this population that walks 120 steps there
                   "t.toml");
  const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
  Graph g;
  initial_population(g, v, 3);
  auto runner = make_runner(cfg.env);
  const Policy p = agent_policy(g, g.roots().front(), cfg);
  EvalJob full;
  full.env = cfg.env;
  full.seed = 9;
  full.max_steps = 300;
  full.record_actions = true;
  const EvalResult whole = runner->run(p, full);
  ASSERT_GT(whole.length, 120u);
  // A prefix of 100 steps, then the agent: the k steps are the agent's, counted from the hand-over.
  EvalJob handed = full;
  handed.handover_step = 100;
  handed.prefix_actions.assign(whole.actions.begin(), whole.actions.begin() + 100 * 4);
  handed.progress_steps = 10;
  handed.progress_distance = 1e9;  // no step is progress: the end comes exactly k agent steps after it
  const EvalResult r = runner->run(p, handed);
  EXPECT_EQ(r.length, 110u);
  EXPECT_TRUE(r.truncated);
}

namespace {

const char* kWalkerTpgr = R"(
algorithm = "tpg"
action = "program"
env = "BipedalWalker-v3"
periodic_inputs = "harness"
frames = 300
seed = 4
N = 16
G = 4
e = 2
rampancy = [2, 1, 2]
prog_maxInit = 16
actProg_maxInit = 16
checkpoint_every = 2
g_hh = 2
no_progress_steps = 40
no_progress_distance = 0.2
)";

const char* kCartPoleRacing = R"(
algorithm = "tpg"
action = "discrete"
env = "CartPole-v1"
frames = 200
seed = 7
N = 24
G = 6
e = 3
rampancy = [3, 1, 3]
prog_maxInit = 16
checkpoint_every = 2
racing_episodes = 1
)";

void run_to_end(const RunConfig& cfg, const fs::path& dir, int threads) {
  Trainer t(cfg, dir, threads);
  t.run();
}

}  // namespace

TEST(StepSaving, RunsAreThreadIndependentAndResumeByteIdentically) {
  std::vector<RunConfig> configs;
  for (const char* text : {kWalkerTpgr, kCartPoleRacing}) configs.push_back(parse_config(text, "test.toml"));
  configs.push_back(configs[0]);
  configs.back().saving.share_episodes = true;
  for (const RunConfig& cfg : configs) {
    test::expect_thread_and_resume_identical(cfg, "saving", [&](const fs::path& a) {
      const std::string log = read_file(a / "log.csv");
      EXPECT_EQ(log.rfind("# tpg log.csv schema 4\n", 0), 0u) << log;
      EXPECT_EQ(log_column(a / "log.csv", "env_steps").size(), cfg.evo.G);
      EXPECT_EQ(parse_config(read_file(a / "config.toml"), "config.toml"), cfg);
    });
  }
}

TEST(StepSaving, NoProgressSpendsFewerStepsAndTheLogCountsThem) {
  RunConfig cfg = parse_config(kWalkerTpgr, "test.toml");
  cfg.checkpoint_every = 0;
  cfg.evo.g_hh = 0;
  const fs::path dir = test::fresh_dir("saving", "steps");
  Trainer t(cfg, dir, 2);
  const GenerationStats st = t.run_generation();
  // Generation 0: every root played e episodes, then the champion's traced episode (whole).
  std::uint64_t played = 0;
  for (TeamId r : t.graph().roots())
    for (const EpisodeRecord& e : t.graph().team(r).episodes) played += e.length;
  const std::uint64_t deleted_steps = st.env_steps - played;  // deleted roots' episodes and the trace
  EXPECT_GT(deleted_steps, 0u);
  EXPECT_LT(st.env_steps, std::uint64_t{cfg.evo.N} * cfg.evo.e * cfg.frames);
  EXPECT_EQ(log_column(dir / "log.csv", "env_steps"), std::vector<std::string>{std::to_string(st.env_steps)});
  // Some training episodes were ended early, all counted as truncated at fewer than 300 steps.
  std::uint32_t short_ones = 0;
  for (TeamId r : t.graph().roots())
    for (const EpisodeRecord& e : t.graph().team(r).episodes) short_ones += e.length < cfg.frames;
  EXPECT_GT(short_ones, 0u);
  fs::remove_all(dir);
}

TEST(StepSaving, RacedOutAgentsNeverSurviveAndTheRestPlayEveryEpisode) {
  RunConfig cfg = parse_config(kCartPoleRacing, "test.toml");
  cfg.checkpoint_every = 0;
  const fs::path dir = test::fresh_dir("saving", "racing");
  Trainer t(cfg, dir, 2);
  std::uint32_t raced_out = 0;
  for (std::uint32_t g = 0; g < cfg.evo.G; ++g) {
    const GenerationStats st = t.run_generation();
    raced_out += st.raced_out;
    if (g == 0) {
      EXPECT_EQ(st.raced_out, 0u);  // no survivors yet: everyone plays everything
    }
    // After truncation no surviving root has fewer than e episodes.
    for (TeamId r : t.graph().roots()) {
      const Team& T = t.graph().team(r);
      if (T.fitness) {
        EXPECT_EQ(T.episodes.size(), cfg.evo.e) << "generation " << g;
      }
    }
  }
  EXPECT_GT(raced_out, 0u);
  fs::remove_all(dir);
}

TEST(StepSaving, StepBudgetStopsAfterTheGenerationThatSpendsItAndResumes) {
  RunConfig cfg = parse_config(kWalkerTpgr, "test.toml");
  cfg.evo.G = 6;
  const fs::path free_run = test::fresh_dir("saving", "free");
  run_to_end(cfg, free_run, 2);
  std::vector<std::uint64_t> steps;
  for (const std::string& s : log_column(free_run / "log.csv", "env_steps")) steps.push_back(std::stoull(s));
  ASSERT_EQ(steps.size(), 6u);
  const std::uint64_t three = steps[0] + steps[1] + steps[2];
  const std::vector<std::string> free_rows = [&] {
    std::vector<std::string> rows;
    std::stringstream ss(test::log_without_timing(free_run / "log.csv"));
    for (std::string line; std::getline(ss, line);) rows.push_back(line);
    return rows;
  }();
  // A budget of exactly three generations' steps stops after the third; one step more, after the fourth.
  for (const auto& [budget, rows] : {std::pair{three, 3u}, std::pair{three + 1, 4u}}) {
    RunConfig b = cfg;
    b.evo.G = 50;
    b.saving.max_env_steps = budget;
    const fs::path dir = test::fresh_dir("saving", "budget");
    run_to_end(b, dir, 1);
    const std::vector<std::string> col = log_column(dir / "log.csv", "env_steps");
    ASSERT_EQ(col.size(), rows) << "budget " << budget;
    // The generations it ran are the free run's (the budget changes only where training stops).
    std::stringstream ss(test::log_without_timing(dir / "log.csv"));
    std::vector<std::string> got;
    for (std::string line; std::getline(ss, line);) got.push_back(line);
    ASSERT_EQ(got.size(), free_rows.size() - (6 - rows));
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], free_rows[i]) << "line " << i;
    const std::string ck = read_file(dir / "checkpoint.json");
    EXPECT_NE(ck.find("\"env_steps\": " + std::to_string(three + (rows == 4 ? steps[3] : 0))), std::string::npos);
    EXPECT_NE(read_file(dir / "config.toml").find("\nmax_env_steps = " + std::to_string(budget) + "\n"),
              std::string::npos);
    // Stopped after two generations and resumed: the same run.
    if (rows == 4) test::expect_resume_identical(b, dir, "saving", 2);
    fs::remove_all(dir);
  }
  // Without a budget the checkpoint has no env_steps (other runs keep their files).
  EXPECT_EQ(read_file(free_run / "checkpoint.json").find("\"env_steps\""), std::string::npos);
  fs::remove_all(free_run);
}

// Snapshots (snapshot_env_steps; issue 33 item 2): the snapshot of a longer run at S steps is the run
// folder that a run with max_env_steps = S ends with: the same log rows (timing aside) and the same
// agents (graph, root, generation), differing only in the recorded config. A snapshot changes nothing
// in the run itself, and resume writes it again as it was.
TEST(StepSaving, SnapshotsAreTheShorterBudgetsRunFolders) {
  RunConfig cfg = parse_config(kWalkerTpgr, "test.toml");
  cfg.evo.G = 50;
  cfg.checkpoint_every = 1;
  const fs::path probe = test::fresh_dir("saving", "snap_probe");
  RunConfig free = cfg;
  free.evo.G = 5;
  run_to_end(free, probe, 2);
  std::vector<std::uint64_t> steps;
  for (const std::string& s : log_column(probe / "log.csv", "env_steps")) steps.push_back(std::stoull(s));
  ASSERT_EQ(steps.size(), 5u);
  const std::uint64_t two = steps[0] + steps[1], four = two + steps[2] + steps[3];
  // Snapshot at two generations' steps plus one (reached in the third), the budget at four.
  RunConfig longer = cfg;
  longer.saving.max_env_steps = four;
  longer.saving.snapshot_env_steps = {two + 1};
  RunConfig shorter = cfg;
  shorter.saving.max_env_steps = two + 1;
  const fs::path a = test::fresh_dir("saving", "snap_long"), b = test::fresh_dir("saving", "snap_short");
  run_to_end(longer, a, 2);
  run_to_end(shorter, b, 1);
  const fs::path snap = a / "snapshots" / ("steps_" + std::to_string(two + 1));
  ASSERT_TRUE(fs::is_directory(snap / "top"));
  EXPECT_EQ(test::log_without_timing(snap / "log.csv"), test::log_without_timing(b / "log.csv"));
  EXPECT_EQ(log_column(snap / "log.csv", "env_steps").size(), 3u);
  EXPECT_EQ(read_file(snap / "config.toml"), read_file(a / "config.toml"));
  std::size_t agents = 0;
  for (std::size_t k = 1; fs::exists(b / "top" / ("agent_" + std::to_string(k) + ".json")); ++k, ++agents) {
    const std::string name = "agent_" + std::to_string(k) + ".json";
    const AgentFile x = read_agent_file(snap / "top" / name), y = read_agent_file(b / "top" / name);
    EXPECT_EQ(x.root, y.root) << name;
    EXPECT_EQ(x.generation, y.generation) << name;
    EXPECT_EQ(agent_file_json(x, env_info(x.config.env)), agent_file_json(AgentFile{x.config, y.graph, y.root,
                                                                                      y.generation, y.code_version},
                                                                            env_info(x.config.env)))
        << name;
  }
  EXPECT_GT(agents, 0u);
  EXPECT_EQ(read_file(snap / "champion.json"), read_file(snap / "top" / "agent_1.json"));
  // The run with the snapshot is the run without it (but for the key in its config).
  RunConfig unsnapped = longer;
  unsnapped.saving.snapshot_env_steps.clear();
  const fs::path c = test::fresh_dir("saving", "snap_none");
  run_to_end(unsnapped, c, 1);
  EXPECT_EQ(test::log_without_timing(a / "log.csv"), test::log_without_timing(c / "log.csv"));
  EXPECT_FALSE(fs::exists(c / "snapshots"));
  // Stopped after two generations and resumed: the snapshot is written (again) byte for byte.
  test::expect_resume_identical(longer, a, "saving", 2);
  // Bad lists are refused with the key named.
  for (const auto& [bad, what] :
       {std::pair{"max_env_steps = 100\nsnapshot_env_steps = [50, 50]\n", "is out of range"},
        std::pair{"max_env_steps = 100\nsnapshot_env_steps = [100]\n", "is out of range"},
        std::pair{"snapshot_env_steps = [10]\n", "max_env_steps is 0"},
        std::pair{"max_env_steps = 100\nsnapshot_env_steps = [1.5]\n", "has the wrong type"}}) {
    const std::string text = std::string("env = \"CartPole-v1\"\n") + bad;  // a lambda cannot capture a binding (clang 14)
    const std::string msg = test::thrown<ConfigError>([&] { parse_config(text, "s.toml"); });
    EXPECT_NE(msg.find("snapshot_env_steps"), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
  for (const fs::path& d : {probe, a, b, c}) fs::remove_all(d);
}

// Shared episodes are exact: the run that plays every agent alone and the run that steps agents
// together while their actions agree write the same champion, checkpoint and log, but for
// config_toml (the key itself) and the steps spent, which are fewer overall and never more in a
// generation. The cases: no-progress with hitchhiker traces (Box actions), racing (discrete actions),
// and SBBr phases, whose agents take over from a champion's recorded prefix.
TEST(StepSaving, SharedEpisodesChangeNothingButTheSteps) {
  const std::string sbb = std::string(kWalkerTpgr) + "G_sbb = 3\ng_fail = 1\nn_sbb = 2\n";
  for (const std::string& text : {std::string(kWalkerTpgr), std::string(kCartPoleRacing), sbb}) {
    RunConfig all = parse_config(text, "test.toml");
    all.evo.G = 10;
    RunConfig shared = all;
    shared.saving.share_episodes = true;
    const fs::path a = test::fresh_dir("saving", "share_off"), b = test::fresh_dir("saving", "share_on");
    run_to_end(all, a, 2);
    run_to_end(shared, b, 2);
    auto without = [](const fs::path& file, std::initializer_list<const char*> keys) {
      nlohmann::json j = nlohmann::json::parse(read_file(file));
      for (const char* k : keys) j.erase(k);
      return j;
    };
    EXPECT_EQ(without(a / "champion.json", {"config_toml"}), without(b / "champion.json", {"config_toml"})) << text;
    EXPECT_EQ(without(a / "checkpoint.json", {"config_toml", "env_steps"}),
              without(b / "checkpoint.json", {"config_toml", "env_steps"}))
        << text;
    auto rows_without_steps = [](const fs::path& log) {
      std::vector<std::string> rows;
      std::stringstream ss(test::log_without_timing(log));
      for (std::string line; std::getline(ss, line);) rows.push_back(line.substr(0, line.rfind(',', line.size() - 2)));
      return rows;
    };
    EXPECT_EQ(rows_without_steps(a / "log.csv"), rows_without_steps(b / "log.csv")) << text;
    const std::vector<std::string> sa = log_column(a / "log.csv", "env_steps"),
                                   sb = log_column(b / "log.csv", "env_steps");
    ASSERT_EQ(sa.size(), sb.size());
    ASSERT_GE(sa.size(), all.evo.G);
    std::uint64_t ta = 0, tb = 0;
    for (std::size_t g = 0; g < sa.size(); ++g) {
      EXPECT_LE(std::stoull(sb[g]), std::stoull(sa[g])) << text << " row " << g;
      ta += std::stoull(sa[g]);
      tb += std::stoull(sb[g]);
    }
    EXPECT_LT(tb, ta) << text;
    if (text == sbb) {
      const std::vector<std::string> phase = log_column(a / "log.csv", "population");
      EXPECT_NE(std::find(phase.begin(), phase.end(), "sbbr"), phase.end()) << "no SBBr phase ran";
    }
    EXPECT_NE(read_file(b / "config.toml").find("\nshare_episodes = true\n"), std::string::npos);
    EXPECT_EQ(parse_config(read_file(b / "config.toml"), "config.toml"), shared);
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

namespace {

// A backend that keeps EvaluationBackend's own evaluate_shared (groups one after another here).
class SequentialShared final : public EvaluationBackend {
 public:
  void evaluate(std::span<const Policy> p, std::span<const EvalJob> j, std::span<EvalResult> o,
                const MemoryBank& m) override {
    inner_->evaluate(p, j, o, m);
  }
  int threads() const override { return 1; }

 private:
  std::unique_ptr<EvaluationBackend> inner_ = make_tbb_backend(1);
};

}  // namespace

// One batch, three ways: each job alone, shared on the thread pool, shared one group after another.
// The results are equal field for field; both shared ways simulate the same number of steps, fewer
// than the jobs' lengths summed (every agent is in the table twice, so half the jobs at least are
// another's course), and that number does not depend on the thread count.
TEST(StepSaving, SharedEpisodesMatchPlayingAloneOnEveryBackend) {
  RunConfig cfg = parse_config(kWalkerTpgr, "test.toml");
  cfg.checkpoint_every = 0;
  const fs::path dir = test::fresh_dir("saving", "shared_batch");
  Trainer t(cfg, dir, 2);
  for (int g = 0; g < 3; ++g) t.run_generation();
  std::vector<Policy> policies;
  for (TeamId r : t.graph().roots()) policies.push_back(agent_policy(t.graph(), r, cfg));
  const std::size_t n = policies.size();
  for (std::size_t i = 0; i < n; ++i) policies.push_back(policies[i]);
  std::vector<EvalJob> jobs;
  for (std::uint64_t seed : {5u, 6u})
    for (std::uint32_t a = 0; a < policies.size(); ++a) {
      EvalJob j;
      j.job_id = jobs.size();
      j.agent.index = a;
      j.env = cfg.env;
      j.seed = seed;
      j.max_steps = cfg.frames;
      j.progress_steps = 40;
      j.progress_distance = 0.2;
      jobs.push_back(j);
    }
  std::vector<EvalResult> alone(jobs.size()), pooled(jobs.size()), sequential(jobs.size()), one(jobs.size());
  make_tbb_backend(2)->evaluate(policies, jobs, alone);
  const std::uint64_t pooled_steps = make_tbb_backend(2)->evaluate_shared(policies, jobs, pooled);
  const std::uint64_t one_steps = make_tbb_backend(1)->evaluate_shared(policies, jobs, one);
  const std::uint64_t sequential_steps = SequentialShared().evaluate_shared(policies, jobs, sequential);
  std::uint64_t lengths = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(pooled[i], alone[i]) << "job " << i;
    EXPECT_EQ(sequential[i], alone[i]) << "job " << i;
    EXPECT_EQ(one[i], alone[i]) << "job " << i;
    lengths += alone[i].length;
  }
  EXPECT_EQ(pooled_steps, sequential_steps);
  EXPECT_EQ(one_steps, sequential_steps);
  EXPECT_LE(2 * pooled_steps, lengths);
  // A recording job cannot be shared: refused, not silently played without its recording.
  jobs[0].record_actions = true;
  EXPECT_THROW(make_tbb_backend(1)->evaluate_shared(policies, jobs, one), std::invalid_argument);
  fs::remove_all(dir);
}

// Restarts (RestartConfig): a population that stays below restart_below for restart_steps steps is
// replaced after that generation by a fresh one, drawn from the restart's own streams, whose uids go
// on from the run's; a run that is never below the bar is the run without restarts.
TEST(Restarts, AStuckPopulationIsReplacedAndOthersAreNotTouched) {
  RunConfig cfg = parse_config(kWalkerTpgr, "test.toml");
  cfg.checkpoint_every = 0;
  cfg.evo.G = 8;
  RunConfig stuck = cfg;
  stuck.restart = RestartConfig{3000, 1e9};  // always below: a restart every 3,000 steps
  const fs::path dir = test::fresh_dir("restart", "stuck");
  Trainer t(stuck, dir, 2);
  std::uint32_t restarts = 0;
  std::uint64_t steps = 0, since = 0, last_uid = 0;
  for (std::uint32_t g = 0; g < stuck.evo.G; ++g) {
    const GenerationStats st = t.run_generation();
    steps += st.env_steps;
    since += st.env_steps;
    EXPECT_EQ(st.restarted, since >= 3000) << "generation " << g;
    for (TeamId r : t.graph().roots()) last_uid = std::max(last_uid, t.graph().team(r).meta.uid);
    if (st.restarted) {
      ++restarts;
      since = 0;
      // N fresh roots born at the next generation, younger than everything before.
      EXPECT_EQ(t.graph().roots().size(), stuck.evo.N);
      for (TeamId r : t.graph().roots()) {
        EXPECT_EQ(t.graph().team(r).meta.created_gen, g + 1);
        EXPECT_FALSE(t.graph().team(r).fitness.has_value());
      }
    }
  }
  EXPECT_GE(restarts, 2u);
  EXPECT_EQ(t.env_steps(), steps);
  t.save_checkpoint();
  const std::string ck = read_file(dir / "checkpoint.json");
  EXPECT_NE(ck.find("\"restarts\": " + std::to_string(restarts)), std::string::npos);
  fs::remove_all(dir);
  // Under a step budget, no restart once fewer than restart_steps steps are left: with a budget of
  // one and a half restart periods the one restart comes at the first period, none after.
  {
    RunConfig budgeted = stuck;
    budgeted.evo.G = 50;
    budgeted.saving.max_env_steps = 3000 * 3 / 2;
    const fs::path d = test::fresh_dir("restart", "budget");
    Trainer tb(budgeted, d, 2);
    std::uint32_t n = 0;
    while (tb.env_steps() < budgeted.saving.max_env_steps) {
      const std::uint64_t before = tb.env_steps();
      const GenerationStats st = tb.run_generation();
      const bool room =
          budgeted.saving.max_env_steps > tb.env_steps() && budgeted.saving.max_env_steps - tb.env_steps() >= 3000;
      if (st.restarted) ++n;
      if (!room) {
        EXPECT_FALSE(st.restarted) << "restart with " << before << " + " << st.env_steps << " steps spent";
      }
    }
    EXPECT_LE(n, 1u);
    fs::remove_all(d);
  }
  // Never below the bar: the same run as without restarts (but for the key in config_toml).
  RunConfig never = cfg;
  never.restart = RestartConfig{1, -1e9};
  const fs::path a = test::fresh_dir("restart", "off"), b = test::fresh_dir("restart", "never");
  run_to_end(cfg, a, 2);
  run_to_end(never, b, 1);
  EXPECT_EQ(test::log_without_timing(a / "log.csv"), test::log_without_timing(b / "log.csv"));
  auto without_config = [](const fs::path& f) {
    nlohmann::json j = nlohmann::json::parse(read_file(f));
    j.erase("config_toml");
    return j;
  };
  EXPECT_EQ(without_config(a / "champion.json"), without_config(b / "champion.json"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Restarts, RunsAreThreadIndependentAndResumeAcrossARestart) {
  RunConfig cfg = parse_config(kWalkerTpgr, "test.toml");
  cfg.evo.G = 5;
  cfg.restart = RestartConfig{6000, 1e9};
  test::expect_thread_and_resume_identical(cfg, "restart", [&](const fs::path& a) {
    EXPECT_EQ(parse_config(read_file(a / "config.toml"), "config.toml"), cfg);
    EXPECT_NE(read_file(a / "checkpoint.json").find("\"restart_from\""), std::string::npos);
  });
}
