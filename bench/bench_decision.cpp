// Decision latency of a thesis-sized TPGr agent (bench_common.hpp: 4 teams, 12 learners, 30-60
// instruction genomes, 30 inputs, 4 action outputs): ExecutionContext::decide on changing inputs,
// with NullTracer (the training path), with RecordingTracer (the cost of tracing), and against a
// copy of Algorithm 7 with no tracer hooks at all (so NullTracer's cost can be seen to be zero).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstring>

#include "bench_common.hpp"

namespace tpg::bench {
namespace {

constexpr std::size_t kEpisode = 200;  // decisions between register resets (Pendulum's episode)
constexpr std::size_t kInputVectors = 1024;

struct Fixture {
  Agent agent = make_agent();
  std::vector<double> inputs = input_bank(kInputVectors, 2);
  double instructions_per_decision = 0;
  double max_instructions = 0;  // the longest decision seen (the deepest path taken)
  double teams_per_decision = 0;
  bool reference_agrees = true;

  const double* obs(std::size_t decision) const { return inputs.data() + (decision % kInputVectors) * kInputs; }

  Fixture() {
    // One traced pass over the same input sequence the benchmarks see, outside any timed loop.
    const Policy& p = agent.policy;
    ExecutionContext ctx;
    ctx.bind(p);
    PlainContext plain(p);
    const std::size_t n = 10 * kInputVectors;
    std::uint64_t instructions = 0, visits = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (i % kEpisode == 0) {
        ctx.reset_registers();
        plain.reset_registers();
      }
      RecordingTracer tr;
      const Decision d = ctx.decide(p, obs(i), tr);
      const Decision e = plain.decide(p, obs(i));
      if (d.learner != e.learner || std::memcmp(d.action_registers, e.action_registers, kActions * sizeof(double)) != 0)
        reference_agrees = false;
      const std::uint64_t k = executed_instructions(p, tr);
      instructions += k;
      max_instructions = std::max(max_instructions, static_cast<double>(k));
      visits += tr.visits.size();
    }
    instructions_per_decision = static_cast<double>(instructions) / static_cast<double>(n);
    teams_per_decision = static_cast<double>(visits) / static_cast<double>(n);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void report(benchmark::State& state, const Fixture& f) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["ns_per_decision"] =
      benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["inst_per_decision"] = f.instructions_per_decision;
  state.counters["max_inst_per_decision"] = f.max_instructions;
  state.counters["teams_per_decision"] = f.teams_per_decision;
  state.counters["ns_per_inst"] = benchmark::Counter(
      f.instructions_per_decision, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Decide_NullTracer(benchmark::State& state) {
  const Fixture& f = fixture();
  const Policy& p = f.agent.policy;
  ExecutionContext ctx;
  ctx.bind(p);
  NullTracer tracer;
  std::size_t i = 0;
  for (auto _ : state) {
    if (i % kEpisode == 0) ctx.reset_registers();
    const Decision d = ctx.decide(p, f.obs(i++), tracer);
    benchmark::DoNotOptimize(d);
    benchmark::DoNotOptimize(d.action_registers[0]);
  }
  report(state, f);
}

void BM_Decide_RecordingTracer(benchmark::State& state) {
  const Fixture& f = fixture();
  const Policy& p = f.agent.policy;
  ExecutionContext ctx;
  ctx.bind(p);
  RecordingTracer tracer;
  std::size_t i = 0;
  for (auto _ : state) {
    // A fresh tracer per episode, as the trainer's traced runs use it (its vectors grow from empty).
    if (i % kEpisode == 0) {
      ctx.reset_registers();
      tracer = RecordingTracer{};
    }
    const Decision d = ctx.decide(p, f.obs(i++), tracer);
    benchmark::DoNotOptimize(d);
    benchmark::DoNotOptimize(d.action_registers[0]);
  }
  report(state, f);
}

void BM_Decide_NoTracerReference(benchmark::State& state) {
  const Fixture& f = fixture();
  if (!f.reference_agrees) {
    state.SkipWithError("the tracer-free copy of decide() disagrees with ExecutionContext::decide");
    return;
  }
  const Policy& p = f.agent.policy;
  PlainContext ctx(p);
  std::size_t i = 0;
  for (auto _ : state) {
    if (i % kEpisode == 0) ctx.reset_registers();
    const Decision d = ctx.decide(p, f.obs(i++));
    benchmark::DoNotOptimize(d);
    benchmark::DoNotOptimize(d.action_registers[0]);
  }
  report(state, f);
}

BENCHMARK(BM_Decide_NullTracer);
BENCHMARK(BM_Decide_RecordingTracer);
BENCHMARK(BM_Decide_NoTracerReference);

}  // namespace
}  // namespace tpg::bench

BENCHMARK_MAIN();
