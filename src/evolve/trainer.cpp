#include "tpg/evolve/trainer.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <charconv>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>

#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/curriculum.hpp"
#include "tpg/evolve/selection.hpp"
#include "tpg/version.hpp"

namespace tpg {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

std::filesystem::path checkpoint_path(const std::filesystem::path& dir) { return dir / "checkpoint.json"; }

// The no-progress early end (StepSavingConfig), on training jobs only: TPG and SBBr slots alike.
void set_no_progress_rule(EvalJob& job, const StepSavingConfig& sv) {
  job.progress_steps = sv.no_progress_steps;
  job.progress_distance = sv.no_progress_distance;
  job.progress_reward = sv.no_progress_reward;
}

// Algorithms 8 and 9, lines 10-14: an improvement is a generation best above the best so far; any
// other generation (none evaluated included) adds one to the stall count.
void track_best(const GenerationStats& st, double& best, std::uint32_t& stall) {
  if (st.evaluated > 0 && st.fit_max > best) {
    best = st.fit_max;
    stall = 0;
  } else {
    ++stall;
  }
}

// fit_min / fit_mean / fit_max of the agents' fitness (all 0 when there are none).
void fitness_stats(const Graph& g, const std::vector<TeamId>& agents, GenerationStats& st) {
  st.fit_min = st.fit_max = st.fit_mean = 0;
  if (agents.empty()) return;
  double sum = 0;
  st.fit_min = std::numeric_limits<double>::infinity();
  st.fit_max = kNegInf;
  for (TeamId t : agents) {
    const double f = g.team(t).fitness.value();
    sum += f;
    st.fit_min = std::min(st.fit_min, f);
    st.fit_max = std::max(st.fit_max, f);
  }
  st.fit_mean = sum / static_cast<double>(agents.size());
}

}  // namespace

void return_stats(const Team& t, double& mean, double& sd) {
  mean = sd = 0;
  if (t.episodes.empty()) return;
  for (const auto& e : t.episodes) mean += e.episode_return;
  mean /= static_cast<double>(t.episodes.size());
  for (const auto& e : t.episodes) sd += (e.episode_return - mean) * (e.episode_return - mean);
  sd = std::sqrt(sd / static_cast<double>(t.episodes.size()));
}

std::string log_header(bool curriculum, bool steps) {
  return std::string("generation,wall_s,cpu_s,evaluated,fit_min,fit_mean,fit_max,best_ever,champ_mean,champ_sd,"
         "champ_teams,champ_learners,champ_learners_bidding,champ_learners_winning,champ_inst_reach_all,"
         "champ_inst_reach_eff,champ_inst_exec_all,champ_inst_exec_eff,roots,teams,learners,"
         "hitchhikers_removed,deleted,children,population,phase,phase_generation,stall,sbb_best,sbb_teams,"
         "sbb_learners,external_teams") +
         (curriculum ? ",task,window,task_best,task_mean" : "") + (steps ? ",env_steps" : "");
}

std::string log_preamble(bool curriculum, bool steps) {
  const int schema = steps ? kStepsLogSchemaVersion : curriculum ? kCurriculumLogSchemaVersion : kLogSchemaVersion;
  return fmt::format("# tpg log.csv schema {}\n{}\n", schema, log_header(curriculum, steps));
}

std::string log_before(const std::filesystem::path& path, std::uint32_t generation, bool curriculum, bool steps) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return log_preamble(curriculum, steps);
  const std::string text = read_file(path);
  std::string kept;
  std::size_t columns = 0;  // of the header line, once read
  // The resumed run appends its own rows: a log of another schema (an older run, another kind of
  // run, a hand-edited header) would end up with rows that do not fit its header.
  const int schema = steps ? kStepsLogSchemaVersion : curriculum ? kCurriculumLogSchemaVersion : kLogSchemaVersion;
  const std::string expected = log_header(curriculum, steps);
  constexpr std::string_view kSchemaLine = "# tpg log.csv schema ";
  std::optional<std::uint32_t> next;
  std::size_t begin = 0;
  for (std::size_t line_no = 1; begin < text.size(); ++line_no) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;  // a partial last line: an append the interruption cut short
    const std::string_view line(text.data() + begin, end - begin);
    begin = end + 1;
    auto fail = [&](const std::string& what) {
      throw FileError(fmt::format("{}: line {}: {}; expected a tpg log.csv (docs/files.md)", path.string(), line_no, what));
    };
    if (line.rfind(kSchemaLine, 0) == 0 && line.substr(kSchemaLine.size()) != std::to_string(schema))
      throw FileError(fmt::format("{}: line {}: schema {}; expected schema {}, the log of this run (docs/files.md)",
                                  path.string(), line_no, line.substr(kSchemaLine.size()), schema));
    if (line.empty() || line[0] == '#') {
      kept += std::string(line) + "\n";
      continue;
    }
    const std::size_t commas = static_cast<std::size_t>(std::count(line.begin(), line.end(), ','));
    if (line.rfind("generation,", 0) == 0) {
      if (line != expected) {
        // The first column that differs, by position.
        auto split = [](std::string_view csv) {
          std::vector<std::string_view> names;
          for (std::size_t from = 0;;) {
            const std::size_t comma = csv.find(',', from);
            names.push_back(csv.substr(from, comma == std::string_view::npos ? csv.npos : comma - from));
            if (comma == std::string_view::npos) return names;
            from = comma + 1;
          }
        };
        const std::vector<std::string_view> found = split(line), wanted = split(expected);
        std::size_t i = 0;
        while (i < found.size() && i < wanted.size() && found[i] == wanted[i]) ++i;
        throw FileError(fmt::format(
            "{}: line {}: header column {} is {} where the log of this run (schema {}, {} columns) has {}; expected "
            "that schema's header (docs/files.md)",
            path.string(), line_no, i + 1,
            i < found.size() ? fmt::format("'{}'", found[i])
                             : fmt::format("missing (the header has {} columns)", found.size()),
            schema, wanted.size(), i < wanted.size() ? fmt::format("'{}'", wanted[i]) : std::string("none")));
      }
      columns = commas + 1;
      kept += std::string(line) + "\n";
      continue;
    }
    if (columns == 0) fail("a row before the header line");
    const std::string_view field = line.substr(0, line.find(','));
    std::uint32_t gen = 0;
    const auto [p, err] = std::from_chars(field.data(), field.data() + field.size(), gen);
    if (err != std::errc{} || p != field.data() + field.size() || field.empty())
      fail(fmt::format("generation '{}' is not an integer in [0, 4294967295]", field));
    if (commas + 1 != columns) fail(fmt::format("{} columns where the header has {}", commas + 1, columns));
    if (next && gen != *next) fail(fmt::format("the row of generation {} follows the row of generation {}", gen, *next - 1));
    if (gen >= generation) break;  // written after the checkpoint: the resumed run writes it again
    next = gen + 1;
    kept += std::string(line) + "\n";
  }
  return columns == 0 ? log_preamble(curriculum, steps) : kept;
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

// Restarts (RestartConfig): after a generation, a population that has spent restart_steps since it
// started while the run's best stays below restart_below (the run's best: every earlier population
// stayed below it too, so this is the population's own best) gives way to a fresh one. Its uids go
// on from the run's counter, so ages stay ordered.
void Trainer::maybe_restart(GenerationStats& st) {
  const RestartConfig& r = config_.restart;
  if (!r.on() || env_steps_ - restart_from_ < r.restart_steps || best_ever_ >= r.restart_below) return;
  // Under a step budget a fresh population needs at least the steps its predecessor had to reach the
  // bar; with less left it could only replace the run's agents by younger, weaker ones.
  const std::uint64_t budget = config_.saving.max_env_steps;
  if (budget != 0 && (env_steps_ >= budget || budget - env_steps_ < r.restart_steps)) return;
  Graph fresh;
  fresh.set_gp(graph_.gp());
  fresh.set_uid_counter(graph_.uid_counter());
  graph_ = std::move(fresh);
  top_.clear();
  ++restarts_;
  restart_from_ = env_steps_;
  seed_population(restarts_);
  st.restarted = true;
}

Trainer::Trainer(CheckpointData data, std::filesystem::path out_dir, int threads)
    : config_(std::move(data.config)),
      out_dir_(std::move(out_dir)),
      graph_(std::move(data.graph)),
      generation_(data.generation),
      best_ever_(data.best_ever),
      stall_(data.stall),
      hitchhikers_removed_(data.hitchhikers_removed),
      env_steps_(data.env_steps),
      restarts_(data.restarts),
      restart_from_(data.restart_from),
      tpg_generations_(data.tpg_generations),
      sbb_(std::move(data.sbb)),
      memory_chains_(std::move(data.memory_chains)) {
  init_common(threads);
  load_top_agents();  // first: a refused top/ leaves log.csv as it was
  const auto log_path = out_dir_ / "log.csv";
  write_file_atomic(log_path, log_before(log_path, generation_, config_.curriculum.on(), logs_steps(config_)));
}

namespace {

// The first line in which the two configs' TOML differ: what a refusal shows of two runs' configs.
std::pair<std::string, std::string> first_difference(const RunConfig& a, const RunConfig& b) {
  std::istringstream ta(to_toml(a)), tb(to_toml(b));
  std::string la, lb;
  while (std::getline(ta, la) && std::getline(tb, lb) && la == lb) {
  }
  return {la, lb};
}

}  // namespace

std::unique_ptr<Trainer> Trainer::resume(const std::filesystem::path& out_dir, int threads) {
  CheckpointData data = read_checkpoint(checkpoint_path(out_dir));
  // A checkpoint resumes only the run it came from: its config must be the folder's config.toml
  // (G aside, which --generations extends), or a population would continue under another env or
  // other parameters.
  const auto config_path = out_dir / "config.toml";
  std::error_code ec;
  if (std::filesystem::exists(config_path, ec)) {
    RunConfig folder = load_config(config_path);
    folder.evo.G = data.config.evo.G;
    if (!(folder == data.config)) {
      const auto [la, lb] = first_difference(data.config, folder);
      throw FileError(fmt::format("{}: config_toml disagrees with {}: `{}` in the checkpoint, `{}` in config.toml; a "
                                  "checkpoint resumes only the run it came from",
                                  checkpoint_path(out_dir).string(), config_path.string(), la, lb));
    }
  }
  return std::unique_ptr<Trainer>(new Trainer(std::move(data), out_dir, threads));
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

MemoryBank Trainer::prepare_memory(std::vector<EvalJob>& jobs, std::uint32_t batch, bool agent_chains,
                                   std::vector<std::vector<double>>& scratch) {
  const MemoryConfig& m = config_.memory;
  if (!m.on()) return {};
  // Write keys: one per job, from (seed, kMemoryKey, generation, batch * 2^40 + job index), so no
  // draw depends on scheduling.
  for (std::size_t i = 0; i < jobs.size(); ++i)
    jobs[i].memory_key =
        make_stream(config_.seed, Purpose::kMemoryKey, generation_, (std::uint64_t{batch} << 40) | i).next_uint64();
  std::uint32_t agents = 0;
  for (const EvalJob& j : jobs) agents = std::max(agents, j.agent.index + 1);
  switch (m.scope) {
    case MemoryScope::kPopulation:
      // The thesis: an agent inherits the memory the previously evaluated agent left. Agent a of the
      // batch belongs to chain a mod memory_chains; a chain plays its agents (and each agent its
      // episodes) in order.
      if (agent_chains) {
        for (EvalJob& j : jobs) j.memory_chain = static_cast<std::int32_t>(j.agent.index % m.chains);
        return MemoryBank{&memory_layout_, &memory_chains_};
      }
      // A replay outside the population's history (the SBBr champion): on a copy of chain 0.
      scratch.assign(1, memory_chains_.at(0));
      for (EvalJob& j : jobs) j.memory_chain = 0;
      return MemoryBank{&memory_layout_, &scratch};
    case MemoryScope::kAgent:
      // Reset before each agent: one cold memory per agent for its episodes, in order.
      scratch.assign(agents, {});
      for (EvalJob& j : jobs) j.memory_chain = static_cast<std::int32_t>(j.agent.index);
      return MemoryBank{&memory_layout_, &scratch};
    case MemoryScope::kEpisode:
    case MemoryScope::kOff:
      for (EvalJob& j : jobs) j.memory_chain = -1;
      return MemoryBank{&memory_layout_, nullptr};
  }
  return {};
}

std::vector<double> Trainer::trace_memory() const {
  if (!config_.memory.on()) return {};
  if (config_.memory.scope == MemoryScope::kPopulation) return memory_chains_.at(0);
  return std::vector<double>(memory_layout_.cells(), 0.0);
}

std::uint64_t Trainer::trace_key(std::uint64_t index) const {
  return make_stream(config_.seed, Purpose::kMemoryKey, generation_, (std::uint64_t{2} << 40) | index).next_uint64();
}

MemoryView Trainer::trace_view(std::vector<double>& cells, std::uint64_t index) const {
  MemoryView v;
  v.layout = &memory_layout_;
  v.cells = cells.data();
  v.rng = memory_stream(trace_key(index));
  return v;
}

Policy Trainer::policy_for(TeamId root) const { return agent_policy(graph_, root, config_); }

std::uint32_t Trainer::current_task() const {
  const CurriculumConfig& c = config_.curriculum;
  if (!c.on()) return 0;
  return curriculum_task(config_.seed, static_cast<std::uint32_t>(c.tasks.size()), tpg_generations_ / c.tau);
}

const EnvSpec& Trainer::current_env() const {
  return config_.curriculum.on() ? config_.curriculum.tasks[current_task()] : config_.env;
}

TeamId Trainer::champion() const {
  const std::vector<TeamId> ranked = rank_roots(graph_);
  return ranked.empty() ? kNoId : ranked.front();
}

// Racing (StepSavingConfig::racing_episodes): the fitness an agent must reach to possibly survive
// this generation's truncation, known before it plays. truncate_roots keeps the best `keep` of the R
// evaluated roots (survivors and these agents); if at least `keep` survivors have a fitness, an
// agent below the keep-th best of them is deleted whatever the other agents score. Otherwise (or with
// no survivors yet) nothing is known and every agent plays all its episodes.
static std::optional<double> survival_threshold(const Graph& g, const std::vector<TeamId>& agents, double gap) {
  std::vector<double> old;
  for (TeamId r : g.roots())
    if (g.team(r).fitness && std::find(agents.begin(), agents.end(), r) == agents.end()) old.push_back(*g.team(r).fitness);
  const std::size_t ranked = old.size() + agents.size();
  const auto n_del = static_cast<std::size_t>(std::floor(static_cast<double>(ranked) * gap));
  const std::size_t keep = std::max<std::size_t>(1, ranked - std::min(n_del, ranked));
  if (old.size() < keep) return std::nullopt;
  std::nth_element(old.begin(), old.begin() + static_cast<std::ptrdiff_t>(keep - 1), old.end(), std::greater<>());
  return old[keep - 1];
}

void Trainer::evaluate(Graph& g, const std::vector<TeamId>& agents, const std::vector<EvalJob>& slots,
                       GenerationStats& st) {
  const auto e = static_cast<std::uint32_t>(slots.size());
  std::vector<Policy> policies;
  policies.reserve(agents.size());
  for (TeamId t : agents) policies.push_back(agent_policy(g, t, config_));
  // Racing plays episodes [0, r) of every agent first, then [r, e) of those that can still survive;
  // without it one batch plays them all. Either way a batch lists its jobs agent by agent.
  std::optional<double> threshold;
  if (config_.saving.racing_episodes) threshold = survival_threshold(g, agents, config_.evo.gap);
  const std::uint32_t first = threshold ? config_.saving.racing_episodes : e;
  std::vector<EvalResult> results(agents.size() * e);
  std::vector<std::uint32_t> played(agents.size(), 0);  // episodes each agent has played
  auto play = [&](const std::vector<std::uint32_t>& who, std::uint32_t k0, std::uint32_t k1) {
    std::vector<EvalJob> jobs;
    jobs.reserve(who.size() * (k1 - k0));
    for (std::uint32_t a : who)
      for (std::uint32_t k = k0; k < k1; ++k) {
        EvalJob j = slots[k];
        j.job_id = jobs.size();
        j.agent.index = a;
        jobs.push_back(std::move(j));
      }
    std::vector<EvalResult> batch(jobs.size());
    std::vector<std::vector<double>> scratch;
    const MemoryBank bank = prepare_memory(jobs, 0, true, scratch);
    const auto t0 = std::chrono::steady_clock::now();
    // Shared episodes (share_episodes): the same results, each distinct course of an episode
    // simulated once; env_steps counts what was simulated.
    if (config_.saving.share_episodes)
      st.env_steps += backend_->evaluate_shared(policies, jobs, batch);
    else
      backend_->evaluate(policies, jobs, batch, bank);
    st.eval_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const std::uint32_t a = jobs[i].agent.index;
      if (!config_.saving.share_episodes) st.env_steps += batch[i].length;
      results[std::size_t{a} * e + k0 + (i % (k1 - k0))] = std::move(batch[i]);
    }
    for (std::uint32_t a : who) played[a] = k1;
  };
  std::vector<std::uint32_t> all(agents.size());
  for (std::uint32_t a = 0; a < all.size(); ++a) all[a] = a;
  play(all, 0, first);
  if (first < e) {
    std::vector<std::uint32_t> go_on;
    for (std::uint32_t a : all) {
      double sum = 0;
      for (std::uint32_t k = 0; k < first; ++k) sum += results[std::size_t{a} * e + k].episode_return;
      if (sum / first >= *threshold) go_on.push_back(a);
    }
    st.raced_out = static_cast<std::uint32_t>(agents.size() - go_on.size());
    play(go_on, first, e);
  }
  st.evaluated = static_cast<std::uint32_t>(agents.size());
  for (std::uint32_t a = 0; a < agents.size(); ++a) {
    Team& T = g.team(agents[a]);
    T.episodes.clear();
    double f = 0;
    double x = 0;
    for (std::uint32_t k = 0; k < played[a]; ++k) {
      const EvalResult& r = results[std::size_t{a} * e + k];
      T.episodes.push_back(EpisodeRecord{slots[k].task, slots[k].seed, r.episode_return, r.length});
      f += r.episode_return;
      // With no_falls, an episode that ended in a fall moved the agent nowhere worth keeping.
      x += config_.niche.progress_elites_no_falls && r.fell ? 0.0 : r.progress;
    }
    T.fitness = f / played[a];
    if (config_.niche.on()) T.progress = x / played[a];
  }
  fitness_stats(g, agents, st);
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
  backend_->evaluate(policies, jobs, traces,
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

void Trainer::refill(Graph& g, const VariationContext& v, Purpose purpose, PopulationMode mode,
                     std::uint32_t population_generation, GenerationStats& st) {
  // Pools: snapshots after truncation and cleanup, before the first child (section 3). Every team is
  // a pointer target, the injected SBBr champions included (section 5); the learner pool holds the
  // learners of TPG material only: an offered SBBr team's learners join it once a TPG learner points
  // at the team (from then on "a team and its learners are ordinary TPG material").
  Pools pools;
  pools.teams = g.team_ids();
  std::size_t external = 0;
  std::vector<bool> in_pool(g.learner_capacity(), false);
  for (TeamId t : pools.teams) {
    const Team& T = g.team(t);
    external += T.external;
    if (T.external && T.in_refs == 0) continue;
    for (LearnerId l : T.learners) in_pool[l] = true;
  }
  for (LearnerId l : g.learner_ids())
    if (in_pool[l]) pools.learners.push_back(l);
  const std::vector<TeamId> parents = g.roots();
  const bool gp = config_.algorithm == Algorithm::kGp;
  auto target_reached = [&] {
    if (mode == PopulationMode::kTeams || gp) return g.num_teams() - external >= config_.evo.N;
    return g.num_roots() >= config_.evo.N;
  };
  const std::size_t limit = 100 * static_cast<std::size_t>(config_.evo.N);
  std::uint32_t child = 0;
  while (!target_reached()) {
    if (child >= limit)
      throw std::runtime_error(fmt::format(
          "refill made {} children at generation {} without reaching the population target", child, generation_));
    Rng rng = make_stream(config_.seed, purpose, generation_, child);
    const TeamId parent = parents[rng.index(parents.size())];
    const std::uint32_t rounds = mutation_rounds(config_.evo.rampancy, population_generation, rng);
    const TeamId c = clone_team(g, parent, generation_);
    if (gp) {
      // GP: clone the program and mutate it (Algorithm 2); rampancy at the program level (thesis 4.4).
      Learner copy = g.learner(g.team(c).learners[0]);
      copy.meta = GenomeMeta{g.next_uid(), generation_, copy.meta.uid, copy.meta.provenance};
      for (std::uint32_t r = 0; r < rounds; ++r) mutate_program(copy.action_program.instructions, v.act_variation, rng);
      compile(copy.action_program, v.act_shape);
      g.team_replace_learner_at(c, 0, g.add_learner(std::move(copy)));
    } else {
      for (std::uint32_t r = 0; r < rounds; ++r) mutate_team(g, c, pools, v, rng, generation_);
    }
    ++child;
  }
  st.children = child;
}

GenerationStats Trainer::run_generation() {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  // Algorithm 8: a phase at generation 0 (noImprovements starts at infinity) and whenever the TPG
  // best has not improved for more than g_fail generations.
  if (config_.evo.G_sbb > 0 && !sbb_.active && (sbb_.phase == 0 || stall_ > config_.evo.g_fail)) start_phase();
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
  maybe_restart(st);
  st.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  st.cpu_s = cpu_seconds() - cpu0;
  append_log(st);
  if (config_.checkpoint_every > 0 && generation_ % config_.checkpoint_every == 0) save_checkpoint();
  return st;
}

// Eqs 4.1-4.3 after a curriculum generation's evaluation: `evaluate` left each agent's mean game score
// of this generation as its fitness; it joins the agent's record of the window (eq. 4.1), and then
// every root's fitness becomes eq. 4.3 over the last R windows. The per-window bests are the elites.
void Trainer::curriculum_step(const std::vector<TeamId>& evaluated, std::uint32_t task, GenerationStats& st,
                              std::vector<TeamId>& elites) {
  const CurriculumConfig& cur = config_.curriculum;
  st.task = task;
  st.window = tpg_generations_ / cur.tau;
  st.task_best = st.fit_max;
  st.task_mean = st.fit_mean;
  for (TeamId t : evaluated) {
    Team& T = graph_.team(t);
    double sum = 0;
    for (const EpisodeRecord& e : T.episodes) sum += e.episode_return;
    add_task_score(T, st.window, st.task, sum, static_cast<std::uint32_t>(T.episodes.size()), cur.R);
  }
  curriculum_fitness(graph_, graph_.roots(), st.window, cur, &elites);
  fitness_stats(graph_, evaluated, st);
}

// The training champion and its complexity over one traced episode (the first training seed).
void Trainer::trace_champion(GenerationStats& st) {
  st.champion = champion();
  if (st.champion == kNoId) return;
  const auto t0 = std::chrono::steady_clock::now();
  return_stats(graph_.team(st.champion), st.champ_mean, st.champ_sd);
  const Policy p = policy_for(st.champion);
  RecordingTracer tr;
  EvalJob job;
  job.env = current_env();
  job.seed = training_episode_seed(config_.seed, generation_, 0);
  job.max_steps = config_.frames;
  std::vector<double> cells = trace_memory();
  MemoryView view = trace_view(cells, 0);
  st.env_steps += make_runner(job.env)->run_traced(p, job, tr, cells.empty() ? nullptr : &view).length;
  st.champ = complexity(graph_, p, tr);
  st.trace_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

GenerationStats Trainer::run_tpg_generation() {
  GenerationStats st;
  st.generation = generation_;
  const CurriculumConfig& cur = config_.curriculum;
  std::vector<TeamId> todo;
  // In a curriculum every root plays every generation: a survivor's fitness is on another window's
  // task, or on fewer encounters of this one (tpg-semantics.md section 6).
  for (TeamId r : graph_.roots())
    if (cur.on() || config_.evo.reevaluate_survivors || !graph_.team(r).fitness) todo.push_back(r);
  const std::uint32_t task = current_task();
  std::vector<EvalJob> slots(config_.evo.e);
  for (std::uint32_t k = 0; k < slots.size(); ++k) {
    slots[k].env = cur.on() ? cur.tasks[task] : config_.env;
    slots[k].task = task;
    // Common random numbers: every agent of a generation sees the same e seeds.
    slots[k].seed = training_episode_seed(config_.seed, generation_, k);
    slots[k].max_steps = config_.frames;
    set_no_progress_rule(slots[k], config_.saving);
  }
  evaluate(graph_, todo, slots, st);
  std::vector<TeamId> elites;
  if (cur.on()) curriculum_step(todo, task, st, elites);
  // Progress elites (NicheConfig): the furthest-moving roots join those truncation passes over.
  if (config_.niche.on())
    for (TeamId r : progress_elites(graph_, config_.niche.progress_elites))
      if (std::find(elites.begin(), elites.end(), r) == elites.end()) elites.push_back(r);
  track_best(st, best_ever_, stall_);
  st.best_ever = best_ever_;

  // Hitchhiker removal every g_hh TPG generations (SBBr generations do not count here).
  if (config_.evo.g_hh > 0 && tpg_generations_ > 0 && tpg_generations_ % config_.evo.g_hh == 0) {
    const auto t0 = std::chrono::steady_clock::now();
    st.hitchhikers_removed = remove_hitchhikers(st.env_steps);
    st.trace_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    hitchhikers_removed_ += st.hitchhikers_removed;
  }
  trace_champion(st);
  if (st.champion != kNoId) write_champion(config_.top_k);

  st.deleted = truncate_roots(graph_, config_.evo.gap, elites);
  // Rampancy counts TPG generations only, as hitchhiker removal does (SBBr rows are another population's).
  refill(graph_, variation_, Purpose::kMutation, config_.evo.population, tpg_generations_, st);
  ++tpg_generations_;
  return st;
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
    slots[k].env = config_.env;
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

void Trainer::run(const std::atomic<bool>* stop, const std::function<void(const GenerationStats&)>& progress) {
  const std::uint64_t budget = config_.saving.max_env_steps;
  while (generation_ < config_.evo.G && !(budget != 0 && env_steps_ >= budget)) {
    if (stop && stop->load()) break;
    const GenerationStats st = run_generation();
    if (progress) progress(st);
  }
  save_checkpoint();
}

void Trainer::append_log(const GenerationStats& s) const {
  std::string row =
      fmt::format("{},{:.3f},{:.3f},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},", s.generation,
                  s.wall_s, s.cpu_s, s.evaluated, s.fit_min, s.fit_mean, s.fit_max, s.best_ever, s.champ_mean,
                  s.champ_sd, s.champ.teams, s.champ.learners, s.champ.learners_bidding, s.champ.learners_winning,
                  s.champ.inst_reach_all, s.champ.inst_reach_eff, s.champ.inst_exec_all, s.champ.inst_exec_eff,
                  s.roots, s.teams, s.learners, s.hitchhikers_removed, s.deleted, s.children) +
      fmt::format("{},{},{},{},{},{},{},{}", s.sbb_row ? "sbbr" : "tpg", s.phase, s.phase_generation, s.stall,
                  s.sbb_best, s.sbb_teams, s.sbb_learners, s.external_teams);
  // Curriculum runs (log schema 3): the task in play and its game scores.
  if (config_.curriculum.on()) row += fmt::format(",{},{},{},{}", s.task, s.window, s.task_best, s.task_mean);
  // Runs with a step-saving option (log schema 4): the steps the generation played.
  if (logs_steps(config_)) row += fmt::format(",{}", s.env_steps);
  // One write and an fsync per row: an interrupted run leaves at most one partial last line, which
  // resuming drops (log_before).
  append_file_synced(out_dir_ / "log.csv", row + "\n");
}

CheckpointData Trainer::checkpoint_data() const {
  CheckpointData c;
  c.config = config_;
  c.graph = graph_;
  c.generation = generation_;
  c.best_ever = best_ever_;
  c.stall = stall_;
  c.hitchhikers_removed = hitchhikers_removed_;
  c.env_steps = env_steps_;
  c.restarts = restarts_;
  c.restart_from = restart_from_;
  c.tpg_generations = tpg_generations_;
  c.sbb = sbb_;
  c.memory_chains = memory_chains_;
  c.code_version = code_version();
  return c;
}

void Trainer::save_checkpoint() const {
  // The population's memory beside the champions, for `tpg eval --memory` (a warm start).
  if (config_.memory.scope == MemoryScope::kPopulation)
    write_file_atomic(out_dir_ / "memory.json",
                      memory_snapshot_json(memory_layout_.columns, memory_layout_.rows, memory_chains_));
  // top/ first: a checkpoint.json on disk always comes with the top agents of its ranking.
  write_top_agents();
  write_file_atomic(checkpoint_path(out_dir_), checkpoint_json(checkpoint_data()));
}

// champion.json and top/agent_1.json are one agent by construction: both are serialised from the same
// stored ranking (write_champion), taken when the generation's roots have just been evaluated and
// before truncation. A ranking taken after refill would miss a champion that a child now points at
// (it is no longer a root) and break fitness ties differently.
std::string Trainer::top_agent_json(std::size_t i) const {
  AgentFile f = top_[i];
  f.config = config_;  // the run's config now (G may have been extended on resume)
  return agent_file_json(f, env_);
}

void Trainer::write_top_agents() const {
  if (top_.empty()) return;  // no TPG generation yet: nothing ranked (first SBBr phase)
  std::error_code ec;
  if (std::filesystem::exists(out_dir_ / "top", ec) && !std::filesystem::is_directory(out_dir_ / "top", ec))
    throw FileError(fmt::format("cannot write {}: it is not a directory", (out_dir_ / "top").string()));
  std::filesystem::create_directories(out_dir_ / "top");
  for (std::size_t i = 0; i < top_.size(); ++i)
    write_file_atomic(out_dir_ / "top" / fmt::format("agent_{}.json", i + 1), top_agent_json(i));
  write_file_atomic(out_dir_ / "champion.json", top_agent_json(0));
}

void Trainer::write_champion(std::size_t k) {
  const std::vector<TeamId> ranked = rank_roots(graph_);
  if (ranked.empty()) return;
  top_.clear();
  for (std::size_t i = 0; i < k && i < ranked.size(); ++i) {
    AgentFile f;
    f.graph = extract_agent(graph_, ranked[i]);
    f.root = ranked[i];
    f.generation = generation_;
    f.code_version = code_version();
    top_.push_back(std::move(f));
  }
  write_file_atomic(out_dir_ / "champion.json", top_agent_json(0));
}

// After a resume the ranking is the one the checkpoint's top/ files were written from (save_checkpoint
// writes them first); they are re-read so that a resumed run that ranks nothing new before its end
// writes what the uninterrupted run would.
void Trainer::load_top_agents() {
  top_.clear();
  for (std::size_t i = 1;; ++i) {
    const auto path = out_dir_ / "top" / fmt::format("agent_{}.json", i);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) break;
    AgentFile f;
    try {
      f = read_agent_file(path);
    } catch (const FileError&) {
      // Unreadable (an older format, damage): rank afresh at the next TPG generation instead.
      top_.clear();
      return;
    }
    // An agent of another run (another env, config or seed) would be written back as this run's
    // ranking, champion.json included: refuse it as a checkpoint of another run is refused (G aside,
    // which --generations extends).
    RunConfig own = config_;
    own.evo.G = f.config.evo.G;
    if (!(f.config == own)) {
      const auto [la, lb] = first_difference(f.config, own);
      throw FileError(
          fmt::format("{}: config_toml disagrees with the run in {}: `{}` in the agent, `{}` in the run's "
                      "config; top/ holds only the run's own agents",
                      path.string(), out_dir_.string(), la, lb));
    }
    f.config = RunConfig{};
    top_.push_back(std::move(f));
  }
}

}  // namespace tpg
