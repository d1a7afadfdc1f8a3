#include "tpg/evolve/curriculum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tpg/rng/streams.hpp"

namespace tpg {

std::uint32_t curriculum_task(std::uint64_t run_seed, std::uint32_t tasks, std::uint32_t window) {
  const std::uint32_t cycle = window / tasks;
  Rng rng = make_stream(run_seed, Purpose::kCurriculum, cycle, 0);
  std::vector<std::uint32_t> pool(tasks);
  for (std::uint32_t i = 0; i < tasks; ++i) pool[i] = i;
  std::uint32_t drawn = 0;
  for (std::uint32_t k = 0; k <= window % tasks; ++k) {
    const std::size_t i = rng.index(pool.size());
    drawn = pool[i];
    pool.erase(pool.begin() + static_cast<std::ptrdiff_t>(i));
  }
  return drawn;
}

void add_task_score(Team& team, std::uint32_t window, std::uint32_t task, double sum, std::uint32_t episodes,
                    std::uint32_t R) {
  auto& s = team.task_scores;
  if (s.empty() || s.back().window != window) s.push_back(TaskScore{window, task, 0.0, 0});
  s.back().sum += sum;
  s.back().count += episodes;
  const std::uint32_t first = window + 1 >= R ? window + 1 - R : 0;
  std::erase_if(s, [&](const TaskScore& t) { return t.window < first; });
}

double normalized_task_score(double f, double max, double min, CurriculumNorm norm) {
  if (norm == CurriculumNorm::kMinMax) return max > min ? (f - min) / (max - min) : 1.0;
  if (max > 0) return f / max;  // eq. 4.2 as written
  if (max < 0) return 1.0 - (max - f) / -max;
  return max > min ? 1.0 - (max - f) / (max - min) : 1.0;
}

void curriculum_fitness(Graph& g, const std::vector<TeamId>& roots, std::uint32_t window,
                        const CurriculumConfig& config, std::vector<TeamId>* elites) {
  const std::uint32_t first = window + 1 >= config.R ? window + 1 - config.R : 0;
  const std::uint32_t n = window - first + 1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> max(n, -kInf), min(n, kInf);
  std::vector<TeamId> best(n, kNoId);
  auto record = [&](const Team& t, std::uint32_t w) -> const TaskScore* {
    for (const TaskScore& s : t.task_scores)
      if (s.window == w && s.count > 0) return &s;
    return nullptr;
  };
  // The eligible agents of eq. 4.2: the roots with a record of the window.
  for (TeamId r : roots) {
    const Team& t = g.team(r);
    for (std::uint32_t k = 0; k < n; ++k) {
      const TaskScore* s = record(t, first + k);
      if (!s) continue;
      const double f = s->mean();
      min[k] = std::min(min[k], f);
      if (best[k] == kNoId || f > max[k] || (f == max[k] && t.meta.uid < g.team(best[k]).meta.uid)) {
        max[k] = f;
        best[k] = r;
      }
    }
  }
  std::uint32_t windows = 0;  // windows some root played
  for (std::uint32_t k = 0; k < n; ++k) windows += best[k] != kNoId;
  for (TeamId r : roots) {
    Team& t = g.team(r);
    double sum = 0;
    std::uint32_t played = 0;
    for (std::uint32_t k = 0; k < n; ++k) {
      const TaskScore* s = record(t, first + k);
      if (!s) continue;
      sum += normalized_task_score(s->mean(), max[k], min[k], config.norm);
      ++played;
    }
    if (played == 0) {
      t.fitness.reset();
      continue;
    }
    // Eq. 4.3 sums over the last R windows; a window the agent did not play (it was born after it)
    // counts as its mean over the windows it did play (kMean) or as 0 (kZero).
    t.fitness = config.missing == CurriculumMissing::kMean && played < windows ? sum / played * windows : sum;
  }
  if (elites) {
    elites->clear();
    for (TeamId b : best)
      if (b != kNoId && std::find(elites->begin(), elites->end(), b) == elites->end()) elites->push_back(b);
  }
}

}  // namespace tpg
