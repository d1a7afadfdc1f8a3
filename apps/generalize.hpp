#pragma once
// `tpg generalize RUN_DIR... --out DIR`: the generalization protocol of thesis 5.5.2 (multi-task runs;
// docs/analysis.md, "Generalization").

#include <string>
#include <vector>

#include "tpg/analysis/generalization.hpp"

namespace CLI {
class App;
}

namespace tpg_app {

struct GeneralizeArgs {
  std::vector<std::string> runs;
  std::string out;
  std::string backend = "thread";
  std::string memory = "cold";
  std::string candidates = "top";
  tpg::GeneralizationOptions options;
};

/// Registers the `generalize` subcommand on `app`, filling `args`.
CLI::App* add_generalize_subcommand(CLI::App& app, GeneralizeArgs& args);
/// Runs it: DIR/scores.csv, DIR/returns.csv, DIR/generalization.json, DIR/table.csv.
int cmd_generalize(const GeneralizeArgs& args);

}  // namespace tpg_app
