#pragma once
// A run's log.csv read by column name, so schema 1 (TPG generations only) and schema 2 (which appends
// population, phase, stall, sbb_* and external_teams for TPGr+SBBr runs) are both understood.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace tpg {

/// The rows of one log.csv as text cells; columns are looked up by name.
struct LogTable {
  std::filesystem::path path;
  int schema = 0;  ///< from the first line "# tpg log.csv schema N"
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  bool has(const std::string& column) const;
  /// Index of `column`; throws FileError naming the file, the column and the columns present.
  std::size_t column(const std::string& column) const;
  /// The cell of `row` in `column` as a number ("inf", "-inf", "nan" allowed); throws FileError
  /// naming the file, line and column when it is not one.
  double number(std::size_t row, const std::string& column) const;
  const std::string& text(std::size_t row, const std::string& column) const;
};

/// A CSV cell as the analysis writers write it: quoted when it holds a comma, a quote or a line break
/// (paths may), quotes doubled.
std::string csv_cell(const std::string& s);

/// Reads and checks a log.csv (schema line, header, every row as wide as the header). Throws FileError.
LogTable read_log_csv(const std::filesystem::path& path);

}  // namespace tpg
