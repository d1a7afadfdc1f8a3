// Agent files, checkpoints, memory snapshots and the file primitives (atomic writes, bounded reads).
// nlohmann/json stays in the library's .cpp files (json_field.hpp), out of its public headers.
// Over 600 lines: agent files and checkpoints share the graph reader and every check of its fields
// against config_toml (issue 31); the next split is one file per format over a shared graph reader.
#include "tpg/io/files.hpp"

#include "json_field.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>

#include "tpg/core/mutation.hpp"

namespace tpg {
namespace {

using json_io::Field;
using json_io::first_non_utf8;
using json_io::json;
using json_io::number;
using json_io::parse_json_text;
using json_io::plain;

json program_json(const Program& p) {
  json a = json::array();
  for (const Instruction& i : p.instructions)
    a.push_back({static_cast<int>(i.mode), static_cast<int>(i.op), static_cast<int>(i.dest), i.src});
  return a;
}

// What an instruction of this file's run (its config_toml) may hold: an op of the run's op set and a
// dest register of its program. Compiling reduces src modulo its range by design (instruction.hpp),
// but a dest or an op the run could not have made is a corrupt file, not something to wrap.
struct InstructionRules {
  std::uint32_t prog_regs = 0;     ///< bid programs' registers
  std::uint32_t actProg_regs = 0;  ///< action programs' registers
  std::uint32_t ops = 0;           ///< bit k: op k is in the run's op set
  bool memory = false;             ///< the run has the indexed memory (read / write can run)
  std::string allowed;             ///< the op set for messages: "0 (add), 1 (sub), ..."
};

InstructionRules instruction_rules(const RunConfig& c) {
  InstructionRules r{c.evo.prog_regs, c.evo.actProg_regs, 0, c.memory.on(), ""};
  for (const std::string& name : c.ops)
    if (const auto op = op_from_name(name)) {
      r.ops |= 1u << static_cast<unsigned>(*op);
      r.allowed += fmt::format("{}{} ({})", r.allowed.empty() ? "" : ", ", static_cast<unsigned>(*op), name);
    }
  return r;
}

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

// The checkpoint's `rng.scheme`: every draw comes from a numpy PCG64 stream keyed by (seed, purpose,
// generation, index).
constexpr const char* kRngScheme = "numpy-pcg64-seedsequence-keyed-v1";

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

// Writes all of `text` to `fd`, retrying short writes and EINTR; 0 or the errno of the failure.
int write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  bool created = false;
  // On any failure the temporary file is removed (when this call created it) and the target is left
  // as it was.
  auto fail = [&](const std::string& what, int err) {
    if (created) ::unlink(tmp.c_str());
    throw FileError(fmt::format("cannot write {}: {}{}", path.string(), what, err ? ": " + std::string(std::strerror(err)) : ""));
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail("it is a directory", 0);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create " + tmp.string(), errno);
  created = true;
  if (const int err = write_all(fd, text); err != 0) {
    ::close(fd);
    fail("writing " + tmp.string(), err);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail("fsync of " + tmp.string(), err);
  }
  if (::close(fd) != 0) fail("closing " + tmp.string(), errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("renaming " + tmp.string() + " over it", errno);
  created = false;
  sync_directory_of(path);
}

void sync_directory_of(const std::filesystem::path& path) {
  // The rename is durable only once the directory entry is: fsync the folder too. Filesystems that
  // cannot fsync a directory (EINVAL) are left alone; a real I/O error is reported.
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err == EIO) throw FileError(fmt::format("cannot write {}: fsync of {}: {}", path.string(), dir.string(), std::strerror(err)));
}

void append_file_synced(const std::filesystem::path& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw FileError(fmt::format("cannot append to {}: {}", path.string(), std::strerror(errno)));
  if (const int err = write_all(fd, text); err != 0) {
    ::close(fd);
    throw FileError(fmt::format("cannot append to {}: {}", path.string(), std::strerror(err)));
  }
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw FileError(fmt::format("cannot append to {}: fsync: {}", path.string(), std::strerror(err)));
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  namespace fs = std::filesystem;
  if (a.empty() || b.empty()) return false;
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec) && !ec;
  const fs::path ca = fs::weakly_canonical(a, ec);
  if (ec) return false;
  const fs::path cb = fs::weakly_canonical(b, ec);
  return !ec && ca == cb;
}

std::string read_file(const std::filesystem::path& path, std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw FileError(fmt::format("{}: cannot open ({})", path.string(), std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw FileError(fmt::format("{}: cannot read: it is a directory, not a file", path.string()));
  }
  // Read at most max_bytes + 1 whatever the file claims to be (/dev/zero, a FIFO, a growing file).
  std::string out;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw FileError(fmt::format("{}: cannot read ({})", path.string(), std::strerror(err)));
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    if (out.size() > max_bytes) {
      ::close(fd);
      throw FileError(fmt::format("{}: larger than the limit of {} bytes for this kind of file", path.string(), max_bytes));
    }
  }
  ::close(fd);
  return out;
}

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

namespace {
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

// What the agent sees beyond the environment's own observation, in the order the values are appended.
// Informative (config_toml is what a reader builds the environment from), and checked against it.
json observation_wrappers_json(const EnvSpec& spec) {
  json w = json::array();
  if (spec.periodic_inputs != PeriodicInputs::kNone)
    w.push_back({{"name", "periodic_inputs"},
                 {"form", std::string(to_string(spec.periodic_inputs))},
                 {"values", kPeriodicInputCount}});
  return w;
}

// The agent file's informative `env.params`: numbers, or the text of a named parameter ("physics").
json env_params_json(const RunConfig& c) {
  json params = json::object();
  for (const auto& [k, v] : c.env.params)
    params[k] = is_named_env_param(k) ? json(env_param_text(k, v)) : json(number(v));
  return params;
}

// The agent file's informative `memory`: the training memory (tpg-semantics.md section 7), null without one.
json memory_json(const RunConfig& c) {
  if (!c.memory.on()) return nullptr;
  const MemoryConfig& m = c.memory;
  return {{"scope", to_string(m.scope)},
          {"columns", m.columns},
          {"rows", c.evo.prog_regs},
          {"write", to_string(m.write)},
          {"profile", to_string(m.profile)},
          {"alpha", number(m.alpha)},
          {"beta", number(m.beta)},
          {"chains", m.chains},
          {"eval_start", "cold"}};
}

// A curriculum's task ids in the config's order (the agent file's informative `tasks`).
json task_ids_json(const RunConfig& c) {
  json ids = json::array();
  for (const EnvSpec& t : c.curriculum.tasks) ids.push_back(t.id);
  return ids;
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
}  // namespace

std::string agent_file_json(const AgentFile& f, const EnvInfo& env) {
  json doc;
  doc["format"] = "tpg-agent";
  doc["version"] = kChampionFormatVersion;
  doc["code_version"] = f.code_version;
  doc["generation"] = f.generation;
  doc["env"] = {{"id", f.config.env.id},
                {"params", env_params_json(f.config)},
                {"observation_dim", env.observation.dim},
                {"observation_wrappers", observation_wrappers_json(f.config.env)},
                {"action_space", action_space_json(env.action)},
                {"max_episode_steps", env.max_episode_steps},
                {"frames", f.config.frames}};
  // A curriculum agent (thesis 4.3): the tasks it was trained on, in the config's order (informative:
  // config_toml is what a reader builds them from, and they are checked against it).
  if (f.config.curriculum.on()) doc["tasks"] = task_ids_json(f.config);
  doc["algorithm"] = to_string(f.config.algorithm);
  doc["action"] = to_string(f.config.action);
  doc["ops"] = f.config.ops;
  doc["registers"] = to_string(f.config.registers);
  doc["prog_regs"] = f.config.evo.prog_regs;
  doc["actProg_regs"] = f.config.evo.actProg_regs;
  // The memory the agent was trained with (tpg-semantics.md section 7; null without one). `tpg eval`
  // plays it from a cold (all-zero) memory unless given a snapshot.
  doc["memory"] = memory_json(f.config);
  doc["config_toml"] = to_toml(f.config);
  doc["root"] = f.root;
  doc["teams"] = teams_json(f.graph);
  doc["learners"] = learners_json(f.graph);
  return doc.dump(1) + "\n";
}

namespace {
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

// An agent file's top-level fields restate its config_toml (what the agent is built from) and its
// environment: each must be what agent_file_json derives from them, compared as written (the same
// JSON text), so that a field that says otherwise cannot mislead whoever reads the file.
void check_restated(const Field& f, const json& expected, std::string_view source) {
  if (f.v.dump() != expected.dump())
    f.fail(fmt::format("= {} disagrees with {}", f.shown(), source));
}

// The env.params an agent file restates. A file written before a named parameter existed
// (BipedalWalker's physics) has it in neither config_toml nor env.params; parse_config filled in the
// value such files were made under (ConfigOrigin::kRecorded), which env.params may then leave out.
json restated_env_params(const RunConfig& c, const Field& params) {
  json expected = env_params_json(c);
  EnvSpec legacy{c.env.id, {}};
  fill_env_param_defaults(legacy, true);
  for (const auto& [k, v] : legacy.params)
    if (!params.has(k) && c.env.params.count(k) && c.env.params.at(k) == v) expected.erase(k);
  return expected;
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
}  // namespace

AgentFile parse_agent_file(const std::string& text, const std::string& file) {
  const json doc = parse_json(text, file, "tpg-agent", kChampionFormatVersion);
  const Field d{doc, file, ""};
  AgentFile f;
  f.config = embedded_config(d);
  f.code_version = d.at("code_version").string();
  f.generation = d.at("generation").u32();
  const Field root = d.at("root");
  f.root = root.u32(0, kMaxFileId - 1);
  const Field env_field = d.at("env");
  const Field id = env_field.at("id");
  if (id.string() != f.config.env.id)
    id.fail(fmt::format("= {} disagrees with config_toml (env = \"{}\")", id.shown(), f.config.env.id));
  const Field wrappers = env_field.at("observation_wrappers");
  if (wrappers.v != observation_wrappers_json(f.config.env))
    wrappers.fail(fmt::format("= {} disagrees with config_toml (periodic_inputs = \"{}\")", wrappers.shown(),
                              to_string(f.config.env.periodic_inputs)));
  if (f.config.curriculum.on() || d.has("tasks")) {
    const json ids = task_ids_json(f.config);
    const Field tasks = d.at("tasks");
    if (tasks.v != ids) tasks.fail(fmt::format("= {} disagrees with config_toml (tasks {})", tasks.shown(), ids.dump()));
  }
  const RunConfig& c = f.config;
  // Fields named as the config's keys: "= 4 disagrees with config_toml (prog_regs = 8)".
  for (const auto& [key, value] :
       {std::pair<const char*, json>{"algorithm", to_string(c.algorithm)}, {"action", to_string(c.action)},
        {"ops", c.ops}, {"registers", to_string(c.registers)}, {"prog_regs", c.evo.prog_regs},
        {"actProg_regs", c.evo.actProg_regs}})
    check_restated(d.at(key), value, fmt::format("config_toml ({} = {})", key, value.dump()));
  check_restated(d.at("memory"), memory_json(c),
                 c.memory.on() ? fmt::format("config_toml (expected {})", memory_json(c).dump())
                               : std::string("config_toml (memory_scope = \"off\"; expected null)"));
  check_restated(env_field.at("frames"), c.frames, fmt::format("config_toml (frames = {})", c.frames));
  const json params = restated_env_params(c, env_field.at("params"));
  check_restated(env_field.at("params"), params, fmt::format("config_toml (env_params: expected {})", params.dump()));
  // Before the programs are read: with too few action registers every action program would be refused
  // for its dest registers, which would hide the cause.
  const EnvInfo env = env_info(f.config.env);
  check_action_registers(c, env, file + ": field 'actProg_regs'");
  graph_from(d, f.graph, f.config.algorithm == Algorithm::kGp, false, instruction_rules(f.config));
  check_task_ids(f.graph, f.config, file);
  if (!f.graph.is_root(f.root)) root.fail(fmt::format("= {} is not a root team of the file", f.root));
  const Field dim = env_field.at("observation_dim");
  if (dim.integer(0, std::numeric_limits<std::uint64_t>::max()) != env.observation.dim)
    dim.fail(fmt::format("= {} does not match {} ({})", dim.shown(), f.config.env.id, env.observation.dim));
  check_restated(env_field.at("action_space"), action_space_json(env.action),
                 fmt::format("{} (expected {})", c.env.id, action_space_json(env.action).dump()));
  // A Python environment's time limit is the object's own (given with env= when the agent is loaded,
  // and a file of an older module recorded `frames` where the env had none): it is not the file's to
  // restate. A built-in environment's is fixed by its id.
  if (!is_external_env_id(c.env.id))
    check_restated(env_field.at("max_episode_steps"), env.max_episode_steps,
                   fmt::format("{} (max_episode_steps = {})", c.env.id, env.max_episode_steps));
  else
    env_field.at("max_episode_steps").u32(1, std::numeric_limits<std::uint32_t>::max());
  check_actions(f.graph, f.config, env, file);
  compile_all(f.graph, f.config, env);
  return f;
}

AgentFile read_agent_file(const std::filesystem::path& path) {
  return parse_agent_file(read_file(path, kMaxJsonFileBytes), path.string());
}

namespace {
// Indexed-memory chains (checkpoints, memory snapshots): each chain's cells, column by column.
json chains_json(const std::vector<std::vector<double>>& chains) {
  json cs = json::array();
  for (const auto& cells : chains) {
    json v = json::array();
    for (double x : cells) v.push_back(number(x));
    cs.push_back(std::move(v));
  }
  return cs;
}

// `count` chains (0: any number >= 1) of columns x rows numbers each.
std::vector<std::vector<double>> chains_from(const Field& a, std::size_t count, std::uint32_t columns,
                                             std::uint32_t rows) {
  const std::size_t cells = std::size_t{columns} * rows;
  const std::size_t n =
      count ? a.array(fmt::format("an array of {} memories", count), count) : a.array("a non-empty array of memories");
  if (n == 0) a.wrong_type("a non-empty array of memories");
  std::vector<std::vector<double>> chains;
  for (std::size_t k = 0; k < n; ++k) {
    const Field c = a[k];
    c.array(fmt::format("an array of {} x {} = {} numbers", columns, rows, cells), cells);
    std::vector<double> v;
    v.reserve(cells);
    for (std::size_t i = 0; i < cells; ++i) v.push_back(c[i].number());
    chains.push_back(std::move(v));
  }
  return chains;
}
}  // namespace

std::string memory_snapshot_json(std::uint32_t columns, std::uint32_t rows,
                                 const std::vector<std::vector<double>>& chains) {
  json doc;
  doc["format"] = "tpg-memory";
  doc["version"] = 1;
  doc["columns"] = columns;
  doc["rows"] = rows;
  doc["chains"] = chains_json(chains);
  return doc.dump() + "\n";
}

std::vector<std::vector<double>> read_memory_snapshot(const std::filesystem::path& path, std::uint32_t columns,
                                                      std::uint32_t rows) {
  const std::string file = path.string();
  const json doc = parse_json(read_file(path, kMaxJsonFileBytes), file, "tpg-memory", 1);
  const Field d{doc, file, ""};
  const std::uint32_t c = d.at("columns").u32(), r = d.at("rows").u32();
  if (c != columns || r != rows)
    throw FileError(fmt::format("{}: a {} x {} memory, but the agent's memory is {} columns x {} rows", file, c, r,
                                columns, rows));
  return chains_from(d.at("chains"), 0, columns, rows);
}

std::string checkpoint_json(const CheckpointData& c) {
  json doc;
  doc["format"] = "tpg-checkpoint";
  doc["version"] = kCheckpointFormatVersion;
  doc["code_version"] = c.code_version;
  doc["config_toml"] = to_toml(c.config);
  doc["generation"] = c.generation;
  doc["best_ever"] = number(c.best_ever);
  doc["stall"] = c.stall;
  doc["hitchhikers_removed"] = c.hitchhikers_removed;
  doc["uid_counter"] = c.graph.uid_counter();
  // Every random draw comes from a stream keyed by (seed, purpose, generation, index), so the only
  // RNG state a run carries between generations is its seed; recorded here for the reader.
  doc["rng"] = {{"scheme", kRngScheme}, {"run_seed", c.config.seed}};
  doc["tpg_generations"] = c.tpg_generations;
  // Runs with a step budget only (what the budget counts), so other runs' files stay as they were.
  if (c.config.saving.max_env_steps != 0 || c.config.restart.on()) doc["env_steps"] = c.env_steps;
  if (c.config.restart.on()) {
    doc["restarts"] = c.restarts;
    doc["restart_from"] = c.restart_from;
  }
  doc["sbb"] = {{"phase", c.sbb.phase},
                {"active", c.sbb.active},
                {"generation", c.sbb.generation},
                {"best", number(c.sbb.best)},
                {"stall", c.sbb.stall},
                {"champion", c.sbb.champion == kNoId ? json(nullptr) : json(c.sbb.champion)},
                {"uid_counter", c.sbb.population.uid_counter()},
                {"teams", teams_json(c.sbb.population)},
                {"learners", learners_json(c.sbb.population)}};
  doc["teams"] = teams_json(c.graph);
  doc["learners"] = learners_json(c.graph);
  if (c.config.memory.scope == MemoryScope::kPopulation) doc["memory_chains"] = chains_json(c.memory_chains);
  return doc.dump(1) + "\n";
}

CheckpointData parse_checkpoint(const std::string& text, const std::string& file) {
  const json doc = parse_json(text, file, "tpg-checkpoint", kCheckpointFormatVersion);
  const Field d{doc, file, ""};
  CheckpointData c;
  c.config = embedded_config(d);
  const EvolutionParams& p = c.config.evo;
  c.code_version = d.at("code_version").string();
  // `generation` is the next one to run: at most G (a finished run), never past it.
  c.generation = d.at("generation").u32(0, p.G);
  const Field best_ever = d.at("best_ever");
  c.best_ever = best_ever.number();
  if (std::isnan(c.best_ever))
    best_ever.fail("= \"nan\" is not a fitness; expected a number (\"-inf\" before the first generation)");
  c.stall = d.at("stall").u32(0, c.generation);
  c.hitchhikers_removed = d.at("hitchhikers_removed").u64();
  const EnvInfo env = env_info(c.config.env);
  check_action_registers(c.config, env, file + " (config_toml): key 'actProg_regs'");
  const InstructionRules rules = instruction_rules(c.config);
  graph_from(d, c.graph, c.config.algorithm == Algorithm::kGp, false, rules);
  c.graph.set_uid_counter(uid_counter_from(d.at("uid_counter"), c.graph));
  // Every draw comes from a stream keyed by the run's seed (checkpoint_json): a checkpoint of another
  // scheme or seed would not continue its run.
  const Field rng = d.at("rng");
  const Field scheme = rng.at("scheme");
  if (scheme.string() != kRngScheme)
    scheme.fail(fmt::format("= {} is not an RNG scheme this build knows; expected \"{}\"", scheme.shown(), kRngScheme));
  const Field run_seed = rng.at("run_seed");
  if (run_seed.u64() != c.config.seed)
    run_seed.fail(fmt::format("= {} disagrees with config_toml (seed = {})", run_seed.shown(), c.config.seed));
  c.tpg_generations = d.at("tpg_generations").u32(0, c.generation);
  if (c.config.saving.max_env_steps != 0 || c.config.restart.on()) c.env_steps = d.at("env_steps").u64();
  if (c.config.restart.on()) {
    c.restarts = d.at("restarts").u32(0, c.generation);
    c.restart_from = d.at("restart_from").u64();
    if (c.restart_from > c.env_steps) d.at("restart_from").fail("is more than env_steps (the steps played so far)");
  }
  const Field sbb = d.at("sbb");
  c.sbb.phase = sbb.at("phase").u32(0, c.generation);
  c.sbb.active = sbb.at("active").boolean();
  c.sbb.generation = sbb.at("generation").u32(0, p.G_sbb);
  const Field sbb_best = sbb.at("best");
  c.sbb.best = sbb_best.number();
  if (std::isnan(c.sbb.best))
    sbb_best.fail("= \"nan\" is not a fitness; expected a number (\"-inf\" before the phase's first generation)");
  c.sbb.stall = sbb.at("stall").u32(0, c.sbb.generation);
  const Field champion = sbb.at("champion");
  c.sbb.champion = champion.v.is_null() ? kNoId : champion.u32(0, kMaxFileId - 1);
  graph_from(sbb, c.sbb.population, false, true, rules);
  c.sbb.population.set_uid_counter(uid_counter_from(sbb.at("uid_counter"), c.sbb.population));
  if (c.sbb.active && p.G_sbb == 0)
    sbb.at("active").fail("is true but the config has G_sbb = 0 (no SBBr phases)");
  if (c.sbb.active && c.sbb.phase == 0) sbb.at("active").fail("is true but sbb.phase is 0 (no phase has started)");
  // The phase champion exists only while its phase runs (Trainer::end_phase clears it), and the TPG
  // population does not change during a phase, so it is still one of its roots.
  if (c.sbb.champion != kNoId && !c.sbb.active)
    champion.fail(fmt::format("= {} but no SBBr phase is active (sbb.active = false); expected null",
                              c.sbb.champion));
  if (c.sbb.champion != kNoId && !c.graph.is_root(c.sbb.champion))
    champion.fail(fmt::format("= {} is not a root team of the population", c.sbb.champion));
  // Selection draws parents among the roots: a population without one cannot evolve.
  if (c.graph.num_roots() == 0)
    d.at("teams").fail(fmt::format("holds no root team; expected a population of {} roots (N)", p.N));
  if (c.sbb.active && c.sbb.population.num_roots() == 0)
    sbb.at("teams").fail(fmt::format("holds no root team while a phase is active; expected {} roots (N)", p.N));
  if (c.config.memory.scope == MemoryScope::kPopulation)
    c.memory_chains = chains_from(d.at("memory_chains"), c.config.memory.chains, c.config.memory.columns,
                                  c.config.evo.prog_regs);
  check_task_ids(c.graph, c.config, file);
  check_actions(c.graph, c.config, env, file);
  compile_all(c.graph, c.config, env);
  check_actions(c.sbb.population, c.config, env, file + " (sbb)");
  compile_all(c.sbb.population, c.config, env);
  return c;
}

CheckpointData read_checkpoint(const std::filesystem::path& path) {
  return parse_checkpoint(read_file(path, kMaxJsonFileBytes), path.string());
}

}  // namespace tpg
