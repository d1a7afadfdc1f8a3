#include "tpg/evolve/trainer.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "tpg/eval/summary.hpp"
#include "tpg/evolve/selection.hpp"
#include "tpg/version.hpp"

namespace tpg {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

std::filesystem::path checkpoint_path(const std::filesystem::path& dir) { return dir / "checkpoint.json"; }

}  // namespace

void return_stats(const Team& t, double& mean, double& sd) {
  mean = sd = 0;
  if (t.episodes.empty()) return;
  for (const auto& e : t.episodes) mean += e.episode_return;
  mean /= static_cast<double>(t.episodes.size());
  for (const auto& e : t.episodes) sd += (e.episode_return - mean) * (e.episode_return - mean);
  sd = std::sqrt(sd / static_cast<double>(t.episodes.size()));
}

const char* log_header() {
  return "generation,wall_s,cpu_s,evaluated,fit_min,fit_mean,fit_max,best_ever,champ_mean,champ_sd,"
         "champ_teams,champ_learners,champ_learners_bidding,champ_learners_winning,champ_inst_reach_all,"
         "champ_inst_reach_eff,champ_inst_exec_all,champ_inst_exec_eff,roots,teams,learners,"
         "hitchhikers_removed,deleted,children";
}

Trainer::Trainer(RunConfig config, std::filesystem::path out_dir, int threads)
    : config_(std::move(config)), out_dir_(std::move(out_dir)), best_ever_(kNegInf) {
  init_common(threads);
  graph_.set_gp(config_.algorithm == Algorithm::kGp);
  if (std::filesystem::exists(checkpoint_path(out_dir_)))
    throw std::runtime_error(fmt::format(
        "{} already holds a run (checkpoint.json); resume it with `tpg train --resume {}` or choose another --out",
        out_dir_.string(), out_dir_.string()));
  std::filesystem::create_directories(out_dir_);
  if (config_.algorithm == Algorithm::kGp) {
    // GP (thesis 2.4): each agent is one action program; stored as a one-learner team.
    for (std::uint32_t i = 0; i < config_.evo.N; ++i) {
      Rng rng = make_stream(config_.seed, Purpose::kInitialPopulation, 0, i);
      Learner L;
      L.action_type = ActionType::kProgram;
      L.action_program.instructions = random_program(variation_.act_variation, rng);
      compile(L.action_program, variation_.act_shape);
      L.meta = GenomeMeta{graph_.next_uid(), 0, 0, {}};
      Team t;
      t.learners.push_back(graph_.add_learner(std::move(L)));
      t.meta = GenomeMeta{graph_.next_uid(), 0, 0, {}};
      graph_.add_team(std::move(t));
    }
  } else {
    initial_population(graph_, variation_, config_.seed);
  }
  write_file_atomic(out_dir_ / "config.toml", to_toml(config_));
  std::ofstream log(out_dir_ / "log.csv", std::ios::trunc);
  log << "# tpg log.csv schema " << kLogSchemaVersion << "\n" << log_header() << "\n";
}

Trainer::Trainer(CheckpointData data, std::filesystem::path out_dir, int threads)
    : config_(std::move(data.config)),
      out_dir_(std::move(out_dir)),
      graph_(std::move(data.graph)),
      generation_(data.generation),
      best_ever_(data.best_ever),
      stall_(data.stall),
      hitchhikers_removed_(data.hitchhikers_removed) {
  init_common(threads);
  // Drop log rows written after the checkpoint, so the resumed log equals an uninterrupted one.
  const auto log_path = out_dir_ / "log.csv";
  std::ifstream in(log_path);
  std::string line, kept;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#' && line.rfind("generation,", 0) != 0) {
      const auto gen = std::stoul(line.substr(0, line.find(',')));
      if (gen >= generation_) break;
    }
    kept += line + "\n";
  }
  in.close();
  write_file_atomic(log_path, kept);
}

std::unique_ptr<Trainer> Trainer::resume(const std::filesystem::path& out_dir, int threads) {
  CheckpointData data = read_checkpoint(checkpoint_path(out_dir));
  return std::unique_ptr<Trainer>(new Trainer(std::move(data), out_dir, threads));
}

void Trainer::init_common(int threads) {
  env_ = env_info(config_.env);
  variation_ = make_variation_context(config_, env_);
  backend_ = make_tbb_backend(threads);
}

Policy Trainer::policy_for(TeamId root) const { return agent_policy(graph_, root, config_); }

TeamId Trainer::champion() const {
  const std::vector<TeamId> ranked = rank_roots(graph_);
  return ranked.empty() ? kNoId : ranked.front();
}

void Trainer::evaluate(std::vector<TeamId> agents, GenerationStats& st) {
  const std::uint32_t e = config_.evo.e;
  std::vector<Policy> policies;
  policies.reserve(agents.size());
  for (TeamId t : agents) policies.push_back(policy_for(t));
  std::vector<EvalJob> jobs;
  jobs.reserve(agents.size() * e);
  for (std::uint32_t a = 0; a < agents.size(); ++a)
    for (std::uint32_t k = 0; k < e; ++k) {
      EvalJob j;
      j.job_id = jobs.size();
      j.agent.index = a;
      j.env = config_.env;
      // Common random numbers: every agent of a generation sees the same e seeds.
      j.seed = training_episode_seed(config_.seed, generation_, k);
      j.max_steps = config_.frames;
      jobs.push_back(std::move(j));
    }
  std::vector<EvalResult> results(jobs.size());
  backend_->evaluate(policies, jobs, results);
  st.evaluated = static_cast<std::uint32_t>(agents.size());
  double sum = 0;
  st.fit_min = std::numeric_limits<double>::infinity();
  st.fit_max = kNegInf;
  for (std::uint32_t a = 0; a < agents.size(); ++a) {
    Team& T = graph_.team(agents[a]);
    T.episodes.clear();
    double f = 0;
    for (std::uint32_t k = 0; k < e; ++k) {
      const EvalResult& r = results[a * e + k];
      T.episodes.push_back(EpisodeRecord{0, jobs[a * e + k].seed, r.episode_return, r.length});
      f += r.episode_return;
    }
    f /= e;
    T.fitness = f;
    sum += f;
    st.fit_min = std::min(st.fit_min, f);
    st.fit_max = std::max(st.fit_max, f);
  }
  if (agents.empty()) st.fit_min = st.fit_max = 0;
  st.fit_mean = agents.empty() ? 0 : sum / static_cast<double>(agents.size());
}

// Hitchhiker removal (tpg-semantics.md section 4). Each root is traced over the generation's first
// training seed; a learner that never won in a team is removed from it. With persistent registers
// a learner's bid registers evolve with every run of its bid program, so removing it from one team
// would change its later bids in another visited team: such learners (members of two or more teams
// visited in the traces) are kept, which keeps every traced episode bit-identical after removal.
std::uint32_t Trainer::remove_hitchhikers() {
  if (config_.algorithm == Algorithm::kGp) return 0;
  const std::vector<TeamId> roots = graph_.roots();
  std::set<std::pair<TeamId, LearnerId>> won;
  std::set<TeamId> visited;
  auto runner = make_runner(config_.env);
  for (TeamId r : roots) {
    const Policy p = policy_for(r);
    RecordingTracer tr;
    EvalJob job;
    job.env = config_.env;
    job.seed = training_episode_seed(config_.seed, generation_, 0);
    job.max_steps = config_.frames;
    runner->run_traced(p, job, tr);
    for (const auto& w : tr.wins) won.insert({p.team_ids[w.team], p.learner_ids[w.learner]});
    for (std::uint32_t t : tr.visits) visited.insert(p.team_ids[t]);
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
      if (graph_.learner(l).is_atomic()) {
        std::size_t atomic = 0;
        for (LearnerId k : ls) atomic += graph_.learner(k).is_atomic();
        if (atomic == 1) continue;  // every team keeps its last atomic learner
      }
      if (ls.size() == 1) continue;
      graph_.team_remove_learner_at(t, i);
      ++removed;
    }
  }
  return removed;
}

void Trainer::refill(GenerationStats& st) {
  // Pools: snapshots after truncation and cleanup, before the first child (section 3).
  Pools pools;
  pools.learners = graph_.learner_ids();
  pools.teams = graph_.team_ids();
  const std::vector<TeamId> parents = graph_.roots();
  const Rampancy& ramp = config_.evo.rampancy;
  const bool rampant = ramp.freq > 0 && generation_ > 0 && generation_ % ramp.freq == 0;
  const bool gp = config_.algorithm == Algorithm::kGp;
  std::size_t external = 0;
  for (TeamId t : pools.teams) external += graph_.team(t).external;
  auto target_reached = [&] {
    if (config_.evo.population == PopulationMode::kTeams || gp) return graph_.num_teams() - external >= config_.evo.N;
    return graph_.num_roots() >= config_.evo.N;
  };
  const std::size_t limit = 100 * static_cast<std::size_t>(config_.evo.N);
  std::uint32_t child = 0;
  while (!target_reached()) {
    if (child >= limit)
      throw std::runtime_error(fmt::format(
          "refill made {} children at generation {} without reaching the population target", child, generation_));
    Rng rng = make_stream(config_.seed, Purpose::kMutation, generation_, child);
    const TeamId parent = parents[rng.index(parents.size())];
    const std::uint32_t rounds =
        rampant ? static_cast<std::uint32_t>(rng.integers(ramp.r_min, static_cast<std::int64_t>(ramp.r_max) + 1)) : 1;
    const TeamId c = clone_team(graph_, parent, generation_);
    if (gp) {
      // GP: clone the program and mutate it (Algorithm 2); rampancy at the program level (thesis 4.4).
      Learner copy = graph_.learner(graph_.team(c).learners[0]);
      copy.meta = GenomeMeta{graph_.next_uid(), generation_, copy.meta.uid, copy.meta.provenance};
      for (std::uint32_t r = 0; r < rounds; ++r)
        mutate_program(copy.action_program.instructions, variation_.act_variation, rng);
      compile(copy.action_program, variation_.act_shape);
      graph_.team_replace_learner_at(c, 0, graph_.add_learner(std::move(copy)));
    } else {
      for (std::uint32_t r = 0; r < rounds; ++r) mutate_team(graph_, c, pools, variation_, rng, generation_);
    }
    ++child;
  }
  st.children = child;
}

GenerationStats Trainer::run_generation() {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  GenerationStats st;
  st.generation = generation_;

  std::vector<TeamId> todo;
  for (TeamId r : graph_.roots())
    if (config_.evo.reevaluate_survivors || !graph_.team(r).fitness) todo.push_back(r);
  evaluate(todo, st);
  if (st.evaluated > 0 && st.fit_max > best_ever_) {
    best_ever_ = st.fit_max;
    stall_ = 0;
  } else {
    ++stall_;
  }
  st.best_ever = best_ever_;

  if (config_.evo.g_hh > 0 && generation_ > 0 && generation_ % config_.evo.g_hh == 0) {
    st.hitchhikers_removed = remove_hitchhikers();
    hitchhikers_removed_ += st.hitchhikers_removed;
  }

  // The training champion and its complexity over one traced episode (the first training seed).
  st.champion = champion();
  if (st.champion != kNoId) {
    return_stats(graph_.team(st.champion), st.champ_mean, st.champ_sd);
    const Policy p = policy_for(st.champion);
    RecordingTracer tr;
    EvalJob job;
    job.env = config_.env;
    job.seed = training_episode_seed(config_.seed, generation_, 0);
    job.max_steps = config_.frames;
    make_runner(config_.env)->run_traced(p, job, tr);
    st.champ = complexity(graph_, p, tr);
    write_champion();
  }

  st.deleted = truncate_roots(graph_, config_.evo.gap);
  refill(st);

  st.roots = static_cast<std::uint32_t>(graph_.roots().size());
  st.teams = static_cast<std::uint32_t>(graph_.num_teams());
  st.learners = static_cast<std::uint32_t>(graph_.num_learners());
  ++generation_;
  st.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  st.cpu_s = cpu_seconds() - cpu0;
  append_log(st);
  if (config_.checkpoint_every > 0 && generation_ % config_.checkpoint_every == 0) save_checkpoint();
  return st;
}

void Trainer::run(const std::atomic<bool>* stop, const std::function<void(const GenerationStats&)>& progress) {
  while (generation_ < config_.evo.G) {
    if (stop && stop->load()) break;
    const GenerationStats st = run_generation();
    if (progress) progress(st);
  }
  save_checkpoint();
}

void Trainer::append_log(const GenerationStats& s) const {
  std::ofstream log(out_dir_ / "log.csv", std::ios::app);
  log << fmt::format("{},{:.3f},{:.3f},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", s.generation,
                     s.wall_s, s.cpu_s, s.evaluated, s.fit_min, s.fit_mean, s.fit_max, s.best_ever, s.champ_mean,
                     s.champ_sd, s.champ.teams, s.champ.learners, s.champ.learners_bidding, s.champ.learners_winning,
                     s.champ.inst_reach_all, s.champ.inst_reach_eff, s.champ.inst_exec_all, s.champ.inst_exec_eff,
                     s.roots, s.teams, s.learners, s.hitchhikers_removed, s.deleted, s.children);
  log.flush();
  if (!log) throw std::runtime_error("cannot append to " + (out_dir_ / "log.csv").string());
}

CheckpointData Trainer::checkpoint_data() const {
  CheckpointData c;
  c.config = config_;
  c.graph = graph_;
  c.generation = generation_;
  c.best_ever = best_ever_;
  c.stall = stall_;
  c.hitchhikers_removed = hitchhikers_removed_;
  c.code_version = code_version();
  return c;
}

void Trainer::save_checkpoint() const {
  write_file_atomic(checkpoint_path(out_dir_), checkpoint_json(checkpoint_data()));
}

void Trainer::write_champion() const {
  const TeamId c = champion();
  if (c == kNoId) return;
  AgentFile f;
  f.config = config_;
  f.graph = extract_agent(graph_, c);
  f.root = c;
  f.generation = generation_;
  f.code_version = code_version();
  write_file_atomic(out_dir_ / "champion.json", agent_file_json(f, env_));
}

}  // namespace tpg
