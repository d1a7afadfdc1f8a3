// Refill after truncation (thesis Algorithm 1, the repopulation step; section 2.6.2): children are
// cloned from uniformly drawn surviving roots and mutated (team mutation, sections 2.5.2 and 2.6.2;
// for GP the action program, Algorithm 2) until the population target is reached. Rampancy (thesis
// 4.4) sets how many mutation rounds a child gets. Child c of generation g draws everything from the
// stream (seed, purpose, g, c), so a child never depends on its siblings' draws.
#include <fmt/format.h>
#include <stdexcept>

#include "tpg/core/mutation.hpp"
#include "tpg/evolve/trainer.hpp"

namespace tpg {

void Trainer::refill(Graph& g, const VariationContext& v, Purpose purpose, PopulationMode mode,
                     std::uint32_t population_generation, GenerationStats& st) {
  // Pools: snapshots after truncation and cleanup, before the first child (section 3). Every team is
  // a pointer target, the injected SBBr champions included (section 5); the learner pool holds the
  // learners of TPG material only: an offered SBBr team's learners join it once a TPG learner points
  // at the team (from then on "a team and its learners are ordinary TPG material").
  Pools pools;
  pools.teams = g.team_ids();
  std::size_t external = 0;
  std::vector<bool> in_pool(g.learner_capacity(), false);
  for (TeamId t : pools.teams) {
    const Team& T = g.team(t);
    external += T.external;
    if (T.external && T.in_refs == 0) continue;
    for (LearnerId l : T.learners) in_pool[l] = true;
  }
  for (LearnerId l : g.learner_ids())
    if (in_pool[l]) pools.learners.push_back(l);
  const std::vector<TeamId> parents = g.roots();
  const bool gp = config_.algorithm == Algorithm::kGp;
  auto target_reached = [&] {
    if (mode == PopulationMode::kTeams || gp) return g.num_teams() - external >= config_.evo.N;
    return g.num_roots() >= config_.evo.N;
  };
  const std::size_t limit = 100 * static_cast<std::size_t>(config_.evo.N);
  std::uint32_t child = 0;
  while (!target_reached()) {
    if (child >= limit)
      throw std::runtime_error(fmt::format(
          "refill made {} children at generation {} without reaching the population target", child, generation_));
    Rng rng = make_stream(config_.seed, purpose, generation_, child);
    const TeamId parent = parents[rng.index(parents.size())];
    const std::uint32_t rounds = mutation_rounds(config_.evo.rampancy, population_generation, rng);
    const TeamId c = clone_team(g, parent, generation_);
    if (gp) {
      // GP: clone the program and mutate it (Algorithm 2); rampancy at the program level (thesis 4.4).
      Learner copy = g.learner(g.team(c).learners[0]);
      copy.meta = GenomeMeta{g.next_uid(), generation_, copy.meta.uid, copy.meta.provenance};
      for (std::uint32_t r = 0; r < rounds; ++r) mutate_program(copy.action_program.instructions, v.act_variation, rng);
      compile(copy.action_program, v.act_shape);
      g.team_replace_learner_at(c, 0, g.add_learner(std::move(copy)));
    } else {
      for (std::uint32_t r = 0; r < rounds; ++r) mutate_team(g, c, pools, v, rng, generation_);
    }
    ++child;
  }
  st.children = child;
}

}  // namespace tpg
