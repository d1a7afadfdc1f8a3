#pragma once
// Helpers shared by the unit tests.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tpg::test {

/// A whole file as bytes.
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The message of the E that `f` throws, or "" when it throws none (any other exception escapes and
/// fails the test).
template <class E = std::exception, class F>
std::string thrown(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

/// Writes `text` to `p` (replacing it).
inline void write_text(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

/// An empty path under the temp folder, unique to this process: tpg_test_<suite>_<name>_<pid>.
inline std::filesystem::path fresh_dir(const std::string& suite, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("tpg_test_" + suite + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

/// fresh_dir(suite, name), created: an empty folder.
inline std::filesystem::path empty_dir(const std::string& suite, const std::string& name) {
  const std::filesystem::path d = fresh_dir(suite, name);
  std::filesystem::create_directories(d);
  return d;
}

/// What a `tpg` command printed, stdout and stderr together, and its exit status (-1: it did not exit).
struct CliOutput {
  int status;
  std::string text;
};

/// Runs `tpg ARGS` (the binary under test, TPG_BINARY) through the shell.
inline CliOutput run_tpg(const std::string& args) {
  const std::string cmd = std::string(TPG_BINARY) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return {-1, "popen failed: " + cmd};
  std::string text;
  char buf[4096];
  while (const std::size_t n = std::fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  const int st = ::pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, text};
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
