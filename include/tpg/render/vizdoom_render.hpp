#pragma once
// Writing ViZDoom-scenario episodes to disk (`tpg play Vizdoom* --render DIR`): every frame as a PNG
// (frame_NNNNN.png, the frame the agent saw, scaled up by whole pixels), an animated episode.gif at
// the game's 35 tics per second divided by the frame skip, and sheet.png, a contact sheet of frames
// spread evenly over the episode. The frames come in as interleaved RGB (DoomRenderer::rgb()).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace tpg {

class GifWriter;

/// Writes `rgb` (width*height*3 bytes) as a PNG, each pixel drawn as scale x scale; throws naming the
/// file on failure.
void write_rgb_png(const std::string& path, const std::uint8_t* rgb, int width, int height, int scale = 1);

struct VizdoomRenderOptions {
  int scale = 2;                   ///< pixels per rendered pixel in the PNGs and the GIF
  bool frame_pngs = true;          ///< frame_NNNNN.png for every frame
  double fps = 35.0 / 4.0;         ///< GIF rate: ticrate / frame skip plays in real time
  int sheet_columns = 6;           ///< contact sheet: columns x rows frames
  int sheet_rows = 4;
};

/// One episode into a directory. Call record() after reset and after every step, then finish().
class VizdoomEpisodeRecorder {
 public:
  VizdoomEpisodeRecorder(const std::string& dir, int width, int height, VizdoomRenderOptions opt = {});
  ~VizdoomEpisodeRecorder();
  VizdoomEpisodeRecorder(const VizdoomEpisodeRecorder&) = delete;
  VizdoomEpisodeRecorder& operator=(const VizdoomEpisodeRecorder&) = delete;
  void record(const std::uint8_t* rgb);
  /// Writes sheet.png and closes episode.gif.
  void finish();
  std::uint32_t frames() const { return frames_; }

 private:
  std::string dir_;
  int width_, height_;
  VizdoomRenderOptions opt_;
  std::unique_ptr<GifWriter> gif_;
  std::vector<std::vector<std::uint8_t>> kept_;  // every frame, for the contact sheet (small: 57.6 KB each)
  std::vector<std::uint8_t> scaled_;
  std::uint32_t frames_ = 0;
  bool finished_ = false;
};

}  // namespace tpg
