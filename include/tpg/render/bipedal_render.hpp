#pragma once
// Drawing BipedalWalker episodes the way Gymnasium's render() does (bipedal-walker.md section 10b):
// 600 x 400 px at 30 px per metre, the camera following the hull, sky, parallax clouds, filled terrain
// with its edge lines, obstacles, the start flag, legs and hull as filled and outlined polygons, and
// the one red lidar ray per frame that render() cycles through. Also an overlay "strip" of the whole
// walk (the walker every k steps over the terrain of the walked range) and an animated GIF.
// cairo and giflib stay inside src/render/bipedal_render.cpp.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tpg/envs/bipedal/bipedal_walker.hpp"

namespace tpg {

/// One of the 10 cloud polygons of `_generate_clouds`, in world metres (drawn with half the scroll).
struct BipedalCloud {
  std::array<BipedalVec2, 5> p{};
  double x1 = 0.0;  ///< min x of p
  double x2 = 0.0;  ///< max x of p
};

/// The clouds of the env's last reset, rebuilt from its recorded numpy draws (the 110 draws just
/// before the initial force, section 3). Empty if the draws do not have that layout.
std::vector<BipedalCloud> bipedal_clouds(const BipedalWalkerBase& env);

/// Draws frames, remembers every frame's body poses for the strip.
class BipedalRenderer {
 public:
  static constexpr int kWidth = 600;
  static constexpr int kHeight = 400;

  explicit BipedalRenderer(std::vector<BipedalCloud> clouds = {});
  ~BipedalRenderer();
  BipedalRenderer(const BipedalRenderer&) = delete;
  BipedalRenderer& operator=(const BipedalRenderer&) = delete;

  /// Draws one frame of `scene` (one render() call: advances the lidar counter) and writes it as a
  /// PNG to `png_path` unless that is empty. The first call after a reset is Gymnasium's first render.
  void frame(const BipedalScene& scene, const std::string& png_path = "");
  /// The last frame as packed RGB bytes, row-major, kWidth * kHeight * 3.
  const std::vector<std::uint8_t>& rgb() const;
  /// Frames drawn so far.
  std::uint32_t frames() const;
  /// Writes the overlay of the walk: the terrain once over the walked range and the walker every
  /// `every` frames (0: chosen from the walked distance), older poses fainter, the last one opaque;
  /// `caption` lines (the episode's gait figures, say) in its top-left corner.
  void write_strip(const std::string& png_path, std::uint32_t every = 0,
                   const std::vector<std::string>& caption = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Streams an animated GIF89a (looping) with giflib, each frame quantised to its own 256-colour
/// palette by GifQuantizeBuffer.
class GifWriter {
 public:
  GifWriter(const std::string& path, int width, int height, double fps);
  ~GifWriter();
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;
  /// `rgb`: width * height * 3 bytes, row-major.
  void add(const std::uint8_t* rgb);
  /// Finishes the file (also done by the destructor, which swallows errors).
  void close();
  std::uint32_t frames() const { return frames_; }

 private:
  void* gif_ = nullptr;  // GifFileType*
  int width_, height_, delay_cs_;
  std::uint32_t frames_ = 0;
  std::string path_;
};

struct BipedalRenderOptions {
  bool frame_pngs = true;           ///< frame_00000.png, one per frame
  std::uint32_t gif_every = 2;      ///< every n-th frame goes into episode.gif (0: no GIF)
  double gif_fps = 25.0;
  std::uint32_t strip_every = 0;    ///< 0: automatic
};

/// One episode into a directory: frame_NNNNN.png, strip.png and episode.gif. Call record() after
/// reset and after every step, then finish().
class BipedalEpisodeRecorder {
 public:
  BipedalEpisodeRecorder(const std::string& dir, const BipedalWalkerBase& env_after_reset,
                         BipedalRenderOptions opt = {});
  ~BipedalEpisodeRecorder();
  void record(const BipedalScene& scene);
  /// Lines printed in the strip's corner (set before finish()).
  void set_caption(std::vector<std::string> lines) { caption_ = std::move(lines); }
  void finish();
  std::uint32_t frames() const { return renderer_.frames(); }

 private:
  std::string dir_;
  BipedalRenderOptions opt_;
  BipedalRenderer renderer_;
  std::unique_ptr<GifWriter> gif_;
  std::vector<std::string> caption_;
  bool finished_ = false;
};

}  // namespace tpg
