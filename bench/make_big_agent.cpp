// Writes a champion whose root team holds many learners (big_agent.hpp), for timing `tpg eval`,
// `tpg inspect` and `tpg export` on it (docs/benchmarks.md section 18):
//   build/bench/make_big_agent tests/data/malformed/base_agent.json 1000000 /tmp/big.json
#include <fmt/format.h>

#include <cstdlib>
#include <exception>

#include "big_agent.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    fmt::print(stderr, "usage: make_big_agent BASE_AGENT.json LEARNERS OUT.json\n");
    return 2;
  }
  try {
    const long n = std::strtol(argv[2], nullptr, 10);
    if (n < 1 || n >= static_cast<long>(tpg::kMaxFileId)) {
      fmt::print(stderr, "make_big_agent: LEARNERS must be in [1, {}]\n", tpg::kMaxFileId - 2);
      return 2;
    }
    tpg::write_file_atomic(argv[3], tpg::bench::big_team_agent_text(argv[1], static_cast<std::uint32_t>(n)));
  } catch (const std::exception& e) {
    fmt::print(stderr, "make_big_agent: {}\n", e.what());
    return 1;
  }
  return 0;
}
