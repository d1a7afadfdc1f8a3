// The thesis's six periodic inputs (tpg-semantics.md section 9): the values of both forms against
// Python's math.sin/math.cos (tests/data/periodic_inputs_reference.json, written by
// tests/reference/periodic_inputs_reference.py), the wrapper around an environment, the clock of a
// handed-over agent, the config key and the champion file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "test_util.hpp"
#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/envs/periodic_inputs.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/variation.hpp"
#include "tpg/io/files.hpp"
#include "tpg/rng/streams.hpp"

using namespace tpg;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json reference() {
  std::ifstream in(std::string(TPG_TEST_DATA_DIR) + "/periodic_inputs_reference.json");
  EXPECT_TRUE(in.good());
  return json::parse(in);
}

std::vector<double> inputs(PeriodicInputs form, std::uint64_t i) {
  std::vector<double> v(kPeriodicInputCount);
  periodic_inputs(form, i, v.data());
  return v;
}

}  // namespace

TEST(PeriodicInputs, BothFormsMatchPythonBitForBit) {
  const json ref = reference();
  ASSERT_GT(ref.at("rows").size(), 100u);
  for (const json& row : ref.at("rows")) {
    const std::uint64_t i = row.at("i").get<std::uint64_t>();
    EXPECT_EQ(inputs(PeriodicInputs::kHarness, i), row.at("harness").get<std::vector<double>>()) << "i = " << i;
    EXPECT_EQ(inputs(PeriodicInputs::kText, i), row.at("text").get<std::vector<double>>()) << "i = " << i;
  }
}

TEST(PeriodicInputs, FirstValuesAreTheFormulas) {
  // i = 0 (the reset observation): sines 0, cosines at full amplitude.
  EXPECT_EQ(inputs(PeriodicInputs::kHarness, 0), (std::vector<double>{0, 2, 0, 2, 0, 2}));
  EXPECT_EQ(inputs(PeriodicInputs::kText, 0), (std::vector<double>{0, 1, 0, 0.5, 0, 1.0 / 3.0}));
  // Harness periods are 10, 20 and 40 decisions: at i = 10 the fastest pair is back to (0, 2), the
  // slowest is at half a turn.
  const std::vector<double> h10 = inputs(PeriodicInputs::kHarness, 10);
  EXPECT_NEAR(h10[0], 0.0, 1e-14);
  EXPECT_NEAR(h10[1], 2.0, 1e-14);
  EXPECT_NEAR(h10[2], 0.0, 1e-14);
  EXPECT_NEAR(h10[3], -2.0, 1e-14);
  EXPECT_NEAR(h10[4], 2.0, 1e-14);
  EXPECT_NEAR(h10[5], 0.0, 1e-14);
  const std::vector<double> t1 = inputs(PeriodicInputs::kText, 1);
  EXPECT_DOUBLE_EQ(t1[4], std::sin(1.0) / 3.0);
  EXPECT_DOUBLE_EQ(t1[3], std::cos(1.0) / 2.0);
}

TEST(PeriodicInputs, NamesRoundTrip) {
  for (PeriodicInputs p : {PeriodicInputs::kNone, PeriodicInputs::kHarness, PeriodicInputs::kText}) {
    PeriodicInputs q = PeriodicInputs::kNone;
    EXPECT_TRUE(parse_periodic_inputs(to_string(p), q));
    EXPECT_EQ(p, q);
  }
  PeriodicInputs q = PeriodicInputs::kText;
  EXPECT_FALSE(parse_periodic_inputs("Harness", q));
  EXPECT_EQ(q, PeriodicInputs::kText);
}

// The wrapped walker is the walker plus six values: the first 24 observations, rewards and ends are
// the unwrapped env's bit for bit, and the appended values are those of the step index.
TEST(PeriodicInputs, WrapperAppendsTheClockToTheWalker) {
  for (PeriodicInputs form : {PeriodicInputs::kHarness, PeriodicInputs::kText}) {
    WithPeriodicInputs<BipedalWalker> wrapped(form, {});
    BipedalWalker plain;
    const EnvInfo& info = wrapped.info();
    ASSERT_EQ(info.observation.dim, 30u);
    ASSERT_EQ(info.observation.low.size(), 30u);
    ASSERT_EQ(info.observation.high.size(), 30u);
    const double bound = form == PeriodicInputs::kHarness ? 2.0 : 1.0;
    for (std::size_t k = 0; k < 24; ++k) {
      EXPECT_EQ(info.observation.low[k], plain.info().observation.low[k]);
      EXPECT_EQ(info.observation.high[k], plain.info().observation.high[k]);
    }
    for (std::size_t k = 24; k < 30; ++k) {
      EXPECT_EQ(info.observation.low[k], -bound);
      EXPECT_EQ(info.observation.high[k], bound);
    }
    EXPECT_EQ(info.action.dim, 4u);
    EXPECT_EQ(info.max_episode_steps, 1600u);
    EXPECT_EQ(info.id, "BipedalWalker-v3");

    std::vector<double> ow(30), op(24);
    wrapped.reset(7, ow);
    plain.reset(7, op);
    EXPECT_EQ(std::vector<double>(ow.begin(), ow.begin() + 24), op);
    EXPECT_EQ(std::vector<double>(ow.begin() + 24, ow.end()), inputs(form, 0));
    Rng rng = make_stream(1, Purpose::kEnvAction, 0, 0);
    for (std::uint64_t t = 1; t <= 300; ++t) {
      double act[4];
      for (double& v : act) v = rng.uniform(-1.0, 1.0);
      Action a;
      a.continuous = std::span<const double>(act, 4);
      const StepResult rw = wrapped.step(a, ow), rp = plain.step(a, op);
      ASSERT_EQ(std::vector<double>(ow.begin(), ow.begin() + 24), op) << "step " << t;
      ASSERT_EQ(std::vector<double>(ow.begin() + 24, ow.end()), inputs(form, t)) << "step " << t;
      ASSERT_EQ(rw.reward, rp.reward);
      ASSERT_EQ(rw.terminated, rp.terminated);
      ASSERT_EQ(rw.truncated, rp.truncated);
      EXPECT_EQ(wrapped.steps(), t);
      if (rp.terminated) break;
    }
    // A reset restarts the clock.
    wrapped.reset(8, ow);
    EXPECT_EQ(wrapped.steps(), 0u);
    EXPECT_EQ(std::vector<double>(ow.begin() + 24, ow.end()), inputs(form, 0));
  }
}

TEST(PeriodicInputs, RegistryAndRunnerBuildTheWrappedEnvironment) {
  EnvSpec spec{"BipedalWalker-v3", {}};
  EXPECT_EQ(env_info(spec).observation.dim, 24u);
  spec.periodic_inputs = PeriodicInputs::kHarness;
  EXPECT_EQ(env_info(spec).observation.dim, 30u);
  EXPECT_EQ(make_runner(spec)->info().observation.dim, 30u);
  EXPECT_EQ(make_runner(spec)->spec(), spec);
  // Any environment can carry the clock.
  EXPECT_EQ(env_info({"Pendulum-v1", {}, PeriodicInputs::kText}).observation.dim, 9u);
  // The polymorphic adapter is the same environment.
  auto env = make_env(spec);
  WithPeriodicInputs<BipedalWalker> direct(PeriodicInputs::kHarness, {});
  std::vector<double> a(30), b(30);
  env->reset(4, a);
  direct.reset(4, b);
  EXPECT_EQ(a, b);
}

// An agent handed over part-way through an episode sees the clock of the episode's true start: with
// decision-mode registers a decision depends only on the observation, so the continuation after a
// replayed prefix repeats the recorded episode exactly, periodic inputs included. The agents are
// shown to read the clock (changing its form changes their actions), so a restarted clock could not
// pass.
TEST(PeriodicInputs, HandedOverAgentsSeeTheTrueStepIndex) {
  const RunConfig cfg = parse_config(
      "env = \"BipedalWalker-v3\"\nperiodic_inputs = \"harness\"\naction = \"program\"\nregisters = "
      "\"decision\"\nN = 8\nprog_maxInit = 48\nactProg_maxInit = 48\n",
      "t.toml");
  const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
  Graph g;
  initial_population(g, v, 21);
  RunConfig other = cfg;
  other.env.periodic_inputs = PeriodicInputs::kText;
  auto runner = make_runner(cfg.env);
  auto other_runner = make_runner(other.env);
  std::size_t clock_readers = 0;
  for (TeamId r : g.roots()) {
    const Policy p = agent_policy(g, r, cfg);
    EvalJob full;
    full.env = cfg.env;
    full.seed = 31;
    full.max_steps = 200;
    full.record_actions = true;
    const EvalResult whole = runner->run(p, full);
    ASSERT_GE(whole.length, 20u);  // random walkers fall after a few dozen steps
    const std::uint32_t k = whole.length / 2;

    EvalJob handed = full;
    handed.handover_step = k;
    handed.prefix_actions.assign(whole.actions.begin(), whole.actions.begin() + 4 * k);
    const EvalResult rest = runner->run(p, handed);
    EXPECT_EQ(rest.actions, whole.actions);
    EXPECT_EQ(rest.length, whole.length);

    EvalJob full_other = full;
    full_other.env = other.env;
    if (other_runner->run(p, full_other).actions != whole.actions) ++clock_readers;
  }
  EXPECT_GE(clock_readers, 1u) << "no agent reads the periodic inputs; the hand-over check proves nothing";
}

// run_episode's step hook sees the env after reset and after every step, prefix steps included; the
// wrapper's step count is then the index of the observation the agent sees next.
TEST(PeriodicInputs, StepHookSeesEveryStepAndTheClock) {
  const RunConfig cfg =
      parse_config("env = \"BipedalWalker-v3\"\nperiodic_inputs = \"text\"\naction = \"program\"\nN = 4\n", "t.toml");
  const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
  Graph g;
  initial_population(g, v, 3);
  const Policy p = agent_policy(g, g.roots().front(), cfg);
  WithPeriodicInputs<BipedalWalker> env(PeriodicInputs::kText, {});
  ExecutionContext ctx;
  std::vector<double> obs(30);
  EvalJob job;
  job.env = cfg.env;
  job.seed = 2;
  job.max_steps = 60;
  job.handover_step = 10;
  job.prefix_actions.assign(40, 0.25);
  std::vector<std::uint64_t> seen;
  NullTracer t;
  const EvalResult r = run_episode(env, p, ctx, obs, job, t, [&](const auto& e) { seen.push_back(e.steps()); });
  ASSERT_EQ(seen.size(), r.length + 1);
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i);
  NullTracer t2;
  EXPECT_EQ(run_episode(env, p, ctx, obs, job, t2), r);
}

TEST(PeriodicInputs, ChampionFilesRecordAndCheckTheWrapper) {
  const RunConfig cfg =
      parse_config("env = \"Pendulum-v1\"\nperiodic_inputs = \"harness\"\naction = \"program\"\nN = 4\n", "t.toml");
  const EnvInfo info = env_info(cfg.env);
  ASSERT_EQ(info.observation.dim, 9u);
  AgentFile f;
  f.config = cfg;
  initial_population(f.graph, make_variation_context(cfg, info), 5);
  f.root = f.graph.roots().front();
  f.code_version = "test";
  const std::string text = agent_file_json(f, info);
  const json doc = json::parse(text);
  EXPECT_EQ(doc.at("env").at("observation_dim"), 9);
  EXPECT_EQ(doc.at("env").at("observation_wrappers"),
            json::parse(R"([{"name": "periodic_inputs", "form": "harness", "values": 6}])"));

  const fs::path dir = test::empty_dir("periodic_inputs", "champion");
  write_file_atomic(dir / "champion.json", text);
  const AgentFile back = read_agent_file(dir / "champion.json");
  EXPECT_EQ(back.config.env.periodic_inputs, PeriodicInputs::kHarness);
  EXPECT_EQ(back.config, f.config);

  // A file whose wrapper list disagrees with its config is refused, naming the field.
  json bad = doc;
  bad["env"]["observation_wrappers"] = json::array();
  write_file_atomic(dir / "bad.json", bad.dump());
  try {
    read_agent_file(dir / "bad.json");
    ADD_FAILURE() << "accepted a champion whose observation_wrappers disagree with its config";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("observation_wrappers"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
