// The malformed-input corpus (tests/data/malformed, written by make_cases.py; issue 11): every file
// must be refused by its reader with a message that names the file and says what was expected, and
// nothing may be accepted, crash or exhaust memory.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "tpg/envs/vizdoom/wad.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/config.hpp"
#include "tpg/io/files.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::path(TPG_TEST_DATA_DIR) / "malformed";

// Runs the reader of `kind` on `path`; returns the message of what it throws, or "" if it accepts.
std::string refusal(const std::string& kind, const fs::path& path) {
  try {
    if (kind == "config") {
      tpg::load_config(path);
    } else if (kind == "agent") {
      tpg::read_agent_file(path);
    } else if (kind == "checkpoint") {
      tpg::read_checkpoint(path);
    } else if (kind == "log") {
      tpg::log_before(path, 2);
    } else if (kind == "wad") {
      const tpg::vizdoom::Wad wad = tpg::vizdoom::Wad::open(path.string());
      for (const tpg::vizdoom::TextureDef& def : tpg::vizdoom::decode_texture_defs(wad, "TEXTURE1"))
        tpg::vizdoom::compose_texture(wad, def);
    } else {
      ADD_FAILURE() << "unknown kind " << kind;
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Malformed, EveryFileIsRefusedWithItsMessage) {
  std::ifstream in(kDir / "cases.json");
  ASSERT_TRUE(in) << (kDir / "cases.json");
  const nlohmann::json cases = nlohmann::json::parse(in);
  ASSERT_GE(cases.size(), 40u);
  for (const nlohmann::json& c : cases) {
    const std::string file = c.at("file"), kind = c.at("kind"), expected = c.at("message");
    const fs::path path = kDir / file;
    ASSERT_TRUE(fs::exists(path)) << path;
    const std::string msg = refusal(kind, path);
    ASSERT_FALSE(msg.empty()) << file << " was accepted";
    EXPECT_NE(msg.find(path.string()), std::string::npos) << file << ": the message does not name the file: " << msg;
    EXPECT_NE(msg.find(expected), std::string::npos) << file << ":\n  expected: " << expected << "\n  got:      " << msg;
    EXPECT_EQ(msg.find("[json.exception"), std::string::npos) << file << ": nlohmann's text reached the user: " << msg;
  }
}

TEST(Malformed, TheBaseFilesAreValid) {
  EXPECT_NO_THROW(tpg::read_agent_file(kDir / "base_agent.json"));
  EXPECT_NO_THROW(tpg::read_checkpoint(kDir / "base_checkpoint.json"));
  EXPECT_NO_THROW(tpg::read_checkpoint(kDir / "base_sbb_checkpoint.json"));
}

TEST(Malformed, EndlessAndOversizedFilesAreNotReadWhole) {
  const std::string zero = refusal("config", "/dev/zero");
  EXPECT_NE(zero.find("/dev/zero: larger than the limit of 1048576 bytes"), std::string::npos) << zero;
  const fs::path big = fs::temp_directory_path() / ("tpg_malformed_big_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(big) << "env = \"CartPole-v1\"\n" << std::string(tpg::kMaxConfigBytes, '#') << "\n";
  const std::string msg = refusal("config", big);
  EXPECT_NE(msg.find("larger than the limit"), std::string::npos) << msg;
  fs::remove(big);
  const std::string dir = refusal("agent", kDir);
  EXPECT_NE(dir.find("it is a directory"), std::string::npos) << dir;
}
