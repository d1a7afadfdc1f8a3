#include "tpg/evolve/selection.hpp"

#include <algorithm>
#include <cmath>

namespace tpg {

std::vector<TeamId> rank_roots(const Graph& g) {
  std::vector<TeamId> roots = g.roots();
  std::sort(roots.begin(), roots.end(), [&](TeamId a, TeamId b) {
    const Team& A = g.team(a);
    const Team& B = g.team(b);
    if (A.fitness.has_value() != B.fitness.has_value()) return A.fitness.has_value();
    if (A.fitness && *A.fitness != *B.fitness) return *A.fitness > *B.fitness;
    return A.meta.uid < B.meta.uid;
  });
  return roots;
}

std::uint32_t truncate_roots(Graph& g, double gap) {
  const std::vector<TeamId> ranked = rank_roots(g);
  const auto n_del = static_cast<std::size_t>(std::floor(static_cast<double>(ranked.size()) * gap));
  const std::size_t keep = std::max<std::size_t>(1, ranked.size() - std::min(n_del, ranked.size()));
  // Decide the whole deletion list first, so that sub-teams orphaned now are not deleted with it.
  for (std::size_t i = keep; i < ranked.size(); ++i) g.remove_team(ranked[i]);
  return static_cast<std::uint32_t>(ranked.size() - keep);
}

}  // namespace tpg
