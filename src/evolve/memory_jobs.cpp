// The probabilistic indexed memory in the generation loop (thesis 5.4; tpg-semantics.md section 7):
// which memory each evaluation job and each traced episode reads and writes, by the memory scope, and
// the write keys, drawn per (generation, batch, job) so no draw depends on scheduling. The memory
// itself (layout, reads, probabilistic writes) is core/memory.cpp.
#include <algorithm>

#include "tpg/core/memory.hpp"
#include "tpg/evolve/trainer.hpp"

namespace tpg {

MemoryBank Trainer::prepare_memory(std::vector<EvalJob>& jobs, std::uint32_t batch, bool agent_chains,
                                   std::vector<std::vector<double>>& scratch) {
  const MemoryConfig& m = config_.memory;
  if (!m.on()) return {};
  // Write keys: one per job, from (seed, kMemoryKey, generation, batch * 2^40 + job index), so no
  // draw depends on scheduling.
  for (std::size_t i = 0; i < jobs.size(); ++i)
    jobs[i].memory_key =
        make_stream(config_.seed, Purpose::kMemoryKey, generation_, (std::uint64_t{batch} << 40) | i).next_uint64();
  std::uint32_t agents = 0;
  for (const EvalJob& j : jobs) agents = std::max(agents, j.agent.index + 1);
  switch (m.scope) {
    case MemoryScope::kPopulation:
      // The thesis: an agent inherits the memory the previously evaluated agent left. Agent a of the
      // batch belongs to chain a mod memory_chains; a chain plays its agents (and each agent its
      // episodes) in order.
      if (agent_chains) {
        for (EvalJob& j : jobs) j.memory_chain = static_cast<std::int32_t>(j.agent.index % m.chains);
        return MemoryBank{&memory_layout_, &memory_chains_};
      }
      // A replay outside the population's history (the SBBr champion): on a copy of chain 0.
      scratch.assign(1, memory_chains_.at(0));
      for (EvalJob& j : jobs) j.memory_chain = 0;
      return MemoryBank{&memory_layout_, &scratch};
    case MemoryScope::kAgent:
      // Reset before each agent: one cold memory per agent for its episodes, in order.
      scratch.assign(agents, {});
      for (EvalJob& j : jobs) j.memory_chain = static_cast<std::int32_t>(j.agent.index);
      return MemoryBank{&memory_layout_, &scratch};
    case MemoryScope::kEpisode:
    case MemoryScope::kOff:
      for (EvalJob& j : jobs) j.memory_chain = -1;
      return MemoryBank{&memory_layout_, nullptr};
  }
  return {};
}

std::vector<double> Trainer::trace_memory() const {
  if (!config_.memory.on()) return {};
  if (config_.memory.scope == MemoryScope::kPopulation) return memory_chains_.at(0);
  return std::vector<double>(memory_layout_.cells(), 0.0);
}

std::uint64_t Trainer::trace_key(std::uint64_t index) const {
  return make_stream(config_.seed, Purpose::kMemoryKey, generation_, (std::uint64_t{2} << 40) | index).next_uint64();
}

MemoryView Trainer::trace_view(std::vector<double>& cells, std::uint64_t index) const {
  MemoryView v;
  v.layout = &memory_layout_;
  v.cells = cells.data();
  v.rng = memory_stream(trace_key(index));
  return v;
}

}  // namespace tpg
