#pragma once
// Random programs and program mutation (thesis Algorithm 2, tpg-semantics.md section 1).

#include <cstdint>
#include <vector>

#include "tpg/core/instruction.hpp"
#include "tpg/params/run_config.hpp"
#include "tpg/rng/streams.hpp"

namespace tpg {

/// What a random instruction may contain, and the Algorithm 2 probabilities.
struct ProgramVariation {
  std::vector<Op> ops;              ///< the op set
  std::uint32_t num_registers = 8;  ///< dest in [0, R)
  std::uint32_t src_range = 8;      ///< src in [0, max(|obs|, R)) (thesis 2.4.1)
  std::uint32_t max_init = 64;      ///< initial length uniform in [1, max_init]
  double inst_del = 0.5;
  double inst_add = 0.5;
  double inst_swp = 0.5;
  double inst_mut = 0.5;
  std::uint32_t prog_max = 0;  ///< 0 = no cap
  MutationLoop loop = MutationLoop::kUntilChanged;
};

/// Resolves op names (already validated by the config) to op codes; throws std::invalid_argument for
/// an unknown name or a memory op (READ/WRITE need the indexed memory, not yet built).
std::vector<Op> resolve_ops(const std::vector<std::string>& names);

Instruction random_instruction(const ProgramVariation& v, Rng& rng);
std::vector<Instruction> random_program(const ProgramVariation& v, Rng& rng);

/// Changes one random field of `ins` to a different legal value (MutateInstruction of Algorithm 2).
void mutate_instruction(Instruction& ins, const ProgramVariation& v, Rng& rng);

/// Algorithm 2: delete / mutate / swap / add, repeated until the program differs from the original
/// (MutationLoop::kUntilChanged) or one pass as PyTPG did (kOnce). Returns true if it changed.
bool mutate_program(std::vector<Instruction>& code, const ProgramVariation& v, Rng& rng);

}  // namespace tpg
