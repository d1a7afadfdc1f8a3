// The `tpg` command: registers one subcommand per apps/<name>.cpp, parses, dispatches, reports errors.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include "analyze.hpp"
#include "bipedal_fidelity.hpp"
#include "cli_common.hpp"
#include "eval.hpp"
#include "export.hpp"
#include "generalize.hpp"
#include "inspect.hpp"
#include "keys.hpp"
#include "play.hpp"
#include "report.hpp"
#include "tpg/version.hpp"
#include "train.hpp"

int main(int argc, char** argv) {
  CLI::App app{"tpg: Tangled Program Graphs with real-valued action programs (TPGd, TPGr, SBBr, GP)"};
  app.set_version_flag("--version", tpg::code_version());
  app.require_subcommand(1);

  // Registration order is the order of `tpg --help`.
  tpg_app::TrainArgs train_args;
  auto* train = tpg_app::add_train_subcommand(app, train_args);
  tpg_app::EvalArgs eval_args;
  auto* eval = tpg_app::add_eval_subcommand(app, eval_args);
  tpg_app::PlayArgs play_args;
  auto* play = tpg_app::add_play_subcommand(app, play_args);
  tpg_app::InspectArgs inspect_args;
  auto* inspect = tpg_app::add_inspect_subcommand(app, inspect_args);
  tpg_app::ExportArgs export_args;
  auto* exporter = tpg_app::add_export_subcommand(app, export_args);
  tpg_app::AnalyzeArgs analyze_args;
  auto* analyze = tpg_app::add_analyze_subcommand(app, analyze_args);
  tpg_app::GeneralizeArgs generalize_args;
  auto* generalize = tpg_app::add_generalize_subcommand(app, generalize_args);
  tpg_app::ReportArgs report_args;
  auto* report = tpg_app::add_report_subcommand(app, report_args);
  tpg_app::BipedalFidelityArgs fidelity_args;
  const auto [bipedal_replay, bipedal_champions] = tpg_app::add_bipedal_fidelity_subcommands(app, fidelity_args);
  tpg_app::KeysArgs keys_args;
  auto* keys = tpg_app::add_keys_subcommand(app, keys_args);

  // CLI11 answers an unknown subcommand ("tpg trian") with "A subcommand is required": name it, list
  // the subcommands and suggest the closest. The first word that is not an option is the subcommand
  // (the top-level options, --help and --version, take no value).
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      const std::string guess = tpg_app::closest_name(argv[1], names);
      fmt::print(stderr, "tpg: error: unknown subcommand '{}'; expected one of {}{}\n", argv[1], known,
                 guess.empty() ? "" : "; did you mean '" + guess + "'?");
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*train) return tpg_app::cmd_train(train_args);
    if (*eval) return tpg_app::cmd_eval(eval_args);
    if (*play) return tpg_app::cmd_play(play_args);
    if (*inspect) return tpg_app::cmd_inspect(inspect_args);
    if (*exporter) return tpg_app::cmd_export(export_args);
    if (*analyze) return tpg_app::cmd_analyze(analyze_args);
    if (*generalize) return tpg_app::cmd_generalize(generalize_args);
    if (*report) return tpg_app::cmd_report(report_args);
    if (*bipedal_replay) return tpg_app::cmd_bipedal_replay(fidelity_args);
    if (*bipedal_champions) return tpg_app::cmd_bipedal_champions(fidelity_args);
    if (*keys) return tpg_app::cmd_keys(keys_args);
  } catch (const std::filesystem::filesystem_error& e) {
    // "filesystem error: cannot create directories: Not a directory [afile]" -> "afile: cannot ...".
    std::string what = e.what();
    if (what.rfind("filesystem error: ", 0) == 0) what = what.substr(18);
    if (const auto bracket = what.find(" ["); bracket != std::string::npos) what = what.substr(0, bracket);
    fmt::print(stderr, "tpg: error: {}: {}\n", e.path1().string(), what);
    return 2;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "tpg: error: out of memory (every size read from a file or config is bounded, docs/files.md "
               "\"Limits\"; this one was still too large for this machine)\n");
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "tpg: error: {}\n", e.what());
    return 2;
  }
  return 0;
}
