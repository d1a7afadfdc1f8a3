#pragma once
// Learners and teams (thesis 2.5, 2.6; tpg-semantics.md section 2) as plain data with integer ids.

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "tpg/core/program.hpp"

namespace tpg {

using TeamId = std::uint32_t;
using LearnerId = std::uint32_t;
inline constexpr std::uint32_t kNoId = std::numeric_limits<std::uint32_t>::max();

/// Where a team or learner came from. Survives cloning, so that the SBBr material absorbed into the
/// TPG population can be counted (Figure 6.5).
struct Provenance {
  std::uint8_t origin = 0;  ///< 0 = the main population, 1 = an intermittent SBBr phase
  std::uint32_t phase = 0;  ///< SBBr phase number when origin == 1
  bool operator==(const Provenance&) const = default;
};

/// Bookkeeping carried with every team and learner.
struct GenomeMeta {
  std::uint64_t uid = 0;  ///< creation order over the whole run; lower = older (tie rule)
  std::uint32_t created_gen = 0;
  std::uint64_t parent_uid = 0;  ///< uid of the team or learner this was cloned from; 0 = none
  Provenance provenance{};
  bool operator==(const GenomeMeta&) const = default;
};

/// One episode of a fitness evaluation: enough to replay it.
struct EpisodeRecord {
  std::uint32_t task = 0;
  std::uint64_t seed = 0;
  double episode_return = 0.0;
  std::uint32_t length = 0;
  bool operator==(const EpisodeRecord&) const = default;
};

/// An agent's game score over one curriculum window (thesis 4.3): the sum and the count of its
/// episode returns on the window's task, so f(i, S) of eq. 4.1 = sum / count. Only curriculum runs
/// have them; a root keeps the last R windows' (tpg-semantics.md section 6).
struct TaskScore {
  std::uint32_t window = 0;  ///< curriculum window (TPG generation / tau)
  std::uint32_t task = 0;    ///< index into the config's tasks
  double sum = 0.0;
  std::uint32_t count = 0;
  double mean() const { return count ? sum / count : 0.0; }
  bool operator==(const TaskScore&) const = default;
};

enum class ActionType : std::uint8_t {
  kAtomic,   ///< a discrete atomic action (TPGd)
  kProgram,  ///< an action program emitting a real vector (TPGr); atomic in the TPGr sense
  kTeam,     ///< a pointer to another team
};

/// Learner = bid program + action (thesis 2.5.2, 3.2).
struct Learner {
  Program bid;
  ActionType action_type = ActionType::kAtomic;
  std::int64_t atomic = 0;  ///< kAtomic: the discrete action
  TeamId team = kNoId;      ///< kTeam: the target
  Program action_program;   ///< kProgram
  GenomeMeta meta;
  std::uint32_t ref_count = 0;  ///< derived: number of teams that hold this learner

  bool is_atomic() const { return action_type != ActionType::kTeam; }
};

/// Team = ordered list of learners (a learner may be shared by several teams).
struct Team {
  std::vector<LearnerId> learners;
  GenomeMeta meta;
  std::optional<double> fitness;  ///< mean return over `episodes`; empty = not evaluated
  std::vector<EpisodeRecord> episodes;
  /// Mean forward progress over `episodes` (EvalResult::progress); only runs with progress elites
  /// (NicheConfig) keep it, set with the fitness.
  std::optional<double> progress;
  std::vector<TaskScore> task_scores;  ///< curriculum runs: the last R windows, oldest first
  bool external = false;      ///< an injected SBBr team: not a root, exempt from selection
  std::uint32_t in_refs = 0;  ///< derived: number of live learners pointing at this team
};

}  // namespace tpg
