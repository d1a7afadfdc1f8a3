#include "tpg/io/config.hpp"

// The only translation unit that sees toml++: it is a heavy header, and nothing else needs it.
// Over 600 lines: every section's keys are parsed here; issue 32 item 3 splits it per section with one
// table of keys.
#include <toml++/toml.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>

#include "tpg/core/instruction.hpp"
#include "tpg/io/files.hpp"

namespace tpg {
namespace {

constexpr std::int64_t kU32Max = std::numeric_limits<std::uint32_t>::max();
constexpr std::int64_t kI64Max = std::numeric_limits<std::int64_t>::max();

// Limits that keep a config from asking for more memory or time than any run can use (docs/files.md,
// "Limits"); the thesis's largest values (Table 5.1, 6.1) are far below them: N 360, e 5, team_maxInit
// 12, prog_maxInit 128, actProg_maxInit 512 (GP), rampancy r_max 5.
constexpr std::int64_t kMaxN = 65536;
constexpr std::int64_t kMaxE = 65536;
constexpr std::int64_t kMaxTeamInit = 1024;
constexpr std::int64_t kMaxProgInit = 65536;
constexpr std::int64_t kMaxRampancy = 1000;
constexpr std::uint64_t kMaxEvaluationsPerGeneration = std::uint64_t{1} << 20;  // N x e episodes
constexpr std::uint64_t kMaxInitialInstructions = std::uint64_t{1} << 25;       // initial population
// Indexed-memory cells, memory_chains x memory_columns x prog_regs: 32 MiB of doubles, and a checkpoint
// holding them all as JSON (up to 29 bytes a cell) stays well under the 256 MiB the reader accepts.
constexpr std::uint64_t kMaxMemoryCells = std::uint64_t{1} << 22;

// Every top-level key, in the order to_toml writes them.
constexpr std::string_view kKeys[] = {"profile",
                                      "algorithm",
                                      "action",
                                      "env",
                                      "periodic_inputs",
                                      "frames",
                                      "seed",
                                      "checkpoint_every",  //
                                      "ops",
                                      "registers",
                                      "prog_maxInit",
                                      "prog_regs",
                                      "actProg_maxInit",
                                      "actProg_regs",
                                      "prog_max",  //
                                      "mutation_loop",
                                      "inst_del",
                                      "inst_add",
                                      "inst_swp",
                                      "inst_mut",  //
                                      "N",
                                      "G",
                                      "gap",
                                      "e",
                                      "rampancy",
                                      "population",
                                      "distinct_actions",
                                      "reevaluate_survivors",
                                      "g_hh",
                                      "G_sbb",
                                      "g_fail",
                                      "n_sbb",  //
                                      "team_min",
                                      "team_max",
                                      "team_maxInit",
                                      "lrnr_del",
                                      "lrnr_add",
                                      "lrnr_mut",
                                      "prog_mut",  //
                                      "act_mut",
                                      "act_atom",
                                      "memory_scope",
                                      "memory_columns",
                                      "memory_write",
                                      "memory_profile",
                                      "memory_alpha",
                                      "memory_beta",
                                      "memory_chains",
                                      "no_progress_steps",
                                      "no_progress_distance",
                                      "no_progress_reward",
                                      "racing_episodes",
                                      "progress_elites",
                                      "progress_elites_no_falls",
                                      "max_env_steps",
                                      "share_episodes",
                                      "restart_steps",
                                      "restart_below",
                                      "tau",
                                      "R",
                                      "curriculum_missing",
                                      "top_k",
                                      "env_params",
                                      "tasks"};

constexpr std::array<std::string_view, 4> kPresetNames{"pytpg", "thesis-text", "full", "memory"};

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

// Optimal string alignment distance (Damerau-Levenshtein with adjacent transpositions), which counts
// the usual typos (a doubled, dropped, wrong or swapped letter) as one edit each.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

// The closest candidate, if it is close enough to be a plausible typo. Case is ignored, so "n" finds
// "N"; otherwise a name needs more letters than edits, which keeps one-letter names from "matching"
// every other one-letter name.
std::optional<std::string> closest(std::string_view name, const std::vector<std::string>& candidates) {
  const std::string needle = lower(name);
  const std::size_t limit = std::min<std::size_t>(3, std::max<std::size_t>(1, needle.size() / 3));
  std::optional<std::string> best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(needle, lower(c));
    if (d < best_d && (d == 0 || (d <= limit && d < needle.size()))) {
      best = c;
      best_d = d;
    }
  }
  return best;
}

std::string quote(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7f)
          out += fmt::format("\\u{:04X}", c);
        else
          out += ch;
    }
  }
  return out + "\"";
}

// Shortest text that reads back as the same double (fmt's "{}"), made a TOML float: "1" becomes
// "1.0" so that the written file says what the value is.
std::string format_double(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // 'n' covers inf and nan
  return s;
}

std::string join_quoted(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + quote(n);
  return out;
}

bool is_bare_key(std::string_view k) {
  return !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

std::string toml_key(std::string_view k) { return is_bare_key(k) ? std::string(k) : quote(k); }

// A value as it would appear in the file, for error messages.
std::string render(const toml::node& n) {
  if (const auto* s = n.as_string()) return quote(s->get());
  if (const auto* i = n.as_integer()) return fmt::format("{}", i->get());
  if (const auto* f = n.as_floating_point()) return format_double(f->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* a = n.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + render((*a)[i]);
    return out + "]";
  }
  if (const auto* t = n.as_table()) {
    std::string out = "{";
    bool first = true;
    for (auto&& [k, v] : *t) {
      out += fmt::format("{} {} = {}", first ? "" : ",", toml_key(k.str()), render(v));
      first = false;
    }
    return out + (first ? "}" : " }");
  }
  std::ostringstream os;  // dates and times: toml++ prints them in TOML syntax
  n.visit([&os](auto&& v) { os << v; });
  return os.str();
}

std::vector<std::string> pytpg_ops() { return {"add", "sub", "mul", "div", "neg_if_less", "cos"}; }
std::vector<std::string> thesis_text_ops() { return {"add", "sub", "mul", "div", "neg_if_greater", "cos"}; }

std::vector<std::string> all_op_names() {
  std::vector<std::string> names;
  for (std::uint8_t i = 0; i < kOpCount; ++i) names.emplace_back(op_name(static_cast<Op>(i)));
  return names;
}

std::vector<std::string> preset_names() { return {kPresetNames.begin(), kPresetNames.end()}; }

std::string unknown_preset_message(const std::string& name) {
  std::string msg = fmt::format("unknown op preset {}; expected one of {}", quote(name), join_quoted(preset_names()));
  if (auto s = closest(name, preset_names())) msg += fmt::format("; did you mean {}?", quote(*s));
  return msg;
}

bool is_known_preset(const std::string& name) {
  return std::find(kPresetNames.begin(), kPresetNames.end(), name) != kPresetNames.end();
}

// Reads one parsed document into a RunConfig. Every failure goes through fail(), so every message
// starts with the file name and follows one of a few fixed shapes that tests can match.
class Reader {
 public:
  Reader(const toml::table& root, const std::string& source) : root_(root), source_(source) {}

  RunConfig read() {
    reject_unknown_keys();
    RunConfig c;
    // The profile and the algorithm pick the defaults of other keys, so they come first.
    get_enum("profile", {Profile::kPytpg, Profile::kThesisText}, c.profile);
    get_enum("algorithm", {Algorithm::kGp, Algorithm::kSbb, Algorithm::kTpg}, c.algorithm);
    apply_profile(c);

    get_enum("action", {ActionKind::kDiscrete, ActionKind::kProgram}, c.action);
    if (c.algorithm == Algorithm::kGp && c.action != ActionKind::kProgram)
      fail(
          fmt::format("key 'action' = {} is not allowed with algorithm = \"gp\"; expected \"program\" (a GP "
                      "agent is one action program, tpg-semantics.md section 2)",
                      quote(to_string(c.action))));
    read_env(c.env);
    get_enum("periodic_inputs", {PeriodicInputs::kNone, PeriodicInputs::kHarness, PeriodicInputs::kText},
             c.env.periodic_inputs);
    read_curriculum(c);
    get_u32("frames", c.frames, 0, "a non-negative integer (0 = the environment's time limit)");
    read_seed(c.seed);
    get_u32("checkpoint_every", c.checkpoint_every, 0, "a non-negative integer (0 = only at the end)");
    read_ops(c.ops, c.profile);
    get_enum("registers", {RegisterMode::kEpisode, RegisterMode::kDecision}, c.registers);

    EvolutionParams& p = c.evo;
    get_u32("N", p.N, 2, "an integer in [2, 65536] (docs/files.md, limits)", kMaxN);
    get_u32("G", p.G, 1, "an integer >= 1");
    get_double("gap", p.gap, "a number in (0, 1)", [](double v) { return v > 0 && v < 1; });
    get_u32("e", p.e, 1, "an integer in [1, 65536] (docs/files.md, limits)", kMaxE);
    read_rampancy(p.rampancy);
    get_u32("team_min", p.team_min, 2, "an integer in [2, 1024] (docs/files.md, limits)", kMaxTeamInit);
    get_u32("team_maxInit", p.team_maxInit, 0, "an integer >= team_min, at most 1024 (docs/files.md, limits)",
            kMaxTeamInit);
    get_u32("team_max", p.team_max, 0, "0 (no bound) or an integer >= team_maxInit");
    get_probability("lrnr_del", p.lrnr_del);
    get_probability("lrnr_add", p.lrnr_add);
    get_probability("lrnr_mut", p.lrnr_mut);
    get_probability("prog_mut", p.prog_mut);
    get_probability("act_mut", p.act_mut);
    get_probability("act_atom", p.act_atom);
    get_u32("prog_maxInit", p.prog_maxInit, 1, "an integer in [1, 65536] (docs/files.md, limits)", kMaxProgInit);
    get_u32("prog_regs", p.prog_regs, 1, "an integer in [1, 64]", 64);
    get_u32("actProg_maxInit", p.actProg_maxInit, 1, "an integer in [1, 65536] (docs/files.md, limits)",
            kMaxProgInit);
    get_u32("actProg_regs", p.actProg_regs, 1, "an integer in [1, 64]", 64);
    get_probability("inst_del", p.inst_del);
    get_probability("inst_add", p.inst_add);
    get_probability("inst_swp", p.inst_swp);
    get_probability("inst_mut", p.inst_mut);
    get_u32("prog_max", p.prog_max, 0, "0 (no cap) or an integer >= prog_maxInit and actProg_maxInit");
    get_enum("mutation_loop", {MutationLoop::kUntilChanged, MutationLoop::kOnce}, p.mutation_loop);
    get_enum("population", {PopulationMode::kRoots, PopulationMode::kTeams}, p.population);
    get_enum("distinct_actions", {DistinctActions::kInitial, DistinctActions::kKept}, p.distinct_actions);
    get_bool("reevaluate_survivors", p.reevaluate_survivors);
    get_u32("g_hh", p.g_hh, 0, "a non-negative integer (0 = off)");
    get_u32("G_sbb", p.G_sbb, 0, "a non-negative integer (0 = no SBBr phases)");
    get_u32("g_fail", p.g_fail, 0, "a non-negative integer");
    get_u32("n_sbb", p.n_sbb, 1, "an integer >= 1");

    MemoryConfig& m = c.memory;
    // tpg-semantics.md section 7: the memory's default scope is the population's; it is on when the
    // op set has read or write (and memory_scope = "off" then is an error, below).
    if (std::find(c.ops.begin(), c.ops.end(), "read") != c.ops.end() ||
        std::find(c.ops.begin(), c.ops.end(), "write") != c.ops.end())
      m.scope = MemoryScope::kPopulation;
    get_enum("memory_scope", {MemoryScope::kOff, MemoryScope::kPopulation, MemoryScope::kAgent, MemoryScope::kEpisode},
             m.scope);
    get_u32("memory_columns", m.columns, 2, "an even integer in [2, 4096]", 4096);
    if (m.columns % 2 != 0) out_of_range("memory_columns", std::to_string(m.columns), "an even integer in [2, 4096]");
    get_enum("memory_write", {MemoryWrite::kColumn, MemoryWrite::kCell}, m.write);
    get_enum("memory_profile", {MemoryProfile::kQuadratic, MemoryProfile::kCauchy, MemoryProfile::kCauchyNarrow},
             m.profile);
    get_double("memory_alpha", m.alpha, "a number in [0, 1]", [](double v) { return v >= 0 && v <= 1; });
    // Finite: at column offset c = 0, eq. 5.1's (beta c)^2 with beta = inf is NaN. From beta = 1 on, every
    // column but the two middle ones has probability 0 already, so 1e6 takes nothing away.
    get_double("memory_beta", m.beta, "a number in [0, 1000000) (docs/files.md, limits)",
               [](double v) { return v >= 0 && v < 1e6; });
    get_u32("memory_chains", m.chains, 1, "an integer in [1, 65536]", 65536);
    StepSavingConfig& sv = c.saving;
    get_u32("no_progress_steps", sv.no_progress_steps, 0, "0 (off) or an integer in [1, 1000000]", 1000000);
    get_double("no_progress_distance", sv.no_progress_distance, "a finite number >= 0",
               [](double v) { return v >= 0 && v < 1e9; });
    get_double("no_progress_reward", sv.no_progress_reward, "a finite number in [-1e6, 1e6]",
               [](double v) { return v >= -1e6 && v <= 1e6; });
    get_u32("racing_episodes", sv.racing_episodes, 0, "0 (off) or an integer in [1, e - 1]");
    read_step_budget(sv.max_env_steps);
    get_bool("share_episodes", sv.share_episodes);
    read_step_count("restart_steps", c.restart.restart_steps);
    get_double("restart_below", c.restart.restart_below, "a finite number in [-1e9, 1e9]",
               [](double v) { return v >= -1e9 && v <= 1e9; });
    get_u32("progress_elites", c.niche.progress_elites, 0, "0 (off) or an integer in [1, N - floor(N * gap)]");
    get_bool("progress_elites_no_falls", c.niche.progress_elites_no_falls);
    get_u32("top_k", c.top_k, 1, "an integer in [1, 1000] (the top agents written to RUN/top/)", 1000);

    check_relations(c);
    return c;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw ConfigError(source_ + ": " + what); }

  [[noreturn]] void wrong_type(std::string_view key, const toml::node& n, std::string_view expect) const {
    fail(fmt::format("key '{}' = {} has the wrong type; expected {}", key, render(n), expect));
  }

  [[noreturn]] void out_of_range(std::string_view key, const std::string& value, std::string_view expect) const {
    fail(fmt::format("key '{}' = {} is out of range; expected {}", key, value, expect));
  }

  // For checks between two keys, where the value at fault may be a default the file never wrote.
  std::string shown(std::string_view key, std::uint32_t value) const {
    return root_.contains(key) ? fmt::format("{}", value) : fmt::format("{} (the default)", value);
  }

  const toml::node* find(std::string_view key) const { return root_.get(key); }

  void reject_unknown_keys() const {
    // toml::table iterates in key order; report the first unknown key in file order instead.
    const toml::key* first = nullptr;
    for (auto&& [k, v] : root_) {
      if (std::find(std::begin(kKeys), std::end(kKeys), k.str()) != std::end(kKeys)) continue;
      const auto pos = k.source().begin;
      if (!first || pos.line < first->source().begin.line ||
          (pos.line == first->source().begin.line && pos.column < first->source().begin.column))
        first = &k;
    }
    if (!first) return;
    const std::vector<std::string> known = config_keys();
    if (auto s = closest(first->str(), known))
      fail(fmt::format("unknown key '{}'; did you mean '{}'?", first->str(), *s));
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    fail(fmt::format("unknown key '{}'; the known keys are {}", first->str(), list));
  }

  // Keys whose defaults differ between the profiles (tpg-semantics.md sections 1, 3, 4 and 9).
  static void apply_profile(RunConfig& c) {
    EvolutionParams& p = c.evo;
    const bool pytpg = c.profile == Profile::kPytpg;
    c.ops = op_preset(to_string(c.profile), c.profile);
    p.mutation_loop = pytpg ? MutationLoop::kOnce : MutationLoop::kUntilChanged;
    p.population = pytpg ? PopulationMode::kRoots : PopulationMode::kTeams;
    p.distinct_actions = pytpg ? DistinctActions::kInitial : DistinctActions::kKept;
    c.memory.write = pytpg ? MemoryWrite::kCell : MemoryWrite::kColumn;
    p.lrnr_add = pytpg ? 0.3 : 0.2;
    p.prog_maxInit = pytpg ? 128 : 64;
    // Table 6.1 gives GP 512 in both profiles; the 128 / 64 of TPGr and SBBr is a profile matter.
    p.actProg_maxInit = c.algorithm == Algorithm::kGp ? 512 : (pytpg ? 128 : 64);
    // SBB is TPG without team pointers (thesis 2.5, tpg-semantics.md section 2).
    if (c.algorithm == Algorithm::kSbb) p.act_atom = 1.0;
  }

  template <class E>
  void get_enum(std::string_view key, std::initializer_list<E> values, E& out) const {
    const toml::node* n = find(key);
    if (!n) return;
    std::vector<std::string> names;
    for (E v : values) names.emplace_back(to_string(v));
    const std::string expect = "one of " + join_quoted(names);
    if (!n->is_string()) wrong_type(key, *n, expect);
    const std::string& s = n->as_string()->get();
    for (E v : values) {
      if (s == to_string(v)) {
        out = v;
        return;
      }
    }
    std::string msg = fmt::format("key '{}' = {} is not allowed; expected {}", key, quote(s), expect);
    if (auto guess = closest(s, names)) msg += fmt::format("; did you mean {}?", quote(*guess));
    fail(msg);
  }

  void get_u32(std::string_view key, std::uint32_t& out, std::int64_t lo, std::string_view expect,
               std::int64_t hi = kU32Max) const {
    const toml::node* n = find(key);
    if (!n) return;
    if (!n->is_integer()) wrong_type(key, *n, expect);
    const std::int64_t v = n->as_integer()->get();
    if (v > kU32Max)
      out_of_range(key, render(*n), fmt::format("{} that fits in 32 bits (at most {})", expect, kU32Max));
    if (v < lo || v > hi) out_of_range(key, render(*n), expect);
    out = static_cast<std::uint32_t>(v);
  }

  // TOML writes 1 and 1.0 differently; a probability of 1 is still a number, so integers are taken.
  template <class Ok>
  void get_double(std::string_view key, double& out, std::string_view expect, Ok ok) const {
    const toml::node* n = find(key);
    if (!n) return;
    double v = 0;
    if (const auto* f = n->as_floating_point())
      v = f->get();
    else if (const auto* i = n->as_integer())
      v = static_cast<double>(i->get());
    else
      wrong_type(key, *n, expect);
    if (!ok(v)) out_of_range(key, render(*n), expect);  // NaN fails every range too
    out = v;
  }

  void get_probability(std::string_view key, double& out) const {
    get_double(key, out, "a number in [0, 1]", [](double v) { return v >= 0 && v <= 1; });
  }

  void get_bool(std::string_view key, bool& out) const {
    const toml::node* n = find(key);
    if (!n) return;
    if (!n->is_boolean()) wrong_type(key, *n, "a boolean (true or false)");
    out = n->as_boolean()->get();
  }

  void read_step_budget(std::uint64_t& out) const { read_step_count("max_env_steps", out); }

  void read_step_count(std::string_view key, std::uint64_t& out) const {
    const std::string expect = "0 (off) or an integer in [1, 1e15] (environment steps)";
    const toml::node* n = find(key);
    if (!n) return;
    if (!n->is_integer()) wrong_type(key, *n, expect);
    const std::int64_t v = n->as_integer()->get();
    if (v < 0 || v > 1'000'000'000'000'000) out_of_range(key, render(*n), expect);
    out = static_cast<std::uint64_t>(v);
  }

  void read_seed(std::uint64_t& out) const {
    // TOML integers are int64, so the upper bound comes with the format; only the sign is checked.
    const std::string expect = fmt::format("an integer in [0, {}]", kI64Max);
    const toml::node* n = find("seed");
    if (!n) return;
    if (!n->is_integer()) wrong_type("seed", *n, expect);
    const std::int64_t v = n->as_integer()->get();
    if (v < 0) out_of_range("seed", render(*n), expect);
    out = static_cast<std::uint64_t>(v);
  }

  void read_env(EnvSpec& env) const {
    if (const toml::node* n = find("env")) read_env_id(*n, "env", env);
    if (const toml::node* n = find("env_params")) read_env_params(*n, "env_params", env);
  }

  // Names are the environment's business (make_env checks them); here only the values' types.
  void read_env_params(const toml::node& n, const std::string& where, EnvSpec& env) const {
    const auto* t = n.as_table();
    if (!t) wrong_type(where, n, "a table of numbers, e.g. [env_params] g = 10.0");
    for (auto&& [k, v] : *t) {
      const std::string key = where + "." + std::string(k.str());
      if (is_named_env_param(k.str())) {
        // A parameter whose values are names (BipedalWalker's physics = "2.3" or "2.4.1").
        const std::string expect = "one of " + named_env_param_choices(k.str());
        const auto* s = v.as_string();
        if (!s) wrong_type(key, v, expect);
        const auto code = named_env_param_code(k.str(), s->get());
        if (!code) out_of_range(key, render(v), expect);
        env.params[std::string(k.str())] = *code;
        continue;
      }
      const std::string_view expect = "a finite number";
      double x = 0;
      if (const auto* f = v.as_floating_point())
        x = f->get();
      else if (const auto* i = v.as_integer())
        x = static_cast<double>(i->get());
      else
        wrong_type(key, v, expect);
      if (!std::isfinite(x)) out_of_range(key, render(v), expect);
      env.params[std::string(k.str())] = x;
    }
  }

  // The curriculum (thesis 4.3): `tasks` is an array of tables {env = "...", env_params = {...}}; it
  // replaces the top-level env / env_params, and c.env becomes the first task (whose spaces every
  // task must share, checked by check_env_params where the environments are built).
  void read_curriculum(RunConfig& c) const {
    CurriculumConfig& k = c.curriculum;
    const toml::node* n = find("tasks");
    const std::string_view expect =
        "a non-empty array of tables, each {env = \"<id>\", env_params = {...}} (env_params optional)";
    if (n) {
      const auto* a = n->as_array();
      if (!a || a->empty()) wrong_type("tasks", *n, expect);
      if (a->size() > CurriculumConfig::kMaxTasks)
        out_of_range("tasks", fmt::format("an array of {} tasks", a->size()),
                     fmt::format("at most {} tasks", CurriculumConfig::kMaxTasks));
      if (find("env")) fail("keys 'env' and 'tasks' are both set; expected one of them (a curriculum names its environments in 'tasks')");
      if (find("env_params"))
        fail("keys 'env_params' and 'tasks' are both set; expected each task's parameters in its own env_params");
      for (std::size_t i = 0; i < a->size(); ++i) {
        const std::string key = fmt::format("tasks[{}]", i);
        const auto* t = (*a)[i].as_table();
        if (!t) wrong_type(key, (*a)[i], expect);
        for (auto&& [tk, tv] : *t)
          if (tk.str() != "env" && tk.str() != "env_params")
            fail(fmt::format("unknown key '{}.{}'; a task has the keys 'env' and 'env_params'", key, tk.str()));
        EnvSpec spec;
        const toml::node* id = t->get("env");
        if (!id) fail(fmt::format("key '{}.env' is missing; expected a Gymnasium id string", key));
        read_env_id(*id, key + ".env", spec);
        if (const toml::node* params = t->get("env_params")) read_env_params(*params, key + ".env_params", spec);
        spec.periodic_inputs = c.env.periodic_inputs;
        k.tasks.push_back(std::move(spec));
      }
      c.env = k.tasks.front();
    }
    const bool on = k.on();
    auto only_with_tasks = [&](std::string_view key) {
      if (!on && find(key))
        fail(fmt::format("key '{}' is set, but the config has no 'tasks'; expected it only in a curriculum run "
                         "(thesis 4.3)",
                         key));
    };
    only_with_tasks("tau");
    only_with_tasks("R");
    only_with_tasks("curriculum_missing");
    get_u32("tau", k.tau, 1, "an integer in [1, 1000000] (generations per task)", 1000000);
    get_u32("R", k.R, 1, "an integer in [1, 1000] (the windows eq. 4.3 sums over)", 1000);
    get_enum("curriculum_missing", {CurriculumMissing::kMean, CurriculumMissing::kZero}, k.missing);
  }

  void read_env_id(const toml::node& n, const std::string& key, EnvSpec& env) const {
    const std::string_view expect = "a Gymnasium id string such as \"CartPole-v1\"";
    if (!n.is_string()) wrong_type(key, n, expect);
    const std::string& id = n.as_string()->get();
    if (is_external_env_id(id) && !is_env_id(id))
      fail(fmt::format("key '{}' = {} is a Python environment, which only Python can supply: evaluate or resume this "
                       "run from Python (tpgr; docs/python.md)",
                       key, quote(id)));
    if (!is_env_id(id)) {
      const std::vector<std::string> ids = env_ids();
      std::string msg =
          fmt::format("key '{}' = {} is not a known environment; expected one of {}", key, quote(id), join_quoted(ids));
      if (auto s = closest(id, ids)) msg += fmt::format("; did you mean {}?", quote(*s));
      fail(msg);
    }
    env.id = id;
  }

  void read_ops(std::vector<std::string>& ops, Profile profile) const {
    const toml::node* n = find("ops");
    if (!n) return;
    const std::string expect =
        fmt::format("a preset name ({}) or a non-empty array of op names", join_quoted(preset_names()));
    if (const auto* s = n->as_string()) {
      if (!is_known_preset(s->get()))
        fail(fmt::format("key 'ops' = {}: {}", render(*n), unknown_preset_message(s->get())));
      ops = op_preset(s->get(), profile);  // "full" and "memory" extend the profile's preset
    } else if (const auto* a = n->as_array()) {
      ops.clear();
      for (const toml::node& e : *a) {
        if (!e.is_string()) wrong_type("ops", *n, expect);
        ops.push_back(e.as_string()->get());
      }
      if (ops.empty()) out_of_range("ops", "[]", expect);
    } else {
      wrong_type("ops", *n, expect);
    }
    const std::vector<std::string> known = all_op_names();
    for (std::size_t i = 0; i < ops.size(); ++i) {
      const std::string& op = ops[i];
      if (!op_from_name(op)) {
        std::string msg = fmt::format("key 'ops' = {} has the unknown op {}; expected op names from {}", render(*n),
                                      quote(op), join_quoted(known));
        if (auto s = closest(op, known)) msg += fmt::format("; did you mean {}?", quote(*s));
        fail(msg);
      }
      if (std::find(ops.begin(), ops.begin() + static_cast<std::ptrdiff_t>(i), op) !=
          ops.begin() + static_cast<std::ptrdiff_t>(i))
        fail(fmt::format("key 'ops' = {} lists {} twice; expected each op at most once", render(*n), quote(op)));
    }
  }

  void read_rampancy(Rampancy& r) const {
    const toml::node* n = find("rampancy");
    if (!n) return;
    const std::string_view expect =
        "an array [freq, r_min, r_max] of integers with 1 <= r_min <= r_max <= 1000 (freq = 0 turns rampancy off)";
    const auto* a = n->as_array();
    if (!a || a->size() != 3 || !a->is_homogeneous(toml::node_type::integer)) wrong_type("rampancy", *n, expect);
    std::array<std::int64_t, 3> v{};
    for (std::size_t i = 0; i < 3; ++i) {
      v[i] = (*a)[i].as_integer()->get();
      if (v[i] < 0 || v[i] > kU32Max) out_of_range("rampancy", render(*n), expect);
    }
    if (v[1] < 1 || v[1] > v[2] || v[2] > kMaxRampancy) out_of_range("rampancy", render(*n), expect);
    r = {static_cast<std::uint32_t>(v[0]), static_cast<std::uint32_t>(v[1]), static_cast<std::uint32_t>(v[2])};
  }

  void check_relations(const RunConfig& c) const {
    const EvolutionParams& p = c.evo;
    const bool memory_ops = std::find(c.ops.begin(), c.ops.end(), "read") != c.ops.end() ||
                            std::find(c.ops.begin(), c.ops.end(), "write") != c.ops.end();
    if (memory_ops && !c.memory.on())
      fail(fmt::format(
          "key 'ops' includes the memory ops read / write, but memory_scope = \"off\"; expected memory_scope = "
          "\"population\" (the default with memory ops), \"agent\" or \"episode\" (the probabilistic indexed "
          "memory, thesis 5.4)"));

    const MemoryConfig& m = c.memory;
    const std::uint64_t cells = std::uint64_t{m.chains} * m.columns * p.prog_regs;
    if (m.on() && cells > kMaxMemoryCells)
      fail(fmt::format("keys 'memory_chains' = {}, 'memory_columns' = {} and 'prog_regs' = {} ask for {} memory "
                       "cells; expected memory_chains x memory_columns x prog_regs <= {} (2^22, docs/files.md, limits)",
                       shown("memory_chains", m.chains), shown("memory_columns", m.columns),
                       shown("prog_regs", p.prog_regs), cells, kMaxMemoryCells));
    if (std::uint64_t{p.N} * p.e > kMaxEvaluationsPerGeneration)
      fail(fmt::format("keys 'N' = {} and 'e' = {} ask for {} episodes per generation; expected N x e <= {} "
                       "(docs/files.md, limits)",
                       shown("N", p.N), shown("e", p.e), std::uint64_t{p.N} * p.e, kMaxEvaluationsPerGeneration));
    // Upper bound of the initial population's instructions: N teams (or GP programs) of up to
    // team_maxInit learners, each a bid program and (TPGr) an action program.
    const bool gp = c.algorithm == Algorithm::kGp;
    const std::uint64_t per_learner =
        gp ? p.actProg_maxInit : p.prog_maxInit + (c.action == ActionKind::kProgram ? p.actProg_maxInit : 0);
    const std::uint64_t initial = std::uint64_t{p.N} * (gp ? 1 : p.team_maxInit) * per_learner;
    if (initial > kMaxInitialInstructions)
      fail(fmt::format("keys 'N' = {}, 'team_maxInit' = {}, 'prog_maxInit' = {} and 'actProg_maxInit' = {} allow an "
                       "initial population of {} instructions; expected at most {} (docs/files.md, limits)",
                       shown("N", p.N), shown("team_maxInit", p.team_maxInit), shown("prog_maxInit", p.prog_maxInit),
                       shown("actProg_maxInit", p.actProg_maxInit), initial, kMaxInitialInstructions));
    if (p.team_maxInit < p.team_min)
      out_of_range("team_maxInit", shown("team_maxInit", p.team_maxInit),
                   fmt::format("an integer >= team_min ({})", p.team_min));
    if (p.team_max != 0 && p.team_max < p.team_maxInit)
      out_of_range("team_max", shown("team_max", p.team_max),
                   fmt::format("0 (no bound) or an integer >= team_maxInit ({})", p.team_maxInit));
    if (p.prog_max != 0 && (p.prog_max < p.prog_maxInit || p.prog_max < p.actProg_maxInit))
      out_of_range("prog_max", shown("prog_max", p.prog_max),
                   fmt::format("0 (no cap) or an integer >= prog_maxInit ({}) and actProg_maxInit ({})", p.prog_maxInit,
                               p.actProg_maxInit));
    if (p.G_sbb > 0 && c.algorithm != Algorithm::kTpg)
      fail(fmt::format(
          "key 'G_sbb' = {} is not allowed with algorithm = \"{}\"; expected 0 (intermittent SBBr phases feed a "
          "TPG population: TPGr+SBBr is algorithm = \"tpg\" with G_sbb > 0)",
          p.G_sbb, to_string(c.algorithm)));
    if (p.G_sbb > 0 && c.curriculum.on())
      fail(fmt::format(
          "keys 'G_sbb' = {} and 'tasks' are both set; expected G_sbb = 0 in a curriculum run (SBBr phases and the "
          "multi-task curriculum are not combined: the thesis uses them in separate studies, chapters 5 and 6)",
          p.G_sbb));
    if (p.G_sbb > 0 && p.n_sbb > p.N)
      out_of_range("n_sbb", shown("n_sbb", p.n_sbb),
                   fmt::format("an integer in [1, N] (N = {}): the phase's best n_sbb of its N teams", p.N));
    if (c.algorithm == Algorithm::kSbb && p.act_atom != 1.0)
      fail(
          fmt::format("key 'act_atom' = {} is not allowed with algorithm = \"sbb\"; expected 1.0 (SBB has no team "
                      "pointers; leave act_atom out and it is set to 1)",
                      format_double(p.act_atom)));
    const StepSavingConfig& sv = c.saving;
    if (sv.no_progress_steps == 0 && find("no_progress_distance"))
      fail("key 'no_progress_distance' is set but no_progress_steps is 0; expected no_progress_steps >= 1 (the "
           "k of the no-progress early end) or no no_progress_distance");
    if (sv.no_progress_steps == 0 && find("no_progress_reward"))
      fail("key 'no_progress_reward' is set but no_progress_steps is 0; expected no_progress_steps >= 1 (the "
           "k of the no-progress early end) or no no_progress_reward");
    if (sv.no_progress_steps != 0) {
      const std::vector<EnvSpec> envs = c.curriculum.on() ? c.curriculum.tasks : std::vector<EnvSpec>{c.env};
      for (const EnvSpec& e : envs)
        if (!env_reports_progress(e.id))
          fail(fmt::format("key 'no_progress_steps' = {} needs an environment that reports progress; \"{}\" does "
                           "not (those that do: BipedalWalker-v3, BipedalWalkerHardcore-v3)",
                           sv.no_progress_steps, e.id));
    }
    if (c.niche.progress_elites != 0) {
      const std::uint32_t kept = p.N - static_cast<std::uint32_t>(std::floor(p.N * p.gap));
      if (c.niche.progress_elites > kept)
        out_of_range("progress_elites", std::to_string(c.niche.progress_elites),
                     fmt::format("0 (off) or an integer in [1, N - floor(N * gap)] (= {}: the roots that survive "
                                 "a truncation)",
                                 kept));
      const std::vector<EnvSpec> envs = c.curriculum.on() ? c.curriculum.tasks : std::vector<EnvSpec>{c.env};
      for (const EnvSpec& e : envs)
        if (!env_reports_progress(e.id))
          fail(fmt::format("key 'progress_elites' = {} needs an environment that reports progress; \"{}\" does "
                           "not (those that do: BipedalWalker-v3, BipedalWalkerHardcore-v3)",
                           c.niche.progress_elites, e.id));
    }
    if (c.niche.progress_elites_no_falls) {
      if (c.niche.progress_elites == 0)
        fail("key 'progress_elites_no_falls' = true needs progress_elites >= 1 (it changes what the progress "
             "elites count)");
      const std::vector<EnvSpec> envs = c.curriculum.on() ? c.curriculum.tasks : std::vector<EnvSpec>{c.env};
      for (const EnvSpec& e : envs)
        if (!env_reports_falls(e.id))
          fail(fmt::format("key 'progress_elites_no_falls' = true needs an environment that reports falls; \"{}\" "
                           "does not (those that do: BipedalWalker-v3, BipedalWalkerHardcore-v3)",
                           e.id));
    }
    const RestartConfig& rs = c.restart;
    if (rs.on() != (find("restart_below") != nullptr))
      fail(rs.on() ? fmt::format("key 'restart_steps' = {} needs restart_below (the fitness a population must reach "
                                 "within restart_steps environment steps)",
                                 rs.restart_steps)
                   : std::string("key 'restart_below' is set but restart_steps is 0; expected restart_steps >= 1 (the "
                                 "environment steps a population gets to reach restart_below) or no restart_below"));
    if (rs.on()) {
      const std::string v = std::to_string(rs.restart_steps);
      if (p.G_sbb > 0)
        fail(fmt::format("key 'restart_steps' = {} is not allowed with SBBr phases (G_sbb = {}); expected G_sbb = 0", v,
                         p.G_sbb));
      if (c.curriculum.on())
        fail(fmt::format("key 'restart_steps' = {} is not allowed in a curriculum run; expected 0", v));
      if (c.memory.on())
        fail(fmt::format("key 'restart_steps' = {} is not allowed with the indexed memory on; expected 0", v));
    }
    if (sv.share_episodes && c.memory.on())
      fail("key 'share_episodes' = true is not allowed with the indexed memory on; expected false (an "
           "agent's episodes then depend on the memory the agents before it wrote, so agents that choose the same "
           "actions need not see the same observations)");
    if (sv.racing_episodes != 0) {
      const std::string v = std::to_string(sv.racing_episodes);
      if (sv.racing_episodes >= p.e)
        out_of_range("racing_episodes", v, fmt::format("0 (off) or an integer in [1, e - 1] (e = {})", p.e));
      if (c.curriculum.on())
        fail(fmt::format("key 'racing_episodes' = {} is not allowed in a curriculum run; expected 0 (every root "
                         "replays every generation there, so no survivor's fitness bounds a new agent's)",
                         v));
      if (c.memory.on())
        fail(fmt::format("key 'racing_episodes' = {} is not allowed with the indexed memory on; expected 0 (the "
                         "memory's order of episodes would depend on who is raced out)",
                         v));
      if (p.reevaluate_survivors)
        fail(fmt::format("key 'racing_episodes' = {} is not allowed with reevaluate_survivors = true; expected 0 "
                         "(survivors' fitness is then not known before the new agents play)",
                         v));
    }
    // Both loops below repeat until something changes (thesis 2.5.2, Algorithm 2): with these
    // probabilities at zero they would never end.
    if (p.prog_mut == 0 && p.act_mut == 0)
      fail(
          "keys 'prog_mut' = 0 and 'act_mut' = 0 are both zero; expected at least one > 0 (learner mutation "
          "repeats until one of them fires)");
    if (p.mutation_loop == MutationLoop::kUntilChanged && p.inst_add == 0 && p.inst_mut == 0)
      fail(
          "keys 'inst_add' = 0 and 'inst_mut' = 0 are both zero with mutation_loop = \"until_changed\"; expected "
          "at least one > 0 (only they always change a program, and the loop repeats until it changes)");
  }

  const toml::table& root_;
  const std::string& source_;
};

}  // namespace

std::vector<std::string> config_keys() { return {std::begin(kKeys), std::end(kKeys)}; }

std::vector<std::string> op_preset(const std::string& name, Profile profile) {
  std::vector<std::string> base = profile == Profile::kPytpg ? pytpg_ops() : thesis_text_ops();
  if (name == "pytpg") return pytpg_ops();
  if (name == "thesis-text") return thesis_text_ops();
  if (name == "full") {
    base.insert(base.end(), {"log", "exp"});
    return base;
  }
  if (name == "memory") {
    base.insert(base.end(), {"read", "write"});
    return base;
  }
  throw ConfigError(unknown_preset_message(name));
}

RunConfig parse_config(const std::string& toml_text, const std::string& source, ConfigOrigin origin) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}: TOML syntax error at line {}, column {}: {}", source, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  RunConfig c = Reader(root, source).read();
  fill_env_param_defaults(c.env, origin == ConfigOrigin::kRecorded);
  for (EnvSpec& t : c.curriculum.tasks) fill_env_param_defaults(t, origin == ConfigOrigin::kRecorded);
  return c;
}

namespace {

bool same_spaces(const EnvInfo& a, const EnvInfo& b) {
  return a.observation.dim == b.observation.dim && a.action.kind == b.action.kind && a.action.dim == b.action.dim &&
         a.action.n == b.action.n && a.action.low == b.action.low && a.action.high == b.action.high;
}

}  // namespace

void check_env_params(const RunConfig& c, const std::string& source) {
  if (!c.curriculum.on()) {
    try {
      env_info(c.env);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(fmt::format("{}: key 'env_params': {}", source, e.what()));
    }
    return;
  }
  // A curriculum's tasks share one observation size and one action space (thesis 5.1: for ViZDoom the
  // six-button union, each task's own buttons masked by its environment); the first task sets them.
  const auto& tasks = c.curriculum.tasks;
  std::vector<EnvInfo> infos;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    try {
      infos.push_back(env_info(tasks[i]));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(fmt::format("{}: key 'tasks[{}].env_params' ({}): {}", source, i, tasks[i].id, e.what()));
    }
    if (!same_spaces(infos[i], infos[0]))
      throw ConfigError(fmt::format(
          "{}: key 'tasks[{}]' ({}) has observations of {} values and actions {}, but tasks[0] ({}) has {} and {}; "
          "expected every task of a curriculum to share one observation size and one action space",
          source, i, tasks[i].id, infos[i].observation.dim, infos[i].action.describe(), tasks[0].id,
          infos[0].observation.dim, infos[0].action.describe()));
  }
}

RunConfig load_config(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::string text;
  try {
    text = read_file(path, kMaxConfigBytes);
  } catch (const FileError& e) {
    throw ConfigError(e.what());
  }
  return parse_run_config(text, source);
}

RunConfig parse_run_config(const std::string& text, const std::string& source, bool env_given) {
  if (text.size() > kMaxConfigBytes)
    throw ConfigError(fmt::format("{}: TOML text of {} bytes; expected a config of at most {} bytes", source,
                                  text.size(), kMaxConfigBytes));
  const RunConfig c = parse_config(text, source);
  if (env_given) return c;
  // A run's config names its environment: an empty file must not silently train CartPole-v1.
  const toml::table root = toml::parse(text, source);
  if (!root.contains("env") && !root.contains("tasks"))
    throw ConfigError(fmt::format("{}: key 'env' is missing; expected a Gymnasium id string such as \"CartPole-v1\" "
                                  "(one of {}), or 'tasks' for a curriculum",
                                  source, join_quoted(env_ids())));
  check_env_params(c, source);
  return c;
}

std::string to_toml(const RunConfig& c) {
  const EvolutionParams& p = c.evo;
  std::string out;
  auto line = [&out](std::string_view key, const std::string& value) { out += fmt::format("{} = {}\n", key, value); };
  auto u = [](std::uint64_t v) { return fmt::format("{}", v); };
  auto s = [](const char* v) { return quote(v); };
  auto d = [](double v) { return format_double(v); };

  out +=
      "# tpg run configuration, fully resolved: every key is written, so the profile only documents\n"
      "# where the values came from. Keys keep the thesis's names (Table 6.1).\n\n";
  out += "# Run\n";
  line("profile", s(to_string(c.profile)));
  line("algorithm", s(to_string(c.algorithm)));
  line("action", s(to_string(c.action)));
  if (!c.curriculum.on()) line("env", quote(c.env.id));
  line("periodic_inputs", quote(std::string(to_string(c.env.periodic_inputs))));
  line("frames", u(c.frames));
  line("seed", u(c.seed));
  line("checkpoint_every", u(c.checkpoint_every));

  out += "\n# Programs (thesis 2.4.1, Algorithm 2)\n";
  std::string ops = "[";
  for (std::size_t i = 0; i < c.ops.size(); ++i) ops += (i ? ", " : "") + quote(c.ops[i]);
  line("ops", ops + "]");
  line("registers", s(to_string(c.registers)));
  line("prog_maxInit", u(p.prog_maxInit));
  line("prog_regs", u(p.prog_regs));
  line("actProg_maxInit", u(p.actProg_maxInit));
  line("actProg_regs", u(p.actProg_regs));
  line("prog_max", u(p.prog_max));
  line("mutation_loop", s(to_string(p.mutation_loop)));
  line("inst_del", d(p.inst_del));
  line("inst_add", d(p.inst_add));
  line("inst_swp", d(p.inst_swp));
  line("inst_mut", d(p.inst_mut));

  out += "\n# Generation loop and selection (Algorithm 1); rampancy = [freq, r_min, r_max] (thesis 4.4)\n";
  line("N", u(p.N));
  line("G", u(p.G));
  line("gap", d(p.gap));
  line("e", u(p.e));
  line("rampancy", fmt::format("[{}, {}, {}]", p.rampancy.freq, p.rampancy.r_min, p.rampancy.r_max));
  line("population", s(to_string(p.population)));
  // Only TPGd has atomic actions to keep distinct; other runs keep the files they had before the key,
  // unless the key was set away from its profile default (so the file still parses back to c).
  const DistinctActions distinct_default =
      c.profile == Profile::kPytpg ? DistinctActions::kInitial : DistinctActions::kKept;
  if (c.action == ActionKind::kDiscrete || p.distinct_actions != distinct_default)
    line("distinct_actions", s(to_string(p.distinct_actions)));
  line("reevaluate_survivors", p.reevaluate_survivors ? "true" : "false");
  line("g_hh", u(p.g_hh));

  out += "\n# Intermittent SBBr phases (thesis 4.2, Algorithms 8-9); G_sbb = 0: none\n";
  line("G_sbb", u(p.G_sbb));
  line("g_fail", u(p.g_fail));
  line("n_sbb", u(p.n_sbb));

  out += "\n# Team mutation (thesis 2.5.2, 2.6.2)\n";
  line("team_min", u(p.team_min));
  line("team_max", u(p.team_max));
  line("team_maxInit", u(p.team_maxInit));
  line("lrnr_del", d(p.lrnr_del));
  line("lrnr_add", d(p.lrnr_add));
  line("lrnr_mut", d(p.lrnr_mut));
  line("prog_mut", d(p.prog_mut));
  line("act_mut", d(p.act_mut));
  line("act_atom", d(p.act_atom));

  // The memory keys appear when the memory is on, or when one was set away from its default (so the
  // file still parses back to c); files of runs without memory stay as they were.
  MemoryConfig memory_default;
  memory_default.write = c.profile == Profile::kPytpg ? MemoryWrite::kCell : MemoryWrite::kColumn;
  if (c.memory.on() || !(c.memory == memory_default)) {
    const MemoryConfig& m = c.memory;
    out += "\n# Probabilistic indexed memory (thesis 5.4, eq. 5.1): L columns of prog_regs cells\n";
    line("memory_scope", s(to_string(m.scope)));
    line("memory_columns", u(m.columns));
    line("memory_write", s(to_string(m.write)));
    line("memory_profile", s(to_string(m.profile)));
    line("memory_alpha", d(m.alpha));
    line("memory_beta", d(m.beta));
    line("memory_chains", u(m.chains));
  }

  // Written only when on (or set away from the defaults), so other runs keep their files.
  StepSavingConfig by_choice = c.saving;
  by_choice.share_episodes = false;
  if (!(by_choice == StepSavingConfig{})) {
    const StepSavingConfig& sv = c.saving;
    out += "\n# Fewer training steps (opt-in; they change results): no-progress early end, racing\n";
    line("no_progress_steps", u(sv.no_progress_steps));
    if (sv.no_progress_steps) line("no_progress_distance", d(sv.no_progress_distance));
    if (sv.no_progress_reward != 0) line("no_progress_reward", d(sv.no_progress_reward));
    line("racing_episodes", u(sv.racing_episodes));
    if (sv.max_env_steps != 0) line("max_env_steps", u(sv.max_env_steps));
  }
  if (c.saving.share_episodes) {
    out += "\n# Shared episodes (exact: every result as if each agent played alone; fewer env steps)\n";
    line("share_episodes", "true");
  }

  if (c.restart.on()) {
    out += "\n# Restarts (opt-in; they change results): a fresh population when one stays below restart_below\n";
    line("restart_steps", u(c.restart.restart_steps));
    line("restart_below", d(c.restart.restart_below));
  }

  if (c.niche.on()) {
    out += "\n# Progress elites (opt-in; they change results): the furthest-moving roots survive truncation\n";
    line("progress_elites", u(c.niche.progress_elites));
    if (c.niche.progress_elites_no_falls) line("progress_elites_no_falls", "true");
  }

  if (c.curriculum.on()) {
    out += "\n# Multi-task curriculum (thesis 4.3, eqs 4.1-4.3): a task every tau generations, fitness over the last R\n";
    line("tau", u(c.curriculum.tau));
    line("R", u(c.curriculum.R));
    line("curriculum_missing", s(to_string(c.curriculum.missing)));
  }
  if (c.top_k != RunConfig::kDefaultTopK) line("top_k", u(c.top_k));

  auto params = [&](const EnvSpec& e) {
    for (const auto& [k, v] : e.params) line(toml_key(k), is_named_env_param(k) ? quote(env_param_text(k, v)) : d(v));
  };
  // A table header captures every key after it, so the tables go last.
  if (!c.curriculum.on()) {
    out += "\n# Environment parameters (checked by the environment)\n[env_params]\n";
    params(c.env);
    return out;
  }
  out += "\n# The curriculum's tasks (one observation size and action space)\n";
  for (const EnvSpec& t : c.curriculum.tasks) {
    out += "[[tasks]]\n";
    line("env", quote(t.id));
    out += "[tasks.env_params]\n";
    params(t);
  }
  return out;
}

const char* to_string(Algorithm a) {
  switch (a) {
    case Algorithm::kGp:
      return "gp";
    case Algorithm::kSbb:
      return "sbb";
    case Algorithm::kTpg:
      return "tpg";
  }
  return "?";
}

const char* to_string(ActionKind a) {
  switch (a) {
    case ActionKind::kDiscrete:
      return "discrete";
    case ActionKind::kProgram:
      return "program";
  }
  return "?";
}

const char* to_string(PopulationMode p) {
  switch (p) {
    case PopulationMode::kRoots:
      return "roots";
    case PopulationMode::kTeams:
      return "teams";
  }
  return "?";
}

const char* to_string(RegisterMode r) {
  switch (r) {
    case RegisterMode::kEpisode:
      return "episode";
    case RegisterMode::kDecision:
      return "decision";
  }
  return "?";
}

const char* to_string(MutationLoop m) {
  switch (m) {
    case MutationLoop::kUntilChanged:
      return "until_changed";
    case MutationLoop::kOnce:
      return "once";
  }
  return "?";
}

const char* to_string(DistinctActions d) {
  switch (d) {
    case DistinctActions::kInitial:
      return "initial";
    case DistinctActions::kKept:
      return "kept";
  }
  return "?";
}

const char* to_string(CurriculumMissing m) {
  switch (m) {
    case CurriculumMissing::kMean:
      return "mean";
    case CurriculumMissing::kZero:
      return "zero";
  }
  return "?";
}

const char* to_string(Profile p) {
  switch (p) {
    case Profile::kPytpg:
      return "pytpg";
    case Profile::kThesisText:
      return "thesis-text";
  }
  return "?";
}

}  // namespace tpg
