#include "tpg/analysis/generalization.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <utility>

#include "tpg/envs/registry.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/curriculum.hpp"
#include "tpg/io/files.hpp"
#include "tpg/rng/streams.hpp"

namespace tpg {
namespace {

std::string run_kind(const RunConfig& c) {
  const char* a = c.action == ActionKind::kDiscrete ? "d" : "r";
  switch (c.algorithm) {
    case Algorithm::kTpg:
      return std::string("tpg") + a;
    case Algorithm::kSbb:
      return std::string("sbb") + a;
    default:
      return to_string(c.algorithm);
  }
}

nlohmann::json env_params_json(const EnvSpec& e) {
  nlohmann::json p = nlohmann::json::object();
  for (const auto& [k, v] : e.params) p[k] = is_named_env_param(k) ? nlohmann::json(env_param_text(k, v)) : nlohmann::json(v);
  return p;
}

}  // namespace

const char* to_string(Candidates c) { return c == Candidates::kEveryTask ? "every-task" : "top"; }

std::vector<RankedRoot> rank_on_every_task(const CheckpointData& run, const std::filesystem::path& file,
                                           std::uint32_t episodes, HeldOutMemory memory, EvaluationBackend& backend) {
  const CurriculumConfig& cur = run.config.curriculum;
  if (!cur.on())
    throw FileError(fmt::format("{}: a single-task run; ranking on every task needs a curriculum ([[tasks]])",
                                file.string()));
  // The memory condition of the held-out episodes: each episode from a cold memory, or from its own
  // copy of the population memory as training left it (the checkpoint's chain 0).
  const std::vector<double>* start = nullptr;
  if (memory == HeldOutMemory::kTrained && run.config.memory.scope == MemoryScope::kPopulation &&
      !run.memory_chains.empty())
    start = &run.memory_chains.front();
  const SeedRange seeds{kRankSeeds, episodes};
  std::vector<TeamId> roots = run.graph.roots();
  std::sort(roots.begin(), roots.end());
  std::vector<RankedRoot> out;
  for (const TeamId r : roots) {
    // Only roots training assessed: the last generation's children have played nothing yet.
    if (!run.graph.team(r).fitness) continue;
    AgentFile f;
    f.config = run.config;
    f.graph = extract_agent(run.graph, r);
    f.root = r;
    RankedRoot rr;
    rr.root = r;
    const Team& t = run.graph.team(r);
    rr.training_fitness = t.fitness ? *t.fitness : std::numeric_limits<double>::quiet_NaN();
    for (const EnvSpec& task : cur.tasks) {
      f.config.env = task;
      rr.mean.push_back(summarize(evaluate_returns(f, seeds, backend, nullptr, start)).mean);
    }
    out.push_back(std::move(rr));
  }
  // Eq. 4.2 per task over the population, eq. 4.3 over the T tasks.
  for (std::size_t g = 0; g < cur.tasks.size(); ++g) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const RankedRoot& rr : out) {
      lo = std::min(lo, rr.mean[g]);
      hi = std::max(hi, rr.mean[g]);
    }
    for (RankedRoot& rr : out) {
      rr.F.push_back(normalized_task_score(rr.mean[g], hi, lo, cur.norm));
      rr.sum += rr.F.back();
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const RankedRoot& a, const RankedRoot& b) { return a.sum > b.sum; });
  return out;
}

std::string ranking_csv_rows(const std::string& run, const std::vector<EnvSpec>& tasks,
                             const std::vector<RankedRoot>& ranked) {
  std::string s;
  for (std::size_t i = 0; i < ranked.size(); ++i)
    for (std::size_t g = 0; g < tasks.size(); ++g)
      s += fmt::format("{},{},{},{},{},{},{},{},{}\n", run, i + 1, ranked[i].root, ranked[i].training_fitness, g,
                       tasks[g].id, ranked[i].mean[g], ranked[i].F[g], ranked[i].sum);
  return s;
}

void validate(const GeneralizationOptions& o) {
  if (o.episodes == 0) throw std::invalid_argument("--episodes: must be at least 1");
  if (o.top == 0) throw std::invalid_argument("--top: must be at least 1");
  if (o.seed + o.episodes > kTrainSeedBase)
    throw std::invalid_argument(fmt::format("--seed {}: the seeds {}..{} reach the training seeds (>= {})", o.seed,
                                            o.seed, o.seed + o.episodes - 1, kTrainSeedBase));
}

RunGeneralization generalize_run(const RunFolder& run, const std::string& name, const GeneralizationOptions& o,
                                 EvaluationBackend& backend) {
  validate(o);
  const CurriculumConfig& cur = run.config.curriculum;
  if (!cur.on())
    throw FileError(fmt::format("{}: a single-task run (env '{}'); `tpg generalize` is the multi-task protocol of "
                                "thesis 5.5.2; use `tpg analyze` for a single-task run",
                                run.dir.string(), run.config.env.id));
  RunGeneralization r;
  r.name = name;
  r.dir = run.dir.lexically_normal().string();
  r.type = run_kind(run.config);
  r.seed = run.config.seed;
  r.generations = run.generations();
  r.tasks = cur.tasks;
  const SeedRange seeds{o.seed, o.episodes};
  // kTrained: the population memory as training left it (chain 0 of memory.json), for memory runs.
  std::vector<double> trained;
  // (Only a population memory outlives an episode in training; agent and episode scopes start cold.)
  if (o.memory == HeldOutMemory::kTrained && run.config.memory.scope == MemoryScope::kPopulation) {
    const std::filesystem::path file = run.dir / "memory.json";
    if (!std::filesystem::exists(file))
      throw FileError(fmt::format("{}: not found; --memory trained starts every held-out episode from the memory "
                                  "training left, which a memory run writes there",
                                  file.string()));
    const EvalMemory layout(run.config);
    trained = read_memory_snapshot(file, layout.layout()->columns, layout.layout()->rows).at(0);
  }
  // The candidates: RUN/top/, or the final population ranked on every task.
  std::vector<AgentFile> every_task;
  std::size_t candidates = run.top.size();
  if (o.candidates == Candidates::kEveryTask) {
    const std::filesystem::path file = run.dir / "checkpoint.json";
    const CheckpointData cp = read_checkpoint(file);
    if (!(cp.config.curriculum.tasks == cur.tasks))
      throw FileError(fmt::format("{}: its tasks differ from the curriculum of the run's config.toml", file.string()));
    r.ranking = rank_on_every_task(cp, file, o.rank_episodes ? o.rank_episodes : cp.config.evo.e, o.memory, backend);
    for (std::size_t k = 0; k < r.ranking.size() && k < o.top; ++k) {
      AgentFile f;
      f.config = cp.config;
      f.graph = extract_agent(cp.graph, r.ranking[k].root);
      f.root = r.ranking[k].root;
      f.generation = cp.generation;
      every_task.push_back(std::move(f));
    }
    candidates = every_task.size();
  }
  for (std::size_t k = 0; k < candidates && k < o.top; ++k) {
    const bool from_top = o.candidates == Candidates::kTop;
    AgentFile f = from_top ? read_agent_file(run.top[k]) : every_task[k];
    if (!(f.config.curriculum.tasks == cur.tasks))
      throw FileError(fmt::format("{}: its tasks differ from the curriculum of the run's config.toml", run.top[k].string()));
    AgentGeneralization a;
    a.rank = static_cast<std::uint32_t>(k + 1);
    a.file = from_top ? run.top[k].lexically_normal()
                      : (run.dir / fmt::format("checkpoint.json#team{}", f.root)).lexically_normal();
    if (!from_top) a.rank_sum = r.ranking[k].sum;
    const Team& root = f.graph.team(f.root);
    a.training_fitness = root.fitness ? *root.fitness : std::numeric_limits<double>::quiet_NaN();
    // Every task on the same seeds, each episode from its own cold memory (as `tpg eval`) or its own
    // copy of the trained one: an agent's score does not depend on the order in which tasks or agents
    // are played.
    for (const EnvSpec& task : cur.tasks) {
      f.config.env = task;
      std::vector<std::uint32_t> lengths;
      a.returns.push_back(evaluate_returns(f, seeds, backend, &lengths, trained.empty() ? nullptr : &trained));
      a.lengths.push_back(std::move(lengths));
      a.summary.push_back(summarize(a.returns.back()));
    }
    r.agents.push_back(std::move(a));
  }
  return r;
}

const char* to_string(HeldOutMemory m) { return m == HeldOutMemory::kTrained ? "trained" : "cold"; }

std::vector<std::vector<double>> normalize_scores(const std::vector<std::vector<double>>& scores) {
  std::vector<std::vector<double>> out = scores;
  if (scores.empty()) return out;
  const std::size_t tasks = scores.front().size();
  for (const auto& row : scores)
    if (row.size() != tasks) throw std::invalid_argument("normalize_scores: rows of different lengths");
  for (std::size_t g = 0; g < tasks; ++g) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& row : scores) {
      lo = std::min(lo, row[g]);
      hi = std::max(hi, row[g]);
    }
    for (std::size_t i = 0; i < scores.size(); ++i) out[i][g] = hi > lo ? 100.0 * (scores[i][g] - lo) / (hi - lo) : 0.0;
  }
  return out;
}

std::vector<std::vector<std::uint32_t>> task_combinations(std::uint32_t tasks, std::uint32_t min_size) {
  if (tasks > 20) throw std::invalid_argument("task_combinations: more than 20 tasks");
  std::vector<std::vector<std::uint32_t>> out;
  for (std::uint32_t size = std::max(min_size, 1u); size <= tasks; ++size) {
    // Lexicographic order of the index tuples: the first combination is 0..size-1.
    std::vector<std::uint32_t> c(size);
    for (std::uint32_t i = 0; i < size; ++i) c[i] = i;
    while (true) {
      out.push_back(c);
      int i = static_cast<int>(size) - 1;
      while (i >= 0 && c[i] == tasks - size + static_cast<std::uint32_t>(i)) --i;
      if (i < 0) break;
      ++c[i];
      for (std::uint32_t j = static_cast<std::uint32_t>(i) + 1; j < size; ++j) c[j] = c[j - 1] + 1;
    }
  }
  return out;
}

std::vector<std::vector<double>> combination_sums(const std::vector<std::vector<double>>& normalized,
                                                  const std::vector<std::vector<std::uint32_t>>& combinations) {
  std::vector<std::vector<double>> out;
  for (const auto& row : normalized) {
    std::vector<double> sums;
    for (const auto& c : combinations) {
      double s = 0;
      for (std::uint32_t g : c) s += row.at(g);
      sums.push_back(s);
    }
    out.push_back(std::move(sums));
  }
  return out;
}

std::vector<CombinationRow> generalization_table(const std::vector<RunGeneralization>& runs) {
  std::vector<CombinationRow> rows;
  if (runs.empty()) return rows;
  const std::size_t tasks = runs.front().tasks.size();
  const auto combinations = task_combinations(static_cast<std::uint32_t>(tasks));
  std::vector<std::pair<std::string, std::vector<const RunGeneralization*>>> groups;
  groups.push_back({"pooled", {}});
  for (const RunGeneralization& r : runs) groups.front().second.push_back(&r);
  std::set<std::uint64_t> seeds;
  for (const RunGeneralization& r : runs) seeds.insert(r.seed);
  for (const std::uint64_t s : seeds) {
    groups.push_back({fmt::format("seed{}", s), {}});
    for (const RunGeneralization& r : runs)
      if (r.seed == s) groups.back().second.push_back(&r);
  }
  for (const auto& [group, members] : groups) {
    std::vector<std::vector<double>> scores;
    std::vector<std::string> type_of;
    std::set<std::string> types;
    for (const RunGeneralization* r : members) {
      if (r->tasks.size() != tasks) throw std::invalid_argument(r->name + ": a different number of tasks");
      for (const AgentGeneralization& a : r->agents) {
        std::vector<double> row;
        for (const ReturnSummary& m : a.summary) row.push_back(m.mean);
        scores.push_back(std::move(row));
        type_of.push_back(r->type);
        types.insert(r->type);
      }
    }
    const auto sums = combination_sums(normalize_scores(scores), combinations);
    for (std::size_t c = 0; c < combinations.size(); ++c)
      for (const std::string& t : types) {
        CombinationRow row{group, combinations[c], t, 0, 0, -std::numeric_limits<double>::infinity()};
        for (std::size_t i = 0; i < sums.size(); ++i)
          if (type_of[i] == t) {
            ++row.agents;
            row.mean += sums[i][c];
            row.best = std::max(row.best, sums[i][c]);
          }
        row.mean /= static_cast<double>(row.agents);
        rows.push_back(std::move(row));
      }
  }
  return rows;
}

std::string generalization_table_csv(const std::vector<CombinationRow>& rows) {
  std::string s = "group,tasks,type,agents,mean,best\n";
  for (const CombinationRow& r : rows) {
    std::string ids;
    for (std::size_t k = 0; k < r.combination.size(); ++k) {
      if (k) ids += '-';
      ids += std::to_string(r.combination[k]);
    }
    s += fmt::format("{},{},{},{},{},{}\n", r.group, ids, r.type, r.agents, r.mean, r.best);
  }
  return s;
}

std::string generalization_scores_csv(const std::vector<RunGeneralization>& runs) {
  std::string s = "run,type,seed,rank,training_fitness,task,env,episodes,mean,sd,median,min,max\n";
  for (const RunGeneralization& r : runs)
    for (const AgentGeneralization& a : r.agents)
      for (std::size_t g = 0; g < r.tasks.size(); ++g) {
        const ReturnSummary& m = a.summary[g];
        s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_cell(r.name), r.type, r.seed, a.rank,
                         a.training_fitness, g, r.tasks[g].id, a.returns[g].size(), m.mean, m.std, m.median, m.min,
                         m.max);
      }
  return s;
}

std::string generalization_returns_csv(const std::vector<RunGeneralization>& runs, std::uint64_t first_seed) {
  std::string s = "run,type,rank,task,seed,return,length\n";
  for (const RunGeneralization& r : runs)
    for (const AgentGeneralization& a : r.agents)
      for (std::size_t g = 0; g < r.tasks.size(); ++g)
        for (std::size_t k = 0; k < a.returns[g].size(); ++k)
          s += fmt::format("{},{},{},{},{},{},{}\n", csv_cell(r.name), r.type, a.rank, g, first_seed + k, a.returns[g][k],
                           a.lengths[g][k]);
  return s;
}

std::string generalization_json(const std::vector<RunGeneralization>& runs, const GeneralizationOptions& o) {
  using nlohmann::json;
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json jr = json::array();
  for (const RunGeneralization& r : runs) {
    json tasks = json::array();
    for (const EnvSpec& t : r.tasks) tasks.push_back({{"id", t.id}, {"env_params", env_params_json(t)}});
    json agents = json::array();
    for (const AgentGeneralization& a : r.agents) {
      json per = json::array();
      for (const ReturnSummary& m : a.summary)
        per.push_back({{"mean", m.mean}, {"sd", m.std}, {"median", m.median}, {"min", m.min}, {"max", m.max}});
      json ja = {{"rank", a.rank}, {"file", a.file.generic_string()}, {"training_fitness", num(a.training_fitness)},
                 {"tasks", per}};
      if (std::isfinite(a.rank_sum)) ja["rank_sum"] = a.rank_sum;  // candidates ranked on every task
      agents.push_back(std::move(ja));
    }
    jr.push_back({{"name", r.name},
                  {"dir", r.dir},
                  {"type", r.type},
                  {"seed", r.seed},
                  {"generations", r.generations},
                  {"tasks", tasks},
                  {"agents", agents}});
  }
  json j = {{"format", "tpg-generalization"},
            {"version", 1},
            {"options", {{"episodes", o.episodes}, {"seed", o.seed}, {"top", o.top}, {"memory", to_string(o.memory)}}},
            {"runs", jr}};
  // Written only when not the default, so that files of the default protocol stay as they were.
  if (o.candidates == Candidates::kEveryTask) {
    j["options"]["candidates"] = to_string(o.candidates);
    j["options"]["rank_episodes"] = o.rank_episodes;
    j["options"]["rank_seed"] = kRankSeeds;
  }
  return j.dump(1) + "\n";
}

}  // namespace tpg
