#pragma once
// Self-describing files: champions and checkpoints as versioned JSON (tpg-semantics.md section 8:
// RNG states as hex strings, +-inf as strings, instructions as compact [mode, op, dest, src] arrays).

#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tpg/envs/env.hpp"
#include "tpg/graph/graph.hpp"
#include "tpg/io/config.hpp"

namespace tpg {

/// Any unreadable, corrupt or inconsistent file; what() names the file and the field.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kChampionFormatVersion = 1;
inline constexpr int kCheckpointFormatVersion = 2;
inline constexpr int kLogSchemaVersion = 2;
/// Curriculum runs' log.csv: schema 2's columns and task, window, task_best, task_mean (docs/files.md).
inline constexpr int kCurriculumLogSchemaVersion = 3;
/// Runs with a step-saving option (RunConfig::saving): schema 2's or 3's columns and env_steps.
inline constexpr int kStepsLogSchemaVersion = 4;

/// One agent with everything needed to replay it: `tpg eval CHAMPION` needs nothing else.
struct AgentFile {
  RunConfig config;  ///< resolved config of the run (env, op set, registers, action kind ...)
  Graph graph;       ///< the teams and learners reachable from root (ids as in the run)
  TeamId root = kNoId;
  std::uint32_t generation = 0;  ///< generation at which it was written
  std::string code_version;
};

/// The state of the intermittent SBBr phases (thesis 4.2, Algorithms 8-9; tpg-semantics.md section 5).
struct SbbPhase {
  std::uint32_t phase = 0;       ///< phases started so far (1-based number of the current / last one)
  bool active = false;           ///< a phase is running: the next generation evolves `population`
  std::uint32_t generation = 0;  ///< the next generation inside the active phase
  double best = -std::numeric_limits<double>::infinity();  ///< best fitness of the current / last phase
  std::uint32_t stall = 0;                                 ///< phase generations without improvement
  TeamId champion = kNoId;  ///< the TPG champion fixed for the running phase; kNoId: none runs, or start at step 0
  Graph population;         ///< the phase's SBBr population (empty between phases)
};

/// Trainer state at a generation boundary: resuming from it continues byte-identically.
struct CheckpointData {
  RunConfig config;
  Graph graph;                   ///< the whole population
  std::uint32_t generation = 0;  ///< the next generation to run
  double best_ever = 0;          ///< -inf before the first generation
  std::uint32_t stall = 0;       ///< generations without improvement of best_ever
  std::uint64_t hitchhikers_removed = 0;
  std::uint32_t tpg_generations = 0;  ///< generations that evolved the TPG population (not SBBr phases)
  std::uint64_t env_steps = 0;        ///< steps played so far; kept only with a step budget or restarts
  std::uint32_t restarts = 0;         ///< restarts only: populations replaced so far (RestartConfig)
  std::uint64_t restart_from = 0;     ///< restarts only: env_steps when the current population started
  SbbPhase sbb;
  /// memory_scope = "population": the cells of each chain's memory (tpg-semantics.md section 7).
  std::vector<std::vector<double>> memory_chains;
  std::string code_version;
};

std::string agent_file_json(const AgentFile& f, const EnvInfo& env);
/// Reads and validates; recompiles every program's effective code. Throws FileError, whose message
/// names the file and the field. parse_agent_file does the same on text already read (`file` names
/// it in messages).
AgentFile read_agent_file(const std::filesystem::path& path);
AgentFile parse_agent_file(const std::string& text, const std::string& file);

/// A memory snapshot (`memory.json`, format `tpg-memory`, version 1): the population-scope chains of
/// a run at its last checkpoint, `columns` x `rows` cells each, column by column.
std::string memory_snapshot_json(std::uint32_t columns, std::uint32_t rows,
                                 const std::vector<std::vector<double>>& chains);
/// Reads a snapshot and returns its chains; throws FileError naming the file and field.
std::vector<std::vector<double>> read_memory_snapshot(const std::filesystem::path& path, std::uint32_t columns,
                                                      std::uint32_t rows);

std::string checkpoint_json(const CheckpointData& c);
CheckpointData read_checkpoint(const std::filesystem::path& path);
CheckpointData parse_checkpoint(const std::string& text, const std::string& file);

/// Copies the teams and learners reachable from `root` into a new graph with the same ids.
Graph extract_agent(const Graph& g, TeamId root);

/// Size limits of the files tpg reads (docs/files.md): larger files are refused, never read whole.
inline constexpr std::size_t kMaxJsonFileBytes = std::size_t{256} << 20;  ///< agents, checkpoints
inline constexpr std::size_t kMaxConfigBytes = std::size_t{1} << 20;      ///< TOML configs

/// Writes a temporary file in the same folder, fsyncs it, renames it over `path` and fsyncs the
/// folder. On failure the temporary file is removed and `path` is left as it was.
void write_file_atomic(const std::filesystem::path& path, const std::string& text);
/// fsyncs the folder holding `path` (after a rename or the creation of `path`).
void sync_directory_of(const std::filesystem::path& path);
/// Appends `text` to `path` (created if missing) and fsyncs it.
void append_file_synced(const std::filesystem::path& path, const std::string& text);
/// The whole file; a file larger than `max_bytes` (or a directory) is refused with a FileError.
std::string read_file(const std::filesystem::path& path, std::size_t max_bytes = kMaxJsonFileBytes);

/// Whether paths `a` and `b` name one file: compared as files (std::filesystem::equivalent, so links
/// count) where both exist, else as weakly canonical paths ("./x" is "x"); false if either is empty.
/// For refusing an output that would replace an input (the CLI and the Python module alike).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

/// Recompiles the effective code of every program of `g` for the shapes given by config + env.
void compile_all(Graph& g, const RunConfig& config, const EnvInfo& env);

}  // namespace tpg
