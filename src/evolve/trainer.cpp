// The generation loop (thesis Algorithm 1 on the root-team population, section 2.6.2; with G_sbb > 0
// Algorithm 8's interleaving with SBBr phases): construction, run() and run_generation(), and one TPG
// generation. Each mechanism the loop drives has its own file beside this one:
//   evaluation.cpp       evaluating agents on a generation's episodes (racing, an opt-in step saving)
//   refill.cpp           clone + mutate surviving roots up to the population target (rampancy, thesis 4.4)
//   sbb_phases.cpp       intermittent SBBr phases: where they start and end, an SBBr generation (4.2)
//   curriculum_step.cpp  the task of the current window and eqs 4.1-4.3 after evaluation (4.3)
//   hitchhikers.cpp      hitchhiker removal every g_hh TPG generations (6.3)
//   champion_trace.cpp   the training champion and its traced episode (complexity columns)
//   memory_jobs.cpp      the indexed memory a batch or a trace plays with (5.4)
//   restarts.cpp         restarts and the step budget (not the thesis's: docs/semantics.md)
//   run_files.cpp        log.csv, champion.json, top/, checkpoint.json, and resuming from them
#include "tpg/evolve/trainer.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <ctime>

#include "tpg/core/mutation.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/selection.hpp"
#include "trainer_internal.hpp"

namespace tpg {

using trainer_detail::checkpoint_path;
using trainer_detail::set_no_progress_rule;
using trainer_detail::track_best;

namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

// A fresh run; a resumed one is built from its checkpoint (run_files.cpp).
Trainer::Trainer(RunConfig config, std::filesystem::path out_dir, int threads)
    : config_(std::move(config)), out_dir_(std::move(out_dir)), best_ever_(trainer_detail::kNegInf) {
  init_common(threads);
  graph_.set_gp(config_.algorithm == Algorithm::kGp);
  if (std::filesystem::exists(checkpoint_path(out_dir_)))
    throw std::runtime_error(fmt::format(
        "{} already holds a run (checkpoint.json); resume it with `tpg train --resume {}` or choose another --out",
        out_dir_.string(), out_dir_.string()));
  std::filesystem::create_directories(out_dir_);
  seed_population(0);
  write_file_atomic(out_dir_ / "config.toml", to_toml(config_));
  write_file_atomic(out_dir_ / "log.csv", log_preamble(config_.curriculum.on(), logs_steps(config_)));
}

// The initial population into the (empty) graph, from the streams of `stream_generation`: 0 for the
// run's first, the restart count for a restart's (RestartConfig).
void Trainer::seed_population(std::uint32_t stream_generation) {
  if (config_.algorithm == Algorithm::kGp) {
    // GP (thesis 2.4): each agent is one action program; stored as a one-learner team.
    for (std::uint32_t i = 0; i < config_.evo.N; ++i) {
      Rng rng = make_stream(config_.seed, Purpose::kInitialPopulation, stream_generation, i);
      Learner L;
      L.action_type = ActionType::kProgram;
      L.action_program.instructions = random_program(variation_.act_variation, rng);
      compile(L.action_program, variation_.act_shape);
      L.meta = GenomeMeta{graph_.next_uid(), generation_, 0, {}};
      Team t;
      t.learners.push_back(graph_.add_learner(std::move(L)));
      t.meta = GenomeMeta{graph_.next_uid(), generation_, 0, {}};
      graph_.add_team(std::move(t));
    }
  } else {
    initial_population(graph_, variation_, config_.seed, Purpose::kInitialPopulation, stream_generation, {},
                       generation_);
  }
}

void Trainer::init_common(int threads) {
  env_ = env_info(config_.env);
  variation_ = make_variation_context(config_, env_);
  if (config_.evo.G_sbb > 0) {
    RunConfig sbb = config_;
    sbb.algorithm = Algorithm::kSbb;  // act_atom = 1: no team pointers (section 5)
    sbb_variation_ = make_variation_context(sbb, env_);
  }
  backend_ = make_tbb_backend(threads);
  const MemoryConfig& m = config_.memory;
  if (m.on()) {
    memory_layout_ = make_memory_layout(m.columns, config_.evo.prog_regs, m.write, m.profile, m.alpha, m.beta);
    // A fresh run starts every chain cold (all zeros); a resumed one brings its chains.
    if (m.scope == MemoryScope::kPopulation && memory_chains_.empty())
      memory_chains_.assign(m.chains, std::vector<double>(memory_layout_.cells(), 0.0));
  }
}

void Trainer::set_backend(std::unique_ptr<EvaluationBackend> backend) {
  if (config_.saving.share_episodes && backend->distributed())
    throw ConfigError(
        "key 'share_episodes' = true is not supported on the MPI backend; expected false, or run without MPI "
        "(shared episodes are played on this process only)");
  backend_ = std::move(backend);
}

Policy Trainer::policy_for(TeamId root) const { return agent_policy(graph_, root, config_); }

void Trainer::run(const std::atomic<bool>* stop, const std::function<void(const GenerationStats&)>& progress) {
  while (generation_ < config_.evo.G && !step_budget_spent()) {
    if (stop && stop->load()) break;
    const GenerationStats st = run_generation();
    if (progress) progress(st);
  }
  save_checkpoint();
}

GenerationStats Trainer::run_generation() {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  if (phase_due()) start_phase();  // sbb_phases.cpp
  GenerationStats st = sbb_.active ? run_sbb_generation() : run_tpg_generation();
  st.phase = sbb_.phase;
  st.stall = stall_;
  st.sbb_best = sbb_.phase > 0 ? sbb_.best : 0.0;
  st.roots = static_cast<std::uint32_t>(graph_.roots().size());
  st.teams = static_cast<std::uint32_t>(graph_.num_teams());
  st.learners = static_cast<std::uint32_t>(graph_.num_learners());
  count_sbb_material(st);
  env_steps_ += st.env_steps;
  ++generation_;
  // Snapshots due now keep the ranking of this generation, which a restart below would clear.
  const std::vector<std::uint64_t> snapshots = snapshots_due(env_steps_ - st.env_steps, env_steps_);
  const std::vector<AgentFile> ranked = snapshots.empty() ? std::vector<AgentFile>{} : top_;
  maybe_restart(st);  // restarts.cpp
  st.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  st.cpu_s = cpu_seconds() - cpu0;
  append_log(st);  // run_files.cpp
  for (const std::uint64_t s : snapshots) write_snapshot(s, ranked);  // run_files.cpp
  if (config_.checkpoint_every > 0 && generation_ % config_.checkpoint_every == 0) save_checkpoint();
  return st;
}

GenerationStats Trainer::run_tpg_generation() {
  GenerationStats st;
  st.generation = generation_;
  const CurriculumConfig& cur = config_.curriculum;
  std::vector<TeamId> todo;
  std::vector<TeamId> survivors;  // survivor episodes: the roots whose record grows this generation
  // In a curriculum every root plays every generation: a survivor's fitness is on another window's
  // task, or on fewer encounters of this one (tpg-semantics.md section 6).
  const bool survivor_episodes = config_.survivors.active(env_steps_);  // the steps spent before this generation
  for (TeamId r : graph_.roots()) {
    const Team& T = graph_.team(r);
    if (cur.on() || config_.evo.reevaluate_survivors || !T.fitness)
      todo.push_back(r);
    else if (survivor_episodes && T.episodes.size() < config_.survivors.survivor_episodes_max)
      survivors.push_back(r);
  }
  const std::uint32_t task = current_task();
  std::vector<EvalJob> slots(config_.evo.e);
  for (std::uint32_t k = 0; k < slots.size(); ++k) {
    slots[k].env = cur.on() ? cur.tasks[task] : training_env(config_, k);
    slots[k].task = task;
    // Common random numbers: every agent of a generation sees the same e seeds.
    slots[k].seed = training_episode_seed(config_.seed, generation_, k);
    slots[k].max_steps = config_.frames;
    set_no_progress_rule(slots[k], config_.saving);
  }
  evaluate(graph_, todo, slots, st, survivors);
  std::vector<TeamId> elites;
  if (cur.on()) curriculum_step(todo, task, st, elites);  // curriculum_step.cpp
  // Progress elites (NicheConfig): the furthest-moving roots join those truncation passes over.
  if (config_.niche.on())
    for (TeamId r : progress_elites(graph_, config_.niche.progress_elites))
      if (std::find(elites.begin(), elites.end(), r) == elites.end()) elites.push_back(r);
  track_best(st, best_ever_, stall_);
  st.best_ever = best_ever_;

  remove_hitchhikers_if_due(st);  // every g_hh TPG generations (hitchhikers.cpp)
  trace_champion(st);
  if (st.champion != kNoId) write_champion(config_.top_k);

  st.deleted = truncate_roots(graph_, config_.evo.gap, elites);
  // Rampancy counts TPG generations only, as hitchhiker removal does (SBBr rows are another population's).
  refill(graph_, variation_, Purpose::kMutation, config_.evo.population, tpg_generations_, st);
  ++tpg_generations_;
  return st;
}

}  // namespace tpg
