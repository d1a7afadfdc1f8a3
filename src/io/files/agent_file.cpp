// Agent files (champion.json, top/agent_<k>.json; format tpg-agent, version 1, docs/files.md): one
// agent with everything needed to replay it. The top-level fields restate its config_toml and its
// environment, and a reader checks every one of them against those.
#include "graph_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "tpg/envs/periodic_inputs.hpp"
#include "tpg/io/config.hpp"

namespace tpg {

using namespace file_detail;
using json_io::number;

namespace {

// What the agent sees beyond the environment's own observation, in the order the values are appended.
// Informative (config_toml is what a reader builds the environment from), and checked against it.
json observation_wrappers_json(const EnvSpec& spec) {
  json w = json::array();
  if (spec.periodic_inputs != PeriodicInputs::kNone)
    w.push_back({{"name", "periodic_inputs"},
                 {"form", std::string(to_string(spec.periodic_inputs))},
                 {"values", kPeriodicInputCount}});
  return w;
}

// The agent file's informative `env.params`: numbers, or the text of a named parameter ("physics").
json env_params_json(const RunConfig& c) {
  json params = json::object();
  for (const auto& [k, v] : c.env.params)
    params[k] = is_named_env_param(k) ? json(env_param_text(k, v)) : json(number(v));
  return params;
}

// The agent file's informative `memory`: the training memory (tpg-semantics.md section 7), null without one.
json memory_json(const RunConfig& c) {
  if (!c.memory.on()) return nullptr;
  const MemoryConfig& m = c.memory;
  return {{"scope", to_string(m.scope)},
          {"columns", m.columns},
          {"rows", c.evo.prog_regs},
          {"write", to_string(m.write)},
          {"profile", to_string(m.profile)},
          {"alpha", number(m.alpha)},
          {"beta", number(m.beta)},
          {"chains", m.chains},
          {"eval_start", "cold"}};
}

// A curriculum's task ids in the config's order (the agent file's informative `tasks`).
json task_ids_json(const RunConfig& c) {
  json ids = json::array();
  for (const EnvSpec& t : c.curriculum.tasks) ids.push_back(t.id);
  return ids;
}

}  // namespace

std::string agent_file_json(const AgentFile& f, const EnvInfo& env) {
  json doc;
  doc["format"] = "tpg-agent";
  doc["version"] = kChampionFormatVersion;
  doc["code_version"] = f.code_version;
  doc["generation"] = f.generation;
  doc["env"] = {{"id", f.config.env.id},
                {"params", env_params_json(f.config)},
                {"observation_dim", env.observation.dim},
                {"observation_wrappers", observation_wrappers_json(f.config.env)},
                {"action_space", action_space_json(env.action)},
                {"max_episode_steps", env.max_episode_steps},
                {"frames", f.config.frames}};
  // A curriculum agent (thesis 4.3): the tasks it was trained on, in the config's order (informative:
  // config_toml is what a reader builds them from, and they are checked against it).
  if (f.config.curriculum.on()) doc["tasks"] = task_ids_json(f.config);
  doc["algorithm"] = to_string(f.config.algorithm);
  doc["action"] = to_string(f.config.action);
  doc["ops"] = f.config.ops;
  doc["registers"] = to_string(f.config.registers);
  doc["prog_regs"] = f.config.evo.prog_regs;
  doc["actProg_regs"] = f.config.evo.actProg_regs;
  // The memory the agent was trained with (tpg-semantics.md section 7; null without one). `tpg eval`
  // plays it from a cold (all-zero) memory unless given a snapshot.
  doc["memory"] = memory_json(f.config);
  doc["config_toml"] = to_toml(f.config);
  doc["root"] = f.root;
  return dump_with_graphs(doc, {{&doc["teams"], &f.graph, true}, {&doc["learners"], &f.graph, false}});
}

namespace {

// An agent file's top-level fields restate its config_toml (what the agent is built from) and its
// environment: each must be what agent_file_json derives from them, compared as written (the same
// JSON text), so that a field that says otherwise cannot mislead whoever reads the file.
void check_restated(const Field& f, const json& expected, std::string_view source) {
  if (f.v.dump() != expected.dump())
    f.fail(fmt::format("= {} disagrees with {}", f.shown(), source));
}

// The env.params an agent file restates. A file written before a named parameter existed
// (BipedalWalker's physics) has it in neither config_toml nor env.params; parse_config filled in the
// value such files were made under (ConfigOrigin::kRecorded), which env.params may then leave out.
json restated_env_params(const RunConfig& c, const Field& params) {
  json expected = env_params_json(c);
  EnvSpec legacy{c.env.id, {}};
  fill_env_param_defaults(legacy, true);
  for (const auto& [k, v] : legacy.params)
    if (!params.has(k) && c.env.params.count(k) && c.env.params.at(k) == v) expected.erase(k);
  return expected;
}

}  // namespace

AgentFile parse_agent_file(const std::string& text, const std::string& file) {
  const json doc = parse_json(text, file, "tpg-agent", kChampionFormatVersion);
  const Field d{doc, file, ""};
  AgentFile f;
  f.config = embedded_config(d);
  f.code_version = d.at("code_version").string();
  f.generation = d.at("generation").u32();
  const Field root = d.at("root");
  f.root = root.u32(0, kMaxFileId - 1);
  const Field env_field = d.at("env");
  const Field id = env_field.at("id");
  if (id.string() != f.config.env.id)
    id.fail(fmt::format("= {} disagrees with config_toml (env = \"{}\")", id.shown(), f.config.env.id));
  const Field wrappers = env_field.at("observation_wrappers");
  if (wrappers.v != observation_wrappers_json(f.config.env))
    wrappers.fail(fmt::format("= {} disagrees with config_toml (periodic_inputs = \"{}\")", wrappers.shown(),
                              to_string(f.config.env.periodic_inputs)));
  if (f.config.curriculum.on() || d.has("tasks")) {
    const json ids = task_ids_json(f.config);
    const Field tasks = d.at("tasks");
    if (tasks.v != ids) tasks.fail(fmt::format("= {} disagrees with config_toml (tasks {})", tasks.shown(), ids.dump()));
  }
  const RunConfig& c = f.config;
  // Fields named as the config's keys: "= 4 disagrees with config_toml (prog_regs = 8)".
  for (const auto& [key, value] :
       {std::pair<const char*, json>{"algorithm", to_string(c.algorithm)}, {"action", to_string(c.action)},
        {"ops", c.ops}, {"registers", to_string(c.registers)}, {"prog_regs", c.evo.prog_regs},
        {"actProg_regs", c.evo.actProg_regs}})
    check_restated(d.at(key), value, fmt::format("config_toml ({} = {})", key, value.dump()));
  check_restated(d.at("memory"), memory_json(c),
                 c.memory.on() ? fmt::format("config_toml (expected {})", memory_json(c).dump())
                               : std::string("config_toml (memory_scope = \"off\"; expected null)"));
  check_restated(env_field.at("frames"), c.frames, fmt::format("config_toml (frames = {})", c.frames));
  const json params = restated_env_params(c, env_field.at("params"));
  check_restated(env_field.at("params"), params, fmt::format("config_toml (env_params: expected {})", params.dump()));
  // Before the programs are read: with too few action registers every action program would be refused
  // for its dest registers, which would hide the cause.
  const EnvInfo env = env_info(f.config.env);
  check_action_registers(c, env, file + ": field 'actProg_regs'");
  graph_from(d, f.graph, f.config.algorithm == Algorithm::kGp, false, instruction_rules(f.config));
  check_task_ids(f.graph, f.config, file);
  if (!f.graph.is_root(f.root)) root.fail(fmt::format("= {} is not a root team of the file", f.root));
  const Field dim = env_field.at("observation_dim");
  if (dim.integer(0, std::numeric_limits<std::uint64_t>::max()) != env.observation.dim)
    dim.fail(fmt::format("= {} does not match {} ({})", dim.shown(), f.config.env.id, env.observation.dim));
  check_restated(env_field.at("action_space"), action_space_json(env.action),
                 fmt::format("{} (expected {})", c.env.id, action_space_json(env.action).dump()));
  // A Python environment's time limit is the object's own (given with env= when the agent is loaded,
  // and a file of an older module recorded `frames` where the env had none): it is not the file's to
  // restate. A built-in environment's is fixed by its id.
  if (!is_external_env_id(c.env.id))
    check_restated(env_field.at("max_episode_steps"), env.max_episode_steps,
                   fmt::format("{} (max_episode_steps = {})", c.env.id, env.max_episode_steps));
  else
    env_field.at("max_episode_steps").u32(1, std::numeric_limits<std::uint32_t>::max());
  check_actions(f.graph, f.config, env, file);
  compile_all(f.graph, f.config, env);
  return f;
}

AgentFile read_agent_file(const std::filesystem::path& path) {
  return parse_agent_file(read_file(path, kMaxJsonFileBytes), path.string());
}

}  // namespace tpg
