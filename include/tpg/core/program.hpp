#pragma once
// Programs: the genome (a contiguous vector of instructions) and the effective code derived from it
// once, whenever the program changes (tpg-semantics.md section 1).

#include <cstdint>
#include <vector>

#include "tpg/core/instruction.hpp"
#include "tpg/params/run_config.hpp"

namespace tpg {

/// Fixed facts a program is compiled against: built once per run, like Gegelati's Environment.
struct ProgramShape {
  std::uint32_t num_inputs = 0;     ///< |observation|
  std::uint32_t num_registers = 8;  ///< prog_regs or actProg_regs
  std::uint32_t num_outputs = 1;    ///< 1 for bids (register 0); |A| for action programs
  RegisterMode registers = RegisterMode::kEpisode;
  std::uint32_t memory_cells = 0;   ///< L * MaxReg when the indexed memory is on (read's src range)
};

/// One effective instruction, ready to run: the source already reduced modulo the register or input
/// count, op and mode fused into one dispatch code.
/// For read, src is the memory cell (src mod L * MaxReg); for write, the program's register count.
struct ExecInstruction {
  std::uint32_t src;
  std::uint8_t dest;
  std::uint8_t code;  ///< 2 * op + mode
  bool operator==(const ExecInstruction&) const = default;
};

/// A linear GP program. `instructions` is the genome; `effective` is derived (compile()).
struct Program {
  std::vector<Instruction> instructions;
  std::vector<ExecInstruction> effective;

  bool operator==(const Program& o) const { return instructions == o.instructions; }
};

/// Marks the instructions that can affect an output (introns are the rest). With persistent
/// registers the live set at the end of a run also holds every register read before being written
/// at the start of the next run, so liveness is iterated to a fixpoint.
std::vector<bool> effective_mask(const std::vector<Instruction>& code, const ProgramShape& shape);

/// Recomputes program.effective from program.instructions.
void compile(Program& program, const ProgramShape& shape);

/// Whether the program's effective code writes to the indexed memory.
bool writes_memory(const Program& program);

/// The full (intron-included) code as executable instructions, for tests and for tracing.
std::vector<ExecInstruction> lower_all(const std::vector<Instruction>& code, const ProgramShape& shape);

}  // namespace tpg
