// Selection + variation of one generation at N = 360 (TPGr, the thesis's BipedalWalker parameters,
// pytpg profile): truncate_roots followed by the refill of Trainer::refill (roots mode), on a
// population aged by 20 generations with random fitness. Evaluation is not included.
//
// /rampant:0 times an ordinary generation (one mutation round per child); /rampant:1 a rampant one
// (rampancy (5,5,5): every 5th generation each child gets 5 rounds). A run of the thesis's schedule
// costs on average (4 * ordinary + rampant) / 5 per generation.

#include <benchmark/benchmark.h>

#include "bench_common.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/evolve/selection.hpp"
#include "tpg/evolve/variation.hpp"

namespace tpg::bench {
namespace {

constexpr std::uint32_t kAgeGenerations = 20;

// Table 6.1 / tpg-semantics.md section 9, harness (pytpg) values.
constexpr const char* kConfig = R"(
profile = "pytpg"
algorithm = "tpg"
action = "program"
env = "Pendulum-v1"
seed = 7
N = 360
gap = 0.5
e = 5
rampancy = [5, 5, 5]
team_min = 2
team_max = 4
team_maxInit = 2
lrnr_del = 0.3
lrnr_add = 0.3
lrnr_mut = 0.7
prog_mut = 0.5
act_mut = 0.7
act_atom = 0.8
prog_maxInit = 128
prog_regs = 8
actProg_maxInit = 128
actProg_regs = 8
inst_del = 0.5
inst_add = 0.5
inst_swp = 0.5
inst_mut = 0.5
)";

// Pendulum's facts with BipedalWalker's shape: 30 inputs (24 values + 6 periodic), Box(4) actions.
// Variation only reads the action space and the input count.
EnvInfo walker_like_env() {
  EnvInfo env = env_info(EnvSpec{"Pendulum-v1", {}});
  env.observation.dim = kInputs;
  env.observation.low.assign(kInputs, -1e9);
  env.observation.high.assign(kInputs, 1e9);
  env.action = ActionSpace::box(std::vector<double>(kActions, -1.0), std::vector<double>(kActions, 1.0));
  return env;
}

// Trainer::refill for TPG in roots mode, from the public functions (same streams, same order).
std::uint32_t refill(Graph& g, const RunConfig& config, const VariationContext& v, std::uint32_t generation,
                     bool rampant) {
  Pools pools;
  pools.learners = g.learner_ids();
  pools.teams = g.team_ids();
  const std::vector<TeamId> parents = g.roots();
  const Rampancy& ramp = config.evo.rampancy;
  std::uint32_t child = 0;
  while (g.num_roots() < config.evo.N) {
    Rng rng = make_stream(config.seed, Purpose::kMutation, generation, child);
    const TeamId parent = parents[rng.index(parents.size())];
    const std::uint32_t rounds =
        rampant ? static_cast<std::uint32_t>(rng.integers(ramp.r_min, static_cast<std::int64_t>(ramp.r_max) + 1)) : 1;
    const TeamId c = clone_team(g, parent, generation);
    for (std::uint32_t r = 0; r < rounds; ++r) mutate_team(g, c, pools, v, rng, generation);
    ++child;
  }
  return child;
}

// Random fitness for every root that has none (the children of the last refill).
void random_fitness(Graph& g, std::uint64_t seed, std::uint32_t generation) {
  Rng rng = make_stream(seed, Purpose::kEpisodeSeeds, generation);
  for (TeamId r : g.roots())
    if (!g.team(r).fitness) g.team(r).fitness = rng.uniform(-100.0, 300.0);
}

bool rampant_generation(const RunConfig& c, std::uint32_t gen) {
  return c.evo.rampancy.freq > 0 && gen > 0 && gen % c.evo.rampancy.freq == 0;
}

struct Population {
  RunConfig config = parse_config(kConfig, "bench_generation");
  VariationContext variation = make_variation_context(config, walker_like_env());
  Graph aged;  // after generations 0..19 and random fitness for the last children

  Population() {
    initial_population(aged, variation, config.seed);
    for (std::uint32_t gen = 0; gen < kAgeGenerations; ++gen) {
      random_fitness(aged, config.seed, gen);
      truncate_roots(aged, config.evo.gap);
      refill(aged, config, variation, gen, rampant_generation(config, gen));
    }
    random_fitness(aged, config.seed, kAgeGenerations);
  }
};

const Population& population() {
  static const Population p;
  return p;
}

void BM_Generation(benchmark::State& state) {
  const Population& pop = population();
  const bool rampant = state.range(0) != 0;
  std::uint32_t children = 0;
  double learners = 0, teams = 0, genome = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Graph g = pop.aged;  // every iteration times the same generation
    state.ResumeTiming();
    truncate_roots(g, pop.config.evo.gap);
    children = refill(g, pop.config, pop.variation, kAgeGenerations, rampant);
    state.PauseTiming();
    teams = static_cast<double>(g.num_teams());
    learners = static_cast<double>(g.num_learners());
    std::size_t instructions = 0;
    for (LearnerId l : g.learner_ids())
      instructions += g.learner(l).bid.instructions.size() + g.learner(l).action_program.instructions.size();
    genome = static_cast<double>(instructions) / learners;
    benchmark::DoNotOptimize(g);
    g = Graph{};  // freeing the graph is not part of a generation
    state.ResumeTiming();
  }
  state.counters["time_per_gen"] =
      benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["children"] = children;
  state.counters["teams"] = teams;
  state.counters["learners"] = learners;
  state.counters["inst_per_learner"] = genome;
}

BENCHMARK(BM_Generation)->ArgName("rampant")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tpg::bench

BENCHMARK_MAIN();
