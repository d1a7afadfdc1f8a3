// Loading an agent file whose root team holds 1k ... 1M learners (issue 31: the JSON parse and the
// duplicate check were quadratic, and a 300,000-learner team hung every reader): parse_agent_file on
// text already in memory (JSON parsing, graph_from with its checks, check_actions, compile_all), then
// the flattened Policy every command builds next. Reported per learner: the time at 1M must stay
// within 2x of 1k.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <vector>

#include "big_agent.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/io/files.hpp"

namespace tpg::bench {
namespace {

constexpr std::uint32_t kSizes[] = {1000, 10000, 100000, 1000000};

// All four files are built before the first timed load, whichever size runs first: building the
// largest grows the heap, and a size timed before that would pay page faults the others do not.
const std::string& agent_text(std::uint32_t learners) {
  static const std::map<std::uint32_t, std::string> texts = [] {
    std::map<std::uint32_t, std::string> t;
    for (std::uint32_t n : kSizes) t.emplace(n, big_team_agent_text(TPG_BASE_AGENT, n));
    return t;
  }();
  return texts.at(learners);
}

// The machine these run on is shared: run with --benchmark_repetitions and read the minimum.
double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

void set_counters(benchmark::State& state, std::uint32_t learners, std::size_t bytes) {
  state.counters["learners"] = learners;
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
  // CPU seconds per learner (kIsIterationInvariantRate | kInvert: CPU time / (iterations x learners)).
  state.counters["per_learner"] = benchmark::Counter(
      static_cast<double>(learners), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The whole load of `tpg eval` / `inspect` / `export` before any episode: parse, check, compile.
void BM_ParseAgentFile(benchmark::State& state) {
  const auto learners = static_cast<std::uint32_t>(state.range(0));
  const std::string& text = agent_text(learners);
  for (auto _ : state) {
    AgentFile f = parse_agent_file(text, "big.json");
    benchmark::DoNotOptimize(f.graph.num_learners());
  }
  set_counters(state, learners, text.size());
}
BENCHMARK(BM_ParseAgentFile)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", min_of);

// Writing it back (agent_file_json, what training does with its champion every generation and with
// its top agents at each checkpoint): the teams and learners are written straight as text.
void BM_WriteAgentFile(benchmark::State& state) {
  const auto learners = static_cast<std::uint32_t>(state.range(0));
  const AgentFile f = parse_agent_file(agent_text(learners), "big.json");
  const EnvInfo env = env_info(f.config.env);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = agent_file_json(f, env);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  set_counters(state, learners, bytes);
}
BENCHMARK(BM_WriteAgentFile)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", min_of);

// Load and flatten: what every command does before it plays the agent.
void BM_LoadAndFlatten(benchmark::State& state) {
  const auto learners = static_cast<std::uint32_t>(state.range(0));
  const std::string& text = agent_text(learners);
  for (auto _ : state) {
    AgentFile f = parse_agent_file(text, "big.json");
    Policy p = agent_policy(f.graph, f.root, f.config);
    benchmark::DoNotOptimize(p.learners.size());
  }
  set_counters(state, learners, text.size());
}
BENCHMARK(BM_LoadAndFlatten)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", min_of);

// The graph checks alone, on a graph already loaded (check_invariants: the duplicate check was here).
void BM_CheckInvariants(benchmark::State& state) {
  const auto learners = static_cast<std::uint32_t>(state.range(0));
  const AgentFile f = parse_agent_file(agent_text(learners), "big.json");
  for (auto _ : state) {
    std::string bad = f.graph.check_invariants();
    benchmark::DoNotOptimize(bad);
  }
  set_counters(state, learners, 0);
}
BENCHMARK(BM_CheckInvariants)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", min_of);

}  // namespace
}  // namespace tpg::bench

BENCHMARK_MAIN();
