#pragma once
// What the config sections share (src/io/config/): the KeyReader every section reads its keys with,
// the writer to_toml's sections write with, and the text helpers of both. Private to src/io.
//
// A section reads its keys (read_*), checks what holds between keys once every key is read (check_*),
// and writes them back (write_*). The reader takes each key's bounds and the "expected ..." of its
// messages from the table of keys (tpg/io/config_keys.hpp) and refuses, as a programming error, a key
// the table does not have.
#include <toml++/toml.h>

#include <fmt/format.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tpg/io/config.hpp"
#include "tpg/io/config_keys.hpp"

namespace tpg::config_detail {

// ---- Text ----
std::string quote(std::string_view s);
/// Shortest text that reads back as the same double, made a TOML float ("1" -> "1.0").
std::string format_double(double v);
std::string join_quoted(const std::vector<std::string>& names);
/// A key as TOML writes it: bare when it can be, else quoted.
std::string toml_key(std::string_view k);
/// A value as it would appear in the file, for error messages.
std::string render(const toml::node& n);
/// The closest candidate, if it is close enough to be a plausible typo.
std::optional<std::string> closest(std::string_view name, const std::vector<std::string>& candidates);

// ---- Reading ----

/// Reads one parsed document's keys. Every failure goes through fail(), so every message starts
/// with the file name and follows one of a few fixed shapes that tests can match.
class KeyReader {
 public:
  KeyReader(const toml::table& root, const std::string& source) : root_(root), source_(source) {}

  /// The key's entry in the table of keys; std::logic_error for a key the table lacks.
  const ConfigKey& entry(std::string_view key) const;
  /// The key's node in the file, or nullptr.
  const toml::node* find(std::string_view key) const;
  bool has(std::string_view key) const { return find(key) != nullptr; }

  /// Each reads the key if the file has it, with the table's bounds and message.
  void get(std::string_view key, std::uint32_t& out) const;
  void get(std::string_view key, std::uint64_t& out) const;
  void get(std::string_view key, double& out) const;
  void get(std::string_view key, bool& out) const;
  template <class E>
  void get_enum(std::string_view key, std::initializer_list<E> values, E& out) const;

  /// The first key in file order that the table lacks is an error (with a did-you-mean).
  void reject_unknown_keys() const;

  [[noreturn]] void fail(const std::string& what) const;
  [[noreturn]] void wrong_type(std::string_view key, const toml::node& n, std::string_view expect) const;
  [[noreturn]] void out_of_range(std::string_view key, const std::string& value, std::string_view expect) const;
  /// For checks between two keys, where the value at fault may be a default the file never wrote.
  std::string shown(std::string_view key, std::uint64_t value) const;

 private:
  std::int64_t get_integer(std::string_view key, const ConfigKey& k, const toml::node& n) const;
  /// std::logic_error unless the key's table entry has this type.
  const ConfigKey& typed(std::string_view key, ConfigKey::Type type) const;

  const toml::table& root_;
  const std::string& source_;
};

template <class E>
void KeyReader::get_enum(std::string_view key, std::initializer_list<E> values, E& out) const {
  const ConfigKey& k = typed(key, ConfigKey::Type::kEnum);
  std::vector<std::string> names;
  for (E v : values) names.emplace_back(to_string(v));
  const std::string expect = "one of " + join_quoted(names);
  // Checked whether or not the file has the key, so that any parse catches a table out of step.
  if (expect != k.expect)
    throw std::logic_error(fmt::format("config key '{}': the parser accepts {} but the table of keys says {}", key,
                                       expect, k.expect));
  const toml::node* n = find(key);
  if (!n) return;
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

// ---- Writing ----

/// to_toml's text, a key = value line at a time.
struct TomlWriter {
  std::string out;
  void line(std::string_view key, const std::string& value) { out += fmt::format("{} = {}\n", key, value); }
  void heading(std::string_view comment) { out += fmt::format("\n# {}\n", comment); }
  static std::string u(std::uint64_t v) { return fmt::format("{}", v); }
  static std::string d(double v) { return format_double(v); }
  static std::string s(const char* v) { return quote(v); }
  static std::string b(bool v) { return v ? "true" : "false"; }
};

// ---- The sections, in the order read() runs them ----

/// profile, algorithm (and the defaults they set), action; frames, seed, checkpoint_every; top_k.
void read_run(const KeyReader& r, RunConfig& c);
void read_run_output(const KeyReader& r, RunConfig& c);
void write_run(TomlWriter& w, const RunConfig& c);
void write_run_output(TomlWriter& w, const RunConfig& c);

/// env, env_params, periodic_inputs, and the curriculum: tasks, tau, R, curriculum_missing.
void read_environment(const KeyReader& r, RunConfig& c);
void write_curriculum(TomlWriter& w, const RunConfig& c);
void write_environment_tables(TomlWriter& w, const RunConfig& c);

/// ops, registers, program sizes, Algorithm 2's probabilities and loop.
void read_programs(const KeyReader& r, RunConfig& c);
void check_programs(const KeyReader& r, const RunConfig& c);
void write_programs(TomlWriter& w, const RunConfig& c);

/// The generation loop, the SBBr phases and team mutation.
void read_evolution(const KeyReader& r, RunConfig& c);
void check_evolution(const KeyReader& r, const RunConfig& c);
void write_evolution(TomlWriter& w, const RunConfig& c);

/// The probabilistic indexed memory.
void read_memory(const KeyReader& r, RunConfig& c);
void check_memory(const KeyReader& r, const RunConfig& c);
void write_memory(TomlWriter& w, const RunConfig& c);

/// The opt-in step savers, shared episodes, restarts and progress elites.
void read_step_saving(const KeyReader& r, RunConfig& c);
void check_step_saving(const KeyReader& r, const RunConfig& c);
void write_step_saving(TomlWriter& w, const RunConfig& c);

/// The op presets' names, for messages.
std::vector<std::string> preset_names();
std::string unknown_preset_message(const std::string& name);
bool uses_memory_ops(const std::vector<std::string>& ops);

}  // namespace tpg::config_detail
