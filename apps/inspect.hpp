#pragma once
// `tpg inspect CHAMPION`: the complexity of a champion on one traced episode, and a Graphviz drawing.

#include <cstdint>
#include <string>

namespace CLI {
class App;
}

namespace tpg_app {

struct InspectArgs {
  std::string champion;
  std::string dot;  ///< empty: no DOT file
  std::uint64_t seed = 0;
};

/// Registers the `inspect` subcommand on `app`, filling `args`.
CLI::App* add_inspect_subcommand(CLI::App& app, InspectArgs& args);
/// Runs it: the complexity table on stdout, the DOT file (written atomically) with --dot.
int cmd_inspect(const InspectArgs& args);

}  // namespace tpg_app
