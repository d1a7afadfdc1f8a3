#pragma once
// The register machine (thesis Algorithms 4 and 5, with the op set of tpg-semantics.md section 1).
// Flat and allocation-free: one switch per instruction on the fused op/mode code.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "tpg/core/program.hpp"

namespace tpg {

/// NaN becomes 0 and +-inf becomes +-max double after every instruction (PyTPG), so bids and
/// actions are always finite.
inline double sanitize(double v) {
  if (std::isfinite(v)) [[likely]]
    return v;
  if (std::isnan(v)) return 0.0;
  return v > 0 ? std::numeric_limits<double>::max() : -std::numeric_limits<double>::max();
}

/// Runs `n` executable instructions on `reg` with inputs `in`.
inline void execute(const ExecInstruction* code, std::size_t n, double* reg, const double* in) {
  for (std::size_t i = 0; i < n; ++i) {
    const ExecInstruction ins = code[i];
    double& x = reg[ins.dest];
    const double y = (ins.code & 1u) ? in[ins.src] : reg[ins.src];
    double r;
    switch (static_cast<Op>(ins.code >> 1)) {
      case Op::kAdd: r = x + y; break;
      case Op::kSub: r = x - y; break;
      case Op::kMul: r = x * y; break;
      case Op::kDiv: r = y != 0.0 ? x / y : x; break;
      case Op::kNegIfGreater: r = x > y ? -x : x; break;
      case Op::kNegIfLess: r = x < y ? -x : x; break;
      case Op::kNeg: r = -x; break;
      case Op::kCos: r = std::cos(y); break;
      case Op::kLog: r = y > 0.0 ? std::log(y) : x; break;
      case Op::kExp: r = std::exp(y); break;
      default: r = x; break;  // READ/WRITE are rejected when an op set is built
    }
    x = sanitize(r);
  }
}

inline void execute(const Program& p, double* reg, const double* in) {
  execute(p.effective.data(), p.effective.size(), reg, in);
}

}  // namespace tpg
