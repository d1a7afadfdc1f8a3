#pragma once
// Truncation selection over the root teams (thesis Algorithm 1, tpg-semantics.md section 4).

#include <cstdint>
#include <vector>

#include "tpg/graph/graph.hpp"

namespace tpg {

/// Root teams, best first: by fitness (descending), ties by age (lower uid = older first); roots
/// without a fitness come last.
std::vector<TeamId> rank_roots(const Graph& g);

/// Deletes the floor(R * gap) worst of the R evaluated roots; roots without a fitness are kept for
/// evaluation in the next generation (the best root, the elite, always survives since gap < 1).
/// Deleting a root releases learners nothing else holds; sub-teams left without an incoming pointer
/// become roots again and keep the fitness they had as roots (thesis 2.6.1). Returns how many roots
/// were deleted. `elites` (a curriculum's per-task bests, tpg-semantics.md section 4) are never
/// deleted: the next worse roots are, so the count stays the same.
std::uint32_t truncate_roots(Graph& g, double gap, const std::vector<TeamId>& elites = {});

/// Progress elites (NicheConfig, not the thesis's): the k evaluated roots with the greatest mean
/// forward progress (Team::progress), ties to the lower uid, best first; fewer when fewer roots have
/// a fitness and a progress. Passed to truncate_roots as elites.
std::vector<TeamId> progress_elites(const Graph& g, std::uint32_t k);

/// Algorithm 9's GetFittest and the injection of tpg-semantics.md section 5: copies the n best
/// evaluated roots of an SBBr phase's population `pop` (rank_roots order) into `g` as external teams,
/// with their learners, uids and provenance; a learner shared by several of them is copied once and
/// stays shared. Fitness (earned from hand-over states, not a TPG fitness) is not copied. Returns
/// the copies' ids, best first. `pop` must hold no team pointers (SBBr); uids must not collide.
std::vector<TeamId> inject_phase_champions(Graph& g, const Graph& pop, std::uint32_t n);

}  // namespace tpg
