// The config's probabilistic indexed memory (thesis 5.4, eq. 5.1; tpg-semantics.md section 7).
#include "config_internal.hpp"
#include "tpg/core/memory.hpp"

namespace tpg::config_detail {
namespace {

// Indexed-memory cells, memory_chains x memory_columns x prog_regs: 32 MiB of doubles, and a checkpoint
// holding them all as JSON (up to 29 bytes a cell) stays well under the 256 MiB the reader accepts.
constexpr std::uint64_t kMaxMemoryCells = std::uint64_t{1} << 22;

}  // namespace

void read_memory(const KeyReader& r, RunConfig& c) {
  MemoryConfig& m = c.memory;
  // tpg-semantics.md section 7: the memory's default scope is the population's; it is on when the
  // op set has read or write (and memory_scope = "off" then is an error, in check_memory).
  if (uses_memory_ops(c.ops)) m.scope = MemoryScope::kPopulation;
  r.get_enum("memory_scope", {MemoryScope::kOff, MemoryScope::kPopulation, MemoryScope::kAgent, MemoryScope::kEpisode},
             m.scope);
  r.get("memory_columns", m.columns);
  if (m.columns % 2 != 0)
    r.out_of_range("memory_columns", std::to_string(m.columns), r.entry("memory_columns").expect);
  r.get_enum("memory_write", {MemoryWrite::kColumn, MemoryWrite::kCell}, m.write);
  r.get_enum("memory_profile", {MemoryProfile::kQuadratic, MemoryProfile::kCauchy, MemoryProfile::kCauchyNarrow},
             m.profile);
  r.get("memory_alpha", m.alpha);
  // Finite: at column offset c = 0, eq. 5.1's (beta c)^2 with beta = inf is NaN. From beta = 1 on, every
  // column but the two middle ones has probability 0 already, so 1e6 takes nothing away.
  r.get("memory_beta", m.beta);
  r.get("memory_chains", m.chains);
}

void check_memory(const KeyReader& r, const RunConfig& c) {
  if (uses_memory_ops(c.ops) && !c.memory.on())
    r.fail(fmt::format(
        "key 'ops' includes the memory ops read / write, but memory_scope = \"off\"; expected memory_scope = "
        "\"population\" (the default with memory ops), \"agent\" or \"episode\" (the probabilistic indexed "
        "memory, thesis 5.4)"));
  const MemoryConfig& m = c.memory;
  const std::uint64_t cells = std::uint64_t{m.chains} * m.columns * c.evo.prog_regs;
  if (m.on() && cells > kMaxMemoryCells)
    r.fail(fmt::format("keys 'memory_chains' = {}, 'memory_columns' = {} and 'prog_regs' = {} ask for {} memory "
                       "cells; expected memory_chains x memory_columns x prog_regs <= {} (2^22, docs/files.md, limits)",
                       r.shown("memory_chains", m.chains), r.shown("memory_columns", m.columns),
                       r.shown("prog_regs", c.evo.prog_regs), cells, kMaxMemoryCells));
}

// The keys appear when the memory is on, or when one was set away from its default (so the file
// still parses back to c); files of runs without memory stay as they were.
void write_memory(TomlWriter& w, const RunConfig& c) {
  MemoryConfig memory_default;
  memory_default.write = c.profile == Profile::kPytpg ? MemoryWrite::kCell : MemoryWrite::kColumn;
  if (!c.memory.on() && c.memory == memory_default) return;
  const MemoryConfig& m = c.memory;
  w.heading("Probabilistic indexed memory (thesis 5.4, eq. 5.1): L columns of prog_regs cells");
  w.line("memory_scope", w.s(to_string(m.scope)));
  w.line("memory_columns", w.u(m.columns));
  w.line("memory_write", w.s(to_string(m.write)));
  w.line("memory_profile", w.s(to_string(m.profile)));
  w.line("memory_alpha", w.d(m.alpha));
  w.line("memory_beta", w.d(m.beta));
  w.line("memory_chains", w.u(m.chains));
}

}  // namespace tpg::config_detail
