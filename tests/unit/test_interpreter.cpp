// The register machine (tpg-semantics.md section 1): every op with exact values and edge cases,
// sanitising after every instruction, source modes and the reduction of src.

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <type_traits>
#include <vector>

#include "tpg/core/instruction.hpp"
#include "tpg/core/interpreter.hpp"
#include "tpg/core/program.hpp"

namespace {

using tpg::Instruction;
using tpg::Mode;
using tpg::Op;

constexpr double kMax = DBL_MAX;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Instruction ins(Op op, std::uint8_t dest, std::uint32_t src, Mode mode = Mode::kRegister) {
  Instruction i;
  i.op = op;
  i.dest = dest;
  i.src = src;
  i.mode = mode;
  return i;
}

// Runs `code` (all of it, introns included) once on `reg` with inputs `in`; returns the registers.
std::vector<double> run(const std::vector<Instruction>& code, std::vector<double> reg, const std::vector<double>& in) {
  tpg::ProgramShape shape;
  shape.num_inputs = static_cast<std::uint32_t>(in.size());
  shape.num_registers = static_cast<std::uint32_t>(reg.size());
  shape.num_outputs = shape.num_registers;
  const std::vector<tpg::ExecInstruction> exec = tpg::lower_all(code, shape);
  tpg::execute(exec.data(), exec.size(), reg.data(), in.data());
  return reg;
}

// One instruction r0 = op(x = r0, y = r1), register source.
double reg_op(Op op, double x, double y) { return run({ins(op, 0, 1)}, {x, y}, {0.0})[0]; }
// One instruction r0 = op(x = r0, y = input[0]), input source; inputs may be inf or NaN.
double in_op(Op op, double x, double y) { return run({ins(op, 0, 0, Mode::kInput)}, {x, 0.0}, {y})[0]; }

// Keeps the compiler from folding a libm call at compile time (with a different rounding than the
// run-time libm the interpreter calls).
double opaque(double v) {
  volatile double x = v;
  return x;
}

bool same_bits(double a, double b) { return std::signbit(a) == std::signbit(b) && (a == b || (a != a && b != b)); }

// --- encoding

TEST(Instruction, IsEightBytesOfPlainData) {
  EXPECT_EQ(sizeof(Instruction), 8u);
  EXPECT_TRUE(std::is_trivially_copyable_v<Instruction>);
  EXPECT_TRUE(std::is_standard_layout_v<Instruction>);
}

TEST(Instruction, OpCodesAreTheFileFormatValues) {
  EXPECT_EQ(static_cast<int>(Op::kAdd), 0);
  EXPECT_EQ(static_cast<int>(Op::kSub), 1);
  EXPECT_EQ(static_cast<int>(Op::kMul), 2);
  EXPECT_EQ(static_cast<int>(Op::kDiv), 3);
  EXPECT_EQ(static_cast<int>(Op::kNegIfGreater), 4);
  EXPECT_EQ(static_cast<int>(Op::kNegIfLess), 5);
  EXPECT_EQ(static_cast<int>(Op::kNeg), 6);
  EXPECT_EQ(static_cast<int>(Op::kCos), 7);
  EXPECT_EQ(static_cast<int>(Op::kLog), 8);
  EXPECT_EQ(static_cast<int>(Op::kExp), 9);
  EXPECT_EQ(static_cast<int>(Op::kRead), 10);
  EXPECT_EQ(static_cast<int>(Op::kWrite), 11);
  EXPECT_EQ(tpg::kOpCount, 12);
}

TEST(Instruction, OpNamesRoundTrip) {
  // clang-format off
  const char* names[] = {"add", "sub", "mul", "div", "neg_if_greater", "neg_if_less", "neg", "cos", "log", "exp",
                         "read", "write"};
  // clang-format on
  for (int k = 0; k < tpg::kOpCount; ++k) {
    const Op op = static_cast<Op>(k);
    EXPECT_EQ(tpg::op_name(op), names[k]);
    ASSERT_TRUE(tpg::op_from_name(names[k]).has_value());
    EXPECT_EQ(*tpg::op_from_name(names[k]), op);
  }
  EXPECT_FALSE(tpg::op_from_name("Add").has_value());
  EXPECT_FALSE(tpg::op_from_name("").has_value());
  EXPECT_FALSE(tpg::op_from_name("neg_if_equal").has_value());
}

TEST(Instruction, LoweringFusesOpAndModeAndReducesSrcAndDest) {
  tpg::ProgramShape shape;
  shape.num_inputs = 5;
  shape.num_registers = 8;
  const auto e = tpg::lower_all({ins(Op::kCos, 3, 12, Mode::kInput), ins(Op::kDiv, 7, 12, Mode::kRegister)}, shape);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].code, 2 * 7 + 1);
  EXPECT_EQ(e[0].src, 12u % 5u);
  EXPECT_EQ(e[0].dest, 3);
  EXPECT_EQ(e[1].code, 2 * 3 + 0);
  EXPECT_EQ(e[1].src, 12u % 8u);
  EXPECT_EQ(e[1].dest, 7);
}

// --- arithmetic

TEST(Interpreter, AddSubMulDivExact) {
  EXPECT_EQ(reg_op(Op::kAdd, 1.5, 2.25), 3.75);
  EXPECT_EQ(reg_op(Op::kSub, 1.5, 2.25), -0.75);
  EXPECT_EQ(reg_op(Op::kMul, 1.5, -2.0), -3.0);
  EXPECT_EQ(reg_op(Op::kDiv, 3.0, 4.0), 0.75);
  EXPECT_EQ(reg_op(Op::kDiv, -3.0, 0.5), -6.0);
  EXPECT_EQ(reg_op(Op::kAdd, 0.1, 0.2), 0.1 + 0.2);
}

TEST(Interpreter, DivByPositiveZeroLeavesX) {
  EXPECT_EQ(reg_op(Op::kDiv, 5.0, 0.0), 5.0);
  EXPECT_EQ(reg_op(Op::kDiv, -2.5, 0.0), -2.5);
  EXPECT_EQ(in_op(Op::kDiv, 7.0, 0.0), 7.0);
}

TEST(Interpreter, DivByNegativeZeroLeavesX) {
  // -0.0 == 0, so it is "y == 0": x stays (x / -0.0 would give -inf, sanitised to -max).
  EXPECT_EQ(reg_op(Op::kDiv, 5.0, -0.0), 5.0);
  EXPECT_EQ(in_op(Op::kDiv, -5.0, -0.0), -5.0);
}

TEST(Interpreter, DivZeroByZeroLeavesZero) {
  EXPECT_TRUE(same_bits(reg_op(Op::kDiv, 0.0, 0.0), 0.0));
  EXPECT_TRUE(same_bits(reg_op(Op::kDiv, -0.0, 0.0), -0.0));
}

TEST(Interpreter, DivByTinyOverflowsToMax) {
  EXPECT_EQ(reg_op(Op::kDiv, 1.0, 5e-324), kMax);
  EXPECT_EQ(reg_op(Op::kDiv, 1.0, -5e-324), -kMax);
  EXPECT_EQ(reg_op(Op::kDiv, kMax, 0.5), kMax);
  EXPECT_EQ(reg_op(Op::kDiv, -kMax, 0.5), -kMax);
}

// --- conditional and unconditional negation

TEST(Interpreter, NegIfGreaterNegatesOnlyWhenXGreater) {
  EXPECT_EQ(reg_op(Op::kNegIfGreater, 3.0, 2.0), -3.0);
  EXPECT_EQ(reg_op(Op::kNegIfGreater, 2.0, 3.0), 2.0);
  EXPECT_EQ(reg_op(Op::kNegIfGreater, -1.0, -4.0), 1.0);
}

TEST(Interpreter, NegIfGreaterWithEqualOperandsLeavesX) {
  EXPECT_EQ(reg_op(Op::kNegIfGreater, 2.0, 2.0), 2.0);
  EXPECT_EQ(reg_op(Op::kNegIfGreater, -2.0, -2.0), -2.0);
  // 0 and -0 compare equal: no negation, the sign bit of x is kept.
  EXPECT_TRUE(same_bits(reg_op(Op::kNegIfGreater, 0.0, -0.0), 0.0));
  // Same register as x and y: never greater than itself.
  EXPECT_EQ(run({ins(Op::kNegIfGreater, 0, 0)}, {4.0}, {0.0})[0], 4.0);
}

TEST(Interpreter, NegIfLessNegatesOnlyWhenXLess) {
  EXPECT_EQ(reg_op(Op::kNegIfLess, 2.0, 3.0), -2.0);
  EXPECT_EQ(reg_op(Op::kNegIfLess, 3.0, 2.0), 3.0);
  EXPECT_EQ(reg_op(Op::kNegIfLess, -4.0, -1.0), 4.0);
}

TEST(Interpreter, NegIfLessWithEqualOperandsLeavesX) {
  EXPECT_EQ(reg_op(Op::kNegIfLess, 2.0, 2.0), 2.0);
  EXPECT_EQ(reg_op(Op::kNegIfLess, -2.0, -2.0), -2.0);
  EXPECT_TRUE(same_bits(reg_op(Op::kNegIfLess, -0.0, 0.0), -0.0));
  EXPECT_EQ(run({ins(Op::kNegIfLess, 0, 0)}, {-4.0}, {0.0})[0], -4.0);
}

TEST(Interpreter, ConditionalNegationAgainstNaNInputLeavesX) {
  // Every comparison with NaN is false.
  EXPECT_EQ(in_op(Op::kNegIfGreater, 3.0, kNaN), 3.0);
  EXPECT_EQ(in_op(Op::kNegIfLess, 3.0, kNaN), 3.0);
}

TEST(Interpreter, ConditionalNegationAgainstInfiniteInput) {
  EXPECT_EQ(in_op(Op::kNegIfGreater, kMax, kInf), kMax);
  EXPECT_EQ(in_op(Op::kNegIfGreater, -kMax, -kInf), kMax);
  EXPECT_EQ(in_op(Op::kNegIfLess, kMax, kInf), -kMax);
  EXPECT_EQ(in_op(Op::kNegIfLess, -kMax, -kInf), -kMax);
}

TEST(Interpreter, NegIsUnconditionalAndIgnoresY) {
  EXPECT_EQ(reg_op(Op::kNeg, 2.5, 100.0), -2.5);
  EXPECT_EQ(reg_op(Op::kNeg, -2.5, -100.0), 2.5);
  EXPECT_EQ(reg_op(Op::kNeg, -kMax, 0.0), kMax);
  EXPECT_TRUE(same_bits(reg_op(Op::kNeg, 0.0, 1.0), -0.0));
  // y is not even looked at: a NaN source does not turn the result into 0.
  EXPECT_EQ(in_op(Op::kNeg, 3.0, kNaN), -3.0);
}

// --- cos, log, exp (read only y, except that log keeps x for y <= 0)

TEST(Interpreter, CosOfY) {
  EXPECT_EQ(reg_op(Op::kCos, 123.0, 0.0), 1.0);
  EXPECT_EQ(reg_op(Op::kCos, 123.0, -0.0), 1.0);
  EXPECT_EQ(reg_op(Op::kCos, 0.0, std::numbers::pi), -1.0);
  EXPECT_EQ(reg_op(Op::kCos, 0.0, 2.0), std::cos(opaque(2.0)));
}

TEST(Interpreter, CosOfLargeValuesIsFiniteAndMatchesLibm) {
  for (const double y : {1e300, -1e300, kMax, -kMax, 1e22, 2.0e9}) {
    const double r = reg_op(Op::kCos, 5.0, y);
    EXPECT_EQ(r, std::cos(opaque(y))) << y;
    EXPECT_GE(r, -1.0) << y;
    EXPECT_LE(r, 1.0) << y;
  }
}

TEST(Interpreter, CosOfInfiniteInputIsNaNSanitisedToZero) {
  EXPECT_TRUE(same_bits(in_op(Op::kCos, 5.0, kInf), 0.0));
  EXPECT_TRUE(same_bits(in_op(Op::kCos, 5.0, -kInf), 0.0));
  EXPECT_TRUE(same_bits(in_op(Op::kCos, 5.0, kNaN), 0.0));
}

TEST(Interpreter, LogOfPositiveY) {
  EXPECT_TRUE(same_bits(reg_op(Op::kLog, 9.0, 1.0), 0.0));
  EXPECT_EQ(reg_op(Op::kLog, 9.0, 8.0), std::log(opaque(8.0)));
  EXPECT_EQ(reg_op(Op::kLog, 9.0, std::numbers::e), std::log(opaque(std::numbers::e)));
}

TEST(Interpreter, LogOfZeroOrNegativeLeavesX) {
  EXPECT_EQ(reg_op(Op::kLog, 9.0, 0.0), 9.0);
  EXPECT_EQ(reg_op(Op::kLog, 9.0, -0.0), 9.0);
  EXPECT_EQ(reg_op(Op::kLog, 9.0, -1.0), 9.0);
  EXPECT_EQ(reg_op(Op::kLog, -9.0, -kMax), -9.0);
  EXPECT_EQ(in_op(Op::kLog, 9.0, -kInf), 9.0);
  // NaN > 0 is false, so NaN leaves x too.
  EXPECT_EQ(in_op(Op::kLog, 9.0, kNaN), 9.0);
}

TEST(Interpreter, LogOfExtremeValues) {
  EXPECT_EQ(reg_op(Op::kLog, 0.0, kMax), std::log(opaque(kMax)));
  EXPECT_NEAR(reg_op(Op::kLog, 0.0, kMax), 709.782712893384, 1e-12);
  EXPECT_EQ(reg_op(Op::kLog, 0.0, 5e-324), std::log(opaque(5e-324)));
  EXPECT_NEAR(reg_op(Op::kLog, 0.0, 5e-324), -744.4400719213812, 1e-12);
  EXPECT_EQ(in_op(Op::kLog, 0.0, kInf), kMax);
}

TEST(Interpreter, ExpOfY) {
  EXPECT_EQ(reg_op(Op::kExp, 9.0, 0.0), 1.0);
  EXPECT_EQ(reg_op(Op::kExp, 9.0, 1.0), std::exp(opaque(1.0)));
  EXPECT_EQ(reg_op(Op::kExp, 9.0, 709.0), std::exp(opaque(709.0)));
  EXPECT_TRUE(std::isfinite(reg_op(Op::kExp, 9.0, 709.0)));
}

TEST(Interpreter, ExpOverflowBecomesMax) {
  EXPECT_EQ(reg_op(Op::kExp, 9.0, 710.0), kMax);
  EXPECT_EQ(reg_op(Op::kExp, 9.0, 1000.0), kMax);
  EXPECT_EQ(reg_op(Op::kExp, 9.0, kMax), kMax);
  EXPECT_EQ(in_op(Op::kExp, 9.0, kInf), kMax);
}

TEST(Interpreter, ExpUnderflowIsZero) {
  EXPECT_TRUE(same_bits(reg_op(Op::kExp, 9.0, -1000.0), 0.0));
  EXPECT_TRUE(same_bits(in_op(Op::kExp, 9.0, -kInf), 0.0));
  EXPECT_TRUE(same_bits(reg_op(Op::kExp, 9.0, -kMax), 0.0));
}

// --- sanitising: NaN -> 0, +inf -> +max, -inf -> -max

TEST(Sanitize, MapsNonFiniteValues) {
  EXPECT_TRUE(same_bits(tpg::sanitize(kNaN), 0.0));
  EXPECT_TRUE(same_bits(tpg::sanitize(-kNaN), 0.0));
  EXPECT_EQ(tpg::sanitize(kInf), kMax);
  EXPECT_EQ(tpg::sanitize(-kInf), -kMax);
}

TEST(Sanitize, LeavesFiniteValuesBitExact) {
  for (const double v : {0.0, -0.0, 1.0, -1.0, kMax, -kMax, 5e-324, -5e-324, DBL_MIN, 1e-310})
    EXPECT_TRUE(same_bits(tpg::sanitize(v), v)) << v;
}

TEST(Interpreter, MulOverflowBecomesMax) {
  EXPECT_EQ(reg_op(Op::kMul, kMax, 2.0), kMax);
  EXPECT_EQ(reg_op(Op::kMul, kMax, -2.0), -kMax);
  EXPECT_EQ(reg_op(Op::kMul, -kMax, kMax), -kMax);
  EXPECT_EQ(reg_op(Op::kMul, 1e200, 1e200), kMax);
}

TEST(Interpreter, AddSubOverflowBecomesMax) {
  EXPECT_EQ(reg_op(Op::kAdd, kMax, kMax), kMax);
  EXPECT_EQ(reg_op(Op::kAdd, -kMax, -kMax), -kMax);
  EXPECT_EQ(reg_op(Op::kSub, kMax, -kMax), kMax);
  EXPECT_EQ(reg_op(Op::kSub, -kMax, kMax), -kMax);
}

TEST(Interpreter, ZeroTimesInfinityIsNaNSanitisedToZero) {
  EXPECT_TRUE(same_bits(in_op(Op::kMul, 0.0, kInf), 0.0));
  EXPECT_TRUE(same_bits(in_op(Op::kMul, 0.0, -kInf), 0.0));
  EXPECT_TRUE(same_bits(in_op(Op::kMul, -0.0, kInf), 0.0));
  // 0 * max is an ordinary 0, not a sanitised one.
  EXPECT_TRUE(same_bits(reg_op(Op::kMul, 0.0, kMax), 0.0));
  EXPECT_TRUE(same_bits(reg_op(Op::kMul, -0.0, kMax), -0.0));
}

TEST(Interpreter, InfiniteAndNaNInputsAreSanitisedAfterArithmetic) {
  EXPECT_EQ(in_op(Op::kAdd, 1.0, kInf), kMax);
  EXPECT_EQ(in_op(Op::kAdd, 1.0, -kInf), -kMax);
  EXPECT_EQ(in_op(Op::kSub, kMax, kInf), -kMax);
  EXPECT_EQ(in_op(Op::kSub, 1.0, -kInf), kMax);
  EXPECT_EQ(in_op(Op::kMul, -2.0, kInf), -kMax);
  EXPECT_TRUE(same_bits(in_op(Op::kDiv, 1.0, kInf), 0.0));
  EXPECT_TRUE(same_bits(in_op(Op::kDiv, -1.0, kInf), -0.0));
  EXPECT_TRUE(same_bits(in_op(Op::kAdd, 1.0, kNaN), 0.0));
  EXPECT_TRUE(same_bits(in_op(Op::kSub, 1.0, kNaN), 0.0));
  EXPECT_TRUE(same_bits(in_op(Op::kMul, 1.0, kNaN), 0.0));
  EXPECT_TRUE(same_bits(in_op(Op::kDiv, 1.0, kNaN), 0.0));
}

TEST(Interpreter, SanitisesAfterEveryInstructionNotOnlyAtTheEnd) {
  // r0 = max; r0 *= 2 -> +inf, sanitised to max; r0 /= 2 -> max / 2. Without sanitising in between
  // the division would keep +inf and the end result would be max.
  const auto r = run({ins(Op::kMul, 0, 1), ins(Op::kDiv, 0, 1)}, {kMax, 2.0}, {0.0});
  EXPECT_EQ(r[0], kMax / 2.0);
  // cos(inf) = NaN -> 0, then r0 += 1 gives 1 (NaN + 1 would sanitise to 0).
  const auto s = run({ins(Op::kCos, 0, 0, Mode::kInput), ins(Op::kAdd, 0, 1)}, {5.0, 1.0}, {kInf});
  EXPECT_EQ(s[0], 1.0);
  // exp(1000) -> max, then r0 -= r1 (= max) gives exactly 0 (inf - max would stay inf).
  const auto t = run({ins(Op::kExp, 0, 0, Mode::kInput), ins(Op::kSub, 0, 1)}, {0.0, kMax}, {1000.0});
  EXPECT_TRUE(same_bits(t[0], 0.0));
}

TEST(Interpreter, RegistersAreNeverNonFiniteAfterARun) {
  const std::vector<Instruction> code{ins(Op::kMul, 0, 0, Mode::kInput), ins(Op::kExp, 1, 1, Mode::kInput),
                                      ins(Op::kCos, 2, 0, Mode::kInput), ins(Op::kLog, 3, 1, Mode::kInput),
                                      ins(Op::kDiv, 4, 2, Mode::kInput), ins(Op::kSub, 5, 0, Mode::kInput)};
  const std::vector<double> in{kInf, kInf, kNaN};
  const auto r = run(code, {0.0, 0.0, 0.0, 0.0, 1.0, -kMax}, in);
  for (std::size_t k = 0; k < r.size(); ++k) EXPECT_TRUE(std::isfinite(r[k])) << k;
  EXPECT_EQ(r[0], 0.0);    // 0 * inf
  EXPECT_EQ(r[1], kMax);   // exp(inf)
  EXPECT_EQ(r[2], 0.0);    // cos(inf)
  EXPECT_EQ(r[3], kMax);   // log(inf)
  EXPECT_EQ(r[4], 0.0);    // 1 / NaN
  EXPECT_EQ(r[5], -kMax);  // -max - inf
}

// --- sources

TEST(Interpreter, Mode0ReadsRegistersMode1ReadsInputs) {
  const std::vector<double> reg{10.0, 20.0, 30.0, 40.0};
  const std::vector<double> in{100.0, 200.0, 300.0};
  EXPECT_EQ(run({ins(Op::kAdd, 0, 2, Mode::kRegister)}, reg, in)[0], 40.0);
  EXPECT_EQ(run({ins(Op::kAdd, 0, 2, Mode::kInput)}, reg, in)[0], 310.0);
}

TEST(Interpreter, WritesOnlyTheDestinationRegister) {
  const std::vector<double> reg{1.0, 2.0, 3.0, 4.0};
  const auto r = run({ins(Op::kMul, 2, 3)}, reg, {0.0});
  EXPECT_EQ(r, (std::vector<double>{1.0, 2.0, 12.0, 4.0}));
}

TEST(Interpreter, RegisterSrcIsReducedModuloRegisterCount) {
  const std::vector<double> reg{0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0};
  EXPECT_EQ(run({ins(Op::kAdd, 0, 13)}, reg, {0.0})[0], 5.0);
  EXPECT_EQ(run({ins(Op::kAdd, 0, (1u << 20) + 3)}, reg, {0.0})[0], 3.0);
  EXPECT_EQ(run({ins(Op::kAdd, 0, 0xFFFFFFFFu)}, reg, {0.0})[0], 7.0);
}

TEST(Interpreter, InputSrcIsReducedModuloInputCount) {
  const std::vector<double> in{100.0, 200.0, 300.0};
  EXPECT_EQ(run({ins(Op::kAdd, 0, 13, Mode::kInput)}, {0.0}, in)[0], 200.0);
  EXPECT_EQ(run({ins(Op::kAdd, 0, 3, Mode::kInput)}, {0.0}, in)[0], 100.0);
}

TEST(Interpreter, InputSrcReachesA320x240Frame) {
  std::vector<double> in(76800);
  for (std::size_t k = 0; k < in.size(); ++k) in[k] = static_cast<double>(k);
  EXPECT_EQ(run({ins(Op::kAdd, 0, 76799, Mode::kInput)}, {0.0}, in)[0], 76799.0);
  EXPECT_EQ(run({ins(Op::kAdd, 0, 76800, Mode::kInput)}, {0.0}, in)[0], 0.0);
  EXPECT_EQ(run({ins(Op::kAdd, 0, 1u << 20, Mode::kInput)}, {0.0}, in)[0], 50176.0);
  EXPECT_EQ(run({ins(Op::kAdd, 0, (1u << 20) + 5, Mode::kInput)}, {0.0}, in)[0], 50181.0);
  EXPECT_EQ(run({ins(Op::kAdd, 0, 0xFFFFFFFFu, Mode::kInput)}, {0.0}, in)[0], 4095.0);
}

TEST(Interpreter, InputSrcAddressesMoreThan2To20Inputs) {
  std::vector<double> in((1u << 21) + 7);
  for (std::size_t k = 0; k < in.size(); ++k) in[k] = static_cast<double>(k);
  const std::uint32_t src = (1u << 21) + 3;
  EXPECT_EQ(run({ins(Op::kAdd, 0, src, Mode::kInput)}, {0.0}, in)[0], static_cast<double>(src));
  EXPECT_EQ(run({ins(Op::kAdd, 0, (1u << 20) + 1, Mode::kInput)}, {0.0}, in)[0], static_cast<double>((1u << 20) + 1));
}

TEST(Interpreter, ProgramOverloadRunsTheEffectiveCode) {
  tpg::Program p;
  p.instructions = {ins(Op::kAdd, 1, 0, Mode::kInput), ins(Op::kAdd, 0, 1, Mode::kInput), ins(Op::kMul, 0, 0)};
  tpg::ProgramShape shape;
  shape.num_inputs = 2;
  shape.num_registers = 2;
  shape.num_outputs = 1;
  shape.registers = tpg::RegisterMode::kDecision;
  tpg::compile(p, shape);
  std::vector<double> reg{1.0, 1.0};
  const std::vector<double> in{3.0, 4.0};
  tpg::execute(p, reg.data(), in.data());
  EXPECT_EQ(reg[0], 25.0);  // (1 + 4)^2
  EXPECT_EQ(reg[1], 1.0);   // the intron writing r1 did not run
}

TEST(Interpreter, ChainedInstructionsComputeExactly) {
  // r0 = in0; r0 -= in1; r0 *= r0; r1 = cos(r1); r0 /= r1; neg r0 -> -((3 - 5)^2 / cos(0)) = -4
  const std::vector<Instruction> code{ins(Op::kAdd, 0, 0, Mode::kInput),
                                      ins(Op::kSub, 0, 1, Mode::kInput),
                                      ins(Op::kMul, 0, 0),
                                      ins(Op::kCos, 1, 1),
                                      ins(Op::kDiv, 0, 1),
                                      ins(Op::kNeg, 0, 0)};
  const auto r = run(code, {0.0, 0.0}, {3.0, 5.0});
  EXPECT_EQ(r[0], -4.0);
  EXPECT_EQ(r[1], 1.0);
}

}  // namespace
