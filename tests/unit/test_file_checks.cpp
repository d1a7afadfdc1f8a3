// Agent and checkpoint files: what the readers check beyond the malformed corpus (issue 31): valid
// files still read back to the bytes they were written as, a memory agent's restated fields, the
// byte offset of a byte that is not UTF-8, and the command-line message for too few action registers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "test_util.hpp"
#include "tpg/io/files.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kData = fs::path(TPG_TEST_DATA_DIR);

bool ascii(const std::string& s) {
  for (const char c : s)
    if (static_cast<unsigned char>(c) >= 0x80) return false;
  return true;
}

}  // namespace

TEST(FileChecks, WrittenFilesReadBackToTheirBytes) {
  // The checks refuse nothing the writer makes: a TPGr agent (with BipedalWalker's physics), a GP agent
  // and a TPGr+SBBr checkpoint in its phase read back to the same text.
  for (const fs::path& p : {kData / "export/bipedal_tpgr_seed1.json", kData / "export/bipedal_gp_seed1.json"}) {
    const std::string text = tpg::test::read_text(p);
    const tpg::AgentFile f = tpg::parse_agent_file(text, p.string());
    EXPECT_EQ(tpg::agent_file_json(f, tpg::env_info(f.config.env)), text) << p;
  }
  const fs::path ck = kData / "malformed/base_sbb_checkpoint.json";
  const std::string text = tpg::test::read_text(ck);
  const tpg::CheckpointData c = tpg::parse_checkpoint(text, ck.string());
  EXPECT_EQ(tpg::checkpoint_json(c), text);
  // Before the first generation best_ever is -inf, and uid_counter is the last uid given out (equal to
  // the largest uid of the population when that genome is still alive).
  EXPECT_EQ(c.best_ever, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(c.graph.uid_counter(), 12u);
  EXPECT_EQ(c.sbb.population.uid_counter(), 29u);
}

TEST(FileChecks, MemoryAgentRestatesItsMemoryAndRunsItsMemoryOps) {
  const fs::path base = kData / "malformed/base_agent.json";
  tpg::AgentFile f = tpg::read_agent_file(base);
  f.config.ops.push_back("read");
  f.config.ops.push_back("write");
  f.config.memory.scope = tpg::MemoryScope::kPopulation;
  const tpg::LearnerId l = f.graph.learner_ids().front(), l2 = f.graph.learner_ids().back();
  ASSERT_NE(l, l2);
  f.graph.learner(l).bid.instructions.front().op = tpg::Op::kRead;
  f.graph.learner(l2).bid.instructions.front().op = tpg::Op::kWrite;
  const tpg::EnvInfo env = tpg::env_info(f.config.env);
  const std::string text = tpg::agent_file_json(f, env);
  const tpg::AgentFile back = tpg::parse_agent_file(text, "memory.json");
  EXPECT_EQ(back.graph.learner(l).bid.instructions.front().op, tpg::Op::kRead);
  EXPECT_EQ(back.graph.learner(l2).bid.instructions.front().op, tpg::Op::kWrite);

  // The restated memory must be config_toml's.
  const std::size_t memory = text.find("\"memory\": {");
  ASSERT_NE(memory, std::string::npos);
  std::string other = text;
  const std::size_t columns = other.find("\"columns\": 100", memory);
  ASSERT_NE(columns, std::string::npos);
  other.replace(columns, 14, "\"columns\": 50");
  const std::string msg = tpg::test::thrown<tpg::FileError>([&] { tpg::parse_agent_file(other, "memory.json"); });
  EXPECT_NE(msg.find("memory.json: field 'memory' = {"), std::string::npos) << msg;
  EXPECT_NE(msg.find("disagrees with config_toml (expected {"), std::string::npos) << msg;
  EXPECT_NE(msg.find("\"columns\":100"), std::string::npos) << msg;

  // With the memory on but write left out of the op set, a write is outside the op set.
  f.config.ops.pop_back();
  const std::string no_write = tpg::agent_file_json(f, env);
  const std::string msg2 = tpg::test::thrown<tpg::FileError>([&] { tpg::parse_agent_file(no_write, "memory.json"); });
  EXPECT_NE(msg2.find("= 11 (write) is not in the run's op set (config_toml's ops); expected one of 0 (add), 1 "
                      "(sub), 2 (mul), 3 (div), 5 (neg_if_less), 7 (cos), 10 (read)"),
            std::string::npos)
      << msg2;
}

TEST(FileChecks, BytesThatAreNotUtf8AreNamedByTheirOffset) {
  // A lone continuation byte, a byte never used in UTF-8, an overlong form, a surrogate, a sequence
  // cut off by the end of the file, each after 13 valid bytes.
  for (const std::string bad : {"\x80", "\xFF", "\xC0\x80", "\xED\xA0\x80", "\xE2\x82"}) {
    const std::string text = "{\"a\": \"\xC3\xA9\", \"" + bad;
    const std::string msg = tpg::test::thrown<tpg::FileError>([&] { tpg::parse_agent_file(text, "x.json"); });
    const std::string expected =
        fmt::format("x.json: not valid JSON: byte offset 13 holds 0x{:02X}, which is not UTF-8; expected a UTF-8 text "
                    "file",
                    static_cast<unsigned char>(bad[0]));
    EXPECT_EQ(msg, expected);
  }
  // A syntax error next to valid UTF-8: nlohmann quotes the bytes it read, shown escaped, so every
  // message is ASCII (Python raised an empty RuntimeError for a message that was not UTF-8).
  const std::string msg =
      tpg::test::thrown<tpg::FileError>([] { tpg::parse_checkpoint("{\"a\": \xC3\xA9}", "y.json"); });
  EXPECT_NE(msg.find("y.json: not valid JSON (truncated or corrupt?)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("last read: '\"a\": \\xC3'"), std::string::npos) << msg;
  EXPECT_TRUE(ascii(msg)) << msg;
}

TEST(FileChecks, ExportAndInspectNameTheFileAndActProgRegs) {
  // actProg_regs below the action size: train and export refused it, eval and play read past the
  // registers; now every command refuses the file when it loads it.
  const fs::path agent = kData / "malformed/agent/gp_actProg_regs_2.json";
  const fs::path out = tpg::test::fresh_dir("FileChecks", "export");
  for (const std::string& args :
       {"export " + agent.string() + " -o " + (out / "policy.c").string(), "inspect " + agent.string()}) {
    const tpg::test::CliOutput o = tpg::test::run_tpg(args);
    EXPECT_GT(o.status, 0) << args;  // exited, refusing
    EXPECT_NE(o.text.find(agent.string() + ": field 'actProg_regs' = 2 is smaller than the action size of "
                                           "BipedalWalker-v3"),
              std::string::npos)
        << o.text;
  }
  EXPECT_FALSE(fs::exists(out / "policy.c"));
}

// The nesting limit at its boundary (kMaxJsonDepth = 32, checked while parsing: a container may open
// at depth 32, nothing may sit at depth 33), for arrays, objects and values: the limit the parse
// callback had before the loader moved to a SAX handler (issue 31, docs/benchmarks.md 18).
TEST(FileChecks, JsonNestingLimitHoldsAtItsBoundary) {
  auto message = [](const std::string& text) {
    return tpg::test::thrown<tpg::FileError>([&] { tpg::parse_agent_file(text, "deep.json"); });
  };
  const std::string deeper = "nested deeper than 32 levels";
  auto arrays = [](int n, const std::string& inner) { return std::string(n, '[') + inner + std::string(n, ']'); };
  auto objects = [](int n, const std::string& inner) {
    std::string s;
    for (int k = 0; k < n; ++k) s += "{\"a\":";
    return s + inner + std::string(n, '}');
  };
  // 33 containers, the innermost empty: parsed (and then refused as no tpg file, for another reason).
  EXPECT_EQ(message(arrays(33, "")).find(deeper), std::string::npos) << message(arrays(33, ""));
  EXPECT_EQ(message(objects(32, "{}")).find(deeper), std::string::npos) << message(objects(32, "{}"));
  // A value, key or container one level further down is refused by the limit.
  EXPECT_NE(message(arrays(33, "1")).find(deeper), std::string::npos) << message(arrays(33, "1"));
  EXPECT_NE(message(arrays(34, "")).find(deeper), std::string::npos) << message(arrays(34, ""));
  EXPECT_NE(message(objects(33, "{}")).find(deeper), std::string::npos) << message(objects(33, "{}"));
  EXPECT_NE(message(objects(33, "1")).find(deeper), std::string::npos) << message(objects(33, "1"));
}
