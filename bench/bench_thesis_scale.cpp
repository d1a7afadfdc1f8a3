// Speed at the thesis's scale (issue 4 item 5): real generations of a BipedalWalker study config
// (N = 360, e = 5, 1600 frames) through the Trainer, with the time split into Box2D's own
// b2World::Step, the rest of the environment (step bookkeeping, lidar, reward, reset with its fresh
// world), the agent (decisions), the rest of the evaluation (episode loop, backend, job set-up) and
// evolution (selection, mutation, files, the champion's traced episode).
//
//   bench_thesis_scale CONFIG [--generations 8] [--threads 1] [--sbb-mix] [--json FILE]
//
// --sbb-mix runs a TPGr+SBBr config with G_sbb = 2 and g_fail = 0, so SBBr generations whose agents
// start mid-episode (and pay for the champion's replays and their prefixes) alternate with TPGr ones.
// Not a Google Benchmark: each generation is one measurement, and generations differ by design.

#include <fmt/format.h>

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tpg/evolve/trainer.hpp"
#include "tpg/io/config.hpp"
#include "tpg/util/step_profile.hpp"

namespace {

[[noreturn]] void usage(const std::string& why) {
  fmt::print(stderr,
             "bench_thesis_scale: {}\nusage: bench_thesis_scale CONFIG [--generations N] [--threads T] [--sbb-mix] "
             "[--json FILE]\n",
             why);
  std::exit(2);
}

std::uint32_t parse_u32(const std::string& flag, const char* v) {
  char* end = nullptr;
  const unsigned long x = std::strtoul(v, &end, 10);
  if (!v[0] || *end || x > 1000000) usage(fmt::format("{} expects a non-negative integer, got '{}'", flag, v));
  return static_cast<std::uint32_t>(x);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) usage("missing CONFIG");
  std::string config_path = argv[1], json_path;
  std::uint32_t generations = 8, threads = 1;
  bool sbb_mix = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--generations")
      generations = parse_u32(a, next());
    else if (a == "--threads")
      threads = parse_u32(a, next());
    else if (a == "--sbb-mix")
      sbb_mix = true;
    else if (a == "--json")
      json_path = next();
    else
      usage("unknown option " + a);
  }
  tpg::RunConfig cfg = tpg::load_config(config_path);
  if (sbb_mix) {
    if (cfg.evo.G_sbb == 0) usage("--sbb-mix needs a TPGr+SBBr config (G_sbb > 0)");
    cfg.evo.G_sbb = 2;
    cfg.evo.g_fail = 0;
  }
  cfg.checkpoint_every = 0;
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / fmt::format("tpg_bench_thesis_scale_{}", ::getpid());
  std::filesystem::remove_all(out);

  tpg::step_profile::enabled = true;
  nlohmann::json rows = nlohmann::json::array();
  fmt::print("# {} N={} e={} frames={} threads={}{}\n", config_path, cfg.evo.N, cfg.evo.e, cfg.frames, threads,
             sbb_mix ? " (sbb-mix: G_sbb=2, g_fail=0)" : "");
  fmt::print(
      "gen  pop    phase  wall_s   cpu_s   eval_s  steps     cpu_us/step physics%  env_rest%  agent%  loop%  "
      "evolution%  decisions\n");
  double sum_wall = 0, sum_cpu = 0;
  std::uint64_t sum_steps = 0;
  {
    tpg::Trainer t(cfg, out, static_cast<int>(threads));
    for (std::uint32_t g = 0; g < generations; ++g) {
      tpg::step_profile::reset();
      const tpg::GenerationStats st = t.run_generation();
      const tpg::step_profile::Totals& p = tpg::step_profile::totals();
      const double physics = p.physics_ns * 1e-9, env = p.env_ns * 1e-9, agent = p.agent_ns * 1e-9;
      // Shares of the generation's CPU time (all threads). Evolution is the single-threaded rest of the
      // generation outside the backend and the traced episodes; what physics, env, agent and evolution
      // do not cover is the episode loop, the backend and the threads' scheduling ("loop").
      const double evolution = std::max(0.0, st.wall_s - st.eval_wall_s - st.trace_wall_s);
      const double total = std::max(st.cpu_s, env + agent + evolution);
      const double loop = total - env - agent - evolution;
      const std::uint64_t steps = p.steps;
      fmt::print(
          "{:<4} {:<6} {:<6} {:<8.2f} {:<7.2f} {:<7.2f} {:<9} {:<8.2f} {:<9.1f} {:<10.1f} {:<7.1f} {:<6.1f} "
          "{:<11.1f} {}\n",
          st.generation, st.sbb_row ? "sbbr" : "tpg", st.phase, st.wall_s, st.cpu_s, st.eval_wall_s, steps,
          steps ? total / steps * 1e6 : 0.0, 100 * physics / total, 100 * (env - physics) / total, 100 * agent / total,
          100 * loop / total, 100 * evolution / total, p.decisions.load());
      rows.push_back({{"generation", st.generation},
                      {"population", st.sbb_row ? "sbbr" : "tpg"},
                      {"phase", st.phase},
                      {"phase_generation", st.phase_generation},
                      {"wall_s", st.wall_s},
                      {"cpu_s", st.cpu_s},
                      {"eval_wall_s", st.eval_wall_s},
                      {"trace_wall_s", st.trace_wall_s},
                      {"steps", steps},
                      {"decisions", p.decisions.load()},
                      {"episodes", p.episodes.load()},
                      {"physics_s", physics},
                      {"env_s", env},
                      {"agent_s", agent},
                      {"loop_s", loop},
                      {"evolution_s", evolution}});
      sum_wall += st.wall_s;
      sum_cpu += st.cpu_s;
      sum_steps += steps;
    }
  }
  fmt::print("# total: {:.2f} s wall, {:.2f} s CPU, {} env steps, {:.0f} env steps/s, {:.2f} us CPU per step\n",
             sum_wall, sum_cpu, sum_steps, sum_steps / sum_wall, sum_cpu / sum_steps * 1e6);
  std::filesystem::remove_all(out);
  if (!json_path.empty()) {
    const nlohmann::json doc = {{"config", config_path}, {"threads", threads},   {"sbb_mix", sbb_mix}, {"N", cfg.evo.N},
                                {"e", cfg.evo.e},        {"frames", cfg.frames}, {"generations", rows}};
    std::ofstream(json_path) << doc.dump(1) << "\n";
  }
  return 0;
}
