// The only translation unit (with apps/main.cpp) that includes nlohmann/json: keep it that way.
#include "tpg/io/files.hpp"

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

using nlohmann::json;

// A JSON value and where it sits in its file, so that every message names the file and the field
// ("checkpoint.json: field 'teams[3].id' = -1 is out of range; ...") instead of nlohmann's own text.
// Integers are read only from JSON integers and range-checked before any cast: a float such as
// 4294967296.0 or 1.1e74 where an integer belongs is refused, never converted.
struct Field {
  const json& v;
  const std::string& file;
  std::string path;

  [[noreturn]] void fail(std::string_view what) const {
    throw FileError(fmt::format("{}: field '{}' {}", file, path, what));
  }
  std::string shown() const {
    std::string s = v.dump();
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
  }
  [[noreturn]] void wrong_type(std::string_view expect) const {
    fail(fmt::format("= {} has the wrong type; expected {}", shown(), expect));
  }
  [[noreturn]] void out_of_range(std::string_view expect) const {
    fail(fmt::format("= {} is out of range; expected {}", shown(), expect));
  }
  std::string child(std::string_view key) const { return path.empty() ? std::string(key) : path + "." + std::string(key); }

  bool has(std::string_view key) const { return v.is_object() && v.contains(key); }
  Field at(std::string_view key) const {
    if (!v.is_object()) wrong_type("an object");
    const auto it = v.find(key);
    if (it == v.end()) throw FileError(fmt::format("{}: field '{}' is missing", file, child(key)));
    return {*it, file, child(key)};
  }
  Field operator[](std::size_t i) const { return {v[i], file, fmt::format("{}[{}]", path, i)}; }
  /// The array's elements; `n` (if set) is the exact size required.
  std::size_t array(std::string_view expect, std::optional<std::size_t> n = std::nullopt) const {
    if (!v.is_array() || (n && v.size() != *n)) wrong_type(expect);
    return v.size();
  }
  std::uint64_t integer(std::uint64_t lo, std::uint64_t hi) const {
    const std::string expect = fmt::format("an integer in [{}, {}]", lo, hi);
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      if (u < lo || u > hi) out_of_range(expect);
      return u;
    }
    if (v.is_number_integer()) out_of_range(expect);  // nlohmann stores only negative values as signed
    wrong_type(expect);
  }
  std::uint32_t u32(std::uint32_t lo = 0, std::uint32_t hi = std::numeric_limits<std::uint32_t>::max()) const {
    return static_cast<std::uint32_t>(integer(lo, hi));
  }
  std::uint64_t u64() const { return integer(0, std::numeric_limits<std::uint64_t>::max()); }
  std::int64_t i64(std::int64_t lo, std::int64_t hi) const {
    const std::string expect = fmt::format("an integer in [{}, {}]", lo, hi);
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      if (hi < 0 || u > static_cast<std::uint64_t>(hi)) out_of_range(expect);
      return static_cast<std::int64_t>(u);
    }
    if (v.is_number_integer()) {
      const auto i = v.get<std::int64_t>();
      if (i < lo || i > hi) out_of_range(expect);
      return i;
    }
    wrong_type(expect);
  }
  bool boolean() const {
    if (!v.is_boolean()) wrong_type("true or false");
    return v.get<bool>();
  }
  std::string string() const {
    if (!v.is_string()) wrong_type("a string");
    return v.get<std::string>();
  }
  // JSON has no infinities: non-finite values are the strings "inf", "-inf", "nan".
  double number() const {
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) {
      const std::string& s = v.get_ref<const std::string&>();
      if (s == "inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
      if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    }
    wrong_type("a number or \"inf\"/\"-inf\"/\"nan\"");
  }
};

// nlohmann's messages start with "[json.exception.parse_error.101] "; the rest is worth showing. Its
// "last read: '...'" quotes the file's bytes: anything outside printable ASCII is shown as \xNN, so a
// message is always valid UTF-8 (Python turns a what() that is not into an empty RuntimeError).
std::string plain(const json::exception& e) {
  std::string s = e.what();
  if (s.rfind("[json.exception.", 0) == 0 && s.find("] ") != std::string::npos) s = s.substr(s.find("] ") + 2);
  std::string out;
  for (const char ch : s) {
    const auto b = static_cast<unsigned char>(ch);
    if (b >= 0x20 && b < 0x7f)
      out += ch;
    else
      out += fmt::format("\\x{:02X}", b);
  }
  return out;
}

// The offset of the first byte that does not belong to a well-formed UTF-8 sequence (RFC 3629: no
// overlong forms, no surrogates, nothing above U+10FFFF), or npos.
std::size_t first_non_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    if (b < 0x80) {
      ++i;
      continue;
    }
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (b >= 0xC2 && b <= 0xDF) {
      n = 1;
    } else if (b >= 0xE0 && b <= 0xEF) {
      n = 2;
      if (b == 0xE0) lo = 0xA0;
      if (b == 0xED) hi = 0x9F;
    } else if (b >= 0xF0 && b <= 0xF4) {
      n = 3;
      if (b == 0xF0) lo = 0x90;
      if (b == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    for (std::size_t k = 1; k <= n; ++k) {
      if (i + k >= s.size()) return i;
      const auto c = static_cast<unsigned char>(s[i + k]);
      if (k == 1 ? (c < lo || c > hi) : (c < 0x80 || c > 0xBF)) return i;
    }
    i += n + 1;
  }
  return std::string_view::npos;
}

// JSON has no infinities: non-finite values are written as the strings "inf", "-inf", "nan".
json number(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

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

// Deeper nesting than any tpg file has is refused while parsing (nlohmann's dump and the checks here
// recurse, and a file of a million '[' must not exhaust the stack).
constexpr int kMaxJsonDepth = 32;

// nlohmann's DOM parser with the nesting checked at every value, key and container start, as a parse
// callback would (`open` is the callback's depth). Not a callback: nlohmann's callback parser rescans
// the enclosing array at the end of every object, so a team of n learners took n^2 / 2 steps (issue 31).
// json_sax_dom_parser is nlohmann's own DOM builder (detail namespace; nlohmann-json3-dev 3.11.2 in Debian 12),
// the one json::parse uses without a callback.
struct DepthLimitedParser : nlohmann::detail::json_sax_dom_parser<json> {
  using Dom = nlohmann::detail::json_sax_dom_parser<json>;
  DepthLimitedParser(json& result, const std::string& file) : Dom(result, true), file(file) {}
  const std::string& file;
  std::size_t open = 0;  // containers open
  void check() const {
    if (open > static_cast<std::size_t>(kMaxJsonDepth))
      throw FileError(fmt::format("{}: not a tpg file: JSON nested deeper than {} levels", file, kMaxJsonDepth));
  }
  bool null() { return check(), Dom::null(); }
  bool boolean(bool v) { return check(), Dom::boolean(v); }
  bool number_integer(json::number_integer_t v) { return check(), Dom::number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return check(), Dom::number_unsigned(v); }
  bool number_float(json::number_float_t v, const json::string_t& s) { return check(), Dom::number_float(v, s); }
  bool string(json::string_t& v) { return check(), Dom::string(v); }
  bool binary(json::binary_t& v) { return check(), Dom::binary(v); }
  bool key(json::string_t& v) { return check(), Dom::key(v); }
  bool start_object(std::size_t n) { return check(), ++open, Dom::start_object(n); }
  bool start_array(std::size_t n) { return check(), ++open, Dom::start_array(n); }
  bool end_object() { return --open, Dom::end_object(); }
  bool end_array() { return --open, Dom::end_array(); }
};

json parse_json_text(const std::string& text, const std::string& file) {
  try {
    json doc;
    DepthLimitedParser parser(doc, file);
    json::sax_parse(text, &parser);
    return doc;
  } catch (const json::parse_error& e) {
    // JSON is UTF-8 (RFC 8259): a byte that is not is named by its offset, not quoted.
    if (const std::size_t at = first_non_utf8(text); at != std::string_view::npos)
      throw FileError(fmt::format("{}: not valid JSON: byte offset {} holds 0x{:02X}, which is not UTF-8; expected a "
                                  "UTF-8 text file",
                                  file, at, static_cast<unsigned char>(text[at])));
    throw FileError(fmt::format("{}: not valid JSON (truncated or corrupt?): {}", file, plain(e)));
  } catch (const json::exception& e) {  // out_of_range.406: a number beyond the double range
    throw FileError(fmt::format("{}: not valid JSON for tpg: {}", file, plain(e)));
  }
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

std::string eval_job_json(const EvalJob& j) {
  json prefix = json::array();
  for (double v : j.prefix_actions) prefix.push_back(number(v));
  json doc = {{"job_id", j.job_id},
                    {"agent", j.agent.index},
                    {"env",
                     {{"id", j.env.id},
                      {"params", j.env.params},
                      {"periodic_inputs", std::string(to_string(j.env.periodic_inputs))}}},
                    {"seed", j.seed},
                    {"max_steps", j.max_steps},
                    {"prefix_actions", prefix},
                    {"handover_step", j.handover_step},
                    {"task", j.task},
                    {"action_mask", j.action_mask},
                    {"memory_chain", j.memory_chain},
                    {"memory_key", j.memory_key},
                    {"record_actions", j.record_actions}};
  // Written only when on, so the jobs of runs without it keep their text.
  if (j.progress_steps) {
    doc["progress_steps"] = j.progress_steps;
    doc["progress_distance"] = number(j.progress_distance);
    if (j.progress_reward != 0) doc["progress_reward"] = number(j.progress_reward);
  }
  return doc.dump();
}

EvalJob eval_job_from_json(const std::string& text) {
  static const std::string kSource = "evaluation job";
  const json d = parse_json_text(text, kSource);
  const Field f{d, kSource, ""};
  EvalJob j;
  j.job_id = f.at("job_id").u64();
  j.agent.index = f.at("agent").u32();
  const Field env = f.at("env");
  j.env.id = env.at("id").string();
  const Field params = env.at("params");
  if (!params.v.is_object()) params.wrong_type("an object of numbers");
  for (const auto& [k, v] : params.v.items()) j.env.params[k] = Field{v, kSource, params.child(k)}.number();
  const Field periodic = env.at("periodic_inputs");
  if (!parse_periodic_inputs(periodic.string(), j.env.periodic_inputs))
    periodic.out_of_range("\"none\", \"harness\" or \"text\"");
  j.seed = f.at("seed").u64();
  j.max_steps = f.at("max_steps").u32();
  const Field prefix = f.at("prefix_actions");
  const std::size_t n = prefix.array("an array of numbers");
  for (std::size_t i = 0; i < n; ++i) j.prefix_actions.push_back(prefix[i].number());
  j.handover_step = f.at("handover_step").u32();
  j.task = f.at("task").u32();
  j.action_mask = f.at("action_mask").u64();
  j.memory_chain = static_cast<std::int32_t>(
      f.at("memory_chain").i64(std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()));
  j.memory_key = f.has("memory_key") ? f.at("memory_key").u64() : 0;
  j.record_actions = f.at("record_actions").boolean();
  if (f.has("progress_steps")) {
    j.progress_steps = f.at("progress_steps").u32();
    j.progress_distance = f.at("progress_distance").number();
    if (f.has("progress_reward")) j.progress_reward = f.at("progress_reward").number();
  }
  return j;
}

std::string eval_result_json(const EvalResult& r) {
  json actions = json::array();
  for (double v : r.actions) actions.push_back(number(v));
  json doc = {{"job_id", r.job_id},         {"return", number(r.episode_return)}, {"length", r.length},
              {"terminated", r.terminated}, {"truncated", r.truncated},           {"decisions", r.decisions},
              {"actions", actions}};
  // Only environments that report progress have it, so other results stay as they were.
  if (r.progress != 0) doc["progress"] = number(r.progress);
  if (r.fell) doc["fell"] = true;
  return doc.dump();
}

EvalResult eval_result_from_json(const std::string& text) {
  static const std::string kSource = "evaluation result";
  const json d = parse_json_text(text, kSource);
  const Field f{d, kSource, ""};
  EvalResult r;
  r.job_id = f.at("job_id").u64();
  r.episode_return = f.at("return").number();
  r.length = f.at("length").u32();
  r.terminated = f.at("terminated").boolean();
  r.truncated = f.at("truncated").boolean();
  r.decisions = f.at("decisions").u64();
  if (f.has("progress")) r.progress = f.at("progress").number();
  if (f.has("fell")) r.fell = f.at("fell").boolean();
  const Field actions = f.at("actions");
  const std::size_t n = actions.array("an array of numbers");
  for (std::size_t i = 0; i < n; ++i) r.actions.push_back(actions[i].number());
  return r;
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
  if (f.v.dump() != json::parse(expected.dump()).dump())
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
                 fmt::format("{} (expected {})", c.env.id, json::parse(action_space_json(env.action).dump()).dump()));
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
