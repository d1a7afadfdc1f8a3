#pragma once
// A Doom-style 2.5D software renderer for the one-sector maps of the five scenarios
// (vizdoom-scenarios.md section 1.5): wall columns and floor/ceiling spans with the vanilla light
// tables (scalelight/zlight, fake contrast, extralight), billboard sprites with 8 rotations clipped
// by the wall depth, the pistol psprite, the STBAR status bar and the PLAYPAL screen flashes.
//
// Projection (section 1.5): horizontal focal length W/2 (FOV 90 degrees), vertical focal length 1.2
// times that (Doom's 320x200 pixel aspect), the horizon at the centre of the 3D view; with the HUD the
// status bar takes the bottom rows (the constructor's bar_rows; VizdoomEnv passes ViZDoom's under
// sim 2). A renderer owns its frame buffer; the art is shared read-only. render() allocates nothing
// once the map's tables are built (first call per map).
//
// Sparse frames (issue 34): an agent's programs read a few hundred of the frame's pixels, so training
// can name them (set_pixels) and render() then draws only those, each bit-identical to the full
// frame's: the per-column and per-row set-up (wall hits, the spans of R_MakeSpans, sprite and psprite
// placement) runs as for a full frame, and only the fills visit the named rows and columns. The fixed-
// point texture steps are sums of a constant in 32-bit arithmetic, so a pixel's step count times the
// constant lands exactly where the fill's running sum does.

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "tpg/envs/vizdoom/art.hpp"
#include "tpg/envs/vizdoom/scene.hpp"

namespace tpg::vizdoom {

class DoomRenderer {
 public:
  /// Any size from 16x16 to 4096x4096; the projection assumes 4:3 (160x120, 320x240, ...).
  /// `bar_rows`: the status bar's height in rows, its 320x32 art scaled to width x bar_rows (32 rows
  /// at 320 wide: unscaled); -1 means floor(height * 32 / 200), vanilla's proportion (sim 1).
  DoomRenderer(std::shared_ptr<const DoomArt> art, int width = 160, int height = 120, int bar_rows = -1);

  /// Draws one tic's view. Throws std::invalid_argument if scene.map is null or names art the
  /// DoomArt lacks (only when the map is first seen).
  void render(const DoomScene& scene);

  /// From now on render() draws only these pixels (row-major indices, any order; duplicates and
  /// indices past the frame are ignored); the rest of the frame keeps whatever it held, and packed()
  /// writes only these. An empty set draws nothing. Allocates only when the set grows.
  void set_pixels(std::span<const std::uint32_t> pixels);
  /// Back to full frames (the default).
  void set_all_pixels() { sparse_ = false; }

  /// Frames on demand (issue 34): prepare() does render()'s set-up for the scene (walls per column,
  /// the flats' spans, the sprites' and psprites' placement) and draws nothing; pixel(i) is then the
  /// palette index render() would draw at row-major index i. Each pixel costs a few lookups, so a
  /// decision that reads a few hundred pixels does not pay for the frame.
  void prepare(const DoomScene& scene);
  std::uint8_t pixel(std::uint32_t i);
  /// Writes into out[i] the packed value of each named pixel i whose marks[i] is not `mark`, and sets
  /// marks[i] to `mark` (indices past the frame ignored): each pixel is drawn once per frame however
  /// many steps of a decision ask for it (VizdoomEnv::fill).
  void packed_pixels_once(std::span<const std::uint32_t> pixels, std::uint32_t* marks, std::uint32_t mark,
                          double* out);
  /// Whether render() draws only the pixels of set_pixels.
  bool sparse() const { return sparse_; }

  int width() const { return width_; }
  int height() const { return height_; }
  /// Rows of the 3D view in the last frame (height(), or height() minus the status bar).
  int view_height() const { return view_height_; }
  /// Rows the status bar takes when the HUD is shown: floor(height * 32 / 200).
  int status_bar_rows() const { return bar_rows_; }
  const DoomArt& art() const { return *art_; }

  /// width*height palette indices, row-major, after the colormaps, before the palette.
  const std::uint8_t* indexed() const { return frame_.data(); }
  /// One double per pixel, R<<16 | G<<8 | B through the scene's palette (the thesis's observation).
  void packed(std::span<double> out) const;
  /// Interleaved RGB, width*height*3 bytes.
  void rgb(std::uint8_t* out) const;
  /// Planar RGB (ViZDoom's CRCGCB): the R plane, then G, then B, each width*height bytes.
  void planar(std::uint8_t* out) const;

 private:
  /// What render() needs of a map, resolved once per map (cached by pointer and contents).
  struct MapTables {
    DoomMap map;                        ///< a copy, to detect a changed map behind the same pointer
    const DoomMap* source = nullptr;
    const Picture* texture = nullptr;
    std::array<const std::uint8_t*, 3> floor{};  ///< NUKAGE1..3 animate; otherwise all three equal
    const std::uint8_t* ceiling = nullptr;
    std::vector<int> contrast;  ///< fake contrast per wall: -1 along x, +1 along y, 0 diagonal (R_StoreWallRange)
    std::vector<double> length;
  };
  /// A wall in camera space for the current frame.
  struct WallView {
    double f1, l1, f2, l2;  ///< forward depth and lateral (left positive) of a and b
    int x_first, x_last;    ///< columns it may cover
    bool visible;
  };
  struct SpriteOrder {
    double depth;
    std::uint32_t index;
  };

  /// A wall column's fill: texture column, colormap and the 16.16 texture row at its first row and per row.
  struct ColumnFill {
    const std::uint8_t* texcol = nullptr;
    const std::uint8_t* cmap = nullptr;
    std::uint32_t frac = 0, dfrac = 0;
  };
  /// One span of a flat (R_MapPlane): row y from x1 to x2, world position at x1 and per column.
  struct SpanFill {
    std::uint16_t y, x1, x2;
    std::uint32_t xf, yf, xs, ys;
    const std::uint8_t* cmap;
    const std::uint8_t* flat;
  };
  /// A sprite placed in the frame (R_ProjectSprite), in drawing order.
  struct VisSprite {
    const Picture* pic;
    bool flip;
    int x0, x1;  ///< columns [x0, x1)
    int y_min, y_max;  ///< rows outside [y_min, y_max) are in no column's posts
    double depth, x_left, inv_x, top, yscale;
    std::uint32_t dfrac;
    const std::uint8_t* cmap;
  };
  /// A psprite layer (gun, then flash) placed in the frame (R_DrawPSprite).
  struct PspFill {
    const Picture* pic;
    const std::uint8_t* cmap;
    double xs, x_left, top;
    int x0, x1, y0, y1;
    std::uint32_t frac, dfrac;
  };
  /// One column of a picture's posts in the frame: rows [y0, y1), the 16.16 picture row at y0 and per row.
  struct PostColumn {
    const std::uint8_t* pix = nullptr;
    const std::uint8_t* opq = nullptr;
    const std::uint8_t* cmap = nullptr;
    int y0 = 0, y1 = 0;
    std::uint32_t frac = 0, dfrac = 0;
    std::size_t rows = 0;
    /// The picture row at frame row y: the fill's running sum after y - y0 steps.
    std::size_t row(int y) const {
      return std::min<std::size_t>((frac + static_cast<std::uint32_t>(y - y0) * dfrac) >> 16, rows - 1);
    }
  };

  void prepare_map(const DoomMap& map);
  void setup_walls(const DoomScene& scene);
  void setup_flats(const DoomScene& scene);
  void setup_sprites(const DoomScene& scene);
  void setup_weapon(const DoomScene& scene);
  void draw_walls();
  void draw_flats();
  void draw_sprites();
  void draw_weapon();
  std::uint8_t wall_texel(const ColumnFill& f, int k) const;
  static std::uint8_t flat_texel(const SpanFill& f, int x);
  PostColumn sprite_column(const VisSprite& v, int x) const;
  PostColumn weapon_column(const PspFill& f, int x) const;
  void draw_posts(const PostColumn& pc, int x);
  void draw_status_bar(const SceneHud& hud);
  /// Composes the 320x32 bar for `hud` (bar_); scale_status_bar maps it to the frame's size (bar_scaled_).
  void compose_status_bar(const SceneHud& hud);
  void scale_status_bar();
  void draw_picture_320(const Picture* p, int x, int y);
  void draw_number(int value, int x, int y, const std::array<const Picture*, 10>& font);

  /// The named pictures, resolved once (nullptr where the art lacks one).
  struct NamedPictures {
    std::array<const Picture*, 5> gun{};  ///< PISGA0..E0
    const Picture* flash = nullptr;       ///< PISFA0
    const Picture* bar = nullptr;         ///< STBAR
    const Picture* arms = nullptr;        ///< STARMS
    const Picture* percent = nullptr;     ///< STTPRCNT
    const Picture* minus = nullptr;       ///< STTMINUS
    std::array<const Picture*, 10> tall{}, yellow{}, gray{};  ///< STTNUM, STYSNUM, STGNUM
    std::array<std::array<const Picture*, 3>, 5> straight{};  ///< STFST<pain><look>
    std::array<const Picture*, 5> ouch{};                     ///< STFOUCH<pain>
    const Picture* dead = nullptr;                            ///< STFDEAD0
  };

  std::shared_ptr<const DoomArt> art_;
  std::array<const std::uint8_t*, 32> cmap_{};  ///< art_->colormap(level).data() for the 32 levels (NUMCOLORMAPS)
  NamedPictures pics_;
  int width_;
  int height_;
  int bar_rows_;
  int view_height_ = 0;
  int palette_ = 0;
  double focal_x_;  ///< W/2
  double focal_y_;  ///< 1.2 * W/2
  double center_y_ = 0.0;

  std::vector<std::uint8_t> frame_;
  std::vector<double> column_tan_;  ///< lateral/forward of each column's centre ray (left positive)
  std::vector<double> ray_x_, ray_y_;  ///< per-column ray direction in world space (forward component 1)
  std::vector<double> wall_depth_;     ///< forward depth of the wall seen in each column (sprite clipping)
  std::vector<int> wall_index_;
  std::vector<double> wall_u_;
  std::vector<int> ceiling_end_;  ///< ceiling rows [0, ceiling_end) per column
  std::vector<int> floor_start_;  ///< floor rows [floor_start, view height) per column
  std::vector<int> span_start_;   ///< R_MakeSpans: the column where each row's open span began
  std::vector<SpriteOrder> order_;

  std::unique_ptr<MapTables> map_;
  std::vector<WallView> walls_;

  // The frame's set-up (prepare): what the fills and pixel() draw from.
  std::vector<ColumnFill> col_fill_;
  std::uint32_t tex_h_ = 1;
  bool tex_pow2_ = true;
  std::vector<SpanFill> spans_;
  std::vector<std::uint32_t> row_span_first_;  ///< height + 1 offsets into row_spans_
  std::vector<std::uint32_t> row_spans_;       ///< indices into spans_, by row
  std::vector<VisSprite> vis_;
  // Per column the sprites that can show in it (in front of its wall), far to near: pixel() looks at
  // these instead of every sprite of the frame (Health Gathering's medkits made that loop most of
  // pixel()'s time).
  std::vector<std::uint32_t> col_sprite_first_;  ///< width + 1 offsets into col_sprites_
  std::vector<std::uint32_t> col_sprites_;       ///< indices into vis_, ascending (far to near) per column
  std::array<PspFill, 2> psp_{};
  int psp_count_ = 0;
  bool hud_visible_ = false;
  SceneHud hud_{};
  bool bar_checked_ = false;    ///< pixel() has brought bar_ up to hud_ in this frame
  std::uint64_t row_magic_ = 0;  ///< 2^40 / width + 1: pixel()'s row of an index by a multiply

  // Sparse frames: the named pixels, and the same as rows per column and columns per row (CSR).
  bool sparse_ = false;
  std::vector<std::uint32_t> pixels_;     ///< sorted, distinct
  std::vector<std::uint32_t> col_first_;  ///< width + 1 offsets into col_rows_
  std::vector<std::uint16_t> col_rows_;   ///< ascending within a column
  std::vector<std::uint32_t> row_first_;  ///< height + 1 offsets into row_cols_
  std::vector<std::uint16_t> row_cols_;   ///< ascending within a row
  std::vector<std::uint32_t> cursor_;  ///< the counting sorts' scratch (set_pixels, setup_flats, setup_sprites)
  /// Whether column x holds a named pixel (sparse frames).
  bool column_named(std::size_t x) const { return col_first_[x] != col_first_[x + 1]; }
  /// The named rows of column x in [y0, y1) (sparse frames).
  std::span<const std::uint16_t> rows_in(int x, int y0, int y1) const;
  /// The named columns of row y in [x0, x1] (sparse frames).
  std::span<const std::uint16_t> cols_in(int y, int x0, int x1) const;

  // The status bar composed at 320x32 and the nearest-neighbour maps that scale it to the frame.
  std::vector<std::uint8_t> bar_;
  std::vector<int> bar_x_, bar_y_;
  bool bar_valid_ = false;
  bool bar_scaled_valid_ = false;  ///< bar_scaled_ is bar_ scaled (sparse frames skip the scaling)
  SceneHud bar_hud_{};
  std::vector<std::uint8_t> bar_background_;  ///< STBAR alone, drawn once: every bar starts from it
  std::vector<std::uint8_t> bar_scaled_;
};

}  // namespace tpg::vizdoom
