#pragma once
// `tpg keys [KEY...] [--markdown]`: the config keys with their types, ranges, defaults and meaning,
// from the one table the parser reads them with (tpg/io/config_keys.hpp).

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace tpg_app {

struct KeysArgs {
  std::vector<std::string> keys;  ///< empty: every key
  bool markdown = false;          ///< docs/files.md's tables
};

CLI::App* add_keys_subcommand(CLI::App& app, KeysArgs& args);
int cmd_keys(const KeysArgs& args);

}  // namespace tpg_app
