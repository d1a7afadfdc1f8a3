#pragma once
// `tpg play ENV`: an environment played by a built-in policy (random, heuristic, idle, scripted) or a
// champion, optionally rendered (BipedalWalker, ViZDoom).

#include <cstdint>
#include <string>
#include <vector>

namespace tpg {
struct AgentFile;
}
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
/// One episode of the agent on `seed` rendered into `dir` as `tpg play --render` renders it (frame
/// PNGs, strip.png or sheet.png, episode.gif), printing no summary; false (and nothing written) when
/// its environment has no renderer (only BipedalWalker and ViZDoom have one).
bool render_agent_episode(const tpg::AgentFile& f, std::uint64_t seed, const std::string& dir);

}  // namespace tpg_app
