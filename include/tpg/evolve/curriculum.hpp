#pragma once
// The multi-task curriculum (thesis 4.3, eqs 4.1-4.3; tpg-semantics.md section 6; docs/semantics.md
// "Curriculum"). Time is cut into windows of tau TPG generations; window w plays one task, drawn
// uniformly without replacement from the T tasks, the pool refilled when empty. An agent's f(i, S) is
// its mean game score over its encounters with S in a window (eq. 4.1), F(i, S) that score relative
// to the best eligible agent's (eq. 4.2) and its fitness the sum of F over the last R windows (eq. 4.3).

#include <cstdint>
#include <vector>

#include "tpg/graph/graph.hpp"
#include "tpg/io/config.hpp"

namespace tpg {

/// The task of window `window`: windows [cT, (c+1)T) are cycle c, which draws the T tasks one by one
/// uniformly from those not yet drawn in the cycle (stream (seed, kCurriculum, c)). A pure function
/// of (seed, T, window), so resuming needs no curriculum state.
std::uint32_t curriculum_task(std::uint64_t run_seed, std::uint32_t tasks, std::uint32_t window);

/// Adds an evaluation (the sum of `episodes` returns on `task`) to the team's record of `window` and
/// forgets the records older than the last R windows (those before window - R + 1).
void add_task_score(Team& team, std::uint32_t window, std::uint32_t task, double sum, std::uint32_t episodes,
                    std::uint32_t R);

/// Eq. 4.2 for one agent: f / max when max > 0. When max <= 0, f / max would rank the worst first,
/// so F = 1 - (max - f) / |max| (max < 0; equal to f / max when max > 0), or with max = 0,
/// F = 1 - (max - f) / (max - min) (and 1 when every agent scored 0): the best agent gets 1 either
/// way and the order is kept. With CurriculumNorm::kMinMax: (f - min) / (max - min), 1 when every
/// agent scored the same.
double normalized_task_score(double f, double max, double min, CurriculumNorm norm = CurriculumNorm::kRatio);

/// Eq. 4.3 over `roots` at window `window`: sets each root's fitness from its records of the last R
/// windows (missing windows by config.missing) and, when `elites` is given, returns there the
/// per-window elites: for each of those windows the root with the best f(i, S) (ties: older first),
/// each once. A window counts when some root has a record of it; roots with no record in any of them
/// get no fitness.
void curriculum_fitness(Graph& g, const std::vector<TeamId>& roots, std::uint32_t window,
                        const CurriculumConfig& config, std::vector<TeamId>* elites = nullptr);

}  // namespace tpg
