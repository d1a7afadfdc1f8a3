#include "tpg/graph/complexity.hpp"

#include <vector>

namespace tpg {

Complexity complexity(const Graph& g, const Policy& policy, const RecordingTracer& trace) {
  Complexity c;
  const std::size_t n = policy.learner_ids.size();
  std::vector<bool> bid(n, false), won(n, false), ran(n, false);
  for (const auto& b : trace.bids) bid[b.learner] = true;
  for (const auto& w : trace.wins) won[w.learner] = true;
  for (std::uint32_t l : trace.programs) ran[l] = true;
  c.teams = policy.gp ? 0 : static_cast<std::uint32_t>(policy.team_ids.size());
  c.learners = policy.gp ? 0 : static_cast<std::uint32_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Learner& L = g.learner(policy.learner_ids[i]);
    const bool is_prog = L.action_type == ActionType::kProgram;
    const std::uint64_t ba = L.bid.instructions.size(), be = L.bid.effective.size();
    const std::uint64_t aa = is_prog ? L.action_program.instructions.size() : 0;
    const std::uint64_t ae = is_prog ? L.action_program.effective.size() : 0;
    c.bid_inst_all += ba;
    c.act_inst_all += aa;
    c.inst_reach_all += ba + aa;
    c.inst_reach_eff += be + ae;
    if (bid[i]) {
      c.inst_exec_all += ba;
      c.inst_exec_eff += be;
      ++c.learners_bidding;
    }
    if (ran[i]) {
      c.inst_exec_all += aa;
      c.inst_exec_eff += ae;
    }
    if (won[i] && !policy.gp) ++c.learners_winning;
  }
  return c;
}

}  // namespace tpg
