#include "keys.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli_common.hpp"
#include "tpg/io/config.hpp"
#include "tpg/io/config_keys.hpp"

namespace tpg_app {

CLI::App* add_keys_subcommand(CLI::App& app, KeysArgs& args) {
  auto* sub = app.add_subcommand(
      "keys", "The config keys: what each expects, its default and what it does (docs/files.md's tables)");
  sub->add_option("KEY", args.keys, "Show only these keys (default: all)");
  sub->add_flag("--markdown", args.markdown, "Print docs/files.md's Markdown tables");
  return sub;
}

int cmd_keys(const KeysArgs& args) {
  if (args.keys.empty()) {
    std::fputs((args.markdown ? tpg::config_keys_markdown() : tpg::config_keys_text()).c_str(), stdout);
    return 0;
  }
  if (args.markdown) {
    fmt::print(stderr, "tpg keys: error: --markdown prints every key's table; expected no KEY with it\n");
    return 2;
  }
  // Every name is checked before anything is printed.
  for (const std::string& name : args.keys) {
    if (tpg::find_config_key(name)) continue;
    const std::string guess = closest_name(name, tpg::config_keys());
    fmt::print(stderr, "tpg keys: error: unknown key '{}'{}; `tpg keys` lists them all\n", name,
               guess.empty() ? "" : "; did you mean '" + guess + "'?");
    return 2;
  }
  for (const std::string& name : args.keys) {
    const tpg::ConfigKey* k = tpg::find_config_key(name);
    fmt::print("{} = {}  [{}]\n    expected: {}\n    {}\n", k->name,
               k->default_value.empty() ? "(no default)" : k->default_value, k->section, k->expect, k->doc);
  }
  return 0;
}

}  // namespace tpg_app
