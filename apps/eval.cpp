// `tpg eval`: a champion's returns on a range of seeds, with recorded env parameters optionally overridden.
#include "eval.hpp"

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "tpg/io/files.hpp"

namespace tpg_app {

CLI::App* add_eval_subcommand(CLI::App& app, EvalArgs& a) {
  auto* eval = app.add_subcommand("eval", "Play a champion file on seeds S..S+N-1");
  eval->add_option("champion", a.champion, "champion.json (self-describing)")->required()->check(CLI::ExistingFile);
  eval->add_option("--episodes", a.episodes, "Number of episodes")->check(integer_in(1, kU32Max))->capture_default_str();
  eval->add_option("--seed", a.seed, "First Gymnasium seed")->check(integer_in(0, kMaxSeed))->capture_default_str();
  eval->add_flag("--json", a.json, "One JSON object: returns, lengths, mean, std, median, min, max");
  eval->add_option("--memory", a.memory_file,
                   "A memory agent: start every episode from chain 0 of this memory.json (default: a cold memory)")
      ->check(CLI::ExistingFile);
  eval->add_option("--env-param", a.env_params,
                   "KEY=VALUE overriding a recorded env parameter, e.g. physics=2.3 (BipedalWalker); repeatable");
  add_backend_option(*eval, a.backend);
  return eval;
}

int cmd_eval(const EvalArgs& args) {
  auto play = [&](tpg::EvaluationBackend* backend) {
    tpg::AgentFile f = tpg::read_agent_file(args.champion);
    if (f.config.curriculum.on()) {
      for (tpg::EnvSpec& t : f.config.curriculum.tasks)
        apply_env_params(t, args.env_params, args.champion + " (" + t.id + ")");
      f.config.env = f.config.curriculum.tasks.front();
    } else {
      apply_env_params(f.config.env, args.env_params, args.champion);
    }
    return play_agent(f, args.episodes, args.seed, args.json, args.memory_file, backend);
  };
  // The thread backend keeps the serial loop (the same returns; --memory start snapshots need it).
  if (args.backend == "thread") return play(nullptr);
  return with_backend(args.backend, 0, [&](std::unique_ptr<tpg::EvaluationBackend> b) { return play(b.get()); });
}

}  // namespace tpg_app
