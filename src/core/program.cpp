#include "tpg/core/program.hpp"

#include <cassert>

namespace tpg {
namespace {

std::uint64_t reg_bit(std::uint32_t r) { return std::uint64_t{1} << r; }

ExecInstruction lower(const Instruction& ins, const ProgramShape& shape) {
  assert(shape.num_registers > 0 && (ins.mode == Mode::kRegister || shape.num_inputs > 0));
  // Memory ops ignore the source mode: read's src is a cell index, write's the register count.
  if (ins.op == Op::kRead)
    return ExecInstruction{shape.memory_cells ? ins.src % shape.memory_cells : 0,
                           static_cast<std::uint8_t>(ins.dest % shape.num_registers),
                           static_cast<std::uint8_t>(2u * static_cast<unsigned>(Op::kRead))};
  if (ins.op == Op::kWrite)
    return ExecInstruction{shape.num_registers, static_cast<std::uint8_t>(ins.dest % shape.num_registers),
                           static_cast<std::uint8_t>(2u * static_cast<unsigned>(Op::kWrite))};
  const std::uint32_t range = ins.mode == Mode::kInput ? shape.num_inputs : shape.num_registers;
  return ExecInstruction{
      ins.src % range, static_cast<std::uint8_t>(ins.dest % shape.num_registers),
      static_cast<std::uint8_t>(2u * static_cast<unsigned>(ins.op) + static_cast<unsigned>(ins.mode))};
}

// One backward pass: marks effective instructions for a given live-out set, returns the live-in set.
std::uint64_t backward(const std::vector<Instruction>& code, const ProgramShape& shape, std::uint64_t live_out,
                       std::vector<bool>& mark) {
  std::uint64_t live = live_out;
  for (std::size_t k = code.size(); k-- > 0;) {
    const ExecInstruction e = lower(code[k], shape);
    if (code[k].op == Op::kWrite) {
      // A side effect (other programs read the memory): always effective, and every register is read.
      mark[k] = true;
      live |= shape.num_registers >= 64 ? ~std::uint64_t{0} : reg_bit(shape.num_registers) - 1;
      continue;
    }
    const std::uint64_t d = reg_bit(e.dest);
    if (!(live & d)) {
      mark[k] = false;
      continue;
    }
    mark[k] = true;
    const OperandReads reads = operand_reads(code[k].op);
    if (!reads.x) live &= ~d;
    if (reads.y && code[k].mode == Mode::kRegister) live |= reg_bit(e.src);
  }
  return live;
}

}  // namespace

std::vector<bool> effective_mask(const std::vector<Instruction>& code, const ProgramShape& shape) {
  assert(shape.num_registers >= 1 && shape.num_registers <= 64 && shape.num_outputs <= shape.num_registers);
  const std::uint64_t outputs = shape.num_outputs >= 64 ? ~std::uint64_t{0} : (reg_bit(shape.num_outputs) - 1);
  std::vector<bool> mark(code.size(), false);
  std::uint64_t live_out = outputs;
  for (;;) {
    const std::uint64_t live_in = backward(code, shape, live_out, mark);
    if (shape.registers == RegisterMode::kDecision) break;  // registers are zeroed before every run
    const std::uint64_t next = outputs | live_in;           // values carried into the next run
    if (next == live_out) break;
    live_out = next;
  }
  return mark;
}

void compile(Program& program, const ProgramShape& shape) {
  const std::vector<bool> mark = effective_mask(program.instructions, shape);
  program.effective.clear();
  for (std::size_t k = 0; k < program.instructions.size(); ++k)
    if (mark[k]) program.effective.push_back(lower(program.instructions[k], shape));
}

bool writes_memory(const Program& program) {
  for (const ExecInstruction& e : program.effective)
    if (e.code == 2u * static_cast<unsigned>(Op::kWrite)) return true;
  return false;
}

std::vector<ExecInstruction> lower_all(const std::vector<Instruction>& code, const ProgramShape& shape) {
  std::vector<ExecInstruction> out;
  out.reserve(code.size());
  for (const Instruction& ins : code) out.push_back(lower(ins, shape));
  return out;
}

}  // namespace tpg
