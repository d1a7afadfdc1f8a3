// Stands in for mpi_backend.cpp when CMake found no MPI: every entry point says how to get it.
#include <stdexcept>

#include "tpg/eval/mpi_backend.hpp"

namespace tpg::mpi {
namespace {
[[noreturn]] void missing() {
  throw std::runtime_error(
      "--backend mpi: this tpg was built without MPI (install Debian's libopenmpi-dev and openmpi-bin, as "
      "scripts/setup.sh does, and rebuild)");
}
Traffic g_none;
}  // namespace

bool available() { return false; }
World init() { missing(); }
std::unique_ptr<EvaluationBackend> make_backend(int) { missing(); }
void serve(int) { missing(); }
void stop_workers() {}
void finalize() {}
void abort(int) {}
const Traffic& traffic() { return g_none; }

}  // namespace tpg::mpi
