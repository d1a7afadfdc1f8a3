#pragma once
// A training run folder as `tpg train` writes it (docs/files.md): config.toml, log.csv,
// champion.json and top/agent_<k>.json (the best roots by training fitness, rank 1 = the champion).

#include <filesystem>
#include <string>
#include <vector>

#include "tpg/analysis/log_table.hpp"
#include "tpg/io/config.hpp"

namespace tpg {

/// The four run types of the BipedalWalker study (thesis 6.3, Table 6.1).
enum class RunType : std::uint8_t { kGp, kSbbr, kTpgr, kTpgrSbbr };
/// "gp", "sbbr", "tpgr", "tpgr-sbbr".
const char* to_string(RunType t);
/// gp = algorithm "gp"; sbbr = "sbb"; tpgr = "tpg" with G_sbb = 0; tpgr-sbbr = "tpg" with G_sbb > 0.
RunType run_type(const RunConfig& config);

struct RunFolder {
  std::filesystem::path dir;
  RunConfig config;  ///< RUN/config.toml
  RunType type = RunType::kTpgr;
  LogTable log;                            ///< RUN/log.csv
  std::vector<std::filesystem::path> top;  ///< top/agent_1.json ... (at most `max_top`), best first
  bool top_from_champion = false;          ///< no top/ folder: champion.json alone stands in
  std::uint32_t generations() const;       ///< rows of log.csv (SBBr generations included)
};

/// Reads and checks a run folder; throws FileError / ConfigError naming the folder and the missing
/// or bad file. Without top/, champion.json alone is used (top_from_champion = true).
RunFolder read_run_folder(const std::filesystem::path& dir, std::size_t max_top = 5);

}  // namespace tpg
