// Random programs and program mutation (thesis Algorithm 2, tpg-semantics.md section 1).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "tpg/core/instruction.hpp"
#include "tpg/core/mutation.hpp"
#include "tpg/rng/streams.hpp"

namespace {

using tpg::Instruction;
using tpg::Mode;
using tpg::MutationLoop;
using tpg::Op;
using tpg::ProgramVariation;

// clang-format off
const std::vector<std::string> kAllOps{"add", "sub", "mul", "div", "neg_if_greater", "neg_if_less", "neg", "cos", "log",
                                       "exp"};
// clang-format on

tpg::Rng stream(std::uint64_t index, std::uint64_t generation = 0) {
  return tpg::make_stream(99, tpg::Purpose::kMutation, generation, index);
}

ProgramVariation variation(std::vector<std::string> ops, std::uint32_t registers, std::uint32_t src_range,
                           std::uint32_t max_init) {
  ProgramVariation v;
  v.ops = tpg::resolve_ops(ops);
  v.num_registers = registers;
  v.src_range = src_range;
  v.max_init = max_init;
  return v;
}

void set_probabilities(ProgramVariation& v, double del, double add, double swp, double mut) {
  v.inst_del = del;
  v.inst_add = add;
  v.inst_swp = swp;
  v.inst_mut = mut;
}

bool legal(const Instruction& i, const ProgramVariation& v) {
  return (i.mode == Mode::kRegister || i.mode == Mode::kInput) &&
         std::find(v.ops.begin(), v.ops.end(), i.op) != v.ops.end() && i.dest < v.num_registers &&
         i.src < v.src_range && i.pad == 0;
}

int fields_changed(const Instruction& a, const Instruction& b) {
  return (a.mode != b.mode) + (a.op != b.op) + (a.dest != b.dest) + (a.src != b.src) + (a.pad != b.pad);
}

// A random op-set subset (never empty) of the ten non-memory ops.
std::vector<std::string> random_op_names(tpg::Rng& rng) {
  std::vector<std::string> names;
  for (const auto& n : kAllOps)
    if (rng.flip(0.4)) names.push_back(n);
  if (names.empty()) names.push_back(kAllOps[rng.index(kAllOps.size())]);
  return names;
}

// Whether some two instructions of `code` differ (otherwise a swap cannot change it).
bool has_two_distinct(const std::vector<Instruction>& code) {
  return std::any_of(code.begin(), code.end(), [&](const Instruction& i) { return !(i == code[0]); });
}

// --- resolve_ops

TEST(ResolveOps, ResolvesNamesInOrder) {
  EXPECT_EQ(tpg::resolve_ops({"cos", "add", "neg_if_less"}), (std::vector<Op>{Op::kCos, Op::kAdd, Op::kNegIfLess}));
  const std::vector<Op> all = tpg::resolve_ops(kAllOps);
  ASSERT_EQ(all.size(), 10u);
  for (std::size_t k = 0; k < all.size(); ++k) EXPECT_EQ(all[k], static_cast<Op>(k));
}

// The memory ops are ordinary ops of the set; whether the memory is on is the config's matter.
TEST(ResolveOps, ResolvesMemoryOps) {
  EXPECT_EQ(tpg::resolve_ops({"add", "read"}), (std::vector<Op>{Op::kAdd, Op::kRead}));
  EXPECT_EQ(tpg::resolve_ops({"write"}), (std::vector<Op>{Op::kWrite}));
}

TEST(ResolveOps, RejectsUnknownNames) {
  EXPECT_THROW(tpg::resolve_ops({"add", "sqrt"}), std::invalid_argument);
  EXPECT_THROW(tpg::resolve_ops({"ADD"}), std::invalid_argument);
  EXPECT_THROW(tpg::resolve_ops({""}), std::invalid_argument);
  try {
    tpg::resolve_ops({"add", "sqrt"});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sqrt"), std::string::npos) << e.what();
  }
}

TEST(ResolveOps, RejectsAnEmptySet) { EXPECT_THROW(tpg::resolve_ops({}), std::invalid_argument); }

// --- random programs

TEST(RandomProgram, LengthsAreUniformOverOneToMaxInit) {
  const ProgramVariation v = variation(kAllOps, 8, 8, 10);
  std::vector<int> count(11, 0);
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    tpg::Rng rng = stream(static_cast<std::uint64_t>(k));
    const auto code = tpg::random_program(v, rng);
    ASSERT_GE(code.size(), 1u);
    ASSERT_LE(code.size(), 10u);
    ++count[code.size()];
  }
  // Expected 2000 each; the standard deviation is about 42, so +-300 fails only if not uniform.
  for (int len = 1; len <= 10; ++len) {
    EXPECT_GT(count[len], 1700) << len;
    EXPECT_LT(count[len], 2300) << len;
  }
}

TEST(RandomProgram, MaxInitOneGivesSingleInstructions) {
  const ProgramVariation v = variation(kAllOps, 8, 8, 1);
  for (int k = 0; k < 200; ++k) {
    tpg::Rng rng = stream(static_cast<std::uint64_t>(k));
    EXPECT_EQ(tpg::random_program(v, rng).size(), 1u);
  }
}

TEST(RandomProgram, InstructionsAreLegalAndCoverEveryValue) {
  const ProgramVariation v = variation({"sub", "cos", "exp"}, 5, 7, 64);
  std::set<Op> ops;
  std::set<int> dests, modes;
  std::set<std::uint32_t> srcs;
  tpg::Rng rng = stream(1);
  for (int k = 0; k < 50; ++k)
    for (const Instruction& i : tpg::random_program(v, rng)) {
      ASSERT_TRUE(legal(i, v));
      ops.insert(i.op);
      dests.insert(i.dest);
      modes.insert(static_cast<int>(i.mode));
      srcs.insert(i.src);
    }
  EXPECT_EQ(ops, (std::set<Op>{Op::kSub, Op::kCos, Op::kExp}));
  EXPECT_EQ(dests.size(), 5u);
  EXPECT_EQ(modes.size(), 2u);
  EXPECT_EQ(srcs.size(), 7u);
}

TEST(RandomProgram, SrcCoversLargeInputRanges) {
  // src_range = |obs| of a 320x240 frame: sources beyond 2^16 must occur.
  const ProgramVariation v = variation({"add"}, 8, 76800, 64);
  tpg::Rng rng = stream(2);
  std::uint32_t max_src = 0;
  for (int k = 0; k < 20; ++k)
    for (const Instruction& i : tpg::random_program(v, rng)) {
      ASSERT_LT(i.src, 76800u);
      max_src = std::max(max_src, i.src);
    }
  EXPECT_GT(max_src, 65536u);
}

// --- mutate_instruction

TEST(MutateInstruction, ChangesExactlyOneFieldToADifferentLegalValue) {
  for (std::uint64_t k = 0; k < 10000; ++k) {
    tpg::Rng rng = stream(k, 1);
    const ProgramVariation v = variation(random_op_names(rng), 1 + static_cast<std::uint32_t>(rng.index(8)),
                                         1 + static_cast<std::uint32_t>(rng.index(20)), 4);
    const Instruction before = tpg::random_instruction(v, rng);
    Instruction after = before;
    tpg::mutate_instruction(after, v, rng);
    ASSERT_EQ(fields_changed(before, after), 1) << k;
    ASSERT_TRUE(legal(after, v)) << k;
  }
}

TEST(MutateInstruction, EveryFieldGetsMutated) {
  const ProgramVariation v = variation({"add", "cos"}, 4, 6, 4);
  int mode = 0, op = 0, dest = 0, src = 0;
  tpg::Rng rng = stream(3);
  for (int k = 0; k < 2000; ++k) {
    const Instruction before = tpg::random_instruction(v, rng);
    Instruction after = before;
    tpg::mutate_instruction(after, v, rng);
    mode += before.mode != after.mode;
    op += before.op != after.op;
    dest += before.dest != after.dest;
    src += before.src != after.src;
  }
  // Four fields chosen uniformly: about 500 each.
  for (const int c : {mode, op, dest, src}) {
    EXPECT_GT(c, 380);
    EXPECT_LT(c, 620);
  }
}

TEST(MutateInstruction, OnlyModeCanChangeWhenEveryOtherRangeHasOneValue) {
  const ProgramVariation v = variation({"mul"}, 1, 1, 4);
  tpg::Rng rng = stream(4);
  for (int k = 0; k < 100; ++k) {
    const Instruction before = tpg::random_instruction(v, rng);
    Instruction after = before;
    tpg::mutate_instruction(after, v, rng);
    EXPECT_NE(before.mode, after.mode);
    EXPECT_EQ(after.op, Op::kMul);
    EXPECT_EQ(after.dest, 0);
    EXPECT_EQ(after.src, 0u);
  }
}

TEST(MutateInstruction, NewOpValuesCoverTheWholeOpSet) {
  // One register and one source: only mode and op can change.
  const ProgramVariation v = variation(kAllOps, 1, 1, 4);
  std::set<Op> seen;
  tpg::Rng rng = stream(5);
  for (int k = 0; k < 2000; ++k) {
    Instruction i = tpg::random_instruction(v, rng);
    const Op old = i.op;
    tpg::mutate_instruction(i, v, rng);
    if (i.op != old) seen.insert(i.op);
  }
  EXPECT_EQ(seen.size(), 10u);
}

// --- mutate_program (Algorithm 2)

TEST(MutateProgram, UntilChangedAlwaysChangesTheProgram) {
  int only_swp = 0, only_mut = 0;
  for (std::uint64_t k = 0; k < 10000; ++k) {
    tpg::Rng rng = stream(k, 2);
    ProgramVariation v =
        variation(random_op_names(rng), 1 + static_cast<std::uint32_t>(rng.index(8)),
                  1 + static_cast<std::uint32_t>(rng.index(12)), 1 + static_cast<std::uint32_t>(rng.index(12)));
    v.loop = MutationLoop::kUntilChanged;
    std::vector<Instruction> code = tpg::random_program(v, rng);
    switch (k % 5) {
      case 0:  // only swaps: the program must have two different instructions to swap
        set_probabilities(v, 0, 0, rng.uniform(0.01, 1.0), 0);
        if (code.size() < 2 || !has_two_distinct(code)) continue;
        ++only_swp;
        break;
      case 1:  // only instruction mutation
        set_probabilities(v, 0, 0, 0, rng.uniform(0.01, 1.0));
        ++only_mut;
        break;
      case 2:  // small probabilities: most passes change nothing
        set_probabilities(v, 0.01, 0.01, 0.01, 0.01);
        break;
      case 3:  // only delete and add, which may undo each other
        set_probabilities(v, rng.uniform(0.1, 1.0), rng.uniform(0.1, 1.0), 0, 0);
        break;
      default:
        set_probabilities(v, rng.random(), rng.random(), rng.random(), rng.random());
        if (v.inst_mut == 0 && v.inst_add == 0) v.inst_mut = 0.5;
    }
    const std::vector<Instruction> original = code;
    const bool changed = tpg::mutate_program(code, v, rng);
    ASSERT_TRUE(changed) << k;
    ASSERT_NE(code, original) << k;
    ASSERT_GE(code.size(), 1u) << k;
    for (const Instruction& i : code) ASSERT_TRUE(legal(i, v)) << k;
  }
  EXPECT_GT(only_swp, 1000);
  EXPECT_GT(only_mut, 1500);
}

TEST(MutateProgram, OnceMayLeaveTheProgramUnchanged) {
  int unchanged = 0, changed = 0;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    tpg::Rng rng = stream(k, 3);
    ProgramVariation v = variation(kAllOps, 8, 8, 10);
    set_probabilities(v, 0.1, 0.1, 0.1, 0.1);
    v.loop = MutationLoop::kOnce;
    std::vector<Instruction> code = tpg::random_program(v, rng);
    const std::vector<Instruction> original = code;
    const bool result = tpg::mutate_program(code, v, rng);
    ASSERT_EQ(result, code != original) << k;
    (result ? changed : unchanged) += 1;
  }
  // One pass changes nothing with probability about 0.9^4 (less for one-instruction programs).
  EXPECT_GT(unchanged, 1000);
  EXPECT_GT(changed, 400);
}

TEST(MutateProgram, OnceWithZeroProbabilitiesChangesNothing) {
  ProgramVariation v = variation(kAllOps, 8, 8, 10);
  set_probabilities(v, 0, 0, 0, 0);
  v.loop = MutationLoop::kOnce;
  tpg::Rng rng = stream(6);
  std::vector<Instruction> code = tpg::random_program(v, rng);
  const auto original = code;
  EXPECT_FALSE(tpg::mutate_program(code, v, rng));
  EXPECT_EQ(code, original);
}

TEST(MutateProgram, OnceRunsExactlyOnePass) {
  // With inst_add = 1 and nothing else, one pass inserts exactly one instruction.
  for (std::uint64_t k = 0; k < 200; ++k) {
    tpg::Rng rng = stream(k, 4);
    ProgramVariation v = variation(kAllOps, 8, 8, 10);
    set_probabilities(v, 0, 1, 0, 0);
    v.loop = MutationLoop::kOnce;
    std::vector<Instruction> code = tpg::random_program(v, rng);
    const std::size_t before = code.size();
    EXPECT_TRUE(tpg::mutate_program(code, v, rng));
    EXPECT_EQ(code.size(), before + 1);
  }
}

TEST(MutateProgram, DeleteNeverEmptiesAProgram) {
  ProgramVariation v = variation(kAllOps, 8, 8, 1);
  set_probabilities(v, 1, 0, 0, 0);
  for (const MutationLoop loop : {MutationLoop::kOnce, MutationLoop::kUntilChanged}) {
    v.loop = loop;
    tpg::Rng rng = stream(7);
    std::vector<Instruction> code = tpg::random_program(v, rng);
    ASSERT_EQ(code.size(), 1u);
    const auto original = code;
    EXPECT_FALSE(tpg::mutate_program(code, v, rng));
    EXPECT_EQ(code, original);
  }
}

TEST(MutateProgram, DeleteRemovesOneInstructionPerPass) {
  ProgramVariation v = variation(kAllOps, 8, 8, 10);
  set_probabilities(v, 1, 0, 0, 0);
  v.loop = MutationLoop::kOnce;
  tpg::Rng rng = stream(8);
  for (int k = 0; k < 200; ++k) {
    std::vector<Instruction> code = tpg::random_program(v, rng);
    if (code.size() < 2) continue;
    const auto original = code;
    ASSERT_TRUE(tpg::mutate_program(code, v, rng));
    ASSERT_EQ(code.size() + 1, original.size());
    // The result is the original with one instruction taken out.
    std::size_t at = 0;
    while (at < code.size() && code[at] == original[at]) ++at;
    EXPECT_TRUE(std::equal(code.begin() + static_cast<std::ptrdiff_t>(at), code.end(),
                           original.begin() + static_cast<std::ptrdiff_t>(at) + 1));
  }
}

TEST(MutateProgram, SwapExchangesTwoDistinctPositions) {
  ProgramVariation v = variation(kAllOps, 8, 8, 10);
  set_probabilities(v, 0, 0, 1, 0);
  v.loop = MutationLoop::kOnce;
  Instruction a, b;
  a.op = Op::kAdd;
  b.op = Op::kCos;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    tpg::Rng rng = stream(k, 5);
    std::vector<Instruction> code{a, b};
    EXPECT_TRUE(tpg::mutate_program(code, v, rng)) << k;
    EXPECT_EQ(code, (std::vector<Instruction>{b, a})) << k;
  }
}

TEST(MutateProgram, SwapOnlyOnIdenticalInstructionsTerminatesUnchanged) {
  ProgramVariation v = variation({"add"}, 1, 1, 4);
  set_probabilities(v, 0, 0, 1, 0);
  v.loop = MutationLoop::kUntilChanged;
  std::vector<Instruction> code(3, Instruction{});
  const auto original = code;
  tpg::Rng rng = stream(9);
  EXPECT_FALSE(tpg::mutate_program(code, v, rng));
  EXPECT_EQ(code, original);
}

TEST(MutateProgram, AddInsertsARandomInstructionAtEveryPosition) {
  ProgramVariation v = variation(kAllOps, 8, 8, 10);
  set_probabilities(v, 0, 1, 0, 0);
  v.loop = MutationLoop::kOnce;
  std::vector<Instruction> original(4);
  for (std::size_t k = 0; k < original.size(); ++k) original[k].src = static_cast<std::uint32_t>(100 + k);
  std::set<std::size_t> positions;
  for (std::uint64_t k = 0; k < 500; ++k) {
    tpg::Rng rng = stream(k, 6);
    std::vector<Instruction> code = original;
    ASSERT_TRUE(tpg::mutate_program(code, v, rng));
    ASSERT_EQ(code.size(), 5u);
    std::size_t at = 0;
    while (at < original.size() && code[at] == original[at]) ++at;
    ASSERT_TRUE(std::equal(original.begin() + static_cast<std::ptrdiff_t>(at), original.end(),
                           code.begin() + static_cast<std::ptrdiff_t>(at) + 1));
    ASSERT_TRUE(legal(code[at], v));
    positions.insert(at);
  }
  EXPECT_EQ(positions, (std::set<std::size_t>{0, 1, 2, 3, 4}));
}

TEST(MutateProgram, ProgMaxCapIsRespected) {
  ProgramVariation v = variation(kAllOps, 8, 8, 5);
  set_probabilities(v, 0.3, 0.9, 0.3, 0.3);
  v.prog_max = 6;
  for (const MutationLoop loop : {MutationLoop::kOnce, MutationLoop::kUntilChanged}) {
    v.loop = loop;
    tpg::Rng rng = stream(10);
    std::vector<Instruction> code = tpg::random_program(v, rng);
    std::size_t longest = 0;
    for (int k = 0; k < 2000; ++k) {
      tpg::mutate_program(code, v, rng);
      ASSERT_LE(code.size(), 6u);
      longest = std::max(longest, code.size());
    }
    EXPECT_EQ(longest, 6u);
  }
}

TEST(MutateProgram, AddOnlyAtTheCapTerminatesUnchanged) {
  ProgramVariation v = variation(kAllOps, 8, 8, 5);
  set_probabilities(v, 0, 1, 0, 0);
  v.prog_max = 3;
  v.loop = MutationLoop::kUntilChanged;
  std::vector<Instruction> code(3, Instruction{});
  const auto original = code;
  tpg::Rng rng = stream(11);
  EXPECT_FALSE(tpg::mutate_program(code, v, rng));
  EXPECT_EQ(code, original);
}

TEST(MutateProgram, WithoutACapProgramsGrow) {
  ProgramVariation v = variation(kAllOps, 8, 8, 5);
  set_probabilities(v, 0, 1, 0, 0);
  v.prog_max = 0;
  v.loop = MutationLoop::kOnce;
  tpg::Rng rng = stream(12);
  std::vector<Instruction> code = tpg::random_program(v, rng);
  const std::size_t start = code.size();
  for (int k = 0; k < 300; ++k) tpg::mutate_program(code, v, rng);
  EXPECT_EQ(code.size(), start + 300);
}

TEST(MutateProgram, SameStreamKeyGivesTheSameMutation) {
  ProgramVariation v = variation(kAllOps, 8, 16, 20);
  v.loop = MutationLoop::kUntilChanged;
  tpg::Rng init = stream(13);
  const std::vector<Instruction> original = tpg::random_program(v, init);
  int differs_by_key = 0;
  for (std::uint64_t child = 0; child < 20; ++child) {
    std::vector<Instruction> a = original, b = original, c = original;
    tpg::Rng ra = tpg::make_stream(5, tpg::Purpose::kMutation, 8, child);
    tpg::Rng rb = tpg::make_stream(5, tpg::Purpose::kMutation, 8, child);
    tpg::Rng rc = tpg::make_stream(5, tpg::Purpose::kMutation, 8, child + 1000);
    tpg::mutate_program(a, v, ra);
    tpg::mutate_program(b, v, rb);
    tpg::mutate_program(c, v, rc);
    EXPECT_EQ(a, b) << child;
    EXPECT_EQ(ra, rb) << child;
    differs_by_key += a != c;
  }
  EXPECT_GT(differs_by_key, 15);
}

}  // namespace
