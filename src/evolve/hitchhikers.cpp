// Hitchhiker removal (thesis 6.3: every g_hh TPG generations, "remove any unused learners from
// root-teams' graphs"; tpg-semantics.md section 4): every root is traced over one episode and a learner
// that never won in a team it was visited in leaves that team, unless removing it could change what a
// traced episode does (the exceptions below). Why: TPG graphs collect learners that never act
// (hitchhikers, thesis 5.5.3); the thesis takes keeping teams small this way to be generally useful
// (6.4.1, TPGr+SBBr).
#include <algorithm>
#include <chrono>
#include <map>
#include <set>

#include "tpg/core/program.hpp"
#include "tpg/evolve/trainer.hpp"

namespace tpg {

// Every g_hh TPG generations (SBBr generations do not count here); not at the run's first.
void Trainer::remove_hitchhikers_if_due(GenerationStats& st) {
  if (config_.evo.g_hh > 0 && tpg_generations_ > 0 && tpg_generations_ % config_.evo.g_hh == 0) {
    const auto t0 = std::chrono::steady_clock::now();
    st.hitchhikers_removed = remove_hitchhikers(st.env_steps);
    st.trace_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    hitchhikers_removed_ += st.hitchhikers_removed;
  }
}

// Hitchhiker removal (tpg-semantics.md section 4). Each root is traced over the generation's first
// training seed; a learner that never won in a team is removed from it. With persistent registers
// a learner's bid registers evolve with every run of its bid program, so removing it from one team
// would change its later bids in another visited team: such learners (members of two or more teams
// visited in the traces) are kept, which keeps every traced episode bit-identical after removal.
std::uint32_t Trainer::remove_hitchhikers(std::uint64_t& env_steps) {
  if (config_.algorithm == Algorithm::kGp) return 0;
  const std::vector<TeamId> roots = graph_.roots();
  std::set<std::pair<TeamId, LearnerId>> won;
  std::set<TeamId> visited;
  // One traced episode per root, played by the backend (in parallel, or on MPI workers: at the
  // thesis's scale these 360 episodes would otherwise be a serial part of every g_hh-th generation).
  // With the memory on, each trace starts from a copy of the memory (trace_memory), never a chain,
  // and writes from the stream trace_view gives trace 1 + k.
  std::vector<Policy> policies;
  std::vector<EvalJob> jobs;
  for (std::size_t k = 0; k < roots.size(); ++k) {
    policies.push_back(policy_for(roots[k]));
    EvalJob job;
    job.job_id = k;
    job.agent.index = static_cast<std::uint32_t>(k);
    job.env = current_env();
    job.seed = training_episode_seed(config_.seed, generation_, 0);
    job.max_steps = config_.frames;
    job.record_trace = true;
    job.memory_key = trace_key(1 + k);
    jobs.push_back(std::move(job));
  }
  const std::vector<double> start = trace_memory();
  std::vector<EvalResult> traces(jobs.size());
  backend_->evaluate(
      policies, jobs, traces,
      MemoryBank{config_.memory.on() ? &memory_layout_ : nullptr, nullptr, start.empty() ? nullptr : &start});
  for (std::size_t k = 0; k < roots.size(); ++k) {
    env_steps += traces[k].length;
    const Policy& p = policies[k];
    for (const auto& [team, learner] : traces[k].won) won.insert({p.team_ids[team], p.learner_ids[learner]});
    for (std::uint32_t t : traces[k].visited) visited.insert(p.team_ids[t]);
  }
  std::map<LearnerId, std::uint32_t> visited_memberships;
  for (TeamId t : visited)
    for (LearnerId l : graph_.team(t).learners) ++visited_memberships[l];
  std::uint32_t removed = 0;
  for (TeamId t : visited) {
    if (!graph_.team_alive(t)) continue;
    for (std::size_t i = graph_.team(t).learners.size(); i-- > 0;) {
      const auto& ls = graph_.team(t).learners;
      const LearnerId l = ls[i];
      if (won.count({t, l})) continue;
      if (config_.registers == RegisterMode::kEpisode && visited_memberships[l] > 1) continue;
      // A losing bid still runs, and its writes change what the other programs read later: learners
      // whose bid program writes to the memory are kept, so traced episodes stay bit-identical.
      if (config_.memory.on() && writes_memory(graph_.learner(l).bid)) continue;
      if (graph_.learner(l).is_atomic()) {
        std::size_t atomic = 0;
        for (LearnerId k : ls) atomic += graph_.learner(k).is_atomic();
        if (atomic == 1) continue;  // every team keeps its last atomic learner
      }
      if (ls.size() == 1) continue;
      // thesis-text TPGd: a team keeps two learners with different actions (thesis 2.5.2).
      if (keeps_distinct_actions(variation_) &&
          distinct_actions(graph_, t, i) < std::min<std::size_t>(2, distinct_actions(graph_, t)))
        continue;
      graph_.team_remove_learner_at(t, i);
      ++removed;
    }
  }
  return removed;
}

}  // namespace tpg
