#pragma once
// The generalization protocol of thesis 5.5.2 (chapter 5, multi-task ViZDoom): the top agents of each
// curriculum run play every task of the curriculum on the same held-out seeds; s_i(g) is agent i's
// mean return on task g. Eq. 5.2 (min-max normalisation per task over the agents assessed together)
// and eq. 5.3 (the sum over a combination of tasks) are `normalize_scores` and `combination_sums`;
// `generalization_table` applies them to every run given (pooled) and to the runs of each seed (a
// TPGd / TPGr pair of the study); the Wilcoxon tests of Table 5.2 are in scripts/vizdoom_report.py.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "tpg/analysis/champion_selection.hpp"
#include "tpg/analysis/run_folder.hpp"
#include "tpg/io/files.hpp"

namespace tpg {

/// The memory a memory agent's held-out episodes start from (issue 35 item 4): kCold, a cold memory
/// every episode (as `tpg eval`; the default); kTrained, chain 0 of the run's memory.json, the
/// population memory as training left it, which is the condition its agents were trained in (each
/// episode starts from its own copy, so scores do not depend on order).
enum class HeldOutMemory : std::uint8_t { kCold, kTrained };
const char* to_string(HeldOutMemory m);

/// Where a run's candidates come from (issue 35 item 3). kTop: RUN/top/ as training wrote it, ranked
/// by eq. 4.3 over the last R windows at the final generation, so a task drawn in none of them did not
/// rank them (the committed study: seeds 1 and 4 never ranked on Basic or Defend the Center).
/// kEveryTask: a post-training step (thesis 5.5.2, "the top 20 agents are identified from training"):
/// every root of the final population (RUN/checkpoint.json) that training assessed (the survivors of
/// the last truncation; the children of the last refill have played nothing) plays `rank_episodes` episodes of every
/// task on the ranking seeds (kRankSeeds: in the training seeds' range, never a held-out seed), with
/// the memory condition of `memory`; per task the mean returns are normalised by eq. 4.2 with the
/// run's curriculum_norm, and the candidates are the roots with the best sum over all T tasks (eq.
/// 4.3 with one window per task; ties to the lower uid).
enum class Candidates : std::uint8_t { kTop, kEveryTask };
const char* to_string(Candidates c);
/// The ranking seeds' first: the bottom of the training range (tpg/rng/streams.hpp).
inline constexpr std::uint64_t kRankSeeds = std::uint64_t{1} << 31;

struct GeneralizationOptions {
  HeldOutMemory memory = HeldOutMemory::kCold;
  Candidates candidates = Candidates::kTop;
  std::uint32_t rank_episodes = 0;  ///< kEveryTask: episodes per task and root (0 = the run's e)
  std::uint32_t episodes = 50;  ///< initialisations per task (thesis 5.5.2: 50)
  std::uint64_t seed = 0;       ///< first held-out seed; every agent plays seeds [seed, seed + episodes) on every task
  std::uint32_t top = 20;       ///< agents per run (thesis 5.5.2: the top 20)
  int threads = 0;              ///< 0 = all cores; results do not depend on it
};
/// Throws std::invalid_argument naming the option when a count is 0 or the seeds reach the training
/// seeds (>= kTrainSeedBase).
void validate(const GeneralizationOptions& o);

/// A root of the final population scored on every task (Candidates::kEveryTask).
struct RankedRoot {
  TeamId root = kNoId;
  double training_fitness = 0;   ///< NaN when it has none
  std::vector<double> mean;      ///< [task]: mean return on the ranking seeds
  std::vector<double> F;         ///< [task]: eq. 4.2 over the population's means
  double sum = 0;                ///< eq. 4.3 over the T tasks
};
/// Scores every root of the checkpoint's population on every task and ranks them, best first (see
/// Candidates::kEveryTask). Throws FileError for a single-task run.
std::vector<RankedRoot> rank_on_every_task(const CheckpointData& run, const std::filesystem::path& file,
                                           std::uint32_t episodes, HeldOutMemory memory, EvaluationBackend& backend);
/// ranking.csv rows of one run: run,rank,team,training_fitness,task,env,mean,F,sum.
std::string ranking_csv_rows(const std::string& run, const std::vector<EnvSpec>& tasks,
                             const std::vector<RankedRoot>& ranked);

/// One top agent of a run on every task.
struct AgentGeneralization {
  std::uint32_t rank = 0;  ///< 1-based rank by training fitness (top/agent_<rank>.json)
  std::filesystem::path file;
  double training_fitness = 0;                 ///< NaN when the file has none
  std::vector<std::vector<double>> returns;    ///< [task][episode], seed order
  std::vector<std::vector<std::uint32_t>> lengths;
  std::vector<ReturnSummary> summary;          ///< [task]; summary[g].mean is s_i(g)
  double rank_sum = std::numeric_limits<double>::quiet_NaN();  ///< kEveryTask: RankedRoot::sum
};

struct RunGeneralization {
  std::string name;  ///< output name (the run folder's name, made unique)
  std::string dir;   ///< the run folder as given (normalised)
  std::string type;  ///< "tpgd" (atomic actions) or "tpgr" (action programs), or "sbb" / "gp" prefixed likewise
  std::uint64_t seed = 0;
  std::uint32_t generations = 0;
  std::vector<EnvSpec> tasks;  ///< the curriculum, in task-id order
  std::vector<AgentGeneralization> agents;
  std::vector<RankedRoot> ranking;  ///< kEveryTask: the whole population, best first
};

/// Plays the protocol on one curriculum run folder (a single-task run is refused with a FileError).
RunGeneralization generalize_run(const RunFolder& run, const std::string& name, const GeneralizationOptions& o,
                                 EvaluationBackend& backend);

/// Eq. 5.2: scores[i][g] -> 100 (s_i(g) - min_k s_k(g)) / (max_k s_k(g) - min_k s_k(g)), k over every
/// agent given. A task on which every agent scored the same has no range: every agent gets 0 there
/// (the thesis is silent; 0 keeps a task that tells the agents apart from being outweighed).
std::vector<std::vector<double>> normalize_scores(const std::vector<std::vector<double>>& scores);

/// The task combinations of eq. 5.3 in Table 5.2's order: every subset of `tasks` tasks of size
/// `min_size` .. tasks, smaller sizes first, each in lexicographic order of task ids.
std::vector<std::vector<std::uint32_t>> task_combinations(std::uint32_t tasks, std::uint32_t min_size = 3);

/// Eq. 5.3: per agent, the sum of its normalised scores over each combination ([agent][combination]).
std::vector<std::vector<double>> combination_sums(const std::vector<std::vector<double>>& normalized,
                                                  const std::vector<std::vector<std::uint32_t>>& combinations);

/// One row of table.csv: within `group` (the agents normalised together), the eq. 5.3 sum over
/// `combination` of the agents of one run type: its mean and its best over those agents.
struct CombinationRow {
  std::string group;  ///< "pooled" (every run given) or "seed<S>" (the runs of config seed S)
  std::vector<std::uint32_t> combination;
  std::string type;
  std::uint32_t agents = 0;
  double mean = 0, best = 0;
};
/// Groups: "pooled", then "seed<S>" for each config seed in increasing order. In each group the
/// agents of every run in it are normalised together (eq. 5.2: both types on one scale, else their
/// sums are incomparable), then summed per combination of 3..T tasks (eq. 5.3); one row per group,
/// combination and run type (types in name order).
std::vector<CombinationRow> generalization_table(const std::vector<RunGeneralization>& runs);
/// table.csv: group,tasks,type,agents,mean,best (tasks = the combination's task ids joined by '-').
std::string generalization_table_csv(const std::vector<CombinationRow>& rows);

/// scores.csv: run,type,seed,rank,training_fitness,task,env,episodes,mean,sd,median,min,max (one row
/// per agent and task).
std::string generalization_scores_csv(const std::vector<RunGeneralization>& runs);
/// returns.csv: run,type,rank,task,seed,return,length (every episode).
std::string generalization_returns_csv(const std::vector<RunGeneralization>& runs, std::uint64_t first_seed);
/// generalization.json: {"format": "tpg-generalization", "version": 1, options, runs: [name, dir, type,
/// seed, generations, tasks: [{id, env_params}], agents: [{rank, file, training_fitness, tasks: [summary]}]]}.
std::string generalization_json(const std::vector<RunGeneralization>& runs, const GeneralizationOptions& o);

}  // namespace tpg
