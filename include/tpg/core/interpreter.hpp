#pragma once
// The register machine (thesis Algorithms 4 and 5, with the op set of tpg-semantics.md section 1).
// Flat and allocation-free: one switch per instruction on the fused op/mode code.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "tpg/core/memory.hpp"
#include "tpg/core/program.hpp"

namespace tpg {

/// NaN becomes 0 and +-inf becomes +-max double after every instruction (PyTPG), so bids and
/// actions are always finite. Branch-free (a NaN select and a clamp): saturated registers make
/// non-finite results common, and a branch here is mispredicted often.
inline double sanitize(double v) {
  constexpr double kMax = std::numeric_limits<double>::max();
  v = v != v ? 0.0 : v;
  v = v > kMax ? kMax : v;
  return v < -kMax ? -kMax : v;
}

/// Runs `n` executable instructions on `reg` with inputs `in`. The switch is on the fused code
/// 2 * op + mode, so the source mode costs no branch of its own: one indirect jump per instruction.
/// `mem` is the indexed memory of the episode (section 7); without one, read and write leave dest
/// unchanged (a run without memory never compiles them: the op set refuses them).
inline void execute(const ExecInstruction* code, std::size_t n, double* reg, const double* in,
                    MemoryView* mem = nullptr) {
  for (std::size_t i = 0; i < n; ++i) {
    const ExecInstruction ins = code[i];
    double& x = reg[ins.dest];
    double r;
#define TPG_OP(OP, EXPR)                    \
  case 2 * static_cast<unsigned>(OP): {     \
    const double y = reg[ins.src];          \
    r = (EXPR);                             \
    break;                                  \
  }                                         \
  case 2 * static_cast<unsigned>(OP) + 1: { \
    const double y = in[ins.src];           \
    r = (EXPR);                             \
    break;                                  \
  }
    switch (ins.code) {
      TPG_OP(Op::kAdd, x + y)
      TPG_OP(Op::kSub, x - y)
      TPG_OP(Op::kMul, x * y)
      TPG_OP(Op::kDiv, y != 0.0 ? x / y : x)
      TPG_OP(Op::kNegIfGreater, x > y ? -x : x)
      TPG_OP(Op::kNegIfLess, x < y ? -x : x)
      TPG_OP(Op::kNeg, ((void)y, -x))
      TPG_OP(Op::kCos, std::cos(y))
      TPG_OP(Op::kLog, y > 0.0 ? std::log(y) : x)
      TPG_OP(Op::kExp, std::exp(y))
      case 2 * static_cast<unsigned>(Op::kRead):
        r = mem ? memory_read(*mem, ins.src) : x;
        break;
      case 2 * static_cast<unsigned>(Op::kWrite):
        if (mem) memory_write(*mem, reg, ins.src);
        r = x;
        break;
      default:
        r = x;
        break;
    }
#undef TPG_OP
    x = sanitize(r);
  }
}

inline void execute(const Program& p, double* reg, const double* in, MemoryView* mem = nullptr) {
  execute(p.effective.data(), p.effective.size(), reg, in, mem);
}

}  // namespace tpg
