#pragma once
// `tpg eval CHAMPION`: plays a champion file on seeds S..S+N-1 and prints the summary of its returns.

#include <cstdint>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace tpg_app {

struct EvalArgs {
  std::string champion;
  std::string memory_file;  ///< empty: every episode from a cold memory
  std::uint32_t episodes = 100;
  std::uint64_t seed = 0;
  bool json = false;
  std::vector<std::string> env_params;  ///< KEY=VALUE
  std::string backend = "thread";
};

/// Registers the `eval` subcommand on `app`, filling `args`.
CLI::App* add_eval_subcommand(CLI::App& app, EvalArgs& args);
/// Runs it: every task of a curriculum champion, on the same seeds.
int cmd_eval(const EvalArgs& args);

}  // namespace tpg_app
