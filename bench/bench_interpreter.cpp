// Interpreter cost per executed instruction (tpg::execute), for three op sets and three program
// lengths. Every instruction is executed: code is lowered with lower_all, so no intron is removed.
//
// Arguments: /L/P = program length L, P different programs run in turn. P = 1 lets the branch
// predictor learn the whole op sequence (one hot program); P = 32 programs of random code (up to
// 8,192 instructions in turn) are closer to a population of agents, where the dispatch branch is
// mostly unpredictable.

#include <benchmark/benchmark.h>

#include <array>

#include "bench_common.hpp"
#include "tpg/core/interpreter.hpp"

namespace tpg::bench {
namespace {

// Runs per "episode": registers persist from run to run (registers = "episode", the default) and are
// zeroed every kEpisode runs, so they do not all saturate at +-max or 0 in a long benchmark.
constexpr std::size_t kEpisode = 200;
constexpr std::size_t kInputVectors = 256;

void interpreter(benchmark::State& state, const std::vector<Op>& ops) {
  const auto length = static_cast<std::size_t>(state.range(0));
  const auto programs = static_cast<std::size_t>(state.range(1));
  Rng rng = make_stream(kSeed, Purpose::kInitialPopulation, 1, length);
  std::vector<std::vector<ExecInstruction>> code;
  for (std::size_t p = 0; p < programs; ++p) code.push_back(random_exec_code(ops, length, rng));
  const std::vector<double> inputs = input_bank(kInputVectors, 1);

  std::array<double, kRegisters> reg{};
  std::size_t run = 0, p = 0, in = 0;
  for (auto _ : state) {
    if (run++ % kEpisode == 0) reg.fill(0.0);
    execute(code[p].data(), length, reg.data(), inputs.data() + in * kInputs);
    benchmark::DoNotOptimize(reg);
    if (++p == programs) p = 0;
    if (++in == kInputVectors) in = 0;
  }
  const auto executed = static_cast<double>(length);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * length));
  // Instructions per second, inverted: seconds per instruction (printed as "1.23ns"; JSON holds seconds).
  state.counters["ns_per_inst"] =
      benchmark::Counter(executed, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"L", "P"});
  for (std::int64_t programs : {1, 32})
    for (std::int64_t length : {16, 64, 256}) b->Args({length, programs});
}

void BM_Interpreter_Arith(benchmark::State& s) { interpreter(s, arithmetic_ops()); }
void BM_Interpreter_Pytpg(benchmark::State& s) { interpreter(s, pytpg_ops()); }
void BM_Interpreter_Full(benchmark::State& s) { interpreter(s, full_ops()); }
BENCHMARK(BM_Interpreter_Arith)->Apply(args);
BENCHMARK(BM_Interpreter_Pytpg)->Apply(args);
BENCHMARK(BM_Interpreter_Full)->Apply(args);

}  // namespace
}  // namespace tpg::bench

BENCHMARK_MAIN();
