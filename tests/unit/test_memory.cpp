// Probabilistic indexed memory (thesis 5.4, eq. 5.1; tpg-semantics.md section 7): the write profile
// against eq. 5.1 in both write rules, reads reaching every cell, effective code equal to full
// execution with read and write, the config keys, and training with memory: the same files with 1
// and 2 threads and across a resume, in every scope.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run_checks.hpp"
#include "test_util.hpp"
#include "tpg/core/interpreter.hpp"
#include "tpg/core/memory.hpp"
#include "tpg/core/mutation.hpp"
#include "tpg/core/program.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/evolve/variation.hpp"
#include "tpg/io/config.hpp"
#include "tpg/io/files.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

using test::read_text;

// Chi-square statistic of per-unit write counts against n trials of probability p[k] each.
double chi_square(const std::vector<double>& counts, const std::vector<double>& p, double n) {
  double x2 = 0;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const double e = n * p[k];
    x2 += (counts[k] - e) * (counts[k] - e) / (e * (1 - p[k]));
  }
  return x2;
}

}  // namespace

TEST(IndexedMemory, ColumnOffsetsPairAroundTheCentre) {
  // Columns L/2-1-c and L/2+c share offset c (eq. 5.1's L/2 +- c).
  EXPECT_EQ(column_offset(49, 100), 0u);
  EXPECT_EQ(column_offset(50, 100), 0u);
  EXPECT_EQ(column_offset(0, 100), 49u);
  EXPECT_EQ(column_offset(99, 100), 49u);
  const MemoryLayout m = make_memory_layout(100, 8, MemoryWrite::kColumn, MemoryProfile::kQuadratic, 0.25, 0.01);
  EXPECT_DOUBLE_EQ(m.probability[50], 0.25);
  EXPECT_DOUBLE_EQ(m.probability[99], 0.25 - 0.49 * 0.49);
  const MemoryLayout c = make_memory_layout(10, 2, MemoryWrite::kColumn, MemoryProfile::kCauchy, 0, 0);
  EXPECT_DOUBLE_EQ(c.probability[5], 1 / M_PI);
  EXPECT_DOUBLE_EQ(c.probability[7], 1 / (M_PI * 5));
  const MemoryLayout h = make_memory_layout(10, 2, MemoryWrite::kColumn, MemoryProfile::kCauchyNarrow, 0, 0);
  EXPECT_DOUBLE_EQ(h.probability[4], 0.25 / (0.5 * M_PI * 0.25));
}

// 10^5 writes on the default 100 x 8 memory: the empirical write rate of each column (column rule) or
// each cell (cell rule) against eq. 5.1, by a chi-square test at a fixed seed (99.9 % critical values:
// 100 degrees of freedom 149.4, 800 degrees about 924).
TEST(IndexedMemory, WriteProfileFollowsEquation51InBothRules) {
  for (const MemoryWrite rule : {MemoryWrite::kColumn, MemoryWrite::kCell}) {
    const MemoryLayout L = make_memory_layout(100, 8, rule, MemoryProfile::kQuadratic, 0.25, 0.01);
    std::vector<double> cells(L.cells(), 0.0);
    MemoryView v{&L, cells.data(), memory_stream(42)};
    const int n = 100000;
    std::vector<double> col_count(100, 0), cell_count(L.cells(), 0);
    std::vector<double> reg(8);
    std::uint64_t partial = 0;
    for (int w = 1; w <= n; ++w) {
      std::fill(reg.begin(), reg.end(), static_cast<double>(w));
      memory_write(v, reg.data(), 8);
      for (std::uint32_t c = 0; c < 100; ++c) {
        std::uint32_t hit = 0;
        for (std::uint32_t r = 0; r < 8; ++r)
          if (cells[c * 8 + r] == w) {
            ++cell_count[c * 8 + r];
            ++hit;
          }
        col_count[c] += hit == 8;
        partial += hit > 0 && hit < 8;
      }
    }
    if (rule == MemoryWrite::kColumn) {
      EXPECT_EQ(partial, 0u) << "a column write wrote part of a column";
      EXPECT_LT(chi_square(col_count, L.probability, n), 149.4);
    } else {
      EXPECT_GT(partial, 1000u) << "cells of a column were not decided separately";
      std::vector<double> p;
      for (std::uint32_t k = 0; k < L.cells(); ++k) p.push_back(L.probability[k / 8]);
      EXPECT_LT(chi_square(cell_count, p, n), 924.0);
    }
  }
}

// A program with fewer registers than MaxReg fills the first cells of a column.
TEST(IndexedMemory, ShortRegisterFilesFillTheFirstCells) {
  const MemoryLayout L = make_memory_layout(2, 8, MemoryWrite::kColumn, MemoryProfile::kQuadratic, 1.0, 0.0);
  std::vector<double> cells(L.cells(), -1.0);
  MemoryView v{&L, cells.data(), memory_stream(1)};
  const double reg[7] = {1, 2, 3, 4, 5, 6, 7};
  memory_write(v, reg, 7);  // probability 1 for both columns
  for (std::uint32_t c = 0; c < 2; ++c) {
    for (std::uint32_t r = 0; r < 7; ++r) EXPECT_EQ(cells[c * 8 + r], r + 1);
    EXPECT_EQ(cells[c * 8 + 7], -1.0);
  }
}

// Deferred writes (PendingWrites, issue 15 item 3): a random mix of writes of 7 and 8 registers and
// reads, with the stream sometimes holding a buffered half draw, gives bit for bit the reads, the
// cells and the stream state of writes done at once, in both rules and both shapes, across the
// record's own flushes (more than 4096 writes) and an explicit flush mid-way.
TEST(IndexedMemory, DeferredWritesEqualImmediateWritesBitForBit) {
  for (const MemoryWrite rule : {MemoryWrite::kColumn, MemoryWrite::kCell})
    for (const MemoryProfile shape : {MemoryProfile::kQuadratic, MemoryProfile::kCauchy}) {
      SCOPED_TRACE(std::string(to_string(rule)) + " " + to_string(shape));
      const MemoryLayout L = make_memory_layout(100, 8, rule, shape, 0.25, 0.01);
      std::vector<double> eager(L.cells(), 0.0), lazy(L.cells(), 0.0);
      MemoryView a{&L, eager.data(), memory_stream(42)};
      MemoryView b{&L, lazy.data(), memory_stream(42)};
      PendingWrites pending;
      b.pending = &pending;
      Rng script(7);
      double reg[8];
      std::size_t reads = 0, differing = 0;
      for (int op = 0; op < 12000; ++op) {
        const std::uint64_t kind = script.next_uint64() % 10;
        if (kind < 5) {
          for (double& r : reg) r = script.uniform(-1, 1);
          const std::uint32_t n = script.next_uint64() % 2 ? 8 : 7;
          memory_write(a, reg, n);
          memory_write(b, reg, n);
        } else if (kind < 9) {
          const auto cell = static_cast<std::uint32_t>(script.next_uint64() % L.cells());
          const double x = memory_read(a, cell), y = memory_read(b, cell);
          ++reads;
          if (std::bit_cast<std::uint64_t>(x) != std::bit_cast<std::uint64_t>(y)) ++differing;
        } else {
          // A stray half draw on both streams: the next write starts on a buffered uint32.
          EXPECT_EQ(a.rng.next_uint32(), b.rng.next_uint32());
        }
        if (op == 6000) memory_flush(b);
      }
      EXPECT_EQ(differing, 0u) << "of " << reads << " reads";
      memory_flush(b);
      EXPECT_TRUE(pending.entries.empty());
      for (std::uint32_t c = 0; c < L.cells(); ++c)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(eager[c]), std::bit_cast<std::uint64_t>(lazy[c])) << "cell " << c;
      EXPECT_EQ(a.rng, b.rng);
    }
}

// A program reads the cells its instructions name, the same few every decision. Reads of five cells
// (an outer column, written rarely, among them) between writes give, bit for bit, what writes done at
// once give, the record emptied now and then as an episode's end empties it.
TEST(IndexedMemory, RepeatedReadsOfTheSameCellsEqualImmediateWrites) {
  for (const MemoryWrite rule : {MemoryWrite::kColumn, MemoryWrite::kCell}) {
    SCOPED_TRACE(to_string(rule));
    const MemoryLayout L = make_memory_layout(100, 8, rule, MemoryProfile::kQuadratic, 0.25, 0.01);
    std::vector<double> eager(L.cells(), 0.0), lazy(L.cells(), 0.0);
    MemoryView a{&L, eager.data(), memory_stream(5)};
    MemoryView b{&L, lazy.data(), memory_stream(5)};
    PendingWrites pending;
    b.pending = &pending;
    const std::uint32_t read_cells[] = {0, 3, 50 * 8 + 1, 49 * 8 + 7, 99 * 8 + 2};
    Rng script(11);
    double reg[8];
    std::size_t reads = 0, differing = 0, changed = 0;
    std::vector<double> last(std::size(read_cells), 0.0);
    for (int op = 0; op < 6000; ++op) {
      if (script.next_uint64() % 3 == 0) {
        for (double& r : reg) r = script.uniform(-1, 1);
        memory_write(a, reg, 8);
        memory_write(b, reg, 8);
      } else {
        for (std::size_t i = 0; i < std::size(read_cells); ++i) {
          const double x = memory_read(a, read_cells[i]), y = memory_read(b, read_cells[i]);
          ++reads;
          if (std::bit_cast<std::uint64_t>(x) != std::bit_cast<std::uint64_t>(y)) ++differing;
          if (x != last[i]) ++changed;
          last[i] = x;
        }
      }
      if (op % 1000 == 999) memory_flush(b);
    }
    EXPECT_EQ(differing, 0u) << "of " << reads << " reads";
    EXPECT_GT(changed, 100u);  // the cells read do change between reads
    memory_flush(b);
    for (std::uint32_t c = 0; c < L.cells(); ++c)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(eager[c]), std::bit_cast<std::uint64_t>(lazy[c])) << "cell " << c;
    EXPECT_EQ(a.rng, b.rng);
  }
}

TEST(IndexedMemory, SkipAndPeekMatchDrawing) {
  for (std::uint64_t n : {0ull, 1ull, 2ull, 3ull, 799ull, 800ull, 2047ull, 2048ull, 2049ull, 5000ull})
    for (bool buffered : {false, true}) {
      Rng drawn = memory_stream(3), skipped = memory_stream(3);
      if (buffered) {
        drawn.next_uint32();
        skipped.next_uint32();
      }
      const NumpyGenerator::Position start = skipped.position();
      for (std::uint64_t k = 0; k < n; ++k)
        EXPECT_EQ(skipped.peek_uint32(start, k), drawn.next_uint32()) << n << " " << k;
      skipped.skip_uint32(n);
      EXPECT_EQ(skipped, drawn) << n << (buffered ? " buffered" : "");
      EXPECT_EQ(skipped.next_uint32(), drawn.next_uint32());
    }
}

// READ: register[dest] = cell (src mod L * MaxReg), every one of the L x MaxReg cells reachable (not
// PyTPG's 8 of 100 columns), and a read's src range covers the cells when the memory is on.
TEST(IndexedMemory, ReadsReachEveryCell) {
  const MemoryLayout L = make_memory_layout(100, 8, MemoryWrite::kColumn, MemoryProfile::kQuadratic, 0.25, 0.01);
  std::vector<double> cells(L.cells());
  for (std::size_t k = 0; k < cells.size(); ++k) cells[k] = static_cast<double>(k) + 0.5;
  MemoryView v{&L, cells.data(), memory_stream(1)};
  ProgramShape shape{4, 8, 1, RegisterMode::kDecision, L.cells()};
  std::vector<bool> reached(L.cells(), false);
  for (std::uint32_t src = 0; src < 2 * L.cells(); ++src) {
    Program p;
    Instruction i;
    i.op = Op::kRead;
    i.dest = 0;
    i.src = src;
    i.mode = src % 2 ? Mode::kInput : Mode::kRegister;  // the mode does not matter for read
    p.instructions = {i};
    compile(p, shape);
    ASSERT_EQ(p.effective.size(), 1u);
    double reg[8] = {};
    const double in[4] = {};
    execute(p, reg, in, &v);
    ASSERT_EQ(reg[0], (src % L.cells()) + 0.5);
    reached[static_cast<std::size_t>(reg[0])] = true;
  }
  EXPECT_EQ(std::count(reached.begin(), reached.end(), true), static_cast<long>(L.cells()));
  // Variation draws src over the cells when the memory is on (CartPole: 4 inputs, 8 registers).
  const RunConfig cfg = parse_config(
      "env = \"CartPole-v1\"\naction = \"discrete\"\nops = \"memory\"\nmemory_scope = \"episode\"\n", "t.toml");
  const VariationContext vc = make_variation_context(cfg, env_info(cfg.env));
  EXPECT_EQ(vc.bid_variation.src_range, 800u);
  EXPECT_EQ(vc.bid_shape.memory_cells, 800u);
}

// Effective code == full execution, bit for bit, with read and write in the op set: registers and the
// memory after every call of 50-call episodes, in both register modes. A write is a side effect that
// reads every register, a read defines its destination.
TEST(IndexedMemory, EffectiveCodeMatchesFullExecutionWithMemoryOps) {
  const MemoryLayout L = make_memory_layout(6, 8, MemoryWrite::kCell, MemoryProfile::kQuadratic, 0.6, 0.1);
  int with_introns = 0, programs = 0, wrote = 0;
  for (const RegisterMode mode : {RegisterMode::kDecision, RegisterMode::kEpisode}) {
    for (std::uint64_t n = 0; n < 1500; ++n) {
      Rng rng = make_stream(21, Purpose::kInitialPopulation, mode == RegisterMode::kEpisode, n);
      const std::uint32_t registers = 1 + static_cast<std::uint32_t>(rng.index(8));
      const std::uint32_t outputs = 1 + static_cast<std::uint32_t>(rng.index(registers));
      ProgramVariation v;
      v.ops = resolve_ops({"add", "sub", "mul", "div", "neg_if_less", "cos", "read", "write"});
      v.num_registers = registers;
      v.src_range = L.cells() + 7;
      v.max_init = 30;
      Program p;
      p.instructions = random_program(v, rng);
      const ProgramShape shape{3, registers, outputs, mode, L.cells()};
      compile(p, shape);
      const std::vector<ExecInstruction> full = lower_all(p.instructions, shape);
      with_introns += p.effective.size() < full.size();
      ++programs;
      wrote += writes_memory(p);
      std::vector<double> ma(L.cells(), 0.0), mb(L.cells(), 0.0), ra(registers, 0.0), rb(registers, 0.0);
      MemoryView va{&L, ma.data(), memory_stream(n)}, vb{&L, mb.data(), memory_stream(n)};
      for (int t = 0; t < 50; ++t) {
        const double in[3] = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
        if (mode == RegisterMode::kDecision) {
          std::fill(ra.begin(), ra.end(), 0.0);
          std::fill(rb.begin(), rb.end(), 0.0);
        }
        execute(full.data(), full.size(), ra.data(), in, &va);
        execute(p.effective.data(), p.effective.size(), rb.data(), in, &vb);
        for (std::uint32_t k = 0; k < outputs; ++k)
          ASSERT_EQ(std::bit_cast<std::uint64_t>(ra[k]), std::bit_cast<std::uint64_t>(rb[k])) << n << " call " << t;
        for (std::size_t k = 0; k < ma.size(); ++k)
          ASSERT_EQ(std::bit_cast<std::uint64_t>(ma[k]), std::bit_cast<std::uint64_t>(mb[k]))
              << n << " call " << t << " cell " << k;
      }
    }
  }
  EXPECT_GT(with_introns, programs / 4);
  EXPECT_GT(wrote, programs / 4);
}

TEST(IndexedMemory, ConfigKeysAndRefusals) {
  // Off by default, and then no memory key is written (files of runs without memory are unchanged).
  const RunConfig off = parse_config("", "t.toml");
  EXPECT_FALSE(off.memory.on());
  EXPECT_EQ(to_toml(off).find("memory_"), std::string::npos);
  const RunConfig on = parse_config(
      "ops = \"memory\"\nmemory_scope = \"population\"\nmemory_chains = 4\nmemory_columns = 20\nprofile = "
      "\"thesis-text\"\n",
      "t.toml");
  EXPECT_EQ(on.memory.write, MemoryWrite::kColumn);  // the thesis: whole columns
  EXPECT_EQ(parse_config("ops = \"memory\"\nmemory_scope = \"agent\"\n", "t.toml").memory.write, MemoryWrite::kCell);
  EXPECT_EQ(parse_config(to_toml(on), "round.toml"), on);
  // A memory key set while the memory is off still round-trips (found by fuzz_config), and so does
  // distinct_actions set away from its profile default on a TPGr run.
  for (const char* text :
       {"memory_beta = 0", "memory_chains = 3", "profile = \"thesis-text\"\nmemory_write = \"cell\"",
        "distinct_actions = \"kept\"", "profile = \"thesis-text\"\ndistinct_actions = \"initial\""}) {
    const RunConfig c = parse_config(text, "t.toml");
    EXPECT_EQ(parse_config(to_toml(c), "round.toml"), c) << text;
  }
  auto error = [](const std::string& text) {
    try {
      parse_config(text, "m.toml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(parse_config("ops = \"memory\"", "t.toml").memory.scope, MemoryScope::kPopulation);  // spec default
  const std::string refused = error("ops = \"memory\"\nmemory_scope = \"off\"");
  EXPECT_NE(refused.find("m.toml: key 'ops' includes the memory ops read / write, but memory_scope = \"off\""),
            std::string::npos)
      << refused;
  EXPECT_NE(error("memory_scope = \"episode\"\nmemory_columns = 7").find("key 'memory_columns' = 7 is out of range"),
            std::string::npos);
  EXPECT_NE(error("memory_scope = \"everywhere\"").find("key 'memory_scope'"), std::string::npos);
  EXPECT_NE(error("memory_chains = 0").find("key 'memory_chains' = 0 is out of range"), std::string::npos);
}

namespace {

std::string memory_run(const std::string& scope) {
  return "env = \"CartPole-v1\"\naction = \"discrete\"\nops = \"memory\"\nmemory_scope = \"" + scope +
         "\"\nmemory_columns = 10\nmemory_chains = 3\nN = 16\nG = 8\ne = 2\nframes = 60\nprog_maxInit = 16\n"
         "rampancy = [3, 1, 2]\ncheckpoint_every = 0\nseed = 5\n";
}

}  // namespace

// Training with the memory in every scope: the same files with 1 and 2 threads and across a resume
// in the middle of the run (the chains' memories live in the checkpoint); in population scope the
// chains actually hold what the agents wrote.
TEST(IndexedMemory, TrainingIsIdenticalAcrossThreadsAndResumeInEveryScope) {
  for (const std::string scope : {"population", "agent", "episode"}) {
    const RunConfig cfg = parse_config(memory_run(scope), "t.toml");
    test::RunIdentity opt;
    opt.stop = 4;
    opt.after_first = [&](Trainer& t, const fs::path& a) {
      if (scope == "population") {
        ASSERT_EQ(t.memory_chains().size(), 3u);
        std::size_t nonzero = 0;
        for (const auto& chain : t.memory_chains())
          for (double x : chain) nonzero += x != 0.0;
        EXPECT_GT(nonzero, 0u) << "no agent wrote to the population's memory";
        // memory.json, the snapshot `tpg eval --memory` starts from, holds the chains.
        EXPECT_EQ(read_memory_snapshot(a / "memory.json", 10, cfg.evo.prog_regs), t.memory_chains());
        try {
          read_memory_snapshot(a / "memory.json", 12, cfg.evo.prog_regs);
          ADD_FAILURE() << "a snapshot of another shape was accepted";
        } catch (const FileError& e) {
          EXPECT_NE(std::string(e.what()).find("memory.json: a 10 x 8 memory, but the agent's memory is 12 columns"),
                    std::string::npos)
              << e.what();
        }
        // Evaluation from the snapshot differs from the cold start only in the start memory.
        EvalMemory cold(cfg), warm(cfg);
        warm.set_start(t.memory_chains()[0]);
        std::vector<double> c1, c2;
        MemoryView v1, v2;
        cold.cold(3, c1, v1);
        warm.cold(3, c2, v2);
        EXPECT_EQ(c1, std::vector<double>(80, 0.0));
        EXPECT_EQ(c2, t.memory_chains()[0]);
        EXPECT_EQ(v1.rng.next_uint64(), v2.rng.next_uint64());
      }
    };
    test::expect_thread_and_resume_identical(
        cfg, "memory_" + scope,
        [&](const fs::path& a) {
          const std::string ck = read_text(a / "checkpoint.json");
          EXPECT_EQ(ck.find("\"memory_chains\"") != std::string::npos, scope == "population") << scope;
          EXPECT_EQ(fs::exists(a / "memory.json"), scope == "population") << scope;
          const std::string champ = read_text(a / "champion.json");
          EXPECT_NE(champ.find("\"scope\": \"" + scope + "\""), std::string::npos) << scope;
          // The champion file reloads and plays (from a cold memory).
          const AgentFile f = read_agent_file(a / "champion.json");
          EXPECT_EQ(f.config.memory, cfg.memory);
        },
        opt);
  }
}

// The memory changes what agents do: the same run without the memory scope on (reads and writes
// leave registers unchanged) gives different results, so the memory is really read.
TEST(IndexedMemory, MemoryIsReadDuringTraining) {
  const RunConfig with = parse_config(memory_run("population"), "t.toml");
  const fs::path a = test::fresh_dir("memory", "with");
  {
    Trainer t(with, a, 2);
    t.run();
  }
  RunConfig episode = with;
  episode.memory.scope = MemoryScope::kEpisode;
  const fs::path b = test::fresh_dir("memory", "episode_cmp");
  {
    Trainer t(episode, b, 2);
    t.run();
  }
  EXPECT_NE(test::log_without_timing(a / "log.csv"), test::log_without_timing(b / "log.csv"));
  fs::remove_all(a);
  fs::remove_all(b);
}
