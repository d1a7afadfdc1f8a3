// Helpers shared by several `tpg` subcommands (apps/cli_common.hpp).
#include "cli_common.hpp"

#include <sys/resource.h>

#include <cstdio>

#include "tpg/analysis/champion_selection.hpp"
#include "tpg/analysis/run_folder.hpp"
#include "tpg/eval/mpi_backend.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "tpg/envs/bipedal/bipedal_gait.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"

namespace tpg_app {
namespace {

// The returns and lengths of `episodes` episodes of the agent on `env`, seeds seed..seed+episodes-1.
// On a BipedalWalker, `gaits` (if given) receives each episode's gait figures, measured by replaying
// its recorded actions (tpg/envs/bipedal/bipedal_gait.hpp); not with `backend`.
void play_episodes(const tpg::AgentFile& f, const tpg::EnvSpec& env, std::uint32_t episodes, std::uint64_t seed,
                   tpg::EvalMemory& memory, std::vector<double>& returns, std::vector<std::uint32_t>& lengths,
                   tpg::EvaluationBackend* backend, std::vector<tpg::BipedalGait>* gaits = nullptr) {
  if (backend) {  // one batch: the same episodes (cold memory keyed by seed), played where the backend plays
    tpg::AgentFile task = f;
    task.config.env = env;
    returns = tpg::evaluate_returns(task, tpg::SeedRange{seed, episodes}, *backend, &lengths);
    return;
  }
  const bool gait = gaits && tpg::has_bipedal_gait(env.id);
  const tpg::Policy p = tpg::agent_policy(f.graph, f.root, f.config);
  auto runner = tpg::make_runner(env);
  std::vector<double> cells;
  for (std::uint32_t k = 0; k < episodes; ++k) {
    tpg::EvalJob job;
    job.env = env;
    job.seed = seed + k;
    job.max_steps = f.config.frames;
    job.record_actions = gait;
    tpg::MemoryView view;
    const tpg::EvalResult r = runner->run(p, job, memory.cold(job.seed, cells, view));
    returns.push_back(r.episode_return);
    lengths.push_back(r.length);
    if (gait) gaits->push_back(tpg::bipedal_gait(env, job.seed, r.actions));
  }
}

nlohmann::json gait_json(const tpg::BipedalGait& g) {
  return {{"hull_height", g.hull_height}, {"hull_angle", g.hull_angle}, {"shin_flat", g.shin_flat},
          {"shin_ground", g.shin_ground}, {"fell", g.fell},             {"distance", g.distance}};
}

}  // namespace

// Checked here rather than left to CLI11: CLI11 reads "-1" into an unsigned option as 2^64 - 1, and a
// seed above 2^63 - 1 would be written into config.toml, which TOML (int64) cannot read back.
CLI::Validator integer_in(std::uint64_t lo, std::uint64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        std::uint64_t v = 0;
        const auto [p, err] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || err != std::errc{} || p != s.data() + s.size() || v < lo || v > hi)
          return fmt::format("'{}' is not an integer in [{}, {}]", s, lo, hi);
        return "";
      },
      fmt::format("INT in [{}, {}]", lo, hi));
}

CLI::Validator output_path() {
  return CLI::Validator(
      [](std::string& s) -> std::string { return s.empty() ? "an empty path; expected a file or folder name" : ""; },
      "PATH");
}

std::string closest_name(const std::string& given, const std::vector<std::string>& names) {
  // Levenshtein distance, one row at a time.
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
        diagonal = up;
      }
    }
    return row[b.size()];
  };
  std::string best;
  std::size_t best_distance = 0;
  for (const std::string& n : names) {
    const std::size_t d = distance(given, n);
    if (best.empty() || d < best_distance) {
      best = n;
      best_distance = d;
    }
  }
  return !best.empty() && best_distance <= std::max<std::size_t>(3, best.size() / 3) ? best : "";
}

std::string env_text(const tpg::EnvSpec& e) {
  std::string params;
  for (const auto& [k, v] : e.params)
    params += fmt::format("{}{}={}", params.empty() ? "" : ", ", k, tpg::env_param_text(k, v));
  return params.empty() ? e.id : fmt::format("{} ({})", e.id, params);
}

tpg::BipedalGait mean_gait(const std::vector<tpg::BipedalGait>& gaits) {
  tpg::BipedalGait m;
  for (const tpg::BipedalGait& g : gaits) {
    const double w = 1.0 / static_cast<double>(gaits.size());
    m.steps += g.steps;
    m.hull_height += w * g.hull_height;
    m.hull_angle += w * g.hull_angle;
    for (std::size_t k = 0; k < 2; ++k) {
      m.shin_flat[k] += w * g.shin_flat[k];
      m.shin_ground[k] += w * g.shin_ground[k];
    }
    m.distance += w * g.distance;
  }
  return m;
}

void print_summary(const std::vector<double>& returns, const std::vector<std::uint32_t>& lengths, bool json,
                   const std::vector<tpg::BipedalGait>& gaits) {
  const tpg::ReturnSummary s = tpg::summarize(returns);
  const auto falls = std::count_if(gaits.begin(), gaits.end(), [](const tpg::BipedalGait& g) { return g.fell; });
  if (json) {
    nlohmann::json j = {{"returns", returns}, {"lengths", lengths}, {"mean", s.mean}, {"std", s.std},
                        {"median", s.median}, {"min", s.min},       {"max", s.max}};
    if (!gaits.empty()) {
      nlohmann::json per = nlohmann::json::array();
      for (const tpg::BipedalGait& g : gaits) per.push_back(gait_json(g));
      j["gait"] = per;
      nlohmann::json mean = gait_json(mean_gait(gaits));
      mean.erase("fell");
      mean["falls"] = falls;
      j["gait_mean"] = mean;
    }
    std::cout << j.dump() << "\n";
    return;
  }
  fmt::print("episodes {}\nmean     {:.4f}\nmedian   {:.4f}\nsd       {:.4f}\nmin      {:.4f}\nmax      {:.4f}\n",
             returns.size(), s.mean, s.median, s.std, s.min, s.max);
  if (!gaits.empty())
    fmt::print("gait     {}; falls {} of {} (means over the episodes)\n", tpg::gait_text(mean_gait(gaits)), falls,
               gaits.size());
}

int play_agent(const tpg::AgentFile& f, std::uint32_t episodes, std::uint64_t seed, bool json,
               const std::string& memory_file, tpg::EvaluationBackend* backend) {
  // A memory agent plays every episode from a cold memory (tpg::EvalMemory).
  tpg::EvalMemory memory(f.config);
  if (!memory_file.empty()) {
    if (backend)
      throw std::invalid_argument(
          "--memory: not with --backend mpi (its episodes start from a cold memory); "
          "evaluate from a snapshot with the thread backend");
    if (!memory.layout())
      throw tpg::FileError(memory_file +
                           ": --memory given, but the agent has no indexed memory (memory_scope = \"off\")");
    // Chain 0 of the snapshot: every episode starts from it.
    memory.set_start(tpg::read_memory_snapshot(memory_file, memory.layout()->columns, memory.layout()->rows).at(0));
    if (!json) fmt::print("memory: every episode starts from chain 0 of {}\n", memory_file);
  }
  if (!f.config.curriculum.on()) {
    std::vector<double> returns;
    std::vector<std::uint32_t> lengths;
    std::vector<tpg::BipedalGait> gaits;
    play_episodes(f, f.config.env, episodes, seed, memory, returns, lengths, backend, &gaits);
    print_summary(returns, lengths, json, gaits);
    return 0;
  }
  // A multi-task agent (thesis 4.3) plays every task of its curriculum on the same seeds.
  nlohmann::json all = nlohmann::json::array();
  const auto& tasks = f.config.curriculum.tasks;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    std::vector<double> returns;
    std::vector<std::uint32_t> lengths;
    play_episodes(f, tasks[i], episodes, seed, memory, returns, lengths, backend);
    if (json) {
      const tpg::ReturnSummary s = tpg::summarize(returns);
      all.push_back({{"task", i},
                     {"env", tasks[i].id},
                     {"returns", returns},
                     {"lengths", lengths},
                     {"mean", s.mean},
                     {"std", s.std},
                     {"median", s.median},
                     {"min", s.min},
                     {"max", s.max}});
    } else {
      fmt::print("{}task {}: {}\n", i ? "\n" : "", i, env_text(tasks[i]));
      print_summary(returns, lengths, false);
    }
  }
  if (json) std::cout << nlohmann::json{{"tasks", all}}.dump() << "\n";
  return 0;
}

void apply_env_params(tpg::EnvSpec& spec, const std::vector<std::string>& env_params, const std::string& what) {
  for (const std::string& kv : env_params) {
    const std::string before = tpg::set_env_param(spec, kv);
    const std::string key = kv.substr(0, kv.find('='));
    std::string was = "was " + before;
    if (before.empty()) {
      // Not in the spec: the environment's default applied, which today's defaults may name.
      tpg::EnvSpec d = spec;
      d.params.erase(key);
      tpg::fill_env_param_defaults(d, false);
      const auto it = d.params.find(key);
      was = it != d.params.end() ? "the default was " + tpg::env_param_text(key, it->second)
                                 : "was the environment's default";
    }
    fmt::print(stderr, "tpg: {}: env parameter {} = {} (--env-param; {})\n", what, key,
               tpg::env_param_text(key, spec.params.at(key)), was);
  }
}

void add_backend_option(CLI::App& sub, std::string& backend) {
  sub.add_option("--backend", backend,
                 "Where episodes are played: thread (this machine) or mpi (under mpirun: rank 0 runs the command, "
                 "the other ranks play its episodes; results are the same)")
      ->check(CLI::IsMember({"thread", "mpi"}))
      ->capture_default_str();
}

void add_runs_and_out_options(CLI::App& sub, std::vector<std::string>& runs, const std::string& runs_help,
                              std::string& out, const std::string& out_help) {
  sub.add_option("runs", runs, runs_help)->required()->check(CLI::ExistingDirectory);
  sub.add_option("--out", out, out_help)->required()->check(output_path());
}

void add_count_option(CLI::App& sub, const std::string& name, std::uint32_t& count, const std::string& help) {
  sub.add_option(name, count, help)
      ->check(CLI::Range(1u, std::numeric_limits<std::uint32_t>::max()))
      ->capture_default_str();
}

void add_seed_option(CLI::App& sub, const std::string& name, std::uint64_t& seed, const std::string& help) {
  sub.add_option(name, seed, help)->check(integer_in(0, kMaxSeed))->capture_default_str();
}

void add_evaluation_options(CLI::App& sub, int& threads, std::string& backend) {
  sub.add_option("--threads", threads, "Evaluation threads (0 = all cores); results do not depend on it")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  add_backend_option(sub, backend);
}

void warn_fewer_than_top(const std::string& command, const tpg::RunFolder& f, std::uint32_t top,
                         const std::string& alone) {
  if (f.top_from_champion)
    fmt::print(stderr, "tpg {}: warning: {} has no top/ folder; {}\n", command, f.dir.string(), alone);
  else if (f.top.size() < top)
    fmt::print(stderr, "tpg {}: warning: {} has {} top agents, fewer than --top {}\n", command, f.dir.string(),
               f.top.size(), top);
}

int with_backend(const std::string& backend, int threads,
                 const std::function<int(std::unique_ptr<tpg::EvaluationBackend>)>& body) {
  if (backend != "mpi") return body(tpg::make_tbb_backend(threads));
  const tpg::mpi::World w = tpg::mpi::init();
  if (w.rank > 0) {
    try {
      tpg::mpi::serve(threads);
    } catch (const std::exception& e) {
      fmt::print(stderr, "tpg: error: MPI rank {}: {}\n", w.rank, e.what());
      tpg::mpi::abort(2);
    }
    tpg::mpi::finalize();
    return 0;
  }
  int rc = 0;
  try {
    rc = body(tpg::mpi::make_backend(threads));
  } catch (const std::exception& e) {
    // The workers may be waiting in the middle of a batch: end the whole job (files are written
    // atomically; resume from the last checkpoint).
    fmt::print(stderr, "tpg: error: {}\n", e.what());
    std::fflush(stderr);
    tpg::mpi::abort(2);
  }
  const tpg::mpi::Traffic& t = tpg::mpi::traffic();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);  // rank 0 sleeps while it waits: its CPU time is its own work
  const double cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                     1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  fmt::print(
      stderr,
      "mpi: {} ranks; {} work units of {} jobs; sent {:.2f} MB ({} agent encodings, {:.2f} MB; {} found cached), "
      "received {:.2f} MB; rank 0 CPU {:.2f} s\n",
      w.size, t.units, t.jobs, t.bytes_sent / 1e6, t.policies_sent, t.policy_bytes_sent / 1e6, t.policies_cached,
      t.bytes_received / 1e6, cpu);
  tpg::mpi::stop_workers();
  tpg::mpi::finalize();
  return rc;
}

}  // namespace tpg_app
