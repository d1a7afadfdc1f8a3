#pragma once
// Probabilistic indexed memory (thesis 5.4, eq. 5.1; tpg-semantics.md section 7), after Smith and
// Heywood: L columns of MaxReg cells. `write` copies a program's registers into columns chosen at
// random, the centre columns most often (short-term memory) and the outer ones rarely (long-term);
// `read` loads one cell into a register. The layout is derived from the config once; the cells are
// plain data (checkpointed); a MemoryView binds cells, layout and the write stream for one episode.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tpg/rng/streams.hpp"

namespace tpg {

/// (profile) What one write decides at random: whole columns (the thesis: "writes the contents of
/// the MaxReg register values to each column ... such that the probability of a write follows"
/// eq. 5.1) or each cell separately with its column's probability (PyTPG).
enum class MemoryWrite : std::uint8_t { kColumn, kCell };

/// The probability shape over the offset c of a column from the centre. kQuadratic is eq. 5.1,
/// alpha - (beta c)^2; the two others are PyTPG's alternatives, 1 / (pi (c^2 + 1)) and
/// 0.25 / (0.5 pi (c^2 + 0.25)).
enum class MemoryProfile : std::uint8_t { kQuadratic, kCauchy, kCauchyNarrow };

/// Where a memory lives (tpg-semantics.md section 7): off; one memory per chain of agents carried
/// across agents and generations (the thesis's population-wide memory); reset before each agent;
/// reset before each episode.
enum class MemoryScope : std::uint8_t { kOff, kPopulation, kAgent, kEpisode };

const char* to_string(MemoryWrite w);
const char* to_string(MemoryProfile p);
const char* to_string(MemoryScope s);

/// The memory's shape and write rule, immutable during a run.
struct MemoryLayout {
  std::uint32_t columns = 100;  ///< L (even)
  std::uint32_t rows = 8;       ///< MaxReg = prog_regs: cells per column
  MemoryWrite write = MemoryWrite::kColumn;
  std::vector<double> probability;  ///< per column: the chance that a write reaches it
  /// Per column: a write reaches it when next_uint32() < threshold = ceil(probability * 2^32): one
  /// buffered 32-bit draw (half a PCG64 step) and one integer compare per decision, so the
  /// probability is resolved to 2^-32 (the default 100 x 8 memory's write costs 50 PCG64 steps).
  std::vector<std::uint64_t> threshold;

  std::uint32_t cells() const { return columns * rows; }
};

/// Column c's offset from the centre: columns L/2-1-c and L/2+c share offset c (eq. 5.1's L/2 +- c).
std::uint32_t column_offset(std::uint32_t column, std::uint32_t columns);

/// The layout for L columns of `rows` cells; probabilities clamped to [0, 1].
MemoryLayout make_memory_layout(std::uint32_t columns, std::uint32_t rows, MemoryWrite write, MemoryProfile profile,
                                double alpha, double beta);

/// One episode's binding: the cells it reads and writes and the stream its writes draw from.
struct MemoryView {
  const MemoryLayout* layout = nullptr;
  double* cells = nullptr;  ///< layout->cells() values, column by column
  Rng rng;
};

/// WRITE: copies registers [0, n) (n <= rows; programs with fewer registers fill the first n cells of
/// a column) into the columns (or cells) the draws select.
void memory_write(MemoryView& m, const double* registers, std::uint32_t n);

/// The write stream of one episode, from the key the trainer gives the job.
Rng memory_stream(std::uint64_t key);

}  // namespace tpg
