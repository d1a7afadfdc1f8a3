#pragma once
// Summaries of episode returns, and the policy of a stored agent.

#include <span>
#include <vector>

#include "tpg/graph/policy.hpp"
#include "tpg/io/config.hpp"

namespace tpg {

struct ReturnSummary {
  double mean = 0, std = 0, median = 0, min = 0, max = 0;  ///< std = population SD
};
ReturnSummary summarize(std::span<const double> returns);

/// The policy of root `root` (a TPG/SBB agent, or a GP agent for algorithm = "gp").
Policy agent_policy(const Graph& g, TeamId root, const RunConfig& config);

/// Post-training evaluation of a memory agent (tpg eval / play / analyze; tpg-semantics.md section 7):
/// every episode starts from a cold (all-zero) memory, whatever the training scope, so a held-out
/// score does not depend on the order of the episodes; its writes draw from a stream keyed by the
/// episode seed. `layout()` is null when the config has no memory.
class EvalMemory {
 public:
  explicit EvalMemory(const RunConfig& config);
  const MemoryLayout* layout() const { return on_ ? &layout_ : nullptr; }
  /// The memory every episode starts from instead of a cold one (`tpg eval --memory`).
  void set_start(std::vector<double> cells) { start_ = std::move(cells); }
  /// The start memory (cold, or the snapshot) for the episode on `seed`, held in `cells`; nullptr
  /// without memory.
  MemoryView* cold(std::uint64_t seed, std::vector<double>& cells, MemoryView& view) const;
  /// The write key of the episode on `seed` (EvalJob::memory_key).
  static std::uint64_t key(std::uint64_t seed);

 private:
  bool on_ = false;
  MemoryLayout layout_;
  std::vector<double> start_;
};

}  // namespace tpg
