// Probabilistic indexed memory (thesis 5.4; issue 13): one WRITE on the default 100 x 8 memory in
// both write rules (target <= 0.5 us; PyTPG's write took about 105 us), and READ against a register
// op (target: as cheap), each inside a program run by the interpreter.

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "tpg/core/interpreter.hpp"
#include "tpg/core/memory.hpp"
#include "tpg/core/program.hpp"

namespace tpg {
namespace {

void BM_MemoryWrite(benchmark::State& state) {
  const auto rule = state.range(0) == 0 ? MemoryWrite::kColumn : MemoryWrite::kCell;
  const MemoryLayout L = make_memory_layout(100, 8, rule, MemoryProfile::kQuadratic, 0.25, 0.01);
  std::vector<double> cells(L.cells(), 0.0);
  MemoryView v{&L, cells.data(), memory_stream(1)};
  double reg[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  for (auto _ : state) {
    memory_write(v, reg, 8);
    reg[0] += 1;
    benchmark::DoNotOptimize(cells.data());
  }
  state.SetLabel(rule == MemoryWrite::kColumn ? "column rule" : "cell rule");
}
BENCHMARK(BM_MemoryWrite)->Arg(0)->Arg(1);

// Deferred writes (issue 15): what an episode of ViZDoom's memory agents does, per write: W writes,
// W reads of random cells in between, and the flush at the episode's end (here every W writes),
// against the same sequence done at once. Arg: rule (0 column, 1 cell), deferred (0 / 1).
void BM_MemoryEpisodeMix(benchmark::State& state) {
  const auto rule = state.range(0) == 0 ? MemoryWrite::kColumn : MemoryWrite::kCell;
  const bool deferred = state.range(1) == 1;
  const MemoryLayout L = make_memory_layout(100, 8, rule, MemoryProfile::kQuadratic, 0.25, 0.01);
  std::vector<double> cells(L.cells(), 0.0);
  MemoryView v{&L, cells.data(), memory_stream(1)};
  PendingWrites pending;
  if (deferred) v.pending = &pending;
  constexpr int kWrites = 1000;  // about 3 decisions of an evolved TPGr agent of the quick study
  double reg[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  std::uint32_t cell = 0;
  double sink = 0;
  for (auto _ : state) {
    for (int k = 0; k < kWrites; ++k) {
      memory_write(v, reg, 8);
      reg[k % 8] += 1;
      cell = (cell * 1103515245u + 12345u) % L.cells();
      sink += memory_read(v, cell);
    }
    memory_flush(v);
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(state.iterations() * kWrites);
  state.SetLabel(std::string(rule == MemoryWrite::kColumn ? "column rule" : "cell rule") +
                 (deferred ? ", deferred" : ", at once") + ": per write + read");
}
BENCHMARK(BM_MemoryEpisodeMix)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1});

// 64 instructions of one kind in a row: reads of cells spread over the memory, or register adds.
void BM_Program(benchmark::State& state) {
  const bool read = state.range(0) == 1;
  const MemoryLayout L = make_memory_layout(100, 8, MemoryWrite::kColumn, MemoryProfile::kQuadratic, 0.25, 0.01);
  std::vector<double> cells(L.cells(), 0.5);
  MemoryView v{&L, cells.data(), memory_stream(1)};
  Program p;
  for (std::uint32_t k = 0; k < 64; ++k) {
    Instruction i;
    i.op = read ? Op::kRead : Op::kAdd;
    i.dest = static_cast<std::uint8_t>(k % 8);
    i.src = read ? (k * 97) % 800 : (k + 3) % 8;
    p.instructions.push_back(i);
  }
  // Every register is an output, so nothing is an intron.
  compile(p, ProgramShape{4, 8, 8, RegisterMode::kEpisode, L.cells()});
  double reg[8] = {};
  const double in[4] = {};
  for (auto _ : state) {
    execute(p, reg, in, &v);
    benchmark::DoNotOptimize(reg);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(p.effective.size()));
  state.SetLabel(read ? "64 reads" : "64 register adds");
}
BENCHMARK(BM_Program)->Arg(0)->Arg(1);

}  // namespace
}  // namespace tpg

BENCHMARK_MAIN();
