#pragma once
// The root-team breeder loop (thesis Algorithm 1 on the root-team population, section 2.6.2):
// evaluate, (hitchhiker removal), truncate, clean up, refill by clone + mutate (with rampancy).

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>

#include "tpg/eval/backend.hpp"
#include "tpg/evolve/variation.hpp"
#include "tpg/graph/complexity.hpp"
#include "tpg/io/files.hpp"

namespace tpg {

/// One generation's statistics (one row of log.csv).
struct GenerationStats {
  std::uint32_t generation = 0;
  double wall_s = 0, cpu_s = 0;
  std::uint32_t evaluated = 0;
  double fit_min = 0, fit_mean = 0, fit_max = 0;
  double best_ever = 0;
  TeamId champion = kNoId;
  double champ_mean = 0, champ_sd = 0;
  Complexity champ{};
  std::uint32_t roots = 0, teams = 0, learners = 0;
  std::uint32_t hitchhikers_removed = 0;
  std::uint32_t deleted = 0, children = 0;
};

class Trainer {
 public:
  /// A fresh run writing into `out_dir` (created; must not already hold a run).
  Trainer(RunConfig config, std::filesystem::path out_dir, int threads);
  /// Resumes the run in `out_dir` from its checkpoint.
  static std::unique_ptr<Trainer> resume(const std::filesystem::path& out_dir, int threads);

  /// Runs generations until `config.evo.G` have run or `stop` becomes true (then checkpoints).
  void run(const std::atomic<bool>* stop = nullptr, const std::function<void(const GenerationStats&)>& progress = {});
  /// One generation; returns its statistics (also appended to log.csv).
  GenerationStats run_generation();

  /// Changes where the run stops (G); used to extend a resumed run. Results so far are unaffected.
  void set_total_generations(std::uint32_t G) { config_.evo.G = G; }
  const RunConfig& config() const { return config_; }
  const Graph& graph() const { return graph_; }
  Graph& graph() { return graph_; }
  std::uint32_t generation() const { return generation_; }
  /// Best root by training fitness (ties: older first).
  TeamId champion() const;
  const EnvInfo& env() const { return env_; }
  const VariationContext& variation() const { return variation_; }

  /// Hitchhiker removal over every root's trace on the current generation's first training seed
  /// (run automatically every g_hh generations); returns the number of (team, learner) removals.
  std::uint32_t remove_hitchhikers();

  void save_checkpoint() const;
  void write_champion() const;
  CheckpointData checkpoint_data() const;
  std::filesystem::path out_dir() const { return out_dir_; }

 private:
  Trainer(CheckpointData data, std::filesystem::path out_dir, int threads);
  void init_common(int threads);
  Policy policy_for(TeamId root) const;
  void evaluate(std::vector<TeamId> agents, GenerationStats& st);
  void refill(GenerationStats& st);
  void append_log(const GenerationStats& st) const;

  RunConfig config_;
  std::filesystem::path out_dir_;
  EnvInfo env_;
  VariationContext variation_;
  Graph graph_;
  std::unique_ptr<EvaluationBackend> backend_;
  std::uint32_t generation_ = 0;
  double best_ever_;
  std::uint32_t stall_ = 0;
  std::uint64_t hitchhikers_removed_ = 0;
};

/// The log.csv header (schema kLogSchemaVersion).
const char* log_header();

/// Mean and population SD of a team's episode returns.
void return_stats(const Team& t, double& mean, double& sd);

}  // namespace tpg
