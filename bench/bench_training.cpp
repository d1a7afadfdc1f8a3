// Training throughput of Trainer::run_generation on Pendulum-v1 TPGr (N = 200, e = 5, full 200-step
// episodes) with 1 and 2 evaluation threads. Results do not depend on the thread count, so both runs
// do exactly the same work: the same generations, agents and episodes.
//
// Each benchmark builds a fresh run, plays generation 0 untimed (it evaluates all N agents, later
// generations only the N * gap new ones), then times kGenerationsPerIteration generations per
// iteration. Wall-clock time is reported (UseRealTime), since the work runs on TBB worker threads.

#include <benchmark/benchmark.h>

#include <unistd.h>
#include <filesystem>
#include <string>

#include "tpg/evolve/trainer.hpp"

namespace tpg::bench {
namespace {

constexpr int kGenerationsPerIteration = 4;
constexpr int kIterations = 5;  // fixed, so the 1- and 2-thread runs play the same generations 1..20

constexpr const char* kConfig = R"(
profile = "pytpg"
algorithm = "tpg"
action = "program"
env = "Pendulum-v1"
frames = 0
seed = 1
checkpoint_every = 0
N = 200
G = 1000
gap = 0.5
e = 5
rampancy = [5, 1, 3]
team_min = 2
team_max = 4
team_maxInit = 2
act_atom = 0.8
prog_maxInit = 64
prog_regs = 8
actProg_maxInit = 64
actProg_regs = 8

[env_params]
g = 10.0
)";

void BM_Training(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const RunConfig config = parse_config(kConfig, "bench_training");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("tpg_bench_training_" + std::to_string(::getpid()) + "_" + std::to_string(threads));
  std::filesystem::remove_all(dir);
  double steps = 0;
  std::uint32_t evaluated = 0;
  {
    Trainer trainer(config, dir, threads);
    trainer.run_generation();  // generation 0, untimed
    const double steps_per_episode = trainer.env().max_episode_steps;
    for (auto _ : state) {
      for (int k = 0; k < kGenerationsPerIteration; ++k) {
        const GenerationStats st = trainer.run_generation();
        evaluated += st.evaluated;
        // e training episodes per evaluated agent, plus the champion's traced episode.
        steps += (static_cast<double>(st.evaluated) * config.evo.e + 1.0) * steps_per_episode;
      }
    }
  }
  std::filesystem::remove_all(dir);
  state.counters["env_steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["s_per_gen"] = benchmark::Counter(
      kGenerationsPerIteration, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["agents_per_gen"] = static_cast<double>(evaluated) / (kIterations * kGenerationsPerIteration);
}

BENCHMARK(BM_Training)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(kIterations)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace tpg::bench

BENCHMARK_MAIN();
