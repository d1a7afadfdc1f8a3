#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/io/config.hpp"

namespace {

using tpg::ConfigError;
using tpg::parse_config;
using tpg::RunConfig;

using Ops = std::vector<std::string>;
const Ops kPytpgOps{"add", "sub", "mul", "div", "neg_if_less", "cos"};
const Ops kThesisOps{"add", "sub", "mul", "div", "neg_if_greater", "cos"};

RunConfig parse(const std::string& text) { return parse_config(text, "configs/x.toml"); }

// The message of the ConfigError that parsing `text` throws, or "" if it does not throw.
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_ERROR(text, ...)                                                                   \
  do {                                                                                            \
    const std::string msg_ = error_of(text);                                                      \
    ASSERT_FALSE(msg_.empty()) << "no error for: " << (text);                                     \
    for (const std::string& part_ : std::vector<std::string>{__VA_ARGS__})                        \
      EXPECT_NE(msg_.find(part_), std::string::npos) << "missing '" << part_ << "' in: " << msg_; \
  } while (0)

TEST(Config, PytpgDefaultsAreTheStructsPlusItsOpSet) {
  const RunConfig c = parse("");
  RunConfig expected;
  expected.ops = kPytpgOps;
  EXPECT_EQ(c, expected);
  EXPECT_EQ(c.profile, tpg::Profile::kPytpg);
  EXPECT_EQ(c.evo.mutation_loop, tpg::MutationLoop::kOnce);
  EXPECT_EQ(c.evo.population, tpg::PopulationMode::kRoots);
  EXPECT_EQ(c.evo.lrnr_add, 0.3);
  EXPECT_EQ(c.evo.prog_maxInit, 128u);
  EXPECT_EQ(c.evo.actProg_maxInit, 128u);
  EXPECT_EQ(c.evo.act_atom, 0.8);
  EXPECT_EQ(c.evo.N, 360u);
  EXPECT_EQ(c.env.id, "CartPole-v1");
}

TEST(Config, ThesisTextDefaults) {
  const RunConfig c = parse("profile = \"thesis-text\"");
  EXPECT_EQ(c.profile, tpg::Profile::kThesisText);
  EXPECT_EQ(c.ops, kThesisOps);
  EXPECT_EQ(c.evo.mutation_loop, tpg::MutationLoop::kUntilChanged);
  EXPECT_EQ(c.evo.population, tpg::PopulationMode::kTeams);
  EXPECT_EQ(c.evo.lrnr_add, 0.2);
  EXPECT_EQ(c.evo.prog_maxInit, 64u);
  EXPECT_EQ(c.evo.actProg_maxInit, 64u);
  // Shared defaults (Table 6.1) are untouched.
  EXPECT_EQ(c.evo.lrnr_del, 0.3);
  EXPECT_EQ(c.evo.team_max, 4u);
}

// Table 6.1: GP's action programs start at up to 512 instructions in both profiles; TPGr's length
// is the profile matter (harness 128, text 64).
TEST(Config, GpActionProgramLengthIs512InBothProfiles) {
  EXPECT_EQ(parse("algorithm = \"gp\"").evo.actProg_maxInit, 512u);
  EXPECT_EQ(parse("algorithm = \"gp\"\nprofile = \"thesis-text\"").evo.actProg_maxInit, 512u);
  EXPECT_EQ(parse("algorithm = \"tpg\"").evo.actProg_maxInit, 128u);
  EXPECT_EQ(parse("algorithm = \"tpg\"\nprofile = \"thesis-text\"").evo.actProg_maxInit, 64u);
}

TEST(Config, ProfileIsReadFirstWhereverItStands) {
  const RunConfig c = parse("N = 10\nprofile = \"thesis-text\"\n");
  EXPECT_EQ(c.evo.N, 10u);
  EXPECT_EQ(c.evo.lrnr_add, 0.2);
}

TEST(Config, ExplicitKeysOverrideProfileDefaults) {
  const RunConfig c = parse(R"(
profile = "thesis-text"
lrnr_add = 0.35
mutation_loop = "once"
population = "roots"
prog_maxInit = 100
ops = ["add", "cos"]
)");
  EXPECT_EQ(c.evo.lrnr_add, 0.35);
  EXPECT_EQ(c.evo.mutation_loop, tpg::MutationLoop::kOnce);
  EXPECT_EQ(c.evo.population, tpg::PopulationMode::kRoots);
  EXPECT_EQ(c.evo.prog_maxInit, 100u);
  EXPECT_EQ(c.ops, (Ops{"add", "cos"}));
  EXPECT_EQ(c.evo.actProg_maxInit, 64u);  // not overridden: still the profile's
}

TEST(Config, EveryKeyIsRead) {
  const RunConfig c = parse(R"(
profile = "pytpg"
algorithm = "tpg"
action = "discrete"
env = "Pendulum-v1"
periodic_inputs = "text"
frames = 1600
seed = 9223372036854775807
checkpoint_every = 0
ops = ["add", "neg", "exp"]
registers = "decision"
prog_maxInit = 10
prog_regs = 64
actProg_maxInit = 11
actProg_regs = 1
prog_max = 20
mutation_loop = "until_changed"
inst_del = 0.1
inst_add = 0.2
inst_swp = 1
inst_mut = 0
N = 2
G = 1
gap = 0.25
e = 3
rampancy = [1, 5, 5]
population = "teams"
reevaluate_survivors = true
g_hh = 100
team_min = 12
team_max = 12
team_maxInit = 12
lrnr_del = 0.7
lrnr_add = 0.7
lrnr_mut = 0.6
prog_mut = 0.4
act_mut = 0.2
act_atom = 0.5
[env_params]
g = 9.81
length = 2
)");
  EXPECT_EQ(c.action, tpg::ActionKind::kDiscrete);
  EXPECT_EQ(c.env.id, "Pendulum-v1");
  EXPECT_EQ(c.env.periodic_inputs, tpg::PeriodicInputs::kText);
  EXPECT_EQ(c.env.params, (std::map<std::string, double>{{"g", 9.81}, {"length", 2.0}}));
  EXPECT_EQ(c.frames, 1600u);
  EXPECT_EQ(c.seed, 9223372036854775807ull);
  EXPECT_EQ(c.checkpoint_every, 0u);
  EXPECT_EQ(c.ops, (Ops{"add", "neg", "exp"}));
  EXPECT_EQ(c.registers, tpg::RegisterMode::kDecision);
  const tpg::EvolutionParams& p = c.evo;
  EXPECT_EQ(p.prog_maxInit, 10u);
  EXPECT_EQ(p.prog_regs, 64u);
  EXPECT_EQ(p.actProg_maxInit, 11u);
  EXPECT_EQ(p.actProg_regs, 1u);
  EXPECT_EQ(p.prog_max, 20u);
  EXPECT_EQ(p.mutation_loop, tpg::MutationLoop::kUntilChanged);
  EXPECT_EQ(p.inst_del, 0.1);
  EXPECT_EQ(p.inst_add, 0.2);
  EXPECT_EQ(p.inst_swp, 1.0);
  EXPECT_EQ(p.inst_mut, 0.0);
  EXPECT_EQ(p.N, 2u);
  EXPECT_EQ(p.G, 1u);
  EXPECT_EQ(p.gap, 0.25);
  EXPECT_EQ(p.e, 3u);
  EXPECT_EQ(p.rampancy, (tpg::Rampancy{1, 5, 5}));
  EXPECT_EQ(p.population, tpg::PopulationMode::kTeams);
  EXPECT_TRUE(p.reevaluate_survivors);
  EXPECT_EQ(p.g_hh, 100u);
  EXPECT_EQ(p.team_min, 12u);
  EXPECT_EQ(p.team_max, 12u);
  EXPECT_EQ(p.team_maxInit, 12u);
  EXPECT_EQ(p.lrnr_del, 0.7);
  EXPECT_EQ(p.lrnr_add, 0.7);
  EXPECT_EQ(p.lrnr_mut, 0.6);
  EXPECT_EQ(p.prog_mut, 0.4);
  EXPECT_EQ(p.act_mut, 0.2);
  EXPECT_EQ(p.act_atom, 0.5);
}

TEST(Config, OpPresets) {
  using tpg::Profile;
  EXPECT_EQ(tpg::op_preset("pytpg", Profile::kThesisText), kPytpgOps);
  EXPECT_EQ(tpg::op_preset("thesis-text", Profile::kPytpg), kThesisOps);
  Ops full = kPytpgOps;
  full.insert(full.end(), {"log", "exp"});
  EXPECT_EQ(tpg::op_preset("full", Profile::kPytpg), full);
  Ops memory = kThesisOps;
  memory.insert(memory.end(), {"read", "write"});
  EXPECT_EQ(tpg::op_preset("memory", Profile::kThesisText), memory);
  try {
    tpg::op_preset("ful", Profile::kPytpg);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean \"full\"?"), std::string::npos) << e.what();
  }
}

TEST(Config, PresetNameInFileFollowsTheProfile) {
  Ops full = kThesisOps;
  full.insert(full.end(), {"log", "exp"});
  EXPECT_EQ(parse("profile = \"thesis-text\"\nops = \"full\"").ops, full);
  EXPECT_EQ(parse("ops = \"thesis-text\"").ops, kThesisOps);
}

TEST(Config, SbbForcesActAtom) {
  EXPECT_EQ(parse("algorithm = \"sbb\"").evo.act_atom, 1.0);
  EXPECT_EQ(parse("algorithm = \"sbb\"\nact_atom = 1").evo.act_atom, 1.0);
  EXPECT_ERROR("algorithm = \"sbb\"\nact_atom = 0.8", "configs/x.toml: key 'act_atom' = 0.8", "sbb",
               "no team pointers");
}

TEST(Config, GpRequiresActionPrograms) {
  EXPECT_EQ(parse("algorithm = \"gp\"").action, tpg::ActionKind::kProgram);
  EXPECT_ERROR("algorithm = \"gp\"\naction = \"discrete\"", "configs/x.toml: key 'action' = \"discrete\"",
               "expected \"program\"");
}

TEST(Config, IntegersAreAcceptedForNumbers) {
  EXPECT_EQ(parse("lrnr_del = 1").evo.lrnr_del, 1.0);
  EXPECT_EQ(parse("[env_params]\ng = 10").env.params.at("g"), 10.0);
}

TEST(Config, RangeErrors) {
  EXPECT_ERROR("gap = 1.5", "configs/x.toml: key 'gap' = 1.5 is out of range; expected a number in (0, 1)");
  EXPECT_ERROR("gap = 0", "key 'gap' = 0 is out of range");
  EXPECT_ERROR("lrnr_del = -0.1", "key 'lrnr_del' = -0.1 is out of range; expected a number in [0, 1]");
  EXPECT_ERROR("inst_mut = nan", "key 'inst_mut' = nan is out of range");
  EXPECT_ERROR("N = 1", "key 'N' = 1 is out of range; expected an integer in [2, 65536]");
  EXPECT_ERROR("G = 0", "key 'G' = 0 is out of range; expected an integer >= 1");
  EXPECT_ERROR("e = 0", "key 'e' = 0 is out of range; expected an integer in [1, 65536]");
  EXPECT_ERROR("team_min = 1", "key 'team_min' = 1 is out of range; expected an integer in [2, 1024]");
  EXPECT_ERROR("team_min = 3",
               "key 'team_maxInit' = 2 (the default) is out of range; expected an integer >= team_min (3)");
  EXPECT_ERROR("team_maxInit = 5", "key 'team_max' = 4 (the default) is out of range",
               "expected 0 (no bound) or an integer >= team_maxInit (5)");
  EXPECT_EQ(parse("team_maxInit = 5\nteam_max = 0").evo.team_max, 0u);
  EXPECT_ERROR("prog_regs = 65", "key 'prog_regs' = 65 is out of range; expected an integer in [1, 64]");
  EXPECT_ERROR("actProg_regs = 0", "key 'actProg_regs' = 0 is out of range; expected an integer in [1, 64]");
  EXPECT_ERROR("prog_maxInit = 0", "key 'prog_maxInit' = 0 is out of range; expected an integer in [1, 65536]");
  EXPECT_ERROR("actProg_maxInit = 0", "key 'actProg_maxInit' = 0 is out of range; expected an integer in [1, 65536]");
  EXPECT_ERROR("prog_max = 100", "key 'prog_max' = 100 is out of range", "prog_maxInit (128)");
  EXPECT_ERROR("G = 4294967296", "key 'G' = 4294967296 is out of range", "at most 4294967295");
  EXPECT_EQ(parse("G = 4294967295").evo.G, 4294967295u);
  EXPECT_ERROR("frames = -1", "key 'frames' = -1 is out of range; expected a non-negative integer");
  EXPECT_ERROR("seed = -1", "key 'seed' = -1 is out of range; expected an integer in [0, 9223372036854775807]");
  EXPECT_ERROR("rampancy = [5, 6, 5]", "key 'rampancy' = [5, 6, 5] is out of range", "1 <= r_min <= r_max");
  EXPECT_ERROR("rampancy = [5, 0, 5]", "key 'rampancy' = [5, 0, 5] is out of range");
  EXPECT_ERROR("rampancy = [-1, 1, 1]", "key 'rampancy' = [-1, 1, 1] is out of range");
  EXPECT_ERROR("[env_params]\ng = inf", "key 'env_params.g' = inf is out of range; expected a finite number");
}

// Sizes that would exhaust memory or time are refused with the documented limits (docs/files.md).
TEST(Config, ResourceLimits) {
  EXPECT_ERROR("N = 4294967295", "key 'N' = 4294967295 is out of range; expected an integer in [2, 65536]");
  EXPECT_ERROR("N = 100000000", "key 'N' = 100000000 is out of range");
  EXPECT_ERROR("N = 1e8", "key 'N' = 100000000.0 has the wrong type");
  EXPECT_ERROR("e = 4294967295", "key 'e' = 4294967295 is out of range; expected an integer in [1, 65536]");
  EXPECT_ERROR("prog_maxInit = 4294967295", "key 'prog_maxInit' = 4294967295 is out of range");
  EXPECT_ERROR("actProg_maxInit = 1000000000", "key 'actProg_maxInit' = 1000000000 is out of range");
  EXPECT_ERROR("team_maxInit = 1000000\nteam_max = 0", "key 'team_maxInit' = 1000000 is out of range");
  EXPECT_ERROR("rampancy = [1, 1, 1001]", "key 'rampancy' = [1, 1, 1001] is out of range", "r_max <= 1000");
  EXPECT_ERROR("N = 65536\ne = 64", "keys 'N' = 65536 and 'e' = 64 ask for 4194304 episodes per generation",
               "N x e <= 1048576");
  EXPECT_ERROR("N = 65536\nteam_maxInit = 1024\nteam_max = 0",
               "keys 'N' = 65536, 'team_maxInit' = 1024, 'prog_maxInit' = 128 (the default) and 'actProg_maxInit' = 128 "
               "(the default) allow an initial population of 17179869184 instructions; expected at most 33554432");
  EXPECT_EQ(parse("N = 65536\ne = 16").evo.N, 65536u);
}

TEST(Config, MemoryCellsAreBounded) {
  // Each key alone is in range, the product is 2^34 cells (128 GiB of doubles): refused, naming all three.
  EXPECT_ERROR("ops = \"memory\"\nmemory_chains = 65536\nmemory_columns = 4096\nprog_regs = 64",
               "configs/x.toml: keys 'memory_chains' = 65536, 'memory_columns' = 4096 and 'prog_regs' = 64 ask for "
               "17179869184 memory cells; expected memory_chains x memory_columns x prog_regs <= 4194304 (2^22");
  EXPECT_ERROR("memory_scope = \"agent\"\nmemory_chains = 65536",
               "keys 'memory_chains' = 65536, 'memory_columns' = 100 (the default) and 'prog_regs' = 8 (the default) "
               "ask for 52428800 memory cells");
  // 2^22 exactly is allowed, one chain more is not.
  EXPECT_EQ(parse("ops = \"memory\"\nmemory_chains = 16\nmemory_columns = 4096\nprog_regs = 64").memory.chains, 16u);
  EXPECT_ERROR("ops = \"memory\"\nmemory_chains = 17\nmemory_columns = 4096\nprog_regs = 64",
               "ask for 4456448 memory cells");
  // Without the memory the keys allocate nothing (and still round-trip, IndexedMemory.ConfigKeysAndRefusals).
  EXPECT_EQ(parse("memory_chains = 65536\nmemory_columns = 4096\nprog_regs = 64").memory.chains, 65536u);
}

TEST(Config, MemoryBetaRefusalStatesItsBound) {
  // The bound is 1e6 (beta must be finite, eq. 5.1); the message used to say "a number >= 0".
  EXPECT_ERROR("memory_beta = 1e6", "key 'memory_beta' = 1000000.0 is out of range; expected a number in [0, 1000000)");
  EXPECT_ERROR("memory_beta = inf", "key 'memory_beta' = inf is out of range; expected a number in [0, 1000000)");
  EXPECT_ERROR("memory_beta = -0.5", "key 'memory_beta' = -0.5 is out of range; expected a number in [0, 1000000)");
  EXPECT_EQ(parse("memory_beta = 999999.5").memory.beta, 999999.5);
}

TEST(Config, TypeErrors) {
  EXPECT_ERROR("N = \"ten\"", "configs/x.toml: key 'N' = \"ten\" has the wrong type; expected an integer in [2, 65536]");
  EXPECT_ERROR("N = 3.5", "key 'N' = 3.5 has the wrong type; expected an integer in [2, 65536]");
  EXPECT_ERROR("N = 3.0", "key 'N' = 3.0 has the wrong type");
  EXPECT_ERROR("gap = \"0.5\"", "key 'gap' = \"0.5\" has the wrong type; expected a number in (0, 1)");
  EXPECT_ERROR("reevaluate_survivors = 1", "key 'reevaluate_survivors' = 1 has the wrong type; expected a boolean");
  EXPECT_ERROR("rampancy = 5", "key 'rampancy' = 5 has the wrong type; expected an array [freq, r_min, r_max]");
  EXPECT_ERROR("rampancy = [5, 5]", "key 'rampancy' = [5, 5] has the wrong type");
  EXPECT_ERROR("rampancy = [5, 5.0, 5]", "key 'rampancy' = [5, 5.0, 5] has the wrong type");
  EXPECT_ERROR("population = 1", "key 'population' = 1 has the wrong type; expected one of \"roots\", \"teams\"");
  EXPECT_ERROR("env = 3", "key 'env' = 3 has the wrong type; expected a Gymnasium id string");
  EXPECT_ERROR("env_params = 3", "key 'env_params' = 3 has the wrong type; expected a table of numbers");
  EXPECT_ERROR("[env_params]\ng = \"x\"", "key 'env_params.g' = \"x\" has the wrong type; expected a finite number");
  EXPECT_ERROR("ops = 3", "key 'ops' = 3 has the wrong type; expected a preset name");
  EXPECT_ERROR("ops = [\"add\", 3]", "key 'ops' = [\"add\", 3] has the wrong type");
  EXPECT_ERROR("seed = 1.0", "key 'seed' = 1.0 has the wrong type");
}

TEST(Config, ChoiceErrors) {
  EXPECT_ERROR("population = \"rootz\"",
               "configs/x.toml: key 'population' = \"rootz\" is not allowed; expected one of \"roots\", \"teams\"; "
               "did you mean \"roots\"?");
  EXPECT_ERROR("mutation_loop = \"until-changed\"", "did you mean \"until_changed\"?");
  EXPECT_ERROR("profile = \"thesis\"", "key 'profile' = \"thesis\" is not allowed",
               "expected one of \"pytpg\", \"thesis-text\"");
  EXPECT_ERROR("algorithm = \"neat\"",
               "key 'algorithm' = \"neat\" is not allowed; expected one of \"gp\", \"sbb\", \"tpg\"");
  EXPECT_ERROR("action = \"continuous\"", "key 'action' = \"continuous\" is not allowed");
  EXPECT_ERROR("registers = \"Episode\"", "did you mean \"episode\"?");
  EXPECT_ERROR("periodic_inputs = \"harnes\"",
               "key 'periodic_inputs' = \"harnes\" is not allowed; expected one of \"none\", \"harness\", \"text\"; "
               "did you mean \"harness\"?");
  EXPECT_ERROR("periodic_inputs = true", "key 'periodic_inputs' = true has the wrong type");
}

TEST(Config, UnknownKeys) {
  EXPECT_ERROR("lrnr_dell = 0.3", "configs/x.toml: unknown key 'lrnr_dell'; did you mean 'lrnr_del'?");
  EXPECT_ERROR("team_maxinit = 3", "unknown key 'team_maxinit'; did you mean 'team_maxInit'?");
  EXPECT_ERROR("n = 3", "unknown key 'n'; did you mean 'N'?");
  EXPECT_ERROR("rampnacy = [1, 1, 1]", "did you mean 'rampancy'?");
  const std::string far = error_of("completely_different = 1");
  EXPECT_NE(far.find("unknown key 'completely_different'; the known keys are profile, algorithm"), std::string::npos)
      << far;
  EXPECT_ERROR("[evo]\nN = 3", "unknown key 'evo'");
  EXPECT_ERROR("[[runs]]\nN = 3", "unknown key 'runs'");
  // The first unknown key in the file, not in toml++'s (alphabetical) order.
  EXPECT_ERROR("zz = 1\naa = 2", "unknown key 'zz'");
}

TEST(Config, OpErrors) {
  EXPECT_ERROR("ops = []", "configs/x.toml: key 'ops' = [] is out of range; expected a preset name");
  EXPECT_ERROR("ops = [\"add\", \"sub\", \"add\"]", "key 'ops' = [\"add\", \"sub\", \"add\"] lists \"add\" twice");
  EXPECT_ERROR("ops = [\"add\", \"neg_if_lss\"]", "has the unknown op \"neg_if_lss\"", "expected op names from \"add\"",
               "did you mean \"neg_if_less\"?");
  EXPECT_ERROR("ops = \"ful\"", "key 'ops' = \"ful\"", "unknown op preset \"ful\"", "did you mean \"full\"?");
  // The memory ops need the indexed memory on (it is, by default, with them: tests/unit/test_memory.cpp).
  EXPECT_ERROR("ops = [\"add\", \"read\"]\nmemory_scope = \"off\"",
               "key 'ops' includes the memory ops read / write, but memory_scope = \"off\"",
               "probabilistic indexed memory");
}

TEST(Config, EnvErrors) {
  EXPECT_ERROR("env = \"CartPol-v1\"", "configs/x.toml: key 'env' = \"CartPol-v1\" is not a known environment",
               "\"CartPole-v1\"", "did you mean \"CartPole-v1\"?");
  EXPECT_EQ(parse("env = \"Pendulum-v1\"").env.id, "Pendulum-v1");
}

TEST(Config, MutationLoopsThatCouldNeverEnd) {
  EXPECT_ERROR("prog_mut = 0\nact_mut = 0", "keys 'prog_mut' = 0 and 'act_mut' = 0 are both zero");
  EXPECT_ERROR("profile = \"thesis-text\"\ninst_add = 0\ninst_mut = 0", "keys 'inst_add' = 0 and 'inst_mut' = 0");
  EXPECT_NO_THROW(parse("inst_add = 0\ninst_mut = 0"));  // mutation_loop = "once" ends anyway
}

TEST(Config, SyntaxErrorsGiveLineAndColumn) {
  const std::string msg = error_of("N = 10\nG = \n");
  EXPECT_NE(msg.find("configs/x.toml: TOML syntax error at line 2, column"), std::string::npos) << msg;
  EXPECT_NE(error_of("N = 1\nN = 2").find("TOML syntax error at line 2"), std::string::npos);
}

TEST(Config, LoadConfigNamesThePath) {
  try {
    tpg::load_config("/nonexistent/run.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/run.toml: cannot open"), std::string::npos) << e.what();
  }
}

TEST(Config, ToTomlWritesEveryKeyOnce) {
  // Discrete actions and the memory on: the keys written only for TPGd runs and memory runs appear too.
  RunConfig c = parse("action = \"discrete\"\nops = \"memory\"\ntop_k = 20");
  c.env.params["g"] = 10.0;
  const std::string text = tpg::to_toml(c);
  // The curriculum's keys replace env and env_params (a curriculum config is checked below).
  const std::vector<std::string> curriculum_keys{"tau", "R", "curriculum_missing", "curriculum_norm", "tasks"};
  // Training variants are written only when set (TrainingVariants.ConfigReadsWritesAndChecksThem).
  EXPECT_EQ(text.find("train_env_params"), std::string::npos) << text;
  // The step-saving keys need an environment with progress and no memory: checked below.
  // So do the progress elites.
  const std::vector<std::string> saving_keys{"no_progress_steps", "no_progress_distance", "no_progress_reward",
                                             "racing_episodes", "progress_elites", "progress_elites_no_falls",
                                             "max_env_steps", "snapshot_env_steps", "share_episodes",
                                             "restart_steps", "restart_below", "survivor_episodes",
                                             "survivor_episodes_max", "survivor_episodes_from_steps"};
  const std::string saving = tpg::to_toml(
      parse("env = \"BipedalWalker-v3\"\ne = 3\nno_progress_steps = 50\nno_progress_distance = 0.25\n"
            "no_progress_reward = -100\nracing_episodes = 1\nprogress_elites = 2\nprogress_elites_no_falls = true\n"
            "max_env_steps = 1000\nsnapshot_env_steps = [100]\nshare_episodes = true\nrestart_steps = 500\n"
            "restart_below = 50\nsurvivor_episodes = 1\nsurvivor_episodes_max = 20\nsurvivor_episodes_from_steps = 400"));
  for (const std::string& key : saving_keys) {
    const std::string pattern = "\n" + key + " = ";
    const auto first = saving.find(pattern);
    EXPECT_NE(first, std::string::npos) << key << " missing in:\n" << saving;
    EXPECT_EQ(saving.find(pattern, first + 1), std::string::npos) << key << " written twice";
    EXPECT_EQ(text.find(pattern), std::string::npos) << key << " written though off";
  }
  const std::string curriculum = tpg::to_toml(
      parse("curriculum_norm = \"minmax\"\n[[tasks]]\nenv = \"Pendulum-v1\"\n[[tasks]]\nenv = \"Pendulum-v1\"\n"
            "env_params = { g = 3.0 }\n"));  // curriculum_norm is written when not "ratio"
  for (const std::string& key : curriculum_keys) {
    const std::string pattern = key == "tasks" ? "\n[[tasks]]\n" : "\n" + key + " = ";
    EXPECT_NE(curriculum.find(pattern), std::string::npos) << key << " missing in:\n" << curriculum;
    EXPECT_EQ(text.find(pattern), std::string::npos) << key << " outside a curriculum";
  }
  // No top-level env or [env_params]: each task has its own.
  EXPECT_EQ(curriculum.substr(0, curriculum.find("[[tasks]]")).find("\nenv = "), std::string::npos) << curriculum;
  EXPECT_EQ(curriculum.find("\n[env_params]\n"), std::string::npos) << curriculum;
  EXPECT_NE(curriculum.find("\n[[tasks]]\nenv = \"Pendulum-v1\"\n[tasks.env_params]\ng = 3.0\n"), std::string::npos);
  for (const std::string& key : tpg::config_keys()) {
    if (std::find(curriculum_keys.begin(), curriculum_keys.end(), key) != curriculum_keys.end()) continue;
    if (std::find(saving_keys.begin(), saving_keys.end(), key) != saving_keys.end()) continue;
    if (key == "train_env_params") continue;
    const std::string pattern = key == "env_params" ? "\n[env_params]\n" : "\n" + key + " = ";
    const auto first = text.find(pattern);
    ASSERT_NE(first, std::string::npos) << key << " missing in:\n" << text;
    EXPECT_EQ(text.find(pattern, first + 1), std::string::npos) << key << " written twice";
  }
  EXPECT_NE(text.find("\nops = [\"add\", \"sub\", \"mul\", \"div\", \"neg_if_less\", \"cos\", \"read\", \"write\"]\n"),
            std::string::npos);
  EXPECT_NE(text.find("\nrampancy = [0, 1, 1]\n"), std::string::npos);
  EXPECT_NE(text.find("\ngap = 0.5\n"), std::string::npos);
  EXPECT_NE(text.find("\n[env_params]\ng = 10.0\n"), std::string::npos);
}

TEST(Config, RoundTrip) {
  std::vector<RunConfig> configs;
  configs.push_back(parse(""));
  configs.push_back(parse("profile = \"thesis-text\"\nalgorithm = \"sbb\""));
  configs.push_back(parse("algorithm = \"gp\"\nops = \"full\"\nregisters = \"decision\"\nseed = 9223372036854775807"));
  RunConfig odd = parse(R"(
profile = "thesis-text"
action = "discrete"
env = "MountainCarContinuous-v0"
periodic_inputs = "harness"
ops = ["cos", "neg"]
gap = 0.1
lrnr_del = 0.30000000000000004
inst_swp = 1e-300
act_atom = 0.123456789012345678
rampancy = [4294967295, 1, 1000]
team_max = 0
prog_max = 4294967295
reevaluate_survivors = true
)");
  odd.env.params = {{"g", 9.80665}, {"tiny", 5e-324},       {"big", 1.7976931348623157e308},
                    {"neg", -0.0},  {"odd key", 1.0 / 3.0}, {"x.y", 1e16}};
  configs.push_back(odd);
  configs.push_back(parse("env = \"BipedalWalker-v3\"\nno_progress_steps = 1\nno_progress_distance = 1e-300"));
  configs.push_back(parse("env = \"CartPole-v1\"\ne = 2\nracing_episodes = 1"));
  configs.push_back(parse("env = \"BipedalWalkerHardcore-v3\"\nno_progress_steps = 7\nracing_episodes = 4"));
  configs.push_back(parse("env = \"BipedalWalker-v3\"\nno_progress_steps = 9\nno_progress_reward = -0.1"));
  configs.push_back(parse("env = \"BipedalWalker-v3\"\nN = 10\nprogress_elites = 5"));
  configs.push_back(parse("env = \"BipedalWalkerHardcore-v3\"\nN = 10\nprogress_elites = 1\nprogress_elites_no_falls = true"));
  configs.push_back(parse("max_env_steps = 1000000000000000"));
  configs.push_back(parse("share_episodes = true"));
  configs.push_back(parse("restart_steps = 5000000\nrestart_below = 50.25"));
  configs.push_back(parse("restart_steps = 1\nrestart_below = -1e9\nmax_env_steps = 7"));
  configs.push_back(parse("env = \"CartPole-v1\"\ne = 2\nracing_episodes = 1\nshare_episodes = true"));
  configs.push_back(parse("e = 3\nsurvivor_episodes = 3\nsurvivor_episodes_max = 65536\nracing_episodes = 2"));
  configs.push_back(parse("e = 3\nsurvivor_episodes = 1\nsurvivor_episodes_max = 20\nmax_env_steps = 900\n"
                          "survivor_episodes_from_steps = 899"));
  for (const RunConfig& c : configs) {
    const std::string text = tpg::to_toml(c);
    EXPECT_EQ(parse_config(text, "round-trip.toml"), c) << text;
    EXPECT_EQ(tpg::to_toml(parse_config(text, "round-trip.toml")), text);
  }
}

TEST(Config, ShippedConfigsParse) {
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(TPG_CONFIGS_DIR)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".toml") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    RunConfig c;
    EXPECT_NO_THROW(c = tpg::load_config(entry.path()));
    EXPECT_EQ(parse_config(tpg::to_toml(c), entry.path().string()), c);
  }
  EXPECT_GE(count, 3u);
}

TEST(Config, ShippedStartingPoints) {
  const std::filesystem::path dir = TPG_CONFIGS_DIR;
  const RunConfig cartpole = tpg::load_config(dir / "cartpole_tpgd.toml");
  EXPECT_EQ(cartpole.env.id, "CartPole-v1");
  EXPECT_EQ(cartpole.action, tpg::ActionKind::kDiscrete);
  EXPECT_EQ(tpg::load_config(dir / "mountaincar_tpgr.toml").env.id, "MountainCarContinuous-v0");
  const RunConfig pendulum = tpg::load_config(dir / "pendulum_tpgr.toml");
  EXPECT_EQ(pendulum.env.id, "Pendulum-v1");
  EXPECT_EQ(pendulum.action, tpg::ActionKind::kProgram);
}

}  // namespace

// The BipedalWalker study's configs carry Table 6.1 and the profile differences of tpg-semantics.md
// section 9; the quick variants keep the operators and rates and only scale N, G, e and the phase keys.
TEST(Config, StudyConfigsFollowTable61) {
  const std::filesystem::path dir = std::filesystem::path(TPG_CONFIGS_DIR) / "bipedal";
  for (const char* kind : {"gp", "sbbr", "tpgr", "tpgr-sbbr"})
    for (const char* variant : {"pytpg", "thesis-text", "quick"}) {
      const std::filesystem::path path = dir / (std::string(kind) + "_" + variant + ".toml");
      SCOPED_TRACE(path.string());
      const RunConfig c = tpg::load_config(path);
      const bool quick = std::string(variant) == "quick";
      const bool text = std::string(variant) == "thesis-text";
      const std::string k = kind;
      const tpg::EvolutionParams& p = c.evo;
      EXPECT_EQ(c.env.id, "BipedalWalker-v3");
      EXPECT_EQ(c.frames, 1600u);
      EXPECT_EQ(c.action, tpg::ActionKind::kProgram);
      EXPECT_EQ(c.profile, text ? tpg::Profile::kThesisText : tpg::Profile::kPytpg);
      EXPECT_EQ(c.env.periodic_inputs, text ? tpg::PeriodicInputs::kText : tpg::PeriodicInputs::kHarness);
      EXPECT_EQ(c.algorithm, k == "gp"     ? tpg::Algorithm::kGp
                             : k == "sbbr" ? tpg::Algorithm::kSbb
                                           : tpg::Algorithm::kTpg);
      EXPECT_EQ(p.N, quick ? 60u : 360u);
      EXPECT_EQ(p.G, quick ? 100u : 10000u);
      EXPECT_EQ(p.e, quick ? 3u : 5u);
      EXPECT_EQ(p.gap, 0.5);
      EXPECT_EQ(p.rampancy, (tpg::Rampancy{5, 5, 5}));
      EXPECT_EQ(p.actProg_regs, 8u);
      for (double v : {p.inst_del, p.inst_add, p.inst_swp, p.inst_mut}) EXPECT_EQ(v, 0.5);
      if (k == "gp") {
        EXPECT_EQ(p.actProg_maxInit, 512u);
      } else {
        EXPECT_EQ(p.team_min, 2u);
        EXPECT_EQ(p.team_max, 4u);
        EXPECT_EQ(p.team_maxInit, 2u);
        EXPECT_EQ(p.lrnr_del, 0.3);
        EXPECT_EQ(p.lrnr_add, text ? 0.2 : 0.3);
        EXPECT_EQ(p.lrnr_mut, 0.7);
        EXPECT_EQ(p.prog_mut, 0.5);
        EXPECT_EQ(p.act_mut, 0.7);
        EXPECT_EQ(p.act_atom, k == "sbbr" ? 1.0 : 0.8);
        EXPECT_EQ(p.prog_maxInit, text ? 64u : 128u);
        EXPECT_EQ(p.actProg_maxInit, text ? 64u : 128u);
        EXPECT_EQ(p.prog_regs, 8u);
      }
      if (k == "tpgr-sbbr") {
        EXPECT_EQ(p.G_sbb, quick ? 15u : 500u);
        EXPECT_EQ(p.g_fail, quick ? 10u : 100u);
        EXPECT_EQ(p.g_hh, quick ? 10u : 100u);
        EXPECT_EQ(p.n_sbb, quick ? 10u : 20u);
      } else {
        EXPECT_EQ(p.G_sbb, 0u);
        EXPECT_EQ(p.g_hh, 0u);
      }
    }
}

// The ViZDoom study's configs carry Table 5.1 (TPGd and TPGr columns), PyTPG's lrnr_mut / prog_mut
// where the table prints "?", the five tasks with every environment choice written out, the shared
// memory and top_k 20 (issue 15).
TEST(Config, VizdoomStudyConfigsFollowTable51) {
  const std::filesystem::path dir = std::filesystem::path(TPG_CONFIGS_DIR) / "vizdoom";
  for (const char* kind : {"tpgd", "tpgr"}) {
    const std::filesystem::path path = dir / (std::string(kind) + "_thesis.toml");
    SCOPED_TRACE(path.string());
    const RunConfig c = tpg::load_config(path);
    const bool tpgr = std::string(kind) == "tpgr";
    const tpg::EvolutionParams& p = c.evo;
    EXPECT_EQ(c.action, tpgr ? tpg::ActionKind::kProgram : tpg::ActionKind::kDiscrete);
    EXPECT_EQ(p.N, 120u);
    EXPECT_EQ(p.G, 9000u);
    EXPECT_EQ(p.gap, 0.5);
    EXPECT_EQ(p.e, 5u);
    EXPECT_EQ(p.rampancy, (tpg::Rampancy{1, 5, 5}));
    EXPECT_EQ(p.team_min, 12u);
    EXPECT_EQ(p.team_max, 12u);
    EXPECT_EQ(p.team_maxInit, 12u);
    EXPECT_EQ(p.lrnr_del, 0.7);
    EXPECT_EQ(p.lrnr_add, 0.7);
    EXPECT_EQ(p.lrnr_mut, 0.3);
    EXPECT_EQ(p.prog_mut, 0.66);
    EXPECT_EQ(p.act_mut, 0.2);
    EXPECT_EQ(p.act_atom, 0.5);
    EXPECT_EQ(p.prog_maxInit, 128u);
    EXPECT_EQ(p.prog_regs, 8u);
    if (tpgr) {
      EXPECT_EQ(p.actProg_maxInit, 128u);
      EXPECT_EQ(p.actProg_regs, 7u);
    }
    EXPECT_EQ(p.inst_del, 0.5);
    EXPECT_EQ(p.inst_add, 0.5);
    EXPECT_EQ(p.inst_swp, 1.0);
    EXPECT_EQ(p.inst_mut, 1.0);
    EXPECT_EQ(c.curriculum.tau, 5u);
    EXPECT_EQ(c.curriculum.R, 3u);
    EXPECT_EQ(c.top_k, 20u);
    EXPECT_EQ(c.memory.scope, tpg::MemoryScope::kPopulation);
    const std::vector<std::pair<std::string, double>> tasks{{"VizdoomBasic-v0", 300},
                                                            {"VizdoomDefendCenter-v0", 2100},
                                                            {"VizdoomDefendLine-v0", 2100},
                                                            {"VizdoomHealthGathering-v0", 2100},
                                                            {"VizdoomTakeCover-v0", 2100}};
    ASSERT_EQ(c.curriculum.tasks.size(), tasks.size());
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const tpg::EnvSpec& t = c.curriculum.tasks[i];
      EXPECT_EQ(t.id, tasks[i].first);
      EXPECT_EQ(t.params.at("frame_skip"), 4.0);
      EXPECT_EQ(t.params.at("width"), 160.0);
      EXPECT_EQ(t.params.at("timeout"), tasks[i].second);
    }
  }
}

// The quick protocol (issue 15): the thesis configs with N 40, G 100, e 3 and nothing else changed;
// every task drawn at least 4 times (G / tau windows, T per cycle). The memory ablation's arms are the
// quick TPGr config with only the memory changed.
// The fixed protocol's quick configs (issue 35): Table 5.1's configs as they are (TPGd over every
// combination of buttons, the default simulator) at the quick scale, with eq. 4.2 named: "minmax" in
// <kind>_fair_quick.toml, "ratio" (the thesis text) in <kind>_fair_ratio_quick.toml.
TEST(Config, VizdoomFairQuickConfigsAreTable51AtTheQuickScale) {
  const std::filesystem::path dir = std::filesystem::path(TPG_CONFIGS_DIR) / "vizdoom";
  for (const char* kind : {"tpgd", "tpgr"})
    for (const auto& [file, norm] : {std::pair{"_fair_quick.toml", tpg::CurriculumNorm::kMinMax},
                                     std::pair{"_fair_ratio_quick.toml", tpg::CurriculumNorm::kRatio}}) {
      SCOPED_TRACE(std::string(kind) + file);
      RunConfig thesis = tpg::load_config(dir / (std::string(kind) + "_thesis.toml"));
      const RunConfig quick = tpg::load_config(dir / (std::string(kind) + file));
      EXPECT_EQ(quick.evo.N, 40u);
      EXPECT_EQ(quick.evo.G, 100u);
      EXPECT_EQ(quick.evo.e, 3u);
      EXPECT_EQ(quick.curriculum.norm, norm);
      thesis.evo.N = quick.evo.N;
      thesis.evo.G = quick.evo.G;
      thesis.evo.e = quick.evo.e;
      thesis.curriculum.norm = norm;
      EXPECT_EQ(tpg::to_toml(thesis), tpg::to_toml(quick));
    }
}

TEST(Config, VizdoomQuickConfigsDifferFromTable51OnlyInScale) {
  const std::filesystem::path dir = std::filesystem::path(TPG_CONFIGS_DIR) / "vizdoom";
  for (const char* kind : {"tpgd", "tpgr"}) {
    SCOPED_TRACE(kind);
    RunConfig thesis = tpg::load_config(dir / (std::string(kind) + "_thesis.toml"));
    const RunConfig quick = tpg::load_config(dir / (std::string(kind) + "_quick.toml"));
    EXPECT_EQ(quick.evo.N, 40u);
    EXPECT_EQ(quick.evo.G, 100u);
    EXPECT_EQ(quick.evo.e, 3u);
    const std::size_t windows = quick.evo.G / quick.curriculum.tau;
    EXPECT_GE(windows / quick.curriculum.tasks.size(), 4u);
    EXPECT_EQ(windows % quick.curriculum.tasks.size(), 0u);  // whole cycles: every task equally often
    thesis.evo.N = quick.evo.N;
    thesis.evo.G = quick.evo.G;
    thesis.evo.e = quick.evo.e;
    // The thesis-scale configs take eq. 4.2 as min-max (measured, issue 35); the committed quick runs
    // used the ratio, the thesis text.
    EXPECT_EQ(thesis.curriculum.norm, tpg::CurriculumNorm::kMinMax);
    EXPECT_EQ(quick.curriculum.norm, tpg::CurriculumNorm::kRatio);
    thesis.curriculum.norm = quick.curriculum.norm;
    // The quick configs also pin sim = "1", the simulator their committed runs were made under
    // (docs/vizdoom.md, "Versions"); the thesis-scale ones take the default.
    ASSERT_EQ(thesis.curriculum.tasks.size(), quick.curriculum.tasks.size());
    // The thesis-scale TPGd config also has TPGd act over every combination of buttons
    // (atomic_actions = "combinations", issue 35); the quick config keeps its committed runs' "buttons".
    for (std::size_t i = 0; i < quick.curriculum.tasks.size(); ++i) {
      EXPECT_EQ(quick.curriculum.tasks[i].params.at("sim"), 1.0);
      thesis.curriculum.tasks[i].params["sim"] = 1.0;
      EXPECT_EQ(quick.curriculum.tasks[i].params.count("atomic_actions"), 0u);
      EXPECT_EQ(thesis.curriculum.tasks[i].params.count("atomic_actions"), std::string(kind) == "tpgd" ? 1u : 0u);
      thesis.curriculum.tasks[i].params.erase("atomic_actions");
    }
    thesis.env = thesis.curriculum.tasks.front();
    EXPECT_EQ(tpg::to_toml(thesis), tpg::to_toml(quick));
  }
  const RunConfig quick = tpg::load_config(dir / "tpgr_quick.toml");
  RunConfig off = tpg::load_config(dir / "tpgr_quick_memory_off.toml");
  RunConfig episode = tpg::load_config(dir / "tpgr_quick_memory_episode.toml");
  EXPECT_EQ(off.memory.scope, tpg::MemoryScope::kOff);
  EXPECT_EQ(std::count(off.ops.begin(), off.ops.end(), "read"), 0);
  EXPECT_EQ(std::count(off.ops.begin(), off.ops.end(), "write"), 0);
  EXPECT_EQ(episode.memory.scope, tpg::MemoryScope::kEpisode);
  episode.memory.scope = quick.memory.scope;
  EXPECT_EQ(tpg::to_toml(episode), tpg::to_toml(quick));
  off.memory = quick.memory;
  off.ops = quick.ops;
  EXPECT_EQ(tpg::to_toml(off), tpg::to_toml(quick));
}

// BipedalWalker's `physics` takes a name: a user's config without it gets "2.3.10" (written out, so
// champion files record it); a config recorded in a file written before the key existed gets
// "2.4.1"; the value round-trips as a string.
TEST(Config, BipedalPhysicsIsANamedEnvParameter) {
  const std::string walker = "env = \"BipedalWalker-v3\"\n";
  EXPECT_EQ(parse(walker).env.params.at("physics"), tpg::kBipedalPhysics2310);
  EXPECT_NE(tpg::to_toml(parse(walker)).find("physics = \"2.3.10\""), std::string::npos);
  EXPECT_EQ(parse(walker + "[env_params]\nphysics = \"2.3\"\n").env.params.at("physics"), tpg::kBipedalPhysics23);
  EXPECT_EQ(parse_config(walker, "f.json (config_toml)", tpg::ConfigOrigin::kRecorded).env.params.at("physics"),
            tpg::kBipedalPhysics241);
  const RunConfig c = parse(walker + "[env_params]\nphysics = \"2.4.1\"\n");
  EXPECT_EQ(c.env.params.at("physics"), tpg::kBipedalPhysics241);
  const std::string text = tpg::to_toml(c);
  EXPECT_NE(text.find("physics = \"2.4.1\""), std::string::npos) << text;
  EXPECT_EQ(parse(text), c);
  EXPECT_EQ(parse_config(text, "r", tpg::ConfigOrigin::kRecorded), c);
  EXPECT_TRUE(parse("env = \"CartPole-v1\"\n").env.params.empty());
  EXPECT_ERROR(walker + "[env_params]\nphysics = \"2.4\"\n", "key 'env_params.physics'", "\"2.3\", \"2.4.1\"");
  EXPECT_ERROR(walker + "[env_params]\nphysics = 2.3\n", "key 'env_params.physics' = 2.3 has the wrong type");
}

TEST(Config, ProgressElites) {
  const RunConfig c = parse("env = \"BipedalWalker-v3\"\nN = 360\ngap = 0.5\nprogress_elites = 90");
  EXPECT_EQ(c.niche.progress_elites, 90u);
  EXPECT_TRUE(c.niche.on());
  EXPECT_NE(tpg::to_toml(c).find("\nprogress_elites = 90\n"), std::string::npos);
  // Off: no key in the resolved file, so other runs keep their config.toml.
  EXPECT_FALSE(parse("").niche.on());
  EXPECT_EQ(tpg::to_toml(parse("env = \"BipedalWalker-v3\"")).find("progress_elites"), std::string::npos);
  // At most the roots a truncation keeps: N - floor(N gap) = 7 - 3 = 4 here.
  EXPECT_EQ(parse("env = \"BipedalWalker-v3\"\nN = 7\ngap = 0.5\nprogress_elites = 4").niche.progress_elites, 4u);
  EXPECT_ERROR("env = \"BipedalWalker-v3\"\nN = 7\ngap = 0.5\nprogress_elites = 5", "configs/x.toml",
               "'progress_elites'", "(= 4: the roots that survive");
  EXPECT_ERROR("env = \"CartPole-v1\"\nprogress_elites = 3", "'progress_elites' = 3", "\"CartPole-v1\" does not",
               "BipedalWalker-v3");
  EXPECT_ERROR("env = \"BipedalWalker-v3\"\nprogress_elites = -1", "'progress_elites'", "0 (off)");
  // no_falls: written only when true; needs the elites, and an environment that says what a fall is.
  EXPECT_FALSE(c.niche.progress_elites_no_falls);
  EXPECT_EQ(tpg::to_toml(c).find("progress_elites_no_falls"), std::string::npos);
  const RunConfig nf = parse("env = \"BipedalWalker-v3\"\nprogress_elites = 3\nprogress_elites_no_falls = true");
  EXPECT_TRUE(nf.niche.progress_elites_no_falls);
  EXPECT_NE(tpg::to_toml(nf).find("\nprogress_elites_no_falls = true\n"), std::string::npos);
  EXPECT_EQ(parse(tpg::to_toml(nf)), nf);
  EXPECT_FALSE(parse("env = \"BipedalWalker-v3\"\nprogress_elites = 3\nprogress_elites_no_falls = false")
                   .niche.progress_elites_no_falls);
  EXPECT_ERROR("env = \"BipedalWalker-v3\"\nprogress_elites_no_falls = true", "'progress_elites_no_falls'",
               "needs progress_elites >= 1");
  EXPECT_ERROR("env = \"BipedalWalker-v3\"\nprogress_elites = 3\nprogress_elites_no_falls = 1",
               "'progress_elites_no_falls'", "a boolean");
}

TEST(Config, StepSavingOptions) {
  const RunConfig c = parse("env = \"BipedalWalker-v3\"\ne = 4\nno_progress_steps = 80\nno_progress_distance = 0.5\nracing_episodes = 2");
  EXPECT_EQ(c.saving.no_progress_steps, 80u);
  EXPECT_EQ(c.saving.no_progress_distance, 0.5);
  EXPECT_EQ(c.saving.racing_episodes, 2u);
  EXPECT_EQ(c.saving.no_progress_reward, 0.0);
  // The reward is written only when set, so no-progress runs without it keep their config.toml.
  EXPECT_EQ(tpg::to_toml(c).find("no_progress_reward"), std::string::npos);
  EXPECT_EQ(parse("env = \"BipedalWalker-v3\"\nno_progress_steps = 8\nno_progress_reward = -100").saving.no_progress_reward,
            -100.0);
  EXPECT_TRUE(c.saving.on());
  EXPECT_FALSE(parse("").saving.on());
  // Off: no key in the resolved file, so runs without the options keep their config.toml.
  EXPECT_EQ(tpg::to_toml(parse("")).find("no_progress"), std::string::npos);
  EXPECT_EQ(tpg::to_toml(parse("")).find("racing"), std::string::npos);
  EXPECT_ERROR("env = \"CartPole-v1\"\nno_progress_steps = 10", "configs/x.toml", "'no_progress_steps' = 10",
               "\"CartPole-v1\" does not", "BipedalWalker-v3");
  EXPECT_ERROR("env = \"BipedalWalker-v3\"\nno_progress_distance = 1.0", "'no_progress_distance'", "no_progress_steps is 0");
  EXPECT_ERROR("env = \"BipedalWalker-v3\"\nno_progress_steps = 10\nno_progress_distance = -1", "'no_progress_distance'",
               "a finite number >= 0");
  EXPECT_ERROR("env = \"BipedalWalker-v3\"\nno_progress_steps = -1", "'no_progress_steps'", "0 (off)");
  EXPECT_ERROR("env = \"BipedalWalker-v3\"\nno_progress_reward = -100", "'no_progress_reward'", "no_progress_steps is 0");
  EXPECT_ERROR("env = \"BipedalWalker-v3\"\nno_progress_steps = 10\nno_progress_reward = -1e7", "'no_progress_reward'",
               "[-1e6, 1e6]");
  EXPECT_ERROR("env = \"BipedalWalker-v3\"\nno_progress_steps = 10\nno_progress_reward = nan", "'no_progress_reward'",
               "a finite number");
  EXPECT_EQ(parse("max_env_steps = 16000000").saving.max_env_steps, 16'000'000u);
  EXPECT_TRUE(parse("max_env_steps = 5").saving.on());  // its runs log env_steps
  EXPECT_EQ(tpg::to_toml(parse("")).find("max_env_steps"), std::string::npos);
  EXPECT_ERROR("max_env_steps = -1", "configs/x.toml", "'max_env_steps'", "[1, 1e15]");
  EXPECT_ERROR("max_env_steps = 1000000000000001", "'max_env_steps'", "[1, 1e15]");
  EXPECT_ERROR("max_env_steps = 1.5", "'max_env_steps'", "wrong type");
  EXPECT_ERROR("e = 3\nracing_episodes = 3", "'racing_episodes'", "[1, e - 1] (e = 3)");
  EXPECT_ERROR("e = 1\nracing_episodes = 1", "'racing_episodes'", "(e = 1)");
  EXPECT_ERROR("e = 3\nracing_episodes = 1\nops = \"memory\"", "'racing_episodes' = 1", "indexed memory");
  EXPECT_ERROR("e = 3\nracing_episodes = 1\nreevaluate_survivors = true", "'racing_episodes' = 1",
               "reevaluate_survivors");
  EXPECT_ERROR("e = 3\nracing_episodes = 1\n[[tasks]]\nenv = \"Pendulum-v1\"\n[[tasks]]\nenv = \"Pendulum-v1\"\n",
               "'racing_episodes' = 1", "curriculum");
  EXPECT_ERROR("no_progress_steps = 5\n[[tasks]]\nenv = \"BipedalWalker-v3\"\n[[tasks]]\nenv = \"Pendulum-v1\"\n",
               "'no_progress_steps' = 5", "\"Pendulum-v1\" does not");
  EXPECT_ERROR("share_episodes = true\nops = \"memory\"", "'share_episodes' = true", "indexed memory");
  EXPECT_ERROR("share_episodes = 1", "'share_episodes'", "wrong type");
  EXPECT_ERROR("restart_steps = 100", "'restart_steps' = 100", "needs restart_below");
  EXPECT_ERROR("restart_below = 5", "'restart_below' is set but restart_steps is 0");
  EXPECT_ERROR("restart_steps = -3\nrestart_below = 5", "'restart_steps'", "[1, 1e15]");
  EXPECT_ERROR("restart_steps = 10\nrestart_below = \"x\"", "'restart_below'", "wrong type");
  EXPECT_ERROR("restart_steps = 10\nrestart_below = 1e10", "'restart_below'", "[-1e9, 1e9]");
  EXPECT_ERROR("restart_steps = 10\nrestart_below = 5\nG_sbb = 3", "'restart_steps' = 10", "SBBr phases");
  EXPECT_ERROR("restart_steps = 10\nrestart_below = 5\nops = \"memory\"", "'restart_steps' = 10", "indexed memory");
  EXPECT_ERROR("restart_steps = 10\nrestart_below = 5\n[[tasks]]\nenv = \"Pendulum-v1\"\n[[tasks]]\nenv = \"Pendulum-v1\"\n",
               "'restart_steps' = 10", "curriculum");
  // Survivor episodes: both keys or neither, s in [1, e], a record longer than e, and not with the
  // mechanisms that replay or order episodes otherwise.
  EXPECT_ERROR("e = 3\nsurvivor_episodes = 1", "'survivor_episodes' = 1", "needs survivor_episodes_max", "e = 3");
  EXPECT_ERROR("survivor_episodes_max = 9", "'survivor_episodes_max' is set but survivor_episodes is 0");
  EXPECT_ERROR("e = 3\nsurvivor_episodes = 4\nsurvivor_episodes_max = 9", "'survivor_episodes'", "[1, e] (e = 3)");
  EXPECT_ERROR("e = 3\nsurvivor_episodes = 1\nsurvivor_episodes_max = 3", "'survivor_episodes_max'",
               "[e + 1, 65536] (e = 3");
  EXPECT_ERROR("e = 3\nsurvivor_episodes = 1\nsurvivor_episodes_max = 70000", "'survivor_episodes_max'");
  EXPECT_ERROR("e = 3\nsurvivor_episodes = -1\nsurvivor_episodes_max = 9", "'survivor_episodes'");
  EXPECT_ERROR("e = 3\nsurvivor_episodes = 1\nsurvivor_episodes_max = 9\nreevaluate_survivors = true",
               "'survivor_episodes' = 1", "reevaluate_survivors");
  EXPECT_ERROR("e = 3\nsurvivor_episodes = 1\nsurvivor_episodes_max = 9\nG_sbb = 3", "'survivor_episodes' = 1",
               "SBBr phases");
  EXPECT_ERROR("e = 3\nsurvivor_episodes = 1\nsurvivor_episodes_max = 9\nops = \"memory\"", "'survivor_episodes' = 1",
               "indexed memory");
  // Late survivor episodes: only with survivor episodes on and a step budget they start within.
  EXPECT_ERROR("max_env_steps = 100\nsurvivor_episodes_from_steps = 5",
               "'survivor_episodes_from_steps' = 5 is set but survivor_episodes is 0");
  EXPECT_ERROR("e = 3\nsurvivor_episodes = 1\nsurvivor_episodes_max = 9\nsurvivor_episodes_from_steps = 5",
               "'survivor_episodes_from_steps'", "without a step budget");
  EXPECT_ERROR("e = 3\nsurvivor_episodes = 1\nsurvivor_episodes_max = 9\nmax_env_steps = 100\n"
               "survivor_episodes_from_steps = 100",
               "'survivor_episodes_from_steps'", "less than max_env_steps = 100");
  EXPECT_ERROR("e = 3\nsurvivor_episodes = 1\nsurvivor_episodes_max = 9\nmax_env_steps = 100\n"
               "survivor_episodes_from_steps = -1",
               "'survivor_episodes_from_steps'");
  EXPECT_ERROR("e = 3\nsurvivor_episodes = 1\nsurvivor_episodes_max = 9\n[[tasks]]\nenv = \"Pendulum-v1\"\n[[tasks]]\n"
               "env = \"Pendulum-v1\"\n",
               "'survivor_episodes' = 1", "curriculum");
  // Sharing alone writes its own block, not the one of the options that change results.
  const std::string shared = tpg::to_toml(parse("share_episodes = true"));
  EXPECT_EQ(shared.find("racing"), std::string::npos) << shared;
  EXPECT_NE(shared.find("\nshare_episodes = true\n"), std::string::npos) << shared;
}
