#pragma once
// `tpg report DIR`: one self-contained HTML file about a training run folder (config, curves,
// complexity, selection and test, the champion's graph and a rendered episode) or about a study
// folder written by `tpg analyze` (runs.json) or `tpg generalize` (generalization.json).

#include <cstdint>
#include <string>

namespace CLI {
class App;
}

namespace tpg_app {

struct ReportArgs {
  std::string dir;
  std::string out;           ///< default DIR/report.html
  std::string selection;     ///< a runs.json of `tpg analyze` for a run folder; default: found in DIR/*/
  bool no_render = false;    ///< skip the rendered episode (and its seconds)
  std::uint64_t seed = 0;    ///< the traced and rendered episode's seed
};

CLI::App* add_report_subcommand(CLI::App& app, ReportArgs& args);
int cmd_report(const ReportArgs& args);

}  // namespace tpg_app
