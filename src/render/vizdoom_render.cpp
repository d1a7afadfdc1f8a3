// PNG, GIF and contact-sheet output of ViZDoom-scenario episodes (cairo writes PNG, giflib the GIF).

#include "tpg/render/vizdoom_render.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "tpg/render/bipedal_render.hpp"  // GifWriter

namespace tpg {
namespace {

/// Nearest-neighbour upscale of interleaved RGB.
void upscale(const std::uint8_t* rgb, int w, int h, int s, std::vector<std::uint8_t>& out) {
  out.resize(static_cast<std::size_t>(w) * s * h * s * 3);
  for (int y = 0; y < h * s; ++y)
    for (int x = 0; x < w * s; ++x) {
      const std::uint8_t* p = rgb + (static_cast<std::size_t>(y / s) * w + x / s) * 3;
      std::uint8_t* q = out.data() + (static_cast<std::size_t>(y) * w * s + x) * 3;
      q[0] = p[0], q[1] = p[1], q[2] = p[2];
    }
}

}  // namespace

void write_rgb_png(const std::string& path, const std::uint8_t* rgb, int width, int height, int scale) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width * scale, height * scale);
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < height * scale; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < width * scale; ++x) {
      const std::uint8_t* p = rgb + (static_cast<std::size_t>(y / scale) * width + x / scale) * 3;
      row[x] = (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | p[2];
    }
  }
  cairo_surface_mark_dirty(s);
  const cairo_status_t st = cairo_surface_write_to_png(s, path.c_str());
  cairo_surface_destroy(s);
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(fmt::format("cannot write {}: {}", path, cairo_status_to_string(st)));
}

VizdoomEpisodeRecorder::VizdoomEpisodeRecorder(const std::string& dir, int width, int height,
                                               VizdoomRenderOptions opt)
    : dir_(dir), width_(width), height_(height), opt_(opt) {
  std::filesystem::create_directories(dir_);
  gif_ = std::make_unique<GifWriter>((std::filesystem::path(dir_) / "episode.gif").string(), width_ * opt_.scale,
                                     height_ * opt_.scale, opt_.fps);
}

VizdoomEpisodeRecorder::~VizdoomEpisodeRecorder() {
  try {
    finish();
  } catch (...) {
  }
}

void VizdoomEpisodeRecorder::record(const std::uint8_t* rgb) {
  if (finished_) throw std::logic_error("VizdoomEpisodeRecorder::record after finish");
  if (opt_.frame_pngs)
    write_rgb_png((std::filesystem::path(dir_) / fmt::format("frame_{:05}.png", frames_)).string(), rgb, width_,
                  height_, opt_.scale);
  upscale(rgb, width_, height_, opt_.scale, scaled_);
  gif_->add(scaled_.data());
  kept_.emplace_back(rgb, rgb + static_cast<std::size_t>(width_) * height_ * 3);
  ++frames_;
}

void VizdoomEpisodeRecorder::finish() {
  if (finished_) return;
  finished_ = true;
  gif_->close();
  if (kept_.empty()) return;
  // Contact sheet: frames at evenly spaced indices from the first to the last, 2 px gaps.
  const int cols = opt_.sheet_columns, rows = opt_.sheet_rows, gap = 2;
  const int n = std::min<int>(cols * rows, static_cast<int>(kept_.size()));
  const int used_rows = (n + cols - 1) / cols;
  const int sw = cols * width_ + (cols + 1) * gap, sh = used_rows * height_ + (used_rows + 1) * gap;
  std::vector<std::uint8_t> sheet(static_cast<std::size_t>(sw) * sh * 3, 40);
  for (int k = 0; k < n; ++k) {
    const std::size_t idx = n == 1 ? 0 : static_cast<std::size_t>(k) * (kept_.size() - 1) / (n - 1);
    const int ox = gap + (k % cols) * (width_ + gap), oy = gap + (k / cols) * (height_ + gap);
    for (int y = 0; y < height_; ++y)
      std::copy_n(kept_[idx].data() + static_cast<std::size_t>(y) * width_ * 3, width_ * 3,
                  sheet.data() + (static_cast<std::size_t>(oy + y) * sw + ox) * 3);
  }
  write_rgb_png((std::filesystem::path(dir_) / "sheet.png").string(), sheet.data(), sw, sh, 1);
}

}  // namespace tpg
