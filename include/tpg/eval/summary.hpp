#pragma once
// Summaries of episode returns, and the policy of a stored agent.

#include <span>
#include <vector>

#include "tpg/graph/policy.hpp"
#include "tpg/io/config.hpp"

namespace tpg {

struct ReturnSummary {
  double mean = 0, std = 0, median = 0, min = 0, max = 0;  ///< std = population SD
};
ReturnSummary summarize(std::span<const double> returns);

/// The policy of root `root` (a TPG/SBB agent, or a GP agent for algorithm = "gp").
Policy agent_policy(const Graph& g, TeamId root, const RunConfig& config);

}  // namespace tpg
