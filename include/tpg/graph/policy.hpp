#pragma once
// A flat, read-only view of one agent (a root team and everything under it, or one GP program) and
// its per-evaluation execution state. Execution follows Algorithm 7 (tpg-semantics.md section 2).

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "tpg/core/interpreter.hpp"
#include "tpg/graph/graph.hpp"

namespace tpg {

/// The agent, flattened: local team and learner indices, program pointers into the genome (which
/// must not change while the policy is in use).
struct Policy {
  struct TeamNode {
    std::uint32_t first;  ///< into team_learners
    std::uint32_t count;
  };
  struct LearnerNode {
    const ExecInstruction* bid;
    std::uint32_t bid_len;
    ActionType type;
    std::uint32_t target;        ///< kTeam: local team index
    std::int64_t atomic;         ///< kAtomic: the action
    const ExecInstruction* act;  ///< kProgram: the action program
    std::uint32_t act_len;
    std::uint32_t bid_regs;  ///< offset of this learner's bid registers in the context
    std::uint32_t act_regs;  ///< offset of its action-program registers
  };
  std::vector<TeamNode> teams;  ///< [0] is the root
  std::vector<std::uint32_t> team_learners;
  std::vector<LearnerNode> learners;
  std::vector<TeamId> team_ids;  ///< local -> graph id
  std::vector<LearnerId> learner_ids;
  std::uint32_t bid_registers = 8;   ///< registers per bid program
  std::uint32_t act_registers = 8;   ///< registers per action program
  std::uint32_t register_count = 0;  ///< total registers a context needs
  bool gp = false;                   ///< a GP agent: learners[0].act is the whole agent
  RegisterMode mode = RegisterMode::kEpisode;
  /// The observation entries its programs can read (the input operands of every reachable learner's
  /// effective bid and action code), sorted and distinct: what sparse observations render for it
  /// (issue 34). make_policy and make_gp_policy fill it once, so that an episode does not rescan
  /// and sort the code; a policy built another way has inputs_known false and is scanned on use.
  std::vector<std::uint32_t> inputs;
  bool inputs_known = false;
  /// The same per step of a decision (frames on demand, issue 34), sorted and distinct: team t's
  /// bid programs read team_inputs[team_input_first[t] .. team_input_first[t + 1]), learner l's
  /// action program act_inputs[act_input_first[l] ..]. Filled with `inputs`; empty otherwise.
  std::vector<std::uint32_t> team_input_first, team_inputs;
  std::vector<std::uint32_t> act_input_first, act_inputs;
  std::span<const std::uint32_t> team_reads(std::uint32_t t) const {
    return {team_inputs.data() + team_input_first[t], team_inputs.data() + team_input_first[t + 1]};
  }
  std::span<const std::uint32_t> act_reads(std::uint32_t l) const {
    return {act_inputs.data() + act_input_first[l], act_inputs.data() + act_input_first[l + 1]};
  }
};

/// What a decision asks of an observation drawn on demand (issue 34): before a team's learners bid,
/// the inputs their bid programs read; before the winner's action program runs, its inputs. After
/// need(inputs) returns, those entries of the observation hold this step's values.
class InputSource {
 public:
  virtual void need(std::span<const std::uint32_t> inputs) = 0;

 protected:
  ~InputSource() = default;
};

/// Appends the inputs of `p`'s programs to `out` (unsorted; tpg/eval/observed_inputs.hpp sorts).
void append_program_inputs(const Policy& p, std::vector<std::uint32_t>& out);

/// Flattens the graph under `root`.
Policy make_policy(const Graph& g, TeamId root, std::uint32_t bid_registers, std::uint32_t act_registers,
                   RegisterMode mode);
/// A GP agent: one action program.
Policy make_gp_policy(const Program& program, std::uint32_t act_registers, RegisterMode mode);
/// A GP agent stored in the graph as a one-learner team whose learner holds only the action program
/// (no bid program, no team semantics); learner_ids[0] is that learner's graph id.
Policy make_gp_policy(const Graph& g, TeamId agent, std::uint32_t act_registers, RegisterMode mode);

/// The result of one decision: the winning leaf learner (local index) and, for action programs, the
/// registers holding the action vector.
struct Decision {
  std::uint32_t learner;
  const double* action_registers;  ///< kProgram / GP: first |A| values are the action
  std::int64_t atomic;             ///< kAtomic
};

/// Throws std::logic_error naming the team: every learner of local team `team` points at a team
/// already visited in this decision (impossible while each team keeps an atomic learner).
[[noreturn]] void no_bidder(const Policy& p, std::uint32_t team);

/// Execution state of one evaluation: registers, the visited set and the per-decision bid cache.
/// The policy stays shared and read-only, so one graph can be evaluated by many threads at once.
class ExecutionContext {
 public:
  void bind(const Policy& p);
  /// Zeroes every register (episode start; tpg-semantics.md section 1, all learners, not only the root's).
  void reset_registers();
  std::uint64_t decision_count() const { return stamp_; }
  /// The indexed memory the programs read and write in the coming decisions (nullptr: none).
  void set_memory(MemoryView* memory) { memory_ = memory; }
  /// The observation is drawn on demand by `source` (nullptr: the observation is whole). Needs a
  /// policy with its inputs known (make_policy, make_gp_policy).
  void set_input_source(InputSource* source) { source_ = source; }

  template <class Tracer>
  Decision decide(const Policy& p, const double* obs, Tracer& tracer);

 private:
  std::vector<double> regs_;
  std::vector<std::uint64_t> team_visit_;  ///< decision stamp when the team was visited
  std::vector<std::uint64_t> bid_stamp_;   ///< decision stamp when the learner last bid
  std::vector<double> bid_value_;
  std::uint64_t stamp_ = 0;
  MemoryView* memory_ = nullptr;
  InputSource* source_ = nullptr;
};

/// A tracer that records nothing; every call compiles away.
struct NullTracer {
  static constexpr bool kEnabled = false;
  void begin_decision() {}
  void visit(std::uint32_t) {}
  void bid(std::uint32_t, double) {}
  void win(std::uint32_t, std::uint32_t) {}
  void action_program(std::uint32_t) {}
};

template <class Tracer>
Decision ExecutionContext::decide(const Policy& p, const double* obs, Tracer& tracer) {
  ++stamp_;
  if constexpr (Tracer::kEnabled) tracer.begin_decision();
  const bool zero = p.mode == RegisterMode::kDecision;
  if (p.gp) {
    const Policy::LearnerNode& L = p.learners[0];
    double* r = regs_.data() + L.act_regs;
    if (zero) std::fill(r, r + p.act_registers, 0.0);
    if (source_ != nullptr) source_->need(p.act_reads(0));
    execute(L.act, L.act_len, r, obs, memory_);
    if constexpr (Tracer::kEnabled) tracer.action_program(0);
    return Decision{0, r, 0};
  }
  std::uint32_t team = 0;
  for (;;) {
    team_visit_[team] = stamp_;
    if constexpr (Tracer::kEnabled) tracer.visit(team);
    const Policy::TeamNode& T = p.teams[team];
    if (source_ != nullptr) source_->need(p.team_reads(team));
    std::uint32_t best = kNoId;
    double best_bid = -std::numeric_limits<double>::infinity();
    for (std::uint32_t k = 0; k < T.count; ++k) {
      const std::uint32_t l = p.team_learners[T.first + k];
      const Policy::LearnerNode& L = p.learners[l];
      if (L.type == ActionType::kTeam && team_visit_[L.target] == stamp_) continue;
      if (bid_stamp_[l] != stamp_) {  // a shared learner bids at most once per decision
        double* r = regs_.data() + L.bid_regs;
        if (zero) std::fill(r, r + p.bid_registers, 0.0);
        execute(L.bid, L.bid_len, r, obs, memory_);
        bid_stamp_[l] = stamp_;
        bid_value_[l] = r[0];
        if constexpr (Tracer::kEnabled) tracer.bid(l, r[0]);
      }
      if (best == kNoId || bid_value_[l] > best_bid) {  // ties: the earliest learner wins
        best = l;
        best_bid = bid_value_[l];
      }
    }
    // Every team keeps an atomic learner, which always bids, so a winner exists; a graph that broke
    // the rule (file loading rejects those) would otherwise read learners[kNoId].
    if (best == kNoId) [[unlikely]]
      no_bidder(p, team);
    if constexpr (Tracer::kEnabled) tracer.win(team, best);
    const Policy::LearnerNode& W = p.learners[best];
    if (W.type == ActionType::kTeam) {
      team = W.target;
      continue;
    }
    if (W.type == ActionType::kAtomic) return Decision{best, nullptr, W.atomic};
    double* r = regs_.data() + W.act_regs;
    if (zero) std::fill(r, r + p.act_registers, 0.0);
    if (source_ != nullptr) source_->need(p.act_reads(best));
    execute(W.act, W.act_len, r, obs, memory_);
    if constexpr (Tracer::kEnabled) tracer.action_program(best);
    return Decision{best, r, 0};
  }
}

}  // namespace tpg
