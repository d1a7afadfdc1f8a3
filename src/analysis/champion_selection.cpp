#include "tpg/analysis/champion_selection.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <stdexcept>

namespace tpg {
namespace {

EvalJob job_for(const AgentFile& agent, std::uint64_t seed) {
  EvalJob job;
  job.env = agent.config.env;
  job.seed = seed;
  job.max_steps = agent.config.frames;
  return job;
}

}  // namespace

std::size_t select_best(std::span<const CandidateScore> candidates) {
  if (candidates.empty()) throw std::invalid_argument("select_best: no candidates");
  std::size_t best = 0;
  for (std::size_t i = 1; i < candidates.size(); ++i) {
    const CandidateScore &c = candidates[i], &b = candidates[best];
    if (c.summary.mean > b.summary.mean || (c.summary.mean == b.summary.mean && c.rank < b.rank)) best = i;
  }
  return best;
}

std::vector<double> evaluate_returns(const AgentFile& agent, SeedRange seeds, EvaluationBackend& backend,
                                     std::vector<std::uint32_t>* lengths, const std::vector<double>* start_memory) {
  const Policy policy = agent_policy(agent.graph, agent.root, agent.config);
  std::vector<EvalJob> jobs;
  for (std::uint32_t k = 0; k < seeds.count; ++k) {
    jobs.push_back(job_for(agent, seeds.first + k));
    jobs.back().job_id = k;
  }
  // A memory agent: every episode from a cold memory of its own (EvalMemory).
  const EvalMemory memory(agent.config);
  for (EvalJob& j : jobs) j.memory_key = EvalMemory::key(j.seed);
  std::vector<EvalResult> out(jobs.size());
  backend.evaluate(std::span<const Policy>(&policy, 1), jobs, out,
                   MemoryBank{memory.layout(), nullptr, memory.layout() ? start_memory : nullptr});
  std::vector<double> returns;
  for (const EvalResult& r : out) returns.push_back(r.episode_return);
  if (lengths) {
    lengths->clear();
    for (const EvalResult& r : out) lengths->push_back(r.length);
  }
  return returns;
}

TracedEvaluation evaluate_traced(const AgentFile& agent, SeedRange seeds, int threads) {
  const Policy policy = agent_policy(agent.graph, agent.root, agent.config);
  const std::size_t n = policy.learner_ids.size();
  TracedEvaluation out;
  out.results.resize(seeds.count);
  // Per-episode flags, merged in seed order afterwards: the union does not depend on scheduling.
  std::vector<std::vector<char>> bid(seeds.count), won(seeds.count), ran(seeds.count);
  tbb::enumerable_thread_specific<std::unique_ptr<EpisodeRunner>> runners;
  tbb::enumerable_thread_specific<std::vector<double>> memories;
  const EvalMemory memory(agent.config);
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, seeds.count, 1),
                      [&](const tbb::blocked_range<std::uint32_t>& r) {
                        std::unique_ptr<EpisodeRunner>& runner = runners.local();
                        if (!runner) runner = make_runner(agent.config.env);
                        for (std::uint32_t k = r.begin(); k != r.end(); ++k) {
                          RecordingTracer tr;
                          MemoryView view;
                          MemoryView* m = memory.cold(seeds.first + k, memories.local(), view);
                          out.results[k] = runner->run_traced(policy, job_for(agent, seeds.first + k), tr, m);
                          bid[k].assign(n, 0);
                          won[k].assign(n, 0);
                          ran[k].assign(n, 0);
                          for (const auto& b : tr.bids) bid[k][b.learner] = 1;
                          for (const auto& w : tr.wins) won[k][w.learner] = 1;
                          for (std::uint32_t l : tr.programs) ran[k][l] = 1;
                        }
                      });
  });
  // complexity() reads only which learners appear in the event lists, so one event per learner that
  // bid / won / ran in any episode gives the counts over the union of the episodes.
  RecordingTracer all;
  for (std::uint32_t l = 0; l < n; ++l) {
    bool b = false, w = false, p = false;
    for (std::uint32_t k = 0; k < seeds.count; ++k) {
      b = b || bid[k][l];
      w = w || won[k][l];
      p = p || ran[k][l];
    }
    if (b) all.bids.push_back({l, 0.0});
    if (w) all.wins.push_back({0, l});
    if (p) {
      all.programs.push_back(l);
      ++out.action_programs_run;
    }
  }
  out.used = complexity(agent.graph, policy, all);
  return out;
}

}  // namespace tpg
