// Speed at the thesis's scale (issue 4 item 5, issue 15 item 3): real generations of a study config
// (BipedalWalker: N = 360, e = 5, 1600 frames; ViZDoom: Table 5.1's N = 120, e = 5 over the five
// tasks) through the Trainer, with the time split into Box2D's own b2World::Step (BipedalWalker) or
// the renderer with the packed observation (ViZDoom), the rest of the environment (step bookkeeping,
// lidar, reward, reset; ViZDoom's game tics), the agent (decisions; its indexed-memory writes shown
// apart), the rest of the evaluation (episode loop, backend, job set-up) and evolution (selection,
// mutation, files, the champion's traced episode).
//
// --resume DIR starts from a run folder's checkpoint (an evolved population) instead of a fresh one;
// the run folder is copied first, so it is left as it was.
//
//   bench_thesis_scale CONFIG [--generations 8] [--threads 1] [--sbb-mix] [--json FILE]
//   bench_thesis_scale - --resume RUN_DIR [--generations 25] [--threads 2] [--json FILE]
//
// --sbb-mix runs a TPGr+SBBr config with G_sbb = 2 and g_fail = 0, so SBBr generations whose agents
// start mid-episode (and pay for the champion's replays and their prefixes) alternate with TPGr ones.
// --full-frames renders every observation in full (tpg::set_sparse_observations(false)): what every
// generation cost before issue 34, for a before/after in one run; the runs' files are the same.
// --no-profile leaves the time split off: the clock reads of the split (per memory write, per pixel
// request) cost about a tenth of a ViZDoom generation, so the wall times to compare are taken
// without it; the split's columns are then 0.
// Not a Google Benchmark: each generation is one measurement, and generations differ by design.

#include <fmt/format.h>

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "tpg/eval/observed_inputs.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/config.hpp"
#include "tpg/util/step_profile.hpp"

namespace {

[[noreturn]] void usage(const std::string& why) {
  fmt::print(stderr,
             "bench_thesis_scale: {}\nusage: bench_thesis_scale CONFIG [--generations N] [--threads T] [--sbb-mix] "
             "[--full-frames] [--no-profile] [--json FILE] [--resume RUN_DIR]\n"
             "  (with --resume, CONFIG is '-': the run's own config)\n",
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
  bool sbb_mix = false, full_frames = false, profile = true;
  std::string resume;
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
    else if (a == "--full-frames")
      full_frames = true;
    else if (a == "--no-profile")
      profile = false;
    else if (a == "--json")
      json_path = next();
    else if (a == "--resume")
      resume = next();
    else
      usage("unknown option " + a);
  }
  if (!resume.empty() && config_path != "-") usage("with --resume RUN_DIR, CONFIG must be '-' (the run's own config is used)");
  if (!resume.empty() && sbb_mix) usage("--sbb-mix does not apply to --resume");
  tpg::RunConfig cfg = !resume.empty()
                           ? tpg::load_config(std::filesystem::path(resume) / "config.toml")
                           : tpg::load_config(config_path);
  if (sbb_mix) {
    if (cfg.evo.G_sbb == 0) usage("--sbb-mix needs a TPGr+SBBr config (G_sbb > 0)");
    cfg.evo.G_sbb = 2;
    cfg.evo.g_fail = 0;
  }
  cfg.checkpoint_every = 0;
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / fmt::format("tpg_bench_thesis_scale_{}", ::getpid());
  std::filesystem::remove_all(out);
  if (!resume.empty()) std::filesystem::copy(resume, out, std::filesystem::copy_options::recursive);

  tpg::step_profile::enabled = profile;
  tpg::set_sparse_observations(!full_frames);
  nlohmann::json rows = nlohmann::json::array();
  fmt::print("# {} N={} e={} frames={} threads={}{}{}{}\n", config_path, cfg.evo.N, cfg.evo.e, cfg.frames, threads,
             sbb_mix ? " (sbb-mix: G_sbb=2, g_fail=0)" : "", full_frames ? " (full frames)" : "",
             profile ? "" : " (no profile)");
  fmt::print(
      "gen  pop    phase  wall_s   cpu_s   eval_s  steps     cpu_us/step physics%  render%  env_rest%  agent%  "
      "memory%  loop%  evolution%  decisions  task\n");
  double sum_wall = 0, sum_cpu = 0;
  std::uint64_t sum_steps = 0;
  {
    std::unique_ptr<tpg::Trainer> tp = resume.empty() ? std::make_unique<tpg::Trainer>(cfg, out, static_cast<int>(threads))
                                                      : tpg::Trainer::resume(out, static_cast<int>(threads));
    tpg::Trainer& t = *tp;
    for (std::uint32_t g = 0; g < generations; ++g) {
      tpg::step_profile::reset();
      const tpg::GenerationStats st = t.run_generation();
      const tpg::step_profile::Totals& p = tpg::step_profile::totals();
      const double physics = p.physics_ns * 1e-9, render = p.render_ns * 1e-9, env = p.env_ns * 1e-9,
                   agent = p.agent_ns * 1e-9, memory = p.memory_ns * 1e-9, fill = p.fill_ns * 1e-9;
      const std::uint32_t task = t.current_task();
      // Shares of the generation's CPU time (all threads). Evolution is the single-threaded rest of the
      // generation outside the backend and the traced episodes; what physics, env, agent and evolution
      // do not cover is the episode loop, the backend and the threads' scheduling ("loop").
      const double evolution = std::max(0.0, st.wall_s - st.eval_wall_s - st.trace_wall_s);
      const double total = std::max(st.cpu_s, env + agent + evolution);
      const double loop = total - env - agent - evolution;
      const std::uint64_t steps = profile ? p.steps.load() : st.env_steps;
      fmt::print(
          "{:<4} {:<6} {:<6} {:<8.2f} {:<7.2f} {:<7.2f} {:<9} {:<11.2f} {:<9.1f} {:<8.1f} {:<10.1f} {:<7.1f} "
          "{:<8.1f} {:<6.1f} {:<11.1f} {:<10} {}\n",
          st.generation, st.sbb_row ? "sbbr" : "tpg", st.phase, st.wall_s, st.cpu_s, st.eval_wall_s, steps,
          // render%: the renderer inside env steps plus the pixels drawn on demand while deciding (fill,
          // part of the agent's time, which agent% leaves out).
          steps ? total / steps * 1e6 : 0.0, 100 * physics / total, 100 * (render + fill) / total,
          100 * (env - physics - render) / total, 100 * (agent - memory - fill) / total, 100 * memory / total,
          100 * loop / total, 100 * evolution / total, p.decisions.load(), task);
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
                      {"render_s", render},
                      {"memory_s", memory},
                      {"fill_s", fill},
                      {"task", task},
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
                                {"full_frames", full_frames}, {"e", cfg.evo.e},        {"frames", cfg.frames}, {"generations", rows}};
    std::ofstream(json_path) << doc.dump(1) << "\n";
  }
  return 0;
}
