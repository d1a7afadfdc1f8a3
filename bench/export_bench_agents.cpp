// Writes the agents bench_export times as exported C (build step, bench/CMakeLists.txt): the
// thesis-sized TPGr agent of bench_common.hpp (its 30 inputs passed by the caller, as
// bench_decision passes them to the interpreter) and the committed BipedalWalker champions of
// tests/data/export (TPGr and GP, with and without the periodic-input wrapper).
//   export_bench_agents OUT_DIR DATA_DIR

#include <fmt/format.h>

#include <filesystem>

#include "bench_common.hpp"
#include "tpg/export/c_export.hpp"
#include "tpg/io/files.hpp"

namespace fs = std::filesystem;

namespace {

void write(const tpg::AgentFile& f, const std::string& name, bool wrapper, const fs::path& out) {
  tpg::CExportOptions o;
  o.name = name;
  o.periodic_wrapper = wrapper;
  o.source = name;
  tpg::write_file_atomic(out / (name + ".c"), tpg::export_c(f, o));
  tpg::write_file_atomic(out / (name + ".h"), tpg::export_c_header(f, o));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    fmt::print(stderr, "usage: export_bench_agents OUT_DIR DATA_DIR\n");
    return 2;
  }
  const fs::path out = argv[1], data = argv[2];
  fs::create_directories(out);
  try {
    // The hand-built agent as an agent file: BipedalWalker's Box(4) with the harness's six periodic
    // inputs gives its 30 inputs; programs and registers as bench_decision's.
    tpg::bench::Agent a = tpg::bench::make_agent();
    tpg::AgentFile f;
    f.config = tpg::parse_config(
        "env = \"BipedalWalker-v3\"\nperiodic_inputs = \"harness\"\naction = \"program\"\nregisters = \"episode\"\n"
        "prog_regs = 8\nactProg_regs = 8\n",
        "thesis_agent.toml");
    f.graph = std::move(a.graph);
    f.root = a.root;
    write(f, "thesis_agent", false, out);
    const tpg::AgentFile tpgr = tpg::read_agent_file(data / "bipedal_tpgr_seed1.json");
    write(tpgr, "tpgr_champion", false, out);
    write(tpgr, "tpgr_champion_wrapped", true, out);
    const tpg::AgentFile gp = tpg::read_agent_file(data / "bipedal_gp_seed1.json");
    write(gp, "gp_champion", false, out);
    write(gp, "gp_champion_wrapped", true, out);
  } catch (const std::exception& e) {
    fmt::print(stderr, "export_bench_agents: {}\n", e.what());
    return 2;
  }
  return 0;
}
