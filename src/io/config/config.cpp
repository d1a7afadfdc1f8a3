#include "tpg/io/config.hpp"

// Run configs: parse_config reads a TOML document section by section (src/io/config/: run,
// environment, programs, evolution, memory, step_saving), each section with the keys of the table of
// keys (keys.cpp, tpg/io/config_keys.hpp); to_toml writes them back in the table's order.
#include <fmt/format.h>

#include "config_internal.hpp"
#include "tpg/io/files.hpp"

namespace tpg {

using namespace config_detail;

namespace {

RunConfig read(const toml::table& root, const std::string& source) {
  const KeyReader r(root, source);
  r.reject_unknown_keys();
  RunConfig c;
  read_run(r, c);
  read_environment(r, c);
  read_programs(r, c);
  read_evolution(r, c);
  read_memory(r, c);
  read_step_saving(r, c);
  read_run_output(r, c);
  // What holds between keys, once every key (or its default) is known.
  check_memory(r, c);
  check_evolution(r, c);
  check_programs(r, c);
  check_step_saving(r, c);
  return c;
}

}  // namespace

std::vector<std::string> config_keys() {
  std::vector<std::string> keys;
  for (const ConfigKey& k : config_key_table()) keys.emplace_back(k.name);
  return keys;
}

RunConfig parse_config(const std::string& toml_text, const std::string& source, ConfigOrigin origin) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}: TOML syntax error at line {}, column {}: {}", source, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  RunConfig c = read(root, source);
  fill_env_param_defaults(c.env, origin == ConfigOrigin::kRecorded);
  for (EnvSpec& t : c.curriculum.tasks) fill_env_param_defaults(t, origin == ConfigOrigin::kRecorded);
  return c;
}

namespace {

bool same_spaces(const EnvInfo& a, const EnvInfo& b) {
  return a.observation.dim == b.observation.dim && a.action.kind == b.action.kind && a.action.dim == b.action.dim &&
         a.action.n == b.action.n && a.action.low == b.action.low && a.action.high == b.action.high;
}

}  // namespace

void check_env_params(const RunConfig& c, const std::string& source) {
  if (!c.curriculum.on()) {
    try {
      env_info(c.env);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(fmt::format("{}: key 'env_params': {}", source, e.what()));
    }
    // Every training variant builds, with the spaces of env: the agents are the same agents.
    const EnvInfo base = env_info(c.env);
    for (std::uint32_t i = 0; i < c.train_env_params.size(); ++i) {
      EnvInfo info;
      try {
        info = env_info(training_env(c, i));
      } catch (const std::invalid_argument& e) {
        throw ConfigError(fmt::format("{}: key 'train_env_params[{}]': {}", source, i, e.what()));
      }
      if (!same_spaces(info, base))
        throw ConfigError(fmt::format("{}: key 'train_env_params[{}]' gives observations of {} values and actions {}, "
                                      "but env_params gives {} and {}; expected a variant with the same spaces",
                                      source, i, info.observation.dim, info.action.describe(),
                                      base.observation.dim, base.action.describe()));
    }
    return;
  }
  // A curriculum's tasks share one observation size and one action space (thesis 5.1: for ViZDoom the
  // six-button union, each task's own buttons masked by its environment); the first task sets them.
  const auto& tasks = c.curriculum.tasks;
  std::vector<EnvInfo> infos;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    try {
      infos.push_back(env_info(tasks[i]));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(fmt::format("{}: key 'tasks[{}].env_params' ({}): {}", source, i, tasks[i].id, e.what()));
    }
    if (!same_spaces(infos[i], infos[0]))
      throw ConfigError(fmt::format(
          "{}: key 'tasks[{}]' ({}) has observations of {} values and actions {}, but tasks[0] ({}) has {} and {}; "
          "expected every task of a curriculum to share one observation size and one action space",
          source, i, tasks[i].id, infos[i].observation.dim, infos[i].action.describe(), tasks[0].id,
          infos[0].observation.dim, infos[0].action.describe()));
  }
}

RunConfig load_config(const std::filesystem::path& path, ConfigOrigin origin) {
  const std::string source = path.string();
  std::string text;
  try {
    text = read_file(path, kMaxConfigBytes);
  } catch (const FileError& e) {
    throw ConfigError(e.what());
  }
  return parse_run_config(text, source, false, origin);
}

RunConfig parse_run_config(const std::string& text, const std::string& source, bool env_given, ConfigOrigin origin) {
  if (text.size() > kMaxConfigBytes)
    throw ConfigError(fmt::format("{}: TOML text of {} bytes; expected a config of at most {} bytes", source,
                                  text.size(), kMaxConfigBytes));
  const RunConfig c = parse_config(text, source, origin);
  if (env_given) return c;
  // A run's config names its environment: an empty file must not silently train CartPole-v1.
  const toml::table root = toml::parse(text, source);
  if (!root.contains("env") && !root.contains("tasks"))
    throw ConfigError(fmt::format("{}: key 'env' is missing; expected a Gymnasium id string such as \"CartPole-v1\" "
                                  "(one of {}), or 'tasks' for a curriculum",
                                  source, join_quoted(env_ids())));
  check_env_params(c, source);
  return c;
}

std::string to_toml(const RunConfig& c) {
  TomlWriter w;
  w.out =
      "# tpg run configuration, fully resolved: every key is written, so the profile only documents\n"
      "# where the values came from. Keys keep the thesis's names (Table 6.1).\n\n";
  write_run(w, c);
  write_programs(w, c);
  write_evolution(w, c);
  write_memory(w, c);
  write_step_saving(w, c);
  write_curriculum(w, c);
  write_run_output(w, c);
  write_environment_tables(w, c);
  return w.out;
}

const char* to_string(Algorithm a) {
  switch (a) {
    case Algorithm::kGp:
      return "gp";
    case Algorithm::kSbb:
      return "sbb";
    case Algorithm::kTpg:
      return "tpg";
  }
  return "?";
}

const char* to_string(ActionKind a) {
  switch (a) {
    case ActionKind::kDiscrete:
      return "discrete";
    case ActionKind::kProgram:
      return "program";
  }
  return "?";
}

const char* to_string(PopulationMode p) {
  switch (p) {
    case PopulationMode::kRoots:
      return "roots";
    case PopulationMode::kTeams:
      return "teams";
  }
  return "?";
}

const char* to_string(RegisterMode r) {
  switch (r) {
    case RegisterMode::kEpisode:
      return "episode";
    case RegisterMode::kDecision:
      return "decision";
  }
  return "?";
}

const char* to_string(MutationLoop m) {
  switch (m) {
    case MutationLoop::kUntilChanged:
      return "until_changed";
    case MutationLoop::kOnce:
      return "once";
  }
  return "?";
}

const char* to_string(DistinctActions d) {
  switch (d) {
    case DistinctActions::kInitial:
      return "initial";
    case DistinctActions::kKept:
      return "kept";
  }
  return "?";
}

const char* to_string(CurriculumMissing m) {
  switch (m) {
    case CurriculumMissing::kMean:
      return "mean";
    case CurriculumMissing::kZero:
      return "zero";
  }
  return "?";
}

const char* to_string(CurriculumNorm n) {
  switch (n) {
    case CurriculumNorm::kRatio:
      return "ratio";
    case CurriculumNorm::kMinMax:
      return "minmax";
  }
  return "?";
}

const char* to_string(Profile p) {
  switch (p) {
    case Profile::kPytpg:
      return "pytpg";
    case Profile::kThesisText:
      return "thesis-text";
  }
  return "?";
}

}  // namespace tpg
