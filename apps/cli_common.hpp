#pragma once
// Helpers shared by several `tpg` subcommands: integer option checks, environment text, episode summaries.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "tpg/envs/registry.hpp"
#include "tpg/eval/backend.hpp"
#include "tpg/io/files.hpp"

namespace tpg_app {

/// A decimal integer in [lo, hi], checked before CLI11 converts it.
CLI::Validator integer_in(std::uint64_t lo, std::uint64_t hi);

/// An output path: refuses '' (CLI11 takes `--out ''` as given, and an empty path would silently mean
/// the default folder, no file at all, or a failed rename of ".tmp").
CLI::Validator output_path();

/// The closest of `names` to `given` by edit distance, when it is within a third of its length (at
/// least 3 edits); empty otherwise.
std::string closest_name(const std::string& given, const std::vector<std::string>& names);

using tpg::kMaxSeed;
using tpg::same_file;
constexpr std::uint64_t kU32Max = std::numeric_limits<std::uint32_t>::max();

/// An environment as a user reads it: "Pendulum-v1 (g=2)".
std::string env_text(const tpg::EnvSpec& e);

/// Prints the summary of episode returns (mean, median, sd, min, max), or one JSON object with `json`.
void print_summary(const std::vector<double>& returns, const std::vector<std::uint32_t>& lengths, bool json);

/// Plays `episodes` episodes of the agent on seeds seed..seed+episodes-1 (every task of a curriculum
/// agent) and prints their summary; `memory_file`: start every episode from chain 0 of this snapshot.
/// With `backend` the episodes are evaluated as one batch on it (no `memory_file` then).
int play_agent(const tpg::AgentFile& f, std::uint32_t episodes, std::uint64_t seed, bool json,
               const std::string& memory_file = "", tpg::EvaluationBackend* backend = nullptr);

/// --backend on train / eval / analyze / generalize: "thread" (oneTBB on this machine) or "mpi".
void add_backend_option(CLI::App& sub, std::string& backend);

/// Runs `body` with the chosen evaluation backend (`threads` per rank). Under MPI (started by mpirun)
/// rank 0 runs `body` while every other rank plays the work units it sends, and all return body's
/// code; an error on any rank aborts the whole job (MPI_Abort) after printing it.
int with_backend(const std::string& backend, int threads,
                 const std::function<int(std::unique_ptr<tpg::EvaluationBackend>)>& body);

/// --env-param KEY=VALUE on `tpg eval` / `tpg play`: overrides a recorded (or default) environment
/// parameter, and says so on stderr.
void apply_env_params(tpg::EnvSpec& spec, const std::vector<std::string>& env_params, const std::string& what);

}  // namespace tpg_app
