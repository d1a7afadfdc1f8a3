// Training variants (RunConfig::train_env_params; issue 33, docs/semantics.md "Training variants"):
// training episode slot k plays under [env_params] overlaid by table k mod V, and nothing else does.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "run_checks.hpp"
#include "test_util.hpp"
#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/config.hpp"
#include "tpg/io/files.hpp"
#include "tpg/rng/streams.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

const std::string kWalker = R"(
algorithm = "tpg"
action = "program"
env = "BipedalWalker-v3"
frames = 120
seed = 3
N = 12
G = 3
e = 3
prog_maxInit = 16
actProg_maxInit = 16
checkpoint_every = 2
)";

std::string error_of(const std::string& text) {
  try {
    parse_config(text, "configs/v.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TrainingVariants, ConfigReadsWritesAndChecksThem) {
  const RunConfig c = parse_config(kWalker +
                                       "[env_params]\nphysics = \"2.3\"\n[[train_env_params]]\n"
                                       "[[train_env_params]]\nphysics = \"2.4.1\"\n",
                                   "v.toml");
  ASSERT_EQ(c.train_env_params.size(), 2u);
  EXPECT_TRUE(c.train_env_params[0].empty());
  EXPECT_EQ(c.train_env_params[1].at("physics"), kBipedalPhysics241);
  // Slot k gets table k mod 2 over env_params; env itself is untouched.
  EXPECT_EQ(training_env(c, 0).params.at("physics"), kBipedalPhysics23);
  EXPECT_EQ(training_env(c, 1).params.at("physics"), kBipedalPhysics241);
  EXPECT_EQ(training_env(c, 4).params.at("physics"), kBipedalPhysics23);
  EXPECT_EQ(training_env(c, 5).params.at("physics"), kBipedalPhysics241);
  EXPECT_EQ(c.env.params.at("physics"), kBipedalPhysics23);
  const std::string text = to_toml(c);
  EXPECT_NE(text.find("\n[[train_env_params]]\n[[train_env_params]]\nphysics = \"2.4.1\"\n"), std::string::npos)
      << text;
  EXPECT_EQ(parse_config(text, "r.toml"), c);
  EXPECT_EQ(parse_config(text, "r.toml", ConfigOrigin::kRecorded), c);
  // Without the key nothing is written and every slot plays env.
  const RunConfig plain = parse_config(kWalker, "v.toml");
  EXPECT_EQ(to_toml(plain).find("train_env_params"), std::string::npos);
  EXPECT_EQ(training_env(plain, 1), plain.env);

  auto expect_error = [](const std::string& text, const std::string& part) {
    const std::string msg = error_of(text);
    EXPECT_NE(msg.find(part), std::string::npos) << "missing '" << part << "' in: " << msg;
  };
  expect_error(kWalker + "[[train_env_params]]\nphysics = \"2.4\"\n",
               "configs/v.toml: key 'train_env_params[0].physics' = \"2.4\" is out of range");
  expect_error(kWalker + "[[train_env_params]]\n[[train_env_params]]\nphysics = 1\n",
               "key 'train_env_params[1].physics' = 1 has the wrong type");
  expect_error(kWalker + "train_env_params = []\n", "key 'train_env_params' = [] has the wrong type");
  expect_error(kWalker + "train_env_params = [1]\n",
               "key 'train_env_params[0]' = 1 has the wrong type; expected a table of environment parameters");
  expect_error("train_env_params = [{}]\n[[tasks]]\nenv = \"Pendulum-v1\"\n[[tasks]]\nenv = \"Pendulum-v1\"\n",
               "keys 'train_env_params' and 'tasks' are both set");
  // The environment checks a variant's names as it checks env_params' (when the file is loaded).
  try {
    parse_run_config(kWalker + "[[train_env_params]]\ngravity = 3\n", "configs/v.toml");
    ADD_FAILURE() << "an unknown parameter in a variant was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("configs/v.toml: key 'train_env_params[0]': "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("gravity"), std::string::npos) << e.what();
  }
}

// Each training episode is the episode its slot's variant gives: replayed alone under that
// environment, every root's recorded return and length come out again, and under the other they
// do not all do.
TEST(TrainingVariants, SlotKPlaysVariantKModV) {
  RunConfig cfg = parse_config(kWalker +
                                   "[env_params]\nphysics = \"2.3.10\"\n[[train_env_params]]\n"
                                   "[[train_env_params]]\nphysics = \"2.4.1\"\n",
                               "v.toml");
  cfg.checkpoint_every = 0;
  const fs::path dir = test::fresh_dir("variants", "slots");
  Trainer t(cfg, dir, 2);
  t.run_generation();
  const EnvSpec other_of[2] = {training_env(cfg, 1), training_env(cfg, 0)};
  int differs_under_other = 0, checked = 0;
  for (TeamId r : t.graph().roots()) {
    const auto& eps = t.graph().team(r).episodes;
    if (eps.empty()) continue;  // a child of this generation's refill
    ASSERT_EQ(eps.size(), cfg.evo.e);
    const Policy p = agent_policy(t.graph(), r, cfg);
    for (std::uint32_t k = 0; k < eps.size(); ++k) {
      EvalJob job;
      job.seed = training_episode_seed(cfg.seed, 0, k);
      ASSERT_EQ(eps[k].seed, job.seed);
      job.max_steps = cfg.frames;
      job.env = training_env(cfg, k);
      const EvalResult own = make_runner(job.env)->run(p, job);
      EXPECT_EQ(own.episode_return, eps[k].episode_return) << "root " << r << " slot " << k;
      EXPECT_EQ(own.length, eps[k].length) << "root " << r << " slot " << k;
      job.env = other_of[k % 2];
      differs_under_other += make_runner(job.env)->run(p, job).episode_return != eps[k].episode_return;
      ++checked;
    }
  }
  ASSERT_GE(checked, 3 * 4);  // the survivors of generation 0, e episodes each
  EXPECT_GT(differs_under_other, checked / 2);
  // The agent files record env as configured, not a variant.
  const AgentFile champion = read_agent_file(dir / "champion.json");
  EXPECT_EQ(champion.config.env, cfg.env);
  fs::remove_all(dir);
}

// A single variant that sets the physics trains exactly as env_params with that physics does: the
// same roots, fitness and episodes.
TEST(TrainingVariants, OneVariantTrainsAsItsEnvironment) {
  RunConfig direct = parse_config(kWalker + "[env_params]\nphysics = \"2.4.1\"\n", "v.toml");
  RunConfig variant =
      parse_config(kWalker + "[env_params]\nphysics = \"2.3\"\n[[train_env_params]]\nphysics = \"2.4.1\"\n", "v.toml");
  for (RunConfig* c : {&direct, &variant}) c->checkpoint_every = 0;
  const fs::path a = test::fresh_dir("variants", "direct"), b = test::fresh_dir("variants", "variant");
  Trainer ta(direct, a, 2), tb(variant, b, 2);
  for (std::uint32_t g = 0; g < direct.evo.G; ++g) {
    ta.run_generation();
    tb.run_generation();
  }
  ASSERT_EQ(ta.graph().roots(), tb.graph().roots());
  for (TeamId r : ta.graph().roots()) {
    EXPECT_EQ(ta.graph().team(r).fitness, tb.graph().team(r).fitness) << r;
    EXPECT_EQ(ta.graph().team(r).episodes, tb.graph().team(r).episodes) << r;
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(TrainingVariants, RunsAreThreadIndependentAndResumeByteIdentically) {
  RunConfig cfg = parse_config(kWalker +
                                   "[env_params]\nphysics = \"2.3.10\"\n[[train_env_params]]\n"
                                   "[[train_env_params]]\nphysics = \"2.4.1\"\n",
                               "v.toml");
  cfg.evo.G = 4;
  cfg.saving.share_episodes = true;
  test::expect_thread_and_resume_identical(cfg, "variants", [&](const fs::path& a) {
    EXPECT_EQ(parse_config(read_file(a / "config.toml"), "config.toml"), cfg);
  });
}
