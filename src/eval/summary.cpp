#include "tpg/eval/summary.hpp"

#include <algorithm>
#include <cmath>

namespace tpg {

ReturnSummary summarize(std::span<const double> returns) {
  ReturnSummary s;
  if (returns.empty()) return s;
  std::vector<double> v(returns.begin(), returns.end());
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  for (double r : v) s.mean += r;
  s.mean /= static_cast<double>(n);
  for (double r : v) s.std += (r - s.mean) * (r - s.mean);
  s.std = std::sqrt(s.std / static_cast<double>(n));
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.min = v.front();
  s.max = v.back();
  return s;
}

Policy agent_policy(const Graph& g, TeamId root, const RunConfig& config) {
  if (config.algorithm == Algorithm::kGp) return make_gp_policy(g, root, config.evo.actProg_regs, config.registers);
  return make_policy(g, root, config.evo.prog_regs, config.evo.actProg_regs, config.registers);
}

EvalMemory::EvalMemory(const RunConfig& config) : on_(config.memory.on()) {
  if (on_) {
    const MemoryConfig& m = config.memory;
    layout_ = make_memory_layout(m.columns, config.evo.prog_regs, m.write, m.profile, m.alpha, m.beta);
  }
}

std::uint64_t EvalMemory::key(std::uint64_t seed) {
  return make_stream(seed, Purpose::kMemoryKey, 0, 0).next_uint64();
}

MemoryView* EvalMemory::cold(std::uint64_t seed, std::vector<double>& cells, MemoryView& view) const {
  if (!on_) return nullptr;
  if (start_.empty())
    cells.assign(layout_.cells(), 0.0);
  else
    cells = start_;
  view.layout = &layout_;
  view.cells = cells.data();
  view.rng = memory_stream(key(seed));
  return &view;
}

}  // namespace tpg
