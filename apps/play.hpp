#pragma once
// `tpg play ENV`: an environment played by a built-in policy (random, heuristic, idle, scripted) or a
// champion, optionally rendered (BipedalWalker, ViZDoom).

#include <cstdint>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace tpg_app {

struct PlayArgs {
  std::string env_id;
  std::string policy = "random";  ///< a built-in policy's name or a CHAMPION file
  std::uint32_t episodes = 10;
  std::uint64_t seed = 0;
  bool json = false;
  std::vector<std::string> env_params;  ///< KEY=VALUE
  std::string render_dir;               ///< empty: no rendering
};

/// Registers the `play` subcommand on `app`, filling `args`.
CLI::App* add_play_subcommand(CLI::App& app, PlayArgs& args);
/// Runs it: the summary of the episodes' returns (frames written into --render's folder).
int cmd_play(const PlayArgs& args);

}  // namespace tpg_app
