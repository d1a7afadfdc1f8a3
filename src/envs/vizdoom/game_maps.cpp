// The five maps of vizdoom-scenarios.md section 2.
#include "tpg/envs/vizdoom/game_maps.hpp"

#include <array>

namespace tpg::vizdoom {

namespace {

// A rectangular sector x in [x0, x1], y in [y0, y1], walls clockwise (west wall going north first),
// so that the inside is on the right of every wall. `north_splits` cut the north wall into several
// linedefs (Defend the Line's north wall has three).
DoomMap rectangle(double x0, double y0, double x1, double y1, std::initializer_list<double> north_splits = {}) {
  DoomMap m;
  m.walls.push_back({{x0, y0}, {x0, y1}, 0.0});
  double x = x0;
  for (double s : north_splits) {
    m.walls.push_back({{x, y1}, {s, y1}, 0.0});
    x = s;
  }
  m.walls.push_back({{x, y1}, {x1, y1}, 0.0});
  m.walls.push_back({{x1, y1}, {x1, y0}, 0.0});
  m.walls.push_back({{x1, y0}, {x0, y0}, 0.0});
  return m;
}

}  // namespace

DoomMap build_map(Scenario s, std::uint32_t sim) {
  DoomMap m;
  switch (s) {
    case Scenario::kBasic:
      m = rectangle(-448, -192, 64, 256);
      m.ceiling_z = 104;
      m.wall_texture = "BRICK9";
      m.floor_flat = "FLOOR0_1";
      m.ceiling_flat = "FLAT4";
      break;
    case Scenario::kDefendCenter: {
      // The 18-gon as listed in 2.2 (clockwise), not convex: reflex vertices (735, -306) and
      // (-768, -150.646).
      // sim 2 (issue 34): vertices and front-sidedef x-offsets as defend_the_center.wad's TEXTMAP has
      // them (tests/data/vizdoom/defend_the_center_sidedefs.json, read from the WAD elsewhere): 14
      // of the 18 walls carry one.
      // sim 1: the spec lists the seven offsets 800/1111/300/444/162/254/1269 without their walls;
      // they went (a guess) to every second wall from wall 1 on, in the listed order (7 of the 18
      // agree with the WAD), and the reflex vertex's y was rounded to -150.6.
      static constexpr std::array<Vec2, 18> v{{{-800, 0}, {-735, 306}, {-566, 566}, {-306, 739}, {32, 800},
                                               {306, 739}, {566, 566}, {739, 306}, {800, 0}, {739, -306},
                                               {735, -306}, {566, -566}, {306, -735}, {0, -800}, {-306, -735},
                                               {-566, -566}, {-735, -306}, {-768, -150.646}}};
      static constexpr std::array<double, 18> offsets_wad{0,   300, 800, 1111, 0,   162, 300, 444,  800,
                                                          0,   800, 1111, 0,   254, 300, 800, 1111, 1269};
      static constexpr std::array<double, 18> offsets_sim1{0, 800, 0, 1111, 0, 300, 0, 444, 0,
                                                           0, 0, 162, 0, 254, 0, 1269, 0, 0};
      const auto& offsets = sim >= 2 ? offsets_wad : offsets_sim1;
      for (std::size_t i = 0; i < v.size(); ++i) {
        DoomWall w{v[i], v[(i + 1) % v.size()], offsets[i]};
        if (sim < 2) {
          if (i == 16) w.b.y = -150.6;
          if (i == 17) w.a.y = -150.6;
        }
        m.walls.push_back(w);
      }
      m.ceiling_z = 300;
      m.wall_texture = "TANROCK2";
      m.floor_flat = "FLOOR0_5";
      m.ceiling_flat = "CEIL4_1";
      break;
    }
    case Scenario::kDefendLine:
      // The north wall's three linedefs: where it is split is not known; the cuts at x = -320 and
      // -64 give lengths 192, 256, 192, multiples of the 64-wide BRICK12, so the texture runs on
      // seamlessly as it would with one linedef.
      m = rectangle(-512, 64, 128, 512, {-320, -64});
      m.ceiling_z = 104;
      m.wall_texture = "BRICK12";
      m.floor_flat = "CRATOP1";
      m.ceiling_flat = "CRATOP1";
      break;
    case Scenario::kHealthGathering:
      m = rectangle(0, 0, 1216, 1216);
      m.ceiling_z = 104;
      m.wall_texture = "GSTONE1";
      m.floor_flat = "NUKAGE1";
      m.ceiling_flat = "CEIL4_1";
      break;
    case Scenario::kTakeCover:
      m = rectangle(-448, 0, 128, 768);
      m.ceiling_z = 104;
      m.wall_texture = "BRICK12";
      m.floor_flat = "CRATOP1";
      m.ceiling_flat = "CRATOP1";
      break;
  }
  m.floor_z = 0;
  m.light = 210;
  return m;
}

bool map_is_convex(const DoomMap& m) {
  // Clockwise loop with the inside on the right: every turn from one wall to the next must be to
  // the right (cross product <= 0); a left turn is a reflex vertex.
  const std::size_t n = m.walls.size();
  for (std::size_t i = 0; i < n; ++i) {
    const DoomWall& w0 = m.walls[i];
    const DoomWall& w1 = m.walls[(i + 1) % n];
    const double cross = (w0.b.x - w0.a.x) * (w1.b.y - w1.a.y) - (w0.b.y - w0.a.y) * (w1.b.x - w1.a.x);
    if (cross > 0) return false;
  }
  return true;
}

}  // namespace tpg::vizdoom
