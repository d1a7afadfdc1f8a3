#include "generalize.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include <filesystem>
#include <limits>
#include "cli_common.hpp"

#include "tpg/analysis/run_analysis.hpp"
#include "tpg/io/files.hpp"

namespace tpg_app {

CLI::App* add_generalize_subcommand(CLI::App& app, GeneralizeArgs& a) {
  auto* sub = app.add_subcommand(
      "generalize",
      "Multi-task generalization (thesis 5.5.2): each curriculum run's top agents play every task on the same "
      "held-out seeds; their scores normalised per task (eq. 5.2) and summed over every combination of 3..T tasks "
      "(eq. 5.3), pooled and per seed; Table 5.2's Wilcoxon tests: scripts/vizdoom_report.py");
  add_runs_and_out_options(*sub, a.runs, "Curriculum run folders written by `tpg train`", a.out,
                           "Output folder (scores.csv, returns.csv, generalization.json, table.csv)");
  add_count_option(*sub, "--episodes", a.options.episodes, "Initialisations per task (thesis: 50)");
  add_seed_option(*sub, "--seed", a.options.seed, "First held-out seed: every agent plays seeds SEED.. on every task");
  add_count_option(*sub, "--top", a.options.top, "Agents per run: top/agent_1.json .. agent_K.json (thesis: 20)");
  sub->add_option("--memory", a.memory,
                  "A memory run's held-out episodes start from a cold memory (cold) or from the population memory "
                  "training left, chain 0 of RUN/memory.json (trained); each episode from its own copy")
      ->check(CLI::IsMember({"cold", "trained"}))
      ->capture_default_str();
  sub->add_option("--candidates", a.candidates,
                  "Each run's candidates: RUN/top/ as training ranked it (top: eq. 4.3 over the last R windows), or "
                  "the final population of RUN/checkpoint.json scored on every task and ranked by the sum of eq. 4.2 "
                  "over all T tasks (every-task; ranking.csv)")
      ->check(CLI::IsMember({"top", "every-task"}))
      ->capture_default_str();
  sub->add_option("--rank-episodes", a.options.rank_episodes,
                  "With --candidates every-task: episodes per task and root on the ranking seeds 2^31.. (0 = the "
                  "run's e)")
      ->check(CLI::Range(0u, 1000u))
      ->capture_default_str();
  add_evaluation_options(*sub, a.options.threads, a.backend);
  return sub;
}

// Runs assessed together must play the same tasks. ViZDoom's atomic_actions is left out of the
// comparison: it says how a TPGd agent's atomic action maps to buttons (docs/vizdoom.md), not what
// the task is, and TPGr agents, whose action programs press the buttons, have none; so TPGd over
// every combination of buttons and TPGr are compared as the fixed protocol of issue 35 asks. Each
// run's agents still play under their own run's parameters.
static bool same_tasks(std::vector<tpg::EnvSpec> a, std::vector<tpg::EnvSpec> b) {
  for (auto* tasks : {&a, &b})
    for (tpg::EnvSpec& t : *tasks) t.params.erase("atomic_actions");
  return a == b;
}

int cmd_generalize(const GeneralizeArgs& args) {
  // Under MPI only rank 0 reads the runs; the other ranks go straight to playing units.
  return with_backend(args.backend, args.options.threads, [&](std::unique_ptr<tpg::EvaluationBackend> backend) {
    namespace fs = std::filesystem;
    tpg::GeneralizationOptions options = args.options;
    options.memory = args.memory == "trained" ? tpg::HeldOutMemory::kTrained : tpg::HeldOutMemory::kCold;
    options.candidates = args.candidates == "every-task" ? tpg::Candidates::kEveryTask : tpg::Candidates::kTop;
    tpg::validate(options);
    std::vector<fs::path> dirs(args.runs.begin(), args.runs.end());
    const std::vector<std::string> names = tpg::unique_run_names(dirs);
    // Read and check every folder first, so a bad one fails before hours of evaluation.
    std::vector<tpg::RunFolder> folders;
    for (const fs::path& d : dirs) {
      // The study's committed runs keep their agents packed (scripts/vizdoom_agents.sh).
      if (!fs::exists(d / "top") && !fs::exists(d / "champion.json") && fs::exists(d / "agents.tar.xz"))
        throw tpg::FileError(
            fmt::format("{}: the agents are packed in agents.tar.xz; unpack them first "
                        "(scripts/vizdoom_agents.sh unpack {})",
                        d.string(), d.string()));
      folders.push_back(tpg::read_run_folder(d, args.options.top));
      const tpg::RunFolder& f = folders.back();
      if (options.candidates == tpg::Candidates::kEveryTask && !fs::exists(d / "checkpoint.json"))
        throw tpg::FileError(fmt::format("{}: not found; --candidates every-task ranks the final population, which "
                                         "the run's checkpoint holds",
                                         (d / "checkpoint.json").string()));
      if (!f.config.curriculum.on())
        throw tpg::FileError(
            fmt::format("{}: a single-task run (env '{}'); `tpg generalize` needs curriculum runs "
                        "([[tasks]]); use `tpg analyze` for a single-task run",
                        d.string(), f.config.env.id));
      if (!same_tasks(f.config.curriculum.tasks, folders.front().config.curriculum.tasks))
        throw tpg::FileError(
            fmt::format("{}: its tasks differ from those of {}; runs assessed together must share "
                        "their curriculum",
                        d.string(), dirs.front().string()));
    }
    const fs::path out = args.out;
    fs::create_directories(out);
    std::vector<tpg::RunGeneralization> runs;
    for (std::size_t i = 0; i < folders.size(); ++i) {
      const tpg::RunFolder& f = folders[i];
      if (options.candidates == tpg::Candidates::kTop)
        warn_fewer_than_top("generalize", f, args.options.top, "assessing champion.json alone");
      fmt::print(stderr, "generalizing {} ({} generations, {} agents x {} tasks x {} episodes) ...\n", f.dir.string(),
                 f.generations(), std::min<std::size_t>(f.top.size(), args.options.top),
                 f.config.curriculum.tasks.size(), args.options.episodes);
      runs.push_back(tpg::generalize_run(f, names[i], options, *backend));
      const tpg::RunGeneralization& r = runs.back();
      for (std::size_t g = 0; g < r.tasks.size(); ++g) {
        double best = -std::numeric_limits<double>::infinity(), sum = 0;
        for (const tpg::AgentGeneralization& a : r.agents) {
          best = std::max(best, a.summary[g].mean);
          sum += a.summary[g].mean;
        }
        fmt::print(stderr, "  task {} {:<26} agents' mean {:9.3f}  best agent {:9.3f}\n", g, r.tasks[g].id,
                   sum / static_cast<double>(r.agents.size()), best);
      }
    }
    tpg::write_file_atomic(out / "scores.csv", tpg::generalization_scores_csv(runs));
    tpg::write_file_atomic(out / "returns.csv", tpg::generalization_returns_csv(runs, args.options.seed));
    tpg::write_file_atomic(out / "generalization.json", tpg::generalization_json(runs, options));
    tpg::write_file_atomic(out / "table.csv", tpg::generalization_table_csv(tpg::generalization_table(runs)));
    if (options.candidates == tpg::Candidates::kEveryTask) {
      std::string ranking = "run,rank,team,training_fitness,task,env,mean,F,sum\n";
      for (const tpg::RunGeneralization& r : runs) ranking += tpg::ranking_csv_rows(r.name, r.tasks, r.ranking);
      tpg::write_file_atomic(out / "ranking.csv", ranking);
    }
    fmt::print(stderr,
               "wrote {} (scores.csv, returns.csv, generalization.json, table.csv); Table 5.2 with its Wilcoxon tests: "
               "/usr/bin/python3 scripts/vizdoom_report.py {}\n",
               out.string(), out.string());
    return 0;
  });
}

}  // namespace tpg_app
