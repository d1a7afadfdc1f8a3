// `tpg train`: a new run from a TOML config or a resumed one, with a progress line per generation.
#include "train.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "cli_common.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/version.hpp"

namespace tpg_app {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  if (g_stop.exchange(true)) std::_Exit(130);  // a second signal exits at once
}

std::string hms(double s) {
  const long t = static_cast<long>(s + 0.5);
  return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
}

}  // namespace

CLI::App* add_train_subcommand(CLI::App& app, TrainArgs& a) {
  auto* train = app.add_subcommand("train", "Evolve agents from a TOML config, or resume a run");
  train->add_option("config", a.config_path, "TOML run configuration")->check(CLI::ExistingFile);
  train->add_option("--resume", a.resume_dir, "Resume the run in this folder from its checkpoint")
      ->check(CLI::ExistingDirectory);
  train->add_option("--out", a.out, "Output folder (default runs/<config>-s<seed>)")->check(output_path());
  train->add_option("--threads", a.threads, "Evaluation threads (0 = all cores); results do not depend on it")
      ->check(integer_in(0, 1024));
  train->add_option("--seed", a.seed, "Override the config's seed")->check(integer_in(0, kMaxSeed));
  train->add_option("--generations", a.generations, "Override G (with --resume: run until this generation)")
      ->check(integer_in(1, kU32Max));
  add_backend_option(*train, a.backend);
  train->callback([&a] {
    if (a.config_path.empty() == a.resume_dir.empty())
      throw CLI::ValidationError("train", "give either CONFIG or --resume DIR");
    // A resumed run continues in DIR with the seed of DIR/config.toml: another seed or folder would
    // not continue it (docs/robustness.md), and both used to be ignored without a word.
    if (!a.resume_dir.empty() && a.seed)
      throw CLI::ValidationError("--seed", fmt::format("not with --resume: the run in {} keeps the seed of its "
                                                       "config.toml; expected --resume DIR without --seed",
                                                       a.resume_dir));
    if (!a.resume_dir.empty() && !a.out.empty())
      throw CLI::ValidationError("--out", fmt::format("not with --resume: a resumed run writes into its own folder "
                                                      "{}; expected --resume DIR without --out (copy the folder "
                                                      "first to continue a copy)",
                                                      a.resume_dir));
  });
  return train;
}

namespace {

int train_on(const TrainArgs& args, std::unique_ptr<tpg::EvaluationBackend> backend) {
  const std::optional<std::uint32_t>& generations = args.generations;
  std::unique_ptr<tpg::Trainer> trainer;
  if (!args.resume_dir.empty()) {
    trainer = tpg::Trainer::resume(args.resume_dir, args.threads);
    // Extending a resumed run changes only the stopping point, never the results so far.
    if (generations && *generations < trainer->generation())
      throw std::invalid_argument(
          fmt::format("--generations {} is below the checkpoint's generation {} in {}; expected "
                      "at least {}",
                      *generations, trainer->generation(), args.resume_dir, trainer->generation()));
    if (generations) trainer->set_total_generations(*generations);
  } else {
    tpg::RunConfig cfg = tpg::load_config(args.config_path);
    if (args.seed) cfg.seed = *args.seed;
    if (generations) cfg.evo.G = *generations;
    std::string out = args.out;
    if (out.empty())
      out = "runs/" + std::filesystem::path(args.config_path).stem().string() + "-s" + std::to_string(cfg.seed);
    // --out CONFIG_DIR would write the resolved config over the config being read.
    if (same_file((std::filesystem::path(out) / "config.toml").string(), args.config_path))
      throw std::invalid_argument(
          fmt::format("--out: '{}' holds the config file {}, which the run would replace "
                      "with its resolved config.toml; expected another folder",
                      out, args.config_path));
    trainer = std::make_unique<tpg::Trainer>(cfg, out, args.threads);
  }
  trainer->set_backend(std::move(backend));
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool tty = ::isatty(fileno(stderr));
  const auto start = std::chrono::steady_clock::now();
  const std::uint32_t first = trainer->generation(), total = trainer->config().evo.G;
  const tpg::CurriculumConfig& cur = trainer->config().curriculum;
  std::string on = trainer->config().env.id;
  if (cur.on()) {
    on = fmt::format("a curriculum of {} tasks (tau {}, R {}):", cur.tasks.size(), cur.tau, cur.R);
    for (std::size_t i = 0; i < cur.tasks.size(); ++i) on += fmt::format(" [{}] {}", i, env_text(cur.tasks[i]));
  }
  fmt::print(stderr, "tpg {}: training {} ({} {}) on {} into {}, generations {}..{}\n", tpg::code_version(),
             tpg::to_string(trainer->config().algorithm), tpg::to_string(trainer->config().action),
             tpg::to_string(trainer->config().profile), on, trainer->out_dir().string(), first, total);
  if (trainer->config().saving.max_env_steps != 0)
    fmt::print(stderr, "tpg: a budget of {} environment steps ends the run (max_env_steps; G = {} is a ceiling)\n",
               trainer->config().saving.max_env_steps, total);
  const std::uint64_t budget = trainer->config().saving.max_env_steps, steps0 = trainer->env_steps();
  trainer->run(&g_stop, [&](const tpg::GenerationStats& s) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double done = s.generation + 1 - first;
    double eta = el / done * (total - s.generation - 1);
    double fraction = (s.generation + 1) / static_cast<double>(total);
    // With a step budget the run usually ends there, long before G: estimate from the steps.
    std::string steps;
    if (budget != 0) {
      const std::uint64_t now = trainer->env_steps();
      steps = budget >= 100000 ? fmt::format("  steps {:.2f}/{:.2f}M", now / 1e6, budget / 1e6)
                               : fmt::format("  steps {}/{}", now, budget);
      if (now > steps0) eta = std::min(eta, el / static_cast<double>(now - steps0) *
                                                static_cast<double>(budget > now ? budget - now : 0));
      fraction = std::max(fraction, std::min(1.0, now / static_cast<double>(budget)));
    }
    // SBBr rows (TPGr+SBBr) show the phase and its sub-population's best instead of the TPG mean.
    const std::string what =
        s.sbb_row ? fmt::format("SBBr phase {} gen {:>3}  phase best {:>9.3f}", s.phase, s.phase_generation, s.sbb_best)
        : cur.on()
            // A curriculum: fitness is eq. 4.3's; the game scores are those of the task in play.
            ? fmt::format("mean {:>7.3f}  task {} score best {:>9.3f} mean {:>9.3f}", s.fit_mean, s.task, s.task_best,
                          s.task_mean)
            : fmt::format("mean {:>10.3f}  champ {:>9.3f}", s.fit_mean, s.champ_mean);
    // With a step budget G is only a ceiling: the generation is shown without it (the steps count down).
    const std::string gen = budget != 0 ? fmt::format("gen {:>5}", s.generation + 1)
                                        : fmt::format("gen {:>5}/{}", s.generation + 1, total);
    const std::string line =
        fmt::format("{}  best {:>10.3f}  {}  roots {:>4}  teams {:>5}{}  {:.2f}s/gen  ETA {}", gen, s.best_ever, what,
                    s.roots, s.teams, steps, s.wall_s, hms(eta));
    if (tty) {
      const int width = 30;
      const int filled = static_cast<int>(width * fraction);
      fmt::print(stderr, "\r[{}{}] {}", std::string(filled, '#'), std::string(width - filled, '.'), line);
    } else {
      fmt::print(stderr, "{}\n", line);
    }
    if (s.restarted)
      fmt::print(stderr, "{}population restarted after generation {}: best {:.3f} below restart_below = {} after "
                 "restart_steps = {} steps\n", tty ? "\n" : "", s.generation, s.best_ever,
                 trainer->config().restart.restart_below, trainer->config().restart.restart_steps);
  });
  if (tty) fmt::print(stderr, "\n");
  if (!g_stop && budget != 0 && trainer->generation() < total)
    fmt::print(stderr, "step budget spent: {} of max_env_steps = {} environment steps after generation {} of {}\n",
               trainer->env_steps(), budget, trainer->generation(), total);
  if (g_stop)
    fmt::print(stderr, "stopped by signal; checkpoint written, resume with: tpg train --resume {}\n",
               trainer->out_dir().string());
  const std::filesystem::path champion = trainer->out_dir() / "champion.json";
  // During the first SBBr phase of TPGr+SBBr no TPG generation has run yet, so there is no champion.
  if (std::filesystem::exists(champion))
    fmt::print(stderr, "champion: {}\n", champion.string());
  else
    fmt::print(stderr, "no champion yet (no TPG generation has run; the SBBr phase's population is in {})\n",
               (trainer->out_dir() / "checkpoint.json").string());
  return g_stop ? 130 : 0;
}

}  // namespace

int cmd_train(const TrainArgs& args) {
  return with_backend(args.backend, args.threads,
                      [&](std::unique_ptr<tpg::EvaluationBackend> b) { return train_on(args, std::move(b)); });
}

}  // namespace tpg_app
