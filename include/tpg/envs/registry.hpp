#pragma once
// Environments by Gymnasium id.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tpg/envs/env.hpp"
#include "tpg/envs/periodic_inputs.hpp"

namespace tpg {

/// An environment id plus optional numeric parameters (for example Pendulum's "g") and observation
/// wrappers; recorded in champion files so that a replay builds the same environment.
struct EnvSpec {
  std::string id;
  std::map<std::string, double> params;
  /// The thesis's six periodic inputs appended to the observation (tpg/envs/periodic_inputs.hpp).
  PeriodicInputs periodic_inputs = PeriodicInputs::kNone;
  bool operator==(const EnvSpec&) const = default;
};

/// Every registered id, sorted.
std::vector<std::string> env_ids();
bool is_env_id(const std::string& id);
/// Builds the environment; throws std::invalid_argument naming the id (with the known ids) or the
/// parameter (with the ones the environment accepts) when either is wrong.
std::unique_ptr<Env> make_env(const EnvSpec& spec);
/// The static facts of an environment without keeping an instance.
EnvInfo env_info(const EnvSpec& spec);

}  // namespace tpg
