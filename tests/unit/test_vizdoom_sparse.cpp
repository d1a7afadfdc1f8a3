// Sparse frames (issue 34): the renderer draws only the pixels an agent's programs read, each one
// bit-identical to the full frame's, and training gives the same files with and without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "run_checks.hpp"
#include "test_util.hpp"
#include "tpg/envs/vizdoom/art.hpp"
#include "tpg/envs/vizdoom/game.hpp"
#include "tpg/envs/vizdoom/renderer.hpp"
#include "tpg/envs/vizdoom/vizdoom_env.hpp"
#include "tpg/eval/observed_inputs.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/config.hpp"

namespace tpg {
namespace {

namespace fs = std::filesystem;
using vizdoom::Scenario;

/// Pixel sets of several shapes: scattered (as an agent's inputs), dense, whole rows and columns
/// (every span and wall column end), the status bar, everything, nothing.
std::vector<std::uint32_t> pixel_set(int kind, int w, int h, std::mt19937_64& rng) {
  const std::uint32_t n = static_cast<std::uint32_t>(w * h);
  std::vector<std::uint32_t> p;
  std::uniform_int_distribution<std::uint32_t> any(0, n - 1);
  switch (kind % 6) {
    case 0:
      for (int k = 0; k < 300; ++k) p.push_back(any(rng));
      break;
    case 1:
      for (int k = 0; k < 4000; ++k) p.push_back(any(rng));
      p.push_back(n + 5);  // past the frame: ignored
      break;
    case 2: {
      const std::uint32_t x = static_cast<std::uint32_t>(rng() % static_cast<std::uint64_t>(w));
      const std::uint32_t y = static_cast<std::uint32_t>(rng() % static_cast<std::uint64_t>(h));
      for (std::uint32_t r = 0; r < static_cast<std::uint32_t>(h); ++r) p.push_back(r * static_cast<std::uint32_t>(w) + x);
      for (std::uint32_t c = 0; c < static_cast<std::uint32_t>(w); ++c) p.push_back(y * static_cast<std::uint32_t>(w) + c);
      p.push_back(0);
      p.push_back(0);  // a repeat
      break;
    }
    case 3:
      for (std::uint32_t i = n - static_cast<std::uint32_t>(w) * 25; i < n; i += 3) p.push_back(i);
      break;
    case 4:
      for (std::uint32_t i = 0; i < n; ++i) p.push_back(n - 1 - i);  // all, in reverse order
      break;
    default:
      break;  // none
  }
  return p;
}

// Every scenario at both widths, sims 1 (screen flashes) and 2, random buttons: a renderer drawing a
// pixel set gives exactly the full renderer's palette index and packed value at each of its pixels,
// and leaves every other pixel as it was.
TEST(VizdoomSparse, NamedPixelsAreTheFullFramesPixels) {
  const auto art = vizdoom::default_art();
  std::mt19937_64 rng(7);
  int compared_frames = 0;
  for (const Scenario sc : {Scenario::kBasic, Scenario::kDefendCenter, Scenario::kDefendLine,
                            Scenario::kHealthGathering, Scenario::kTakeCover}) {
    for (const int width : {160, 320}) {
      for (const double sim : {1.0, 2.0}) {
        VizdoomEnv env(sc, {{"width", width}, {"sim", sim}});
        const int w = width, h = width * 3 / 4;
        std::vector<double> obs(env.info().observation.dim);
        vizdoom::DoomRenderer full(art, w, h), sparse(art, w, h);
        std::vector<double> packed_full(obs.size()), packed_sparse(obs.size(), -1.0);
        env.reset(static_cast<std::uint64_t>(width + sim), obs);
        std::vector<std::uint32_t> set;
        for (int t = 0; t < 72; ++t) {
          if (t % 12 == 0) {
            set = pixel_set(t / 12, w, h, rng);
            sparse.set_pixels(set);
          }
          vizdoom::DoomScene scene;
          env.game().scene(scene);
          full.render(scene);
          const std::vector<std::uint8_t> before(sparse.indexed(), sparse.indexed() + w * h);
          sparse.render(scene);
          full.packed(packed_full);
          std::vector<double> packed_before = packed_sparse;
          sparse.packed(packed_sparse);
          std::vector<bool> named(static_cast<std::size_t>(w * h), false);
          for (const std::uint32_t i : set)
            if (i < named.size()) named[i] = true;
          std::size_t wrong = 0, touched = 0;
          for (std::size_t i = 0; i < named.size(); ++i) {
            if (named[i]) {
              wrong += sparse.indexed()[i] != full.indexed()[i] || packed_sparse[i] != packed_full[i];
            } else {
              touched += sparse.indexed()[i] != before[i] || packed_sparse[i] != packed_before[i];
            }
          }
          ASSERT_EQ(wrong, 0u) << env.info().id << " width " << w << " sim " << sim << " step " << t;
          ASSERT_EQ(touched, 0u) << env.info().id << " width " << w << " sim " << sim << " step " << t;
          ++compared_frames;
          Action a;
          a.buttons = rng() & 63u;
          const StepResult r = env.step(a, obs);
          if (r.terminated || r.truncated) env.reset(rng() % 1000, obs);
        }
      }
    }
  }
  EXPECT_EQ(compared_frames, 5 * 2 * 2 * 72);
}

// Frames on demand: after prepare(), pixel(i) is the full frame's palette index at every pixel and
// packed_pixels_once writes its packed value, in every scenario at both widths, both sims and both status bars,
// with random buttons (sprites, flashes, the gun and its flash, the bar's digits and face change).
TEST(VizdoomSparse, PixelsOnDemandAreTheFullFramesPixels) {
  const auto art = vizdoom::default_art();
  std::mt19937_64 rng(9);
  int compared_frames = 0;
  for (const Scenario sc : {Scenario::kBasic, Scenario::kDefendCenter, Scenario::kDefendLine,
                            Scenario::kHealthGathering, Scenario::kTakeCover}) {
    for (const int width : {160, 320}) {
      for (const double sim : {1.0, 2.0}) {
        VizdoomEnv env(sc, {{"width", width}, {"sim", sim}});
        const int w = width, h = width * 3 / 4;
        const int bar = vizdoom::status_bar_rows(w, static_cast<std::uint32_t>(sim));
        std::vector<double> obs(env.info().observation.dim);
        vizdoom::DoomRenderer full(art, w, h, bar), lazy(art, w, h, bar);
        std::vector<double> packed_full(obs.size()), packed_lazy(obs.size(), -1.0);
        env.reset(static_cast<std::uint64_t>(width + sim) + 3, obs);
        for (int t = 0; t < 60; ++t) {
          vizdoom::DoomScene scene;
          env.game().scene(scene);
          full.render(scene);
          full.packed(packed_full);
          lazy.prepare(scene);
          std::size_t wrong = 0;
          for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(w * h); ++i)
            wrong += lazy.pixel(i) != full.indexed()[i];
          ASSERT_EQ(wrong, 0u) << env.info().id << " width " << w << " sim " << sim << " step " << t;
          const std::vector<std::uint32_t> set = pixel_set(t, w, h, rng);
          std::fill(packed_lazy.begin(), packed_lazy.end(), -1.0);
          std::vector<std::uint32_t> marks(packed_lazy.size(), 0u);
          lazy.packed_pixels_once(set, marks.data(), 1, packed_lazy.data());
          for (const std::uint32_t i : set)
            if (i < packed_lazy.size()) {
              ASSERT_EQ(packed_lazy[i], packed_full[i]) << env.info().id << " step " << t << " pixel " << i;
            }
          ++compared_frames;
          Action a;
          a.buttons = rng() & 63u;
          const StepResult r = env.step(a, obs);
          if (r.terminated || r.truncated) env.reset(rng() % 1000, obs);
        }
      }
    }
  }
  EXPECT_EQ(compared_frames, 5 * 2 * 2 * 60);
}

// The environment's own observations: observe_only writes the named inputs exactly as a full
// observation, observe_all goes back to full frames.
TEST(VizdoomSparse, ObserveOnlyWritesTheNamedInputsExactly) {
  std::mt19937_64 rng(11);
  for (const Scenario sc : {Scenario::kDefendCenter, Scenario::kHealthGathering}) {
    VizdoomEnv a(sc, {}), b(sc, {}), c(sc, {});
    std::vector<double> oa(a.info().observation.dim), ob(oa.size()), oc(oa.size(), -1.0);
    std::vector<std::uint32_t> in;
    for (int k = 0; k < 500; ++k) in.push_back(static_cast<std::uint32_t>(rng() % oa.size()));
    sort_distinct(in);
    b.observe_only(in);
    c.observe_on_demand();  // frames on demand: nothing is written until fill
    a.reset(4, oa);
    b.reset(4, ob);
    c.reset(4, oc);
    ASSERT_EQ(std::count(oc.begin(), oc.end(), -1.0), static_cast<std::ptrdiff_t>(oc.size()));
    for (int t = 0; t < 60; ++t) {
      // In two requests, the second overlapping the first (as a decision's teams do), one past the end.
      const std::vector<std::uint32_t> first(in.begin(), in.begin() + 300), second(in.begin() + 200, in.end());
      c.fill(first);
      c.fill(second);
      c.fill(std::vector<std::uint32_t>{static_cast<std::uint32_t>(oc.size()) + 3});
      for (const std::uint32_t i : in) {
        ASSERT_EQ(oa[i], ob[i]) << a.info().id << " step " << t << " input " << i;
        ASSERT_EQ(oa[i], oc[i]) << a.info().id << " on demand, step " << t << " input " << i;
      }
      if (t == 40) b.observe_all();
      if (t > 40) {
        ASSERT_EQ(oa, ob) << "after observe_all, step " << t;
      }
      Action act;
      act.buttons = rng() & 63u;
      const StepResult ra = a.step(act, oa), rb = b.step(act, ob), rc = c.step(act, oc);
      ASSERT_EQ(ra.reward, rb.reward);
      ASSERT_EQ(ra.reward, rc.reward);
      if (ra.terminated || ra.truncated) break;
    }
  }
}

// The inputs a policy reads: the input operands of its effective bid and action programs, sorted
// and distinct; register operands, memory ops and neg (which ignores its source) read none.
TEST(ObservedInputs, AreTheInputOperandsOfTheEffectiveCode) {
  auto ins = [](Op op, Mode mode, std::uint32_t src) {
    return ExecInstruction{src, 0, static_cast<std::uint8_t>(2u * static_cast<unsigned>(op) + static_cast<unsigned>(mode))};
  };
  const std::vector<ExecInstruction> bid = {ins(Op::kAdd, Mode::kInput, 900), ins(Op::kSub, Mode::kRegister, 3),
                                            ins(Op::kNeg, Mode::kInput, 77), ins(Op::kCos, Mode::kInput, 12),
                                            ins(Op::kAdd, Mode::kInput, 900)};
  const std::vector<ExecInstruction> act = {ins(Op::kRead, Mode::kRegister, 5), ins(Op::kWrite, Mode::kRegister, 8),
                                            ins(Op::kMul, Mode::kInput, 4)};
  Policy p;
  Policy::LearnerNode a{}, b{};
  a.bid = bid.data();
  a.bid_len = static_cast<std::uint32_t>(bid.size());
  a.type = ActionType::kAtomic;
  b.bid = bid.data();
  b.bid_len = 2;
  b.type = ActionType::kProgram;
  b.act = act.data();
  b.act_len = static_cast<std::uint32_t>(act.size());
  p.learners = {a, b};
  std::vector<std::uint32_t> out = {19199};  // appended to, not replaced
  append_observed_inputs(p, out);
  sort_distinct(out);
  EXPECT_EQ(out, (std::vector<std::uint32_t>{4, 12, 900, 19199}));
}

// A small chapter 5 run (two tasks, the shared population memory, TPGr) trains to the same files
// whether the runners render full frames or draw each decision's pixels on demand; and a TPGd run
// with shared episodes (whose groups of agents decide on one frame) does too.
TEST(VizdoomSparse, TrainingGivesTheSameFilesWithFullFrames) {
  const std::string text =
      "algorithm = \"tpg\"\naction = \"program\"\nseed = 5\nN = 12\nG = 4\ne = 1\ntau = 2\nR = 2\n"
      "team_min = 4\nteam_maxInit = 6\nteam_max = 8\nprog_maxInit = 96\nactProg_maxInit = 96\ncheckpoint_every = 0\n"
      "top_k = 3\nops = \"memory\"\nmemory_scope = \"population\"\n"
      "[[tasks]]\nenv = \"VizdoomDefendCenter-v0\"\nenv_params = { timeout = 240 }\n"
      "[[tasks]]\nenv = \"VizdoomHealthGathering-v0\"\nenv_params = { timeout = 240 }\n";
  const RunConfig cfg = parse_config(text, "sparse.toml");
  const fs::path sparse = test::fresh_dir("vizdoom_sparse", "sparse"), full = test::fresh_dir("vizdoom_sparse", "full");
  ASSERT_TRUE(sparse_observations());
  {
    Trainer t(cfg, sparse, 2);
    t.run();
  }
  set_sparse_observations(false);
  {
    Trainer t(cfg, full, 2);
    t.run();
  }
  set_sparse_observations(true);
  test::expect_same_run_files(sparse, full, 3);
  fs::remove_all(sparse);
  fs::remove_all(full);

  const RunConfig shared = parse_config(
      "algorithm = \"tpg\"\naction = \"discrete\"\nseed = 2\nN = 16\nG = 4\ne = 2\nteam_maxInit = 4\n"
      "prog_maxInit = 64\ncheckpoint_every = 0\nshare_episodes = true\nenv = \"VizdoomBasic-v0\"\n",
      "shared.toml");
  const fs::path on = test::fresh_dir("vizdoom_sparse", "shared_on"), off = test::fresh_dir("vizdoom_sparse", "shared_off");
  {
    Trainer t(shared, on, 2);
    t.run();
  }
  set_sparse_observations(false);
  {
    Trainer t(shared, off, 2);
    t.run();
  }
  set_sparse_observations(true);
  test::expect_same_run_files(on, off);
  fs::remove_all(on);
  fs::remove_all(off);
}

}  // namespace
}  // namespace tpg
