#pragma once
// `tpg export CHAMPION --lang c -o policy.c`: a champion as standalone C99 (docs/export.md).

#include <string>

namespace CLI {
class App;
}

namespace tpg_app {

struct ExportArgs {
  std::string champion;
  std::string lang = "c";
  std::string out;     ///< the .c file
  std::string name;    ///< symbol prefix; empty: from the output file's name
  std::string header;  ///< empty: no header file
  bool no_periodic_wrapper = false;
};

/// Registers the `export` subcommand on `app`, filling `args`.
CLI::App* add_export_subcommand(CLI::App& app, ExportArgs& args);
/// Runs it: the source (and the header with --header), written atomically.
int cmd_export(const ExportArgs& args);

}  // namespace tpg_app
