#pragma once
// Self-describing files: champions and checkpoints as versioned JSON (tpg-semantics.md section 8:
// RNG states as hex strings, +-inf as strings, instructions as compact [mode, op, dest, src] arrays).

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "tpg/envs/env.hpp"
#include "tpg/eval/job.hpp"
#include "tpg/graph/graph.hpp"
#include "tpg/io/config.hpp"

namespace tpg {

/// Any unreadable, corrupt or inconsistent file; what() names the file and the field.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kChampionFormatVersion = 1;
inline constexpr int kCheckpointFormatVersion = 1;
inline constexpr int kLogSchemaVersion = 1;

/// One agent with everything needed to replay it: `tpg eval CHAMPION` needs nothing else.
struct AgentFile {
  RunConfig config;  ///< resolved config of the run (env, op set, registers, action kind ...)
  Graph graph;       ///< the teams and learners reachable from root (ids as in the run)
  TeamId root = kNoId;
  std::uint32_t generation = 0;  ///< generation at which it was written
  std::string code_version;
};

/// Trainer state at a generation boundary: resuming from it continues byte-identically.
struct CheckpointData {
  RunConfig config;
  Graph graph;                   ///< the whole population
  std::uint32_t generation = 0;  ///< the next generation to run
  double best_ever = 0;          ///< -inf before the first generation
  std::uint32_t stall = 0;       ///< generations without improvement of best_ever
  std::uint64_t hitchhikers_removed = 0;
  std::string code_version;
};

std::string agent_file_json(const AgentFile& f, const EnvInfo& env);
/// Reads and validates; recompiles every program's effective code. Throws FileError.
AgentFile read_agent_file(const std::filesystem::path& path);

std::string checkpoint_json(const CheckpointData& c);
CheckpointData read_checkpoint(const std::filesystem::path& path);

/// The evaluation job / result schema as JSON (what an MPI backend ships); exact round trip.
std::string eval_job_json(const EvalJob& job);
EvalJob eval_job_from_json(const std::string& text);
std::string eval_result_json(const EvalResult& result);
EvalResult eval_result_from_json(const std::string& text);

/// Copies the teams and learners reachable from `root` into a new graph with the same ids.
Graph extract_agent(const Graph& g, TeamId root);

/// Writes a temporary file in the same folder, flushes it, renames it over `path`.
void write_file_atomic(const std::filesystem::path& path, const std::string& text);
std::string read_file(const std::filesystem::path& path);

/// Recompiles the effective code of every program of `g` for the shapes given by config + env.
void compile_all(Graph& g, const RunConfig& config, const EnvInfo& env);

}  // namespace tpg
