#include "bipedal_fidelity.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "tpg/envs/bipedal/bipedal_replay.hpp"
#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/eval/backend.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/io/files.hpp"

namespace tpg_app {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string step_text(std::uint32_t step, std::uint32_t steps) {
  return step ? std::to_string(step) : fmt::format(">{}", steps);
}

// The physics an env spec asks for, as configs write it.
std::string physics_of(const tpg::EnvSpec& spec) {
  const auto it = spec.params.find("physics");
  return it == spec.params.end() ? "2.3 (default)" : tpg::env_param_text("physics", it->second);
}

}  // namespace

std::pair<CLI::App*, CLI::App*> add_bipedal_fidelity_subcommands(CLI::App& app, BipedalFidelityArgs& args) {
  auto* replay = app.add_subcommand(
      "bipedal-replay",
      "Replay the champion episodes recorded in the original BipedalWalker-v3 open loop and report where the "
      "port's hull and joints leave the recording");
  replay->add_option("--data", args.data, "Replay data (scripts/make_bipedal_replay_data.py)")
      ->required()
      ->check(CLI::ExistingFile);
  replay->add_option("--env-param", args.env_params, "KEY=VALUE for the port, e.g. physics=2.4.1 (default 2.3)");
  replay->add_option("--run", args.run, "With --trace: the recorded run, e.g. gp_seed2");
  replay->add_option("--seed", args.seed, "With --trace: the episode's seed")->check(integer_in(0, kMaxSeed));
  replay->add_flag("--trace", args.trace, "Print one episode step by step (port - original)");

  auto* champions = app.add_subcommand(
      "bipedal-champions",
      "The shared BipedalWalker champions' returns in the port beside the original's (seeds 0..2, and the "
      "means over seeds 0..N-1 beside the recorded ones)");
  champions->add_option("--agents", args.agents, "Folder with the champion files and index.json")
      ->required()
      ->check(CLI::ExistingDirectory);
  champions->add_option("--data", args.data, "Replay data, for the original's returns on seeds 0..2")
      ->required()
      ->check(CLI::ExistingFile);
  champions->add_option("--env-param", args.env_params,
                        "KEY=VALUE overriding the champions' recorded env parameters, e.g. physics=2.3");
  champions->add_option("--episodes", args.episodes, "Seeds 0..N-1 for the means (the recorded ones use 100)")
      ->check(integer_in(1, kU32Max));
  champions->add_option("--threads", args.threads, "Evaluation threads")->check(CLI::Range(1, 1024));
  return {replay, champions};
}

int cmd_bipedal_replay(const BipedalFidelityArgs& args) {
  const tpg::BipedalTraces traces = tpg::read_bipedal_traces(args.data);
  tpg::EnvSpec spec{tpg::BipedalWalker::kId, {}};
  for (const std::string& kv : args.env_params) tpg::set_env_param(spec, kv);
  fmt::print("# open-loop replay of {} recorded episodes, port physics {}\n", traces.episodes.size(), physics_of(spec));
  const std::size_t n = traces.internal_names.size();
  if (args.trace) {
    for (const tpg::BipedalTraceEpisode& e : traces.episodes) {
      if (e.run != args.run || e.seed != args.seed) continue;
      std::string head = "step    drift";
      for (std::size_t k = 0; k < n; ++k) head += fmt::format(" {:>11}", traces.internal_names[k]);
      fmt::print("{}  contacts port/original\n", head);
      std::vector<double> obs(tpg::BipedalWalkerBase::kObsDim);
      tpg::replay_open_loop(
          traces, e, spec.params, 0xFFFFFFFFu,
          [&](std::uint32_t step, const tpg::BipedalWalkerBase& env, std::span<const float> rec) {
            const tpg::BipedalBodyState h = env.body_state(0);
            std::string line = fmt::format("{:>4} {:>8.5f}", step, std::hypot(h.x - rec[0], h.y - rec[1]));
            for (std::size_t k = 0; k < n; ++k) {
              const std::string& q = traces.internal_names[k];
              double v = q == "hull_x" ? h.x : q == "hull_y" ? h.y : q == "hull_angle" ? h.angle : 0.0;
              static const char* const kJ[] = {"hip0", "knee0", "hip1", "knee1"};
              for (std::size_t j = 0; j < 4; ++j) {
                if (q == std::string(kJ[j]) + "_angle") v = env.joint_state(j)[0];
                if (q == std::string(kJ[j]) + "_speed") v = env.joint_state(j)[1];
              }
              line += fmt::format(" {:>+11.6f}", v - rec[k]);
            }
            const tpg::BipedalScene sc = env.scene();
            fmt::print("{}  {}{}/{}{}\n", line, int(sc.ground_contact[0]), int(sc.ground_contact[1]),
                       e.contacts[step - 1] & 1, (e.contacts[step - 1] >> 1) & 1);
          });
      return 0;
    }
    throw std::invalid_argument(fmt::format("no recorded episode {} seed {} in {}", args.run, args.seed, args.data));
  }
  fmt::print("{:<16} {:>4} {:>5} {:>6} {:>6} {:>5} {:<12} {:>9}  {:<31} {:<31} {:>7}\n", "run", "seed", "steps", "1cm",
             "10cm", "div", "quantity", "port-orig", "joints at div: port", "original", "contact");
  std::vector<double> s1, s10;
  for (const tpg::BipedalTraceEpisode& e : traces.episodes) {
    const tpg::BipedalReplayDrift d = tpg::replay_open_loop(traces, e, spec.params);
    const auto joints = [](const std::array<double, 4>& a) {
      return fmt::format("{:+.3f} {:+.3f} {:+.3f} {:+.3f}", a[0], a[1], a[2], a[3]);
    };
    fmt::print("{:<16} {:>4} {:>5} {:>6} {:>6} {:>5} {:<12} {:>+9.5f}  {:<31} {:<31} {:>7}\n", e.run, e.seed, d.steps,
               step_text(d.first_1cm, d.steps), step_text(d.first_10cm, d.steps),
               step_text(d.first_divergence, d.steps), d.quantity, d.difference, joints(d.port_joint_angles),
               joints(d.original_joint_angles), step_text(d.first_contact_mismatch, d.steps));
    s1.push_back(d.first_1cm ? d.first_1cm : d.steps + 1);
    s10.push_back(d.first_10cm ? d.first_10cm : d.steps + 1);
  }
  double m1 = 0, m10 = 0;
  for (double v : s1) m1 += v / s1.size();
  for (double v : s10) m10 += v / s10.size();
  fmt::print("# hull first off by 1 cm: median step {}, mean {:.1f}; by 10 cm: median {}, mean {:.1f}\n", median(s1),
             m1, median(s10), m10);
  return 0;
}

int cmd_bipedal_champions(const BipedalFidelityArgs& args) {
  namespace fs = std::filesystem;
  const tpg::BipedalTraces traces = tpg::read_bipedal_traces(args.data);
  const fs::path dir(args.agents);
  std::ifstream in(dir / "index.json");
  if (!in) throw std::invalid_argument("cannot read " + (dir / "index.json").string());
  const nlohmann::json index = nlohmann::json::parse(in);
  auto backend = tpg::make_tbb_backend(args.threads);
  fmt::print("{:<16} {:<8} {:>25} {:>25} {:>9} {:>9} {:>9} {:>7} {:>9} {:>8}\n", "champion", "physics",
             "port seeds 0,1,2", "original seeds 0,1,2", "port mean", "port se", "orig mean", "ratio", "tolerance",
             "within");
  std::vector<double> ratios;
  int within = 0, count = 0;
  for (const auto& [name, a] : index.at("agents").items()) {
    tpg::AgentFile f = tpg::read_agent_file(dir.parent_path() / a.at("file").get<std::string>());
    for (const std::string& kv : args.env_params) tpg::set_env_param(f.config.env, kv);
    const tpg::Policy p = tpg::agent_policy(f.graph, f.root, f.config);
    std::vector<tpg::EvalJob> jobs;
    for (std::uint32_t s = 0; s < std::max<std::uint32_t>(args.episodes, 3); ++s) {
      tpg::EvalJob j;
      j.job_id = s;
      j.env = f.config.env;
      j.seed = s;
      j.max_steps = f.config.frames;
      jobs.push_back(j);
    }
    std::vector<tpg::EvalResult> res(jobs.size());
    backend->evaluate(std::span<const tpg::Policy>(&p, 1), jobs, res);
    std::vector<double> returns;
    for (std::uint32_t s = 0; s < args.episodes; ++s) returns.push_back(res[s].episode_return);
    const tpg::ReturnSummary sum = tpg::summarize(returns);
    const double se = sum.std / std::sqrt(static_cast<double>(returns.size()));
    std::string port3, orig3;
    for (std::uint64_t s = 0; s < 3; ++s) {
      port3 += fmt::format(" {:>7.1f}", res[s].episode_return);
      for (const tpg::BipedalTraceEpisode& e : traces.episodes)
        if (e.run == name && e.seed == s) orig3 += fmt::format(" {:>7.1f}", e.episode_return);
    }
    const nlohmann::json& means = a.at("mean_return_seeds_0_99");
    const double orig = means.at("original").get<double>();
    // The combined standard error: with the original's (`original_se`) where the index records it,
    // otherwise sqrt(2) x the port's.
    const double orig_se = means.contains("original_se") ? means.at("original_se").get<double>() : se;
    const double tol = std::max({10.0, 0.1 * std::fabs(orig), 2.0 * std::sqrt(se * se + orig_se * orig_se)});
    const bool ok = std::fabs(sum.mean - orig) <= tol;
    within += ok;
    ++count;
    ratios.push_back(orig / sum.mean);
    fmt::print("{:<16} {:<8} {:>25} {:>25} {:>9.2f} {:>9.2f} {:>9.2f} {:>7.2f} {:>9.1f} {:>8}\n", name,
               physics_of(f.config.env), port3, orig3, sum.mean, se, orig, orig / sum.mean, tol, ok ? "yes" : "no");
  }
  fmt::print(
      "# median ratio original/port {:.3f} (target >= 0.9); {} of {} means within max(10, 10 %, 2 combined SE)\n",
      median(ratios), within, count);
  return 0;
}

}  // namespace tpg_app
