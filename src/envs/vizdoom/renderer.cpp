#include "tpg/envs/vizdoom/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace tpg::vizdoom {
namespace {

// Doom's light tables (r_main.c R_InitLightTables): 16 light levels, 32 colormaps, MAXLIGHTSCALE 48
// wall/sprite scale steps (scale >> LIGHTSCALESHIFT 12) and MAXLIGHTZ 128 flat distance steps
// (distance >> LIGHTZSHIFT 20, i.e. 16 map units).
constexpr int kLightLevels = 16;
constexpr int kLightSegShift = 4;
constexpr int kMaxLightScale = 48;
constexpr int kMaxLightZ = 128;
constexpr int kNumColormaps = 32;
constexpr int kDistMap = 2;

/// startmap of a light level: the colormap used at the far end of the fade.
constexpr int start_map(int lightnum) { return (kLightLevels - 1 - lightnum) * 2 * kNumColormaps / kLightLevels; }

/// The colormap of a wall or sprite column at forward depth `depth` (scalelight[lightnum][scale]).
/// Doom's scale is projection/depth in 16.16; the table is built for the 320-wide projection (160)
/// and compensates other view widths (SCREENWIDTH / viewwidth), so the fade is the same at any size.
int scale_light(int lightnum, double depth) {
  const double scale = 160.0 * 16.0 / std::max(depth, 1e-6);  // (160 << 16) / depth >> LIGHTSCALESHIFT
  const int j = scale >= kMaxLightScale - 1 ? kMaxLightScale - 1 : static_cast<int>(scale);
  return std::clamp(start_map(std::clamp(lightnum, 0, kLightLevels - 1)) - j / kDistMap, 0, kNumColormaps - 1);
}

/// R_InitLightTables' scale for each of zlight's distances j, with Doom's integer arithmetic:
/// FixedDiv((SCREENWIDTH/2) << 16, (j+1) << LIGHTZSHIFT) >> LIGHTSCALESHIFT. A table, as Doom has
/// it, instead of a 64-bit division per span.
constexpr std::array<int, kMaxLightZ> kZLightScale = [] {
  std::array<int, kMaxLightZ> t{};
  const std::int64_t num = std::int64_t{160} << 16 << 16;
  for (int j = 0; j < kMaxLightZ; ++j) t[static_cast<std::size_t>(j)] = static_cast<int>((num / (std::int64_t{j + 1} << 20)) >> 12);
  return t;
}();

/// zlight[lightnum][distance >> LIGHTZSHIFT] for flats.
int z_light(int lightnum, double depth) {
  const int j = std::min(kMaxLightZ - 1, static_cast<int>(std::max(depth, 0.0) / 16.0));
  return std::clamp(start_map(std::clamp(lightnum, 0, kLightLevels - 1)) - kZLightScale[static_cast<std::size_t>(j)] / kDistMap,
                    0, kNumColormaps - 1);
}

constexpr double kPi = 3.14159265358979323846;

bool same_map(const DoomMap& a, const DoomMap& b) {
  if (a.walls.size() != b.walls.size() || a.floor_z != b.floor_z || a.ceiling_z != b.ceiling_z ||
      a.light != b.light || a.wall_texture != b.wall_texture || a.floor_flat != b.floor_flat ||
      a.ceiling_flat != b.ceiling_flat) {
    return false;
  }
  for (std::size_t i = 0; i < a.walls.size(); ++i) {
    const DoomWall &p = a.walls[i], &q = b.walls[i];
    if (p.a.x != q.a.x || p.a.y != q.a.y || p.b.x != q.b.x || p.b.y != q.b.y || p.x_offset != q.x_offset) return false;
  }
  return true;
}

bool same_hud(const SceneHud& a, const SceneHud& b) {
  return a.ammo == b.ammo && a.health == b.health && a.armor == b.armor && std::equal(a.arms, a.arms + 6, b.arms) &&
         a.face_pain == b.face_pain && a.face_look == b.face_look && a.face_ouch == b.face_ouch;
}

// Exact floor and ceil by truncation: std::floor and std::ceil are calls into libm on the x86-64
// baseline this builds for (no SSE4.1 roundsd), made per column and per pixel below; these inline.
// Same results for every argument in range (|v| < 2^63, 2^31).
std::int64_t floor_i64(double v) {
  const auto t = static_cast<std::int64_t>(v);  // toward zero: one above the floor for negative non-integers
  return t - static_cast<std::int64_t>(static_cast<double>(t) > v);
}
/// std::clamp(ceil(v), lo, hi) for any finite v (and lo for NaN), without the call and without
/// converting an out-of-range ceil to int.
int ceil_clamp(double v, int lo, int hi) {
  if (!(v > lo)) return lo;
  if (v >= hi) return hi;
  const auto t = static_cast<int>(v);  // toward zero: the ceil for negative v, one below it for positive non-integers
  return t + static_cast<int>(static_cast<double>(t) < v);
}

std::uint32_t to_fixed(double v) { return static_cast<std::uint32_t>(floor_i64(v * 65536.0)); }

}  // namespace

DoomRenderer::DoomRenderer(std::shared_ptr<const DoomArt> art, int width, int height, int bar_rows)
    : art_(std::move(art)),
      width_(width),
      height_(height),
      bar_rows_(bar_rows >= 0 ? bar_rows : height * 32 / 200),
      focal_x_(width / 2.0), focal_y_(1.2 * width / 2.0) {
  if (!art_) throw std::invalid_argument("DoomRenderer: art is null");
  if (width < 16 || height < 16 || width > 4096 || height > 4096) {
    throw std::invalid_argument(fmt::format("DoomRenderer: size {}x{} outside 16..4096", width, height));
  }
  if (bar_rows_ > height / 2)
    throw std::invalid_argument(fmt::format("DoomRenderer: bar_rows {} for height {}; expected at most half", bar_rows_, height));
  const std::size_t w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  frame_.assign(w * h, 0);
  // The colormaps by level, as DoomArt::colormap clamps them (every level the renderer asks for is
  // in [0, kNumColormaps)): a lookup instead of a call per column and span.
  static_assert(std::tuple_size_v<decltype(cmap_)> == kNumColormaps);
  for (std::size_t l = 0; l < cmap_.size(); ++l) cmap_[l] = art_->colormap(static_cast<int>(l)).data();
  column_tan_.resize(w);
  for (std::size_t x = 0; x < w; ++x) column_tan_[x] = (width / 2.0 - (static_cast<double>(x) + 0.5)) / focal_x_;
  ray_x_.resize(w);
  ray_y_.resize(w);
  wall_depth_.resize(w);
  wall_index_.resize(w);
  wall_u_.resize(w);
  col_fill_.resize(w);
  row_magic_ = (std::uint64_t{1} << 40) / w + 1;
  ceiling_end_.resize(w);
  floor_start_.resize(w);
  span_start_.resize(h);
  bar_.assign(320 * 32, 0);
  const int rows = status_bar_rows();
  bar_x_.resize(w);
  for (std::size_t x = 0; x < w; ++x) bar_x_[x] = std::min(319, static_cast<int>((static_cast<double>(x) + 0.5) * 320.0 / width));
  bar_y_.resize(static_cast<std::size_t>(std::max(rows, 0)));
  for (int y = 0; y < rows; ++y) bar_y_[static_cast<std::size_t>(y)] = std::min(31, static_cast<int>((y + 0.5) * 32.0 / rows));
  bar_scaled_.assign(w * static_cast<std::size_t>(std::max(rows, 0)), 0);
  const DoomArt& a = *art_;
  for (int i = 0; i < 5; ++i) pics_.gun[static_cast<std::size_t>(i)] = a.named_picture(fmt::format("PISG{}0", static_cast<char>('A' + i)));
  pics_.flash = a.named_picture("PISFA0");
  pics_.bar = a.named_picture("STBAR");
  pics_.arms = a.named_picture("STARMS");
  pics_.percent = a.named_picture("STTPRCNT");
  pics_.minus = a.named_picture("STTMINUS");
  for (std::size_t d = 0; d < 10; ++d) {
    pics_.tall[d] = a.named_picture(fmt::format("STTNUM{}", d));
    pics_.yellow[d] = a.named_picture(fmt::format("STYSNUM{}", d));
    pics_.gray[d] = a.named_picture(fmt::format("STGNUM{}", d));
  }
  for (std::size_t p = 0; p < 5; ++p) {
    for (std::size_t l = 0; l < 3; ++l) pics_.straight[p][l] = a.named_picture(fmt::format("STFST{}{}", p, l));
    pics_.ouch[p] = a.named_picture(fmt::format("STFOUCH{}", p));
  }
  pics_.dead = a.named_picture("STFDEAD0");
}

void DoomRenderer::prepare_map(const DoomMap& map) {
  if (map_ && map_->source == &map && same_map(map_->map, map)) return;
  auto t = std::make_unique<MapTables>();
  t->map = map;
  t->source = &map;
  const int tex = art_->find_texture(map.wall_texture);
  if (tex < 0) throw std::invalid_argument(fmt::format("DoomRenderer: {} has no wall texture '{}'", art_->source(), map.wall_texture));
  t->texture = &art_->texture(tex);
  auto flat = [&](const std::string& name) {
    const int i = art_->find_flat(name);
    if (i < 0) throw std::invalid_argument(fmt::format("DoomRenderer: {} has no flat '{}'", art_->source(), name));
    return art_->flat(i).data();
  };
  const bool nukage = map.floor_flat.size() == 7 && map.floor_flat.starts_with("NUKAGE") && map.floor_flat[6] >= '1' &&
                      map.floor_flat[6] <= '3';
  for (int k = 0; k < 3; ++k) {
    // Doom's animated flats cycle NUKAGE1 -> 2 -> 3 every 8 tics (P_UpdateSpecials, anim speed 8).
    t->floor[static_cast<std::size_t>(k)] =
        nukage ? flat(fmt::format("NUKAGE{}", (map.floor_flat[6] - '1' + k) % 3 + 1)) : flat(map.floor_flat);
  }
  t->ceiling = flat(map.ceiling_flat);
  for (const DoomWall& w : map.walls) {
    // R_StoreWallRange: a wall along x (constant y) is one light level darker, along y one lighter.
    t->contrast.push_back(w.a.y == w.b.y ? -1 : (w.a.x == w.b.x ? 1 : 0));
    t->length.push_back(std::hypot(w.b.x - w.a.x, w.b.y - w.a.y));
  }
  walls_.assign(map.walls.size(), WallView{});
  map_ = std::move(t);
}

void DoomRenderer::set_pixels(std::span<const std::uint32_t> pixels) {
  const std::uint32_t n = static_cast<std::uint32_t>(frame_.size());
  pixels_.clear();
  for (const std::uint32_t i : pixels)
    if (i < n) pixels_.push_back(i);
  if (!std::is_sorted(pixels_.begin(), pixels_.end())) std::sort(pixels_.begin(), pixels_.end());
  pixels_.erase(std::unique(pixels_.begin(), pixels_.end()), pixels_.end());
  const std::size_t w = static_cast<std::size_t>(width_), h = static_cast<std::size_t>(height_);
  // Counting sort into both CSR forms; row-major order leaves each column's rows ascending and each
  // row's columns ascending.
  col_first_.assign(w + 1, 0);
  row_first_.assign(h + 1, 0);
  for (const std::uint32_t i : pixels_) {
    ++col_first_[i % w + 1];
    ++row_first_[i / w + 1];
  }
  for (std::size_t x = 0; x < w; ++x) col_first_[x + 1] += col_first_[x];
  for (std::size_t y = 0; y < h; ++y) row_first_[y + 1] += row_first_[y];
  col_rows_.resize(pixels_.size());
  row_cols_.resize(pixels_.size());
  std::vector<std::uint32_t>& next = cursor_;
  next.assign(col_first_.begin(), col_first_.end() - 1);
  for (std::size_t k = 0; k < pixels_.size(); ++k) {
    const std::uint32_t i = pixels_[k];
    col_rows_[next[i % w]++] = static_cast<std::uint16_t>(i / w);
    row_cols_[k] = static_cast<std::uint16_t>(i % w);
  }
  sparse_ = true;
}

std::span<const std::uint16_t> DoomRenderer::rows_in(int x, int y0, int y1) const {
  if (y1 <= y0) return {};
  const std::uint16_t* b = col_rows_.data() + col_first_[static_cast<std::size_t>(x)];
  const std::uint16_t* e = col_rows_.data() + col_first_[static_cast<std::size_t>(x) + 1];
  const std::uint16_t* lo = std::lower_bound(b, e, static_cast<std::uint16_t>(std::max(y0, 0)));
  const std::uint16_t* hi = std::lower_bound(lo, e, static_cast<std::uint16_t>(std::max(y1, 0)));
  return {lo, hi};
}

std::span<const std::uint16_t> DoomRenderer::cols_in(int y, int x0, int x1) const {
  if (x1 < x0) return {};
  const std::uint16_t* b = row_cols_.data() + row_first_[static_cast<std::size_t>(y)];
  const std::uint16_t* e = row_cols_.data() + row_first_[static_cast<std::size_t>(y) + 1];
  const std::uint16_t* lo = std::lower_bound(b, e, static_cast<std::uint16_t>(std::max(x0, 0)));
  const std::uint16_t* hi = std::upper_bound(lo, e, static_cast<std::uint16_t>(std::max(x1, 0)));
  return {lo, hi};
}

void DoomRenderer::render(const DoomScene& scene) {
  prepare(scene);
  draw_walls();
  draw_flats();
  draw_sprites();
  draw_weapon();
  if (hud_visible_) draw_status_bar(hud_);
}

void DoomRenderer::prepare(const DoomScene& scene) {
  if (scene.map == nullptr) throw std::invalid_argument("DoomRenderer::render: scene.map is null");
  prepare_map(*scene.map);
  palette_ = std::clamp(scene.palette, 0, kPlaypalCount - 1);
  view_height_ = scene.hud.visible ? height_ - status_bar_rows() : height_;
  center_y_ = view_height_ / 2.0;
  setup_walls(scene);
  setup_flats(scene);
  setup_sprites(scene);
  setup_weapon(scene);
  hud_visible_ = scene.hud.visible;
  hud_ = scene.hud;
  bar_checked_ = false;
}

void DoomRenderer::setup_walls(const DoomScene& scene) {
  const DoomMap& map = *scene.map;
  const double c = std::cos(scene.view_angle), s = std::sin(scene.view_angle);
  const int w = width_;
  for (int x = 0; x < w; ++x) {
    const double t = column_tan_[static_cast<std::size_t>(x)];
    ray_x_[static_cast<std::size_t>(x)] = c - t * s;  // forward + t * left, left = (-s, c)
    ray_y_[static_cast<std::size_t>(x)] = s + t * c;
    wall_depth_[static_cast<std::size_t>(x)] = std::numeric_limits<double>::infinity();
    wall_index_[static_cast<std::size_t>(x)] = -1;
  }
  // Camera space and the columns each wall can cover. The sector is on the right of a -> b, so a wall
  // faces the viewer when the viewer is on its right (one-sided: back faces are never drawn).
  constexpr double kNear = 1e-3;
  for (std::size_t i = 0; i < map.walls.size(); ++i) {
    const DoomWall& wl = map.walls[i];
    WallView& v = walls_[i];
    const double ax = wl.a.x - scene.view_x, ay = wl.a.y - scene.view_y;
    const double bx = wl.b.x - scene.view_x, by = wl.b.y - scene.view_y;
    v.f1 = ax * c + ay * s;
    v.l1 = -ax * s + ay * c;
    v.f2 = bx * c + by * s;
    v.l2 = -bx * s + by * c;
    const double cross = (wl.b.x - wl.a.x) * (-ay) - (wl.b.y - wl.a.y) * (-ax);  // (b - a) x (view - a)
    v.visible = cross < 0.0 && (v.f1 > kNear || v.f2 > kNear);
    if (!v.visible) continue;
    // Clip to the near plane, then project both ends; one column of margin each side, the exact
    // ray test below decides.
    double f1 = v.f1, l1 = v.l1, f2 = v.f2, l2 = v.l2;
    if (f1 < kNear) {
      const double k = (kNear - f1) / (f2 - f1);
      f1 = kNear;
      l1 = l1 + k * (l2 - l1);
    } else if (f2 < kNear) {
      const double k = (kNear - f2) / (f1 - f2);
      f2 = kNear;
      l2 = l2 + k * (l1 - l2);
    }
    const double x1 = w / 2.0 - l1 / f1 * focal_x_, x2 = w / 2.0 - l2 / f2 * focal_x_;
    const double lo = std::min(x1, x2), hi = std::max(x1, x2);
    if (hi < -1.0 || lo > w + 1.0) {
      v.visible = false;
      continue;
    }
    v.x_first = std::max(0, static_cast<int>(std::floor(lo)) - 1);
    v.x_last = std::min(w - 1, static_cast<int>(std::ceil(hi)) + 1);
  }
  // Per column the nearest wall the ray hits: the map need not be convex (Defend the Center).
  for (std::size_t i = 0; i < map.walls.size(); ++i) {
    const WallView& v = walls_[i];
    if (!v.visible) continue;
    const double df = v.f2 - v.f1, dl = v.l2 - v.l1;
    for (int x = v.x_first; x <= v.x_last; ++x) {
      const std::size_t xi = static_cast<std::size_t>(x);
      const double t = column_tan_[xi];
      const double den = dl - t * df;
      if (den == 0.0) continue;
      const double u = (t * v.f1 - v.l1) / den;  // ray l = t f meets a + u (b - a)
      if (u < -1e-9 || u > 1.0 + 1e-9) continue;
      const double depth = v.f1 + u * df;
      if (depth > kNear && depth < wall_depth_[xi]) {
        wall_depth_[xi] = depth;
        wall_index_[xi] = static_cast<int>(i);
        wall_u_[xi] = std::clamp(u, 0.0, 1.0) * map_->length[i] + map.walls[i].x_offset;
      }
    }
  }
  // Wall columns: top-aligned to the ceiling, 128-tall textures tiled vertically (section 1.5).
  const Picture& tex = *map_->texture;
  const int th = tex.height, tw = tex.width;
  tex_h_ = static_cast<std::uint32_t>(th);
  tex_pow2_ = (th & (th - 1)) == 0;
  const bool tw_pow2 = tw > 0 && (tw & (tw - 1)) == 0;
  const int base_light = (map.light >> kLightSegShift) + scene.extralight;
  const int vh = view_height_;
  const double eye = scene.view_z, cy = center_y_;
  for (int x = 0; x < w; ++x) {
    const std::size_t xi = static_cast<std::size_t>(x);
    const double depth = wall_depth_[xi];
    if (wall_index_[xi] < 0) {  // nothing hit (view outside the map): flats meet at the horizon
      const int h = ceil_clamp(cy - 0.5, 0, vh);
      ceiling_end_[xi] = h;
      floor_start_[xi] = h;
      continue;
    }
    const double top = cy - focal_y_ * (map.ceiling_z - eye) / depth;
    const double bottom = cy - focal_y_ * (map.floor_z - eye) / depth;
    // Rows whose centre lies in [top, bottom).
    const int y0 = ceil_clamp(top - 0.5, 0, vh);
    const int y1 = ceil_clamp(bottom - 0.5, y0, vh);
    ceiling_end_[xi] = y0;
    floor_start_[xi] = y1;
    if (y1 <= y0) continue;
    // A power-of-two width (every scenario's) by a mask instead of an integer division per column.
    int col = tw_pow2 ? static_cast<int>(floor_i64(wall_u_[xi]) & (tw - 1)) : static_cast<int>(floor_i64(wall_u_[xi]) % tw);
    if (col < 0) col += tw;
    ColumnFill& f = col_fill_[xi];
    f.texcol = tex.pixels.data() + static_cast<std::size_t>(col) * static_cast<std::size_t>(th);
    f.cmap =
        cmap_[static_cast<std::size_t>(scale_light(base_light + map_->contrast[static_cast<std::size_t>(wall_index_[xi])], depth))];
    const double step = depth / focal_y_;  // texels per row
    const double v0 = (map.ceiling_z - eye) + (y0 + 0.5 - cy) * step;
    f.frac = to_fixed(v0);
    f.dfrac = to_fixed(step);
  }
}

void DoomRenderer::draw_walls() {
  const int w = width_;
  std::uint8_t* frame = frame_.data();
  const std::uint32_t th = tex_h_, mask = th - 1;
  for (int x = 0; x < w; ++x) {
    const std::size_t xi = static_cast<std::size_t>(x);
    const int y0 = ceiling_end_[xi], y1 = floor_start_[xi];
    if (y1 <= y0 || wall_index_[xi] < 0 || (sparse_ && !column_named(xi))) continue;
    const ColumnFill& f = col_fill_[xi];
    if (sparse_) {
      for (const std::uint16_t y : rows_in(x, y0, y1))
        frame[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + xi] = wall_texel(f, y - y0);
      continue;
    }
    std::uint8_t* dst = frame + static_cast<std::size_t>(y0) * static_cast<std::size_t>(w) + xi;
    std::uint32_t frac = f.frac;
    if (tex_pow2_) {
      for (int y = y0; y < y1; ++y, dst += w, frac += f.dfrac) *dst = f.cmap[f.texcol[(frac >> 16) & mask]];
    } else {
      for (int y = y0; y < y1; ++y, dst += w, frac += f.dfrac) *dst = f.cmap[f.texcol[(frac >> 16) % th]];
    }
  }
}

inline std::uint8_t DoomRenderer::wall_texel(const ColumnFill& f, int k) const {
  const std::uint32_t v = f.frac + static_cast<std::uint32_t>(k) * f.dfrac;  // the fill's running sum
  const std::uint32_t r = tex_pow2_ ? (v >> 16) & (tex_h_ - 1) : (v >> 16) % tex_h_;
  return f.cmap[f.texcol[r]];
}

void DoomRenderer::setup_flats(const DoomScene& scene) {
  const DoomMap& map = *scene.map;
  const int w = width_, vh = view_height_;
  const double cy = center_y_, eye = scene.view_z;
  const double c = std::cos(scene.view_angle), s = std::sin(scene.view_angle);
  const int lightnum = (map.light >> kLightSegShift) + scene.extralight;
  const std::uint8_t* floor_flat = map_->floor[(scene.level_tic / 8) % 3];
  const std::uint8_t* ceiling_flat = map_->ceiling;
  spans_.clear();
  // One horizontal span of row y from column x1 to x2 (R_MapPlane): the row's depth is constant, so
  // the light is too and the world position steps linearly across the row.
  auto span = [&](int y, int x1, int x2, bool floor) {
    const double rel = floor ? (y + 0.5 - cy) : (cy - (y + 0.5));
    const double height = floor ? eye - map.floor_z : map.ceiling_z - eye;
    const double depth = height * focal_y_ / std::max(rel, 0.25);
    SpanFill f;
    f.y = static_cast<std::uint16_t>(y);
    f.x1 = static_cast<std::uint16_t>(x1);
    f.x2 = static_cast<std::uint16_t>(x2);
    f.cmap = cmap_[static_cast<std::size_t>(z_light(lightnum, depth))];
    f.flat = floor ? floor_flat : ceiling_flat;
    // Flats are world-aligned: column = x & 63, row = -y & 63 (ds_xfrac = viewx + ..., ds_yfrac = -viewy - ...).
    f.xf = to_fixed(scene.view_x + depth * ray_x_[static_cast<std::size_t>(x1)]);
    f.yf = to_fixed(-(scene.view_y + depth * ray_y_[static_cast<std::size_t>(x1)]));
    f.xs = to_fixed(depth * s / focal_x_);  // d(ray_x)/dx = s / focal_x
    f.ys = to_fixed(depth * c / focal_x_);  // -d(ray_y)/dx = c / focal_x
    spans_.push_back(f);
  };
  // R_MakeSpans over the columns: a row's span opens where the plane starts covering it and closes
  // where it stops, which handles the non-convex map's uneven wall heights.
  int prev = vh;  // floor rows [prev, vh) of the previous column
  for (int x = 0; x <= w; ++x) {
    const int cur = x < w ? floor_start_[static_cast<std::size_t>(x)] : vh;
    for (int y = prev; y < cur; ++y) span(y, span_start_[static_cast<std::size_t>(y)], x - 1, true);
    for (int y = cur; y < prev; ++y) span_start_[static_cast<std::size_t>(y)] = x;
    prev = cur;
  }
  prev = 0;  // ceiling rows [0, prev)
  for (int x = 0; x <= w; ++x) {
    const int cur = x < w ? ceiling_end_[static_cast<std::size_t>(x)] : 0;
    for (int y = cur; y < prev; ++y) span(y, span_start_[static_cast<std::size_t>(y)], x - 1, false);
    for (int y = prev; y < cur; ++y) span_start_[static_cast<std::size_t>(y)] = x;
    prev = cur;
  }
  // Each row's spans, for pixel(): a row's spans do not overlap (each pixel of a flat is in one).
  const std::size_t h = static_cast<std::size_t>(height_);
  row_span_first_.assign(h + 1, 0);
  for (const SpanFill& f : spans_) ++row_span_first_[f.y + 1u];
  for (std::size_t y = 0; y < h; ++y) row_span_first_[y + 1] += row_span_first_[y];
  row_spans_.resize(spans_.size());
  cursor_.assign(row_span_first_.begin(), row_span_first_.end() - 1);
  for (std::uint32_t k = 0; k < spans_.size(); ++k) row_spans_[cursor_[spans_[k].y]++] = k;
}

inline std::uint8_t DoomRenderer::flat_texel(const SpanFill& f, int x) {
  const std::uint32_t k = static_cast<std::uint32_t>(x - f.x1);  // steps of the fill's running sums
  const std::uint32_t xfx = f.xf + k * f.xs, yfx = f.yf + k * f.ys;
  return f.cmap[f.flat[((yfx >> 10) & (63 * 64)) | ((xfx >> 16) & 63)]];
}

void DoomRenderer::draw_flats() {
  std::uint8_t* frame = frame_.data();
  const std::size_t w = static_cast<std::size_t>(width_);
  for (const SpanFill& f : spans_) {
    std::uint8_t* dst = frame + f.y * w;
    if (sparse_) {
      for (const std::uint16_t x : cols_in(f.y, f.x1, f.x2)) dst[x] = flat_texel(f, x);
      continue;
    }
    std::uint32_t xf = f.xf, yf = f.yf;
    for (int x = f.x1; x <= f.x2; ++x, xf += f.xs, yf += f.ys)
      dst[x] = f.cmap[f.flat[((yf >> 10) & (63 * 64)) | ((xf >> 16) & 63)]];
  }
}

void DoomRenderer::setup_sprites(const DoomScene& scene) {
  const double c = std::cos(scene.view_angle), s = std::sin(scene.view_angle);
  order_.clear();
  constexpr double kMinZ = 4.0;  // Doom's MINZ: things closer than this are not drawn
  for (std::size_t i = 0; i < scene.things.size(); ++i) {
    const SceneThing& t = scene.things[i];
    const double depth = (t.x - scene.view_x) * c + (t.y - scene.view_y) * s;
    if (depth >= kMinZ) order_.push_back({depth, static_cast<std::uint32_t>(i)});
  }
  // Far to near (R_SortVisSprites); equal depths keep the scene's order.
  std::sort(order_.begin(), order_.end(), [](const SpriteOrder& a, const SpriteOrder& b) {
    return a.depth != b.depth ? a.depth > b.depth : a.index < b.index;
  });
  const int w = width_;
  const double cy = center_y_;
  const int lightnum = (scene.map->light >> kLightSegShift) + scene.extralight;
  vis_.clear();
  for (const SpriteOrder& o : order_) {
    const SceneThing& t = scene.things[o.index];
    const SpriteFrame* fr = art_->sprite_frame(t.sprite, t.frame);
    if (fr == nullptr) fr = art_->sprite_frame(t.sprite, 0);
    if (fr == nullptr) continue;
    const double dx = t.x - scene.view_x, dy = t.y - scene.view_y;
    int rot = 0;
    if (fr->rotates) {
      // R_ProjectSprite: rot = (angle(viewer -> thing) - facing + 22.5 deg * 9) >> 29, i.e. the
      // 45-degree sector of the thing's facing relative to the line of sight (0 = rotation 1, front).
      double a = std::atan2(dy, dx) - t.angle + 9.0 * kPi / 8.0;
      a -= 2.0 * kPi * std::floor(a / (2.0 * kPi));
      rot = std::min(7, static_cast<int>(a / (kPi / 4.0)));
    }
    VisSprite v;
    v.pic = &art_->picture(fr->picture[static_cast<std::size_t>(rot)]);
    v.flip = fr->flip[static_cast<std::size_t>(rot)];
    const Picture& p = *v.pic;
    v.depth = o.depth;
    const double lateral = -dx * s + dy * c;
    const double xscale = focal_x_ / v.depth;
    v.yscale = focal_y_ / v.depth;
    const double xc = w / 2.0 - lateral * xscale;
    // The picture's origin (left offset) sits on the thing; mirrored, the offset counts from the right.
    v.x_left = xc - (v.flip ? p.width - p.left_offset : p.left_offset) * xscale;
    v.top = cy - (t.z + p.top_offset - scene.view_z) * v.yscale;
    v.x0 = std::max(0, static_cast<int>(std::ceil(v.x_left - 0.5)));
    v.x1 = std::min(w, static_cast<int>(std::ceil(v.x_left + p.width * xscale - 0.5)));
    if (v.x0 >= v.x1) continue;
    v.cmap = cmap_[static_cast<std::size_t>(t.fullbright ? 0 : scale_light(lightnum, v.depth))];
    // Rows no column of the picture can leave (sprite_column's y0, y1 with ct = 0, cb = height, one
    // row of margin): pixel() passes over the sprite outside them without placing its column.
    v.y_min = static_cast<int>(std::floor(v.top - 0.5)) - 1;
    v.y_max = static_cast<int>(std::ceil(v.top + p.height * v.yscale - 0.5)) + 1;
    v.inv_x = 1.0 / xscale;
    v.dfrac = to_fixed(1.0 / v.yscale);
    vis_.push_back(v);
  }
  // The per-column lists, by a counting sort over (column, sprite) in vis_ order, so each column's
  // list stays far to near; a sprite behind the column's wall is left out (draw_sprites' test).
  const std::size_t wz = static_cast<std::size_t>(w);
  col_sprite_first_.assign(wz + 1, 0);
  for (const VisSprite& v : vis_)
    for (int x = v.x0; x < v.x1; ++x)
      if (v.depth < wall_depth_[static_cast<std::size_t>(x)]) ++col_sprite_first_[static_cast<std::size_t>(x) + 1];
  for (std::size_t x = 0; x < wz; ++x) col_sprite_first_[x + 1] += col_sprite_first_[x];
  col_sprites_.resize(col_sprite_first_[wz]);
  cursor_.assign(col_sprite_first_.begin(), col_sprite_first_.end() - 1);
  for (std::uint32_t k = 0; k < vis_.size(); ++k) {
    const VisSprite& v = vis_[k];
    for (int x = v.x0; x < v.x1; ++x) {
      const std::size_t xi = static_cast<std::size_t>(x);
      if (v.depth < wall_depth_[xi]) col_sprites_[cursor_[xi]++] = k;
    }
  }
}

DoomRenderer::PostColumn DoomRenderer::sprite_column(const VisSprite& v, int x) const {
  const Picture& p = *v.pic;
  int col = static_cast<int>((x + 0.5 - v.x_left) * v.inv_x);
  col = std::clamp(col, 0, p.width - 1);
  if (v.flip) col = p.width - 1 - col;
  const int ct = p.col_top[static_cast<std::size_t>(col)], cb = p.col_bottom[static_cast<std::size_t>(col)];
  PostColumn pc;
  if (ct >= cb) return pc;
  // Rows past the view (y0 above view_height_, y1 below -1) hold no post either way.
  pc.y0 = ceil_clamp(v.top + ct * v.yscale - 0.5, 0, view_height_);
  pc.y1 = ceil_clamp(v.top + cb * v.yscale - 0.5, -1, view_height_);
  const std::size_t ph = static_cast<std::size_t>(p.height);
  pc.pix = p.pixels.data() + static_cast<std::size_t>(col) * ph;
  pc.opq = p.opaque.data() + static_cast<std::size_t>(col) * ph;
  pc.frac = to_fixed((pc.y0 + 0.5 - v.top) / v.yscale);
  pc.dfrac = v.dfrac;
  pc.rows = ph;
  pc.cmap = v.cmap;
  return pc;
}

void DoomRenderer::draw_posts(const PostColumn& pc, int x) {
  const std::size_t w = static_cast<std::size_t>(width_);
  if (sparse_) {
    for (const std::uint16_t y : rows_in(x, pc.y0, pc.y1)) {
      const std::size_t r = pc.row(y);
      if (pc.opq[r]) frame_[static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)] = pc.cmap[pc.pix[r]];
    }
    return;
  }
  std::uint8_t* dst = frame_.data() + static_cast<std::size_t>(pc.y0) * w + static_cast<std::size_t>(x);
  std::uint32_t frac = pc.frac;
  for (int y = pc.y0; y < pc.y1; ++y, dst += w, frac += pc.dfrac) {
    const std::size_t r = std::min<std::size_t>(frac >> 16, pc.rows - 1);
    if (pc.opq[r]) *dst = pc.cmap[pc.pix[r]];
  }
}

void DoomRenderer::draw_sprites() {
  for (const VisSprite& v : vis_) {
    for (int x = v.x0; x < v.x1; ++x) {
      if (v.depth >= wall_depth_[static_cast<std::size_t>(x)]) continue;  // behind the wall in this column
      if (sparse_ && !column_named(static_cast<std::size_t>(x))) continue;
      const PostColumn pc = sprite_column(v, x);
      if (pc.pix != nullptr) draw_posts(pc, x);
    }
  }
}

void DoomRenderer::setup_weapon(const DoomScene& scene) {
  psp_count_ = 0;
  const SceneWeapon& wp = scene.weapon;
  if (!wp.visible) return;
  const Picture* gun = pics_.gun[std::min<std::size_t>(wp.frame, 4)];
  const Picture* flash = wp.flash ? pics_.flash : nullptr;
  // psprites are lit by the brightest scale step of the sector light (spritelights[MAXLIGHTSCALE-1]);
  // the flash is fullbright.
  const int lightnum = std::clamp((scene.map->light >> kLightSegShift) + scene.extralight, 0, kLightLevels - 1);
  const int gun_map = std::clamp(start_map(lightnum) - (kMaxLightScale - 1) / kDistMap, 0, kNumColormaps - 1);
  // R_DrawPSprite in the 320x200 system scaled to the frame: x1 = centerx + (sx - 160 - leftoffset)
  // * W/320, top = centery + (sy - topoffset - BASEYCENTER 100) * 1.2 W/320.
  const double xs = width_ / 320.0, ys = 1.2 * width_ / 320.0;
  const int w = width_, vh = view_height_;
  for (int layer = 0; layer < 2; ++layer) {
    const Picture* p = layer == 0 ? gun : flash;
    if (p == nullptr) continue;
    PspFill& f = psp_[static_cast<std::size_t>(psp_count_++)];
    f.pic = p;
    f.cmap = cmap_[static_cast<std::size_t>(layer == 0 ? gun_map : 0)];
    f.xs = xs;
    f.x_left = w / 2.0 + (wp.sx - 160.0 - p->left_offset) * xs;
    f.top = center_y_ + (wp.sy - p->top_offset - 100.0) * ys;
    f.x0 = std::max(0, static_cast<int>(std::ceil(f.x_left - 0.5)));
    f.x1 = std::min(w, static_cast<int>(std::ceil(f.x_left + p->width * xs - 0.5)));
    f.y0 = std::max(0, static_cast<int>(std::ceil(f.top - 0.5)));
    f.y1 = std::min(vh, static_cast<int>(std::ceil(f.top + p->height * ys - 0.5)));
    f.frac = to_fixed(std::max(0.0, (f.y0 + 0.5 - f.top) / ys));
    f.dfrac = to_fixed(1.0 / ys);
  }
}

DoomRenderer::PostColumn DoomRenderer::weapon_column(const PspFill& f, int x) const {
  const Picture& p = *f.pic;
  const int col = std::clamp(static_cast<int>((x + 0.5 - f.x_left) / f.xs), 0, p.width - 1);
  const std::size_t ph = static_cast<std::size_t>(p.height);
  PostColumn pc;
  pc.y0 = f.y0;
  pc.y1 = f.y1;
  pc.pix = p.pixels.data() + static_cast<std::size_t>(col) * ph;
  pc.opq = p.opaque.data() + static_cast<std::size_t>(col) * ph;
  pc.frac = f.frac;
  pc.dfrac = f.dfrac;
  pc.rows = ph;
  pc.cmap = f.cmap;
  return pc;
}

void DoomRenderer::draw_weapon() {
  for (int layer = 0; layer < psp_count_; ++layer) {
    const PspFill& f = psp_[static_cast<std::size_t>(layer)];
    for (int x = f.x0; x < f.x1; ++x) {
      if (sparse_ && !column_named(static_cast<std::size_t>(x))) continue;
      draw_posts(weapon_column(f, x), x);
    }
  }
}

std::uint8_t DoomRenderer::pixel(std::uint32_t i) {
  // Row and column by a multiply: exact for every index of a frame (i < 2^24, width <= 4096, so
  // the rounding error i / 2^40 stays under 1 / width); a division per pixel cost more than the rest.
  const int y = static_cast<int>((static_cast<std::uint64_t>(i) * row_magic_) >> 40);
  const int x = static_cast<int>(i - static_cast<std::uint32_t>(y) * static_cast<std::uint32_t>(width_));
  if (y >= view_height_) {  // the status bar, looked up in the 320x32 bar as draw_status_bar does
    if (!bar_checked_) {  // once per frame, not per pixel
      if (!bar_valid_ || !same_hud(bar_hud_, hud_)) compose_status_bar(hud_);
      bar_checked_ = true;
    }
    return bar_[static_cast<std::size_t>(bar_y_[static_cast<std::size_t>(y - view_height_)]) * 320 +
                static_cast<std::size_t>(bar_x_[static_cast<std::size_t>(x)])];
  }
  // The plane or wall under the pixel: exactly one of them covers it (draw_walls, draw_flats).
  const std::size_t xi = static_cast<std::size_t>(x);
  std::uint8_t v = 0;
  const int y0 = ceiling_end_[xi], y1 = floor_start_[xi];
  if (y >= y0 && y < y1) {
    v = wall_texel(col_fill_[xi], y - y0);
  } else {
    for (std::uint32_t k = row_span_first_[static_cast<std::size_t>(y)]; k < row_span_first_[static_cast<std::size_t>(y) + 1]; ++k) {
      const SpanFill& f = spans_[row_spans_[k]];
      if (f.x1 <= x && x <= f.x2) {
        v = flat_texel(f, x);
        break;
      }
    }
  }
  // Sprites far to near, then the psprites: the last opaque post over the pixel is what shows.
  for (std::uint32_t k = col_sprite_first_[xi], e = col_sprite_first_[xi + 1]; k < e; ++k) {
    const VisSprite& s = vis_[col_sprites_[k]];
    if (y < s.y_min || y >= s.y_max) continue;
    const PostColumn pc = sprite_column(s, x);
    if (pc.pix == nullptr || y < pc.y0 || y >= pc.y1) continue;
    const std::size_t r = pc.row(y);
    if (pc.opq[r]) v = pc.cmap[pc.pix[r]];
  }
  for (int layer = 0; layer < psp_count_; ++layer) {
    const PspFill& f = psp_[static_cast<std::size_t>(layer)];
    if (x < f.x0 || x >= f.x1 || y < f.y0 || y >= f.y1) continue;
    const PostColumn pc = weapon_column(f, x);
    const std::size_t r = pc.row(y);
    if (pc.opq[r]) v = pc.cmap[pc.pix[r]];
  }
  return v;
}

void DoomRenderer::packed_pixels_once(std::span<const std::uint32_t> pixels, std::uint32_t* marks, std::uint32_t mark,
                                      double* out) {
  const std::array<double, 256>& lut = art_->packed_palette(palette_);
  const std::uint32_t n = static_cast<std::uint32_t>(frame_.size());
  for (const std::uint32_t i : pixels) {
    if (i >= n || marks[i] == mark) continue;
    marks[i] = mark;
    out[i] = lut[pixel(i)];
  }
}

void DoomRenderer::draw_picture_320(const Picture* p, int x, int y) {
  // V_DrawPatch into the 320x32 status-bar buffer (y in 320x200 screen rows, ST_Y = 168).
  if (p == nullptr) return;
  const int x0 = x - p->left_offset, y0 = y - p->top_offset - 168;
  for (int cx = 0; cx < p->width; ++cx) {
    const int sx = x0 + cx;
    if (sx < 0 || sx >= 320) continue;
    for (int cy = p->col_top[static_cast<std::size_t>(cx)]; cy < p->col_bottom[static_cast<std::size_t>(cx)]; ++cy) {
      const int sy = y0 + cy;
      const std::size_t i = static_cast<std::size_t>(cx) * static_cast<std::size_t>(p->height) + static_cast<std::size_t>(cy);
      if (sy < 0 || sy >= 32 || !p->opaque[i]) continue;
      bar_[static_cast<std::size_t>(sy) * 320 + static_cast<std::size_t>(sx)] = p->pixels[i];
    }
  }
}

void DoomRenderer::draw_number(int value, int x, int y, const std::array<const Picture*, 10>& font) {
  // STlib_drawNum (3 digits): right-aligned so the last digit ends at x; a minus 8 px left of them.
  if (font[0] == nullptr) return;
  const int dw = font[0]->width;
  const bool neg = value < 0;
  int num = neg ? std::min(-value, 99) : std::min(value, 999);
  if (num == 0) draw_picture_320(font[0], x - dw, y);
  for (int digits = 3; num != 0 && digits > 0; --digits, num /= 10) {
    x -= dw;
    draw_picture_320(font[static_cast<std::size_t>(num % 10)], x, y);
  }
  if (neg) draw_picture_320(pics_.minus, x - 8, y);
}

void DoomRenderer::compose_status_bar(const SceneHud& hud) {
  // STBAR is the first picture drawn and never changes: drawn once, copied after (it is most of the
  // bar's pixels).
  if (bar_background_.empty()) {
    std::fill(bar_.begin(), bar_.end(), 0);
    draw_picture_320(pics_.bar, 0, 168);
    bar_background_ = bar_;
  } else {
    std::memcpy(bar_.data(), bar_background_.data(), bar_.size());
  }
  // st_stuff.c widget positions: ST_AMMOX 44, ST_HEALTHX 90, ST_ARMSBGX 104, ST_ARMSX 111 (+12, +10),
  // ST_FACESX 143, ST_ARMORX 221, the ammo counts at 288 / maxima at 314, rows 173/179/185/191.
  draw_number(hud.ammo, 44, 171, pics_.tall);
  draw_number(hud.health, 90, 171, pics_.tall);
  draw_picture_320(pics_.percent, 90, 171);
  draw_picture_320(pics_.arms, 104, 168);
  for (std::size_t i = 0; i < 6; ++i) {
    const auto& font = hud.arms[i] ? pics_.yellow : pics_.gray;  // owned weapons in yellow
    draw_picture_320(font[i + 2 < 10 ? i + 2 : 0], 111 + static_cast<int>(i % 3) * 12, 172 + static_cast<int>(i / 3) * 10);
  }
  const std::size_t pain = static_cast<std::size_t>(std::clamp(hud.face_pain, 0, 4));
  const Picture* face = hud.health <= 0 ? pics_.dead
                        : hud.face_ouch ? pics_.ouch[pain]
                                        : pics_.straight[pain][static_cast<std::size_t>(std::clamp(hud.face_look, 0, 2))];
  draw_picture_320(face, 143, 168);
  draw_number(hud.armor, 221, 171, pics_.tall);
  draw_picture_320(pics_.percent, 221, 171);
  // Ammo of the four types and their maxima (no backpack): bullets, shells, rockets, cells.
  constexpr int kRows[] = {173, 179, 185, 191};
  constexpr int kMax[] = {200, 50, 50, 300};
  for (int k = 0; k < 4; ++k) {
    draw_number(k == 0 ? hud.ammo : 0, 288, kRows[k], pics_.yellow);
    draw_number(kMax[k], 314, kRows[k], pics_.yellow);
  }
  bar_hud_ = hud;
  bar_valid_ = true;
  bar_scaled_valid_ = false;
}

void DoomRenderer::scale_status_bar() {
  // The 320x32 bar at the frame's width and bar rows, once per change of the values.
  const int rows = status_bar_rows();
  for (int y = 0; y < rows; ++y) {
    const std::uint8_t* src = bar_.data() + static_cast<std::size_t>(bar_y_[static_cast<std::size_t>(y)]) * 320;
    std::uint8_t* dst = bar_scaled_.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width_);
    for (int x = 0; x < width_; ++x) dst[x] = src[bar_x_[static_cast<std::size_t>(x)]];
  }
  bar_scaled_valid_ = true;
}

void DoomRenderer::draw_status_bar(const SceneHud& hud) {
  if (sparse_) {
    // Only the named pixels, each looked up in the 320x32 bar; a bar holding none is not composed.
    const std::size_t first = static_cast<std::size_t>(view_height_) * static_cast<std::size_t>(width_);
    auto it = std::lower_bound(pixels_.begin(), pixels_.end(), static_cast<std::uint32_t>(first));
    if (it == pixels_.end()) return;
    if (!bar_valid_ || !same_hud(bar_hud_, hud)) compose_status_bar(hud);
    const std::size_t w = static_cast<std::size_t>(width_);
    for (; it != pixels_.end(); ++it) {
      const std::size_t k = *it - first, y = k / w, x = k % w;
      frame_[*it] = bar_[static_cast<std::size_t>(bar_y_[y]) * 320 + static_cast<std::size_t>(bar_x_[x])];
    }
    return;
  }
  if (!bar_valid_ || !same_hud(bar_hud_, hud)) compose_status_bar(hud);
  if (!bar_scaled_valid_) scale_status_bar();
  std::memcpy(frame_.data() + static_cast<std::size_t>(view_height_) * static_cast<std::size_t>(width_), bar_scaled_.data(),
              bar_scaled_.size());
}

void DoomRenderer::packed(std::span<double> out) const {
  if (out.size() < frame_.size()) {
    throw std::invalid_argument(fmt::format("DoomRenderer::packed: {} doubles for {} pixels", out.size(), frame_.size()));
  }
  const std::array<double, 256>& lut = art_->packed_palette(palette_);
  const std::uint8_t* src = frame_.data();
  double* dst = out.data();
  if (sparse_) {
    for (const std::uint32_t i : pixels_) dst[i] = lut[src[i]];
    return;
  }
  for (std::size_t i = 0, n = frame_.size(); i < n; ++i) dst[i] = lut[src[i]];
}

void DoomRenderer::rgb(std::uint8_t* out) const {
  const Palette& pal = art_->palette(palette_);
  for (std::size_t i = 0, n = frame_.size(); i < n; ++i) {
    const std::size_t p = 3 * std::size_t{frame_[i]};
    out[3 * i] = pal[p];
    out[3 * i + 1] = pal[p + 1];
    out[3 * i + 2] = pal[p + 2];
  }
}

void DoomRenderer::planar(std::uint8_t* out) const {
  const Palette& pal = art_->palette(palette_);
  const std::size_t n = frame_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t p = 3 * std::size_t{frame_[i]};
    out[i] = pal[p];
    out[n + i] = pal[p + 1];
    out[2 * n + i] = pal[p + 2];
  }
}

}  // namespace tpg::vizdoom
