// `tpg export`: writes a champion as one standalone C99 file (tpg/export/c_export.hpp).
#include "export.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "cli_common.hpp"
#include "tpg/export/c_export.hpp"
#include "tpg/io/files.hpp"

namespace tpg_app {

namespace {

// "my-policy.c" -> "my_policy", "2walk.c" -> "_2walk": the default prefix is always a C identifier.
std::string name_from_path(const std::string& out) {
  std::string n = std::filesystem::path(out).stem().string();
  for (char& c : n)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) c = '_';
  if (n.empty() || (n[0] >= '0' && n[0] <= '9')) n = "_" + n;
  return n.substr(0, 64);
}

}  // namespace

CLI::App* add_export_subcommand(CLI::App& app, ExportArgs& a) {
  auto* e = app.add_subcommand("export", "Write a champion as standalone C99 code (libm only)");
  e->add_option("champion", a.champion, "champion.json")->required()->check(CLI::ExistingFile);
  e->add_option("--lang", a.lang, "Target language")->check(CLI::IsMember({"c"}))->capture_default_str();
  e->add_option("-o,--out", a.out, "The C file to write, e.g. policy.c")->required()->check(output_path());
  e->add_option("--name", a.name,
                "Prefix of the exported symbols (NAME_reset, NAME_act, NAME_state); default: the output file's "
                "name");
  e->add_option("--header", a.header, "Also write the declarations alone to this header file")->check(output_path());
  e->add_flag("--no-periodic-wrapper", a.no_periodic_wrapper,
              "An agent with periodic inputs: the caller appends them to obs (default: NAME_act computes them)");
  return e;
}

int cmd_export(const ExportArgs& args) {
  // Checked before anything is written: an output that is an input would be replaced.
  if (same_file(args.out, args.champion))
    throw std::invalid_argument(
        fmt::format("-o: '{}' is the champion being exported ({}); expected another file "
                    "for the C source",
                    args.out, args.champion));
  if (same_file(args.header, args.champion))
    throw std::invalid_argument(
        fmt::format("--header: '{}' is the champion being exported ({}); expected another "
                    "file for the header",
                    args.header, args.champion));
  if (same_file(args.header, args.out))
    throw std::invalid_argument(
        fmt::format("--header: '{}' is also the -o file ({}); expected another file for the "
                    "header, e.g. policy.h",
                    args.header, args.out));
  const tpg::AgentFile f = tpg::read_agent_file(args.champion);
  tpg::CExportOptions o;
  o.name = args.name.empty() ? name_from_path(args.out) : args.name;
  o.source = args.champion;
  o.periodic_wrapper = !args.no_periodic_wrapper;
  const std::string source = tpg::export_c(f, o);
  tpg::write_file_atomic(args.out, source);
  if (!args.header.empty()) tpg::write_file_atomic(args.header, tpg::export_c_header(f, o));
  fmt::print("wrote {} ({} lines): {n}_reset, {n}_act, {n}_state{}\n", args.out,
             std::count(source.begin(), source.end(), '\n'), args.header.empty() ? "" : ", header " + args.header,
             fmt::arg("n", o.name));
  fmt::print("compile with: cc -std=c99 -O2 -ffp-contract=off -c {} (link with -lm)\n", args.out);
  return 0;
}

}  // namespace tpg_app
