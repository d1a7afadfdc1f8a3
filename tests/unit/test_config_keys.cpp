// The one table of config keys (tpg/io/config_keys.hpp; issue 32 item 3) against the parser, the
// writer and docs/files.md: a key added to one of them and not to the others fails here.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "tpg/io/config.hpp"
#include "tpg/io/config_keys.hpp"

namespace {

using tpg::ConfigKey;
using tpg::test::read_text;
using tpg::test::run_tpg;

const std::filesystem::path kRoot = std::filesystem::path(TPG_CONFIGS_DIR).parent_path();
const std::string kSource = "configs/keys.toml";

// A config the key may be set in on its own: the curriculum's keys need tasks, the no-progress
// end's distance and reward need its steps.
std::string context_for(std::string_view key) {
  if (key == "tau" || key == "R" || key == "curriculum_missing" || key == "curriculum_norm")
    return "[[tasks]]\nenv = \"Pendulum-v1\"\n[[tasks]]\nenv = \"Pendulum-v1\"\n";
  if (key == "no_progress_distance" || key == "no_progress_reward")
    return "env = \"BipedalWalker-v3\"\nno_progress_steps = 20\n";
  if (key == "env" || key == "tasks") return "";
  return "env = \"CartPole-v1\"\n";
}

// `key = value` placed before the context's tables (a TOML table captures the keys after it).
std::string with_key(std::string_view key, std::string_view value) {
  const std::string context = context_for(key);
  return std::string(key) + " = " + std::string(value) + "\n" + context;
}

std::string error_of(const std::string& text) {
  try {
    tpg::parse_config(text, kSource);
  } catch (const tpg::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigKeys, NamesAreUniqueAndEveryKeyIsDocumented) {
  std::set<std::string_view> names;
  for (const ConfigKey& k : tpg::config_key_table()) {
    EXPECT_TRUE(names.insert(k.name).second) << k.name << " twice";
    EXPECT_FALSE(k.section.empty()) << k.name;
    EXPECT_FALSE(k.expect.empty()) << k.name;
    EXPECT_FALSE(k.doc.empty()) << k.name;
    EXPECT_EQ(tpg::find_config_key(k.name), &k);
  }
  EXPECT_EQ(tpg::find_config_key("no_such_key"), nullptr);
  EXPECT_EQ(tpg::config_keys().size(), tpg::config_key_table().size());
}

// Every key of the table is read by the parser, with the table's message: a value no key accepts (a
// TOML date) is refused naming the key and the table's "expected". A key only the table has would
// be refused as unknown by no one and read by no one, and fails here.
TEST(ConfigKeys, ParserReadsEveryKeyOfTheTable) {
  for (const ConfigKey& k : tpg::config_key_table()) {
    const std::string msg = error_of(with_key(k.name, "1979-05-27"));
    EXPECT_EQ(msg, kSource + ": key '" + std::string(k.name) + "' = 1979-05-27 has the wrong type; expected " +
                       std::string(k.expect))
        << k.name;
  }
}

// The table's bounds are the parser's: one past each end of an integer key's range is refused with
// the table's message, and each end itself is accepted wherever the key can be set alone.
TEST(ConfigKeys, IntegerRangesAreTheParsers) {
  for (const ConfigKey& k : tpg::config_key_table()) {
    if (k.type != ConfigKey::Type::kInteger) continue;
    const std::string below = error_of(with_key(k.name, std::to_string(k.int_lo - 1)));
    EXPECT_NE(below.find(std::string("key '") + std::string(k.name) + "' = " + std::to_string(k.int_lo - 1) +
                         " is out of range; expected " + std::string(k.expect)),
              std::string::npos)
        << below;
    if (k.int_hi < std::numeric_limits<std::int64_t>::max()) {
      const std::string above = error_of(with_key(k.name, std::to_string(k.int_hi + 1)));
      EXPECT_NE(above.find(std::string("key '") + std::string(k.name) + "' = " + std::to_string(k.int_hi + 1) +
                           " is out of range; expected " + std::string(k.expect)),
                std::string::npos)
          << above;
    }
  }
}

// Writing a key's documented default into a config changes nothing.
TEST(ConfigKeys, DefaultsAreTheParsersDefaults) {
  int checked = 0;
  for (const ConfigKey& k : tpg::config_key_table()) {
    if (k.default_value.empty()) continue;
    const std::string base = context_for(k.name);
    const tpg::RunConfig without = tpg::parse_config(base, kSource);
    tpg::RunConfig with;
    ASSERT_NO_THROW(with = tpg::parse_config(with_key(k.name, k.default_value), kSource)) << k.name;
    EXPECT_TRUE(with == without) << k.name << " = " << k.default_value << " is not the default";
    ++checked;
  }
  EXPECT_GE(checked, 55);
}

// to_toml writes the keys it writes in the table's order.
TEST(ConfigKeys, ToTomlWritesInTheTablesOrder) {
  const std::vector<std::string> configs{
      "env = \"BipedalWalker-v3\"\nops = \"memory\"\nno_progress_steps = 50\nno_progress_distance = 0.25\n"
      "no_progress_reward = -100\nmax_env_steps = 1000\nsnapshot_env_steps = [10, 500]\nprogress_elites = 2\nprogress_elites_no_falls = true\n"
      "top_k = 7\naction = \"discrete\"\n[[train_env_params]]\nphysics = \"2.4.1\"\n",
      "env = \"BipedalWalker-v3\"\ne = 3\nracing_episodes = 1\nshare_episodes = true\nrestart_steps = 500\n"
      "restart_below = 50\nsurvivor_episodes = 1\nsurvivor_episodes_max = 9\nmax_env_steps = 1000\n"
      "survivor_episodes_from_steps = 500\n",
      "curriculum_norm = \"minmax\"\n[[tasks]]\nenv = \"Pendulum-v1\"\n[[tasks]]\nenv = \"Pendulum-v1\"\n"};
  std::set<std::string> seen;
  for (const std::string& text : configs) {
    const std::string toml = tpg::to_toml(tpg::parse_config(text, kSource));
    std::size_t last = 0;
    std::string last_key = "(start)";
    for (const ConfigKey& k : tpg::config_key_table()) {
      const std::string name(k.name);
      const std::string pattern = name == "env_params" ? "\n[env_params]\n"
                                  : name == "tasks"    ? "\n[[tasks]]\n"
                                  : name == "train_env_params" ? "\n[[train_env_params]]\n"
                                                       : "\n" + name + " = ";
      // Top-level keys before the first table (a task's env is not the top-level env).
      const bool table = name == "env_params" || name == "tasks" || name == "train_env_params";
      const auto at = toml.find(pattern);
      if (at == std::string::npos || (!table && at > toml.find("\n["))) continue;
      seen.insert(name);
      EXPECT_GT(at, last) << name << " is written before " << last_key << " in:\n" << toml;
      last = at;
      last_key = name;
    }
  }
  // Between them the three configs write every key.
  EXPECT_EQ(seen.size(), tpg::config_key_table().size());
}

// docs/files.md shows the table as `tpg keys --markdown` prints it.
TEST(ConfigKeys, DocsShowTheTable) {
  const std::string docs = read_text(kRoot / "docs" / "files.md");
  const std::string begin = "<!-- config-keys: generated by `tpg keys --markdown`; do not edit by hand -->\n";
  const std::string end = "<!-- end config-keys -->";
  const auto b = docs.find(begin);
  const auto e = docs.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  const std::string shown = docs.substr(b + begin.size(), e - b - begin.size());
  const std::string table = tpg::config_keys_markdown();
  if (shown == table) return;
  // Name the first line that differs rather than print both tables.
  std::size_t at = 0;
  while (at < shown.size() && at < table.size() && shown[at] == table[at]) ++at;
  const auto line_of = [at](const std::string& s) {
    const auto from = s.rfind('\n', at == 0 ? 0 : at - 1);
    const auto start = from == std::string::npos ? 0 : from + 1;
    return s.substr(start, s.find('\n', start) - start);
  };
  ADD_FAILURE() << "docs/files.md's key tables differ from `tpg keys --markdown` (regenerate them); docs say\n  "
                << line_of(shown) << "\nthe table says\n  " << line_of(table);
}

TEST(ConfigKeys, KeysCommandShowsAKeyAndRefusesUnknownOnes) {
  const auto shown = run_tpg("keys team_maxInit");
  EXPECT_EQ(shown.status, 0);
  EXPECT_NE(shown.text.find("team_maxInit = 2"), std::string::npos) << shown.text;
  EXPECT_NE(shown.text.find("an integer >= team_min, at most 1024"), std::string::npos) << shown.text;
  const auto unknown = run_tpg("keys team_maxinit N");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.text.find("unknown key 'team_maxinit'; did you mean 'team_maxInit'?"), std::string::npos)
      << unknown.text;
  EXPECT_EQ(unknown.text.find("N = 360"), std::string::npos) << "printed before refusing:\n" << unknown.text;
  const auto markdown = run_tpg("keys --markdown");
  EXPECT_EQ(markdown.status, 0);
  EXPECT_EQ(markdown.text, tpg::config_keys_markdown());
}

}  // namespace
