#pragma once
// Helpers shared by several `tpg` subcommands: integer option checks, environment text, episode summaries.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "tpg/envs/bipedal/bipedal_gait.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/eval/backend.hpp"
#include "tpg/io/files.hpp"

namespace tpg {
struct RunFolder;
}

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

/// Prints the summary of episode returns (mean, median, sd, min, max), or one JSON object with `json`;
/// with `gaits` (one per episode, BipedalWalker), also the gait figures: per episode and their means
/// (`gait`, `gait_mean` in JSON), or their means as one line.
void print_summary(const std::vector<double>& returns, const std::vector<std::uint32_t>& lengths, bool json,
                   const std::vector<tpg::BipedalGait>& gaits = {});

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

/// The run folders `tpg analyze` / `tpg generalize` read (positional, each an existing folder) and their
/// --out folder, both required; `runs_help` and `out_help` word them for the subcommand.
void add_runs_and_out_options(CLI::App& sub, std::vector<std::string>& runs, const std::string& runs_help,
                              std::string& out, const std::string& out_help);

/// A count option (--episodes, --top, ...): an integer in [1, 2^32 - 1].
void add_count_option(CLI::App& sub, const std::string& name, std::uint32_t& count, const std::string& help);

/// A seed option (--seed, --test-seed, ...): an integer in [0, kMaxSeed].
void add_seed_option(CLI::App& sub, const std::string& name, std::uint64_t& seed, const std::string& help);

/// --threads (0 = all cores) and --backend of `tpg analyze` / `tpg generalize`.
void add_evaluation_options(CLI::App& sub, int& threads, std::string& backend);

/// Warns on stderr, as `tpg COMMAND`, when run folder `f` offers fewer agents than --top `top`: no top/
/// folder (champion.json alone stands in; `alone` says what COMMAND then does with it) or fewer agents.
void warn_fewer_than_top(const std::string& command, const tpg::RunFolder& f, std::uint32_t top,
                         const std::string& alone);

/// --env-param KEY=VALUE on `tpg eval` / `tpg play`: overrides a recorded (or default) environment
/// parameter, and says so on stderr.
void apply_env_params(tpg::EnvSpec& spec, const std::vector<std::string>& env_params, const std::string& what);

}  // namespace tpg_app
