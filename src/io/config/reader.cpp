// The KeyReader the config sections read with, and the text helpers of reading and writing.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "config_internal.hpp"

namespace tpg::config_detail {
namespace {

constexpr std::int64_t kU32Max = std::numeric_limits<std::uint32_t>::max();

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

bool is_bare_key(std::string_view k) {
  return !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

const char* type_name(ConfigKey::Type t) {
  switch (t) {
    case ConfigKey::Type::kEnum:
      return "enum";
    case ConfigKey::Type::kEnvId:
      return "env id";
    case ConfigKey::Type::kOps:
      return "ops";
    case ConfigKey::Type::kInteger:
      return "integer";
    case ConfigKey::Type::kNumber:
      return "number";
    case ConfigKey::Type::kBoolean:
      return "boolean";
    case ConfigKey::Type::kRampancy:
      return "rampancy";
    case ConfigKey::Type::kTable:
      return "table";
    case ConfigKey::Type::kTasks:
      return "tasks";
    case ConfigKey::Type::kTables:
      return "tables";
    case ConfigKey::Type::kIntegers:
      return "integer list";
  }
  return "?";
}

}  // namespace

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

std::string toml_key(std::string_view k) { return is_bare_key(k) ? std::string(k) : quote(k); }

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

const ConfigKey& KeyReader::entry(std::string_view key) const {
  if (const ConfigKey* k = find_config_key(key)) return *k;
  throw std::logic_error(
      fmt::format("config key '{}' is read by the parser but is not in the table of keys (src/io/config/keys.cpp)",
                  key));
}

const ConfigKey& KeyReader::typed(std::string_view key, ConfigKey::Type type) const {
  const ConfigKey& k = entry(key);
  if (k.type != type)
    throw std::logic_error(fmt::format("config key '{}' is read as {} but the table of keys has it as {}", key,
                                       type_name(type), type_name(k.type)));
  return k;
}

const toml::node* KeyReader::find(std::string_view key) const {
  entry(key);
  return root_.get(key);
}

void KeyReader::fail(const std::string& what) const { throw ConfigError(source_ + ": " + what); }

void KeyReader::wrong_type(std::string_view key, const toml::node& n, std::string_view expect) const {
  fail(fmt::format("key '{}' = {} has the wrong type; expected {}", key, render(n), expect));
}

void KeyReader::out_of_range(std::string_view key, const std::string& value, std::string_view expect) const {
  fail(fmt::format("key '{}' = {} is out of range; expected {}", key, value, expect));
}

std::string KeyReader::shown(std::string_view key, std::uint64_t value) const {
  return has(key) ? fmt::format("{}", value) : fmt::format("{} (the default)", value);
}

std::int64_t KeyReader::get_integer(std::string_view key, const ConfigKey& k, const toml::node& n) const {
  if (!n.is_integer()) wrong_type(key, n, k.expect);
  const std::int64_t v = n.as_integer()->get();
  // An expectation with no upper bound ("an integer >= 1") still has the one of 32 bits.
  if (v > k.int_hi && k.int_hi == kU32Max)
    out_of_range(key, render(n), fmt::format("{} that fits in 32 bits (at most {})", k.expect, kU32Max));
  if (v < k.int_lo || v > k.int_hi) out_of_range(key, render(n), k.expect);
  return v;
}

void KeyReader::get(std::string_view key, std::uint32_t& out) const {
  const ConfigKey& k = typed(key, ConfigKey::Type::kInteger);
  if (k.int_lo < 0 || k.int_hi > kU32Max)
    throw std::logic_error(fmt::format("config key '{}' is read into 32 bits but its range does not fit", key));
  if (const toml::node* n = find(key)) out = static_cast<std::uint32_t>(get_integer(key, k, *n));
}

void KeyReader::get(std::string_view key, std::uint64_t& out) const {
  const ConfigKey& k = typed(key, ConfigKey::Type::kInteger);
  if (k.int_lo < 0) throw std::logic_error(fmt::format("config key '{}' is unsigned but its range is not", key));
  if (const toml::node* n = find(key)) out = static_cast<std::uint64_t>(get_integer(key, k, *n));
}

// TOML writes 1 and 1.0 differently; a probability of 1 is still a number, so integers are taken.
void KeyReader::get(std::string_view key, double& out) const {
  const ConfigKey& k = typed(key, ConfigKey::Type::kNumber);
  const toml::node* n = find(key);
  if (!n) return;
  double v = 0;
  if (const auto* f = n->as_floating_point())
    v = f->get();
  else if (const auto* i = n->as_integer())
    v = static_cast<double>(i->get());
  else
    wrong_type(key, *n, k.expect);
  const bool above = k.lo_open ? v > k.lo : v >= k.lo;
  const bool below = k.hi_open ? v < k.hi : v <= k.hi;
  if (!above || !below) out_of_range(key, render(*n), k.expect);  // NaN fails every range too
  out = v;
}

void KeyReader::get(std::string_view key, bool& out) const {
  const ConfigKey& k = typed(key, ConfigKey::Type::kBoolean);
  const toml::node* n = find(key);
  if (!n) return;
  if (!n->is_boolean()) wrong_type(key, *n, k.expect);
  out = n->as_boolean()->get();
}

void KeyReader::reject_unknown_keys() const {
  // toml::table iterates in key order; report the first unknown key in file order instead.
  const toml::key* first = nullptr;
  for (auto&& [k, v] : root_) {
    if (find_config_key(k.str())) continue;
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

}  // namespace tpg::config_detail
