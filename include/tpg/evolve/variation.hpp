#pragma once
// Initial population and team / learner / action mutation (thesis 2.5.2, 2.6.2, 3.2;
// tpg-semantics.md section 3).

#include <cstdint>
#include <vector>

#include "tpg/core/mutation.hpp"
#include "tpg/envs/env.hpp"
#include "tpg/graph/graph.hpp"
#include "tpg/io/config.hpp"

namespace tpg {

/// Everything mutation needs, derived once from the config and the environment (immutable).
struct VariationContext {
  EvolutionParams evo;
  Algorithm algorithm = Algorithm::kTpg;
  ActionKind action = ActionKind::kProgram;
  ActionSpace action_space;
  std::uint32_t num_inputs = 0;
  std::int64_t num_atomic = 0;  ///< TPGd: number of discrete atomic actions
  ProgramShape bid_shape;
  ProgramShape act_shape;
  ProgramVariation bid_variation;
  ProgramVariation act_variation;
  double act_atom = 0.8;  ///< 1 for SBB
};

/// Builds the context; throws ConfigError when the config does not fit the environment
/// (e.g. actProg_regs below the action size, discrete atomic actions on a Box space).
VariationContext make_variation_context(const RunConfig& config, const EnvInfo& env);

/// Snapshots taken after truncation and cleanup, before the first child (section 3, "Pools").
struct Pools {
  std::vector<LearnerId> learners;
  std::vector<TeamId> teams;
};

/// A random learner with a fresh bid program and an atomic action (TPGd) or action program (TPGr).
Learner random_learner(const VariationContext& v, Rng& rng, std::int64_t atomic_action, GenomeMeta meta);

/// The initial population: N root teams of team_min..team_maxInit fresh learners; TPGd teams get at
/// least two distinct atomic actions. Team i draws from stream (seed, purpose, stream_generation, i);
/// every team and learner gets provenance `provenance` (an SBBr phase's population is tagged with it).
void initial_population(Graph& g, const VariationContext& v, std::uint64_t seed,
                        Purpose purpose = Purpose::kInitialPopulation, std::uint64_t stream_generation = 0,
                        Provenance provenance = {}, std::uint32_t created_gen = 0);

/// Whether team mutation and hitchhiker removal keep TPGd's "at least two learners with different
/// actions" (thesis 2.5.2; `distinct_actions = "kept"`, the thesis-text profile).
bool keeps_distinct_actions(const VariationContext& v);

/// The number of distinct actions among team t's learners (an atomic action by its value, a team
/// pointer by its target), leaving out the learner at position `skip` (none by default).
std::size_t distinct_actions(const Graph& g, TeamId t, std::size_t skip = static_cast<std::size_t>(-1));

/// Counts of what one mutation round did (for tests and statistics).
struct MutationStats {
  std::uint32_t deleted = 0, added = 0, mutated = 0;
};

/// One full mutation round on team `t` (a fresh clone): delete, add, mutate learners.
MutationStats mutate_team(Graph& g, TeamId t, const Pools& pools, const VariationContext& v, Rng& rng,
                          std::uint32_t generation);

/// Rampancy (thesis 4.4, tpg-semantics.md section 3): the number of full mutation rounds a child
/// gets in generation g of its population: uniform in [r_min, r_max] (one draw from `rng`) when
/// freq > 0, g > 0 and g mod freq == 0, else 1 (no draw). g counts the population's own generations:
/// the TPG population's and each SBBr phase's separately, as PyTPG's separate trainers did.
std::uint32_t mutation_rounds(const Rampancy& r, std::uint32_t g, Rng& rng);

/// Clones `parent` into a new root team (same learners, new meta).
TeamId clone_team(Graph& g, TeamId parent, std::uint32_t generation);

}  // namespace tpg
