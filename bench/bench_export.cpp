// Exported C vs the interpreter (issue 17; docs/benchmarks.md section 12): ns per decision of the
// thesis-sized TPGr agent of bench_decision (30 inputs from the same input bank, registers reset
// every 200 decisions), and of the committed BipedalWalker champions on observations recorded from
// their own episodes. Each pair does the same work: the decision and the output mapping (Box
// clipping); "+ periodic" adds the six periodic inputs that the wrapper computes every step. The
// fixtures check that both sides choose the same actions before anything is timed.

#include <benchmark/benchmark.h>

#include <cstring>

#include "bench_common.hpp"
#include "gp_champion.h"
#include "gp_champion_wrapped.h"
#include "thesis_agent.h"
#include "tpg/envs/registry.hpp"
#include "tpg/eval/output_mapping.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/io/files.hpp"
#include "tpgr_champion.h"
#include "tpgr_champion_wrapped.h"

namespace tpg::bench {
namespace {

constexpr std::size_t kEpisode = 200;
constexpr std::size_t kInputVectors = 1024;

/// An exported agent's entry points, so one benchmark body serves every file.
template <class State>
struct Exported {
  void (*reset)(State*, std::uint64_t);
  std::int64_t (*act)(State*, const double*, double*);
};

struct ThesisFixture {
  Agent agent = make_agent();
  std::vector<double> inputs = input_bank(kInputVectors, 2);
  bool agrees = true;
  const double* obs(std::size_t i) const { return inputs.data() + (i % kInputVectors) * kInputs; }
  ThesisFixture() {
    ExecutionContext ctx;
    ctx.bind(agent.policy);
    OutputMapping map(ActionSpace::box(std::vector<double>(kActions, -1.0), std::vector<double>(kActions, 1.0)));
    thesis_agent_state s;
    double out[kActions];
    NullTracer t;
    for (std::size_t i = 0; i < 10 * kInputVectors; ++i) {
      if (i % kEpisode == 0) {
        ctx.reset_registers();
        thesis_agent_reset(&s, 0);
      }
      const Action a = map.map(ctx.decide(agent.policy, obs(i), t));
      thesis_agent_act(&s, obs(i), out);
      agrees = agrees && std::memcmp(a.continuous.data(), out, sizeof out) == 0;
    }
  }
};

const ThesisFixture& thesis() {
  static const ThesisFixture f;
  return f;
}

void BM_ThesisAgent_Interpreted(benchmark::State& state) {
  const ThesisFixture& f = thesis();
  if (!f.agrees) return state.SkipWithError("the exported agent disagrees with the interpreter");
  ExecutionContext ctx;
  ctx.bind(f.agent.policy);
  OutputMapping map(ActionSpace::box(std::vector<double>(kActions, -1.0), std::vector<double>(kActions, 1.0)));
  NullTracer t;
  std::size_t i = 0;
  for (auto _ : state) {
    if (i % kEpisode == 0) ctx.reset_registers();
    const Action a = map.map(ctx.decide(f.agent.policy, f.obs(i++), t));
    benchmark::DoNotOptimize(a.continuous[0]);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_ThesisAgent_Exported(benchmark::State& state) {
  const ThesisFixture& f = thesis();
  if (!f.agrees) return state.SkipWithError("the exported agent disagrees with the interpreter");
  thesis_agent_state s;
  double out[kActions];
  std::size_t i = 0;
  for (auto _ : state) {
    if (i % kEpisode == 0) thesis_agent_reset(&s, 0);
    thesis_agent_act(&s, f.obs(i++), out);
    benchmark::DoNotOptimize(out[0]);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

/// A champion's own observations: episodes on seeds 0, 1, ... played by the interpreter until
/// 10,000 decisions, full observations (periodic inputs included) stored back to back.
struct ChampionFixture {
  AgentFile file;
  Policy policy;
  std::size_t dim = 0, base = 0;
  std::vector<double> obs;
  std::vector<std::uint8_t> starts;  ///< 1 where an episode starts
  std::vector<std::uint32_t> steps;  ///< the step within its episode (the periodic inputs' clock)
  explicit ChampionFixture(const std::string& name) : file(read_agent_file(std::string(TPG_DATA_DIR) + "/" + name)) {
    policy = agent_policy(file.graph, file.root, file.config);
    const std::unique_ptr<Env> env = make_env(file.config.env);
    dim = env->info().observation.dim;
    base = dim - kPeriodicInputCount;
    std::vector<double> o(dim);
    ExecutionContext ctx;
    OutputMapping map(env->info().action);
    NullTracer t;
    for (std::uint64_t seed = 0; starts.size() < 10000; ++seed) {
      env->reset(seed, o);
      ctx.bind(policy);
      for (std::uint32_t k = 0; k < env->info().max_episode_steps && starts.size() < 10000; ++k) {
        obs.insert(obs.end(), o.begin(), o.end());
        starts.push_back(k == 0);
        steps.push_back(k);
        const StepResult r = env->step(map.map(ctx.decide(policy, o.data(), t)), o);
        if (r.terminated || r.truncated) break;
      }
    }
  }
  std::size_t size() const { return starts.size(); }
};

const ChampionFixture& champion(int which) {
  static const ChampionFixture tpgr("bipedal_tpgr_seed1.json"), gp("bipedal_gp_seed1.json");
  return which == 0 ? tpgr : gp;
}

template <bool kPeriodic>
void interpreted(benchmark::State& state, const ChampionFixture& f) {
  ExecutionContext ctx;
  ctx.bind(f.policy);
  OutputMapping map(env_info(f.file.config.env).action);
  NullTracer t;
  std::vector<double> buf(f.dim);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % f.size();
    if (f.starts[k]) ctx.bind(f.policy);
    const double* o = f.obs.data() + k * f.dim;
    if constexpr (kPeriodic) {  // what the wrapper adds to every step
      std::memcpy(buf.data(), o, f.base * sizeof(double));
      periodic_inputs(f.file.config.env.periodic_inputs, f.steps[k], buf.data() + f.base);
      o = buf.data();
    }
    const Action a = map.map(ctx.decide(f.policy, o, t));
    benchmark::DoNotOptimize(a.continuous[0]);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

template <class State>
void exported(benchmark::State& state, const ChampionFixture& f, Exported<State> e) {
  // Agreement first, over the whole recording.
  {
    ExecutionContext ctx;
    OutputMapping map(env_info(f.file.config.env).action);
    NullTracer t;
    State s;
    double out[4];
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (f.starts[k]) {
        ctx.bind(f.policy);
        e.reset(&s, 0);
      }
      const double* o = f.obs.data() + k * f.dim;
      const Action a = map.map(ctx.decide(f.policy, o, t));
      e.act(&s, o, out);
      if (std::memcmp(a.continuous.data(), out, sizeof out) != 0)
        return state.SkipWithError("the exported agent disagrees with the interpreter");
    }
  }
  State s;
  double out[4];
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % f.size();
    if (f.starts[k]) e.reset(&s, 0);
    e.act(&s, f.obs.data() + k * f.dim, out);
    benchmark::DoNotOptimize(out[0]);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_TpgrChampion_Interpreted(benchmark::State& s) { interpreted<false>(s, champion(0)); }
void BM_TpgrChampion_Exported(benchmark::State& s) {
  exported<tpgr_champion_state>(s, champion(0), {tpgr_champion_reset, tpgr_champion_act});
}
void BM_TpgrChampion_InterpretedPlusPeriodic(benchmark::State& s) { interpreted<true>(s, champion(0)); }
void BM_TpgrChampion_ExportedPlusPeriodic(benchmark::State& s) {
  exported<tpgr_champion_wrapped_state>(s, champion(0), {tpgr_champion_wrapped_reset, tpgr_champion_wrapped_act});
}
void BM_GpChampion_Interpreted(benchmark::State& s) { interpreted<false>(s, champion(1)); }
void BM_GpChampion_Exported(benchmark::State& s) {
  exported<gp_champion_state>(s, champion(1), {gp_champion_reset, gp_champion_act});
}
void BM_GpChampion_InterpretedPlusPeriodic(benchmark::State& s) { interpreted<true>(s, champion(1)); }
void BM_GpChampion_ExportedPlusPeriodic(benchmark::State& s) {
  exported<gp_champion_wrapped_state>(s, champion(1), {gp_champion_wrapped_reset, gp_champion_wrapped_act});
}

BENCHMARK(BM_ThesisAgent_Interpreted);
BENCHMARK(BM_ThesisAgent_Exported);
BENCHMARK(BM_TpgrChampion_Interpreted);
BENCHMARK(BM_TpgrChampion_Exported);
BENCHMARK(BM_TpgrChampion_InterpretedPlusPeriodic);
BENCHMARK(BM_TpgrChampion_ExportedPlusPeriodic);
BENCHMARK(BM_GpChampion_Interpreted);
BENCHMARK(BM_GpChampion_Exported);
BENCHMARK(BM_GpChampion_InterpretedPlusPeriodic);
BENCHMARK(BM_GpChampion_ExportedPlusPeriodic);

}  // namespace
}  // namespace tpg::bench

BENCHMARK_MAIN();
