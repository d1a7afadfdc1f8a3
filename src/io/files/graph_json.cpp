// The graph of agent files and checkpoints as JSON (instructions as compact [mode, op, dest, src]
// arrays, tpg-semantics.md section 8), the envelope of every tpg file, and the checks of a file's
// graph against its config_toml (issue 31) that both formats make.
#include "graph_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "tpg/core/mutation.hpp"
#include "tpg/io/config.hpp"

namespace tpg::file_detail {

using json_io::first_non_utf8;
using json_io::number;
using json_io::parse_json_text;
using json_io::plain;

namespace {

json program_json(const Program& p) {
  json a = json::array();
  for (const Instruction& i : p.instructions)
    a.push_back({static_cast<int>(i.mode), static_cast<int>(i.op), static_cast<int>(i.dest), i.src});
  return a;
}

}  // namespace

InstructionRules instruction_rules(const RunConfig& c) {
  InstructionRules r{c.evo.prog_regs, c.evo.actProg_regs, 0, c.memory.on(), ""};
  for (const std::string& name : c.ops)
    if (const auto op = op_from_name(name)) {
      r.ops |= 1u << static_cast<unsigned>(*op);
      r.allowed += fmt::format("{}{} ({})", r.allowed.empty() ? "" : ", ", static_cast<unsigned>(*op), name);
    }
  return r;
}

namespace {

Program program_from(const Field& a, const InstructionRules& rules, bool action_program) {
  const std::size_t n = a.array("a non-empty array of [mode, op, dest, src]");
  if (n == 0) a.wrong_type("a non-empty array of [mode, op, dest, src]");
  const std::uint32_t regs = action_program ? rules.actProg_regs : rules.prog_regs;
  Program p;
  p.instructions.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Field i = a[k];
    i.array("an instruction [mode, op, dest, src]", 4);
    const auto mode = i[0].u32(0, 1);
    const auto op = i[1].u32(0, kOpCount - 1);
    if (!(rules.ops >> op & 1u)) {
      const std::string_view name = op_name(static_cast<Op>(op));
      if ((op == static_cast<unsigned>(Op::kRead) || op == static_cast<unsigned>(Op::kWrite)) && !rules.memory)
        i[1].fail(fmt::format("= {} ({}) is a memory op, but the run has no memory (memory_scope = \"off\"); "
                              "expected an op of its op set: {}",
                              op, name, rules.allowed));
      i[1].fail(fmt::format("= {} ({}) is not in the run's op set (config_toml's ops); expected one of {}", op, name,
                            rules.allowed));
    }
    const auto dest = i[2].u32(0, 255);
    if (dest >= regs)
      i[2].out_of_range(fmt::format("an integer in [0, {}] (a register of the {} program: {} = {})", regs - 1,
                                    action_program ? "action" : "bid", action_program ? "actProg_regs" : "prog_regs",
                                    regs));
    const auto src = i[3].u32();
    p.instructions.push_back(
        Instruction{src, static_cast<std::uint8_t>(dest), static_cast<Op>(op), static_cast<Mode>(mode), 0});
  }
  return p;
}

json meta_json(const GenomeMeta& m) {
  return {m.uid, m.created_gen, m.parent_uid, m.provenance.origin, m.provenance.phase};
}

GenomeMeta meta_from(const Field& a) {
  a.array("[uid, created_gen, parent_uid, origin, phase]", 5);
  GenomeMeta m;
  m.uid = a[0].u64();
  m.created_gen = a[1].u32();
  m.parent_uid = a[2].u64();
  m.provenance.origin = static_cast<std::uint8_t>(a[3].u32(0, 1));
  m.provenance.phase = a[4].u32();
  return m;
}

}  // namespace

json teams_json(const Graph& g) {
  json teams = json::array();
  for (TeamId t : g.team_ids()) {
    const Team& T = g.team(t);
    json eps = json::array();
    for (const auto& e : T.episodes) eps.push_back({e.task, e.seed, number(e.episode_return), e.length});
    teams.push_back({{"id", t},
                     {"learners", T.learners},
                     {"meta", meta_json(T.meta)},
                     {"fitness", T.fitness ? number(*T.fitness) : json(nullptr)},
                     {"episodes", eps},
                     {"external", T.external}});
    // Runs with progress elites only, so other runs' files stay as they were.
    if (T.progress) teams.back()["progress"] = number(*T.progress);
    // Curriculum runs only, so other runs' files stay as they were.
    if (!T.task_scores.empty()) {
      json scores = json::array();
      for (const TaskScore& s : T.task_scores) scores.push_back({s.window, s.task, number(s.sum), s.count});
      teams.back()["task_scores"] = scores;
    }
  }
  return teams;
}

json learners_json(const Graph& g) {
  json learners = json::array();
  for (LearnerId l : g.learner_ids()) {
    const Learner& L = g.learner(l);
    json action;
    switch (L.action_type) {
      case ActionType::kAtomic:
        action = {{"atomic", L.atomic}};
        break;
      case ActionType::kTeam:
        action = {{"team", L.team}};
        break;
      case ActionType::kProgram:
        action = {{"program", program_json(L.action_program)}};
        break;
    }
    json j = {{"id", l}, {"meta", meta_json(L.meta)}, {"action", action}};
    j["bid"] = L.bid.instructions.empty() ? json::array() : program_json(L.bid);
    learners.push_back(j);
  }
  return learners;
}

namespace {

// The same arrays as text, in the layout of nlohmann's dump(1), which the files have always had:
// a non-empty array or object is "[\n" / "{\n", one element a line at one more space of indent
// (object keys in sorted order, as nlohmann's std::map keeps them), ",\n" between, "\n" and the
// closing bracket at the indent of the line it opened on; an empty one is "[]". `n` is that indent.
// Written straight into a string instead of building a document of one node per instruction field
// and dumping it: an evolved ViZDoom agent is millions of such fields, and its champion.json is
// written every generation (the document cost most of a quick-study generation's evolution time).
void pad(std::string& o, int n) { o.append(static_cast<std::size_t>(n), ' '); }

template <class T>
void put_int(std::string& o, T v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  o.append(buf, r.ptr);
}

// Doubles (and the strings "inf", "-inf", "nan" that stand for the others) as nlohmann writes them.
void put_number(std::string& o, double v) { o += number(v).dump(); }

// An array whose elements are written by put(k) for k < count, each on its own line.
template <class F>
void put_array(std::string& o, std::size_t count, int n, F&& put) {
  if (count == 0) {
    o += "[]";
    return;
  }
  o += "[\n";
  for (std::size_t k = 0; k < count; ++k) {
    if (k) o += ",\n";
    pad(o, n + 1);
    put(k);
  }
  o += '\n';
  pad(o, n);
  o += ']';
}

// An object's key on its own line: `open` is '{' for the first key, ',' after a value.
void put_key(std::string& o, char open, int n, const char* key) {
  o += open;
  o += '\n';
  pad(o, n + 1);
  o += '"';
  o += key;
  o += "\": ";
}
void first_key(std::string& o, int n, const char* key) { put_key(o, '{', n, key); }
void next_key(std::string& o, int n, const char* key) { put_key(o, ',', n, key); }
void close_object(std::string& o, int n) {
  o += '\n';
  pad(o, n);
  o += '}';
}

void put_program(std::string& o, const Program& p, int n) {
  put_array(o, p.instructions.size(), n, [&](std::size_t k) {
    const Instruction& i = p.instructions[k];
    const std::uint32_t v[4] = {static_cast<std::uint32_t>(i.mode), static_cast<std::uint32_t>(i.op),
                                static_cast<std::uint32_t>(i.dest), i.src};
    put_array(o, 4, n + 1, [&](std::size_t f) { put_int(o, v[f]); });
  });
}

// An episode record [task, seed, return, length] or a curriculum score [window, task, sum, count].
void put_record(std::string& o, int n, std::uint64_t a, std::uint64_t b, double c, std::uint64_t d) {
  put_array(o, 4, n, [&](std::size_t f) {
    if (f == 2) put_number(o, c);
    else put_int(o, f == 0 ? a : f == 1 ? b : d);
  });
}

void put_meta(std::string& o, const GenomeMeta& m, int n) {
  const std::uint64_t v[5] = {m.uid, m.created_gen, m.parent_uid, m.provenance.origin, m.provenance.phase};
  put_array(o, 5, n, [&](std::size_t f) { put_int(o, v[f]); });
}

}  // namespace

void append_teams_json(std::string& o, const Graph& g, int n) {
  const std::vector<TeamId> ids = g.team_ids();
  put_array(o, ids.size(), n, [&](std::size_t k) {
    const TeamId t = ids[k];
    const Team& T = g.team(t);
    const int m = n + 1;  // the team object's indent
    first_key(o, m, "episodes");
    put_array(o, T.episodes.size(), m + 1, [&](std::size_t e) {
      const auto& r = T.episodes[e];
      put_record(o, m + 2, r.task, r.seed, r.episode_return, r.length);
    });
    next_key(o, m, "external");
    o += T.external ? "true" : "false";
    next_key(o, m, "fitness");
    if (T.fitness) put_number(o, *T.fitness);
    else o += "null";
    next_key(o, m, "id");
    put_int(o, t);
    next_key(o, m, "learners");
    put_array(o, T.learners.size(), m + 1, [&](std::size_t l) { put_int(o, T.learners[l]); });
    next_key(o, m, "meta");
    put_meta(o, T.meta, m + 1);
    if (T.progress) {
      next_key(o, m, "progress");
      put_number(o, *T.progress);
    }
    if (!T.task_scores.empty()) {
      next_key(o, m, "task_scores");
      put_array(o, T.task_scores.size(), m + 1, [&](std::size_t e) {
        const TaskScore& sc = T.task_scores[e];
        put_record(o, m + 2, sc.window, sc.task, sc.sum, sc.count);
      });
    }
    close_object(o, m);
  });
}

void append_learners_json(std::string& o, const Graph& g, int n) {
  const std::vector<LearnerId> ids = g.learner_ids();
  put_array(o, ids.size(), n, [&](std::size_t k) {
    const LearnerId l = ids[k];
    const Learner& L = g.learner(l);
    const int m = n + 1;  // the learner object's indent
    first_key(o, m, "action");
    switch (L.action_type) {
      case ActionType::kAtomic:
        first_key(o, m + 1, "atomic");
        put_int(o, L.atomic);
        break;
      case ActionType::kTeam:
        first_key(o, m + 1, "team");
        put_int(o, L.team);
        break;
      case ActionType::kProgram:
        first_key(o, m + 1, "program");
        put_program(o, L.action_program, m + 2);
        break;
    }
    close_object(o, m + 1);
    next_key(o, m, "bid");
    put_program(o, L.bid, m + 1);
    next_key(o, m, "id");
    put_int(o, l);
    next_key(o, m, "meta");
    put_meta(o, L.meta, m + 1);
    close_object(o, m);
  });
}

std::string dump_with_graphs(json& doc, const std::vector<GraphSlot>& slots) {
  // Each slot's key holds a placeholder string while the rest is dumped; the placeholders are then
  // replaced by the arrays, at the indent of their line. A placeholder that occurs other than once
  // (a string of the document equal to it) falls back to the documents: the same text, slower.
  const auto placeholder = [](std::size_t k) { return fmt::format("\x01" "tpg-graph-slot-{}", k); };
  for (std::size_t k = 0; k < slots.size(); ++k) *slots[k].at = placeholder(k);
  const std::string text = doc.dump(1);
  struct Found {
    std::size_t at, slot, size;  // position in text, slot, length of the quoted placeholder
    bool operator<(const Found& b) const { return at < b.at; }
  };
  std::vector<Found> found;
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const std::string quoted = json(placeholder(k)).dump();
    const std::size_t at = text.find(quoted);
    if (at == std::string::npos || text.find(quoted, at + 1) != std::string::npos) {
      for (const GraphSlot& s : slots) *s.at = s.teams ? teams_json(*s.graph) : learners_json(*s.graph);
      return doc.dump(1) + "\n";
    }
    found.push_back({at, k, quoted.size()});
  }
  std::sort(found.begin(), found.end());
  std::string out;
  out.reserve(text.size());
  std::size_t from = 0;
  for (const auto& [at, k, size] : found) {
    out.append(text, from, at - from);
    const std::size_t line = text.rfind('\n', at);
    const std::size_t start = line == std::string::npos ? 0 : line + 1;
    const int n = static_cast<int>(text.find_first_not_of(' ', start) - start);
    if (slots[k].teams) append_teams_json(out, *slots[k].graph, n);
    else append_learners_json(out, *slots[k].graph, n);
    from = at + size;
  }
  out.append(text, from, std::string::npos);
  out += '\n';
  return out;
}

// `sbb`: an SBBr sub-population, whose learners never point at teams (act_atom = 1, section 5).
// `rules`: what the run's programs may hold (its op set and register counts).
void graph_from(const Field& doc, Graph& g, bool gp, bool sbb, const InstructionRules& rules) {
  const std::string& file = doc.file;
  g.set_gp(gp);
  const Field learners = doc.at("learners");
  const std::size_t nl = learners.array("an array of learners");
  for (std::size_t k = 0; k < nl; ++k) {
    const Field j = learners[k];
    const std::uint32_t id = j.at("id").u32(0, kMaxFileId - 1);
    Learner L;
    L.meta = meta_from(j.at("meta"));
    const Field bid = j.at("bid");
    if (bid.array("an array of instructions") > 0) L.bid = program_from(bid, rules, false);
    const Field a = j.at("action");
    // One kind of action: with two, which one the learner takes would depend on the reader.
    if (int{a.has("atomic")} + int{a.has("team")} + int{a.has("program")} > 1)
      a.fail(fmt::format("= {} holds more than one of \"atomic\", \"team\" and \"program\"; expected exactly one",
                         a.shown()));
    if (a.has("atomic")) {
      L.action_type = ActionType::kAtomic;
      L.atomic = a.at("atomic").i64(std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max());
    } else if (a.has("team")) {
      if (sbb)
        throw FileError(fmt::format("{}: field '{}' points learner {} at a team; an SBBr learner's action is atomic "
                                    "(act_atom = 1)",
                                    file, a.child("team"), id));
      L.action_type = ActionType::kTeam;
      L.team = a.at("team").u32(0, kMaxFileId - 1);
    } else if (a.has("program")) {
      L.action_type = ActionType::kProgram;
      L.action_program = program_from(a.at("program"), rules, true);
    } else {
      a.fail("must hold \"atomic\", \"team\" or \"program\"");
    }
    try {
      g.place_learner(id, std::move(L));
    } catch (const std::invalid_argument& e) {
      throw FileError(fmt::format("{}: field '{}': {}", file, j.child("id"), e.what()));
    }
  }
  const Field teams = doc.at("teams");
  const std::size_t nt = teams.array("an array of teams");
  for (std::size_t k = 0; k < nt; ++k) {
    const Field j = teams[k];
    const std::uint32_t id = j.at("id").u32(0, kMaxFileId - 1);
    Team T;
    const Field ls = j.at("learners");
    const std::size_t n = ls.array("an array of learner ids");
    // A GP agent is one action program: its "team" holds exactly one learner.
    if (gp && n != 1)
      ls.fail(
          fmt::format("holds {} learners; expected 1 (algorithm = \"gp\": an agent is a single action program)", n));
    for (std::size_t i = 0; i < n; ++i) {
      const LearnerId l = ls[i].u32(0, kMaxFileId - 1);
      if (!g.learner_alive(l))
        throw FileError(fmt::format("{}: field '{}[{}]': team {} holds unknown learner {}", file, ls.path, i, id, l));
      T.learners.push_back(l);
    }
    T.meta = meta_from(j.at("meta"));
    if (const Field fit = j.at("fitness"); !fit.v.is_null()) {
      T.fitness = fit.number();
      // Selection ranks teams by fitness: a NaN has no place in that order.
      if (std::isnan(*T.fitness)) fit.fail("= \"nan\" is not a fitness; expected a number, \"inf\"/\"-inf\" or null");
    }
    const Field eps = j.at("episodes");
    const std::size_t ne = eps.array("an array of [task, seed, return, length]");
    for (std::size_t i = 0; i < ne; ++i) {
      const Field e = eps[i];
      e.array("an episode [task, seed, return, length]", 4);
      T.episodes.push_back(EpisodeRecord{e[0].u32(), e[1].u64(), e[2].number(), e[3].u32()});
    }
    T.external = j.at("external").boolean();
    if (j.has("progress")) T.progress = j.at("progress").number();
    if (j.has("task_scores")) {
      const Field ts = j.at("task_scores");
      const std::size_t n_ts = ts.array("an array of [window, task, sum, count]");
      for (std::size_t i = 0; i < n_ts; ++i) {
        const Field e = ts[i];
        e.array("a task score [window, task, sum, count]", 4);
        TaskScore s{e[0].u32(), e[1].u32(0, CurriculumConfig::kMaxTasks - 1), e[2].number(), e[3].u32()};
        if (i > 0 && s.window <= T.task_scores.back().window)
          e.fail(fmt::format("has window {} after window {}; expected windows in increasing order", s.window,
                             T.task_scores.back().window));
        T.task_scores.push_back(s);
      }
    }
    try {
      g.place_team(id, std::move(T));
    } catch (const std::invalid_argument& e) {
      throw FileError(fmt::format("{}: field '{}': {}", file, j.child("id"), e.what()));
    }
  }
  for (LearnerId l : g.learner_ids()) {
    const Learner& L = g.learner(l);
    if (L.action_type == ActionType::kTeam && !g.team_alive(L.team))
      throw FileError(fmt::format("{}: learner {} points at unknown team {}", file, l, L.team));
  }
  g.rebuild_counts();
  const std::string bad = g.check_invariants();
  if (!bad.empty()) throw FileError(file + ": inconsistent graph: " + bad);
}

json parse_json(const std::string& text, const std::string& file, const char* format, int version) {
  json doc = parse_json_text(text, file);
  if (!doc.is_object() || !doc.contains("format") || doc["format"] != format)
    throw FileError(fmt::format("{}: not a {} file (field \"format\" must be \"{}\")", file, format, format));
  const Field root{doc, file, ""};
  const Field v = root.at("version");
  if (!v.v.is_number_integer() || v.v != version)
    throw FileError(fmt::format("{}: {} version {} is not supported (this build reads version {})", file, format,
                                v.shown(), version));
  return doc;
}

json action_space_json(const ActionSpace& a) {
  switch (a.kind) {
    case SpaceKind::kBox:
      return {{"kind", "box"}, {"dim", a.dim}, {"low", a.low}, {"high", a.high}};
    case SpaceKind::kDiscrete:
      return {{"kind", "discrete"}, {"n", a.n}};
    case SpaceKind::kMultiButton:
      return {{"kind", "multi_button"}, {"buttons", a.dim}};
  }
  return {};
}

// Every learner's action must be one the run's action kind and the environment allow, or playing the
// agent would read an action program that is not there or step the env with an illegal action.
void check_actions(const Graph& g, const RunConfig& config, const EnvInfo& env, const std::string& file) {
  const bool programs = config.algorithm == Algorithm::kGp || config.action == ActionKind::kProgram;
  for (LearnerId l : g.learner_ids()) {
    const Learner& L = g.learner(l);
    if (L.action_type == ActionType::kProgram && !programs)
      throw FileError(
          fmt::format("{}: learner {} has an action program, but the run uses action = \"discrete\"", file, l));
    if (L.action_type == ActionType::kAtomic) {
      if (programs)
        throw FileError(fmt::format("{}: learner {} has an atomic action, but the run uses action programs", file, l));
      if (L.atomic < 0 || L.atomic >= env.action.n)
        throw FileError(fmt::format("{}: learner {} has atomic action {}, outside {}'s {}", file, l, L.atomic,
                                    config.env.id, env.action.describe()));
    }
  }
}

// Task ids in task scores and episode records index the config's tasks (a run without a curriculum
// has task 0 only).
void check_task_ids(const Graph& g, const RunConfig& config, const std::string& file) {
  const std::size_t tasks = std::max<std::size_t>(1, config.curriculum.tasks.size());
  for (TeamId t : g.team_ids()) {
    const Team& T = g.team(t);
    for (const TaskScore& s : T.task_scores)
      if (s.task >= tasks)
        throw FileError(fmt::format("{}: team {} has a task score of task {}, but the config has {} task(s)", file, t,
                                    s.task, tasks));
    for (const EpisodeRecord& e : T.episodes)
      if (e.task >= tasks)
        throw FileError(fmt::format("{}: team {} has an episode of task {}, but the config has {} task(s)", file, t,
                                    e.task, tasks));
  }
}
RunConfig embedded_config(const Field& doc) {
  const Field t = doc.at("config_toml");
  const std::string text = t.string();
  if (text.empty()) throw FileError(fmt::format("{}: config_toml is empty; expected the run's config", doc.file));
  if (text.size() > kMaxConfigBytes)
    t.fail(fmt::format("holds {} bytes; expected a config of at most {} bytes", text.size(), kMaxConfigBytes));
  try {
    RunConfig c = parse_config(text, doc.file + " (config_toml)", ConfigOrigin::kRecorded);
    check_env_params(c, doc.file + " (config_toml)");
    return c;
  } catch (const ConfigError& e) {
    throw FileError(e.what());
  }
}

// A run with action programs needs a register per action dimension (the first |A| registers are the
// action): with fewer, playing the agent reads past its registers. make_variation_context refuses the
// same config for training; here it is refused on load, for every command that plays a file.
void check_action_registers(const RunConfig& c, const EnvInfo& env, const std::string& where) {
  if (c.algorithm != Algorithm::kGp && c.action != ActionKind::kProgram) return;
  const std::size_t outputs = env.action.kind == SpaceKind::kDiscrete ? 1 : env.action.dim;
  if (c.evo.actProg_regs < outputs)
    throw FileError(fmt::format("{} = {} is smaller than the action size of {} ({}, {} values); expected "
                                "actProg_regs >= {} (an action program's first |A| registers are its action)",
                                where, c.evo.actProg_regs, c.env.id, env.action.describe(), outputs, outputs));
}

// The largest uid of the population's teams and learners (0 for an empty one).
std::uint64_t largest_uid(const Graph& g) {
  std::uint64_t top = 0;
  for (TeamId t : g.team_ids()) top = std::max(top, g.team(t).meta.uid);
  for (LearnerId l : g.learner_ids()) top = std::max(top, g.learner(l).meta.uid);
  return top;
}

// uid_counter is the last uid given out (Graph::next_uid returns ++uid_counter): at least every uid of
// the population, or the next genome would repeat one, and below the top of its range, or it would
// wrap to 0.
std::uint64_t uid_counter_from(const Field& f, const Graph& g) {
  const std::uint64_t counter = f.u64(), top = largest_uid(g);
  const std::uint64_t hi = std::numeric_limits<std::uint64_t>::max() - 1;
  if (counter < top || counter > hi)
    f.out_of_range(fmt::format("an integer in [{}, {}] (the last uid given out: at least the largest uid of its "
                               "population, {}, and below the top of the range)",
                               top, hi, top));
  return counter;
}
}  // namespace tpg::file_detail

namespace tpg {

Graph extract_agent(const Graph& g, TeamId root) {
  std::vector<TeamId> teams;
  std::vector<LearnerId> learners;
  reachable(g, root, teams, learners);
  Graph out;
  out.set_gp(g.gp());
  for (LearnerId l : learners) out.place_learner(l, g.learner(l));
  for (TeamId t : teams) out.place_team(t, g.team(t));
  out.rebuild_counts();
  out.set_uid_counter(g.uid_counter());
  return out;
}

void compile_all(Graph& g, const RunConfig& config, const EnvInfo& env) {
  const std::uint32_t inputs = static_cast<std::uint32_t>(env.observation.dim);
  const std::uint32_t outputs =
      static_cast<std::uint32_t>(env.action.kind == SpaceKind::kDiscrete ? 1 : env.action.dim);
  const std::uint32_t cells = config.memory.on() ? config.memory.columns * config.evo.prog_regs : 0;
  const ProgramShape bid{inputs, config.evo.prog_regs, 1, config.registers, cells};
  const ProgramShape act{inputs, config.evo.actProg_regs, outputs, config.registers, cells};
  for (LearnerId l : g.learner_ids()) {
    Learner& L = g.learner(l);
    if (!L.bid.instructions.empty()) compile(L.bid, bid);
    if (L.action_type == ActionType::kProgram) compile(L.action_program, act);
  }
}

}  // namespace tpg
