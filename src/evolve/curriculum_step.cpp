// The multi-task curriculum in the generation loop (thesis 4.3; tpg-semantics.md section 6): which
// task the current window plays, and eqs 4.1-4.3 after a TPG generation's evaluation. The task draw,
// the score record and the fitness of eq. 4.3 themselves are in curriculum.cpp.
#include "tpg/evolve/curriculum.hpp"
#include "tpg/evolve/trainer.hpp"
#include "trainer_internal.hpp"

namespace tpg {

std::uint32_t Trainer::current_task() const {
  const CurriculumConfig& c = config_.curriculum;
  if (!c.on()) return 0;
  return curriculum_task(config_.seed, static_cast<std::uint32_t>(c.tasks.size()), tpg_generations_ / c.tau);
}

const EnvSpec& Trainer::current_env() const {
  return config_.curriculum.on() ? config_.curriculum.tasks[current_task()] : config_.env;
}

// Eqs 4.1-4.3 after a curriculum generation's evaluation: `evaluate` left each agent's mean game score
// of this generation as its fitness; it joins the agent's record of the window (eq. 4.1), and then
// every root's fitness becomes eq. 4.3 over the last R windows. The per-window bests are the elites.
void Trainer::curriculum_step(const std::vector<TeamId>& evaluated, std::uint32_t task, GenerationStats& st,
                              std::vector<TeamId>& elites) {
  const CurriculumConfig& cur = config_.curriculum;
  st.task = task;
  st.window = tpg_generations_ / cur.tau;
  st.task_best = st.fit_max;
  st.task_mean = st.fit_mean;
  for (TeamId t : evaluated) {
    Team& T = graph_.team(t);
    double sum = 0;
    for (const EpisodeRecord& e : T.episodes) sum += e.episode_return;
    add_task_score(T, st.window, st.task, sum, static_cast<std::uint32_t>(T.episodes.size()), cur.R);
  }
  curriculum_fitness(graph_, graph_.roots(), st.window, cur, &elites);
  trainer_detail::fitness_stats(graph_, evaluated, st);
}

}  // namespace tpg
