#pragma once
// Evaluation over MPI (issue 18; docs/distributed.md). Rank 0 runs evolution and hands work units to
// ranks 1..K-1 from a dynamic queue: a unit is `threads` (agent, episode) jobs of the worker that
// asks, or a whole memory chain in job order (with population-scope memory) with the chain's cells.
// Agents travel once per worker as binary messages (tpg/eval/wire.hpp) and are cached there by the
// key of their encoding, so an agent edited in place (hitchhiker removal) is a new agent. Each job's
// result depends only on the job, so the results, and every file, equal the thread backend's.
// Built when CMake finds MPI (TPG_HAVE_MPI); otherwise every function throws, saying so.

#include <cstdint>
#include <memory>

#include "tpg/eval/backend.hpp"

namespace tpg::mpi {

/// Whether this build has MPI.
bool available();

struct World {
  int rank = 0;
  int size = 1;
};

/// MPI_Init_thread (funneled) once per process; the rank and the world size.
World init();

/// Rank 0's backend. With one rank it evaluates locally on `threads` threads.
std::unique_ptr<EvaluationBackend> make_backend(int threads);

/// Ranks >= 1: say hello to rank 0, then play the units it sends on `threads` threads (0 = all
/// cores) until it stops the workers. An error in a unit is sent to rank 0, which throws it.
void serve(int threads);

/// Rank 0: tells every worker to stop (idempotent; call it on every exit path, errors included, or
/// the workers wait for ever). Then MPI_Finalize on every rank.
void stop_workers();
void finalize();
/// MPI_Abort: every rank ends at once (after an error on rank 0; its files are written atomically).
void abort(int code);

/// What a backend sent and received, for the docs' message sizes (rank 0).
struct Traffic {
  std::uint64_t units = 0, jobs = 0;
  std::uint64_t policies_sent = 0, policies_cached = 0;  ///< per unit: encodings sent / keys found cached
  std::uint64_t bytes_sent = 0, bytes_received = 0;
  std::uint64_t policy_bytes_sent = 0;
};
const Traffic& traffic();

}  // namespace tpg::mpi
