// C export (issue 17): the exported C99, compiled with the system C compiler and the project's
// floating-point flags and loaded with dlopen, decides exactly as the interpreter. Every agent kind
// plays real episodes (at least 10,000 decisions each) with the interpreter choosing the actions and
// the C deciding on the same observations in lockstep: every action must agree bit for bit.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "test_util.hpp"
#include "tpg/core/mutation.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/eval/output_mapping.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/export/c_export.hpp"
#include "tpg/io/config.hpp"
#include "tpg/io/files.hpp"
#include "tpg/rng/streams.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

constexpr std::uint64_t kDecisions = 10000;

/// An exported agent compiled into a shared object and loaded.
class Compiled {
 public:
  Compiled(const AgentFile& f, const std::string& name, const fs::path& dir, bool periodic_wrapper = true) {
    fs::create_directories(dir);
    CExportOptions o;
    o.name = name;
    o.periodic_wrapper = periodic_wrapper;
    o.source = "test";
    const fs::path c = dir / (name + ".c"), so = dir / (name + ".so"), log = dir / (name + ".log");
    std::ofstream(c) << export_c(f, o);
    // The project's floating-point flags (-ffp-contract=off, CMakeLists.txt); strict C99, warnings
    // as errors, so the file is clean for any user.
    const std::string cmd = std::string(TPG_C_COMPILER) +
                            " -std=c99 -pedantic-errors -Wall -Wextra -Werror -O2 -ffp-contract=off -fPIC -shared " +
                            c.string() + " -o " + so.string() + " -lm > " + log.string() + " 2>&1";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("cc failed:\n" + test::read_text(log));
    handle_ = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle_) throw std::runtime_error(std::string("dlopen: ") + dlerror());
    reset_ = reinterpret_cast<void (*)(void*, std::uint64_t)>(dlsym(handle_, (name + "_reset").c_str()));
    act_ = reinterpret_cast<std::int64_t (*)(void*, const double*, double*)>(dlsym(handle_, (name + "_act").c_str()));
    auto size = reinterpret_cast<std::size_t (*)()>(dlsym(handle_, (name + "_state_size").c_str()));
    if (!reset_ || !act_ || !size) throw std::runtime_error("missing entry points in " + so.string());
    state_.assign(size() / sizeof(double) + 1, 0.0);
  }
  ~Compiled() {
    if (handle_) dlclose(handle_);
  }
  Compiled(const Compiled&) = delete;
  Compiled& operator=(const Compiled&) = delete;

  void reset(std::uint64_t seed) { reset_(state_.data(), seed); }
  std::int64_t act(const double* obs, double* action) { return act_(state_.data(), obs, action); }

 private:
  void* handle_ = nullptr;
  void (*reset_)(void*, std::uint64_t) = nullptr;
  std::int64_t (*act_)(void*, const double*, double*) = nullptr;
  std::vector<double> state_;  // 8-byte aligned, as the state's doubles and uint64s need
};

/// Whether the C's action equals the interpreter's, bit for bit; a description if not.
std::string compare(const ActionSpace& space, const Action& a, std::int64_t ret, const std::vector<double>& c) {
  switch (space.kind) {
    case SpaceKind::kBox:
      for (std::size_t i = 0; i < space.dim; ++i)
        if (std::memcmp(&a.continuous[i], &c[i], sizeof(double)) != 0 || ret != 0)
          return fmt::format("action[{}]: interpreter {:a}, C {:a} (returned {})", i, a.continuous[i], c[i], ret);
      return "";
    case SpaceKind::kDiscrete:
      if (ret != a.discrete || c[0] != static_cast<double>(a.discrete))
        return fmt::format("interpreter {}, C returned {} and action[0] = {}", a.discrete, ret, c[0]);
      return "";
    case SpaceKind::kMultiButton:
      if (ret != static_cast<std::int64_t>(a.buttons)) return fmt::format("buttons: interpreter {}, C {}", a.buttons, ret);
      for (std::size_t i = 0; i < space.dim; ++i)
        if (c[i] != static_cast<double>((a.buttons >> i) & 1)) return fmt::format("action[{}] = {}", i, c[i]);
      return "";
  }
  return "?";
}

struct Lockstep {
  std::uint64_t decisions = 0, episodes = 0;
  std::string mismatch;  ///< the first disagreement, empty if none
  std::vector<double> cells;  ///< the interpreter's memory after the last episode (memory agents)
};

/// Plays episodes on seeds first_seed, first_seed + 1, ... as `tpg eval` does, the interpreter
/// choosing the actions, until `decisions` decisions; the C decides on every observation too (it is
/// given the whole observation: an export with the periodic-input wrapper reads the environment's
/// part only and computes the rest itself).
Lockstep lockstep(const AgentFile& f, Compiled& c, std::uint64_t decisions, std::uint64_t first_seed = 0) {
  const std::unique_ptr<Env> env = make_env(f.config.env);
  const EnvInfo& info = env->info();
  const Policy policy = agent_policy(f.graph, f.root, f.config);
  const EvalMemory memory(f.config);
  ExecutionContext ctx;
  OutputMapping mapping(info.action);
  std::vector<double> obs(info.observation.dim), out(info.action.kind == SpaceKind::kDiscrete ? 1 : info.action.dim);
  Lockstep r;
  MemoryView view;
  for (std::uint64_t seed = first_seed; r.decisions < decisions; ++seed, ++r.episodes) {
    env->reset(seed, obs);
    ctx.bind(policy);
    ctx.set_memory(memory.cold(seed, r.cells, view));
    c.reset(seed);
    for (std::uint32_t t = 0; t < info.max_episode_steps; ++t) {
      NullTracer tracer;
      const Decision d = ctx.decide(policy, obs.data(), tracer);
      const Action a = mapping.map(d);
      const std::int64_t ret = c.act(obs.data(), out.data());
      ++r.decisions;
      const std::string m = compare(info.action, a, ret, out);
      if (!m.empty()) {
        r.mismatch = fmt::format("seed {} step {}: {}", seed, t, m);
        return r;
      }
      const StepResult s = env->step(a, obs);
      if (s.terminated || s.truncated) break;
    }
  }
  return r;
}

/// Trains `toml` and returns its champion.
AgentFile train(const std::string& toml, const fs::path& dir) {
  {
    Trainer t(parse_config(toml, "export_test.toml"), dir / "run", 1);
    t.run();
  }
  return read_agent_file(dir / "run" / "champion.json");
}

void expect_identical(const AgentFile& f, const std::string& name, std::uint64_t decisions = kDecisions,
                      bool periodic_wrapper = true) {
  const fs::path d = test::empty_dir("CExport", name);
  Compiled c(f, name, d, periodic_wrapper);
  const Lockstep r = lockstep(f, c, decisions);
  EXPECT_EQ(r.mismatch, "") << name;
  EXPECT_GE(r.decisions, decisions) << name;
  fs::remove_all(d);
}

const std::string kCartPole =
    "env = \"CartPole-v1\"\nN = 16\nG = 8\ne = 2\nprog_maxInit = 24\nrampancy = [3, 1, 2]\n"
    "checkpoint_every = 0\nseed = 3\n";

}  // namespace

// The committed BipedalWalker champions of the quick study (results/bipedal/runs): TPGr (4 teams,
// 13 learners, action programs, persistent registers) and GP, both with the harness's periodic inputs.
TEST(CExport, BipedalTpgrChampionWithPeriodicInputs) {
  expect_identical(read_agent_file(fs::path(TPG_TEST_DATA_DIR) / "export" / "bipedal_tpgr_seed1.json"), "tpgr");
}

TEST(CExport, BipedalGpChampionWithPeriodicInputs) {
  expect_identical(read_agent_file(fs::path(TPG_TEST_DATA_DIR) / "export" / "bipedal_gp_seed1.json"), "gp");
}

// Without the wrapper the caller passes the periodic inputs (NAME_OBS_DIM 30).
TEST(CExport, PeriodicInputsFromTheCaller) {
  expect_identical(read_agent_file(fs::path(TPG_TEST_DATA_DIR) / "export" / "bipedal_tpgr_seed1.json"), "caller",
                   kDecisions, false);
}

// The same TPGr agent with the thesis text's form of the periodic inputs.
TEST(CExport, TextFormPeriodicInputs) {
  AgentFile f = read_agent_file(fs::path(TPG_TEST_DATA_DIR) / "export" / "bipedal_tpgr_seed1.json");
  f.config.env.periodic_inputs = PeriodicInputs::kText;
  expect_identical(f, "text");
}

// A memory that the agent's code never reads or writes: the file has no write helper (nothing
// unused under -Werror) and decides as before.
TEST(CExport, MemoryOnWithoutMemoryOps) {
  AgentFile f = read_agent_file(fs::path(TPG_TEST_DATA_DIR) / "export" / "bipedal_tpgr_seed1.json");
  f.config.memory.scope = MemoryScope::kEpisode;
  CExportOptions o;
  o.name = "m";
  const std::string c = export_c(f, o);
  EXPECT_EQ(c.find("m_write("), std::string::npos);
  EXPECT_NE(c.find("m_stream("), std::string::npos);
  expect_identical(f, "memory_unused", 2000);
}

// TPGd (atomic actions) with registers zeroed per decision, and TPGr on a Discrete space (the action
// program's register 0 through floor and modulo) with persistent registers.
TEST(CExport, CartPoleTpgdAndTpgr) {
  const fs::path d = test::empty_dir("CExport", "cartpole");
  expect_identical(train(kCartPole + "action = \"discrete\"\nregisters = \"decision\"\n", d / "d"), "tpgd");
  expect_identical(train(kCartPole + "action = \"program\"\nregisters = \"episode\"\n", d / "r"), "tpgr_discrete");
  fs::remove_all(d);
}

// The indexed memory under both write rules and two profiles: the C's PCG64 and SeedSequence must
// reproduce the write stream, or the cells read differ.
TEST(CExport, MemoryAgents) {
  const fs::path d = test::empty_dir("CExport", "memory");
  const std::string mem = "ops = \"memory\"\nmemory_scope = \"population\"\nmemory_columns = 10\n";
  const AgentFile cell = train(kCartPole + mem + "action = \"discrete\"\nmemory_write = \"cell\"\n", d / "cell");
  const AgentFile column = train(kCartPole + mem + "action = \"program\"\nmemory_write = \"column\"\n"
                                                   "memory_profile = \"cauchy\"\n",
                                 d / "column");
  for (const auto& [f, name] : {std::pair{&cell, "cell"}, std::pair{&column, "column"}}) {
    expect_identical(*f, name);
    // The memory is really used: the interpreter's cells are written during the episodes checked.
    const fs::path dd = test::empty_dir("CExport", std::string(name) + "_used");
    Compiled c(*f, name, dd);
    const Lockstep r = lockstep(*f, c, 2000);
    std::size_t written = 0;
    for (double x : r.cells) written += x != 0.0;
    EXPECT_GT(written, 0u) << name << ": the agent never wrote to its memory";
    fs::remove_all(dd);
  }
  fs::remove_all(d);
}

// ViZDoom: buttons from atomic actions (TPGd) and from action programs (TPGr), a two-task curriculum
// (the tasks share the spaces) and the population memory of the chapter 5 configs.
TEST(CExport, VizdoomTpgdAndTpgrWithMemory) {
  const fs::path d = test::empty_dir("CExport", "vizdoom");
  const std::string base =
      "N = 10\nG = 3\ne = 1\ntau = 1\nR = 2\nteam_min = 6\nteam_max = 6\nteam_maxInit = 6\nrampancy = [1, 2, 2]\n"
      "lrnr_del = 0.7\nlrnr_add = 0.7\nprog_maxInit = 48\nactProg_maxInit = 48\nactProg_regs = 7\n"
      "ops = \"memory\"\nmemory_scope = \"population\"\ncheckpoint_every = 0\nseed = 2\n"
      "[[tasks]]\nenv = \"VizdoomBasic-v0\"\nenv_params = { frame_skip = 4, width = 160, timeout = 300 }\n"
      "[[tasks]]\nenv = \"VizdoomDefendCenter-v0\"\nenv_params = { frame_skip = 4, width = 160, timeout = 2100 }\n";
  expect_identical(train("action = \"discrete\"\n" + base, d / "d"), "vizdoom_tpgd", 3000);
  expect_identical(train("action = \"program\"\n" + base, d / "r"), "vizdoom_tpgr", 3000);
  // TPGd over every combination of buttons (atomic_actions = "combinations"): atomic a presses a's bits.
  std::string combos = base;
  for (std::size_t at = 0; (at = combos.find("width = 160,", at)) != std::string::npos; at += 20)
    combos.replace(at, 12, "width = 160, atomic_actions = \"combinations\",");
  expect_identical(train("action = \"discrete\"\n" + combos, d / "c"), "vizdoom_tpgd_combinations", 3000);
  fs::remove_all(d);
}

// A hand-built graph that exercises what evolved agents may not: a learner held by two teams on one
// path (it must bid once per decision: its registers persist), every op including read and write,
// and observations holding inf, NaN, huge, tiny and signed zero values (where the C skips the
// interpreter's sanitize, the value must already be finite).
TEST(CExport, SharedLearnersEveryOpAndNonFiniteInputs) {
  RunConfig cfg = parse_config(
      "env = \"BipedalWalker-v3\"\naction = \"program\"\nregisters = \"episode\"\nmemory_scope = \"episode\"\n"
      "memory_columns = 6\nops = [\"add\", \"sub\", \"mul\", \"div\", \"neg_if_greater\", \"neg_if_less\", \"neg\", "
      "\"cos\", \"log\", \"exp\", \"read\", \"write\"]\n",
      "hand.toml");
  const std::uint32_t inputs = 24, regs = cfg.evo.prog_regs, cells = cfg.memory.columns * regs;
  const ProgramShape bid{inputs, regs, 1, RegisterMode::kEpisode, cells};
  const ProgramShape act{inputs, cfg.evo.actProg_regs, 4, RegisterMode::kEpisode, cells};
  ProgramVariation v;
  v.ops = resolve_ops(cfg.ops);
  v.num_registers = regs;
  v.src_range = std::max({inputs, regs, cells});
  v.max_init = 40;
  Rng rng = make_stream(11, Purpose::kInitialPopulation, 0, 0);
  AgentFile f;
  f.config = cfg;
  Graph& g = f.graph;
  auto program = [&](const ProgramShape& shape) {
    Program p;
    do p.instructions = random_program(v, rng);
    while (p.instructions.size() < 20);
    compile(p, shape);
    return p;
  };
  auto learner = [&](bool with_program) {
    Learner L;
    L.bid = program(bid);
    L.action_type = ActionType::kProgram;
    if (with_program) L.action_program = program(act);
    L.meta = GenomeMeta{g.next_uid(), 0, 0, {}};
    return g.add_learner(std::move(L));
  };
  auto team = [&](std::vector<LearnerId> ls) {
    Team t;
    t.learners = std::move(ls);
    t.meta = GenomeMeta{g.next_uid(), 0, 0, {}};
    return g.add_team(std::move(t));
  };
  const LearnerId shared = learner(true), to1 = learner(false), to2 = learner(false);
  const TeamId t2 = team({learner(true), shared, learner(true)});
  const TeamId t1 = team({shared, to2, learner(true)});
  f.root = team({to1, shared, learner(true)});
  g.set_learner_team(to1, t1);
  g.set_learner_team(to2, t2);
  ASSERT_EQ(g.check_invariants(), "");

  const fs::path d = test::empty_dir("CExport", "hand");
  Compiled c(f, "hand", d);
  const Policy policy = agent_policy(f.graph, f.root, f.config);
  const EvalMemory memory(f.config);
  ExecutionContext ctx;
  const ActionSpace space = env_info(cfg.env).action;
  OutputMapping mapping(space);
  const double specials[] = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN(), 1e308, -1e308, 5e-324, -0.0, 0.0, 700.0, -745.0};
  Rng in_rng = make_stream(12, Purpose::kEnvAction, 0, 0);
  std::vector<double> obs(inputs), out(4), cells_buf;
  MemoryView view;
  std::uint64_t paths_through_shared = 0;
  for (std::uint64_t episode = 0; episode < 50; ++episode) {
    ctx.bind(policy);
    ctx.set_memory(memory.cold(episode, cells_buf, view));
    c.reset(episode);
    for (int t = 0; t < 200; ++t) {
      for (double& x : obs)
        x = in_rng.flip(0.1) ? specials[in_rng.index(std::size(specials))] : in_rng.uniform(-3.0, 3.0);
      RecordingTracer tr;
      const Decision dec = ctx.decide(policy, obs.data(), tr);
      paths_through_shared += tr.visits.size() >= 2;
      const Action a = mapping.map(dec);
      const std::int64_t ret = c.act(obs.data(), out.data());
      const std::string m = compare(space, a, ret, out);
      ASSERT_EQ(m, "") << "episode " << episode << " decision " << t;
    }
  }
  EXPECT_GT(paths_through_shared, 1000u) << "the shared learner was rarely asked twice in a decision";
  fs::remove_all(d);
}

// A program whose only input-mode instruction is neg (which reads no source): its function does not
// use `in`, and still compiles under -Werror (unused parameter).
TEST(CExport, NegOnAnInputReadsNoInput) {
  AgentFile f;
  f.config = parse_config("algorithm = \"gp\"\nenv = \"Pendulum-v1\"\nregisters = \"episode\"\n", "neg.toml");
  f.graph.set_gp(true);
  Learner L;
  L.action_type = ActionType::kProgram;
  L.action_program.instructions = {Instruction{0, 0, Op::kNeg, Mode::kInput, 0}};
  compile(L.action_program, ProgramShape{3, f.config.evo.actProg_regs, 1, RegisterMode::kEpisode});
  ASSERT_EQ(L.action_program.effective.size(), 1u);
  const LearnerId l = f.graph.add_learner(std::move(L));
  Team t;
  t.learners = {l};
  f.root = f.graph.add_team(std::move(t));
  expect_identical(f, "neg_only", 600);
}

// What the file promises in its header comment, and the errors.
TEST(CExport, HeaderDocumentsTheEntryPointsAndBadNamesAreRefused) {
  const AgentFile f = read_agent_file(fs::path(TPG_TEST_DATA_DIR) / "export" / "bipedal_tpgr_seed1.json");
  CExportOptions o;
  o.name = "walker";
  const std::string c = export_c(f, o);
  for (const char* s : {"void walker_reset(walker_state *s, uint64_t seed)",
                        "int64_t walker_act(walker_state *s, const double *obs, double *action)",
                        "#define WALKER_OBS_DIM 24", "#define WALKER_ACTION_DIM 4", "-ffp-contract=off",
                        "periodic inputs (harness form", "Box(4)"})
    EXPECT_NE(c.find(s), std::string::npos) << s;
  o.periodic_wrapper = false;
  EXPECT_NE(export_c(f, o).find("#define WALKER_OBS_DIM 30"), std::string::npos);
  o.periodic_wrapper = true;
  const std::string h = export_c_header(f, o);
  EXPECT_EQ(c.rfind(h, 0), 0u) << "the header is the start of the source";
  for (const char* bad : {"", "9lives", "a-b", "x y"}) {
    o.name = bad;
    try {
      export_c(f, o);
      ADD_FAILURE() << "name '" << bad << "' accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("is not a C identifier"), std::string::npos) << e.what();
    }
  }
}

// Any champion files named in TPG_EXPORT_CHAMPIONS (colon-separated), for checking large evolved
// agents by hand, e.g. the ViZDoom study's (a 1,300-learner agent compiles in about a minute):
//   TPG_EXPORT_CHAMPIONS=a.json:b.json build/tests/tpg_unit_tests --gtest_filter=CExport.ChampionsNamedInTheEnvironment
TEST(CExport, ChampionsNamedInTheEnvironment) {
  const char* list = std::getenv("TPG_EXPORT_CHAMPIONS");
  if (list == nullptr) GTEST_SKIP() << "TPG_EXPORT_CHAMPIONS is not set";
  std::stringstream ss(list);
  std::string path;
  for (int k = 0; std::getline(ss, path, ':'); ++k) {
    if (path.empty()) continue;
    SCOPED_TRACE(path);
    expect_identical(read_agent_file(path), fmt::format("champion_{}", k));
  }
}
