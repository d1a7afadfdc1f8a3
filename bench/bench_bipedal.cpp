// BipedalWalker-v3 speed (issue 3 item 6): env steps per second with random actions, against the same
// worlds stepped by bare b2World::Step with the same iterations (physics_step_only: the motor setters
// and the Step), and a full TPGr episode loop (agent + env) through the episode runner. A malloc
// counter (glibc's __libc_malloc behind our own malloc) shows whether a step allocates.

#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <vector>

#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/variation.hpp"
#include "tpg/rng/streams.hpp"

extern "C" void* __libc_malloc(std::size_t);
namespace {
std::atomic<std::uint64_t> g_mallocs{0};
}
// Counts every malloc of the process (Box2D allocates through b2Alloc = malloc, C++ through new).
extern "C" void* malloc(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}

namespace tpg::bench {
namespace {

// Random actions uniform in [-1, 1], fixed per seed, and the episode lengths they produce.
struct Workload {
  std::vector<double> actions;  // 4 per step
  std::vector<std::uint32_t> lengths;
};

const Workload& workload() {
  static const Workload w = [] {
    Workload w;
    BipedalWalker env;
    std::vector<double> obs(24);
    Rng rng = make_stream(1, Purpose::kEnvAction, 0, 0);
    for (std::uint64_t ep = 0; ep < 20; ++ep) {
      env.reset(ep, obs);
      std::uint32_t len = 0;
      for (;;) {
        double a[4];
        for (double& v : a) v = rng.uniform(-1.0, 1.0);
        w.actions.insert(w.actions.end(), a, a + 4);
        Action act;
        act.continuous = std::span<const double>(a, 4);
        ++len;
        const StepResult s = env.step(act, obs);
        if (s.terminated || s.truncated) break;
      }
      w.lengths.push_back(len);
    }
    return w;
  }();
  return w;
}

// Plays the workload's episodes; `full` = env.step, else the bare physics of the same worlds.
void play(benchmark::State& state, bool full) {
  const Workload& w = workload();
  BipedalWalker env;
  std::vector<double> obs(24);
  std::uint64_t steps = 0, mallocs_in_steps = 0;
  for (auto _ : state) {
    const double* a = w.actions.data();
    for (std::size_t ep = 0; ep < w.lengths.size(); ++ep) {
      state.PauseTiming();
      env.reset(ep, obs);
      state.ResumeTiming();
      const std::uint64_t m0 = g_mallocs.load();
      for (std::uint32_t t = 0; t < w.lengths[ep]; ++t, a += 4) {
        if (full) {
          Action act;
          act.continuous = std::span<const double>(a, 4);
          benchmark::DoNotOptimize(env.step(act, obs));
        } else {
          env.physics_step_only(std::span<const double>(a, 4));
        }
      }
      mallocs_in_steps += g_mallocs.load() - m0;
      steps += w.lengths[ep];
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["us_per_step"] =
      benchmark::Counter(static_cast<double>(steps) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["mallocs_per_step"] = static_cast<double>(mallocs_in_steps) / static_cast<double>(steps);
}

void BM_BipedalEnvStep(benchmark::State& state) { play(state, true); }
void BM_BipedalBareWorldStep(benchmark::State& state) { play(state, false); }
BENCHMARK(BM_BipedalEnvStep)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BipedalBareWorldStep)->Unit(benchmark::kMillisecond);

// reset(seed): a fresh b2World with terrain, clouds, walker and lidar, plus the settling step. At the
// start of training most episodes last ~100 steps, so reset's cost matters next to the steps'. Under
// callgrind a reset is ~1.2 M instructions: 55 % the settling b2World::Step (its first contact search
// over all 200 terrain edges), 38 % creating the terrain's fixtures (broad-phase proxy insertion).
template <class Walker>
void BM_BipedalReset(benchmark::State& state) {
  Walker env;
  std::vector<double> obs(24);
  std::uint64_t seed = 0;
  for (auto _ : state) env.reset(seed++ % 50, obs);
}
BENCHMARK(BM_BipedalReset<BipedalWalker>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BipedalReset<BipedalWalkerHardcore>)->Unit(benchmark::kMicrosecond);

// A TPGr agent of the initial population (30-input shape is not needed: the env's 24 inputs) played
// through the episode runner, as training does: decisions + output mapping + env steps.
void BM_BipedalTpgrEpisodeLoop(benchmark::State& state) {
  const RunConfig cfg = parse_config("env = \"BipedalWalker-v3\"\naction = \"program\"\nN = 8\n", "bench");
  const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
  Graph g;
  initial_population(g, v, 3);
  std::vector<Policy> policies;
  for (TeamId r : g.roots()) policies.push_back(agent_policy(g, r, cfg));
  auto runner = make_runner(cfg.env);
  std::uint64_t steps = 0, decisions = 0, seed = 0;
  for (auto _ : state) {
    for (const Policy& p : policies) {
      EvalJob job;
      job.env = cfg.env;
      job.seed = seed++ % 50;
      const EvalResult r = runner->run(p, job);
      steps += r.length;
      decisions += r.decisions;
    }
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["mean_episode_length"] =
      static_cast<double>(steps) / static_cast<double>(state.iterations() * policies.size());
  state.counters["decisions_per_step"] = static_cast<double>(decisions) / static_cast<double>(steps);
}
BENCHMARK(BM_BipedalTpgrEpisodeLoop)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tpg::bench

BENCHMARK_MAIN();
