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

#include "tpg/params/run_config.hpp"
#include "tpg/rng/streams.hpp"

namespace tpg {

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

/// Deferred writes (issue 15 item 3). A write under the cell rule draws L x n numbers (800 for the
/// default memory: 2.3 us, most of a ViZDoom decision's time), yet most cells it might reach are
/// written again before anyone reads them. A write is therefore only recorded (where the write
/// stream stood, and the registers) and the stream skipped past its draws; a read resolves its cell
/// by looking at the recorded writes from the newest back, computing only the draw that decides
/// that cell (NumpyGenerator::peek_uint32), until one reached it; `memory_flush` resolves every
/// cell the same way and empties the record. A cell's value is the registers of the last write that
/// reached it, whichever order the draws are made in, so the cells and the stream end exactly as
/// with the writes done at once (tested bit for bit).
struct PendingWrites {
  struct Entry {
    NumpyGenerator::Position start;  ///< the write stream before this write's draws
    std::uint32_t n = 0;             ///< registers written (draws per column under the cell rule)
  };
  std::vector<Entry> entries;
  std::vector<double> registers;  ///< entries.size() x rows: each write's registers
  void clear() {
    entries.clear();
    registers.clear();
  }
};

/// One episode's binding: the cells it reads and writes and the stream its writes draw from.
struct MemoryView {
  const MemoryLayout* layout = nullptr;
  double* cells = nullptr;  ///< layout->cells() values, column by column
  Rng rng;
  /// Non-null: writes are deferred into it (the episode runner's; flushed when the episode ends);
  /// null: each write is done at once. `cells` is only up to date after memory_flush.
  PendingWrites* pending = nullptr;
};

/// WRITE: copies registers [0, n) (n <= rows; programs with fewer registers fill the first n cells of
/// a column) into the columns (or cells) the draws select.
void memory_write(MemoryView& m, const double* registers, std::uint32_t n);

/// The value of cell `cell` (< layout->cells()), deferred writes included.
double memory_resolve(const MemoryView& m, std::uint32_t cell);
inline double memory_read(const MemoryView& m, std::uint32_t cell) {
  return m.pending == nullptr || m.pending->entries.empty() ? m.cells[cell] : memory_resolve(m, cell);
}

/// Applies the deferred writes to `cells` and empties the record (nothing without one).
void memory_flush(MemoryView& m);

/// The write stream of one episode, from the key the trainer gives the job.
Rng memory_stream(std::uint64_t key);

}  // namespace tpg
