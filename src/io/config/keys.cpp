#include "tpg/io/config_keys.hpp"

// The table of config keys (issue 32 item 3): the parser's bounds and messages and docs/files.md's key
// tables come from here. Limits that keep a config from asking for more memory or time than any run
// can use are docs/files.md's "Limits"; the thesis's largest values (Tables 5.1, 6.1) are far below
// them: N 360, e 5, team_maxInit 12, prog_maxInit 128, actProg_maxInit 512 (GP), rampancy r_max 5.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>

namespace tpg {
namespace {

using Type = ConfigKey::Type;
constexpr std::int64_t kU32Max = std::numeric_limits<std::uint32_t>::max();
constexpr std::int64_t kI64Max = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t kMaxSteps = 1'000'000'000'000'000;  // 1e15 environment steps

constexpr ConfigKey enumeration(std::string_view name, std::string_view section, std::string_view expect,
                                std::string_view def, std::string_view doc) {
  return {name, section, Type::kEnum, 0, 0, 0, 0, false, false, expect, def, doc};
}
constexpr ConfigKey integer(std::string_view name, std::string_view section, std::int64_t lo, std::int64_t hi,
                            std::string_view expect, std::string_view def, std::string_view doc) {
  return {name, section, Type::kInteger, lo, hi, 0, 0, false, false, expect, def, doc};
}
constexpr ConfigKey number(std::string_view name, std::string_view section, double lo, bool lo_open, double hi,
                           bool hi_open, std::string_view expect, std::string_view def, std::string_view doc) {
  return {name, section, Type::kNumber, 0, 0, lo, hi, lo_open, hi_open, expect, def, doc};
}
constexpr ConfigKey probability(std::string_view name, std::string_view section, std::string_view def,
                                std::string_view doc) {
  return number(name, section, 0, false, 1, false, "a number in [0, 1]", def, doc);
}
constexpr ConfigKey boolean(std::string_view name, std::string_view section, std::string_view def,
                            std::string_view doc) {
  return {name, section, Type::kBoolean, 0, 0, 0, 0, false, false, "a boolean (true or false)", def, doc};
}
constexpr ConfigKey other(std::string_view name, std::string_view section, Type type, std::string_view expect,
                          std::string_view def, std::string_view doc) {
  return {name, section, type, 0, 0, 0, 0, false, false, expect, def, doc};
}

constexpr std::string_view kRun = "Run";
constexpr std::string_view kPrograms = "Programs (thesis 2.4.1, Algorithm 2)";
constexpr std::string_view kLoop = "Generation loop and selection (Algorithm 1, thesis 4.4)";
constexpr std::string_view kSbb = "Intermittent SBBr phases (thesis 4.2, Algorithms 8-9)";
constexpr std::string_view kTeams = "Team mutation (thesis 2.5.2, 2.6.2)";
constexpr std::string_view kMemory = "Probabilistic indexed memory (thesis 5.4, eq. 5.1)";
constexpr std::string_view kSaving = "Fewer training steps (opt-in; they change results)";
constexpr std::string_view kShared = "Shared episodes (exact)";
constexpr std::string_view kRestarts = "Restarts (opt-in; they change results)";
constexpr std::string_view kElites = "Progress elites (opt-in; they change results)";
constexpr std::string_view kSurvivors = "Survivor episodes (opt-in; they change results)";
constexpr std::string_view kCurriculum = "Multi-task curriculum (thesis 4.3, eqs 4.1-4.3)";
constexpr std::string_view kOutput = "Output";
constexpr std::string_view kEnv = "Environments";

constexpr auto kTable = std::to_array<ConfigKey>({
    // ---- Run ----
    enumeration("profile", kRun, R"(one of "pytpg", "thesis-text")", R"("pytpg")",
                "what produced the thesis's figures (`\"pytpg\"`) or the thesis text; sets the defaults of the "
                "*(profile)* keys (tpg-semantics.md)"),
    enumeration("algorithm", kRun, R"(one of "gp", "sbb", "tpg")", R"("tpg")",
                "TPG; SBB (act_atom forced to 1: no team pointers, thesis 2.5); GP (one action program per agent)"),
    enumeration("action", kRun, R"(one of "discrete", "program")", R"("program")",
                "TPGd atomic actions or TPGr action programs (GP: `\"program\"` only)"),
    other("env", kRun, Type::kEnvId, R"(a Gymnasium id string such as "CartPole-v1")", "",
          "the environment (required unless `tasks`). A run trained from Python on a Python environment records "
          "`\"python:<module>.<class>\"`, which only the Python module can supply (docs/python.md): the CLI "
          "refuses it with that message"),
    enumeration("periodic_inputs", kRun, R"(one of "none", "harness", "text")", R"("none")",
                "the thesis's six periodic inputs appended to the observation (tpg-semantics.md section 9; "
                "docs/semantics.md); in a curriculum, to every task's"),
    integer("frames", kRun, 0, kU32Max, "a non-negative integer (0 = the environment's time limit)", "0",
            "per-episode step cap"),
    integer("seed", kRun, 0, kI64Max, "an integer in [0, 9223372036854775807]", "0",
            "the run's seed (`--seed` overrides it)"),
    integer("checkpoint_every", kRun, 0, kU32Max, "a non-negative integer (0 = only at the end)", "10",
            "generations between checkpoints"),
    // ---- Programs ----
    other("ops", kPrograms, Type::kOps,
          R"(a preset name ("pytpg", "thesis-text", "full", "memory") or a non-empty array of op names)",
          R"("pytpg")",
          "*(profile)* the op set: a preset (`\"full\"` adds log and exp to the profile's, `\"memory\"` read "
          "and write) or a list of op names; thesis-text: `\"thesis-text\"`"),
    enumeration("registers", kPrograms, R"(one of "episode", "decision")", R"("episode")",
                "registers persist within an episode (zeroed at its start) or are zeroed before every run"),
    integer("prog_maxInit", kPrograms, 1, 65536, "an integer in [1, 65536] (docs/files.md, limits)", "128",
            "*(profile)* the longest initial bid program; thesis-text: 64"),
    integer("prog_regs", kPrograms, 1, 64, "an integer in [1, 64]", "8", "a bid program's registers"),
    integer("actProg_maxInit", kPrograms, 1, 65536, "an integer in [1, 65536] (docs/files.md, limits)", "128",
            "*(profile)* the longest initial action program; thesis-text: 64; GP: 512 in both (Table 6.1)"),
    integer("actProg_regs", kPrograms, 1, 64, "an integer in [1, 64]", "8",
            "an action program's registers (its first ones are the action vector)"),
    integer("prog_max", kPrograms, 0, kU32Max, "0 (no cap) or an integer >= prog_maxInit and actProg_maxInit", "0",
            "a safety cap on program length (the thesis has none)"),
    enumeration("mutation_loop", kPrograms, R"(one of "until_changed", "once")", R"("once")",
                "*(profile)* Algorithm 2's loop: repeat until the program changed, or one pass (PyTPG); "
                "thesis-text: `\"until_changed\"`"),
    probability("inst_del", kPrograms, "0.5", "Algorithm 2: delete an instruction"),
    probability("inst_add", kPrograms, "0.5", "Algorithm 2: add an instruction"),
    probability("inst_swp", kPrograms, "0.5", "Algorithm 2: swap two instructions"),
    probability("inst_mut", kPrograms, "0.5", "Algorithm 2: change one field of an instruction"),
    // ---- Generation loop ----
    integer("N", kLoop, 2, 65536, "an integer in [2, 65536] (docs/files.md, limits)", "360",
            "population size (root teams, or teams with `population = \"teams\"`)"),
    integer("G", kLoop, 1, kU32Max, "an integer >= 1", "100", "generations"),
    number("gap", kLoop, 0, true, 1, true, "a number in (0, 1)", "0.5",
           "the fraction of roots deleted at each truncation"),
    integer("e", kLoop, 1, 65536, "an integer in [1, 65536] (docs/files.md, limits)", "5",
            "episodes per agent per generation"),
    other("rampancy", kLoop, Type::kRampancy,
          "an array [freq, r_min, r_max] of integers with 1 <= r_min <= r_max <= 1000 (freq = 0 turns rampancy "
          "off)",
          "[0, 1, 1]", "rampancy (thesis 4.4): every freq generations, r_min..r_max mutation rounds"),
    enumeration("population", kLoop, R"(one of "roots", "teams")", R"("roots")",
                "*(profile)* N counts root teams (PyTPG) or all teams (thesis text: `\"teams\"`)"),
    enumeration("distinct_actions", kLoop, R"(one of "initial", "kept")", R"("initial")",
                "*(profile)* TPGd: a team's \"at least two learners with different actions\" (thesis 2.5.2; a "
                "team pointer counts as an action) holds at initialisation only (PyTPG) or is kept through "
                "learner deletion, action mutation and hitchhiker removal (thesis text: `\"kept\"`)"),
    boolean("reevaluate_survivors", kLoop, "false", "re-evaluate surviving roots every generation"),
    integer("g_hh", kLoop, 0, kU32Max, "a non-negative integer (0 = off)", "0",
            "hitchhiker removal every g_hh TPG generations"),
    // ---- SBBr phases ----
    integer("G_sbb", kSbb, 0, kU32Max, "a non-negative integer (0 = no SBBr phases)", "0",
            "TPGr+SBBr: at most G_sbb generations per phase; `algorithm = \"tpg\"` only, not with `tasks`"),
    integer("g_fail", kSbb, 0, kU32Max, "a non-negative integer", "100",
            "the stall limit of both loops: a phase starts, and stops early, after more than g_fail generations "
            "without improvement"),
    integer("n_sbb", kSbb, 1, kU32Max, "an integer >= 1", "20",
            "the SBBr champions a phase offers TPG as pointer targets (at most N)"),
    // ---- Team mutation ----
    integer("team_min", kTeams, 2, 1024, "an integer in [2, 1024] (docs/files.md, limits)", "2",
            "the fewest learners in a team"),
    integer("team_max", kTeams, 0, kU32Max, "0 (no bound) or an integer >= team_maxInit", "4",
            "the most learners in a team"),
    integer("team_maxInit", kTeams, 0, 1024, "an integer >= team_min, at most 1024 (docs/files.md, limits)", "2",
            "the most learners in an initial team"),
    probability("lrnr_del", kTeams, "0.3", "delete a learner"),
    probability("lrnr_add", kTeams, "0.3", "*(profile)* add a learner; thesis-text: 0.2"),
    probability("lrnr_mut", kTeams, "0.7", "mutate a learner"),
    probability("prog_mut", kTeams, "0.5", "mutate a learner's bid program (with act_mut: not both zero)"),
    probability("act_mut", kTeams, "0.7", "mutate a learner's action"),
    probability("act_atom", kTeams, "0.8",
                "a mutated action is atomic (TPGd action, TPGr action program) rather than a team pointer; "
                "algorithm = \"sbb\": 1"),
    // ---- Memory ----
    enumeration("memory_scope", kMemory, R"(one of "off", "population", "agent", "episode")", R"("off")",
                "where a memory lives: one per chain across agents and generations (the thesis's), reset per "
                "agent, or per episode; `\"population\"` is the default with read / write in `ops`"),
    integer("memory_columns", kMemory, 2, 4096, "an even integer in [2, 4096]", "100",
            "L columns of prog_regs cells"),
    enumeration("memory_write", kMemory, R"(one of "column", "cell")", R"("cell")",
                "*(profile)* what one write decides at random: whole columns (thesis text: `\"column\"`) or each "
                "cell"),
    enumeration("memory_profile", kMemory, R"(one of "quadratic", "cauchy", "cauchy_narrow")", R"("quadratic")",
                "the write probability over the columns: eq. 5.1 or PyTPG's alternatives"),
    number("memory_alpha", kMemory, 0, false, 1, false, "a number in [0, 1]", "0.25", "eq. 5.1's alpha"),
    number("memory_beta", kMemory, 0, false, 1e6, true, "a number in [0, 1000000) (docs/files.md, limits)", "0.01",
           "eq. 5.1's beta (finite: with beta = inf, (beta c)^2 at c = 0 is NaN)"),
    integer("memory_chains", kMemory, 1, 65536, "an integer in [1, 65536]", "1",
            "ordered chains of the population scope, each with its own memory (agent a in chain a mod chains)"),
    // ---- Fewer training steps ----
    integer("no_progress_steps", kSaving, 0, 1000000, "0 (off) or an integer in [1, 1000000]", "0",
            "k of the no-progress early end: a training episode ends, counted as truncated, once the "
            "environment's progress has not risen by no_progress_distance over k steps (BipedalWalker and "
            "Hardcore only)"),
    number("no_progress_distance", kSaving, 0, false, 1e9, true, "a finite number >= 0", "0.0",
           "d of the no-progress early end (BipedalWalker: hull x, world units); only with no_progress_steps"),
    number("no_progress_reward", kSaving, -1e6, false, 1e6, false, "a finite number in [-1e6, 1e6]", "0.0",
           "added to the return of a training episode the no-progress rule ends (e.g. -100, a fall's); only "
           "with no_progress_steps"),
    integer("racing_episodes", kSaving, 0, kU32Max, "0 (off) or an integer in [1, e - 1]", "0",
            "racing: new agents play r episodes first and stop there if they cannot survive truncation"),
    integer("max_env_steps", kSaving, 0, kMaxSteps, "0 (off) or an integer in [1, 1e15] (environment steps)", "0",
            "a step budget: training stops after the generation that brings log.csv's env_steps to it"),
    other("snapshot_env_steps", kSaving, Type::kIntegers,
          "an array of at most 64 increasing integers in [1, max_env_steps) (environment steps; needs "
          "max_env_steps)",
          "[]",
          "snapshots: after the generation that brings env_steps to each, RUN/snapshots/steps_<S>/ gets the "
          "run folder as it is then (config.toml, log.csv, champion.json, top/), for budget curves from one run"),
    // ---- Shared episodes ----
    boolean("share_episodes", kShared, "false",
            "agents that play the same episode are stepped together while their actions agree; every result "
            "as if each played alone, fewer steps simulated"),
    // ---- Restarts ----
    integer("restart_steps", kRestarts, 0, kMaxSteps, "0 (off) or an integer in [1, 1e15] (environment steps)",
            "0", "the steps a population gets to reach restart_below before a fresh one replaces it"),
    number("restart_below", kRestarts, -1e9, false, 1e9, false, "a finite number in [-1e9, 1e9]", "",
           "the fitness a population must reach in restart_steps; needed exactly when restart_steps is on"),
    // ---- Progress elites ----
    integer("progress_elites", kElites, 0, kU32Max, "0 (off) or an integer in [1, N - floor(N * gap)]", "0",
            "the roots that moved furthest forward survive each truncation whatever their fitness"),
    boolean("progress_elites_no_falls", kElites, "false",
            "an episode that ended in a fall counts no progress for the elites (with progress_elites)"),
    // ---- Survivor episodes ----
    integer("survivor_episodes", kSurvivors, 0, kU32Max, "0 (off) or an integer in [1, e]", "0",
            "each generation a surviving root plays this many more episodes and its fitness is the mean of "
            "all it has played (up to survivor_episodes_max)"),
    integer("survivor_episodes_max", kSurvivors, 0, 65536, "an integer in [e + 1, 65536]", "",
            "the most episodes a root's record holds; needed exactly when survivor_episodes is on"),
    integer("survivor_episodes_from_steps", kSurvivors, 0, kMaxSteps,
            "0 (from the start) or an integer less than max_env_steps", "0",
            "survivor episodes start once the run has spent this many environment steps (with max_env_steps)"),
    // ---- Curriculum ----
    integer("tau", kCurriculum, 1, 1000000, "an integer in [1, 1000000] (generations per task)", "5",
            "a task every tau TPG generations; only with `tasks`"),
    integer("R", kCurriculum, 1, 1000, "an integer in [1, 1000] (the windows eq. 4.3 sums over)", "3",
            "fitness over the last R windows (eq. 4.3); only with `tasks`"),
    enumeration("curriculum_missing", kCurriculum, R"(one of "mean", "zero")", R"("mean")",
                "a window an agent did not play counts as its mean over those it played, or as 0; only with "
                "`tasks`"),
    enumeration("curriculum_norm", kCurriculum, R"(one of "ratio", "minmax")", R"("ratio")",
                "eq. 4.2: F = f / max as the thesis writes it (unbounded below when max is near 0), or "
                "(f - min) / (max - min) in [0, 1], PyTPG's scorer; only with `tasks`"),
    // ---- Output ----
    integer("top_k", kOutput, 1, 1000, "an integer in [1, 1000] (the top agents written to RUN/top/)", "5",
            "the top agents RUN/top/ holds (thesis 6.4.2: 5; the chapter 5 analysis: 20)"),
    // ---- Environments ----
    other("env_params", kEnv, Type::kTable, "a table of numbers, e.g. [env_params] g = 10.0", "{}",
          "the environment's parameters (Pendulum: `g`; BipedalWalker: `physics = \"2.3.10\"`, `\"2.3\"` or "
          "`\"2.4.1\"`; ViZDoom: `sim = \"2\"` or `\"1\"`, `frame_skip`, `timeout`, `width`, "
          "`atomic_actions = \"buttons\"` or `\"combinations\"`), checked by the "
          "environment when the file is loaded"),
    other("tasks", kEnv, Type::kTasks,
          R"(a non-empty array of tables, each {env = "<id>", env_params = {...}} (env_params optional))", "",
          "the curriculum's tasks, `[[tasks]]` tables (at most 64): they replace `env` and `[env_params]` and "
          "share one observation size and action space"),
    other("train_env_params", kEnv, Type::kTables,
          R"(a non-empty array of parameter tables, e.g. [[train_env_params]] physics = "2.4.1" (at most 64))", "",
          "opt-in, not the thesis's: training episode k plays under `[env_params]` overlaid by table k mod V "
          "(`[[train_env_params]]`, V tables), e.g. BipedalWalker under two physics; agent files and every "
          "evaluation after training use `[env_params]` (docs/semantics.md, \"Training variants\"); not with "
          "`tasks`"),
});

// Markdown table cells: a '|' would end the cell.
std::string cell(std::string_view s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::span<const ConfigKey> config_key_table() { return kTable; }

const ConfigKey* find_config_key(std::string_view name) {
  const auto it = std::find_if(kTable.begin(), kTable.end(), [&](const ConfigKey& k) { return k.name == name; });
  return it == kTable.end() ? nullptr : &*it;
}

std::string config_keys_markdown() {
  std::string out;
  std::string_view section;
  for (const ConfigKey& k : kTable) {
    if (k.section != section) {
      section = k.section;
      out += fmt::format("{}#### {}\n\n| key | expected | default | meaning |\n|---|---|---|---|\n",
                         out.empty() ? "" : "\n", section);
    }
    out += fmt::format("| `{}` | {} | {} | {} |\n", k.name, cell(k.expect),
                       k.default_value.empty() ? "none" : fmt::format("`{}`", cell(k.default_value)), cell(k.doc));
  }
  return out;
}

std::string config_keys_text() {
  std::string out;
  std::string_view section;
  for (const ConfigKey& k : kTable) {
    if (k.section != section) {
      section = k.section;
      out += fmt::format("{}# {}\n", out.empty() ? "" : "\n", section);
    }
    out += fmt::format("{} = {}\n    expected: {}\n    {}\n", k.name,
                       k.default_value.empty() ? "(no default)" : k.default_value, k.expect, k.doc);
  }
  return out;
}

}  // namespace tpg
