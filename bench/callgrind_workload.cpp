// A small fixed workload for instruction counts under callgrind (bench/callgrind.sh): counts are
// deterministic for one binary, so they track interpreter and decision regressions on noisy
// machines where timings cannot. Each phase is its own noinline function; callgrind.sh reads the
// phases' inclusive counts, so building the fixtures is not counted.

#include <cstdio>

#include "bench_common.hpp"
#include "thesis_agent.h"  // the same agent exported as C (bench/export_bench_agents.cpp)
#include "tpg/core/interpreter.hpp"

namespace tpg::bench {

constexpr std::size_t kLength = 64;
constexpr std::size_t kRuns = 15625;  // 15,625 runs of 64 instructions = 1e6 instructions
constexpr std::size_t kDecisions = 10000;
constexpr std::size_t kEpisode = 200;
constexpr std::size_t kInputVectors = 1024;

[[gnu::noinline]] double phase_interpreter(const std::vector<ExecInstruction>& code,
                                           const std::vector<double>& inputs) {
  double reg[kRegisters] = {};
  for (std::size_t r = 0; r < kRuns; ++r) {
    if (r % kEpisode == 0) std::fill(reg, reg + kRegisters, 0.0);
    execute(code.data(), code.size(), reg, inputs.data() + (r % kInputVectors) * kInputs);
  }
  return reg[0];
}
[[gnu::noinline]] double phase_interpreter_arith(const std::vector<ExecInstruction>& c, const std::vector<double>& in) {
  return phase_interpreter(c, in);
}
[[gnu::noinline]] double phase_interpreter_pytpg(const std::vector<ExecInstruction>& c, const std::vector<double>& in) {
  return phase_interpreter(c, in);
}

template <class Tracer>
double decisions(const Policy& p, const std::vector<double>& inputs, Tracer& tracer) {
  ExecutionContext ctx;
  ctx.bind(p);
  double sum = 0;
  for (std::size_t i = 0; i < kDecisions; ++i) {
    if (i % kEpisode == 0) ctx.reset_registers();
    sum += ctx.decide(p, inputs.data() + (i % kInputVectors) * kInputs, tracer).action_registers[0];
  }
  return sum;
}
[[gnu::noinline]] double phase_decide_null(const Policy& p, const std::vector<double>& inputs) {
  NullTracer tracer;
  return decisions(p, inputs, tracer);
}
[[gnu::noinline]] double phase_decide_recording(const Policy& p, const std::vector<double>& inputs,
                                                RecordingTracer& tr) {
  return decisions(p, inputs, tr);
}
[[gnu::noinline]] double phase_decide_no_tracer(const Policy& p, const std::vector<double>& inputs) {
  PlainContext ctx(p);
  double sum = 0;
  for (std::size_t i = 0; i < kDecisions; ++i) {
    if (i % kEpisode == 0) ctx.reset_registers();
    sum += ctx.decide(p, inputs.data() + (i % kInputVectors) * kInputs).action_registers[0];
  }
  return sum;
}

// The bench_decision agent exported as C (issue 17): the same decisions (bench_export checks them
// bit for bit), so the ratio to phase_decide_null is the export's gain in machine instructions.
[[gnu::noinline]] double phase_decide_exported(const std::vector<double>& inputs) {
  thesis_agent_state s;
  double out[kActions];
  double sum = 0;
  for (std::size_t i = 0; i < kDecisions; ++i) {
    if (i % kEpisode == 0) thesis_agent_reset(&s, 0);
    thesis_agent_act(&s, inputs.data() + (i % kInputVectors) * kInputs, out);
    sum += out[0];
  }
  return sum;
}

}  // namespace tpg::bench

int main() {
  using namespace tpg::bench;
  tpg::Rng rng = tpg::make_stream(kSeed, tpg::Purpose::kInitialPopulation, 2, 0);
  const auto arith = random_exec_code(arithmetic_ops(), kLength, rng);
  const auto pytpg = random_exec_code(pytpg_ops(), kLength, rng);
  const auto inputs = input_bank(kInputVectors, 3);
  const Agent agent = make_agent();
  tpg::RecordingTracer tr;

  double sink = phase_interpreter_arith(arith, inputs) + phase_interpreter_pytpg(pytpg, inputs);
  sink += phase_decide_null(agent.policy, inputs) + phase_decide_no_tracer(agent.policy, inputs);
  sink += phase_decide_recording(agent.policy, inputs, tr);
  sink += phase_decide_exported(inputs);
  // Printed for callgrind.sh: the workload's sizes, and the checksum so nothing is optimised away.
  std::printf("interpreter_instructions %zu\n", kLength * kRuns);
  std::printf("decisions %zu\n", kDecisions);
  std::printf("instructions_per_decision %.3f\n",
              static_cast<double>(executed_instructions(agent.policy, tr)) / static_cast<double>(kDecisions));
  std::printf("checksum %.17g\n", sink);
  return 0;
}
