#include "tpg/core/memory.hpp"

#include "tpg/util/step_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tpg {


const char* to_string(MemoryWrite w) { return w == MemoryWrite::kColumn ? "column" : "cell"; }

const char* to_string(MemoryProfile p) {
  switch (p) {
    case MemoryProfile::kQuadratic:
      return "quadratic";
    case MemoryProfile::kCauchy:
      return "cauchy";
    case MemoryProfile::kCauchyNarrow:
      return "cauchy_narrow";
  }
  return "?";
}

const char* to_string(MemoryScope s) {
  switch (s) {
    case MemoryScope::kOff:
      return "off";
    case MemoryScope::kPopulation:
      return "population";
    case MemoryScope::kAgent:
      return "agent";
    case MemoryScope::kEpisode:
      return "episode";
  }
  return "?";
}

std::uint32_t column_offset(std::uint32_t column, std::uint32_t columns) {
  const std::uint32_t half = columns / 2;
  return column < half ? half - 1 - column : column - half;
}

MemoryLayout make_memory_layout(std::uint32_t columns, std::uint32_t rows, MemoryWrite write, MemoryProfile profile,
                                double alpha, double beta) {
  MemoryLayout m;
  m.columns = columns;
  m.rows = rows;
  m.write = write;
  for (std::uint32_t k = 0; k < columns; ++k) {
    const double c = column_offset(k, columns);
    double p = 0;
    switch (profile) {
      case MemoryProfile::kQuadratic:
        p = alpha - (beta * c) * (beta * c);
        break;
      case MemoryProfile::kCauchy:
        p = 1.0 / (std::numbers::pi * (c * c + 1.0));
        break;
      case MemoryProfile::kCauchyNarrow:
        p = 0.25 / (0.5 * std::numbers::pi * (c * c + 0.25));
        break;
    }
    p = std::clamp(p, 0.0, 1.0);
    m.probability.push_back(p);
    // u < ceil(p * 2^32) for a uniform 32-bit u: probability ceil(p 2^32) / 2^32, within 2^-32 of p;
    // p = 0 never writes, p = 1 always.
    m.threshold.push_back(static_cast<std::uint64_t>(std::ceil(std::ldexp(p, 32))));
  }
  return m;
}

namespace {

// The writes done at once (no PendingWrites record).
void write_cells(MemoryView& m, const double* registers, std::uint32_t n) {
  const MemoryLayout& L = *m.layout;
  n = std::min(n, L.rows);
  double* col = m.cells;
  if (L.write == MemoryWrite::kColumn) {
    for (std::uint32_t k = 0; k < L.columns; ++k, col += L.rows)
      if (m.rng.next_uint32() < L.threshold[k]) std::copy(registers, registers + n, col);
  } else {
    for (std::uint32_t k = 0; k < L.columns; ++k, col += L.rows) {
      const std::uint64_t t = L.threshold[k];
      for (std::uint32_t r = 0; r < n; ++r)
        if (m.rng.next_uint32() < t) col[r] = registers[r];
    }
  }
}

// A deferred write is resolved for one cell at a time; past this many the record is flushed, so a
// read never looks back further (a flush costs about one look-back per cell and write reached).
constexpr std::size_t kMaxPending = 4096;

// Whether deferred write `e` reached cell (column, row): the one draw that decides it.
bool reached(const MemoryView& m, const PendingWrites::Entry& e, std::uint32_t column, std::uint32_t row) {
  const MemoryLayout& L = *m.layout;
  if (row >= e.n) return false;
  const std::uint64_t draw = L.write == MemoryWrite::kColumn ? column : std::uint64_t{column} * e.n + row;
  return m.rng.peek_uint32(e.start, draw) < L.threshold[column];
}

}  // namespace

void memory_write(MemoryView& m, const double* registers, std::uint32_t n) {
  // Timed only when a benchmark switches step_profile on (one predictable branch otherwise).
  const bool prof = step_profile::on();
  const std::uint64_t t0 = prof ? step_profile::now_ns() : 0;
  if (m.pending != nullptr) {
    const MemoryLayout& L = *m.layout;
    n = std::min(n, L.rows);
    PendingWrites& p = *m.pending;
    if (p.entries.size() >= kMaxPending) memory_flush(m);
    p.entries.push_back({m.rng.position(), n});
    p.registers.insert(p.registers.end(), registers, registers + n);
    p.registers.resize(p.entries.size() * L.rows, 0.0);
    m.rng.skip_uint32(L.write == MemoryWrite::kColumn ? L.columns : std::uint64_t{L.columns} * n);
  } else {
    write_cells(m, registers, n);
  }
  if (prof) step_profile::pending_memory_ns += step_profile::now_ns() - t0;
}

double memory_resolve(const MemoryView& m, std::uint32_t cell) {
  const std::uint32_t rows = m.layout->rows, column = cell / rows, row = cell % rows;
  const PendingWrites& p = *m.pending;
  for (std::size_t k = p.entries.size(); k-- > 0;)
    if (reached(m, p.entries[k], column, row)) return p.registers[k * rows + row];
  return m.cells[cell];
}

void memory_flush(MemoryView& m) {
  if (m.pending == nullptr || m.pending->entries.empty()) return;
  const std::uint32_t cells = m.layout->cells();
  for (std::uint32_t c = 0; c < cells; ++c) m.cells[c] = memory_resolve(m, c);
  m.pending->clear();
}

Rng memory_stream(std::uint64_t key) { return make_stream(key, Purpose::kMemoryWrite, 0, 0); }

}  // namespace tpg
