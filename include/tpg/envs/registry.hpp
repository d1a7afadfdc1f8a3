#pragma once
// Environments by Gymnasium id.

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tpg/envs/env.hpp"
#include "tpg/envs/periodic_inputs.hpp"
#include "tpg/params/run_config.hpp"

namespace tpg {

/// Environment parameters whose values are names, not numbers: BipedalWalker's `physics` ("2.3",
/// "2.4.1"). Configs, champion files and the command line write the name; EnvSpec::params carries
/// the environment's numeric code for it. Nothing for a key that is not named or a name not known.
std::optional<double> named_env_param_code(std::string_view key, std::string_view name);
std::optional<std::string> named_env_param_name(std::string_view key, double code);
bool is_named_env_param(std::string_view key);
/// The names `key` accepts, quoted and comma-separated, for error messages.
std::string named_env_param_choices(std::string_view key);

/// Applies "KEY=VALUE" (the command line's --env-param) to spec.params: VALUE is a name for a named
/// parameter and a number otherwise. Returns the previous value as written ("" if none); throws
/// std::invalid_argument naming the argument and what was expected.
std::string set_env_param(EnvSpec& spec, const std::string& key_value);
/// A parameter's value as configs write it: the name for named parameters, the number otherwise.
std::string env_param_text(const std::string& key, double value);

/// Sets the parameters `spec` leaves out whose value is recorded in champion files: BipedalWalker's
/// physics, "2.3" (or, with `legacy`, "2.4.1": files written before the parameter existed).
void fill_env_param_defaults(EnvSpec& spec, bool legacy);

/// Every registered id, sorted.
std::vector<std::string> env_ids();
bool is_env_id(const std::string& id);
/// Whether the built-in environment `id` reports progress (ReportsProgress, tpg/envs/env.hpp), which
/// training's no-progress early end needs. False for unknown and external ids.
bool env_reports_progress(const std::string& id);
/// Whether the built-in environment `id` says which terminations are falls (ReportsFalls,
/// tpg/envs/env.hpp), which the progress elites' no_falls rule needs. False for unknown and external ids.
bool env_reports_falls(const std::string& id);
/// Builds the environment; throws std::invalid_argument naming the id (with the known ids) or the
/// parameter (with the ones the environment accepts) when either is wrong.
std::unique_ptr<Env> make_env(const EnvSpec& spec);
/// The static facts of an environment without keeping an instance.
EnvInfo env_info(const EnvSpec& spec);

/// Environments supplied from outside the engine: the Python module's `python:<module>.<class>` ids
/// (issue 16). Such an id is known only while its factory is registered (the module registers it for
/// the duration of a `tpgr.train` or `tpgr.load`); elsewhere, e.g. in `tpg eval`, make_env refuses
/// it with a message saying to evaluate the agent from Python. Registration is thread-safe.
using ExternalEnvFactory = std::function<std::unique_ptr<Env>(const EnvSpec&)>;
inline bool is_external_env_id(std::string_view id) { return id.rfind("python:", 0) == 0; }
void register_external_env(const std::string& id, ExternalEnvFactory make);
void unregister_external_env(const std::string& id);

}  // namespace tpg
