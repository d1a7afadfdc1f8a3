#include "tpg/graph/policy.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <stdexcept>
#include <vector>

namespace tpg {

void no_bidder(const Policy& p, std::uint32_t team) {
  throw std::logic_error(fmt::format(
      "team {} has no learner that can bid: every learner points at a team already visited in this decision "
      "(every team must keep an atomic learner, tpg-semantics.md section 2)",
      team < p.team_ids.size() ? p.team_ids[team] : team));
}

namespace {

void append_code_inputs(const ExecInstruction* code, std::uint32_t n, std::vector<std::uint32_t>& out) {
  // The fused code is 2 * op + mode; mode 1 reads in[src]. Memory ops are lowered with mode 0, and
  // neg ignores its source.
  constexpr std::uint8_t kNegInput = 2 * static_cast<std::uint8_t>(Op::kNeg) + 1;
  for (std::uint32_t i = 0; i < n; ++i)
    if ((code[i].code & 1u) != 0 && code[i].code != kNegInput) out.push_back(code[i].src);
}

// Drops the repeats of v[from..], keeping first occurrences in order, and sorts what is left when
// `sorted`. Evolved graphs read the same pixels from many programs (a list can be 100,000 entries of
// a few thousand inputs), so the repeats go first, by a mark per input value in a per-thread table.
void unique_tail(std::vector<std::uint32_t>& v, std::size_t from, bool sorted) {
  thread_local std::vector<std::uint32_t> mark;
  thread_local std::uint32_t stamp = 0;
  if (++stamp == 0) {
    std::fill(mark.begin(), mark.end(), 0u);
    stamp = 1;
  }
  std::size_t out = from;
  for (std::size_t k = from; k < v.size(); ++k) {
    const std::uint32_t x = v[k];
    if (x >= mark.size()) mark.resize(std::max<std::size_t>(x + 1, 2 * mark.size()), 0u);
    if (mark[x] == stamp) continue;
    mark[x] = stamp;
    v[out++] = x;
  }
  v.resize(out);
  if (sorted) std::sort(v.begin() + static_cast<std::ptrdiff_t>(from), v.end());
}

void fill_inputs(Policy& p) {
  // Per team (its learners' bid programs) and per learner (its action program); every learner of the
  // policy is in one of its teams (a GP agent has no teams and no bid program), so `inputs` is the
  // union of the two lists. The per-team and per-learner lists are what a decision asks the
  // environment to fill, in any order (each pixel is drawn once per frame whatever the order), so
  // they are left unsorted; `inputs` (observe_only's set) is sorted.
  p.team_input_first.assign(1, 0);
  p.team_inputs.clear();
  for (const Policy::TeamNode& T : p.teams) {
    const std::size_t from = p.team_inputs.size();
    for (std::uint32_t k = 0; k < T.count; ++k) {
      const Policy::LearnerNode& L = p.learners[p.team_learners[T.first + k]];
      if (L.bid != nullptr) append_code_inputs(L.bid, L.bid_len, p.team_inputs);
    }
    unique_tail(p.team_inputs, from, false);
    p.team_input_first.push_back(static_cast<std::uint32_t>(p.team_inputs.size()));
  }
  p.act_input_first.assign(1, 0);
  p.act_inputs.clear();
  for (const Policy::LearnerNode& L : p.learners) {
    const std::size_t from = p.act_inputs.size();
    if (L.act != nullptr) append_code_inputs(L.act, L.act_len, p.act_inputs);
    unique_tail(p.act_inputs, from, false);
    p.act_input_first.push_back(static_cast<std::uint32_t>(p.act_inputs.size()));
  }
  p.inputs.assign(p.team_inputs.begin(), p.team_inputs.end());
  p.inputs.insert(p.inputs.end(), p.act_inputs.begin(), p.act_inputs.end());
  unique_tail(p.inputs, 0, true);
  p.inputs.shrink_to_fit();
  p.inputs_known = true;
}

}  // namespace

void append_program_inputs(const Policy& p, std::vector<std::uint32_t>& out) {
  for (const Policy::LearnerNode& L : p.learners) {
    if (L.bid != nullptr) append_code_inputs(L.bid, L.bid_len, out);
    if (L.act != nullptr) append_code_inputs(L.act, L.act_len, out);
  }
}

Policy make_policy(const Graph& g, TeamId root, std::uint32_t bid_registers, std::uint32_t act_registers,
                   RegisterMode mode) {
  Policy p;
  p.bid_registers = bid_registers;
  p.act_registers = act_registers;
  p.mode = mode;
  reachable(g, root, p.team_ids, p.learner_ids);
  // Graph id -> index in the policy, by tables as long as the graph's id ranges (per thread, kept
  // between calls; only the reachable ids are written and read), instead of hash maps that allocate
  // a node per id (make_policy fell from 7.4 % to 4.4 % of an evolved generation, docs/benchmarks.md
  // section 11).
  thread_local std::vector<std::uint32_t> team_local, learner_local;
  if (team_local.size() < g.team_capacity()) team_local.resize(g.team_capacity());
  if (learner_local.size() < g.learner_capacity()) learner_local.resize(g.learner_capacity());
  for (std::uint32_t i = 0; i < p.team_ids.size(); ++i) team_local[p.team_ids[i]] = i;
  for (std::uint32_t i = 0; i < p.learner_ids.size(); ++i) learner_local[p.learner_ids[i]] = i;
  for (TeamId t : p.team_ids) {
    const auto& ls = g.team(t).learners;
    p.teams.push_back({static_cast<std::uint32_t>(p.team_learners.size()), static_cast<std::uint32_t>(ls.size())});
    for (LearnerId l : ls) p.team_learners.push_back(learner_local[l]);
  }
  std::uint32_t offset = 0;
  for (LearnerId l : p.learner_ids) {
    const Learner& L = g.learner(l);
    Policy::LearnerNode n{};
    n.bid = L.bid.effective.data();
    n.bid_len = static_cast<std::uint32_t>(L.bid.effective.size());
    n.type = L.action_type;
    n.target = L.action_type == ActionType::kTeam ? team_local[L.team] : kNoId;
    n.atomic = L.atomic;
    n.bid_regs = offset;
    offset += bid_registers;
    if (L.action_type == ActionType::kProgram) {
      n.act = L.action_program.effective.data();
      n.act_len = static_cast<std::uint32_t>(L.action_program.effective.size());
      n.act_regs = offset;
      offset += act_registers;
    }
    p.learners.push_back(n);
  }
  p.register_count = offset;
  fill_inputs(p);
  return p;
}

Policy make_gp_policy(const Program& program, std::uint32_t act_registers, RegisterMode mode) {
  Policy p;
  p.gp = true;
  p.mode = mode;
  p.act_registers = act_registers;
  Policy::LearnerNode n{};
  n.type = ActionType::kProgram;
  n.act = program.effective.data();
  n.act_len = static_cast<std::uint32_t>(program.effective.size());
  n.act_regs = 0;
  p.learners.push_back(n);
  p.learner_ids.push_back(0);
  p.register_count = act_registers;
  fill_inputs(p);
  return p;
}

Policy make_gp_policy(const Graph& g, TeamId agent, std::uint32_t act_registers, RegisterMode mode) {
  const LearnerId l = g.team(agent).learners.front();
  Policy p = make_gp_policy(g.learner(l).action_program, act_registers, mode);
  p.learner_ids[0] = l;
  p.team_ids.push_back(agent);
  return p;
}

void ExecutionContext::bind(const Policy& p) {
  regs_.assign(p.register_count, 0.0);
  team_visit_.assign(p.teams.size(), 0);
  bid_stamp_.assign(p.learners.size(), 0);
  bid_value_.assign(p.learners.size(), 0.0);
  stamp_ = 0;
}

void ExecutionContext::reset_registers() { std::fill(regs_.begin(), regs_.end(), 0.0); }

}  // namespace tpg
