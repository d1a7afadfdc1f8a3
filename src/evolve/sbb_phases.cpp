// Intermittent SBBr populations (TPGr+SBBr, thesis 4.2, Algorithms 8 and 9; tpg-semantics.md section
// 5): where a phase starts (phase_due, start_phase) and ends (run_sbb_generation, end_phase), one SBBr
// generation with its mid-episode starts from the TPG champion's replays, and the count of SBBr
// material in the TPG population (Figure 6.5).
//
// Why: in the thesis's BipedalWalker runs TPGr alone performs poorly and TPGr+SBBr well and
// consistently (6.4.1), which it takes to show that diversity maintenance matters: a short SBBr run from
// scratch, its episodes starting where the TPG champion is in the middle of its own, offers new teams
// that TPG learners can point at and so absorb (4.2). SBBr generations count toward G but not as TPG
// generations (rampancy, hitchhiker removal and curriculum windows count TPG generations only).
#include <algorithm>
#include <chrono>

#include "tpg/eval/episode.hpp"
#include "tpg/evolve/selection.hpp"
#include "tpg/evolve/trainer.hpp"
#include "trainer_internal.hpp"

namespace tpg {

using trainer_detail::kNegInf;
using trainer_detail::set_no_progress_rule;
using trainer_detail::track_best;

// Algorithm 8: a phase at generation 0 (noImprovements starts at infinity) and whenever the TPG
// best has not improved for more than g_fail generations.
bool Trainer::phase_due() const {
  return config_.evo.G_sbb > 0 && !sbb_.active && (sbb_.phase == 0 || stall_ > config_.evo.g_fail);
}

void Trainer::start_phase() {
  ++sbb_.phase;
  sbb_.active = true;
  sbb_.generation = 0;
  sbb_.best = kNegInf;
  sbb_.stall = 0;
  // The champion is the best TPG root at the phase's start, fixed for the phase; before any TPG
  // generation has been evaluated there is none and SBBr episodes start at step 0 (section 5).
  const TeamId c = champion();
  sbb_.champion = c != kNoId && graph_.team(c).fitness ? c : kNoId;
  // A fresh SBBr population of N teams, tagged with the phase. It shares the run's uid counter (the
  // TPG population does not change while the phase runs), so uids stay unique and ordered by age.
  sbb_.population = Graph{};
  sbb_.population.set_uid_counter(graph_.uid_counter());
  initial_population(sbb_.population, sbb_variation_, config_.seed, Purpose::kSbbInitialPopulation, sbb_.phase,
                     Provenance{1, sbb_.phase}, generation_);
}

GenerationStats Trainer::run_sbb_generation() {
  GenerationStats st;
  st.generation = generation_;
  st.sbb_row = true;
  st.phase_generation = sbb_.generation;
  const std::uint32_t e = config_.evo.e;
  std::vector<EvalJob> slots(e);
  for (std::uint32_t k = 0; k < e; ++k) {
    slots[k].env = training_env(config_, k);
    slots[k].seed = sbb_episode_seed(config_.seed, sbb_.phase, sbb_.generation, k, e);
    slots[k].max_steps = config_.frames;
    set_no_progress_rule(slots[k], config_.saving);
  }
  if (sbb_.champion != kNoId) {
    // Mid-episode starts (section 5): the champion is replayed from reset on each seed and its actions
    // recorded; the SBBr agents replay the first h of them and take over at h, drawn per (phase
    // generation, slot) uniformly in [floor(L/2), floor(3L/4)] for the champion's episode length L.
    // Only reward after h counts; the time limit and the periodic-input clock count from reset.
    std::vector<EvalJob> replays = slots;
    for (std::uint32_t k = 0; k < e; ++k) {
      replays[k].job_id = k;
      replays[k].record_actions = true;
      // The champion's whole episode: the hand-over is drawn over its true length.
      set_no_progress_rule(replays[k], StepSavingConfig{});
    }
    const std::vector<Policy> champion{policy_for(sbb_.champion)};
    std::vector<EvalResult> recorded(e);
    std::vector<std::vector<double>> scratch;
    const MemoryBank bank = prepare_memory(replays, 1, false, scratch);
    const auto t0 = std::chrono::steady_clock::now();
    backend_->evaluate(champion, replays, recorded, bank);
    st.eval_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const EvalResult& r : recorded) st.env_steps += r.length;
    const std::size_t nv = action_values(env_.action);
    for (std::uint32_t k = 0; k < e; ++k) {
      const std::uint32_t L = recorded[k].length;
      Rng rng = make_stream(config_.seed, Purpose::kHandover, sbb_.phase, std::uint64_t{sbb_.generation} * e + k);
      const std::uint32_t h = static_cast<std::uint32_t>(rng.integers(L / 2, std::int64_t{3} * L / 4 + 1));
      slots[k].handover_step = h;
      slots[k].prefix_actions.assign(recorded[k].actions.begin(), recorded[k].actions.begin() + h * nv);
    }
  }
  Graph& pop = sbb_.population;
  std::vector<TeamId> todo;
  for (TeamId r : pop.roots())
    if (config_.evo.reevaluate_survivors || !pop.team(r).fitness) todo.push_back(r);
  evaluate(pop, todo, slots, st);
  // Algorithm 9: improvement is a best above the phase's best so far; stop after more than g_fail
  // generations without one, or after G_sbb generations.
  track_best(st, sbb_.best, sbb_.stall);
  st.best_ever = best_ever_;
  trace_champion(st);
  ++sbb_.generation;
  if (sbb_.generation >= config_.evo.G_sbb || sbb_.stall > config_.evo.g_fail) {
    end_phase();
  } else {
    st.deleted = truncate_roots(pop, config_.evo.gap);
    refill(pop, sbb_variation_, Purpose::kSbbMutation, PopulationMode::kRoots, st.phase_generation, st);
  }
  return st;
}

void Trainer::end_phase() {
  // The previous phase's offers: those a TPG learner points at are ordinary TPG material from now on,
  // the others are replaced (section 5).
  for (TeamId t : graph_.team_ids()) {
    if (!graph_.team_alive(t) || !graph_.team(t).external) continue;
    if (graph_.team(t).in_refs > 0)
      graph_.set_external(t, false);
    else
      graph_.remove_team(t);
  }
  // The n_sbb best evaluated SBBr roots (Algorithm 9 GetFittest) join the team pool as external targets.
  graph_.set_uid_counter(std::max(graph_.uid_counter(), sbb_.population.uid_counter()));
  inject_phase_champions(graph_, sbb_.population, config_.evo.n_sbb);
  sbb_.population = Graph{};
  sbb_.active = false;
  // The phase champion is the TPG root the running phase's episodes start from; it means nothing once
  // the phase has ended (TPG generations may point learners at it, making it a sub-team, or delete it),
  // so the checkpoint records it only while a phase runs (issue 31: a stale id made resume refuse it).
  sbb_.champion = kNoId;
  stall_ = 0;  // the stall counter restarts after a phase (section 5)
}

// Figure 6.5: SBBr material in the TPG population. A team counts when it is TPG material (not an
// offer, or an offer some TPG learner points at); a learner when such a team holds it.
void Trainer::count_sbb_material(GenerationStats& st) const {
  std::vector<bool> counted(graph_.learner_capacity(), false);
  for (TeamId t : graph_.team_ids()) {
    const Team& T = graph_.team(t);
    st.external_teams += T.external;
    if (T.external && T.in_refs == 0) continue;
    st.sbb_teams += T.meta.provenance.origin == 1;
    for (LearnerId l : T.learners)
      if (!counted[l] && graph_.learner(l).meta.provenance.origin == 1) {
        counted[l] = true;
        ++st.sbb_learners;
      }
  }
}

}  // namespace tpg
