// Checkpoints (checkpoint.json; format tpg-checkpoint, version 2) and memory snapshots
// (memory.json; format tpg-memory, version 1), docs/files.md: the trainer's state at a generation
// boundary, from which a resumed run continues byte-identically.
#include "graph_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "tpg/io/config.hpp"

namespace tpg {

using namespace file_detail;
using json_io::number;

// The checkpoint's `rng.scheme`: every draw comes from a numpy PCG64 stream keyed by (seed, purpose,
// generation, index).
constexpr const char* kRngScheme = "numpy-pcg64-seedsequence-keyed-v1";

namespace {
// Indexed-memory chains (checkpoints, memory snapshots): each chain's cells, column by column.
json chains_json(const std::vector<std::vector<double>>& chains) {
  json cs = json::array();
  for (const auto& cells : chains) {
    json v = json::array();
    for (double x : cells) v.push_back(number(x));
    cs.push_back(std::move(v));
  }
  return cs;
}

// `count` chains (0: any number >= 1) of columns x rows numbers each.
std::vector<std::vector<double>> chains_from(const Field& a, std::size_t count, std::uint32_t columns,
                                             std::uint32_t rows) {
  const std::size_t cells = std::size_t{columns} * rows;
  const std::size_t n =
      count ? a.array(fmt::format("an array of {} memories", count), count) : a.array("a non-empty array of memories");
  if (n == 0) a.wrong_type("a non-empty array of memories");
  std::vector<std::vector<double>> chains;
  for (std::size_t k = 0; k < n; ++k) {
    const Field c = a[k];
    c.array(fmt::format("an array of {} x {} = {} numbers", columns, rows, cells), cells);
    std::vector<double> v;
    v.reserve(cells);
    for (std::size_t i = 0; i < cells; ++i) v.push_back(c[i].number());
    chains.push_back(std::move(v));
  }
  return chains;
}
}  // namespace

std::string memory_snapshot_json(std::uint32_t columns, std::uint32_t rows,
                                 const std::vector<std::vector<double>>& chains) {
  json doc;
  doc["format"] = "tpg-memory";
  doc["version"] = 1;
  doc["columns"] = columns;
  doc["rows"] = rows;
  doc["chains"] = chains_json(chains);
  return doc.dump() + "\n";
}

std::vector<std::vector<double>> read_memory_snapshot(const std::filesystem::path& path, std::uint32_t columns,
                                                      std::uint32_t rows) {
  const std::string file = path.string();
  const json doc = parse_json(read_file(path, kMaxJsonFileBytes), file, "tpg-memory", 1);
  const Field d{doc, file, ""};
  const std::uint32_t c = d.at("columns").u32(), r = d.at("rows").u32();
  if (c != columns || r != rows)
    throw FileError(fmt::format("{}: a {} x {} memory, but the agent's memory is {} columns x {} rows", file, c, r,
                                columns, rows));
  return chains_from(d.at("chains"), 0, columns, rows);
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
  doc["rng"] = {{"scheme", kRngScheme}, {"run_seed", c.config.seed}};
  doc["tpg_generations"] = c.tpg_generations;
  // Runs with a step budget only (what the budget counts), so other runs' files stay as they were.
  if (c.config.saving.max_env_steps != 0 || c.config.restart.on()) doc["env_steps"] = c.env_steps;
  if (c.config.restart.on()) {
    doc["restarts"] = c.restarts;
    doc["restart_from"] = c.restart_from;
  }
  doc["sbb"] = {{"phase", c.sbb.phase},
                {"active", c.sbb.active},
                {"generation", c.sbb.generation},
                {"best", number(c.sbb.best)},
                {"stall", c.sbb.stall},
                {"champion", c.sbb.champion == kNoId ? json(nullptr) : json(c.sbb.champion)},
                {"uid_counter", c.sbb.population.uid_counter()},
                {"teams", nullptr},
                {"learners", nullptr}};
  if (c.config.memory.scope == MemoryScope::kPopulation) doc["memory_chains"] = chains_json(c.memory_chains);
  json& sbb = doc["sbb"];
  return dump_with_graphs(doc, {{&sbb["teams"], &c.sbb.population, true},
                                {&sbb["learners"], &c.sbb.population, false},
                                {&doc["teams"], &c.graph, true},
                                {&doc["learners"], &c.graph, false}});
}

CheckpointData parse_checkpoint(const std::string& text, const std::string& file) {
  const json doc = parse_json(text, file, "tpg-checkpoint", kCheckpointFormatVersion);
  const Field d{doc, file, ""};
  CheckpointData c;
  c.config = embedded_config(d);
  const EvolutionParams& p = c.config.evo;
  c.code_version = d.at("code_version").string();
  // `generation` is the next one to run: at most G (a finished run), never past it.
  c.generation = d.at("generation").u32(0, p.G);
  const Field best_ever = d.at("best_ever");
  c.best_ever = best_ever.number();
  if (std::isnan(c.best_ever))
    best_ever.fail("= \"nan\" is not a fitness; expected a number (\"-inf\" before the first generation)");
  c.stall = d.at("stall").u32(0, c.generation);
  c.hitchhikers_removed = d.at("hitchhikers_removed").u64();
  const EnvInfo env = env_info(c.config.env);
  check_action_registers(c.config, env, file + " (config_toml): key 'actProg_regs'");
  const InstructionRules rules = instruction_rules(c.config);
  graph_from(d, c.graph, c.config.algorithm == Algorithm::kGp, false, rules);
  c.graph.set_uid_counter(uid_counter_from(d.at("uid_counter"), c.graph));
  // Every draw comes from a stream keyed by the run's seed (checkpoint_json): a checkpoint of another
  // scheme or seed would not continue its run.
  const Field rng = d.at("rng");
  const Field scheme = rng.at("scheme");
  if (scheme.string() != kRngScheme)
    scheme.fail(fmt::format("= {} is not an RNG scheme this build knows; expected \"{}\"", scheme.shown(), kRngScheme));
  const Field run_seed = rng.at("run_seed");
  if (run_seed.u64() != c.config.seed)
    run_seed.fail(fmt::format("= {} disagrees with config_toml (seed = {})", run_seed.shown(), c.config.seed));
  c.tpg_generations = d.at("tpg_generations").u32(0, c.generation);
  if (c.config.saving.max_env_steps != 0 || c.config.restart.on()) c.env_steps = d.at("env_steps").u64();
  if (c.config.restart.on()) {
    c.restarts = d.at("restarts").u32(0, c.generation);
    c.restart_from = d.at("restart_from").u64();
    if (c.restart_from > c.env_steps) d.at("restart_from").fail("is more than env_steps (the steps played so far)");
  }
  const Field sbb = d.at("sbb");
  c.sbb.phase = sbb.at("phase").u32(0, c.generation);
  c.sbb.active = sbb.at("active").boolean();
  c.sbb.generation = sbb.at("generation").u32(0, p.G_sbb);
  const Field sbb_best = sbb.at("best");
  c.sbb.best = sbb_best.number();
  if (std::isnan(c.sbb.best))
    sbb_best.fail("= \"nan\" is not a fitness; expected a number (\"-inf\" before the phase's first generation)");
  c.sbb.stall = sbb.at("stall").u32(0, c.sbb.generation);
  const Field champion = sbb.at("champion");
  c.sbb.champion = champion.v.is_null() ? kNoId : champion.u32(0, kMaxFileId - 1);
  graph_from(sbb, c.sbb.population, false, true, rules);
  c.sbb.population.set_uid_counter(uid_counter_from(sbb.at("uid_counter"), c.sbb.population));
  if (c.sbb.active && p.G_sbb == 0)
    sbb.at("active").fail("is true but the config has G_sbb = 0 (no SBBr phases)");
  if (c.sbb.active && c.sbb.phase == 0) sbb.at("active").fail("is true but sbb.phase is 0 (no phase has started)");
  // The phase champion exists only while its phase runs (Trainer::end_phase clears it), and the TPG
  // population does not change during a phase, so it is still one of its roots.
  if (c.sbb.champion != kNoId && !c.sbb.active)
    champion.fail(fmt::format("= {} but no SBBr phase is active (sbb.active = false); expected null",
                              c.sbb.champion));
  if (c.sbb.champion != kNoId && !c.graph.is_root(c.sbb.champion))
    champion.fail(fmt::format("= {} is not a root team of the population", c.sbb.champion));
  // Selection draws parents among the roots: a population without one cannot evolve.
  if (c.graph.num_roots() == 0)
    d.at("teams").fail(fmt::format("holds no root team; expected a population of {} roots (N)", p.N));
  if (c.sbb.active && c.sbb.population.num_roots() == 0)
    sbb.at("teams").fail(fmt::format("holds no root team while a phase is active; expected {} roots (N)", p.N));
  if (c.config.memory.scope == MemoryScope::kPopulation)
    c.memory_chains = chains_from(d.at("memory_chains"), c.config.memory.chains, c.config.memory.columns,
                                  c.config.evo.prog_regs);
  check_task_ids(c.graph, c.config, file);
  check_actions(c.graph, c.config, env, file);
  compile_all(c.graph, c.config, env);
  check_actions(c.sbb.population, c.config, env, file + " (sbb)");
  compile_all(c.sbb.population, c.config, env);
  return c;
}

CheckpointData read_checkpoint(const std::filesystem::path& path) {
  return parse_checkpoint(read_file(path, kMaxJsonFileBytes), path.string());
}

}  // namespace tpg
