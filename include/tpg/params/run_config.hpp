#pragma once
// A run's parameters as plain data: what the thesis's Tables 6.1 and 5.1 and the profile keys of
// tpg-semantics.md set, with no TOML and no I/O. The floor below core: the genome's code (core,
// graph), the environments and everything above read these structs; io parses them from config
// files and writes them back (tpg/io/config.hpp), and only io knows the file format.

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace tpg {

// ---- Probabilistic indexed memory (thesis 5.4, eq. 5.1; tpg-semantics.md section 7) ----

/// (profile) What one write decides at random: whole columns (the thesis: "writes the contents of
/// the MaxReg register values to each column ... such that the probability of a write follows"
/// eq. 5.1) or each cell separately with its column's probability (PyTPG).
enum class MemoryWrite : std::uint8_t { kColumn, kCell };

/// The probability shape over the offset c of a column from the centre. kQuadratic is eq. 5.1,
/// alpha - (beta c)^2; the two others are PyTPG's alternatives, 1 / (pi (c^2 + 1)) and
/// 0.25 / (0.5 pi (c^2 + 0.25)).
enum class MemoryProfile : std::uint8_t { kQuadratic, kCauchy, kCauchyNarrow };

/// Where a memory lives (tpg-semantics.md section 7): off; one memory per chain of agents carried
/// across agents and generations (the thesis's population-wide memory); reset before each agent;
/// reset before each episode.
enum class MemoryScope : std::uint8_t { kOff, kPopulation, kAgent, kEpisode };

// ---- Environments ----

/// The thesis's six periodic inputs appended to the observation (tpg/envs/periodic_inputs.hpp).
enum class PeriodicInputs : std::uint8_t { kNone, kHarness, kText };

/// An environment id plus optional numeric parameters (for example Pendulum's "g") and observation
/// wrappers; recorded in champion files so that a replay builds the same environment.
struct EnvSpec {
  std::string id;
  std::map<std::string, double> params;
  /// The thesis's six periodic inputs appended to the observation (tpg/envs/periodic_inputs.hpp).
  PeriodicInputs periodic_inputs = PeriodicInputs::kNone;
  bool operator==(const EnvSpec&) const = default;
};

// ---- The run ----

enum class Algorithm : std::uint8_t { kGp, kSbb, kTpg };
enum class ActionKind : std::uint8_t { kDiscrete, kProgram };     ///< TPGd atomic actions | TPGr action programs
enum class PopulationMode : std::uint8_t { kRoots, kTeams };      ///< (profile) section 4
enum class RegisterMode : std::uint8_t { kEpisode, kDecision };   ///< section 1
enum class MutationLoop : std::uint8_t { kUntilChanged, kOnce };  ///< (profile) Algorithm 2
enum class Profile : std::uint8_t { kPytpg, kThesisText };
/// (profile) TPGd's "at least two learners with different actions" (thesis 2.5.2; a team pointer
/// counts as an action): kInitial = at initialisation only (PyTPG), kKept = also kept through
/// learner deletion, action mutation and hitchhiker removal (the thesis text).
enum class DistinctActions : std::uint8_t { kInitial, kKept };

/// Rampancy (freq, r_min, r_max), thesis 4.4; freq = 0 disables it.
struct Rampancy {
  std::uint32_t freq = 0;
  std::uint32_t r_min = 1;
  std::uint32_t r_max = 1;
  bool operator==(const Rampancy&) const = default;
};

/// The evolutionary parameters, named as in the thesis (Algorithm 1 inputs and "mutateParams").
struct EvolutionParams {
  std::uint32_t N = 360;
  std::uint32_t G = 100;
  double gap = 0.5;
  std::uint32_t e = 5;
  Rampancy rampancy{};
  std::uint32_t team_min = 2;
  std::uint32_t team_max = 4;  ///< 0 = no upper bound
  std::uint32_t team_maxInit = 2;
  double lrnr_del = 0.3;
  double lrnr_add = 0.3;
  double lrnr_mut = 0.7;
  double prog_mut = 0.5;
  double act_mut = 0.7;
  double act_atom = 0.8;  ///< forced to 1 for algorithm = "sbb"
  std::uint32_t prog_maxInit = 128;
  std::uint32_t prog_regs = 8;
  std::uint32_t actProg_maxInit = 128;
  std::uint32_t actProg_regs = 8;
  double inst_del = 0.5;
  double inst_add = 0.5;
  double inst_swp = 0.5;
  double inst_mut = 0.5;
  std::uint32_t prog_max = 0;  ///< safety cap on program length; 0 = off (thesis: no bound)
  MutationLoop mutation_loop = MutationLoop::kOnce;
  PopulationMode population = PopulationMode::kRoots;
  DistinctActions distinct_actions = DistinctActions::kInitial;
  bool reevaluate_survivors = false;
  std::uint32_t g_hh = 0;  ///< hitchhiker removal every g_hh generations; 0 = off
  /// Intermittent SBBr sub-populations (TPGr+SBBr, thesis 4.2, Algorithms 8-9; tpg-semantics.md
  /// section 5): at most G_sbb generations per phase (0 = no phases), started at generation 0 and when
  /// the TPG best has not improved for more than g_fail generations; a phase stops early after more
  /// than g_fail generations without improvement; its n_sbb best teams become pointer targets.
  std::uint32_t G_sbb = 0;
  std::uint32_t g_fail = 100;
  std::uint32_t n_sbb = 20;
  bool operator==(const EvolutionParams&) const = default;
};

/// Probabilistic indexed memory (thesis 5.4, tpg-semantics.md section 7). The cells per column are
/// MaxReg = prog_regs; the keys are written to config.toml only when the memory is on.
struct MemoryConfig {
  MemoryScope scope = MemoryScope::kOff;
  std::uint32_t columns = 100;  ///< L (even)
  MemoryWrite write = MemoryWrite::kCell;
  MemoryProfile profile = MemoryProfile::kQuadratic;
  double alpha = 0.25;  ///< eq. 5.1 (quadratic profile)
  double beta = 0.01;
  /// population scope: the number of ordered chains, each with its own memory; agent a of a batch
  /// belongs to chain a mod chains (never the thread count). 1 = the thesis's single memory.
  std::uint32_t chains = 1;
  bool on() const { return scope != MemoryScope::kOff; }
  bool operator==(const MemoryConfig&) const = default;
};

/// Opt-in ways to spend fewer environment steps in training (issue 19). They change what evolution
/// does, so they are off in every thesis config; the keys are written to config.toml only when on,
/// and a run with them logs the steps it spent (log.csv column env_steps). Evaluation outside
/// training (`tpg eval`, analyze, generalize) always plays whole episodes.
struct StepSavingConfig {
  /// No-progress early end: a training episode ends, counted as truncated, once the environment's
  /// progress (BipedalWalker: hull x, world units) has not risen by no_progress_distance over
  /// no_progress_steps steps. 0 = off.
  std::uint32_t no_progress_steps = 0;
  double no_progress_distance = 0.0;
  /// Added to the return of a training episode that the no-progress rule ends (0 = nothing). A value
  /// such as BipedalWalker's -100 makes stopping cost what falling costs, so standing still is no
  /// longer a safe place for a population to settle (it changes the fitness; opt-in).
  double no_progress_reward = 0.0;
  /// Racing: new agents first play racing_episodes of the e episodes; only those whose mean so far is
  /// at least the worst surviving root's fitness play the rest (the others keep that mean, which
  /// cannot survive). 0 = off; else in [1, e - 1]. Not with a curriculum or the indexed memory.
  std::uint32_t racing_episodes = 0;
  /// A step budget: training stops after the first generation whose end brings the run's environment
  /// steps (log.csv env_steps, summed) to at least max_env_steps, or at G, whichever comes first, so a
  /// run that has found walkers (long episodes) does fewer generations than one whose agents stand.
  /// The steps are the run's own, so where it stops is the same for every thread count. 0 = off.
  std::uint64_t max_env_steps = 0;
  /// Snapshots (issue 33 item 2: a budget curve from one run): after the first generation whose end
  /// brings the run's steps to at least S, for each S here (increasing, each below max_env_steps),
  /// RUN/snapshots/steps_<S>/ gets config.toml, log.csv, champion.json and top/ as they are then. A
  /// snapshot changes nothing in the run; it is the state a run with max_env_steps = S would end
  /// in, except where a restart's rule looks at the budget left (RestartConfig). Empty = none.
  std::vector<std::uint64_t> snapshot_env_steps;
  /// Shared episodes (exact): the agents of a batch that play the same episode are stepped together
  /// while they choose the same actions (bit for bit), so each distinct course of the episode is
  /// simulated once; where an agent's action differs, its course is replayed from the reset and goes
  /// on alone. Every result, fitness, selection and file is what playing each agent alone gives;
  /// only env_steps (the steps simulated, replays included) and the time are smaller. Under a step
  /// budget a run therefore gets further before it stops. Not with the indexed memory, nor on the MPI
  /// backend. Off by default, so committed step counts reproduce.
  bool share_episodes = false;
  bool on() const {
    return no_progress_steps != 0 || racing_episodes != 0 || max_env_steps != 0 || share_episodes;
  }
  bool operator==(const StepSavingConfig&) const = default;
};

/// Progress elites (opt-in, not the thesis's; issue 19; docs/semantics.md, "Progress elites"): at each
/// truncation of the root population, the progress_elites evaluated roots whose episodes moved
/// furthest forward on average (EvalResult::progress; ties to the lower uid) survive whatever their
/// fitness, as a curriculum's per-task elites do: the next worse root goes instead, so floor(R gap)
/// are still deleted. On BipedalWalker an agent that steps and falls (-100) scores below one that
/// kneels and stays (+11), so a population that has learnt to kneel deletes every agent that tries to
/// walk; the elites keep those that went furthest, to breed. SBBr phases' populations do not have
/// them. 0 = off; needs an environment that reports progress.
/// progress_elites_no_falls: a training episode that ended in a fall (EvalResult::fell) counts no
/// progress in that mean, so the elites are the roots that moved furthest without falling, not those
/// that lunged forward and fell (session 11's pilots, docs/benchmarks.md section 16). Needs the
/// elites on and an environment that reports falls.
struct NicheConfig {
  std::uint32_t progress_elites = 0;
  bool progress_elites_no_falls = false;
  bool on() const { return progress_elites != 0; }
  bool operator==(const NicheConfig&) const = default;
};

/// Survivor episodes (opt-in, not the thesis's; issue 33; docs/semantics.md, "Survivor episodes"):
/// every generation, each surviving root (one with a fitness from an earlier generation) whose record
/// holds fewer than survivor_episodes_max episodes plays survivor_episodes more, on the first slots of
/// the generation's common seeds, and its fitness becomes the mean over all its recorded episodes. So
/// a root's fitness rests on more episodes the longer it lives: a gait that scored well on three lucky
/// seeds and falls on one in four is found out, and the champion and top/ are ranked on up to
/// survivor_episodes_max episodes rather than e. Without it (the thesis) a survivor keeps the fitness
/// of the e episodes it played when new. 0 = off; in [1, e] (a survivor plays slots 0..s-1) with
/// survivor_episodes_max > e. Not with a curriculum (every root replays there), reevaluate_survivors,
/// SBBr phases or the indexed memory. survivor_episodes_from_steps = S (with a step budget) starts
/// them only once the run has spent S environment steps: until then the run is the run without
/// them, step for step, and from then on the records grow ("selection on more episodes late in the
/// run", issue 33), so the early search keeps its pace and the late one stops crowning lucky gaits.
struct SurvivorEpisodesConfig {
  std::uint32_t survivor_episodes = 0;
  std::uint32_t survivor_episodes_max = 0;
  std::uint64_t survivor_episodes_from_steps = 0;  ///< 0 = from the start
  bool on() const { return survivor_episodes != 0; }
  /// Whether survivors play this generation, the run having spent `steps` before it.
  bool active(std::uint64_t steps) const { return on() && steps >= survivor_episodes_from_steps; }
  bool operator==(const SurvivorEpisodesConfig&) const = default;
};

/// Restarts (opt-in, not the thesis's; issue 19; docs/semantics.md, "Restarts"): a population that
/// has spent restart_steps environment steps since it started without any root reaching a fitness of
/// restart_below is replaced, after that generation, by a fresh initial population (its own random
/// streams: the restart count is the initial population's stream generation). The run goes on with
/// its generation count, step count and budget; the run's best_ever is kept. Under a step budget
/// there is no restart once fewer than restart_steps steps of it are left. Runs that reach
/// restart_below in time are not touched. Not with SBBr phases, a curriculum or the memory.
struct RestartConfig {
  std::uint64_t restart_steps = 0;  ///< 0 = off
  double restart_below = 0.0;
  bool on() const { return restart_steps != 0; }
  bool operator==(const RestartConfig&) const = default;
};

/// How eq. 4.3 counts a window of the last R that an agent did not play (it was born later):
/// kMean = as the mean of its F over the windows it played (the default; docs/semantics.md), kZero
/// = as 0 (the literal sum, under which a child can hardly outrank an agent that played all R).
enum class CurriculumMissing : std::uint8_t { kMean, kZero };

/// Eq. 4.2, F(i, S) from the window's scores f: kRatio = f / max as the thesis writes it (with
/// normalized_task_score's rule for max <= 0; the default, so that committed runs stay as they
/// were), kMinMax = (f - min) / (max - min), PyTPG's shift-invariant scorer. Under kRatio F is
/// unbounded below when max is near 0 (f = -8, max = 0.01 gives -800), so one task's window can
/// decide eq. 4.3's sum; kMinMax keeps every window's F in [0, 1] (docs/semantics.md, "Curriculum").
enum class CurriculumNorm : std::uint8_t { kRatio, kMinMax };

/// The multi-task curriculum (thesis 4.3, eqs 4.1-4.3; tpg-semantics.md section 6). With tasks, a
/// task is drawn every tau TPG generations without replacement (the pool refilled when empty), every
/// root plays every generation, and fitness is eq. 4.3 over the last R windows.
struct CurriculumConfig {
  static constexpr std::uint32_t kMaxTasks = 64;  ///< docs/files.md, limits
  std::vector<EnvSpec> tasks;  ///< empty = a single-task run on RunConfig::env
  std::uint32_t tau = 5;
  std::uint32_t R = 3;
  CurriculumMissing missing = CurriculumMissing::kMean;
  CurriculumNorm norm = CurriculumNorm::kRatio;
  bool on() const { return !tasks.empty(); }
  bool operator==(const CurriculumConfig&) const = default;
};

/// Everything a run needs; `tpg train` writes it back resolved (every default filled in).
struct RunConfig {
  Profile profile = Profile::kPytpg;
  Algorithm algorithm = Algorithm::kTpg;
  ActionKind action = ActionKind::kProgram;
  /// The environment; in a curriculum run, the first task (all tasks share its spaces).
  EnvSpec env{"CartPole-v1", {}};
  std::uint32_t frames = 0;      ///< per-episode step cap; 0 = the environment's time limit
  std::vector<std::string> ops;  ///< resolved op names (a preset name in the file expands here)
  RegisterMode registers = RegisterMode::kEpisode;
  std::uint64_t seed = 0;
  std::uint32_t checkpoint_every = 10;  ///< generations between checkpoints; 0 = only at the end / on signal
  EvolutionParams evo{};
  MemoryConfig memory{};
  CurriculumConfig curriculum{};
  StepSavingConfig saving{};
  NicheConfig niche{};
  RestartConfig restart{};
  SurvivorEpisodesConfig survivors{};
  /// Training under varied environments (opt-in, not the thesis's; issue 33; docs/semantics.md,
  /// "Training variants"): training episode slot k (k = 0..e-1, root and SBBr generations alike) plays
  /// under env's parameters overlaid by train_env_params[k mod V] (a variant may set some parameters
  /// and keep the others), so one agent's e episodes span the variants, for example BipedalWalker
  /// under physics "2.3.10" and "2.4.1", and a gait that needs one contact rule scores less. Only
  /// training: agent files, champion traces, hitchhiker traces and every evaluation after training
  /// use env as it is. Empty = off. Not with a curriculum (its tasks are its environments).
  static constexpr std::uint32_t kMaxTrainVariants = 64;  ///< docs/files.md, limits
  std::vector<std::map<std::string, double>> train_env_params;
  static constexpr std::uint32_t kDefaultTopK = 5;
  std::uint32_t top_k = kDefaultTopK;  ///< how many top agents RUN/top/ holds (thesis 6.4.2: 5; chapter 5: 20)
  bool operator==(const RunConfig&) const = default;
};

/// The environment of training episode slot k: env with train_env_params[k mod V] laid over its
/// parameters (RunConfig::train_env_params); env itself when there are no variants.
inline EnvSpec training_env(const RunConfig& c, std::uint32_t slot) {
  if (c.train_env_params.empty()) return c.env;
  EnvSpec s = c.env;
  for (const auto& [k, v] : c.train_env_params[slot % c.train_env_params.size()]) s.params[k] = v;
  return s;
}

/// The largest run seed: config.toml stores it as a TOML integer (int64). The CLI's --seed and the
/// Python module's seed= are checked against it.
inline constexpr std::uint64_t kMaxSeed = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());

}  // namespace tpg
