#pragma once
// Shared fixtures of the benchmarks and of the callgrind workload: random code, input banks and the
// hand-built thesis-sized TPGr agent. Everything is drawn from fixed keyed streams, so every run of
// every benchmark executes the same instructions.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tpg/core/mutation.hpp"
#include "tpg/core/program.hpp"
#include "tpg/graph/graph.hpp"
#include "tpg/graph/policy.hpp"
#include "tpg/graph/tracer.hpp"
#include "tpg/io/config.hpp"
#include "tpg/rng/streams.hpp"

namespace tpg::bench {

inline constexpr std::uint64_t kSeed = 20240601;
inline constexpr std::uint32_t kInputs = 30;    // BipedalWalker's 24 values + 6 periodic inputs
inline constexpr std::uint32_t kRegisters = 8;  // prog_regs = actProg_regs = 8
inline constexpr std::uint32_t kActions = 4;    // BipedalWalker's Box(4)

inline std::vector<Op> ops_of(const std::vector<std::string>& names) { return resolve_ops(names); }
inline std::vector<Op> arithmetic_ops() { return ops_of({"add", "sub", "mul", "div"}); }
inline std::vector<Op> pytpg_ops() { return ops_of(op_preset("pytpg", Profile::kPytpg)); }
inline std::vector<Op> full_ops() { return ops_of(op_preset("full", Profile::kPytpg)); }

inline ProgramVariation variation_for(std::vector<Op> ops, std::uint32_t max_init) {
  ProgramVariation v;
  v.ops = std::move(ops);
  v.num_registers = kRegisters;
  v.src_range = std::max(kInputs, kRegisters);  // as make_variation_context
  v.max_init = max_init;
  return v;
}

/// `length` random instructions, all lowered (lower_all: nothing is removed as an intron), so the
/// interpreter executes exactly `length` instructions per run. random_program draws its length
/// uniformly; here the length is fixed, using the same per-instruction draw.
inline std::vector<ExecInstruction> random_exec_code(const std::vector<Op>& ops, std::size_t length, Rng& rng) {
  const ProgramVariation v = variation_for(ops, static_cast<std::uint32_t>(length));
  std::vector<Instruction> code;
  code.reserve(length);
  for (std::size_t i = 0; i < length; ++i) code.push_back(random_instruction(v, rng));
  return lower_all(code, ProgramShape{kInputs, kRegisters, kRegisters, RegisterMode::kDecision});
}

/// `count` observation vectors of kInputs values in [-2, 2] (about the scale of BipedalWalker's values;
/// the periodic inputs span exactly that), stored back to back.
inline std::vector<double> input_bank(std::size_t count, std::uint64_t index) {
  Rng rng = make_stream(kSeed, Purpose::kEnvAction, 0, index);
  std::vector<double> bank(count * kInputs);
  for (double& x : bank) x = rng.uniform(-2.0, 2.0);
  return bank;
}

/// A random genome of 30 to 60 instructions: random_program with prog_maxInit = 60, redrawn while
/// shorter than 30 (the thesis-sized programs of the decision benchmark).
inline Program sized_program(const ProgramShape& shape, Rng& rng) {
  const ProgramVariation v = variation_for(pytpg_ops(), 60);
  Program p;
  do p.instructions = random_program(v, rng);
  while (p.instructions.size() < 30);
  compile(p, shape);
  return p;
}

/// The thesis-sized TPGr agent: 4 teams, 12 learners (2 to 4 per team), pytpg ops, 30 inputs, 4
/// action outputs, persistent registers. Team 0 is the root:
///   T0 = {->T1, ->T2, prog}   T1 = {->T3, prog, prog}   T2 = {->T3, prog}   T3 = {prog, prog, prog, prog}
/// T3 is reachable through two paths, as in a tangled graph.
struct Agent {
  Graph graph;
  TeamId root = kNoId;
  Policy policy;
};

inline Agent make_agent() {
  Agent a;
  Graph& g = a.graph;
  const ProgramShape bid_shape{kInputs, kRegisters, 1, RegisterMode::kEpisode};
  const ProgramShape act_shape{kInputs, kRegisters, kActions, RegisterMode::kEpisode};
  Rng rng = make_stream(kSeed, Purpose::kInitialPopulation, 0, 0);
  auto program_learner = [&] {
    Learner L;
    L.bid = sized_program(bid_shape, rng);
    L.action_type = ActionType::kProgram;
    L.action_program = sized_program(act_shape, rng);
    L.meta = GenomeMeta{g.next_uid(), 0, 0, {}};
    return g.add_learner(std::move(L));
  };
  auto pointer_learner = [&] {  // the action becomes a team pointer once the target exists
    Learner L;
    L.bid = sized_program(bid_shape, rng);
    L.action_type = ActionType::kProgram;
    L.meta = GenomeMeta{g.next_uid(), 0, 0, {}};
    return g.add_learner(std::move(L));
  };
  auto team = [&](std::vector<LearnerId> ls) {
    Team t;
    t.learners = std::move(ls);
    t.meta = GenomeMeta{g.next_uid(), 0, 0, {}};
    return g.add_team(std::move(t));
  };
  const LearnerId p01 = pointer_learner(), p02 = pointer_learner(), p13 = pointer_learner(), p23 = pointer_learner();
  const TeamId t3 = team({program_learner(), program_learner(), program_learner(), program_learner()});
  const TeamId t2 = team({p23, program_learner()});
  const TeamId t1 = team({p13, program_learner(), program_learner()});
  a.root = team({p01, p02, program_learner()});
  g.set_learner_team(p01, t1);
  g.set_learner_team(p02, t2);
  g.set_learner_team(p13, t3);
  g.set_learner_team(p23, t3);
  a.policy = make_policy(g, a.root, kRegisters, kRegisters, RegisterMode::kEpisode);
  return a;
}

// ExecutionContext::decide (policy.hpp) with the tracer calls deleted and nothing else changed; a
// reference for the zero-cost claim. bench_decision checks that it decides exactly as decide() does.
class PlainContext {
 public:
  explicit PlainContext(const Policy& p)
      : regs_(p.register_count, 0.0),
        team_visit_(p.teams.size(), 0),
        bid_stamp_(p.learners.size(), 0),
        bid_value_(p.learners.size(), 0.0) {}
  void reset_registers() { std::fill(regs_.begin(), regs_.end(), 0.0); }

  Decision decide(const Policy& p, const double* obs) {
    ++stamp_;
    const bool zero = p.mode == RegisterMode::kDecision;
    if (p.gp) {
      const Policy::LearnerNode& L = p.learners[0];
      double* r = regs_.data() + L.act_regs;
      if (zero) std::fill(r, r + p.act_registers, 0.0);
      execute(L.act, L.act_len, r, obs);
      return Decision{0, r, 0};
    }
    std::uint32_t team = 0;
    for (;;) {
      team_visit_[team] = stamp_;
      const Policy::TeamNode& T = p.teams[team];
      std::uint32_t best = kNoId;
      double best_bid = -std::numeric_limits<double>::infinity();
      for (std::uint32_t k = 0; k < T.count; ++k) {
        const std::uint32_t l = p.team_learners[T.first + k];
        const Policy::LearnerNode& L = p.learners[l];
        if (L.type == ActionType::kTeam && team_visit_[L.target] == stamp_) continue;
        if (bid_stamp_[l] != stamp_) {
          double* r = regs_.data() + L.bid_regs;
          if (zero) std::fill(r, r + p.bid_registers, 0.0);
          execute(L.bid, L.bid_len, r, obs);
          bid_stamp_[l] = stamp_;
          bid_value_[l] = r[0];
        }
        if (best == kNoId || bid_value_[l] > best_bid) {
          best = l;
          best_bid = bid_value_[l];
        }
      }
      const Policy::LearnerNode& W = p.learners[best];
      if (W.type == ActionType::kTeam) {
        team = W.target;
        continue;
      }
      if (W.type == ActionType::kAtomic) return Decision{best, nullptr, W.atomic};
      double* r = regs_.data() + W.act_regs;
      if (zero) std::fill(r, r + p.act_registers, 0.0);
      execute(W.act, W.act_len, r, obs);
      return Decision{best, r, 0};
    }
  }

 private:
  std::vector<double> regs_;
  std::vector<std::uint64_t> team_visit_, bid_stamp_;
  std::vector<double> bid_value_;
  std::uint64_t stamp_ = 0;
};

/// Instructions executed by one traced run: the effective lengths of the bid programs that bid and
/// of the action programs that ran.
inline std::uint64_t executed_instructions(const Policy& p, const RecordingTracer& tr) {
  std::uint64_t n = 0;
  for (const RecordingTracer::Bid& b : tr.bids) n += p.learners[b.learner].bid_len;
  for (std::uint32_t l : tr.programs) n += p.learners[l].act_len;
  return n;
}

}  // namespace tpg::bench
