#include "tpg/envs/vizdoom/art.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>

namespace tpg::vizdoom {
namespace {

std::string upper(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return r;
}

/// The sprite, weapon and status-bar lumps the renderer uses besides the SpriteIds' frames.
std::vector<std::string> named_lumps() {
  std::vector<std::string> n = {"PISGA0", "PISGB0", "PISGC0", "PISGD0", "PISGE0", "PISFA0", "STBAR",
                                "STTPRCNT", "STTMINUS", "STARMS", "STFGOD0", "STFDEAD0"};
  for (int d = 0; d < 10; ++d) {
    n.push_back(fmt::format("STTNUM{}", d));
    n.push_back(fmt::format("STYSNUM{}", d));
    n.push_back(fmt::format("STGNUM{}", d));
  }
  for (int p = 0; p < 5; ++p) {
    for (int l = 0; l < 3; ++l) n.push_back(fmt::format("STFST{}{}", p, l));
    n.push_back(fmt::format("STFTL{}0", p));
    n.push_back(fmt::format("STFTR{}0", p));
    n.push_back(fmt::format("STFOUCH{}", p));
    n.push_back(fmt::format("STFEVL{}", p));
    n.push_back(fmt::format("STFKILL{}", p));
  }
  return n;
}

// ---- The built-in palette: 16 ramps of 16 shades, index = ramp * 16 + shade, shade 0 brightest and
// shade 15 black, so a colormap can fade any colour along its own ramp like Doom's COLORMAP does.
using enum FallbackRamp;
constexpr std::array<std::array<int, 3>, 16> kRampColour{{
    {{255, 255, 255}}, {{176, 84, 60}},  {{196, 160, 112}}, {{140, 108, 84}},
    {{128, 144, 120}}, {{150, 150, 160}}, {{200, 200, 190}}, {{168, 128, 72}},
    {{236, 32, 24}},   {{156, 104, 56}},  {{232, 128, 160}}, {{48, 176, 48}},
    {{255, 176, 32}},  {{64, 232, 64}},   {{72, 96, 232}},   {{232, 176, 128}},
}};
constexpr std::uint8_t px(FallbackRamp ramp, int shade) {
  return static_cast<std::uint8_t>(static_cast<int>(ramp) * 16 + std::clamp(shade, 0, 15));
}
constexpr std::uint8_t px(int ramp, int shade) { return px(static_cast<FallbackRamp>(ramp), shade); }

Palette blend(const Palette& base, int r, int g, int b, double f) {
  Palette p{};
  const int target[3] = {r, g, b};
  for (int i = 0; i < 768; ++i) {
    const double v = base[static_cast<std::size_t>(i)] + (target[i % 3] - base[static_cast<std::size_t>(i)]) * f;
    p[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  }
  return p;
}

/// Deterministic small noise for the patterns (no RNG state: a hash of the coordinates).
int noise(int x, int y, int salt) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u ^
                    static_cast<std::uint32_t>(salt) * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<int>(h % 3) - 1;
}

Picture blank(int w, int h, int left, int top) {
  Picture p;
  p.width = w;
  p.height = h;
  p.left_offset = left;
  p.top_offset = top;
  p.pixels.assign(static_cast<std::size_t>(w * h), 0);
  p.opaque.assign(static_cast<std::size_t>(w * h), 0);
  return p;
}

void put(Picture& p, int x, int y, std::uint8_t c) {
  if (x < 0 || y < 0 || x >= p.width || y >= p.height) return;
  const std::size_t i = static_cast<std::size_t>(x * p.height + y);
  p.pixels[i] = c;
  p.opaque[i] = 1;
}

void fill_rect(Picture& p, int x0, int y0, int x1, int y1, std::uint8_t c) {
  for (int x = x0; x < x1; ++x)
    for (int y = y0; y < y1; ++y) put(p, x, y, c);
}

/// A filled ellipse, shaded darker toward its rim so silhouettes read as round.
void fill_ellipse(Picture& p, double cx, double cy, double rx, double ry, FallbackRamp ramp, int shade) {
  for (int x = 0; x < p.width; ++x) {
    for (int y = 0; y < p.height; ++y) {
      const double dx = (x + 0.5 - cx) / rx, dy = (y + 0.5 - cy) / ry;
      const double r2 = dx * dx + dy * dy;
      if (r2 <= 1.0) put(p, x, y, px(ramp, shade + static_cast<int>(r2 * 4.0)));
    }
  }
}

Picture brick_texture(int width, FallbackRamp ramp, int salt) {
  Picture t = blank(width, 128, 0, 0);
  for (int x = 0; x < width; ++x) {
    for (int y = 0; y < 128; ++y) {
      const int course = y / 16;
      const bool mortar = y % 16 == 15 || (x + (course % 2) * 16) % 32 == 31;
      put(t, x, y, px(ramp, (mortar ? 7 : 3) + noise(x, y, salt)));
    }
  }
  t.compute_column_extents();
  return t;
}

std::vector<std::uint8_t> tile_flat(FallbackRamp ramp, int salt) {
  std::vector<std::uint8_t> f(4096);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const bool line = x % 32 == 0 || y % 32 == 0;
      f[static_cast<std::size_t>(y * 64 + x)] = px(ramp, (line ? 6 : 3) + noise(x, y, salt));
    }
  }
  return f;
}

// 7-segment digits for the big red numbers (STTNUM, 13x16) and a 3x5 font for the small ones.
constexpr std::array<std::uint8_t, 10> kSegments{0x3F, 0x06, 0x5B, 0x4F, 0x66, 0x6D, 0x7D, 0x07, 0x7F, 0x6F};
constexpr std::array<std::uint16_t, 10> kSmallFont{0x7B6F, 0x2C97, 0x73E7, 0x73CF, 0x5BC9,
                                                   0x79CF, 0x79EF, 0x7249, 0x7BEF, 0x7BCF};

Picture seven_segment(int digit, std::uint8_t colour) {
  Picture p = blank(13, 16, 0, 0);
  const std::uint8_t s = digit < 0 ? 0x40 : kSegments[static_cast<std::size_t>(digit)];
  if (s & 0x01) fill_rect(p, 2, 0, 11, 2, colour);
  if (s & 0x02) fill_rect(p, 10, 1, 12, 8, colour);
  if (s & 0x04) fill_rect(p, 10, 8, 12, 15, colour);
  if (s & 0x08) fill_rect(p, 2, 14, 11, 16, colour);
  if (s & 0x10) fill_rect(p, 1, 8, 3, 15, colour);
  if (s & 0x20) fill_rect(p, 1, 1, 3, 8, colour);
  if (s & 0x40) fill_rect(p, 2, 7, 11, 9, colour);
  p.compute_column_extents();
  return p;
}

Picture small_digit(int digit, std::uint8_t colour) {
  Picture p = blank(4, 6, 0, 0);
  const std::uint16_t bits = kSmallFont[static_cast<std::size_t>(digit)];
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 3; ++x)
      if (bits >> (14 - (y * 3 + x)) & 1) put(p, x, y, colour);
  p.compute_column_extents();
  return p;
}

/// The status-bar face: a skin-coloured oval, eyes looking `look` (0 left, 1 ahead, 2 right), redder with `pain`.
Picture face(int pain, int look, bool ouch, bool dead) {
  Picture p = blank(24, 29, -5, -2);
  fill_ellipse(p, 12, 14.5, 11, 14, dead ? kGrey : kSkin, 2 + pain);
  const int ex = (look - 1) * 2;
  const std::uint8_t eye = px(kGrey, 14);
  fill_rect(p, 6 + ex, 10, 9 + ex, 13, eye);
  fill_rect(p, 15 + ex, 10, 18 + ex, 13, eye);
  fill_rect(p, 8, ouch ? 19 : 21, 16, ouch ? 25 : 23, px(kRed, ouch ? 6 : 9));
  for (int i = 0; i < pain * 2; ++i) put(p, 4 + (i * 7) % 16, 6 + (i * 5) % 18, px(kRed, 4));
  p.compute_column_extents();
  return p;
}

/// The fallback of one sprite picture: `rot` 1..5 (front .. back) puts a marker (eye, face, visor)
/// toward the side the thing faces, so rotations differ; rot 0 draws no marker; `squash` (0..1)
/// lowers the top for death frames.
Picture silhouette(SpriteId id, int rot, double squash) {
  // Sizes and offsets of the Freedoom frame-A pictures (vizdoom-scenarios.md 1.5 and 5).
  struct Shape { int w, h, left, top; FallbackRamp ramp; };
  static constexpr Shape kShapes[] = {
      {63, 66, 31, 61, kRed}, {48, 60, 23, 56, kImpBrown}, {38, 59, 17, 55, kPink}, {41, 56, 22, 52, kGreen},
      {15, 15, 8, 8, kOrange}, {5, 5, 2, 3, kGrey},       {14, 10, 7, 5, kRed},   {29, 22, 13, 19, kGrey},
  };
  const Shape s = kShapes[static_cast<std::size_t>(id)];
  const int h = std::max(2, static_cast<int>(std::lround(s.h * (1.0 - squash))));
  const int top_cut = s.h - h;
  Picture p = blank(s.w, h, s.left, s.top - top_cut);
  // Marker position: rotation 1 faces the viewer (centre), 3 shows the side (to one edge), 5 the back (none).
  const double side[] = {0.0, 0.0, 0.1, 0.17, 0.12, 0.0};
  const bool marker = rot >= 1 && rot <= 4;
  const double mx = s.w * (0.5 + side[std::clamp(rot, 0, 5)]);
  switch (id) {
    case SpriteId::kCacodemon:
      fill_ellipse(p, s.w / 2.0, h / 2.0, s.w / 2.0, h / 2.0, s.ramp, 2);
      if (marker) {
        fill_ellipse(p, mx, h * 0.4, 6, 6 * (1.0 - squash) + 1, kGreen, 1);
        fill_rect(p, static_cast<int>(mx) - 9, static_cast<int>(h * 0.7), static_cast<int>(mx) + 9,
                  static_cast<int>(h * 0.7) + 4, px(kGrey, 0));
      }
      break;
    case SpriteId::kImp:
    case SpriteId::kDemon:
    case SpriteId::kMarine: {
      const double body_w = id == SpriteId::kDemon ? 0.46 : 0.36;
      fill_ellipse(p, s.w / 2.0, h * 0.62, s.w * body_w, h * 0.4, s.ramp, 3);
      fill_ellipse(p, s.w / 2.0, h * 0.16, s.w * 0.2, h * 0.16, s.ramp, 1);
      fill_rect(p, s.w / 2 - 7, h * 3 / 4, s.w / 2 - 2, h, px(s.ramp, 5));
      fill_rect(p, s.w / 2 + 2, h * 3 / 4, s.w / 2 + 7, h, px(s.ramp, 5));
      if (marker) {
        const std::uint8_t eye = id == SpriteId::kMarine ? px(kGrey, 2) : px(kOrange, 0);
        fill_rect(p, static_cast<int>(mx) - 3, h / 8, static_cast<int>(mx) + 3, h / 8 + 3, eye);
      }
      break;
    }
    case SpriteId::kImpBall:
      fill_ellipse(p, s.w / 2.0, h / 2.0, s.w / 2.0, h / 2.0, kOrange, 0);
      break;
    case SpriteId::kPuff:
      fill_ellipse(p, s.w / 2.0, h / 2.0, s.w / 2.0, h / 2.0, kGrey, 3);
      break;
    case SpriteId::kBlood:
      fill_ellipse(p, s.w / 2.0, h / 2.0, s.w / 2.0, h / 2.0, kRed, 5);
      break;
    case SpriteId::kMedikit:
      fill_rect(p, 0, 0, s.w, h, px(kGrey, 1));
      fill_rect(p, 0, h - 2, s.w, h, px(kGrey, 6));
      fill_rect(p, s.w / 2 - 2, 3, s.w / 2 + 3, h - 4, px(kRed, 1));
      fill_rect(p, s.w / 2 - 8, h / 2 - 3, s.w / 2 + 9, h / 2 + 2, px(kRed, 1));
      break;
  }
  p.compute_column_extents();
  return p;
}

}  // namespace

/// Fills a DoomArt's private members (a friend of DoomArt).
struct ArtBuilder {
  static void finish_palettes(DoomArt& a) {
    a.packed_.resize(a.palettes_.size());
    for (std::size_t p = 0; p < a.palettes_.size(); ++p) {
      for (std::size_t i = 0; i < 256; ++i) {
        const Palette& pal = a.palettes_[p];
        a.packed_[p][i] = static_cast<double>(std::uint32_t{pal[3 * i]} << 16 | std::uint32_t{pal[3 * i + 1]} << 8 |
                                              std::uint32_t{pal[3 * i + 2]});
      }
    }
  }

  static int add_picture(DoomArt& a, Picture p) {
    a.pictures_.push_back(std::move(p));
    return static_cast<int>(a.pictures_.size() - 1);
  }

  /// R_InstallSpriteLump: lump name SPRTfr[fr] (sprite, frame letter, rotation digit, optional mirrored pair).
  static void install(std::vector<SpriteFrame>& frames, char frame, char rot, int picture, bool flip,
                      std::string_view file, std::string_view lump) {
    const int f = frame - 'A';
    const int r = rot - '0';
    if (f < 0 || f >= 29 || r < 0 || r > 8) {
      throw std::runtime_error(fmt::format("WAD '{}', lump '{}': bad sprite frame/rotation name", file, lump));
    }
    if (static_cast<int>(frames.size()) <= f) frames.resize(static_cast<std::size_t>(f + 1));
    SpriteFrame& fr = frames[static_cast<std::size_t>(f)];
    if (r == 0) {
      fr.rotates = false;
      fr.picture.fill(picture);
      fr.flip.fill(flip);
    } else {
      fr.rotates = true;
      fr.picture[static_cast<std::size_t>(r - 1)] = picture;
      fr.flip[static_cast<std::size_t>(r - 1)] = flip;
    }
  }

  static std::shared_ptr<const DoomArt> from_wad(const std::string& path, std::span<const std::string> extra) {
    const Wad wad = Wad::open(path);
    const std::string& file = wad.source();
    auto art = std::shared_ptr<DoomArt>(new DoomArt());
    DoomArt& a = *art;
    a.from_wad_ = true;
    a.source_ = path;
    a.palettes_ = decode_playpal(wad.lump("PLAYPAL"), file);
    a.colormaps_ = decode_colormap(wad.lump("COLORMAP"), file);
    finish_palettes(a);

    std::unordered_map<std::string, Picture> patches;  // many textures share patches: decode each once
    std::vector<std::string> wanted(kScenarioTextures.begin(), kScenarioTextures.end());
    for (const std::string& e : extra) wanted.push_back(upper(e));
    for (const TextureDef& def : decode_texture_defs(wad, "TEXTURE1")) {
      if (std::find(wanted.begin(), wanted.end(), def.name) == wanted.end() || a.texture_index_.contains(def.name)) continue;
      a.texture_index_[def.name] = static_cast<int>(a.textures_.size());
      a.textures_.push_back(compose_texture(def, [&](const std::string& name) -> const Picture& {
        auto it = patches.find(name);
        if (it == patches.end()) it = patches.emplace(name, decode_patch(wad, name, def.name)).first;
        return it->second;
      }));
    }
    for (std::size_t i : wad.lumps_between("F_START", "F_END")) {
      const std::string& name = wad.lumps()[i].name;
      a.flat_index_[name] = static_cast<int>(a.flats_.size());
      a.flats_.push_back(decode_flat(wad.lump(i), file, name));
    }
    for (const std::string& n : wanted) {
      if (!a.texture_index_.contains(n)) {
        throw std::runtime_error(fmt::format("WAD '{}', lump 'TEXTURE1': missing the wall texture '{}'", file, n));
      }
    }
    for (std::size_t i : wad.lumps_between("S_START", "S_END")) {
      const std::string& name = wad.lumps()[i].name;
      for (std::size_t s = 0; s < kSpriteCount; ++s) {
        if (name.size() < 6 || name.compare(0, 4, kSpriteNames[s]) != 0) continue;
        const int pic = add_picture(a, decode_picture(wad.lump(i), file, name));
        install(a.sprites_[s], name[4], name[5], pic, false, file, name);
        if (name.size() >= 8) install(a.sprites_[s], name[6], name[7], pic, true, file, name);
      }
    }
    for (std::size_t s = 0; s < kSpriteCount; ++s) {
      if (a.sprites_[s].empty()) {
        throw std::runtime_error(fmt::format("WAD '{}', lump '{}A?': missing (no frames of sprite {} between S_START and S_END)",
                                             file, kSpriteNames[s], kSpriteNames[s]));
      }
      for (std::size_t f = 0; f < a.sprites_[s].size(); ++f) {
        const SpriteFrame& fr = a.sprites_[s][f];
        for (int r = 0; r < 8; ++r) {
          if (fr.picture[static_cast<std::size_t>(r)] < 0) {
            throw std::runtime_error(fmt::format("WAD '{}', lump '{}{}{}': missing rotation of a sprite frame", file,
                                                 kSpriteNames[s], static_cast<char>('A' + f), r + 1));
          }
        }
      }
    }
    for (const std::string& n : named_lumps()) {
      a.named_[n] = add_picture(a, decode_picture(wad.lump(n), file, n));
    }
    return art;
  }

  static std::shared_ptr<const DoomArt> fallback() {
    auto art = std::shared_ptr<DoomArt>(new DoomArt());
    DoomArt& a = *art;
    a.source_ = "built-in fallback art";
    Palette base{};
    for (int r = 0; r < 16; ++r) {
      for (int s = 0; s < 16; ++s) {
        const double f = (15 - s) / 15.0;
        for (int c = 0; c < 3; ++c) {
          base[static_cast<std::size_t>(3 * (r * 16 + s) + c)] =
              static_cast<std::uint8_t>(std::lround(kRampColour[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] * f));
        }
      }
    }
    // The effect palettes as Doom's are made: red 1..8 toward (255,0,0) by i/9, gold 9..12 toward
    // (215,186,69) by (i-8)/8, green 13 toward (0,256,0) by 1/8.
    a.palettes_.push_back(base);
    for (int i = 1; i <= 8; ++i) a.palettes_.push_back(blend(base, 255, 0, 0, i / 9.0));
    for (int i = 1; i <= 4; ++i) a.palettes_.push_back(blend(base, 215, 186, 69, i / 8.0));
    a.palettes_.push_back(blend(base, 0, 255, 0, 1 / 8.0));
    finish_palettes(a);
    // Colormap k scales the brightness of each ramp by (32 - k) / 32, as COLORMAP fades toward black.
    for (int k = 0; k < 32; ++k) {
      Colormap m{};
      for (int i = 0; i < 256; ++i) {
        const double b = (15 - i % 16) / 15.0 * (32 - k) / 32.0;
        m[static_cast<std::size_t>(i)] = px(i / 16, static_cast<int>(std::lround(15 - 15 * b)));
      }
      a.colormaps_.push_back(m);
    }
    Colormap invuln{}, black{};
    for (int i = 0; i < 256; ++i) {
      invuln[static_cast<std::size_t>(i)] = px(kGrey, 15 - i % 16);
      black[static_cast<std::size_t>(i)] = px(kGrey, 15);
    }
    a.colormaps_.push_back(invuln);
    a.colormaps_.push_back(black);

    // Walls of the five maps in distinct colours (section 2), and a generic one for other names.
    const std::pair<const char*, std::pair<FallbackRamp, int>> textures[] = {
        {"BRICK9", {kBrick, 64}}, {"TANROCK2", {kTan, 64}}, {"BRICK12", {kBrownBrick, 64}}, {"GSTONE1", {kStone, 256}}};
    for (const auto& [name, spec] : textures) {
      a.texture_index_[name] = static_cast<int>(a.textures_.size());
      a.textures_.push_back(brick_texture(spec.second, spec.first, static_cast<int>(a.textures_.size())));
    }
    a.default_texture_ = static_cast<int>(a.textures_.size());
    a.textures_.push_back(brick_texture(64, kGrey, 99));
    const std::pair<const char*, FallbackRamp> flats[] = {{"FLOOR0_1", kFloor}, {"FLAT4", kCeiling}, {"FLOOR0_5", kFloor},
                                                 {"CEIL4_1", kCeiling}, {"CRATOP1", kCrate}};
    for (const auto& [name, ramp] : flats) {
      a.flat_index_[name] = static_cast<int>(a.flats_.size());
      a.flats_.push_back(tile_flat(ramp, static_cast<int>(a.flats_.size())));
    }
    for (int n = 1; n <= 3; ++n) {  // NUKAGE1..3: the same green pattern shifted, so the animation shows
      a.flat_index_[fmt::format("NUKAGE{}", n)] = static_cast<int>(a.flats_.size());
      std::vector<std::uint8_t> f(4096);
      for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
          f[static_cast<std::size_t>(y * 64 + x)] = px(kNukage, 3 + ((x + y + 8 * n) / 8 % 3 == 0 ? 2 : 0) + noise(x, y, n));
      a.flats_.push_back(std::move(f));
    }
    a.default_flat_ = static_cast<int>(a.flats_.size());
    a.flats_.push_back(tile_flat(kGrey, 77));

    // Sprites: as many frames as Freedoom has, rotating frames first (section 5), death frames squashed.
    struct Frames { int total, rotating; };
    constexpr Frames kFrames[] = {{12, 6}, {21, 8}, {14, 8}, {23, 7}, {5, 0}, {4, 0}, {3, 0}, {1, 0}};
    for (std::size_t s = 0; s < kSpriteCount; ++s) {
      const SpriteId id = static_cast<SpriteId>(s);
      const Frames fr = kFrames[s];
      std::array<int, 6> rot_pics{};
      for (int r = 1; r <= 5; ++r) rot_pics[static_cast<std::size_t>(r)] = add_picture(a, silhouette(id, r, 0.0));
      for (int f = 0; f < fr.total; ++f) {
        SpriteFrame frame;
        if (f < fr.rotating) {
          // Rotations 6..8 mirror 4..2, as the Freedoom lumps HEADA2A8, A3A7, A4A6 do.
          frame.rotates = true;
          for (int r = 1; r <= 8; ++r) {
            const int src = r <= 5 ? r : 10 - r;
            frame.picture[static_cast<std::size_t>(r - 1)] = rot_pics[static_cast<std::size_t>(src)];
            frame.flip[static_cast<std::size_t>(r - 1)] = r > 5;
          }
        } else {
          const double squash = fr.rotating > 0 ? 0.7 * (f - fr.rotating + 1) / (fr.total - fr.rotating) : 0.0;
          frame.picture.fill(add_picture(a, silhouette(id, fr.rotating > 0 ? 0 : 1, squash)));
        }
        a.sprites_[s].push_back(frame);
      }
    }

    // Pistol frames with the Freedoom sizes and offsets, and the flash.
    struct Gun { const char* name; int w, h, left, top; };
    constexpr Gun kGuns[] = {{"PISGA0", 50, 64, -138, -104}, {"PISGB0", 52, 85, -138, -83}, {"PISGC0", 50, 80, -139, -88},
                             {"PISGD0", 65, 80, -122, -88},  {"PISGE0", 55, 68, -128, -100}};
    for (const Gun& g : kGuns) {
      Picture p = blank(g.w, g.h, g.left, g.top);
      fill_rect(p, g.w / 2 - 6, 0, g.w / 2 + 6, g.h * 2 / 3, px(kGrey, 9));
      fill_rect(p, g.w / 2 - 4, 2, g.w / 2 + 4, g.h * 2 / 3, px(kGrey, 7));
      fill_ellipse(p, g.w / 2.0, g.h * 0.85, g.w / 2.0, g.h * 0.3, kSkin, 3);
      p.compute_column_extents();
      a.named_[g.name] = add_picture(a, std::move(p));
    }
    {
      Picture p = blank(25, 34, -147, -66);
      fill_ellipse(p, 12.5, 17, 12.5, 17, kOrange, 0);
      fill_ellipse(p, 12.5, 17, 6, 9, kGrey, 0);
      p.compute_column_extents();
      a.named_["PISFA0"] = add_picture(a, std::move(p));
    }

    // Status bar: grey panel with dark wells where ST_AMMO, ST_HEALTH, ARMS, the face and ARMOR go.
    {
      Picture bar = blank(320, 32, 0, 0);
      fill_rect(bar, 0, 0, 320, 32, px(kGrey, 8));
      for (int x = 0; x < 320; ++x) {
        put(bar, x, 0, px(kGrey, 6));
        put(bar, x, 31, px(kGrey, 11));
      }
      constexpr int wells[][2] = {{2, 48}, {50, 103}, {143, 177}, {179, 234}, {236, 248}, {250, 318}};
      for (const auto& w : wells) fill_rect(bar, w[0], 2, w[1], 30, px(kGrey, 12));
      bar.compute_column_extents();
      a.named_["STBAR"] = add_picture(a, std::move(bar));
      Picture arms = blank(38, 32, 0, 0);
      fill_rect(arms, 0, 0, 38, 32, px(kGrey, 12));
      fill_rect(arms, 0, 0, 1, 32, px(kGrey, 6));
      arms.compute_column_extents();
      a.named_["STARMS"] = add_picture(a, std::move(arms));
    }
    for (int d = 0; d < 10; ++d) {
      a.named_[fmt::format("STTNUM{}", d)] = add_picture(a, seven_segment(d, px(kRed, 1)));
      a.named_[fmt::format("STYSNUM{}", d)] = add_picture(a, small_digit(d, px(kOrange, 0)));
      a.named_[fmt::format("STGNUM{}", d)] = add_picture(a, small_digit(d, px(kGrey, 5)));
    }
    {
      Picture minus = seven_segment(-1, px(kRed, 1));
      minus.left_offset = 4;
      a.named_["STTMINUS"] = add_picture(a, std::move(minus));
      Picture pct = blank(13, 16, 0, 0);
      fill_rect(pct, 1, 1, 5, 5, px(kRed, 1));
      fill_rect(pct, 8, 11, 12, 15, px(kRed, 1));
      for (int i = 0; i < 14; ++i) fill_rect(pct, 10 - i * 10 / 14, 1 + i, 12 - i * 10 / 14, 2 + i, px(kRed, 1));
      pct.compute_column_extents();
      a.named_["STTPRCNT"] = add_picture(a, std::move(pct));
    }
    for (int p = 0; p < 5; ++p) {
      for (int l = 0; l < 3; ++l) a.named_[fmt::format("STFST{}{}", p, l)] = add_picture(a, face(p, l, false, false));
      a.named_[fmt::format("STFTL{}0", p)] = add_picture(a, face(p, 0, true, false));
      a.named_[fmt::format("STFTR{}0", p)] = add_picture(a, face(p, 2, true, false));
      a.named_[fmt::format("STFOUCH{}", p)] = add_picture(a, face(p, 1, true, false));
      a.named_[fmt::format("STFEVL{}", p)] = add_picture(a, face(p, 1, false, false));
      a.named_[fmt::format("STFKILL{}", p)] = add_picture(a, face(p, 1, false, false));
    }
    a.named_["STFGOD0"] = add_picture(a, face(0, 1, false, false));
    a.named_["STFDEAD0"] = add_picture(a, face(4, 1, true, true));
    return art;
  }
};

const Palette& DoomArt::palette(int i) const {
  return palettes_[static_cast<std::size_t>(std::clamp(i, 0, static_cast<int>(palettes_.size()) - 1))];
}

const std::array<double, 256>& DoomArt::packed_palette(int i) const {
  return packed_[static_cast<std::size_t>(std::clamp(i, 0, static_cast<int>(packed_.size()) - 1))];
}

const Colormap& DoomArt::colormap(int level) const {
  return colormaps_[static_cast<std::size_t>(std::clamp(level, 0, static_cast<int>(colormaps_.size()) - 1))];
}

int DoomArt::find_texture(std::string_view name) const {
  const auto it = texture_index_.find(upper(name));
  return it == texture_index_.end() ? default_texture_ : it->second;
}

int DoomArt::find_flat(std::string_view name) const {
  const auto it = flat_index_.find(upper(name));
  return it == flat_index_.end() ? default_flat_ : it->second;
}

const SpriteFrame* DoomArt::sprite_frame(SpriteId sprite, int frame) const {
  const auto& frames = sprites_[static_cast<std::size_t>(sprite)];
  if (frame < 0 || frame >= static_cast<int>(frames.size())) return nullptr;
  const SpriteFrame& f = frames[static_cast<std::size_t>(frame)];
  return f.picture[0] < 0 ? nullptr : &f;
}

int DoomArt::sprite_frame_count(SpriteId sprite) const {
  return static_cast<int>(sprites_[static_cast<std::size_t>(sprite)].size());
}

const Picture* DoomArt::named_picture(std::string_view name) const {
  const auto it = named_.find(upper(name));
  return it == named_.end() ? nullptr : &pictures_[static_cast<std::size_t>(it->second)];
}

std::shared_ptr<const DoomArt> load_art(const std::string& wad_path, std::span<const std::string> extra_textures) {
  return ArtBuilder::from_wad(wad_path, extra_textures);
}

std::shared_ptr<const DoomArt> fallback_art() {
  static const std::shared_ptr<const DoomArt> art = ArtBuilder::fallback();
  return art;
}

std::shared_ptr<const DoomArt> default_art() {
  // A function-local static is initialised once even with concurrent callers (C++11 [stmt.dcl]); if
  // loading throws, the next call tries again.
  static const std::shared_ptr<const DoomArt> art = [] {
    if (const char* env = std::getenv("TPG_FREEDOOM_WAD"); env != nullptr && *env != '\0') {
      if (std::string_view(env) == "none") return fallback_art();
      return load_art(env);
    }
    if (std::ifstream(kSystemFreedoomWad, std::ios::binary).good()) return load_art(kSystemFreedoomWad);
    return fallback_art();
  }();
  return art;
}

}  // namespace tpg::vizdoom
