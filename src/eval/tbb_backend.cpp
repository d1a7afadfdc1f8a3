#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <atomic>
#include <functional>
#include <memory>
#include <algorithm>
#include <stdexcept>
#include <string>

#include "tpg/eval/backend.hpp"

namespace tpg {
namespace {

class TbbBackend final : public EvaluationBackend {
 public:
  explicit TbbBackend(int threads)
      : arena_(threads > 0 ? threads : tbb::task_arena::automatic),
        threads_(threads > 0 ? threads : tbb::this_task_arena::max_concurrency()) {}

  void evaluate(std::span<const Policy> policies, std::span<const EvalJob> jobs, std::span<EvalResult> out,
                const MemoryBank& memory) override {
    if (memory.layout) return evaluate_with_memory(policies, jobs, out, memory);
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, jobs.size(), 1),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          std::unique_ptr<EpisodeRunner>& runner = runners_.local();
                          std::vector<double>& cold = cold_.local();
                          for (std::size_t i = r.begin(); i != r.end(); ++i)
                            out[i] = run_job(policies[jobs[i].agent.index], jobs[i], MemoryBank{}, runner, cold);
                        });
    });
  }
  int threads() const override { return threads_; }

  // Each group is a task; a group that splits hands its new groups to the task group, so the groups
  // of every episode of the batch run in parallel. A task never waits, so the runner it takes from
  // its thread is its own until it ends.
  std::uint64_t evaluate_shared(std::span<const Policy> policies, std::span<const EvalJob> jobs,
                                std::span<EvalResult> out) override {
    std::vector<SharedGroup> roots = shared_episode_groups(jobs);
    std::atomic<std::uint64_t> steps{0};
    arena_.execute([&] {
      tbb::task_group tasks;
      std::function<void(SharedGroup&&)> spawn = [&](SharedGroup&& g) {
        // oneTBB calls a task as const: the group it plays lives behind a pointer.
        tasks.run([&, p = std::make_shared<SharedGroup>(std::move(g))] {
          std::unique_ptr<EpisodeRunner>& runner = runners_.local();
          const EnvSpec& env = jobs[p->members.front()].env;
          if (!runner || !(runner->spec() == env)) runner = make_runner(env);
          steps += runner->play_shared_group(*p, policies, jobs, out, spawn);
        });
      };
      for (SharedGroup& g : roots) spawn(std::move(g));
      tasks.wait();
    });
    return steps.load();
  }

 private:
  void evaluate_with_memory(std::span<const Policy> policies, std::span<const EvalJob> jobs, std::span<EvalResult> out,
                            const MemoryBank& memory) {
    const std::vector<std::vector<std::size_t>> groups = memory_groups(jobs, memory);
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, groups.size(), 1),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          std::unique_ptr<EpisodeRunner>& runner = runners_.local();
                          std::vector<double>& cold = cold_.local();
                          for (std::size_t g = r.begin(); g != r.end(); ++g) {
                            for (std::size_t i : groups[g])
                              out[i] = run_job(policies[jobs[i].agent.index], jobs[i], memory, runner, cold);
                          }
                        });
    });
  }

  tbb::enumerable_thread_specific<std::vector<double>> cold_;
  tbb::task_arena arena_;
  int threads_;
  tbb::enumerable_thread_specific<std::unique_ptr<EpisodeRunner>> runners_;
};

}  // namespace

std::vector<SharedGroup> shared_episode_groups(std::span<const EvalJob> jobs) {
  std::vector<SharedGroup> groups;
  for (std::uint32_t i = 0; i < jobs.size(); ++i) {
    if (jobs[i].record_actions || jobs[i].record_trace)
      throw std::invalid_argument("evaluation job " + std::to_string(jobs[i].job_id) +
                                  " records its actions or a trace, which shared episodes do not return");
    std::size_t k = 0;
    for (; k < groups.size(); ++k) {
      EvalJob same = jobs[i];
      const EvalJob& first = jobs[groups[k].members.front()];
      same.job_id = first.job_id;
      same.agent = first.agent;
      if (same == first) break;
    }
    if (k == groups.size()) groups.emplace_back();
    groups[k].members.push_back(i);
  }
  return groups;
}

std::uint64_t EvaluationBackend::evaluate_shared(std::span<const Policy> policies, std::span<const EvalJob> jobs,
                                                 std::span<EvalResult> out) {
  std::vector<SharedGroup> todo = shared_episode_groups(jobs);
  std::reverse(todo.begin(), todo.end());
  std::function<void(SharedGroup&&)> spawn = [&](SharedGroup&& g) { todo.push_back(std::move(g)); };
  std::unique_ptr<EpisodeRunner> runner;
  std::uint64_t steps = 0;
  while (!todo.empty()) {
    SharedGroup g = std::move(todo.back());
    todo.pop_back();
    const EnvSpec& env = jobs[g.members.front()].env;
    if (!runner || !(runner->spec() == env)) runner = make_runner(env);
    steps += runner->play_shared_group(g, policies, jobs, out, spawn);
  }
  return steps;
}

std::vector<std::vector<std::size_t>> memory_groups(std::span<const EvalJob> jobs, const MemoryBank& memory) {
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::int64_t> group_of_chain(memory.chains ? memory.chains->size() : 0, -1);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const std::int32_t c = jobs[i].memory_chain;
    if (c < 0) {
      groups.push_back({i});
      continue;
    }
    if (!memory.chains || static_cast<std::size_t>(c) >= memory.chains->size())
      throw std::invalid_argument("evaluation job " + std::to_string(jobs[i].job_id) + " names memory chain " +
                                  std::to_string(c) + ", which the batch does not have");
    if (group_of_chain[static_cast<std::size_t>(c)] < 0) {
      group_of_chain[static_cast<std::size_t>(c)] = static_cast<std::int64_t>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<std::size_t>(group_of_chain[static_cast<std::size_t>(c)])].push_back(i);
  }
  return groups;
}

EvalResult run_job(const Policy& policy, const EvalJob& job, const MemoryBank& memory,
                   std::unique_ptr<EpisodeRunner>& runner, std::vector<double>& cold) {
  if (!runner || !(runner->spec() == job.env)) runner = make_runner(job.env);
  MemoryView view;
  MemoryView* m = nullptr;
  if (memory.layout) {
    const std::size_t cells = memory.layout->cells();
    view.layout = memory.layout;
    if (job.memory_chain >= 0) {
      std::vector<double>& chain = (*memory.chains)[static_cast<std::size_t>(job.memory_chain)];
      chain.resize(cells, 0.0);
      view.cells = chain.data();
    } else {
      if (memory.start)
        cold = *memory.start;
      else
        cold.assign(cells, 0.0);
      cold.resize(cells, 0.0);
      view.cells = cold.data();
    }
    view.rng = memory_stream(job.memory_key);
    m = &view;
  }
  if (!job.record_trace) return runner->run(policy, job, m);
  RecordingTracer tr;
  EvalResult r = runner->run_traced(policy, job, tr, m);
  r.visited = tr.visits;
  std::sort(r.visited.begin(), r.visited.end());
  r.visited.erase(std::unique(r.visited.begin(), r.visited.end()), r.visited.end());
  for (const RecordingTracer::Win& w : tr.wins) r.won.emplace_back(w.team, w.learner);
  std::sort(r.won.begin(), r.won.end());
  r.won.erase(std::unique(r.won.begin(), r.won.end()), r.won.end());
  return r;
}

std::unique_ptr<EvaluationBackend> make_tbb_backend(int threads) { return std::make_unique<TbbBackend>(threads); }

}  // namespace tpg
