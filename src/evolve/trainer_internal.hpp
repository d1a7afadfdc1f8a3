#pragma once
// Helpers shared by the Trainer's translation units (private to src/evolve; the Trainer's member
// functions live in trainer.cpp and one file per mechanism beside it, see trainer.hpp).

#include <algorithm>
#include <filesystem>
#include <limits>
#include <vector>

#include "tpg/evolve/trainer.hpp"

namespace tpg::trainer_detail {

inline constexpr double kNegInf = -std::numeric_limits<double>::infinity();

inline std::filesystem::path checkpoint_path(const std::filesystem::path& dir) { return dir / "checkpoint.json"; }

// The no-progress early end (StepSavingConfig), on training jobs only: TPG and SBBr slots alike.
inline void set_no_progress_rule(EvalJob& job, const StepSavingConfig& sv) {
  job.progress_steps = sv.no_progress_steps;
  job.progress_distance = sv.no_progress_distance;
  job.progress_reward = sv.no_progress_reward;
}

// Algorithms 8 and 9, lines 10-14: an improvement is a generation best above the best so far; any
// other generation (none evaluated included) adds one to the stall count.
inline void track_best(const GenerationStats& st, double& best, std::uint32_t& stall) {
  if (st.evaluated > 0 && st.fit_max > best) {
    best = st.fit_max;
    stall = 0;
  } else {
    ++stall;
  }
}

// fit_min / fit_mean / fit_max of the agents' fitness (all 0 when there are none).
inline void fitness_stats(const Graph& g, const std::vector<TeamId>& agents, GenerationStats& st) {
  st.fit_min = st.fit_max = st.fit_mean = 0;
  if (agents.empty()) return;
  double sum = 0;
  st.fit_min = std::numeric_limits<double>::infinity();
  st.fit_max = kNegInf;
  for (TeamId t : agents) {
    const double f = g.team(t).fitness.value();
    sum += f;
    st.fit_min = std::min(st.fit_min, f);
    st.fit_max = std::max(st.fit_max, f);
  }
  st.fit_mean = sum / static_cast<double>(agents.size());
}

}  // namespace tpg::trainer_detail
