// The ViZDoom renderer (vizdoom-scenarios.md 1.5) and WAD reader (section 5): synthetic WADs read
// back exactly, bad WADs rejected with the file and lump named, the Freedoom IWAD's facts when it is
// installed, and rendered frames in the built-in fallback art checked against the projection formulas
// (the fallback palette's ramps, index / 16, tell which art a pixel came from), plus golden hashes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "tpg/envs/vizdoom/art.hpp"
#include "tpg/envs/vizdoom/renderer.hpp"
#include "tpg/envs/vizdoom/vizdoom_env.hpp"
#include "tpg/envs/vizdoom/wad.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tpg::vizdoom;

constexpr double kPi = 3.14159265358979323846;

// ---- Synthetic WADs ---------------------------------------------------------------------------

struct LumpSpec {
  std::string name;
  std::vector<std::uint8_t> data;
};

void put32(std::vector<std::uint8_t>& b, std::int32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(static_cast<std::uint32_t>(v) >> (8 * i)));
}
void put16(std::vector<std::uint8_t>& b, std::int16_t v) {
  b.push_back(static_cast<std::uint8_t>(v & 0xFF));
  b.push_back(static_cast<std::uint8_t>((static_cast<std::uint16_t>(v) >> 8) & 0xFF));
}
void put_name(std::vector<std::uint8_t>& b, const std::string& n) {
  for (std::size_t i = 0; i < 8; ++i) b.push_back(i < n.size() ? static_cast<std::uint8_t>(n[i]) : 0);
}

std::vector<std::uint8_t> make_wad(const std::vector<LumpSpec>& lumps, const char* magic = "PWAD") {
  std::vector<std::uint8_t> b(magic, magic + 4);
  put32(b, static_cast<std::int32_t>(lumps.size()));
  put32(b, 0);  // directory offset, patched below
  std::vector<std::int32_t> offsets;
  for (const LumpSpec& l : lumps) {
    offsets.push_back(static_cast<std::int32_t>(b.size()));
    b.insert(b.end(), l.data.begin(), l.data.end());
  }
  const std::int32_t dir = static_cast<std::int32_t>(b.size());
  for (std::size_t i = 0; i < lumps.size(); ++i) {
    put32(b, offsets[i]);
    put32(b, static_cast<std::int32_t>(lumps[i].data.size()));
    put_name(b, lumps[i].name);
  }
  for (int i = 0; i < 4; ++i) b[8 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(dir >> (8 * i));
  return b;
}

/// A 3x4 picture with offsets (1, 3): column 0 one post of rows 1..2, column 1 empty, column 2 two
/// posts (row 0, rows 2..3).
std::vector<std::uint8_t> make_picture() {
  std::vector<std::uint8_t> b;
  put16(b, 3);
  put16(b, 4);
  put16(b, 1);
  put16(b, 3);
  const std::size_t table = b.size();
  for (int i = 0; i < 3; ++i) put32(b, 0);
  auto set_offset = [&](int col) {
    const std::uint32_t at = static_cast<std::uint32_t>(b.size());
    for (int i = 0; i < 4; ++i) b[table + 4 * static_cast<std::size_t>(col) + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(at >> (8 * i));
  };
  set_offset(0);
  b.insert(b.end(), {1, 2, 0, 10, 11, 0, 0xFF});
  set_offset(1);
  b.push_back(0xFF);
  set_offset(2);
  b.insert(b.end(), {0, 1, 0, 20, 0, 2, 2, 0, 21, 22, 0, 0xFF});
  return b;
}

struct TempFile {
  fs::path path;
  explicit TempFile(const std::string& name, const std::vector<std::uint8_t>& bytes)
      : path(fs::temp_directory_path() / ("tpg_vizdoom_" + name + "_" + std::to_string(::getpid()) + ".wad")) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  ~TempFile() { fs::remove(path); }
};

TEST(VizdoomWad, SyntheticWadReadsBackExactly) {
  std::vector<std::uint8_t> playpal(768 * 14), colormap(256 * 34), flat(4096);
  for (std::size_t i = 0; i < playpal.size(); ++i) playpal[i] = static_cast<std::uint8_t>(i * 7);
  for (std::size_t i = 0; i < colormap.size(); ++i) colormap[i] = static_cast<std::uint8_t>(255 - i % 256);
  for (std::size_t i = 0; i < flat.size(); ++i) flat[i] = static_cast<std::uint8_t>(i / 64 + 3 * (i % 64));
  const TempFile f("synthetic", make_wad({{"PLAYPAL", playpal},
                                          {"COLORMAP", colormap},
                                          {"S_START", {}},
                                          {"TESTA0", make_picture()},
                                          {"S_END", {}},
                                          {"F_START", {}},
                                          {"TESTFLAT", flat},
                                          {"F_END", {}}},
                                         "IWAD"));
  const Wad wad = Wad::open(f.path.string());
  EXPECT_TRUE(wad.is_iwad());
  ASSERT_EQ(wad.lumps().size(), 8u);
  EXPECT_EQ(wad.lumps()[3].name, "TESTA0");
  EXPECT_EQ(wad.find("testflat"), std::optional<std::size_t>(6));
  EXPECT_EQ(wad.find_between("TESTA0", "S_START", "S_END"), std::optional<std::size_t>(3));
  EXPECT_FALSE(wad.find_between("TESTFLAT", "S_START", "S_END").has_value());
  EXPECT_EQ(wad.lumps_between("F_START", "F_END"), std::vector<std::size_t>{6});

  const Picture p = decode_picture(wad.lump("TESTA0"), wad.source(), "TESTA0");
  EXPECT_EQ(p.width, 3);
  EXPECT_EQ(p.height, 4);
  EXPECT_EQ(p.left_offset, 1);
  EXPECT_EQ(p.top_offset, 3);
  // Column-major: (x, y) at x * 4 + y.
  EXPECT_EQ(p.opaque, (std::vector<std::uint8_t>{0, 1, 1, 0, 0, 0, 0, 0, 1, 0, 1, 1}));
  EXPECT_EQ(p.pixels, (std::vector<std::uint8_t>{0, 10, 11, 0, 0, 0, 0, 0, 20, 0, 21, 22}));
  EXPECT_EQ(p.col_top, (std::vector<std::uint16_t>{1, 4, 0}));
  EXPECT_EQ(p.col_bottom, (std::vector<std::uint16_t>{3, 4, 4}));  // an empty column: top == bottom == height

  EXPECT_EQ(decode_flat(wad.lump("TESTFLAT"), wad.source(), "TESTFLAT"), flat);
  const auto pals = decode_playpal(wad.lump("PLAYPAL"), wad.source());
  ASSERT_EQ(pals.size(), 14u);
  EXPECT_EQ(pals[13][767], playpal[13 * 768 + 767]);
  const auto maps = decode_colormap(wad.lump("COLORMAP"), wad.source());
  ASSERT_EQ(maps.size(), 34u);
  EXPECT_EQ(maps[33][0], 255);
}

TEST(VizdoomWad, TextureComposedFromPatches) {
  std::vector<std::uint8_t> pnames;
  put32(pnames, 1);
  put_name(pnames, "PATCH1");
  std::vector<std::uint8_t> tex;
  put32(tex, 1);
  put32(tex, 8);
  put_name(tex, "WALL");
  put32(tex, 0);
  put16(tex, 4);  // width
  put16(tex, 4);  // height
  put32(tex, 0);
  put16(tex, 2);  // two copies of the 3x4 patch: at (0, 0) and at (2, 1)
  for (const auto& [ox, oy] : {std::pair{0, 0}, std::pair{2, 1}}) {
    put16(tex, static_cast<std::int16_t>(ox));
    put16(tex, static_cast<std::int16_t>(oy));
    put16(tex, 0);
    put16(tex, 1);
    put16(tex, 0);
  }
  const Wad wad = Wad::from_bytes(make_wad({{"PNAMES", pnames}, {"TEXTURE1", tex}, {"PATCH1", make_picture()}}), "mem.wad");
  const auto defs = decode_texture_defs(wad);
  ASSERT_EQ(defs.size(), 1u);
  EXPECT_EQ(defs[0].name, "WALL");
  ASSERT_EQ(defs[0].patches.size(), 2u);
  const Picture t = compose_texture(wad, defs[0]);
  ASSERT_EQ(t.width, 4);
  // Column 2: the first patch's column 2 (20 at 0, 21 22 at 2..3), then the second patch's column 0
  // shifted down by one (10 11 at rows 2..3) drawn over it.
  EXPECT_EQ(std::vector<std::uint8_t>(t.pixels.begin() + 8, t.pixels.begin() + 12), (std::vector<std::uint8_t>{20, 0, 10, 11}));
  // Column 3: the second patch's (empty) column 1.
  EXPECT_EQ(std::vector<std::uint8_t>(t.opaque.begin() + 12, t.opaque.end()), (std::vector<std::uint8_t>{0, 0, 0, 0}));
}

TEST(VizdoomWad, BadInputNamesFileAndLump) {
  EXPECT_NE(
      tpg::test::thrown<std::runtime_error>([] { Wad::open("/nonexistent/dir/x.wad"); }).find("/nonexistent/dir/x.wad"),
      std::string::npos);

  std::vector<std::uint8_t> bad = make_wad({{"PLAYPAL", std::vector<std::uint8_t>(100)}});
  bad[0] = 'X';
  EXPECT_NE(tpg::test::thrown<std::runtime_error>([&] { Wad::from_bytes(bad, "bad.wad"); }).find("IWAD"),
            std::string::npos);

  std::vector<std::uint8_t> truncated = make_wad({{"LUMP", std::vector<std::uint8_t>(64)}});
  truncated.resize(truncated.size() - 4);
  EXPECT_NE(tpg::test::thrown<std::runtime_error>([&] { Wad::from_bytes(truncated, "trunc.wad"); }).find("trunc.wad"),
            std::string::npos);

  std::vector<std::uint8_t> pic = make_picture();
  pic.resize(pic.size() - 3);  // the last column's posts run past the end
  const Wad wad = Wad::from_bytes(make_wad({{"PLAYPAL", std::vector<std::uint8_t>(100)}, {"BADPIC", pic}}), "corrupt.wad");
  const std::string m =
      tpg::test::thrown<std::runtime_error>([&] { decode_picture(wad.lump("BADPIC"), wad.source(), "BADPIC"); });
  EXPECT_NE(m.find("corrupt.wad"), std::string::npos) << m;
  EXPECT_NE(m.find("BADPIC"), std::string::npos) << m;
  const std::string pal =
      tpg::test::thrown<std::runtime_error>([&] { decode_playpal(wad.lump("PLAYPAL"), wad.source()); });
  EXPECT_NE(pal.find("PLAYPAL"), std::string::npos) << pal;
  const std::string missing = tpg::test::thrown<std::runtime_error>([&] { wad.lump("COLORMAP"); });
  EXPECT_NE(missing.find("COLORMAP"), std::string::npos) << missing;
  EXPECT_NE(missing.find("corrupt.wad"), std::string::npos) << missing;

  const TempFile f("nopal", make_wad({{"COLORMAP", std::vector<std::uint8_t>(256 * 34)}}));
  const std::string art = tpg::test::thrown<std::runtime_error>([&] { load_art(f.path.string()); });
  EXPECT_NE(art.find(f.path.string()), std::string::npos) << art;
  EXPECT_NE(art.find("PLAYPAL"), std::string::npos) << art;
}

TEST(VizdoomWad, FreedoomFacts) {
  if (!fs::exists(kSystemFreedoomWad)) GTEST_SKIP() << kSystemFreedoomWad << " is not installed";
  const auto art = load_art(kSystemFreedoomWad);
  EXPECT_TRUE(art->from_wad());
  const SpriteFrame* head = art->sprite_frame(SpriteId::kCacodemon, 0);
  ASSERT_NE(head, nullptr);
  ASSERT_TRUE(head->rotates);
  const Picture& a1 = art->picture(head->picture[0]);
  EXPECT_EQ(a1.width, 63);
  EXPECT_EQ(a1.height, 66);
  EXPECT_EQ(a1.left_offset, 31);
  EXPECT_EQ(a1.top_offset, 61);
  EXPECT_EQ(head->picture[1], head->picture[7]);  // HEADA2A8: rotation 8 mirrors rotation 2
  EXPECT_FALSE(head->flip[1]);
  EXPECT_TRUE(head->flip[7]);
  const Picture* gun = art->named_picture("PISGA0");
  ASSERT_NE(gun, nullptr);
  EXPECT_EQ(gun->left_offset, -138);
  EXPECT_EQ(gun->top_offset, -104);
  for (const auto& [name, width] : {std::pair{"BRICK9", 64}, std::pair{"TANROCK2", 64}, std::pair{"BRICK12", 64},
                                    std::pair{"GSTONE1", 256}}) {
    const int i = art->find_texture(name);
    ASSERT_GE(i, 0) << name;
    EXPECT_EQ(art->texture(i).width, width) << name;
    EXPECT_EQ(art->texture(i).height, 128) << name;
  }
  for (const char* f : {"FLOOR0_1", "FLAT4", "FLOOR0_5", "CEIL4_1", "CRATOP1", "NUKAGE1", "NUKAGE2", "NUKAGE3"}) {
    EXPECT_GE(art->find_flat(f), 0) << f;
  }
  EXPECT_EQ(art->find_texture("NOSUCHTX"), -1);
  EXPECT_EQ(art->sprite_frame_count(SpriteId::kImp), 21);  // TROO A..U
  for (const char* n : {"STBAR", "STTNUM0", "STTPRCNT", "STARMS", "STYSNUM7", "STGNUM2", "STFST01", "STFDEAD0", "PISFA0"}) {
    EXPECT_NE(art->named_picture(n), nullptr) << n;
  }
  // A Freedoom frame renders and differs from the fallback's.
  DoomMap m;
  m.walls = {{{0, 0}, {0, 256}}, {{0, 256}, {256, 256}}, {{256, 256}, {256, 0}}, {{256, 0}, {0, 0}}};
  m.wall_texture = "BRICK9";
  m.floor_flat = "FLOOR0_1";
  m.ceiling_flat = "FLAT4";
  DoomScene s;
  s.map = &m;
  s.view_x = 32;
  s.view_y = 128;
  DoomRenderer wad_r(art), fb_r(fallback_art());
  wad_r.render(s);
  fb_r.render(s);
  EXPECT_NE(std::vector<std::uint8_t>(wad_r.indexed(), wad_r.indexed() + 160 * 120),
            std::vector<std::uint8_t>(fb_r.indexed(), fb_r.indexed() + 160 * 120));
}

// ---- Rendering with the fallback art ------------------------------------------------------------

int ramp(std::uint8_t index) { return index / 16; }
constexpr int kBrickRamp = static_cast<int>(FallbackRamp::kBrick);
constexpr int kFloorRamp = static_cast<int>(FallbackRamp::kFloor);
constexpr int kCeilingRamp = static_cast<int>(FallbackRamp::kCeiling);
constexpr int kRedRamp = static_cast<int>(FallbackRamp::kRed);

/// A rectangular room, walls clockwise so the sector is on their right (scene.hpp).
DoomMap room(double x0, double y0, double x1, double y1, double ceiling = 104.0) {
  DoomMap m;
  const Vec2 p[4] = {{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}};
  for (int i = 0; i < 4; ++i) m.walls.push_back({p[i], p[(i + 1) % 4], 0.0});
  m.ceiling_z = ceiling;
  m.wall_texture = "BRICK9";
  m.floor_flat = "FLOOR0_1";
  m.ceiling_flat = "FLAT4";
  return m;
}

std::uint64_t fnv1a(const DoomRenderer& r) {
  std::uint64_t h = 1469598103934665603ull;
  const std::uint8_t* p = r.indexed();
  for (int i = 0; i < r.width() * r.height(); ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::uint8_t at(const DoomRenderer& r, int x, int y) { return r.indexed()[y * r.width() + x]; }

/// Bounding box of the pixels of one ramp: {columns, rows}.
std::pair<int, int> ramp_extent(const DoomRenderer& r, int which) {
  int x0 = r.width(), x1 = -1, y0 = r.height(), y1 = -1;
  for (int y = 0; y < r.view_height(); ++y) {
    for (int x = 0; x < r.width(); ++x) {
      if (ramp(at(r, x, y)) == which) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    }
  }
  return {x1 - x0 + 1, y1 - y0 + 1};
}

TEST(VizdoomRender, WallStraightAheadFillsTheProjectedRows) {
  for (const double d : {100.0, 200.0, 448.0}) {
    DoomMap m = room(-1000, -1000, 0, 1000);
    DoomScene s;
    s.map = &m;
    s.view_x = -d;
    DoomRenderer r(fallback_art());
    r.render(s);
    // Section 1.5: sy = centery - 96 (z - eyeZ) / forward, centery = 60 without the HUD; a row is
    // drawn when its centre y + 0.5 lies in [top, bottom).
    const double top = 60.0 - 96.0 * (104.0 - 41.0) / d, bottom = 60.0 + 96.0 * 41.0 / d;
    const int y0 = static_cast<int>(std::ceil(top - 0.5)), y1 = static_cast<int>(std::ceil(bottom - 0.5));
    for (const int x : {79, 80}) {
      for (int y = 0; y < 120; ++y) {
        const int expected = y < y0 ? kCeilingRamp : (y < y1 ? kBrickRamp : kFloorRamp);
        ASSERT_EQ(ramp(at(r, x, y)), expected) << "d " << d << " x " << x << " y " << y;
      }
    }
  }
}

TEST(VizdoomRender, WallsDarkenWithDistanceAndFakeContrast) {
  // Shade (index % 16) grows as the colormap darkens: far walls darker than near ones (scalelight).
  auto centre_shade = [](double d, double angle) {
    DoomMap m = room(-2000, -2000, 0, 2000);
    DoomScene s;
    s.map = &m;
    s.view_x = -d * std::cos(angle) ;
    s.view_y = -d * std::sin(angle);
    s.view_angle = angle;
    DoomRenderer r(fallback_art());
    r.render(s);
    int sum = 0;
    for (int y = 50; y < 70; ++y) sum += at(r, 80, y) % 16;
    return sum;
  };
  EXPECT_LT(centre_shade(64, 0.0), centre_shade(1500, 0.0));
  // The east wall (along y) is one light level lighter than a wall along x at the same distance.
  DoomMap m = room(-500, -500, 500, 500);
  DoomScene s;
  s.map = &m;
  DoomRenderer r(fallback_art());
  int east = 0, north = 0;
  s.view_angle = 0.0;
  r.render(s);
  for (int y = 50; y < 70; ++y) east += at(r, 80, y) % 16;
  s.view_angle = kPi / 2;
  r.render(s);
  for (int y = 50; y < 70; ++y) north += at(r, 80, y) % 16;
  EXPECT_LT(east, north);
}

TEST(VizdoomRender, SpriteApparentSizeMatchesTheSpecTable) {
  DoomMap m = room(-2000, -2000, 2000, 2000);
  DoomRenderer r(fallback_art());
  DoomScene s;
  s.map = &m;
  // Cacodemon 63x66 at 384: 13x16 px (section 1.5 table), facing away (rotation 5: no eye drawn).
  s.things.push_back({384, 0, 0, 0.0, SpriteId::kCacodemon, 0, false});
  r.render(s);
  auto [w, h] = ramp_extent(r, kRedRamp);
  EXPECT_NEAR(w, 13, 1);
  EXPECT_NEAR(h, 16, 1);
  // Medikit 29x22 at 300: 8x7 px; its box is grey with a red cross, the cross spans 17x(22-7).
  s.things = {{300, 0, 0, 0.0, SpriteId::kMedikit, 0, false}};
  r.render(s);
  const auto [cw, ch] = ramp_extent(r, kRedRamp);
  EXPECT_NEAR(cw, 17 * 80.0 / 300, 1);
  EXPECT_NEAR(ch, 15 * 96.0 / 300, 1);
  // Width of the whole box: count non-floor pixels on the medikit's middle row.
  const int row = static_cast<int>(std::ceil(60 + 96.0 * 41 / 300 - 0.5)) - 3;
  int box = 0;
  for (int x = 0; x < 160; ++x) box += ramp(at(r, x, row)) != kFloorRamp && ramp(at(r, x, row)) != kBrickRamp;
  EXPECT_NEAR(box, 8, 1);
}

TEST(VizdoomRender, NearSpriteOccludesFarOne) {
  DoomMap m = room(-2000, -2000, 2000, 2000);
  DoomRenderer r(fallback_art());
  DoomScene s;
  s.map = &m;
  s.things = {{200, 0, 0, kPi, SpriteId::kImp, 0, false}, {400, 0, 0, kPi, SpriteId::kCacodemon, 0, false}};
  r.render(s);
  const int imp = static_cast<int>(FallbackRamp::kImpBrown);
  EXPECT_EQ(ramp(at(r, 80, 70)), imp);
  std::swap(s.things[0], s.things[1]);  // order in the scene does not matter
  r.render(s);
  EXPECT_EQ(ramp(at(r, 80, 70)), imp);
  s.things = {{400, 0, 0, kPi, SpriteId::kCacodemon, 0, false}};
  r.render(s);
  EXPECT_EQ(ramp(at(r, 80, 70)), kRedRamp);
}

TEST(VizdoomRender, SpriteBehindReflexCornerIsHidden) {
  // An L-shaped room: the viewer in the northern arm looks south-east past the reflex corner (200, 200)
  // at a thing in the eastern arm; the wall x = 200 hides it. In the convex square it shows.
  DoomMap l;
  const Vec2 v[6] = {{0, 0}, {0, 400}, {200, 400}, {200, 200}, {400, 200}, {400, 0}};
  for (int i = 0; i < 6; ++i) l.walls.push_back({v[i], v[(i + 1) % 6], 0.0});
  l.wall_texture = "BRICK9";
  l.floor_flat = "FLOOR0_1";
  l.ceiling_flat = "FLAT4";
  DoomMap square = room(0, 0, 400, 400);
  DoomScene s;
  s.view_x = 100;
  s.view_y = 300;
  s.view_angle = std::atan2(120.0 - 300.0, 350.0 - 100.0);
  s.things = {{350, 120, 0, 0.0, SpriteId::kCacodemon, 0, false}};
  DoomRenderer r(fallback_art());
  s.map = &square;
  r.render(s);
  EXPECT_GT(ramp_extent(r, kRedRamp).first, 5);
  s.map = &l;
  r.render(s);
  EXPECT_LE(ramp_extent(r, kRedRamp).first, 0);
  // Stepping south out of the northern arm brings it back into view.
  s.view_y = 190;
  s.view_angle = std::atan2(120.0 - 190.0, 350.0 - 100.0);
  r.render(s);
  EXPECT_GT(ramp_extent(r, kRedRamp).first, 5);
}

TEST(VizdoomRender, RotationsDependOnViewerAngle) {
  DoomMap m = room(-2000, -2000, 2000, 2000);
  DoomRenderer r(fallback_art());
  DoomScene s;
  s.map = &m;
  s.things = {{150, 0, 0, 0.0, SpriteId::kImp, 0, false}};
  std::vector<std::uint64_t> hashes;
  for (int k = 0; k < 8; ++k) {
    s.things[0].angle = kPi + k * kPi / 4;  // k = 0 faces the viewer (rotation 1)
    r.render(s);
    hashes.push_back(fnv1a(r));
  }
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b) EXPECT_NE(hashes[static_cast<std::size_t>(a)], hashes[static_cast<std::size_t>(b)]) << a << " " << b;
  // Within one 45-degree sector the picture is the same.
  s.things[0].angle = kPi + 0.3;
  r.render(s);
  EXPECT_EQ(fnv1a(r), hashes[0]);
}

TEST(VizdoomRender, StatusBarTakesBottomRows) {
  DoomMap m = room(-500, -500, 500, 500);
  DoomRenderer r(fallback_art());
  DoomScene s;
  s.map = &m;
  r.render(s);
  EXPECT_EQ(r.view_height(), 120);
  const std::vector<std::uint8_t> plain(r.indexed(), r.indexed() + 160 * 120);
  s.hud.visible = true;
  s.hud.ammo = 50;
  r.render(s);
  EXPECT_EQ(r.status_bar_rows(), 19);
  EXPECT_EQ(r.view_height(), 101);
  const int grey = static_cast<int>(FallbackRamp::kGrey);
  for (int y = 101; y < 120; ++y) EXPECT_EQ(ramp(at(r, 0, y)), grey) << y;
  EXPECT_NE(ramp(at(r, 0, 100)), grey);
  // The big red AMMO digits lie inside the bar.
  int red = 0;
  for (int y = 101; y < 120; ++y)
    for (int x = 0; x < 24; ++x) red += ramp(at(r, x, y)) == kRedRamp;
  EXPECT_GT(red, 10);
  // The 3D view is re-projected into 101 rows (horizon at 50.5), not cropped.
  EXPECT_NE(std::vector<std::uint8_t>(r.indexed(), r.indexed() + 160 * 101),
            std::vector<std::uint8_t>(plain.begin(), plain.begin() + 160 * 101));
  // Changing the values changes the bar.
  const std::uint64_t before = fnv1a(r);
  s.hud.ammo = 49;
  r.render(s);
  EXPECT_NE(fnv1a(r), before);
}


// sim 2's status bar (issue 34 item 2): as ViZDoom's buffer has it, unscaled at 320x240 (32 rows, the
// 3D view 208) and 20 rows at 160x120; every size is the same 320x32 art sampled by nearest
// neighbour, so the unscaled bar's pixel (sx, sy) is what each scaled bar shows where it samples it.
TEST(VizdoomRender, StatusBarRowsAreTheArtsSampledAtEverySize) {
  DoomMap m = room(-500, -500, 500, 500);
  DoomScene s;
  s.map = &m;
  s.hud.visible = true;
  s.hud.ammo = 37;
  s.hud.health = 64;
  DoomRenderer unscaled(fallback_art(), 320, 240, 32);
  unscaled.render(s);
  EXPECT_EQ(unscaled.status_bar_rows(), 32);
  EXPECT_EQ(unscaled.view_height(), 208);
  struct Size {
    int w, h, rows;
  };
  for (const Size z : {Size{320, 240, -1}, Size{160, 120, 20}, Size{160, 120, -1}}) {
    DoomRenderer r(fallback_art(), z.w, z.h, z.rows);
    r.render(s);
    const int rows = r.status_bar_rows();
    EXPECT_EQ(rows, z.rows >= 0 ? z.rows : z.h * 32 / 200);
    EXPECT_EQ(r.view_height(), z.h - rows);
    int differ = 0;
    for (int y = 0; y < rows; ++y)
      for (int x = 0; x < z.w; ++x) {
        const int sx = std::min(319, static_cast<int>((x + 0.5) * 320.0 / z.w));
        const int sy = std::min(31, static_cast<int>((y + 0.5) * 32.0 / rows));
        differ += at(r, x, r.view_height() + y) != at(unscaled, sx, 208 + sy);
      }
    EXPECT_EQ(differ, 0) << z.w << "x" << z.h << ", " << rows << " rows";
  }
  EXPECT_THROW(DoomRenderer(fallback_art(), 160, 120, 61), std::invalid_argument);
}

TEST(VizdoomRender, Sim2HasViZDoomsStatusBarSim1Vanillas) {
  for (double width : {160.0, 320.0})
    for (double sim : {1.0, 2.0}) {
      const tpg::VizdoomDefendCenter env({{"width", width}, {"sim", sim}});
      const int expected = sim >= 2 ? (width >= 320 ? 32 : 20) : (width >= 320 ? 38 : 19);
      EXPECT_EQ(env.renderer().status_bar_rows(), expected) << "width " << width << ", sim " << sim;
    }
}
TEST(VizdoomRender, FlashPaletteAndOutputFormats) {
  DoomMap m = room(-500, -500, 500, 500);
  DoomRenderer r(fallback_art());
  DoomScene s;
  s.map = &m;
  r.render(s);
  std::vector<std::uint8_t> rgb0(160 * 120 * 3), rgb3(rgb0.size()), planar(rgb0.size());
  r.rgb(rgb0.data());
  const std::vector<std::uint8_t> idx0(r.indexed(), r.indexed() + 160 * 120);
  s.palette = 3;  // red damage flash
  r.render(s);
  r.rgb(rgb3.data());
  EXPECT_EQ(std::vector<std::uint8_t>(r.indexed(), r.indexed() + 160 * 120), idx0);  // flashes act after the colormaps
  EXPECT_NE(rgb3, rgb0);
  long red_gain = 0;
  for (std::size_t i = 0; i < rgb0.size(); i += 3) red_gain += rgb3[i] - rgb0[i];
  EXPECT_GT(red_gain, 0);
  std::vector<double> packed(160 * 120);
  r.packed(packed);
  r.planar(planar.data());
  for (std::size_t i = 0; i < packed.size(); ++i) {
    const std::uint8_t* p = rgb3.data() + 3 * i;
    ASSERT_EQ(packed[i], double(p[0] << 16 | p[1] << 8 | p[2])) << i;
    ASSERT_EQ(planar[i], p[0]);
    ASSERT_EQ(planar[packed.size() + i], p[1]);
    ASSERT_EQ(planar[2 * packed.size() + i], p[2]);
  }
}

TEST(VizdoomRender, NukageAnimatesEveryEightTics) {
  DoomMap m = room(0, 0, 1216, 1216);
  m.floor_flat = "NUKAGE1";
  DoomRenderer r(fallback_art());
  DoomScene s;
  s.map = &m;
  s.view_x = s.view_y = 608;
  std::vector<std::uint64_t> h;
  for (std::uint32_t tic : {0u, 7u, 8u, 16u, 24u}) {
    s.level_tic = tic;
    r.render(s);
    h.push_back(fnv1a(r));
  }
  EXPECT_EQ(h[0], h[1]);
  EXPECT_NE(h[0], h[2]);
  EXPECT_NE(h[2], h[3]);
  EXPECT_EQ(h[0], h[4]);
}

/// The golden scenes: Basic with the HUD, weapon and flash; Defend the Center's non-convex 18-gon
/// with x-offsets and monsters; 320x240.
DoomMap defend_center_map() {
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

TEST(VizdoomRender, GoldenFramesInFallbackArt) {
  DoomMap basic = room(-448, -192, 64, 256);
  DoomScene s;
  s.map = &basic;
  s.view_x = -384;
  s.view_y = 32;
  s.things = {{0, 60, 0, kPi, SpriteId::kCacodemon, 0, false}};
  s.weapon.visible = true;
  s.hud.visible = true;
  s.hud.ammo = 50;
  DoomRenderer r(fallback_art());
  r.render(s);
  const std::uint64_t basic_hash = fnv1a(r);
  s.weapon.frame = 1;
  s.weapon.flash = true;
  s.extralight = 1;
  r.render(s);
  const std::uint64_t fire_hash = fnv1a(r);

  DoomMap dtc = defend_center_map();
  DoomScene d;
  d.map = &dtc;
  d.view_angle = 0.3;
  for (int k = 0; k < 5; ++k) {
    const double a = k * 72 * kPi / 180;
    d.things.push_back({735 * std::cos(a), 735 * std::sin(a), 0, a + kPi, k % 2 ? SpriteId::kDemon : SpriteId::kMarine, 0, false});
  }
  d.things.push_back({300, 100, 0, kPi + 0.5, SpriteId::kDemon, 1, false});
  d.things.push_back({250, -60, 32, kPi / 2, SpriteId::kImpBall, 0, true});
  d.hud.visible = true;
  r.render(d);
  const std::uint64_t dtc_hash = fnv1a(r);
  DoomRenderer big(fallback_art(), 320, 240);
  big.render(d);
  EXPECT_EQ(big.view_height(), 240 - 38);
  const std::uint64_t big_hash = fnv1a(big);

  // Pinned from this renderer; a deliberate change of the drawing updates them (and says so).
  EXPECT_EQ(basic_hash, 9574925924128627827u);
  EXPECT_EQ(fire_hash, 16461144452067690395u);
  EXPECT_EQ(dtc_hash, 16640994857376451306u);
  EXPECT_EQ(big_hash, 12726148364149626879u);
}

TEST(VizdoomRender, LargerFrameKeepsTheProjection) {
  // At 320x240 every length doubles: the wall straight ahead spans twice the rows.
  DoomMap m = room(-1000, -1000, 0, 1000);
  DoomScene s;
  s.map = &m;
  s.view_x = -200;
  DoomRenderer r(fallback_art(), 320, 240);
  r.render(s);
  int rows = 0;
  for (int y = 0; y < 240; ++y) rows += ramp(at(r, 160, y)) == kBrickRamp;
  EXPECT_NEAR(rows, 2 * 96.0 * 104.0 / 200.0, 1.0);
  EXPECT_THROW(DoomRenderer(fallback_art(), 8, 8), std::invalid_argument);
  DoomScene none;
  EXPECT_THROW(r.render(none), std::invalid_argument);
}

}  // namespace
