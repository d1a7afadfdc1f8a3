// Restarts and the step budget (StepSavingConfig::max_env_steps, RestartConfig). Neither is the
// thesis's: both are opt-in and off in all its configs (docs/semantics.md, "Decisions and
// deviations"). Why: a step budget is what a fixed time on one machine buys, and on the main job a
// population that has not found a stride by a third of its budget rarely finds one later, while a
// fresh population is another draw (docs/benchmarks.md section 17).
#include <cstdint>

#include "tpg/evolve/trainer.hpp"

namespace tpg {

// The step budget: training stops after the first generation whose end brings the run's environment
// steps to at least max_env_steps (0: no budget).
bool Trainer::step_budget_spent() const {
  const std::uint64_t budget = config_.saving.max_env_steps;
  return budget != 0 && env_steps_ >= budget;
}

// Restarts (RestartConfig): after a generation, a population that has spent restart_steps since it
// started while the run's best stays below restart_below (the run's best: every earlier population
// stayed below it too, so this is the population's own best) gives way to a fresh one. Its uids go
// on from the run's counter, so ages stay ordered.
void Trainer::maybe_restart(GenerationStats& st) {
  const RestartConfig& r = config_.restart;
  if (!r.on() || env_steps_ - restart_from_ < r.restart_steps || best_ever_ >= r.restart_below) return;
  // Under a step budget a fresh population needs at least the steps its predecessor had to reach the
  // bar; with less left it could only replace the run's agents by younger, weaker ones.
  const std::uint64_t budget = config_.saving.max_env_steps;
  if (budget != 0 && (env_steps_ >= budget || budget - env_steps_ < r.restart_steps)) return;
  Graph fresh;
  fresh.set_gp(graph_.gp());
  fresh.set_uid_counter(graph_.uid_counter());
  graph_ = std::move(fresh);
  top_.clear();
  ++restarts_;
  restart_from_ = env_steps_;
  seed_population(restarts_);
  st.restarted = true;
}

}  // namespace tpg
