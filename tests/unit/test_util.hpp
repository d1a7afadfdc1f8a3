#pragma once
// Helpers shared by the unit tests.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tpg::test {

/// log.csv without the timing columns (wall_s, cpu_s: columns 1 and 2), the only ones that differ
/// between identical runs.
inline std::string log_without_timing(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line, out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    int col = 0;
    while (std::getline(ss, cell, ',')) {
      if (col != 1 && col != 2) out += cell + ",";
      ++col;
    }
    out += "\n";
  }
  return out;
}

}  // namespace tpg::test
