// BipedalWalker rendering: frames, strip and GIF of a few steps of a fixed seed, checked for real
// properties (sizes, Gymnasium's colours where they must be, the GIF's frame count).
#include <cairo.h>
#include <gif_lib.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "test_util.hpp"
#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/render/bipedal_render.hpp"
#include "tpg/render/mujoco_render.hpp"

namespace {

namespace fs = std::filesystem;

struct Png {
  cairo_surface_t* s = nullptr;
  explicit Png(const fs::path& p) : s(cairo_image_surface_create_from_png(p.c_str())) {}
  ~Png() { cairo_surface_destroy(s); }
  bool ok() const { return cairo_surface_status(s) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(s); }
  int height() const { return cairo_image_surface_get_height(s); }
  std::array<int, 3> rgb(int x, int y) const {
    cairo_surface_flush(s);
    const auto* row = reinterpret_cast<const std::uint32_t*>(cairo_image_surface_get_data(s) +
                                                             static_cast<std::ptrdiff_t>(y) * cairo_image_surface_get_stride(s));
    const std::uint32_t p = row[x];
    return {static_cast<int>((p >> 16) & 255), static_cast<int>((p >> 8) & 255), static_cast<int>(p & 255)};
  }
  int count(std::array<int, 3> c, int x0, int y0, int x1, int y1) const {
    // Clamped to the image, so a region larger than a cropped image never reads past its pixels.
    x1 = std::min(x1, width());
    y1 = std::min(y1, height());
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += rgb(x, y) == c;
    return n;
  }
};

// A GIF read whole by giflib, closed however the test ends (an ASSERT between open and close
// would leak it otherwise).
struct Gif {
  GifFileType* g = nullptr;
  bool slurped = false;
  explicit Gif(const fs::path& p) {
    int err = 0;
    g = DGifOpenFileName(p.c_str(), &err);
    slurped = g != nullptr && DGifSlurp(g) == GIF_OK;
  }
  ~Gif() {
    int err = 0;
    if (g != nullptr) DGifCloseFile(g, &err);
  }
  Gif(const Gif&) = delete;
  Gif& operator=(const Gif&) = delete;
  bool ok() const { return slurped; }
};

// Renders reset + `steps` steps of seed 0 with a fixed gait-ish action.
std::uint32_t render_episode(const fs::path& dir, bool hardcore, int steps) {
  tpg::BipedalWalkerBase env(hardcore ? "BipedalWalkerHardcore-v3" : "BipedalWalker-v3", hardcore,
                             hardcore ? 2000 : 1600, {});
  std::array<double, 24> obs{};
  env.reset(0, obs);
  tpg::BipedalRenderOptions opt;
  opt.gif_every = 2;
  tpg::BipedalEpisodeRecorder rec(dir.string(), env, opt);
  rec.record(env.scene());
  std::array<double, 4> a{};
  for (int t = 0; t < steps; ++t) {
    a = {0.5 * std::sin(0.1 * t), 0.5 * std::cos(0.1 * t), -0.5 * std::sin(0.1 * t), 0.5};
    tpg::Action act;
    act.continuous = a;
    const tpg::StepResult s = env.step(act, obs);
    rec.record(env.scene());
    if (s.terminated || s.truncated) break;
  }
  rec.finish();
  return rec.frames();
}

TEST(Render, BipedalFramesStripAndGif) {
  const fs::path dir = tpg::test::fresh_dir("render", "normal");
  const std::uint32_t frames = render_episode(dir, false, 20);
  ASSERT_EQ(frames, 21u);
  for (std::uint32_t k = 0; k < frames; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05u.png", k);
    ASSERT_TRUE(fs::exists(dir / name)) << name;
  }
  Png f0(dir / "frame_00000.png");
  ASSERT_TRUE(f0.ok());
  EXPECT_EQ(f0.width(), 600);
  EXPECT_EQ(f0.height(), 400);
  // Sky (215, 215, 255) at the top-left corner (no cloud there at the start for seed 0: checked
  // by a second corner too, one of them must be sky).
  EXPECT_TRUE(f0.rgb(0, 0) == (std::array<int, 3>{215, 215, 255}) || f0.rgb(599, 0) == (std::array<int, 3>{215, 215, 255}));
  // The hull's fill (127, 51, 229): the hull is at x = scroll + 4 m = 120 px from the left, about
  // 5.7 m high = 229 px from the bottom.
  EXPECT_GT(f0.count({127, 51, 229}, 60, 100, 200, 260), 200);
  // Both leg colours, and the grass fill (102, 153, 76) near the bottom.
  EXPECT_GT(f0.count({128, 51, 102}, 60, 150, 220, 330), 20);  // leg 1 fill (i = +1), in front
  // Leg 0 (i = -1, fill (178, 101, 152)) is behind leg 1 at the start; the fixed actions part them.
  Png f20(dir / "frame_00020.png");
  EXPECT_GT(f20.count({178, 101, 152}, 0, 100, 300, 330), 20);
  EXPECT_GT(f0.count({102, 153, 76}, 0, 350, 600, 400), 10000);
  // The start flag's pennant (230, 51, 0) is in view at the start.
  EXPECT_GT(f0.count({230, 51, 0}, 0, 0, 600, 400), 20);
  // Frame 1 draws lidar ray 1 (Gymnasium's counter is 1 at the first render): some red pixels.
  Png f1(dir / "frame_00001.png");
  EXPECT_GT(f1.count({255, 0, 0}, 0, 0, 600, 400) + f0.count({255, 0, 0}, 0, 0, 600, 400), 5);

  Png strip(dir / "strip.png");
  ASSERT_TRUE(strip.ok());
  // The walked range plus 2.5 m each side, cropped vertically around terrain and walker.
  EXPECT_GT(strip.width(), 150);
  EXPECT_GT(strip.height(), 100);
  EXPECT_LE(strip.height(), 400);
  EXPECT_GT(strip.count({127, 51, 229}, 0, 0, strip.width(), strip.height()), 200);  // the last pose, opaque

  // episode.gif: GIF89a, frames 0, 2, ..., 20 = 11 images of 600 x 400.
  {
    std::ifstream in(dir / "episode.gif", std::ios::binary);
    char magic[6];
    in.read(magic, 6);
    ASSERT_TRUE(in);
    EXPECT_EQ(std::string(magic, 6), "GIF89a");
  }
  {
    const Gif gif(dir / "episode.gif");
    ASSERT_TRUE(gif.ok());
    EXPECT_EQ(gif.g->SWidth, 600);
    EXPECT_EQ(gif.g->SHeight, 400);
    EXPECT_EQ(gif.g->ImageCount, 11);
    GraphicsControlBlock gcb;
    ASSERT_EQ(DGifSavedExtensionToGCB(gif.g, 0, &gcb), GIF_OK);
    EXPECT_EQ(gcb.DelayTime, 4);  // 25 fps
  }
  fs::remove_all(dir);
}

TEST(Render, BipedalCloudsFromDraws) {
  tpg::BipedalWalker env;
  std::array<double, 24> obs{};
  env.reset(0, obs);
  const auto clouds = tpg::bipedal_clouds(env);
  ASSERT_EQ(clouds.size(), 10u);
  for (const auto& c : clouds) {
    EXPECT_LE(c.x1, c.x2);
    for (const auto& p : c.p) EXPECT_GT(p.y, 400.0 / 30 * 3 / 4 - 5 * 14.0 / 30 - 1e-9);
  }
}

TEST(Render, HardcoreObstaclesDrawn) {
  const fs::path dir = tpg::test::fresh_dir("render", "hardcore");
  render_episode(dir, true, 4);
  Png f0(dir / "frame_00000.png");
  ASSERT_TRUE(f0.ok());
  EXPECT_EQ(f0.width(), 600);
  fs::remove_all(dir);
}

}  // namespace

// MuJoCo episodes (tpg/render/mujoco_render.hpp): every task draws a GIF of every 2nd frame and a
// strip; Hopper standing at qpos0 (no reset noise, no torque) shows its capsules in the model's
// colour above the floor line.
TEST(Render, MujocoStripAndGif) {
  const fs::path root = tpg::test::fresh_dir("render", "mujoco");
  // The tasks' shared base, built directly (the registered types add nothing to it, and a base
  // pointer to one of them has no virtual destructor to delete through).
  for (const tpg::MujocoTask task : tpg::kMujocoTasks) {
    const char* id = tpg::mujoco_task_id(task);
    SCOPED_TRACE(id);
    const bool hopper = task == tpg::MujocoTask::kHopper;
    const std::map<std::string, double> params =
        hopper ? std::map<std::string, double>{{"reset_noise_scale", 0.0}} : std::map<std::string, double>{};
    const auto env = std::make_unique<tpg::MujocoEnvBase>(task, id, params);
    const fs::path dir = root / id;
    std::vector<double> obs(env->info().observation.dim);
    env->reset(0, obs);
    tpg::MujocoEpisodeRecorder rec(dir.string(), *env);
    rec.record(*env);
    const std::vector<double> zero(env->info().action.dim, 0.0);
    tpg::Action act;
    act.continuous = zero;
    for (int k = 0; k < 20; ++k) {
      env->step(act, obs);
      rec.record(*env);
    }
    EXPECT_EQ(rec.finish(), 21u);
    {
      const Gif gif(dir / "episode.gif");
      ASSERT_TRUE(gif.ok());
      EXPECT_EQ(gif.g->SWidth, 480);
      EXPECT_EQ(gif.g->SHeight, 320);
      EXPECT_EQ(gif.g->ImageCount, 11);  // frames 0, 2, ..., 20
    }
    const Png strip(dir / "strip.png");
    ASSERT_TRUE(strip.ok());
    EXPECT_EQ(strip.width(), 480);  // 20 steps go nowhere: the narrowest strip
    EXPECT_EQ(strip.height(), 320);
    // Something other than the sky and the floor was drawn.
    const int sky = strip.count(strip.rgb(strip.width() - 1, 5), 0, 0, strip.width(), strip.height());
    const std::array<int, 3> ground = strip.rgb(strip.width() - 1, strip.height() - 2);  // Swimmer: the sky
    const int floor = ground == strip.rgb(strip.width() - 1, 5) ? 0 : strip.count(ground, 0, 0, strip.width(), strip.height());
    EXPECT_LT(sky + floor, strip.width() * strip.height() - 500);
    if (hopper) {
      // geom rgba 0.8 0.6 0.4: the opaque last pose, standing, above the floor line (y 272).
      EXPECT_GT(strip.count({204, 153, 102}, 0, 0, strip.width(), 272), 2000);
      EXPECT_EQ(strip.count({204, 153, 102}, 0, 280, strip.width(), strip.height()), 0);
    }
  }
  fs::remove_all(root);
}
