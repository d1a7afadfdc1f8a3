#include "tpg/evolve/selection.hpp"

#include <algorithm>
#include <cmath>
#include <map>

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

std::uint32_t truncate_roots(Graph& g, double gap, const std::vector<TeamId>& elites) {
  // Roots without a fitness (sub-teams orphaned since the evaluation, for example by hitchhiker
  // removal, or an absorbed SBBr team that became a root) are not ranked: they are evaluated in the
  // next generation (tpg-semantics.md section 4), so only evaluated roots face deletion.
  std::vector<TeamId> ranked = rank_roots(g);
  std::erase_if(ranked, [&](TeamId t) { return !g.team(t).fitness.has_value(); });
  if (ranked.empty()) return 0;
  const auto n_del = static_cast<std::size_t>(std::floor(static_cast<double>(ranked.size()) * gap));
  const std::size_t keep = std::max<std::size_t>(1, ranked.size() - std::min(n_del, ranked.size()));
  // Decide the whole deletion list first, so that sub-teams orphaned now are not deleted with it.
  // Elites (the per-task bests of a curriculum) are passed over: the next worse root goes instead,
  // so the number deleted stays floor(R * gap).
  std::vector<TeamId> doomed;
  for (std::size_t i = ranked.size(); i-- > 0 && doomed.size() < ranked.size() - keep;)
    if (std::find(elites.begin(), elites.end(), ranked[i]) == elites.end()) doomed.push_back(ranked[i]);
  // Removed best first, as before elites existed: the order decides which ids are reused first.
  std::reverse(doomed.begin(), doomed.end());
  for (TeamId t : doomed) g.remove_team(t);
  return static_cast<std::uint32_t>(doomed.size());
}

std::vector<TeamId> progress_elites(const Graph& g, std::uint32_t k) {
  std::vector<TeamId> ranked;
  for (TeamId r : g.roots())
    if (g.team(r).fitness && g.team(r).progress) ranked.push_back(r);
  const std::size_t n = std::min<std::size_t>(k, ranked.size());
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(n), ranked.end(),
                    [&](TeamId a, TeamId b) {
                      const Team& A = g.team(a);
                      const Team& B = g.team(b);
                      if (*A.progress != *B.progress) return *A.progress > *B.progress;
                      return A.meta.uid < B.meta.uid;
                    });
  ranked.resize(n);
  return ranked;
}

std::vector<TeamId> inject_phase_champions(Graph& g, const Graph& pop, std::uint32_t n) {
  // Inside the phase a child shares its unmutated learners with its parent, and both are often among
  // the best: each phase learner is copied once (phase id -> TPG id), so the sharing survives
  // injection and no uid appears twice in the TPG population.
  std::map<LearnerId, LearnerId> copied;
  std::vector<TeamId> offers;
  for (TeamId r : rank_roots(pop)) {
    if (offers.size() >= n || !pop.team(r).fitness) break;
    Team copy;
    copy.meta = pop.team(r).meta;
    copy.external = true;
    for (LearnerId l : pop.team(r).learners) {
      auto it = copied.find(l);
      if (it == copied.end()) {
        Learner L = pop.learner(l);
        L.ref_count = 0;
        it = copied.emplace(l, g.add_learner(std::move(L))).first;
      }
      copy.learners.push_back(it->second);
    }
    offers.push_back(g.add_team(std::move(copy)));
  }
  return offers;
}

}  // namespace tpg
