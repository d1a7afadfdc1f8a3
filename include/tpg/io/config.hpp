#pragma once
// Run configuration files: TOML whose keys keep the thesis's names (Table 6.1, Table 5.1), plus the
// profile keys of tpg-semantics.md, parsed into and written from the plain data of
// tpg/params/run_config.hpp. Every key is validated on load.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "tpg/core/memory.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/params/run_config.hpp"

namespace tpg {

/// Thrown for any invalid configuration; what() names the file, the key, the value and what is allowed.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where a config comes from, for the environment parameters it does not set: a user's config gets
/// today's defaults; one recorded in a champion or checkpoint file gets the values those files were
/// made under before the parameter existed (BipedalWalker's physics: "2.3" now, "2.4.1" for older
/// files). Either way the value is then explicit in the config.
enum class ConfigOrigin : std::uint8_t { kUser, kRecorded };

/// Parses and validates TOML text. `source` names the file in error messages.
RunConfig parse_config(const std::string& toml_text, const std::string& source,
                       ConfigOrigin origin = ConfigOrigin::kUser);
/// Reads and parses a file with parse_run_config's checks; errors name the path. A run folder's
/// config.toml, written by `tpg train`, is ConfigOrigin::kRecorded: a run made before a named
/// environment parameter existed reads as it was made (as its agent files do).
RunConfig load_config(const std::filesystem::path& path, ConfigOrigin origin = ConfigOrigin::kUser);
/// A run's config from TOML text, with the checks `tpg train CONFIG` makes of its file: at most
/// kMaxConfigBytes, an environment named ('env' or 'tasks'; an empty text must not silently train
/// CartPole-v1) and its parameters legal. `env_given`: the environment comes from elsewhere (the
/// Python module's env=), so the text need not name one.
RunConfig parse_run_config(const std::string& text, const std::string& source, bool env_given = false,
                           ConfigOrigin origin = ConfigOrigin::kUser);
/// Builds the config's environment once; unknown or illegal `env_params` throw a ConfigError naming
/// `source` and the key.
void check_env_params(const RunConfig& c, const std::string& source);
/// The fully resolved config as TOML text (every key written); parse_config(to_toml(c)) == c.
std::string to_toml(const RunConfig& config);

/// Names used in files and messages.
const char* to_string(Algorithm a);
const char* to_string(ActionKind a);
const char* to_string(PopulationMode p);
const char* to_string(RegisterMode r);
const char* to_string(MutationLoop m);
const char* to_string(DistinctActions d);
const char* to_string(Profile p);
const char* to_string(CurriculumMissing m);
const char* to_string(CurriculumNorm n);

/// Op-set presets of tpg-semantics.md section 1 ("pytpg", "thesis-text", "full", "memory").
/// Throws ConfigError for an unknown preset name.
std::vector<std::string> op_preset(const std::string& name, Profile profile);

/// Every key a config file may contain at the top level, in the order to_toml writes them.
std::vector<std::string> config_keys();

}  // namespace tpg
