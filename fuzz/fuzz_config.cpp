// libFuzzer harness for the TOML config reader (parse_config). Any exception other than the
// ConfigError of a refused file, any crash, sanitizer report, leak or hang is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tpg/io/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const tpg::RunConfig c = tpg::parse_config(text, "fuzz.toml");
    // What parses must write back to a config that parses to the same value (tpg train relies on it).
    if (!(tpg::parse_config(tpg::to_toml(c), "fuzz-roundtrip.toml") == c)) __builtin_trap();
  } catch (const tpg::ConfigError&) {
  }
  return 0;
}
