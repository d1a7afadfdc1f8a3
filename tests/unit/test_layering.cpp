// The rooms of the library and what each may include (docs/architecture.md, "Rooms"; issue 32): a
// room includes only the rooms below it, so the genome's code (core, graph) and the environments
// never see the file formats (io), the evaluation machinery (eval) or the trainer (evolve). Checked
// over every header and source file of include/tpg/ and src/, so a new include that reaches up fails
// here rather than in a review.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <string>

#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = fs::path(TPG_CONFIGS_DIR).parent_path();

// Each room with the rooms it may include besides itself; "version" (tpg/version.hpp) is allowed
// everywhere.
const std::map<std::string, std::set<std::string>>& allowed() {
  static const std::set<std::string> leaves{};
  static const std::set<std::string> base{"rng", "params", "util"};
  static const std::set<std::string> genome{"rng", "params", "util", "core"};
  static const std::set<std::string> world{"rng", "params", "util", "core", "graph", "envs"};
  static const std::set<std::string> evaluation{"rng", "params", "util", "core", "graph", "envs", "io", "render"};
  static const std::set<std::string> training{"rng",    "params", "util", "core", "graph",
                                              "envs",   "io",     "render", "eval"};
  static const std::set<std::string> above{"rng", "params", "util", "core", "graph", "envs", "io", "render", "eval",
                                           "evolve"};
  static const std::map<std::string, std::set<std::string>> rooms{
      {"rng", leaves},     {"params", leaves},      {"util", leaves},     {"core", base},
      {"graph", genome},   {"envs", genome},        {"io", world},        {"render", world},
      {"eval", evaluation}, {"evolve", training},   {"analysis", above},  {"export", above},
  };
  return rooms;
}

}  // namespace

TEST(Layering, EachRoomIncludesOnlyTheRoomsBelowIt) {
  const std::regex include_re(R"(#include\s+"tpg/([a-z_]+)[/.])");
  std::size_t files = 0;
  for (const fs::path& top : {kRoot / "include" / "tpg", kRoot / "src"}) {
    for (const auto& [room, may] : allowed()) {
      const fs::path dir = top / room;
      if (!fs::is_directory(dir)) continue;
      for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (!e.is_regular_file()) continue;
        const std::string ext = e.path().extension().string();
        if (ext != ".hpp" && ext != ".cpp" && ext != ".in") continue;
        ++files;
        const std::string text = tpg::test::read_text(e.path());
        for (std::sregex_iterator m(text.begin(), text.end(), include_re), end; m != end; ++m) {
          const std::string to = (*m)[1];
          if (to == room || to == "version" || may.count(to)) continue;
          ADD_FAILURE() << fs::relative(e.path(), kRoot).string() << " (room " << room << ") includes tpg/" << to
                        << "/, a room above it";
        }
      }
    }
  }
  EXPECT_GT(files, 100u);  // the walk found the library
}
