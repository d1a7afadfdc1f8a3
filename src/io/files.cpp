// The only translation unit (with apps/main.cpp) that includes nlohmann/json: keep it that way.
#include "tpg/io/files.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tpg/core/mutation.hpp"

namespace tpg {
namespace {

using nlohmann::json;

// JSON has no infinities: non-finite values are written as the strings "inf", "-inf", "nan".
json number(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

double to_number(const json& j, const std::string& what) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  }
  throw FileError(fmt::format("{}: expected a number or \"inf\"/\"-inf\"/\"nan\", got {}", what, j.dump()));
}

json program_json(const Program& p) {
  json a = json::array();
  for (const Instruction& i : p.instructions)
    a.push_back({static_cast<int>(i.mode), static_cast<int>(i.op), static_cast<int>(i.dest), i.src});
  return a;
}

Program program_from(const json& a, const std::string& what) {
  if (!a.is_array() || a.empty()) throw FileError(what + ": expected a non-empty array of [mode, op, dest, src]");
  Program p;
  for (const json& i : a) {
    if (!i.is_array() || i.size() != 4)
      throw FileError(what + ": each instruction must be [mode, op, dest, src], got " + i.dump());
    const int mode = i[0].get<int>(), op = i[1].get<int>(), dest = i[2].get<int>();
    const std::uint64_t src = i[3].get<std::uint64_t>();
    if (mode < 0 || mode > 1 || op < 0 || op >= kOpCount || dest < 0 || dest > 255 || src > 0xFFFFFFFFull)
      throw FileError(what + ": instruction out of range: " + i.dump());
    p.instructions.push_back(Instruction{static_cast<std::uint32_t>(src), static_cast<std::uint8_t>(dest),
                                         static_cast<Op>(op), static_cast<Mode>(mode), 0});
  }
  return p;
}

json meta_json(const GenomeMeta& m) {
  return {m.uid, m.created_gen, m.parent_uid, m.provenance.origin, m.provenance.phase};
}

GenomeMeta meta_from(const json& a, const std::string& what) {
  if (!a.is_array() || a.size() != 5)
    throw FileError(what + ": meta must be [uid, created_gen, parent_uid, origin, phase]");
  GenomeMeta m;
  m.uid = a[0].get<std::uint64_t>();
  m.created_gen = a[1].get<std::uint32_t>();
  m.parent_uid = a[2].get<std::uint64_t>();
  m.provenance.origin = a[3].get<std::uint8_t>();
  m.provenance.phase = a[4].get<std::uint32_t>();
  return m;
}

json teams_json(const Graph& g) {
  json teams = json::array();
  for (TeamId t : g.team_ids()) {
    const Team& T = g.team(t);
    json eps = json::array();
    for (const auto& e : T.episodes) eps.push_back({e.task, e.seed, number(e.episode_return), e.length});
    teams.push_back({{"id", t},
                     {"learners", T.learners},
                     {"meta", meta_json(T.meta)},
                     {"fitness", T.fitness ? number(*T.fitness) : json(nullptr)},
                     {"episodes", eps},
                     {"external", T.external}});
  }
  return teams;
}

json learners_json(const Graph& g) {
  json learners = json::array();
  for (LearnerId l : g.learner_ids()) {
    const Learner& L = g.learner(l);
    json action;
    switch (L.action_type) {
      case ActionType::kAtomic:
        action = {{"atomic", L.atomic}};
        break;
      case ActionType::kTeam:
        action = {{"team", L.team}};
        break;
      case ActionType::kProgram:
        action = {{"program", program_json(L.action_program)}};
        break;
    }
    json j = {{"id", l}, {"meta", meta_json(L.meta)}, {"action", action}};
    j["bid"] = L.bid.instructions.empty() ? json::array() : program_json(L.bid);
    learners.push_back(j);
  }
  return learners;
}

void graph_from(const json& doc, Graph& g, bool gp, const std::string& file) {
  g.set_gp(gp);
  for (const json& j : doc.at("learners")) {
    const std::uint32_t id = j.at("id").get<std::uint32_t>();
    const std::string what = fmt::format("{}: learner {}", file, id);
    Learner L;
    L.meta = meta_from(j.at("meta"), what);
    if (!j.at("bid").empty()) L.bid = program_from(j.at("bid"), what + " bid");
    const json& a = j.at("action");
    if (a.contains("atomic")) {
      L.action_type = ActionType::kAtomic;
      L.atomic = a["atomic"].get<std::int64_t>();
    } else if (a.contains("team")) {
      L.action_type = ActionType::kTeam;
      L.team = a["team"].get<std::uint32_t>();
    } else if (a.contains("program")) {
      L.action_type = ActionType::kProgram;
      L.action_program = program_from(a["program"], what + " action program");
    } else {
      throw FileError(what + ": action must hold \"atomic\", \"team\" or \"program\"");
    }
    try {
      g.place_learner(id, std::move(L));
    } catch (const std::invalid_argument& e) {
      throw FileError(file + ": " + e.what());
    }
  }
  for (const json& j : doc.at("teams")) {
    const std::uint32_t id = j.at("id").get<std::uint32_t>();
    const std::string what = fmt::format("{}: team {}", file, id);
    Team T;
    T.learners = j.at("learners").get<std::vector<LearnerId>>();
    for (LearnerId l : T.learners)
      if (!g.learner_alive(l)) throw FileError(fmt::format("{} holds unknown learner {}", what, l));
    T.meta = meta_from(j.at("meta"), what);
    if (!j.at("fitness").is_null()) T.fitness = to_number(j["fitness"], what + " fitness");
    for (const json& e : j.at("episodes")) {
      if (!e.is_array() || e.size() != 4) throw FileError(what + ": episodes must be [task, seed, return, length]");
      T.episodes.push_back(EpisodeRecord{e[0].get<std::uint32_t>(), e[1].get<std::uint64_t>(),
                                         to_number(e[2], what + " return"), e[3].get<std::uint32_t>()});
    }
    T.external = j.at("external").get<bool>();
    try {
      g.place_team(id, std::move(T));
    } catch (const std::invalid_argument& e) {
      throw FileError(file + ": " + e.what());
    }
  }
  for (LearnerId l : g.learner_ids()) {
    const Learner& L = g.learner(l);
    if (L.action_type == ActionType::kTeam && !g.team_alive(L.team))
      throw FileError(fmt::format("{}: learner {} points at unknown team {}", file, l, L.team));
  }
  g.rebuild_counts();
  const std::string bad = g.check_invariants();
  if (!bad.empty()) throw FileError(file + ": inconsistent graph: " + bad);
}

json parse_json(const std::filesystem::path& path, const char* format, int version) {
  const std::string text = read_file(path);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw FileError(fmt::format("{}: not valid JSON (truncated or corrupt?): {}", path.string(), e.what()));
  }
  if (!doc.is_object() || !doc.contains("format") || doc["format"] != format)
    throw FileError(fmt::format("{}: not a {} file (field \"format\" must be \"{}\")", path.string(), format, format));
  if (doc.value("version", 0) != version)
    throw FileError(fmt::format("{}: {} version {} is not supported (this build reads version {})", path.string(),
                                format, doc.value("version", 0), version));
  return doc;
}

json action_space_json(const ActionSpace& a) {
  switch (a.kind) {
    case SpaceKind::kBox:
      return {{"kind", "box"}, {"dim", a.dim}, {"low", a.low}, {"high", a.high}};
    case SpaceKind::kDiscrete:
      return {{"kind", "discrete"}, {"n", a.n}};
    case SpaceKind::kMultiButton:
      return {{"kind", "multi_button"}, {"buttons", a.dim}};
  }
  return {};
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw FileError("cannot write " + tmp.string());
    const bool ok =
        std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
    std::fclose(f);
    if (!ok) throw FileError("failed writing " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot read " + path.string() + " (missing or unreadable)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string eval_job_json(const EvalJob& j) {
  json prefix = json::array();
  for (double v : j.prefix_actions) prefix.push_back(number(v));
  const json doc = {{"job_id", j.job_id},
                    {"agent", j.agent.index},
                    {"env",
                     {{"id", j.env.id},
                      {"params", j.env.params},
                      {"periodic_inputs", std::string(to_string(j.env.periodic_inputs))}}},
                    {"seed", j.seed},
                    {"max_steps", j.max_steps},
                    {"prefix_actions", prefix},
                    {"handover_step", j.handover_step},
                    {"task", j.task},
                    {"action_mask", j.action_mask},
                    {"memory_chain", j.memory_chain},
                    {"memory_key", j.memory_key},
                    {"record_actions", j.record_actions}};
  return doc.dump();
}

EvalJob eval_job_from_json(const std::string& text) {
  try {
    const json d = json::parse(text);
    EvalJob j;
    j.job_id = d.at("job_id").get<std::uint64_t>();
    j.agent.index = d.at("agent").get<std::uint32_t>();
    j.env.id = d.at("env").at("id").get<std::string>();
    j.env.params = d.at("env").at("params").get<std::map<std::string, double>>();
    const std::string periodic = d.at("env").at("periodic_inputs").get<std::string>();
    if (!parse_periodic_inputs(periodic, j.env.periodic_inputs))
      throw FileError("malformed evaluation job: env.periodic_inputs = \"" + periodic +
                      "\"; expected \"none\", \"harness\" or \"text\"");
    j.seed = d.at("seed").get<std::uint64_t>();
    j.max_steps = d.at("max_steps").get<std::uint32_t>();
    for (const json& v : d.at("prefix_actions")) j.prefix_actions.push_back(to_number(v, "eval job prefix_actions"));
    j.handover_step = d.at("handover_step").get<std::uint32_t>();
    j.task = d.at("task").get<std::uint32_t>();
    j.action_mask = d.at("action_mask").get<std::uint64_t>();
    j.memory_chain = d.at("memory_chain").get<std::int32_t>();
    j.memory_key = d.value("memory_key", std::uint64_t{0});
    j.record_actions = d.at("record_actions").get<bool>();
    return j;
  } catch (const json::exception& e) {
    throw FileError(std::string("malformed evaluation job: ") + e.what());
  }
}

std::string eval_result_json(const EvalResult& r) {
  json actions = json::array();
  for (double v : r.actions) actions.push_back(number(v));
  const json doc = {{"job_id", r.job_id},         {"return", number(r.episode_return)}, {"length", r.length},
                    {"terminated", r.terminated}, {"truncated", r.truncated},           {"decisions", r.decisions},
                    {"actions", actions}};
  return doc.dump();
}

EvalResult eval_result_from_json(const std::string& text) {
  try {
    const json d = json::parse(text);
    EvalResult r;
    r.job_id = d.at("job_id").get<std::uint64_t>();
    r.episode_return = to_number(d.at("return"), "eval result return");
    r.length = d.at("length").get<std::uint32_t>();
    r.terminated = d.at("terminated").get<bool>();
    r.truncated = d.at("truncated").get<bool>();
    r.decisions = d.at("decisions").get<std::uint64_t>();
    for (const json& v : d.at("actions")) r.actions.push_back(to_number(v, "eval result actions"));
    return r;
  } catch (const json::exception& e) {
    throw FileError(std::string("malformed evaluation result: ") + e.what());
  }
}

Graph extract_agent(const Graph& g, TeamId root) {
  std::vector<TeamId> teams;
  std::vector<LearnerId> learners;
  reachable(g, root, teams, learners);
  Graph out;
  out.set_gp(g.gp());
  for (LearnerId l : learners) out.place_learner(l, g.learner(l));
  for (TeamId t : teams) out.place_team(t, g.team(t));
  out.rebuild_counts();
  out.set_uid_counter(g.uid_counter());
  return out;
}

void compile_all(Graph& g, const RunConfig& config, const EnvInfo& env) {
  const std::uint32_t inputs = static_cast<std::uint32_t>(env.observation.dim);
  const std::uint32_t outputs =
      static_cast<std::uint32_t>(env.action.kind == SpaceKind::kDiscrete ? 1 : env.action.dim);
  const std::uint32_t cells = config.memory.on() ? config.memory.columns * config.evo.prog_regs : 0;
  const ProgramShape bid{inputs, config.evo.prog_regs, 1, config.registers, cells};
  const ProgramShape act{inputs, config.evo.actProg_regs, outputs, config.registers, cells};
  for (LearnerId l : g.learner_ids()) {
    Learner& L = g.learner(l);
    if (!L.bid.instructions.empty()) compile(L.bid, bid);
    if (L.action_type == ActionType::kProgram) compile(L.action_program, act);
  }
}

namespace {
// Every learner's action must be one the run's action kind and the environment allow, or playing the
// agent would read an action program that is not there or step the env with an illegal action.
void check_actions(const Graph& g, const RunConfig& config, const EnvInfo& env, const std::string& file) {
  const bool programs = config.algorithm == Algorithm::kGp || config.action == ActionKind::kProgram;
  for (LearnerId l : g.learner_ids()) {
    const Learner& L = g.learner(l);
    if (L.action_type == ActionType::kProgram && !programs)
      throw FileError(
          fmt::format("{}: learner {} has an action program, but the run uses action = \"discrete\"", file, l));
    if (L.action_type == ActionType::kAtomic) {
      if (programs)
        throw FileError(fmt::format("{}: learner {} has an atomic action, but the run uses action programs", file, l));
      if (L.atomic < 0 || L.atomic >= env.action.n)
        throw FileError(fmt::format("{}: learner {} has atomic action {}, outside {}'s {}", file, l, L.atomic,
                                    config.env.id, env.action.describe()));
    }
  }
}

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
}  // namespace

std::string agent_file_json(const AgentFile& f, const EnvInfo& env) {
  json doc;
  doc["format"] = "tpg-agent";
  doc["version"] = kChampionFormatVersion;
  doc["code_version"] = f.code_version;
  doc["generation"] = f.generation;
  json params = json::object();
  for (const auto& [k, v] : f.config.env.params)
    params[k] = is_named_env_param(k) ? json(env_param_text(k, v)) : json(number(v));
  doc["env"] = {{"id", f.config.env.id},
                {"params", params},
                {"observation_dim", env.observation.dim},
                {"observation_wrappers", observation_wrappers_json(f.config.env)},
                {"action_space", action_space_json(env.action)},
                {"max_episode_steps", env.max_episode_steps},
                {"frames", f.config.frames}};
  doc["algorithm"] = to_string(f.config.algorithm);
  doc["action"] = to_string(f.config.action);
  doc["ops"] = f.config.ops;
  doc["registers"] = to_string(f.config.registers);
  doc["prog_regs"] = f.config.evo.prog_regs;
  doc["actProg_regs"] = f.config.evo.actProg_regs;
  // The memory the agent was trained with (tpg-semantics.md section 7; null without one). `tpg eval`
  // plays it from a cold (all-zero) memory unless given a snapshot.
  if (f.config.memory.on()) {
    const MemoryConfig& m = f.config.memory;
    doc["memory"] = {{"scope", to_string(m.scope)},     {"columns", m.columns},   {"rows", f.config.evo.prog_regs},
                     {"write", to_string(m.write)},     {"profile", to_string(m.profile)},
                     {"alpha", number(m.alpha)},        {"beta", number(m.beta)}, {"chains", m.chains},
                     {"eval_start", "cold"}};
  } else {
    doc["memory"] = nullptr;
  }
  doc["config_toml"] = to_toml(f.config);
  doc["root"] = f.root;
  doc["teams"] = teams_json(f.graph);
  doc["learners"] = learners_json(f.graph);
  return doc.dump(1) + "\n";
}

AgentFile read_agent_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  const json doc = parse_json(path, "tpg-agent", kChampionFormatVersion);
  AgentFile f;
  try {
    try {
      f.config =
          parse_config(doc.at("config_toml").get<std::string>(), file + " (config_toml)", ConfigOrigin::kRecorded);
    } catch (const ConfigError& e) {
      throw FileError(e.what());
    }
    f.code_version = doc.at("code_version").get<std::string>();
    f.generation = doc.at("generation").get<std::uint32_t>();
    f.root = doc.at("root").get<std::uint32_t>();
    if (doc.at("env").at("id").get<std::string>() != f.config.env.id)
      throw FileError(file + ": env.id disagrees with config_toml");
    if (doc.at("env").at("observation_wrappers") != observation_wrappers_json(f.config.env))
      throw FileError(
          fmt::format("{}: env.observation_wrappers {} disagrees with config_toml (periodic_inputs = \"{}\")", file,
                      doc.at("env").at("observation_wrappers").dump(), to_string(f.config.env.periodic_inputs)));
    graph_from(doc, f.graph, f.config.algorithm == Algorithm::kGp, file);
  } catch (const json::exception& e) {
    throw FileError(fmt::format("{}: malformed agent file: {}", file, e.what()));
  }
  if (!f.graph.is_root(f.root))
    throw FileError(fmt::format("{}: root {} is not a root team of the file", file, f.root));
  const EnvInfo env = env_info(f.config.env);
  if (doc["env"].value("observation_dim", std::size_t{0}) != env.observation.dim)
    throw FileError(fmt::format("{}: observation_dim {} does not match {} ({})", file,
                                doc["env"].value("observation_dim", 0), f.config.env.id, env.observation.dim));
  check_actions(f.graph, f.config, env, file);
  compile_all(f.graph, f.config, env);
  return f;
}

std::string memory_snapshot_json(std::uint32_t columns, std::uint32_t rows,
                                 const std::vector<std::vector<double>>& chains) {
  json doc;
  doc["format"] = "tpg-memory";
  doc["version"] = 1;
  doc["columns"] = columns;
  doc["rows"] = rows;
  json cs = json::array();
  for (const auto& cells : chains) {
    json v = json::array();
    for (double x : cells) v.push_back(number(x));
    cs.push_back(std::move(v));
  }
  doc["chains"] = std::move(cs);
  return doc.dump() + "\n";
}

std::vector<std::vector<double>> read_memory_snapshot(const std::filesystem::path& path, std::uint32_t columns,
                                                      std::uint32_t rows) {
  const std::string file = path.string();
  const json doc = parse_json(path, "tpg-memory", 1);
  std::vector<std::vector<double>> chains;
  try {
    if (doc.at("columns") != columns || doc.at("rows") != rows)
      throw FileError(fmt::format("{}: a {} x {} memory, but the agent's memory is {} columns x {} rows", file,
                                  doc.at("columns").dump(), doc.at("rows").dump(), columns, rows));
    const json& cs = doc.at("chains");
    if (!cs.is_array() || cs.empty()) throw FileError(file + ": field \"chains\" must be a non-empty array");
    for (std::size_t k = 0; k < cs.size(); ++k) {
      if (!cs[k].is_array() || cs[k].size() != std::size_t{columns} * rows)
        throw FileError(fmt::format("{}: chains[{}] must hold {} numbers", file, k, std::size_t{columns} * rows));
      std::vector<double> v;
      for (const json& x : cs[k]) v.push_back(to_number(x, fmt::format("{}: chains[{}]", file, k)));
      chains.push_back(std::move(v));
    }
  } catch (const json::exception& e) {
    throw FileError(fmt::format("{}: malformed memory snapshot: {}", file, e.what()));
  }
  return chains;
}

std::string checkpoint_json(const CheckpointData& c) {
  json doc;
  doc["format"] = "tpg-checkpoint";
  doc["version"] = kCheckpointFormatVersion;
  doc["code_version"] = c.code_version;
  doc["config_toml"] = to_toml(c.config);
  doc["generation"] = c.generation;
  doc["best_ever"] = number(c.best_ever);
  doc["stall"] = c.stall;
  doc["hitchhikers_removed"] = c.hitchhikers_removed;
  doc["uid_counter"] = c.graph.uid_counter();
  // Every random draw comes from a stream keyed by (seed, purpose, generation, index), so the only
  // RNG state a run carries between generations is its seed; recorded here for the reader.
  doc["rng"] = {{"scheme", "numpy-pcg64-seedsequence-keyed-v1"}, {"run_seed", c.config.seed}};
  doc["tpg_generations"] = c.tpg_generations;
  doc["sbb"] = {{"phase", c.sbb.phase},
                {"active", c.sbb.active},
                {"generation", c.sbb.generation},
                {"best", number(c.sbb.best)},
                {"stall", c.sbb.stall},
                {"champion", c.sbb.champion == kNoId ? json(nullptr) : json(c.sbb.champion)},
                {"uid_counter", c.sbb.population.uid_counter()},
                {"teams", teams_json(c.sbb.population)},
                {"learners", learners_json(c.sbb.population)}};
  doc["teams"] = teams_json(c.graph);
  doc["learners"] = learners_json(c.graph);
  if (c.config.memory.scope == MemoryScope::kPopulation) {
    json chains = json::array();
    for (const auto& cells : c.memory_chains) {
      json v = json::array();
      for (double x : cells) v.push_back(number(x));
      chains.push_back(std::move(v));
    }
    doc["memory_chains"] = std::move(chains);
  }
  return doc.dump(1) + "\n";
}

CheckpointData read_checkpoint(const std::filesystem::path& path) {
  const std::string file = path.string();
  const json doc = parse_json(path, "tpg-checkpoint", kCheckpointFormatVersion);
  CheckpointData c;
  try {
    try {
      c.config =
          parse_config(doc.at("config_toml").get<std::string>(), file + " (config_toml)", ConfigOrigin::kRecorded);
    } catch (const ConfigError& e) {
      throw FileError(e.what());
    }
    c.code_version = doc.at("code_version").get<std::string>();
    c.generation = doc.at("generation").get<std::uint32_t>();
    c.best_ever = to_number(doc.at("best_ever"), file + ": best_ever");
    c.stall = doc.at("stall").get<std::uint32_t>();
    c.hitchhikers_removed = doc.at("hitchhikers_removed").get<std::uint64_t>();
    graph_from(doc, c.graph, c.config.algorithm == Algorithm::kGp, file);
    c.graph.set_uid_counter(doc.at("uid_counter").get<std::uint64_t>());
    c.tpg_generations = doc.at("tpg_generations").get<std::uint32_t>();
    const json& sbb = doc.at("sbb");
    c.sbb.phase = sbb.at("phase").get<std::uint32_t>();
    c.sbb.active = sbb.at("active").get<bool>();
    c.sbb.generation = sbb.at("generation").get<std::uint32_t>();
    c.sbb.best = to_number(sbb.at("best"), file + ": sbb.best");
    c.sbb.stall = sbb.at("stall").get<std::uint32_t>();
    c.sbb.champion = sbb.at("champion").is_null() ? kNoId : sbb.at("champion").get<TeamId>();
    graph_from(sbb, c.sbb.population, false, file + " (sbb)");
    c.sbb.population.set_uid_counter(sbb.at("uid_counter").get<std::uint64_t>());
    if (c.sbb.active && c.config.evo.G_sbb == 0)
      throw FileError(file + ": sbb.active is true but the config has G_sbb = 0");
    if (c.sbb.champion != kNoId && !c.graph.is_root(c.sbb.champion))
      throw FileError(fmt::format("{}: sbb.champion {} is not a root team of the population", file, c.sbb.champion));
    if (c.config.memory.scope == MemoryScope::kPopulation) {
      const json& chains = doc.at("memory_chains");
      const std::size_t cells = std::size_t{c.config.memory.columns} * c.config.evo.prog_regs;
      if (!chains.is_array() || chains.size() != c.config.memory.chains)
        throw FileError(fmt::format("{}: memory_chains must be an array of memory_chains = {} memories", file,
                                    c.config.memory.chains));
      for (std::size_t k = 0; k < chains.size(); ++k) {
        if (!chains[k].is_array() || chains[k].size() != cells)
          throw FileError(fmt::format("{}: memory_chains[{}] must hold memory_columns x prog_regs = {} numbers", file,
                                      k, cells));
        std::vector<double> v;
        v.reserve(cells);
        for (const json& x : chains[k]) v.push_back(to_number(x, fmt::format("{}: memory_chains[{}]", file, k)));
        c.memory_chains.push_back(std::move(v));
      }
    }
  } catch (const json::exception& e) {
    throw FileError(fmt::format("{}: malformed checkpoint: {}", file, e.what()));
  }
  const EnvInfo env = env_info(c.config.env);
  check_actions(c.graph, c.config, env, file);
  compile_all(c.graph, c.config, env);
  check_actions(c.sbb.population, c.config, env, file + " (sbb)");
  compile_all(c.sbb.population, c.config, env);
  return c;
}

}  // namespace tpg
