// ViZDoom renderer speed (issue 5): frames per second of DoomRenderer::render at 160x120 and 320x240
// on Defend the Center's non-convex 18-gon with seven sprites, the view turning 2 degrees a frame,
// HUD and weapon on or off, with the built-in fallback art and (when installed) Freedoom's; and the
// packed observation (one table lookup per pixel). A malloc counter shows that a frame allocates nothing.

#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "tpg/envs/vizdoom/art.hpp"
#include "tpg/envs/vizdoom/renderer.hpp"

extern "C" void* __libc_malloc(std::size_t);
namespace {
std::atomic<std::uint64_t> g_mallocs{0};
}
extern "C" void* malloc(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}

namespace {

using namespace tpg::vizdoom;
constexpr double kPi = 3.14159265358979323846;

DoomMap defend_center() {
  DoomMap m;
  const Vec2 v[18] = {{-800, 0},   {-735, 306},  {-566, 566},  {-306, 739},   {32, 800},    {306, 739},
                      {566, 566},  {739, 306},   {800, 0},     {739, -306},   {735, -306},  {566, -566},
                      {306, -735}, {0, -800},    {-306, -735}, {-566, -566},  {-735, -306}, {-768, -150.6}};
  const double offsets[18] = {0, 800, 1111, 300, 444, 162, 254, 1269, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 18; ++i) m.walls.push_back({v[i], v[(i + 1) % 18], offsets[i]});
  m.ceiling_z = 300;
  m.wall_texture = "TANROCK2";
  m.floor_flat = "FLOOR0_5";
  m.ceiling_flat = "CEIL4_1";
  return m;
}

std::shared_ptr<const DoomArt> art_for(int which) {
  if (which == 0) return fallback_art();
  if (!std::filesystem::exists(kSystemFreedoomWad)) return nullptr;
  static const auto wad = load_art(kSystemFreedoomWad);
  return wad;
}

/// Args: art (0 fallback, 1 Freedoom), width (height = 3/4 of it), HUD and weapon (0/1).
void render_frames(benchmark::State& state) {
  const auto art = art_for(static_cast<int>(state.range(0)));
  if (!art) {
    state.SkipWithError("freedoom2.wad not installed");
    return;
  }
  const int w = static_cast<int>(state.range(1));
  DoomRenderer r(art, w, w * 3 / 4);
  const DoomMap map = defend_center();
  DoomScene s;
  s.map = &map;
  for (int k = 0; k < 5; ++k) {
    const double a = k * 72 * kPi / 180;
    s.things.push_back({735 * std::cos(a), 735 * std::sin(a), 0, a + kPi, k % 2 ? SpriteId::kDemon : SpriteId::kMarine, 0, false});
  }
  s.things.push_back({300, 100, 0, kPi + 0.5, SpriteId::kDemon, 1, false});
  s.things.push_back({250, -60, 32, kPi / 2, SpriteId::kImpBall, 0, true});
  s.hud.visible = s.weapon.visible = state.range(2) != 0;
  s.hud.ammo = 26;
  r.render(s);
  std::vector<double> packed(static_cast<std::size_t>(w * (w * 3 / 4)));
  const std::uint64_t mallocs = g_mallocs.load();
  std::uint32_t tic = 0;
  for (auto _ : state) {
    s.view_angle = std::fmod(tic * 2.0 * kPi / 180.0, 2 * kPi);
    s.level_tic = tic++;
    r.render(s);
    benchmark::DoNotOptimize(r.indexed());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["mallocs/frame"] = static_cast<double>(g_mallocs.load() - mallocs) / static_cast<double>(state.iterations());
}
BENCHMARK(render_frames)
    ->ArgNames({"wad", "width", "hud"})
    ->ArgsProduct({{0, 1}, {160, 320}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

/// The thesis's observation: render() then packed() (R<<16 | G<<8 | B per pixel) at 160x120.
void render_and_pack(benchmark::State& state) {
  DoomRenderer r(fallback_art(), 160, 120);
  const DoomMap map = defend_center();
  DoomScene s;
  s.map = &map;
  s.things.push_back({300, 100, 0, kPi + 0.5, SpriteId::kDemon, 1, false});
  s.hud.visible = s.weapon.visible = true;
  std::vector<double> packed(160 * 120);
  std::uint32_t tic = 0;
  for (auto _ : state) {
    s.view_angle = std::fmod(tic++ * 2.0 * kPi / 180.0, 2 * kPi);
    r.render(s);
    r.packed(packed);
    benchmark::DoNotOptimize(packed.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(render_and_pack)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
