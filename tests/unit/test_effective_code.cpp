// Effective code (introns removed, tpg-semantics.md section 1) must give bit-identical outputs to full
// execution over whole episodes of chained calls on one register file, in both register modes.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tpg/core/instruction.hpp"
#include "tpg/core/interpreter.hpp"
#include "tpg/core/mutation.hpp"
#include "tpg/core/program.hpp"
#include "tpg/rng/streams.hpp"

namespace {

using tpg::ExecInstruction;
using tpg::Instruction;
using tpg::Mode;
using tpg::Op;
using tpg::ProgramShape;
using tpg::RegisterMode;

Instruction ins(Op op, std::uint8_t dest, std::uint32_t src, Mode mode = Mode::kRegister) {
  Instruction i;
  i.op = op;
  i.dest = dest;
  i.src = src;
  i.mode = mode;
  return i;
}

ProgramShape shape_of(std::uint32_t inputs, std::uint32_t registers, std::uint32_t outputs, RegisterMode mode) {
  ProgramShape s;
  s.num_inputs = inputs;
  s.num_registers = registers;
  s.num_outputs = outputs;
  s.registers = mode;
  return s;
}

// One register file driven through an episode of calls, as the policy does: zeroed at the start, and
// before every call in decision mode.
struct Runner {
  const std::vector<ExecInstruction>& code;
  ProgramShape shape;
  std::vector<double> reg;

  Runner(const std::vector<ExecInstruction>& c, const ProgramShape& s) : code(c), shape(s), reg(s.num_registers, 0.0) {}
  void call(const std::vector<double>& in) {
    if (shape.registers == RegisterMode::kDecision) std::fill(reg.begin(), reg.end(), 0.0);
    tpg::execute(code.data(), code.size(), reg.data(), in.data());
  }
  double out(std::size_t k) const { return reg[k]; }
};

// The outputs of each call of an episode, for `code` run with `inputs[t]` at call t.
std::vector<std::vector<double>> episode(const std::vector<ExecInstruction>& code, const ProgramShape& shape,
                                         const std::vector<std::vector<double>>& inputs) {
  Runner r(code, shape);
  std::vector<std::vector<double>> outs;
  for (const auto& in : inputs) {
    r.call(in);
    outs.emplace_back(r.reg.begin(), r.reg.begin() + shape.num_outputs);
  }
  return outs;
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// A random observation: mostly ordinary values, sometimes the edge cases the interpreter must survive.
double random_input(tpg::Rng& rng) {
  static const double kSpecial[] = {0.0,
                                    -0.0,
                                    1.0,
                                    -1.0,
                                    1000.0,
                                    -1000.0,
                                    DBL_MAX,
                                    -DBL_MAX,
                                    5e-324,
                                    std::numeric_limits<double>::infinity(),
                                    -std::numeric_limits<double>::infinity(),
                                    std::numeric_limits<double>::quiet_NaN()};
  if (rng.flip(0.1)) return kSpecial[rng.index(std::size(kSpecial))];
  return rng.uniform(-10.0, 10.0);
}

std::vector<Op> ops_of(const std::vector<std::string>& names) { return tpg::resolve_ops(names); }

const std::vector<std::vector<std::string>>& op_sets() {
  static const std::vector<std::vector<std::string>> sets{
      {"add", "sub", "mul", "div", "neg_if_greater", "neg_if_less", "neg", "cos", "log", "exp"},
      {"add", "sub", "mul", "div", "neg_if_less", "cos"},
      {"add", "sub", "mul", "div", "neg_if_greater", "cos", "log", "exp"},
      {"cos", "log", "exp"},
      {"div", "neg", "neg_if_greater", "neg_if_less"},
      {"log", "add"},
      {"exp", "mul", "neg"},
  };
  return sets;
}

// Effective vs full execution of many random programs over 50-call episodes.
void check_random_programs(RegisterMode mode, std::uint64_t key) {
  int programs = 0, with_introns = 0;
  for (std::uint64_t n = 0; n < 3000; ++n) {
    tpg::Rng rng = tpg::make_stream(key, tpg::Purpose::kInitialPopulation, 0, n);
    const auto& names = op_sets()[n % op_sets().size()];
    const std::uint32_t registers = 1 + static_cast<std::uint32_t>(rng.index(8));
    const std::uint32_t outputs = 1 + static_cast<std::uint32_t>(rng.index(registers));
    const std::uint32_t inputs = 1 + static_cast<std::uint32_t>(rng.index(6));
    tpg::ProgramVariation v;
    v.ops = ops_of(names);
    v.num_registers = registers;
    // Larger than both ranges, so that src is reduced modulo the register and input counts.
    v.src_range = 3 * std::max(registers, inputs) + static_cast<std::uint32_t>(rng.index(5));
    v.max_init = 40;
    tpg::Program p;
    p.instructions = tpg::random_program(v, rng);
    const ProgramShape shape = shape_of(inputs, registers, outputs, mode);
    tpg::compile(p, shape);
    const std::vector<ExecInstruction> full = tpg::lower_all(p.instructions, shape);
    ASSERT_LE(p.effective.size(), full.size());
    with_introns += p.effective.size() < full.size();
    ++programs;

    std::vector<std::vector<double>> inputs_per_call(50, std::vector<double>(inputs));
    for (auto& in : inputs_per_call)
      for (double& x : in) x = random_input(rng);
    const auto a = episode(full, shape, inputs_per_call);
    const auto b = episode(p.effective, shape, inputs_per_call);
    for (std::size_t t = 0; t < a.size(); ++t)
      for (std::size_t k = 0; k < outputs; ++k)
        ASSERT_EQ(bits(a[t][k]), bits(b[t][k]))
            << "program " << n << " call " << t << " output " << k << ": full " << a[t][k] << " effective " << b[t][k]
            << " (R=" << registers << ", outputs=" << outputs << ", inputs=" << inputs << ", length=" << full.size()
            << ", effective=" << p.effective.size() << ")";
  }
  // The check is only meaningful if many programs actually had introns removed.
  EXPECT_GT(with_introns, programs / 4);
}

TEST(EffectiveCode, RandomProgramsMatchFullExecutionOverDecisionModeEpisodes) {
  check_random_programs(RegisterMode::kDecision, 11);
}

TEST(EffectiveCode, RandomProgramsMatchFullExecutionOverEpisodeModeEpisodes) {
  check_random_programs(RegisterMode::kEpisode, 12);
}

TEST(EffectiveCode, EffectiveCodeIsTheMarkedSubsequenceInOrder) {
  for (std::uint64_t n = 0; n < 200; ++n) {
    tpg::Rng rng = tpg::make_stream(13, tpg::Purpose::kInitialPopulation, 0, n);
    tpg::ProgramVariation v;
    v.ops = ops_of(op_sets()[0]);
    v.num_registers = 4;
    v.src_range = 9;
    v.max_init = 30;
    tpg::Program p;
    p.instructions = tpg::random_program(v, rng);
    const ProgramShape shape = shape_of(5, 4, 2, n % 2 ? RegisterMode::kEpisode : RegisterMode::kDecision);
    tpg::compile(p, shape);
    const std::vector<bool> mask = tpg::effective_mask(p.instructions, shape);
    const std::vector<ExecInstruction> full = tpg::lower_all(p.instructions, shape);
    std::vector<ExecInstruction> expected;
    for (std::size_t k = 0; k < full.size(); ++k)
      if (mask[k]) expected.push_back(full[k]);
    EXPECT_EQ(p.effective, expected) << n;
  }
}

TEST(EffectiveCode, OperandReadsFollowTheSpec) {
  // cos and exp read only y; neg only x; the rest (log included: it keeps x when y <= 0) both.
  EXPECT_FALSE(tpg::operand_reads(Op::kCos).x);
  EXPECT_TRUE(tpg::operand_reads(Op::kCos).y);
  EXPECT_FALSE(tpg::operand_reads(Op::kExp).x);
  EXPECT_TRUE(tpg::operand_reads(Op::kExp).y);
  EXPECT_TRUE(tpg::operand_reads(Op::kNeg).x);
  EXPECT_FALSE(tpg::operand_reads(Op::kNeg).y);
  for (Op op : {Op::kAdd, Op::kSub, Op::kMul, Op::kDiv, Op::kNegIfGreater, Op::kNegIfLess, Op::kLog}) {
    EXPECT_TRUE(tpg::operand_reads(op).x) << tpg::op_name(op);
    EXPECT_TRUE(tpg::operand_reads(op).y) << tpg::op_name(op);
  }
}

// --- hand-written cases

TEST(EffectiveCode, InstructionDeadInDecisionModeIsLiveInEpisodeMode) {
  // r0 += r1 reads r1 before it is written, so r1 carries a value from the previous call in episode
  // mode; the write r1 += in0 after it is dead only when registers are zeroed before every call.
  const std::vector<Instruction> code{ins(Op::kAdd, 0, 1), ins(Op::kAdd, 1, 0, Mode::kInput)};
  const ProgramShape decision = shape_of(1, 2, 1, RegisterMode::kDecision);
  const ProgramShape episode_shape = shape_of(1, 2, 1, RegisterMode::kEpisode);
  EXPECT_EQ(tpg::effective_mask(code, decision), (std::vector<bool>{true, false}));
  EXPECT_EQ(tpg::effective_mask(code, episode_shape), (std::vector<bool>{true, true}));

  const std::vector<std::vector<double>> in{{1.0}, {2.0}, {4.0}};
  tpg::Program p{code, {}};
  tpg::compile(p, episode_shape);
  EXPECT_EQ(episode(p.effective, episode_shape, in), (std::vector<std::vector<double>>{{0.0}, {1.0}, {4.0}}));
  EXPECT_EQ(episode(tpg::lower_all(code, episode_shape), episode_shape, in), episode(p.effective, episode_shape, in));
  tpg::compile(p, decision);
  EXPECT_EQ(episode(p.effective, decision, in), (std::vector<std::vector<double>>{{0.0}, {0.0}, {0.0}}));
  // The decision-mode effective code run with persistent registers loses the carried value: the
  // second instruction really matters in episode mode.
  EXPECT_EQ(episode(p.effective, episode_shape, in), (std::vector<std::vector<double>>{{0.0}, {0.0}, {0.0}}));
}

TEST(EffectiveCode, ChainThroughSeveralCallsNeedsSeveralFixpointIterations) {
  // in0 reaches r3 at call 1, r2 at call 2, r1 at call 3 and the output r0 at call 4. One backward
  // pass from r0 finds only the first instruction; each further iteration adds one more.
  const std::vector<Instruction> code{ins(Op::kAdd, 0, 1), ins(Op::kAdd, 1, 2), ins(Op::kAdd, 2, 3),
                                      ins(Op::kAdd, 3, 0, Mode::kInput)};
  const ProgramShape ep = shape_of(1, 4, 1, RegisterMode::kEpisode);
  const ProgramShape dec = shape_of(1, 4, 1, RegisterMode::kDecision);
  EXPECT_EQ(tpg::effective_mask(code, ep), (std::vector<bool>{true, true, true, true}));
  EXPECT_EQ(tpg::effective_mask(code, dec), (std::vector<bool>{true, false, false, false}));

  tpg::Program p{code, {}};
  tpg::compile(p, ep);
  const std::vector<std::vector<double>> in(5, std::vector<double>{1.0});
  const auto outs = episode(p.effective, ep, in);
  EXPECT_EQ(outs, (std::vector<std::vector<double>>{{0.0}, {0.0}, {0.0}, {1.0}, {5.0}}));
  EXPECT_EQ(outs, episode(tpg::lower_all(code, ep), ep, in));
}

TEST(EffectiveCode, FixpointDoesNotResurrectRegistersThatAreOverwrittenFirst) {
  // r1 is written (cos reads only y) before it is read, so nothing carries over in r1: the earlier
  // r1 += in0 at the end of the program stays an intron even in episode mode.
  const std::vector<Instruction> code{ins(Op::kCos, 1, 0, Mode::kInput), ins(Op::kAdd, 0, 1),
                                      ins(Op::kAdd, 1, 0, Mode::kInput)};
  EXPECT_EQ(tpg::effective_mask(code, shape_of(1, 2, 1, RegisterMode::kEpisode)),
            (std::vector<bool>{true, true, false}));
}

TEST(EffectiveCode, IntronsAreRemoved) {
  const std::vector<Instruction> code{
      ins(Op::kAdd, 0, 0, Mode::kInput),  // dead: r0 is overwritten by cos, which ignores x
      ins(Op::kCos, 0, 1, Mode::kInput),  // live
      ins(Op::kAdd, 1, 0, Mode::kInput),  // dead: r1 is never read by live code nor an output
      ins(Op::kExp, 1, 0),                // dead: same
      ins(Op::kAdd, 0, 2, Mode::kInput),  // live
  };
  for (const RegisterMode mode : {RegisterMode::kDecision, RegisterMode::kEpisode}) {
    const ProgramShape shape = shape_of(3, 2, 1, mode);
    tpg::Program p{code, {}};
    tpg::compile(p, shape);
    const std::vector<ExecInstruction> full = tpg::lower_all(code, shape);
    ASSERT_EQ(p.effective.size(), 2u);
    EXPECT_LT(p.effective.size(), full.size());
    EXPECT_EQ(p.effective[0], full[1]);
    EXPECT_EQ(p.effective[1], full[4]);
  }
}

TEST(EffectiveCode, InputSourceDoesNotMakeTheSameNumberedRegisterLive) {
  // add r0 += input[1] does not read r1, so the write to r1 before it is an intron.
  const std::vector<Instruction> code{ins(Op::kAdd, 1, 0, Mode::kInput), ins(Op::kAdd, 0, 1, Mode::kInput)};
  EXPECT_EQ(tpg::effective_mask(code, shape_of(2, 2, 1, RegisterMode::kDecision)), (std::vector<bool>{false, true}));
  // ... while a register source does.
  const std::vector<Instruction> code2{ins(Op::kAdd, 1, 0, Mode::kInput), ins(Op::kAdd, 0, 1, Mode::kRegister)};
  EXPECT_EQ(tpg::effective_mask(code2, shape_of(2, 2, 1, RegisterMode::kDecision)), (std::vector<bool>{true, true}));
}

TEST(EffectiveCode, LivenessUsesTheReducedRegisterSource) {
  // src 9 with 8 registers reads r1, so the write to r1 is live.
  const std::vector<Instruction> code{ins(Op::kAdd, 1, 0, Mode::kInput), ins(Op::kAdd, 0, 9)};
  EXPECT_EQ(tpg::effective_mask(code, shape_of(1, 8, 1, RegisterMode::kDecision)), (std::vector<bool>{true, true}));
  const std::vector<Instruction> code2{ins(Op::kAdd, 1, 0, Mode::kInput), ins(Op::kAdd, 0, 10)};
  EXPECT_EQ(tpg::effective_mask(code2, shape_of(1, 8, 1, RegisterMode::kDecision)), (std::vector<bool>{false, true}));
}

TEST(EffectiveCode, LogKeepsTheEarlierWriteOfItsDestinationLive) {
  // log leaves x when y <= 0, so r0 += in0 before it matters.
  const std::vector<Instruction> code{ins(Op::kAdd, 0, 0, Mode::kInput), ins(Op::kLog, 0, 1, Mode::kInput)};
  const ProgramShape shape = shape_of(2, 1, 1, RegisterMode::kDecision);
  EXPECT_EQ(tpg::effective_mask(code, shape), (std::vector<bool>{true, true}));
  tpg::Program p{code, {}};
  tpg::compile(p, shape);
  EXPECT_EQ(episode(p.effective, shape, {{3.0, -1.0}}), (std::vector<std::vector<double>>{{3.0}}));
}

TEST(EffectiveCode, DivAndConditionalNegationKeepBothOperandsLive) {
  for (const Op op : {Op::kDiv, Op::kNegIfGreater, Op::kNegIfLess}) {
    const std::vector<Instruction> code{ins(Op::kAdd, 0, 0, Mode::kInput), ins(Op::kAdd, 1, 1, Mode::kInput),
                                        ins(op, 0, 1)};
    EXPECT_EQ(tpg::effective_mask(code, shape_of(2, 2, 1, RegisterMode::kDecision)),
              (std::vector<bool>{true, true, true}))
        << tpg::op_name(op);
  }
}

TEST(EffectiveCode, NegDoesNotReadItsSource) {
  const std::vector<Instruction> code{ins(Op::kAdd, 1, 0, Mode::kInput), ins(Op::kNeg, 0, 1)};
  EXPECT_EQ(tpg::effective_mask(code, shape_of(1, 2, 1, RegisterMode::kDecision)), (std::vector<bool>{false, true}));
}

TEST(EffectiveCode, CosOfItsOwnDestinationReadsIt) {
  const std::vector<Instruction> code{ins(Op::kAdd, 0, 0, Mode::kInput), ins(Op::kCos, 0, 0)};
  EXPECT_EQ(tpg::effective_mask(code, shape_of(1, 1, 1, RegisterMode::kDecision)), (std::vector<bool>{true, true}));
}

TEST(EffectiveCode, EveryOutputRegisterIsLiveForActionPrograms) {
  const std::vector<Instruction> code{ins(Op::kAdd, 0, 0, Mode::kInput), ins(Op::kAdd, 1, 0, Mode::kInput),
                                      ins(Op::kAdd, 2, 0, Mode::kInput)};
  EXPECT_EQ(tpg::effective_mask(code, shape_of(1, 3, 2, RegisterMode::kDecision)),
            (std::vector<bool>{true, true, false}));
  EXPECT_EQ(tpg::effective_mask(code, shape_of(1, 3, 3, RegisterMode::kDecision)),
            (std::vector<bool>{true, true, true}));
}

}  // namespace
