#pragma once
// What the file formats share (src/io/files/): the graph reader and writer of agent files and
// checkpoints, the envelope check of every tpg JSON file, and the checks of a file's graph against
// the config it carries (config_toml). Private to src/io.
#include <cstdint>
#include <string>
#include <vector>

#include "../json_field.hpp"
#include "tpg/io/files.hpp"

namespace tpg::file_detail {

using json_io::Field;
using json_io::json;

// What an instruction of this file's run (its config_toml) may hold: an op of the run's op set and a
// dest register of its program. Compiling reduces src modulo its range by design (instruction.hpp),
// but a dest or an op the run could not have made is a corrupt file, not something to wrap.
struct InstructionRules {
  std::uint32_t prog_regs = 0;     ///< bid programs' registers
  std::uint32_t actProg_regs = 0;  ///< action programs' registers
  std::uint32_t ops = 0;           ///< bit k: op k is in the run's op set
  bool memory = false;             ///< the run has the indexed memory (read / write can run)
  std::string allowed;             ///< the op set for messages: "0 (add), 1 (sub), ..."
};

InstructionRules instruction_rules(const RunConfig& c);

/// The teams and learners of a graph as the files write them, and read back into `g` (checked:
/// ids in range, references resolved, programs within `rules`; gp / sbb: what the population may hold).
json teams_json(const Graph& g);
json learners_json(const Graph& g);
/// The same arrays appended as the text that dump(1) gives them at indent `n` (spaces of the line
/// the array starts on), without building the document (graph_json.cpp says why).
void append_teams_json(std::string& out, const Graph& g, int n);
void append_learners_json(std::string& out, const Graph& g, int n);
/// A graph's teams or learners array to go where `at` points in the document.
struct GraphSlot {
  json* at;
  const Graph* graph;
  bool teams;
};
/// doc.dump(1) + "\n" with each slot's value the graph's array: the file's text, byte for byte, as
/// if the arrays had been put in the document, but written straight.
std::string dump_with_graphs(json& doc, const std::vector<GraphSlot>& slots);
void graph_from(const Field& doc, Graph& g, bool gp, bool sbb, const InstructionRules& rules);

/// The document of a tpg file of this format and version; FileError naming `file` otherwise.
json parse_json(const std::string& text, const std::string& file, const char* format, int version);
json action_space_json(const ActionSpace& a);

/// The run's config from a file's config_toml, parsed as recorded and with its env_params checked.
RunConfig embedded_config(const Field& doc);
/// Every learner's action is one the run's action kind and environment allow.
void check_actions(const Graph& g, const RunConfig& config, const EnvInfo& env, const std::string& file);
/// Task ids of task scores and episode records index the config's tasks.
void check_task_ids(const Graph& g, const RunConfig& config, const std::string& file);
/// Action programs have a register per action dimension.
void check_action_registers(const RunConfig& c, const EnvInfo& env, const std::string& where);
/// A population's uid_counter: at least its largest uid, below the top of the range.
std::uint64_t uid_counter_from(const Field& f, const Graph& g);

}  // namespace tpg::file_detail
