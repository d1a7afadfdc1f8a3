#include "tpg/analysis/run_folder.hpp"

#include <fmt/format.h>

#include "tpg/io/files.hpp"

namespace tpg {

const char* to_string(RunType t) {
  switch (t) {
    case RunType::kGp:
      return "gp";
    case RunType::kSbbr:
      return "sbbr";
    case RunType::kTpgr:
      return "tpgr";
    case RunType::kTpgrSbbr:
      return "tpgr-sbbr";
  }
  return "?";
}

RunType run_type(const RunConfig& c) {
  switch (c.algorithm) {
    case Algorithm::kGp:
      return RunType::kGp;
    case Algorithm::kSbb:
      return RunType::kSbbr;
    case Algorithm::kTpg:
      break;
  }
  return c.evo.G_sbb > 0 ? RunType::kTpgrSbbr : RunType::kTpgr;
}

std::uint32_t RunFolder::generations() const { return static_cast<std::uint32_t>(log.rows.size()); }

RunFolder read_run_folder(const std::filesystem::path& dir, std::size_t max_top) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir))
    throw FileError(fmt::format("{}: not a folder (expected a run folder of `tpg train`)", dir.string()));
  RunFolder r;
  r.dir = dir;
  if (!fs::exists(dir / "config.toml"))
    throw FileError(fmt::format("{}: no config.toml (expected a run folder of `tpg train`)", dir.string()));
  // Written by `tpg train`: a run made before a named env parameter existed reads as it was made.
  r.config = load_config(dir / "config.toml", ConfigOrigin::kRecorded);
  r.type = run_type(r.config);
  if (!fs::exists(dir / "log.csv"))
    throw FileError(fmt::format("{}: no log.csv (expected a run folder of `tpg train`)", dir.string()));
  r.log = read_log_csv(dir / "log.csv");
  if (r.log.rows.empty()) throw FileError(fmt::format("{}: no generation rows", (dir / "log.csv").string()));
  if (fs::is_directory(dir / "top")) {
    for (std::size_t k = 1; k <= max_top; ++k) {
      const fs::path p = dir / "top" / fmt::format("agent_{}.json", k);
      if (!fs::exists(p)) break;
      r.top.push_back(p);
    }
    if (r.top.empty()) throw FileError(fmt::format("{}: no agent_1.json", (dir / "top").string()));
  } else {
    if (!fs::exists(dir / "champion.json"))
      throw FileError(fmt::format("{}: neither top/agent_1.json nor champion.json", dir.string()));
    r.top.push_back(dir / "champion.json");
    r.top_from_champion = true;
  }
  return r;
}

}  // namespace tpg
