// `tpg inspect`: teams, learners and instructions reachable and executed on a traced episode; DOT output.
#include "inspect.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <stdexcept>

#include "cli_common.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/observed_inputs.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/graph/complexity.hpp"
#include "tpg/graph/dot.hpp"
#include "tpg/io/files.hpp"

namespace tpg_app {

CLI::App* add_inspect_subcommand(CLI::App& app, InspectArgs& a) {
  auto* inspect = app.add_subcommand("inspect", "Complexity of a champion and a Graphviz drawing");
  inspect->add_option("champion", a.champion, "champion.json")->required()->check(CLI::ExistingFile);
  inspect->add_option("--dot", a.dot, "Write a Graphviz DOT file")->check(output_path());
  inspect->add_option("--seed", a.seed, "Seed of the traced episode")->check(integer_in(0, kMaxSeed))->capture_default_str();
  return inspect;
}

int cmd_inspect(const InspectArgs& args) {
  const std::string& path = args.champion;
  const std::uint64_t seed = args.seed;
  if (same_file(args.dot, path))
    throw std::invalid_argument(
        fmt::format("--dot: '{}' is the agent file being inspected ({}); expected another "
                    "file for the DOT drawing",
                    args.dot, path));
  const tpg::AgentFile f = tpg::read_agent_file(path);
  const tpg::Policy p = tpg::agent_policy(f.graph, f.root, f.config);
  tpg::RecordingTracer tr;
  tpg::EvalJob job;
  job.env = f.config.env;
  job.seed = seed;
  job.max_steps = f.config.frames;
  const tpg::EvalResult r = tpg::make_runner(f.config.env)->run_traced(p, job, tr);
  const tpg::Complexity c = tpg::complexity(f.graph, p, tr);
  fmt::print("agent       {} ({} {}), env {}, generation {}, code {}\n", path, tpg::to_string(f.config.algorithm),
             tpg::to_string(f.config.action), f.config.env.id, f.generation, f.code_version);
  const tpg::Team& root = f.graph.team(f.root);
  if (root.fitness) fmt::print("training    fitness {:.4f} over {} episodes\n", *root.fitness, root.episodes.size());
  fmt::print("traced      seed {}{}: return {:.4f}, {} steps, {} decisions\n", seed,
             f.config.curriculum.on() ? fmt::format(", task 0 ({})", f.config.env.id) : std::string(), r.episode_return,
             r.length, tr.decisions());
  fmt::print("teams       {}\nlearners    reachable {}, bidding {}, winning {}\n", c.teams, c.learners,
             c.learners_bidding, c.learners_winning);
  fmt::print("instructions          all   effective\n  reachable    {:>9} {:>11}\n  executed     {:>9} {:>11}\n",
             c.inst_reach_all, c.inst_reach_eff, c.inst_exec_all, c.inst_exec_eff);
  fmt::print("  bid / action (reachable, all): {} / {}\n", c.bid_inst_all, c.act_inst_all);
  // A curriculum champion (thesis 4.3): the traced episode above is on its first task; each of the
  // others is traced on the same seed too, with what it executes there.
  const auto& tasks = f.config.curriculum.tasks;
  for (std::size_t t = 1; t < tasks.size(); ++t) {
    tpg::RecordingTracer tt;
    tpg::EvalJob tj = job;
    tj.env = tasks[t];
    const tpg::EvalResult rt = tpg::make_runner(tasks[t])->run_traced(p, tj, tt);
    const tpg::Complexity ct = tpg::complexity(f.graph, p, tt);
    fmt::print("task {}      {}: return {:.4f}, {} steps, {} decisions; executed {} instructions ({} effective), "
               "learners bidding {}, winning {}\n",
               t, tasks[t].id, rt.episode_return, rt.length, tt.decisions(), ct.inst_exec_all, ct.inst_exec_eff,
               ct.learners_bidding, ct.learners_winning);
  }
  // What sparse observations render for this agent (ViZDoom: its pixels; issue 34).
  std::vector<std::uint32_t> inputs;
  tpg::append_observed_inputs(p, inputs);
  tpg::sort_distinct(inputs);
  fmt::print("inputs      reads {} of the {} observation entries\n", inputs.size(),
             tpg::env_info(f.config.env).observation.dim);
  if (!args.dot.empty()) {
    const std::string s = tpg::policy_dot(f.graph, p, tr);
    tpg::write_file_atomic(args.dot, s);
    fmt::print("dot         {}\n", args.dot);
  }
  return 0;
}

}  // namespace tpg_app
