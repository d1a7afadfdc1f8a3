// BipedalWalker rendering with cairo (frames, strip) and giflib (animated GIF); section 10b of the
// bipedal-walker.md spec gives the colours and the geometry of Gymnasium's render().
#include "tpg/render/bipedal_render.hpp"

#include <cairo.h>
#include <fcntl.h>
#include <gif_lib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace tpg {
namespace {

constexpr double kScale = 30.0;
constexpr double kViewW = BipedalRenderer::kWidth;
constexpr double kViewH = BipedalRenderer::kHeight;
constexpr double kTerrainStep = 14.0 / kScale;
constexpr double kTerrainHeight = kViewH / kScale / 4.0;
constexpr int kTerrainLength = 200;
constexpr int kLidarCount = 10;

struct Rgb {
  int r, g, b;
};
constexpr Rgb kSky{215, 215, 255};
constexpr Rgb kCloud{255, 255, 255};
constexpr Rgb kGround{102, 153, 76};
constexpr Rgb kEdgeEven{76, 255, 76};
constexpr Rgb kEdgeOdd{76, 204, 76};
constexpr Rgb kObstacleFill{255, 255, 255};
constexpr Rgb kObstacleLine{153, 153, 153};
constexpr Rgb kHullFill{127, 51, 229};
constexpr Rgb kHullLine{76, 76, 127};
constexpr Rgb kLidar{255, 0, 0};
constexpr Rgb kFlag{230, 51, 0};
constexpr Rgb kBlack{0, 0, 0};

// Leg colours, i = -1 (leg 0, left) or +1 (leg 1).
Rgb leg_fill(int i) { return {153 - 25 * i, 76 - 25 * i, 127 - 25 * i}; }
Rgb leg_line(int i) { return {102 - 25 * i, 51 - 25 * i, 76 - 25 * i}; }

void set_rgb(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

// World metres to image pixels for a view whose left edge is `offset_px` (surface pixels, as
// Gymnasium's surface before it keeps the last VIEWPORT_W columns) and whose height is `height`.
struct View {
  double offset_px = 0.0;
  double height = kViewH;
  double y_lo = 0.0;  ///< world y at the bottom edge (the strip crops the sky and the deep ground)
  double px(double x) const { return x * kScale - offset_px; }
  double py(double y) const { return height - (y - y_lo) * kScale; }
};

void path_polygon(cairo_t* cr, const View& v, const BipedalVec2* p, std::size_t n) {
  cairo_new_path(cr);
  for (std::size_t k = 0; k < n; ++k) cairo_line_to(cr, v.px(p[k].x), v.py(p[k].y));
  cairo_close_path(cr);
}

void fill_and_outline(cairo_t* cr, const View& v, const BipedalVec2* p, std::size_t n, Rgb fill, Rgb line) {
  path_polygon(cr, v, p, n);
  set_rgb(cr, fill);
  cairo_fill_preserve(cr);
  set_rgb(cr, line);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

void line(cairo_t* cr, const View& v, BipedalVec2 a, BipedalVec2 b, Rgb c) {
  cairo_new_path(cr);
  cairo_move_to(cr, v.px(a.x), v.py(a.y));
  cairo_line_to(cr, v.px(b.x), v.py(b.y));
  set_rgb(cr, c);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

struct Terrain {
  std::vector<double> x, y;
  std::vector<BipedalPolygon> obstacles;
};

// Ground quads, then (drawlist order) obstacles and edges, for world x in [x_lo, x_hi].
void draw_terrain_fill(cairo_t* cr, const View& v, const Terrain& t, double x_lo, double x_hi) {
  for (std::size_t i = 0; i + 1 < t.x.size(); ++i) {
    if (t.x[i + 1] < x_lo || t.x[i] > x_hi) continue;
    const BipedalVec2 q[4] = {{t.x[i], t.y[i]}, {t.x[i + 1], t.y[i + 1]}, {t.x[i + 1], 0.0}, {t.x[i], 0.0}};
    path_polygon(cr, v, q, 4);
    set_rgb(cr, kGround);
    cairo_fill_preserve(cr);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);  // aapolygon in the fill colour: closes the seams between quads
  }
}

void draw_terrain_bodies(cairo_t* cr, const View& v, const Terrain& t, double x_lo, double x_hi) {
  // self.terrain holds the obstacle polygons as the terrain loop creates them and the edges after them;
  // both are static, so drawing obstacles first and edges second only changes which one wins at a
  // shared pixel, where the original draws in the same order.
  for (const BipedalPolygon& o : t.obstacles) {
    double lo = o.v[0].x, hi = o.v[0].x;
    for (std::size_t k = 1; k < o.n; ++k) lo = std::min(lo, o.v[k].x), hi = std::max(hi, o.v[k].x);
    if (hi < x_lo || lo > x_hi) continue;
    fill_and_outline(cr, v, o.v.data(), o.n, kObstacleFill, kObstacleLine);
  }
  for (std::size_t i = 0; i + 1 < t.x.size(); ++i) {
    if (t.x[i + 1] < x_lo || t.x[i] > x_hi) continue;
    line(cr, v, {t.x[i], t.y[i]}, {t.x[i + 1], t.y[i + 1]}, i % 2 == 0 ? kEdgeEven : kEdgeOdd);
  }
}

void draw_flag(cairo_t* cr, const View& v) {
  const double x = v.px(kTerrainStep * 3);
  const double y1 = v.py(kTerrainHeight), y2 = y1 - 50;  // 50 px up
  cairo_new_path(cr);
  cairo_move_to(cr, x, y1);
  cairo_line_to(cr, x, y2);
  set_rgb(cr, kBlack);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  cairo_new_path(cr);
  cairo_move_to(cr, x, y2);
  cairo_line_to(cr, x, y2 + 10);
  cairo_line_to(cr, x + 25, y2 + 5);
  cairo_close_path(cr);
  set_rgb(cr, kFlag);
  cairo_fill_preserve(cr);
  set_rgb(cr, kBlack);
  cairo_stroke(cr);
}

using Poses = std::array<BipedalBodyState, 5>;

// Legs in creation order (upper, lower of leg -1, then of leg +1), then the hull: Gymnasium's drawlist.
void draw_walker(cairo_t* cr, const View& v, const std::array<BipedalPolygon, 5>& shapes, const Poses& bodies) {
  static constexpr std::size_t kOrder[5] = {1, 2, 3, 4, 0};
  for (std::size_t b : kOrder) {
    const BipedalPolygon& s = shapes[b];
    const BipedalBodyState& st = bodies[b];
    const double c = std::cos(st.angle), sn = std::sin(st.angle);
    BipedalVec2 w[8];
    for (std::size_t k = 0; k < s.n; ++k)
      w[k] = {st.x + c * s.v[k].x - sn * s.v[k].y, st.y + sn * s.v[k].x + c * s.v[k].y};
    const int i = b <= 2 ? -1 : 1;
    if (b == 0)
      fill_and_outline(cr, v, w, s.n, kHullFill, kHullLine);
    else
      fill_and_outline(cr, v, w, s.n, leg_fill(i), leg_line(i));
  }
}

void check_png(cairo_status_t st, const std::string& path) {
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot write " + path + ": " + cairo_status_to_string(st));
}

}  // namespace

std::vector<BipedalCloud> bipedal_clouds(const BipedalWalkerBase& env) {
  const std::span<const BipedalRngDraw> d = env.rng_draws();
  constexpr std::size_t kPerCloud = 11, kClouds = kTerrainLength / 20, kDraws = kPerCloud * kClouds;
  std::vector<BipedalCloud> out;
  if (d.size() < kDraws + 1) return out;
  const std::size_t first = d.size() - 1 - kDraws;
  const double y0 = kViewH / kScale * 3 / 4;
  for (std::size_t c = 0; c < kClouds; ++c) {
    const BipedalRngDraw* r = d.data() + first + c * kPerCloud;
    if (r[0].kind != BipedalRngDraw::Kind::kUniform || r[0].hi != kTerrainLength) return {};
    BipedalCloud cl;
    const double x0 = r[0].value * kTerrainStep;
    for (int a = 0; a < 5; ++a) {
      const double ang = 3.14 * 2 * a / 5;
      cl.p[a] = {x0 + 15 * kTerrainStep * std::sin(ang) + r[1 + 2 * a].value,
                 y0 + 5 * kTerrainStep * std::cos(ang) + r[2 + 2 * a].value};
    }
    cl.x1 = cl.x2 = cl.p[0].x;
    for (const BipedalVec2& p : cl.p) cl.x1 = std::min(cl.x1, p.x), cl.x2 = std::max(cl.x2, p.x);
    out.push_back(cl);
  }
  return out;
}

struct BipedalRenderer::Impl {
  std::vector<BipedalCloud> clouds;
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  std::vector<std::uint8_t> rgb;
  std::uint32_t frames = 0;
  int lidar_render = 0;  // Gymnasium's self.lidar_render, 0 after reset
  bool have_scene = false;
  Terrain terrain;
  std::array<BipedalPolygon, 5> shapes{};
  std::vector<Poses> poses;  // every frame

  Impl() {
    surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, BipedalRenderer::kWidth, BipedalRenderer::kHeight);
    cr = cairo_create(surface);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    rgb.resize(std::size_t{BipedalRenderer::kWidth} * BipedalRenderer::kHeight * 3);
  }
  ~Impl() {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
  void copy_rgb() {
    cairo_surface_flush(surface);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    std::uint8_t* o = rgb.data();
    for (int y = 0; y < BipedalRenderer::kHeight; ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
      for (int x = 0; x < BipedalRenderer::kWidth; ++x) {
        const std::uint32_t p = row[x];
        *o++ = static_cast<std::uint8_t>(p >> 16);
        *o++ = static_cast<std::uint8_t>(p >> 8);
        *o++ = static_cast<std::uint8_t>(p);
      }
    }
  }
};

BipedalRenderer::BipedalRenderer(std::vector<BipedalCloud> clouds) : impl_(std::make_unique<Impl>()) {
  impl_->clouds = std::move(clouds);
}
BipedalRenderer::~BipedalRenderer() = default;
const std::vector<std::uint8_t>& BipedalRenderer::rgb() const { return impl_->rgb; }
std::uint32_t BipedalRenderer::frames() const { return impl_->frames; }

void BipedalRenderer::frame(const BipedalScene& scene, const std::string& png_path) {
  Impl& m = *impl_;
  if (!m.have_scene) {
    m.terrain.x.assign(scene.terrain_x.begin(), scene.terrain_x.end());
    m.terrain.y.assign(scene.terrain_y.begin(), scene.terrain_y.end());
    m.terrain.obstacles.assign(scene.obstacles.begin(), scene.obstacles.end());
    m.shapes = scene.body_shapes;
    m.have_scene = true;
  }
  m.poses.push_back(scene.bodies);
  cairo_t* cr = m.cr;
  // scroll = hull.x - VIEWPORT_W / SCALE / 5; the kept columns start at max(0, scroll) * SCALE.
  const double scroll = scene.bodies[0].x - kViewW / kScale / 5;
  const View v{std::max(0.0, scroll) * kScale, kViewH};
  const double x_lo = v.offset_px / kScale, x_hi = x_lo + kViewW / kScale;

  // Sky over the whole frame (Gymnasium leaves the part right of scroll + VIEWPORT_W black when
  // scroll < 0; we paint it).
  set_rgb(cr, kSky);
  cairo_paint(cr);
  // Clouds with half the scroll (parallax), culled as the original does.
  for (const BipedalCloud& c : m.clouds) {
    if (c.x2 < scroll / 2 || c.x1 > scroll / 2 + kViewW / kScale) continue;
    cairo_new_path(cr);
    for (const BipedalVec2& p : c.p) cairo_line_to(cr, p.x * kScale + scroll * kScale / 2 - v.offset_px, v.py(p.y));
    cairo_close_path(cr);
    set_rgb(cr, kCloud);
    cairo_fill_preserve(cr);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
  draw_terrain_fill(cr, v, m.terrain, x_lo - 1, x_hi + 1);
  // One lidar ray per frame: counter values 0..9 draw rays 0..9, 10..19 draw rays 9..0.
  m.lidar_render = (m.lidar_render + 1) % 100;
  if (m.lidar_render < 2 * kLidarCount) {
    const int i = m.lidar_render < kLidarCount ? m.lidar_render : 2 * kLidarCount - 1 - m.lidar_render;
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);  // pygame.draw.line: aliased, pure red
    line(cr, v, scene.lidar_from[i], scene.lidar_to[i], kLidar);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  }
  draw_terrain_bodies(cr, v, m.terrain, x_lo - 1, x_hi + 1);
  draw_walker(cr, v, m.shapes, scene.bodies);
  draw_flag(cr, v);
  ++m.frames;
  m.copy_rgb();
  if (!png_path.empty()) check_png(cairo_surface_write_to_png(m.surface, png_path.c_str()), png_path);
}

void BipedalRenderer::write_strip(const std::string& png_path, std::uint32_t every,
                                  const std::vector<std::string>& caption) const {
  const Impl& m = *impl_;
  if (m.poses.empty()) throw std::logic_error("write_strip before any frame");
  double lo = m.poses.front()[0].x, hi = lo;
  for (const Poses& p : m.poses) lo = std::min(lo, p[0].x), hi = std::max(hi, p[0].x);
  lo -= 2.5;  // room for the legs and the hull's half length (about 1.1 m) either side
  hi += 2.5;
  const int width = static_cast<int>(std::ceil((hi - lo) * kScale));
  // Vertically: from 1 m below the lowest terrain point in range to 1.5 m above the highest body.
  double y_lo = 1e9, y_hi = -1e9;
  for (std::size_t i = 0; i < m.terrain.x.size(); ++i)
    if (m.terrain.x[i] >= lo && m.terrain.x[i] <= hi) y_lo = std::min(y_lo, m.terrain.y[i]);
  for (const Poses& p : m.poses)
    for (const BipedalBodyState& b : p) y_lo = std::min(y_lo, b.y - 1.0), y_hi = std::max(y_hi, b.y);
  y_lo = std::max(0.0, y_lo - 1.0);
  y_hi += 1.5;
  const int height = static_cast<int>(std::ceil((y_hi - y_lo) * kScale));
  if (every == 0) {
    // About one pose per 40 px (1.3 m, most of a hull length) of walked distance, at least every 4th frame.
    const double walked_px = std::max(1.0, (hi - lo - 5.0) * kScale);
    // At least 10 poses over the episode, whatever the distance (a walker that stalls still shows its moves).
    const long most = std::max(4L, static_cast<long>(m.poses.size() / 10));
    every = static_cast<std::uint32_t>(std::clamp(std::lround(m.poses.size() * 40.0 / walked_px), 4L, most));
  }
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* cr = cairo_create(s);
  const View v{lo * kScale, static_cast<double>(height), y_lo};
  set_rgb(cr, kSky);
  cairo_paint(cr);
  draw_terrain_fill(cr, v, m.terrain, lo - 1, hi + 1);
  draw_terrain_bodies(cr, v, m.terrain, lo - 1, hi + 1);
  draw_flag(cr, v);
  std::vector<std::size_t> picks;
  for (std::size_t k = 0; k < m.poses.size(); k += every) picks.push_back(k);
  if (picks.back() != m.poses.size() - 1) picks.push_back(m.poses.size() - 1);
  for (std::size_t j = 0; j < picks.size(); ++j) {
    // Oldest faintest: alpha from 0.2 up to 1 for the last pose; each pose composited as a group so
    // its own overlapping parts do not darken.
    const double t = picks.size() == 1 ? 1.0 : static_cast<double>(j) / (picks.size() - 1);
    cairo_push_group(cr);
    draw_walker(cr, v, m.shapes, m.poses[picks[j]]);
    cairo_pop_group_to_source(cr);
    cairo_paint_with_alpha(cr, 0.2 + 0.8 * t * t);
  }
  // The caption, dark on the sky (cairo's toy text API: whatever sans font fontconfig finds).
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11.0);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  for (std::size_t i = 0; i < caption.size(); ++i) {
    cairo_move_to(cr, 6.0, 14.0 + 13.0 * static_cast<double>(i));
    cairo_show_text(cr, caption[i].c_str());
  }
  cairo_destroy(cr);
  const cairo_status_t st = cairo_surface_write_to_png(s, png_path.c_str());
  cairo_surface_destroy(s);
  check_png(st, png_path);
}

// ---- GIF ---------------------------------------------------------------------------------------

namespace {
[[noreturn]] void gif_fail(const std::string& what, const std::string& path, int err) {
  const char* msg = GifErrorString(err);
  throw std::runtime_error("GIF " + what + " " + path + ": " + (msg ? msg : "unknown error"));
}
}  // namespace

GifWriter::GifWriter(const std::string& path, int width, int height, double fps)
    : width_(width), height_(height), delay_cs_(static_cast<int>(std::lround(100.0 / fps))), path_(path) {
  // EGifOpenFileName creates the file with mode 0600; open it ourselves for the usual 0666 & ~umask.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
  if (fd < 0) throw std::runtime_error("cannot open " + path);
  int err = 0;
  GifFileType* g = EGifOpenFileHandle(fd, &err);  // owns fd from here
  if (!g) {
    ::close(fd);
    gif_fail("cannot open", path, err);
  }
  gif_ = g;
  EGifSetGifVersion(g, true);
  if (EGifPutScreenDesc(g, width, height, 8, 0, nullptr) == GIF_ERROR) gif_fail("screen descriptor", path, g->Error);
  // NETSCAPE2.0 application extension: loop forever.
  static const unsigned char kApp[] = "NETSCAPE2.0";
  static const unsigned char kLoop[3] = {1, 0, 0};
  if (EGifPutExtensionLeader(g, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(g, 11, kApp) == GIF_ERROR || EGifPutExtensionBlock(g, 3, kLoop) == GIF_ERROR ||
      EGifPutExtensionTrailer(g) == GIF_ERROR)
    gif_fail("loop extension", path, g->Error);
}

GifWriter::~GifWriter() {
  try {
    close();
  } catch (...) {
  }
}

void GifWriter::add(const std::uint8_t* rgb) {
  auto* g = static_cast<GifFileType*>(gif_);
  if (!g) throw std::logic_error("GifWriter::add after close");
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  std::vector<GifByteType> r(n), gr(n), b(n), idx(n);
  for (std::size_t k = 0; k < n; ++k) r[k] = rgb[3 * k], gr[k] = rgb[3 * k + 1], b[k] = rgb[3 * k + 2];
  int colors = 256;
  GifColorType palette[256] = {};
  if (GifQuantizeBuffer(static_cast<unsigned>(width_), static_cast<unsigned>(height_), &colors, r.data(), gr.data(),
                        b.data(), idx.data(), palette) == GIF_ERROR)
    throw std::runtime_error("GifQuantizeBuffer failed for " + path_);
  ColorMapObject* map = GifMakeMapObject(256, palette);
  if (!map) throw std::bad_alloc();
  GraphicsControlBlock gcb{};
  gcb.DisposalMode = DISPOSAL_UNSPECIFIED;
  gcb.UserInputFlag = false;
  gcb.DelayTime = delay_cs_;
  gcb.TransparentColor = NO_TRANSPARENT_COLOR;
  GifByteType ext[4];
  EGifGCBToExtension(&gcb, ext);
  bool ok = EGifPutExtension(g, GRAPHICS_EXT_FUNC_CODE, 4, ext) != GIF_ERROR &&
            EGifPutImageDesc(g, 0, 0, width_, height_, false, map) != GIF_ERROR;
  for (int y = 0; ok && y < height_; ++y)
    ok = EGifPutLine(g, idx.data() + static_cast<std::size_t>(y) * width_, width_) != GIF_ERROR;
  GifFreeMapObject(map);
  if (!ok) gif_fail("frame", path_, g->Error);
  ++frames_;
}

void GifWriter::close() {
  auto* g = static_cast<GifFileType*>(gif_);
  if (!g) return;
  gif_ = nullptr;
  int err = 0;
  if (EGifCloseFile(g, &err) == GIF_ERROR) gif_fail("cannot close", path_, err);
}

// ---- one episode into a directory -----------------------------------------------------------------

BipedalEpisodeRecorder::BipedalEpisodeRecorder(const std::string& dir, const BipedalWalkerBase& env,
                                               BipedalRenderOptions opt)
    : dir_(dir), opt_(opt), renderer_(bipedal_clouds(env)) {
  std::filesystem::create_directories(dir_);
  if (opt_.gif_every > 0)
    gif_ = std::make_unique<GifWriter>((std::filesystem::path(dir_) / "episode.gif").string(), BipedalRenderer::kWidth,
                                       BipedalRenderer::kHeight, opt_.gif_fps);
}

BipedalEpisodeRecorder::~BipedalEpisodeRecorder() = default;

void BipedalEpisodeRecorder::record(const BipedalScene& scene) {
  const std::uint32_t k = renderer_.frames();
  std::string png;
  if (opt_.frame_pngs) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05u.png", static_cast<unsigned>(k));
    png = (std::filesystem::path(dir_) / name).string();
  }
  renderer_.frame(scene, png);
  if (gif_ && k % opt_.gif_every == 0) gif_->add(renderer_.rgb().data());
}

void BipedalEpisodeRecorder::finish() {
  if (finished_) return;
  finished_ = true;
  if (gif_) gif_->close();
  if (renderer_.frames() > 0)
    renderer_.write_strip((std::filesystem::path(dir_) / "strip.png").string(), opt_.strip_every, caption_);
}

}  // namespace tpg
