#pragma once
// `tpg bipedal-replay` and `tpg bipedal-champions`: how closely the BipedalWalker port follows the
// original (Gymnasium on Box2D 2.3), measured on episodes recorded there (issue 12, docs/fidelity.md).

#include <cstdint>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace tpg_app {

struct BipedalFidelityArgs {
  std::string data;                     ///< replay data (scripts/make_bipedal_replay_data.py)
  std::string agents;                   ///< folder with the champion files and index.json (bipedal-champions)
  std::vector<std::string> env_params;  ///< KEY=VALUE
  std::string run;                      ///< bipedal-replay --trace: this run and seed, step by step
  std::uint64_t seed = 0;
  bool trace = false;
  std::uint32_t episodes = 100;  ///< bipedal-champions: seeds 0..episodes-1 for the means
  int threads = 1;
};

/// Registers both subcommands on `app`, filling `args`; returns {replay, champions}.
std::pair<CLI::App*, CLI::App*> add_bipedal_fidelity_subcommands(CLI::App& app, BipedalFidelityArgs& args);
int cmd_bipedal_replay(const BipedalFidelityArgs& args);
int cmd_bipedal_champions(const BipedalFidelityArgs& args);

}  // namespace tpg_app
