// libFuzzer harness for the agent (champion.json, top/agent_k.json) and checkpoint readers. Any
// exception other than the FileError of a refused file, any crash, sanitizer report, leak or hang
// is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tpg/io/files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const tpg::AgentFile f = tpg::parse_agent_file(text, "fuzz.json");
    if (!f.graph.check_invariants().empty()) __builtin_trap();  // accepted files are consistent
  } catch (const tpg::FileError&) {
  }
  try {
    const tpg::CheckpointData c = tpg::parse_checkpoint(text, "fuzz.json");
    if (!c.graph.check_invariants().empty()) __builtin_trap();
  } catch (const tpg::FileError&) {
  }
  return 0;
}
