// The training champion of a generation (best root by training fitness, ties: older first): its
// return statistics and one traced episode on the generation's first training seed, which gives
// log.csv's complexity columns (the thesis's complexity measures, 5.5.3 and 6.4.2). The trace plays
// from a copy of the memory, so it changes nothing the run goes on with.
#include <chrono>
#include <cmath>

#include "tpg/eval/episode.hpp"
#include "tpg/evolve/selection.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/graph/tracer.hpp"

namespace tpg {

void return_stats(const Team& t, double& mean, double& sd) {
  mean = sd = 0;
  if (t.episodes.empty()) return;
  for (const auto& e : t.episodes) mean += e.episode_return;
  mean /= static_cast<double>(t.episodes.size());
  for (const auto& e : t.episodes) sd += (e.episode_return - mean) * (e.episode_return - mean);
  sd = std::sqrt(sd / static_cast<double>(t.episodes.size()));
}

TeamId Trainer::champion() const {
  const std::vector<TeamId> ranked = rank_roots(graph_);
  return ranked.empty() ? kNoId : ranked.front();
}

// The training champion and its complexity over one traced episode (the first training seed).
void Trainer::trace_champion(GenerationStats& st) {
  st.champion = champion();
  if (st.champion == kNoId) return;
  const auto t0 = std::chrono::steady_clock::now();
  return_stats(graph_.team(st.champion), st.champ_mean, st.champ_sd);
  const Policy p = policy_for(st.champion);
  RecordingTracer tr;
  EvalJob job;
  job.env = current_env();
  job.seed = training_episode_seed(config_.seed, generation_, 0);
  job.max_steps = config_.frames;
  std::vector<double> cells = trace_memory();
  MemoryView view = trace_view(cells, 0);
  st.env_steps += make_runner(job.env)->run_traced(p, job, tr, cells.empty() ? nullptr : &view).length;
  st.champ = complexity(graph_, p, tr);
  st.trace_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace tpg
