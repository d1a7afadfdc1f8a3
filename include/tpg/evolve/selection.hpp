#pragma once
// Truncation selection over the root teams (thesis Algorithm 1, tpg-semantics.md section 4).

#include <cstdint>
#include <vector>

#include "tpg/graph/graph.hpp"

namespace tpg {

/// Root teams, best first: by fitness (descending), ties by age (lower uid = older first); roots
/// without a fitness come last.
std::vector<TeamId> rank_roots(const Graph& g);

/// Deletes the floor(R * gap) worst roots (the best root, the elite, always survives since gap < 1).
/// Deleting a root releases learners nothing else holds; sub-teams left without an incoming pointer
/// become roots again and keep the fitness they had as roots (thesis 2.6.1). Returns how many roots
/// were deleted.
std::uint32_t truncate_roots(Graph& g, double gap);

}  // namespace tpg
