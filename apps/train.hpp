#pragma once
// `tpg train CONFIG` or `tpg train --resume DIR`: evolves agents, writing checkpoints, logs and champions.

#include <cstdint>
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace tpg_app {

struct TrainArgs {
  std::string config_path;
  std::string resume_dir;
  std::string out;  ///< empty: runs/<config>-s<seed>
  int threads = 0;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint32_t> generations;
  std::string backend = "thread";
};

/// Registers the `train` subcommand on `app`, filling `args`.
CLI::App* add_train_subcommand(CLI::App& app, TrainArgs& args);
/// Runs it: 0, or 130 when stopped by SIGINT / SIGTERM (after writing a checkpoint).
int cmd_train(const TrainArgs& args);

}  // namespace tpg_app
