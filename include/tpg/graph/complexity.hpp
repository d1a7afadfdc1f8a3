#pragma once
// Complexity of an agent (tpg-semantics.md section 2): reachable vs executed (in a traced episode),
// each as all instructions vs effective instructions; learners reachable / bidding / winning.

#include <cstdint>

#include "tpg/graph/graph.hpp"
#include "tpg/graph/policy.hpp"
#include "tpg/graph/tracer.hpp"

namespace tpg {

struct Complexity {
  std::uint32_t teams = 0;             ///< reachable teams
  std::uint32_t learners = 0;          ///< reachable learners
  std::uint32_t learners_bidding = 0;  ///< bid at least once in the trace
  std::uint32_t learners_winning = 0;  ///< won at least once (thesis "Learners Used")
  std::uint64_t inst_reach_all = 0;    ///< Table 6.4 "Inst. Total"
  std::uint64_t inst_reach_eff = 0;
  std::uint64_t inst_exec_all = 0;  ///< Table 6.4 "Inst. Used": programs that ran count whole
  std::uint64_t inst_exec_eff = 0;
  std::uint64_t bid_inst_all = 0;  ///< reachable bid-program instructions
  std::uint64_t act_inst_all = 0;  ///< reachable action-program instructions
};

/// Counts for the agent described by `policy` (built from `g`), with execution taken from `trace`.
Complexity complexity(const Graph& g, const Policy& policy, const RecordingTracer& trace);

}  // namespace tpg
