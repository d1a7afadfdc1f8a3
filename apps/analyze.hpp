#pragma once
// `tpg analyze RUN_DIR... --out DIR`: the post-training analysis of thesis 6.4 (docs/analysis.md).

#include <string>
#include <vector>

#include "tpg/analysis/run_analysis.hpp"

namespace CLI {
class App;
}

namespace tpg_app {

struct AnalyzeArgs {
  std::vector<std::string> runs;
  std::string out;
  std::string backend = "thread";
  tpg::AnalysisOptions options;
};

/// Registers the `analyze` subcommand on `app`, filling `args`.
CLI::App* add_analyze_subcommand(CLI::App& app, AnalyzeArgs& args);
/// Runs it: DIR/<run>/analysis.json, DIR/runs.json, DIR/runs.csv, DIR/returns.csv.
int cmd_analyze(const AnalyzeArgs& args);

}  // namespace tpg_app
