#pragma once
// Linear GP instructions (thesis 2.4.1): the tuple (mode, op, dest, src), 8 bytes, plain data.

#include <cstdint>
#include <optional>
#include <string_view>

namespace tpg {

/// Operation codes. The numeric values are part of the file format; READ and WRITE are the
/// probabilistic indexed memory's (tpg-semantics.md section 7, thesis 5.4).
enum class Op : std::uint8_t {
  kAdd = 0,           ///< x + y
  kSub = 1,           ///< x - y
  kMul = 2,           ///< x * y
  kDiv = 3,           ///< x / y, x unchanged when y == 0
  kNegIfGreater = 4,  ///< x = -x if x > y (thesis text 2.4.1)
  kNegIfLess = 5,     ///< x = -x if x < y (PyTPG)
  kNeg = 6,           ///< x = -x (thesis Algorithm 5)
  kCos = 7,           ///< cos(y)
  kLog = 8,           ///< ln(y) if y > 0, else x unchanged
  kExp = 9,           ///< exp(y)
  kRead = 10,         ///< x = memory cell (src mod L * MaxReg) (section 7)
  kWrite = 11,        ///< the registers into memory columns drawn by eq. 5.1 (section 7)
};
inline constexpr std::uint8_t kOpCount = 12;

/// The op's name as written in configs ("add", "neg_if_less", ...).
std::string_view op_name(Op op);
/// Inverse of op_name; nullopt for an unknown name.
std::optional<Op> op_from_name(std::string_view name);

/// Source mode: registers or environment inputs (thesis 2.4.1, Algorithm 4).
enum class Mode : std::uint8_t { kRegister = 0, kInput = 1 };

/// One instruction. `src` is reduced modulo the register count or the input count when a program is
/// compiled, so it reaches up to 2^32 inputs (a 320x240 frame has 76,800).
struct Instruction {
  std::uint32_t src = 0;
  std::uint8_t dest = 0;
  Op op = Op::kAdd;
  Mode mode = Mode::kRegister;
  std::uint8_t pad = 0;
  bool operator==(const Instruction&) const = default;
};
static_assert(sizeof(Instruction) == 8);

/// Which operands an op reads, for effective-code analysis (tpg-semantics.md section 1).
struct OperandReads {
  bool x;  ///< reads the destination register's old value (or may leave it unchanged)
  bool y;  ///< reads the source
};
constexpr OperandReads operand_reads(Op op) {
  switch (op) {
    case Op::kNeg:
      return {true, false};
    case Op::kCos:
    case Op::kExp:
      return {false, true};
    // read defines dest from a memory cell: no register is read. write is a side effect that reads
    // every register of the program and leaves dest as it is; the effective-code analysis keeps
    // every write (program.cpp), so its entry here only says "x unchanged".
    case Op::kRead:
      return {false, false};
    case Op::kWrite:
      return {true, false};
    // log leaves x unchanged when y <= 0, so x is read too: the spec lists log with cos and exp,
    // but treating it as x-free would make effective code differ from full execution.
    default:
      return {true, true};
  }
}

}  // namespace tpg
