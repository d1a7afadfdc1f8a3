#pragma once
// Helpers shared by the unit tests.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace tpg::test {

/// A whole file as bytes.
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// An empty path under the temp folder, unique to this process: tpg_test_<suite>_<name>_<pid>.
inline std::filesystem::path fresh_dir(const std::string& suite, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("tpg_test_" + suite + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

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
