#include "tpg/core/mutation.hpp"

#include <stdexcept>
#include <utility>

namespace tpg {

std::vector<Op> resolve_ops(const std::vector<std::string>& names) {
  std::vector<Op> ops;
  for (const std::string& n : names) {
    const auto op = op_from_name(n);
    if (!op) throw std::invalid_argument("unknown op '" + n + "'");
    for (Op seen : ops)
      if (seen == *op) throw std::invalid_argument("op '" + n + "' appears twice in the op set");
    ops.push_back(*op);
  }
  if (ops.empty()) throw std::invalid_argument("the op set is empty");
  return ops;
}

Instruction random_instruction(const ProgramVariation& v, Rng& rng) {
  Instruction ins;
  ins.mode = rng.index(2) == 0 ? Mode::kRegister : Mode::kInput;
  ins.op = v.ops[rng.index(v.ops.size())];
  ins.dest = static_cast<std::uint8_t>(rng.index(v.num_registers));
  ins.src = static_cast<std::uint32_t>(rng.index(v.src_range));
  return ins;
}

std::vector<Instruction> random_program(const ProgramVariation& v, Rng& rng) {
  const std::size_t len = 1 + rng.index(v.max_init);
  std::vector<Instruction> code;
  code.reserve(len);
  for (std::size_t i = 0; i < len; ++i) code.push_back(random_instruction(v, rng));
  return code;
}

namespace {
// Draws a value in [0, n) different from `current` (n >= 2).
std::uint32_t different(std::uint32_t current, std::uint32_t n, Rng& rng) {
  const auto r = static_cast<std::uint32_t>(rng.index(n - 1));
  return r >= current ? r + 1 : r;
}
}  // namespace

void mutate_instruction(Instruction& ins, const ProgramVariation& v, Rng& rng) {
  // Fields that have a different legal value to move to: mode always; op, dest and src only when
  // their range holds more than one value.
  enum Field { kMode, kOp, kDest, kSrc };
  Field fields[4];
  std::size_t n = 0;
  fields[n++] = kMode;
  if (v.ops.size() > 1) fields[n++] = kOp;
  if (v.num_registers > 1) fields[n++] = kDest;
  if (v.src_range > 1) fields[n++] = kSrc;
  switch (fields[rng.index(n)]) {
    case kMode:
      ins.mode = ins.mode == Mode::kRegister ? Mode::kInput : Mode::kRegister;
      break;
    case kOp: {
      std::uint32_t cur = 0;
      while (v.ops[cur] != ins.op && cur + 1 < v.ops.size()) ++cur;
      ins.op = v.ops[different(cur, static_cast<std::uint32_t>(v.ops.size()), rng)];
      break;
    }
    case kDest:
      ins.dest = static_cast<std::uint8_t>(different(ins.dest % v.num_registers, v.num_registers, rng));
      break;
    case kSrc:
      ins.src = different(ins.src % v.src_range, v.src_range, rng);
      break;
  }
}

bool mutate_program(std::vector<Instruction>& code, const ProgramVariation& v, Rng& rng) {
  const std::vector<Instruction> original = code;
  // Guard against parameter sets under which the loop could never change the program (for example
  // only inst_swp > 0 on a program whose instructions are all equal).
  const bool can_change = v.inst_mut > 0 || (v.inst_add > 0 && (v.prog_max == 0 || code.size() < v.prog_max)) ||
                          (code.size() > 1 && (v.inst_del > 0 || v.inst_swp > 0));
  int passes = 0;
  do {
    if (code.size() > 1 && rng.flip(v.inst_del))
      code.erase(code.begin() + static_cast<std::ptrdiff_t>(rng.index(code.size())));
    if (rng.flip(v.inst_mut)) mutate_instruction(code[rng.index(code.size())], v, rng);
    if (code.size() > 1 && rng.flip(v.inst_swp)) {
      const std::size_t a = rng.index(code.size());
      std::size_t b = rng.index(code.size() - 1);
      if (b >= a) ++b;
      std::swap(code[a], code[b]);
    }
    if ((v.prog_max == 0 || code.size() < v.prog_max) && rng.flip(v.inst_add)) {
      const std::size_t at = rng.index(code.size() + 1);
      code.insert(code.begin() + static_cast<std::ptrdiff_t>(at), random_instruction(v, rng));
    }
  } while (v.loop == MutationLoop::kUntilChanged && can_change && code == original && ++passes < 100000);
  return code != original;
}

}  // namespace tpg
