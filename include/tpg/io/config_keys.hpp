#pragma once
// The one table of config keys (issue 32): every top-level key of a run config, with its section,
// type, range, default and a line of documentation. The parser takes each key's bounds and the
// "expected ..." of its messages from here and refuses to read a key that is not here; docs/files.md's
// key table is this table printed (`tpg keys --markdown`), and a test compares the two. So a key
// cannot be half-added: one the parser reads but the table lacks fails every config test, one the
// table has but the parser never reads fails ConfigKeys.ParserReadsEveryKeyOfTheTable, and a table
// the docs do not show fails ConfigKeys.DocsShowTheTable.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace tpg {

struct ConfigKey {
  /// What a key's value is in the file. kEnum: one of fixed names; kOps: a preset name or an array of
  /// op names; kRampancy: [freq, r_min, r_max]; kTable: [env_params]; kTasks: [[tasks]] tables;
  /// kTables: an array of parameter tables ([[train_env_params]]).
  enum class Type : std::uint8_t {
    kEnum, kEnvId, kOps, kInteger, kNumber, kBoolean, kRampancy, kTable, kTasks, kTables, kIntegers
  };

  std::string_view name;
  std::string_view section;  ///< the heading to_toml writes the key under (docs/files.md groups by it)
  Type type;
  /// kInteger: the closed range [int_lo, int_hi]. kNumber: from lo to hi, each end open or closed.
  /// Bounds between keys (team_maxInit >= team_min, racing_episodes < e) are checked after every key
  /// is read and are only described here, in `expect`.
  std::int64_t int_lo = 0;
  std::int64_t int_hi = 0;
  double lo = 0;
  double hi = 0;
  bool lo_open = false;
  bool hi_open = false;
  /// What the parser's messages say is expected ("an integer in [2, 65536] ..."); for kEnum keys
  /// exactly `one of "a", "b"` with the names the parser accepts, which the parser checks.
  std::string_view expect;
  /// The default as TOML text under the default profile ("pytpg") and algorithm ("tpg"); empty where
  /// there is none (env, tasks, restart_below). Writing it into a config changes nothing
  /// (ConfigKeys.DefaultsAreTheParsersDefaults).
  std::string_view default_value;
  /// One line for docs/files.md (Markdown).
  std::string_view doc;
};

/// Every top-level key, in the order to_toml writes them.
std::span<const ConfigKey> config_key_table();
/// The key called `name`, or nullptr.
const ConfigKey* find_config_key(std::string_view name);
/// The table as Markdown, one table per section: what docs/files.md shows between its
/// "config-keys" markers.
std::string config_keys_markdown();
/// The table as plain text for a terminal (`tpg keys`).
std::string config_keys_text();

}  // namespace tpg
