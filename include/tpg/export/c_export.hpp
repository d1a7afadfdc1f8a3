#pragma once
// C export of an agent (issue 17; docs/export.md): one standalone C99 translation unit, libm only,
// holding the agent's effective code as straight-line C, its graph traversal as a state machine of
// gotos, the output mapping of its action space, the periodic-input wrapper and the indexed memory
// with its write stream (numpy's SeedSequence and PCG64 in portable C99). It decides exactly as the
// interpreter: same actions, bit for bit, on the same observations (tests/unit/test_c_export.cpp).

#include <string>
#include <string_view>

#include "tpg/io/files.hpp"

namespace tpg {

struct CExportOptions {
  std::string name = "policy";  ///< prefix of every exported symbol: a C identifier
  std::string source;           ///< the champion file's path, quoted in the header comment
  /// For an agent with periodic inputs: true, NAME_act computes them from its clock (the caller passes
  /// the environment's observation); false, the caller passes them appended (for callers that run
  /// the wrapper themselves, and for timing the decision alone).
  bool periodic_wrapper = true;
};

/// Whether `s` can prefix C symbols: [A-Za-z_][A-Za-z0-9_]*, at most 64 characters.
bool is_c_identifier(std::string_view s);

/// The agent of `file` as C99 source (throws std::invalid_argument naming what cannot be exported:
/// a bad name, an environment only Python can supply).
std::string export_c(const AgentFile& file, const CExportOptions& options);

/// The public declarations alone (the block export_c starts with, under the same include guard),
/// for callers in other translation units.
std::string export_c_header(const AgentFile& file, const CExportOptions& options);

}  // namespace tpg
