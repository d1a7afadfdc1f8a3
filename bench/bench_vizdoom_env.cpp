// The whole ViZDoom-scenario environment per frame (issue 5 item 6): game tics + render + the packed
// 19,200-double observation, frame skip 1, so one step = one rendered frame. Buttons come from the
// scripted policy (monsters awake, shots, pickups: the busy case) or are random; episodes restart
// when they end, inside the timed loop (a reset renders a frame too and is counted as one).
//
//   build-bench/bench/bench_vizdoom_env --benchmark_min_time=2s
//
// Reports frames/s per core (one thread). Art: Freedoom (freedoom2.wad) when installed, else the
// built-in flat colours; the label says which.

#include <benchmark/benchmark.h>

#include <vector>

#include "tpg/envs/vizdoom/art.hpp"
#include "tpg/envs/vizdoom/scripted_policies.hpp"
#include "tpg/envs/vizdoom/vizdoom_env.hpp"

namespace {

using tpg::vizdoom::Scenario;

void BM_VizdoomFrame(benchmark::State& state) {
  const auto scenario = static_cast<Scenario>(state.range(0));
  const bool scripted = state.range(1) != 0;
  const double width = static_cast<double>(state.range(2));
  tpg::VizdoomEnv env(scenario, {{"frame_skip", 1}, {"width", width}});
  const tpg::vizdoom::ScriptedPolicy policy(scenario, env.frame_skip());
  std::vector<double> obs(env.info().observation.dim);
  std::uint64_t seed = 0, x = 88172645463325252ull;
  env.reset(seed, obs);
  std::uint32_t steps = 0;
  for (auto _ : state) {
    tpg::Action a;
    if (scripted) {
      a.buttons = policy(env.game());
    } else {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      a.buttons = x;
    }
    const tpg::StepResult r = env.step(a, obs);
    benchmark::DoNotOptimize(obs.data());
    if (r.terminated || r.truncated || ++steps >= env.info().max_episode_steps) {
      env.reset(++seed, obs);
      steps = 0;
    }
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(std::string(env.config().name) + (scripted ? " scripted" : " random") +
                 (tpg::vizdoom::default_art()->from_wad() ? " freedoom" : " fallback-art"));
}
BENCHMARK(BM_VizdoomFrame)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {1, 0}, {160}})
    ->Args({1, 1, 320})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
