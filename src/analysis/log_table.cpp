#include "tpg/analysis/log_table.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <limits>

#include "tpg/io/files.hpp"

namespace tpg {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& c : v) s += (s.empty() ? "" : ", ") + c;
  return s;
}

}  // namespace

bool LogTable::has(const std::string& name) const {
  for (const auto& c : columns)
    if (c == name) return true;
  return false;
}

std::size_t LogTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw FileError(
      fmt::format("{}: no column '{}' (schema {}; columns: {})", path.string(), name, schema, joined(columns)));
}

const std::string& LogTable::text(std::size_t row, const std::string& name) const { return rows.at(row)[column(name)]; }

double LogTable::number(std::size_t row, const std::string& name) const {
  const std::string& s = text(row, name);
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE)
    throw FileError(
        fmt::format("{}: line {}, column '{}': expected a number, got '{}'", path.string(), row + 3, name, s));
  return v;
}

LogTable read_log_csv(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw FileError(fmt::format("{}: cannot read the run's log (is this a run folder of `tpg train`?)", path.string()));
  std::istringstream in(read_file(path));  // bounded (kMaxJsonFileBytes): never a whole /dev/zero
  LogTable t;
  t.path = path;
  std::string line;
  const std::string magic = "# tpg log.csv schema ";
  if (!std::getline(in, line) || line.rfind(magic, 0) != 0)
    throw FileError(fmt::format("{}: line 1: expected '{}N', got '{}'", path.string(), magic, line));
  char* end = nullptr;
  const long schema = std::strtol(line.c_str() + magic.size(), &end, 10);
  if (end == line.c_str() + magic.size() || *end != '\0' || schema < 1)
    throw FileError(fmt::format("{}: line 1: bad schema number in '{}'", path.string(), line));
  t.schema = static_cast<int>(schema);
  if (!std::getline(in, line) || line.empty())
    throw FileError(fmt::format("{}: line 2: expected the header line", path.string()));
  t.columns = split(line);
  if (t.columns.empty() || t.columns[0] != "generation")
    throw FileError(fmt::format("{}: line 2: header must start with 'generation', got '{}'", path.string(), line));
  std::size_t lineno = 2;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<std::string> cells = split(line);
    if (cells.size() != t.columns.size())
      throw FileError(fmt::format("{}: line {}: {} cells, the header has {} (truncated or corrupt log?)", path.string(),
                                  lineno, cells.size(), t.columns.size()));
    t.rows.push_back(std::move(cells));
  }
  return t;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (const char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

}  // namespace tpg
