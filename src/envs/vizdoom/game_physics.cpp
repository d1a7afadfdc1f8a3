// Collision, movement and hitscan of the game (vizdoom-scenarios.md 1.2): Doom's axis-aligned boxes
// of half-size = radius against one-sided walls and against each other, the player's sliding move
// (P_XYMovement / P_SlideMove), sight (P_CheckSight in one sector) and P_LineAttack in 2-D.
#include <algorithm>
#include <cmath>
#include <limits>

#include "tpg/envs/vizdoom/game.hpp"
#include "tpg/envs/vizdoom/game_states.hpp"

namespace tpg::vizdoom {

namespace {

constexpr double kMaxMove = 30.0;           // MAXMOVE: velocity clamp per axis
constexpr double kStopSpeed = 1.0 / 16.0;   // STOPSPEED (0x1000)
constexpr double kFriction = 0xE800 / 65536.0;  // FRICTION 0.90625
constexpr double kSkin = 1e-7;              // the sliding move stops this far short of a wall

// The earliest time t in [0, 1) at which a box of half-size r, its centre moving from c by d,
// starts to overlap the open interior of wall w; on a hit, (nx, ny) is the outward normal of the
// face of the Minkowski sum (wall + box) it enters. The sum is the intersection of six half-planes:
// the box's four axis normals and the wall's two normals (Cyrus-Beck clipping of the ray).
bool sweep_wall(const DoomWall& w, double cx, double cy, double dx, double dy, double r, double& t_hit, double& nx,
                double& ny) {
  const double lx = w.b.x - w.a.x;
  const double ly = w.b.y - w.a.y;
  const double len = std::sqrt(lx * lx + ly * ly);
  const double wx = -ly / len;
  const double wy = lx / len;
  const double ms[6][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {wx, wy}, {-wx, -wy}};
  double te = -std::numeric_limits<double>::infinity();
  double tl = std::numeric_limits<double>::infinity();
  int entered = -1;
  for (int k = 0; k < 6; ++k) {
    const double mx = ms[k][0];
    const double my = ms[k][1];
    const double h = std::max(mx * w.a.x + my * w.a.y, mx * w.b.x + my * w.b.y) + r * (std::fabs(mx) + std::fabs(my));
    const double num = h - (mx * cx + my * cy);
    const double den = mx * dx + my * dy;
    if (den == 0.0) {
      if (num <= 0.0) return false;  // outside (or touching) this face and moving along it
      continue;
    }
    const double t = num / den;
    if (den > 0.0) {
      tl = std::min(tl, t);
    } else if (t > te) {
      te = t;
      entered = k;
    }
  }
  // Already overlapping (te < 0, only after a spawn inside a wall): let the box move out.
  if (entered < 0 || te < 0.0 || !(te < tl) || te >= 1.0 || tl <= 0.0) return false;
  t_hit = te;
  nx = ms[entered][0];
  ny = ms[entered][1];
  return true;
}

}  // namespace

bool DoomGame::box_hits_wall(double x, double y, double r) const {
  // PIT_CheckLine: a one-sided line blocks when the box overlaps its bounding box and straddles it
  // (touching is allowed, as P_BoxOnLineSide returns one side then).
  for (const DoomWall& w : map_.walls) {
    if (std::max(w.a.x, w.b.x) <= x - r || std::min(w.a.x, w.b.x) >= x + r) continue;
    if (std::max(w.a.y, w.b.y) <= y - r || std::min(w.a.y, w.b.y) >= y + r) continue;
    const double lx = w.b.x - w.a.x;
    const double ly = w.b.y - w.a.y;
    const double side = lx * (y - w.a.y) - ly * (x - w.a.x);  // |n| * signed distance, n = (-ly, lx)
    const double extent = r * (std::fabs(lx) + std::fabs(ly));
    if (std::fabs(side) < extent) return true;
  }
  return false;
}

bool DoomGame::box_hits_thing(double x, double y, double r, const Mobj* self, bool check_player) const {
  // PIT_CheckThing: solid things block when |dx| and |dy| are both under the sum of the radii.
  if (check_player && !player_.dead) {
    const double bd = r + player_.radius;
    if (std::fabs(player_.x - x) < bd && std::fabs(player_.y - y) < bd) return true;
  }
  for (std::size_t i = 0; i < mobj_end_; ++i) {
    const Mobj& o = mobjs_[i];
    if (!o.active || !o.solid || &o == self) continue;
    const double bd = r + o.radius;
    if (std::fabs(o.x - x) < bd && std::fabs(o.y - y) < bd) return true;
  }
  return false;
}

bool DoomGame::try_move_mobj(Mobj& m, double x, double y) {
  if (box_hits_wall(x, y, m.radius) || box_hits_thing(x, y, m.radius, &m, true)) return false;
  m.x = x;
  m.y = y;
  return true;
}

bool DoomGame::spot_free(double x, double y, double r) const {
  return !box_hits_wall(x, y, r) && !box_hits_thing(x, y, r, nullptr, true);
}

bool DoomGame::check_sight(double x0, double y0, double x1, double y1) const {
  if (map_convex_) return true;  // inside one convex sector everything sees everything
  const double dx = x1 - x0;
  const double dy = y1 - y0;
  for (const DoomWall& w : map_.walls) {
    const double ex = w.b.x - w.a.x;
    const double ey = w.b.y - w.a.y;
    const double den = dx * ey - dy * ex;
    if (den == 0.0) continue;
    const double ax = w.a.x - x0;
    const double ay = w.a.y - y0;
    const double t = (ax * ey - ay * ex) / den;  // along the sight line
    const double s = (ax * dy - ay * dx) / den;  // along the wall
    if (t > 0.0 && t < 1.0 && s >= 0.0 && s <= 1.0) return false;
  }
  return true;
}

void DoomGame::player_xy_movement(bool move_keys) {
  Player& p = player_;
  if (p.vx != 0.0 || p.vy != 0.0) {
    p.vx = std::clamp(p.vx, -kMaxMove, kMaxMove);
    p.vy = std::clamp(p.vy, -kMaxMove, kMaxMove);
    const double x0 = p.x;
    const double y0 = p.y;
    // P_TryMove, and where a wall blocks, P_SlideMove: go up to the wall, then on along it with the
    // rest of the move projected onto it (up to three walls, as P_SlideMove's retries).
    double dx = p.vx;
    double dy = p.vy;
    for (int attempt = 0; attempt < 3 && (dx != 0.0 || dy != 0.0); ++attempt) {
      double best = 1.0;
      double bnx = 0.0;
      double bny = 0.0;
      for (const DoomWall& w : map_.walls) {
        double t = 0.0;
        double nx = 0.0;
        double ny = 0.0;
        if (sweep_wall(w, p.x, p.y, dx, dy, p.radius, t, nx, ny) && t < best) {
          best = t;
          bnx = nx;
          bny = ny;
        }
      }
      if (best >= 1.0) {
        p.x += dx;
        p.y += dy;
        break;
      }
      const double dlen = std::sqrt(dx * dx + dy * dy);
      const double tm = std::max(0.0, best - kSkin / dlen);
      p.x += dx * tm;
      p.y += dy * tm;
      double rx = dx * (1.0 - best);
      double ry = dy * (1.0 - best);
      const double rn = rx * bnx + ry * bny;
      rx -= rn * bnx;
      ry -= rn * bny;
      if (sim_ >= 2) {
        // sim 2 (issue 34 item 4): P_SlideMove sets the momentum to the clipped remainder of the
        // move (mo->momx = tmxmove after P_HitSlideLine), so a player driven into a wall keeps only
        // the part of the move left after the hit, along the wall.
        p.vx = rx;
        p.vy = ry;
      } else {
        // sim 1: the velocity loses only its part into the wall.
        const double vn = p.vx * bnx + p.vy * bny;
        if (vn < 0.0) {
          p.vx -= vn * bnx;
          p.vy -= vn * bny;
        }
      }
      dx = rx;
      dy = ry;
    }
    // Solid monsters: where the slid position overlaps one, fall back to P_SlideMove's stairstep
    // (the y move alone, then the x move alone), else stay put.
    if (box_hits_thing(p.x, p.y, p.radius, nullptr, false)) {
      const double tx = p.x;
      const double ty = p.y;
      if (!box_hits_thing(x0, ty, p.radius, nullptr, false)) {
        p.x = x0;
        p.vx = 0.0;
      } else if (!box_hits_thing(tx, y0, p.radius, nullptr, false)) {
        p.y = y0;
        p.vy = 0.0;
      } else {
        p.x = x0;
        p.y = y0;
        p.vx = p.vy = 0.0;
      }
    }
    player_touch_specials();
  }
  // P_XYMovement's end: stop below STOPSPEED when no move key is held, else friction (Doom checks
  // the speed before applying friction).
  if (std::fabs(p.vx) < kStopSpeed && std::fabs(p.vy) < kStopSpeed && !move_keys) {
    p.vx = p.vy = 0.0;
  } else {
    p.vx *= kFriction;
    p.vy *= kFriction;
  }
}

void DoomGame::player_touch_specials() {
  // P_TouchSpecialThing for medikits (2.4): boxes overlap, |dx| and |dy| < 16 + 20; P_GiveBody
  // refuses at full health, so the medikit stays.
  Player& p = player_;
  for (std::size_t i = 0; i < mobj_end_; ++i) {
    Mobj& m = mobjs_[i];
    if (!m.active || m.kind != MobjKind::kMedikit) continue;
    const double bd = p.radius + m.radius;
    if (std::fabs(m.x - p.x) >= bd || std::fabs(m.y - p.y) >= bd) continue;
    if (p.health >= 100) continue;
    p.health = std::min(100, p.health + 25);
    p.bonuscount += 6;  // BONUSADD
    shaping_reward_ += 100.0;
    remove_mobj(m);
  }
}

double DoomGame::trace(double x, double y, std::uint32_t angle, double range, const Mobj* shooter, bool hit_player,
                       int& hit) const {
  double ux = 0.0;
  double uy = 0.0;
  bam_cos_sin(angle, ux, uy);
  double best = range;
  hit = kHitWall;
  for (const DoomWall& w : map_.walls) {
    const double ex = w.b.x - w.a.x;
    const double ey = w.b.y - w.a.y;
    const double den = ux * ey - uy * ex;
    if (den == 0.0) continue;
    const double ax = w.a.x - x;
    const double ay = w.a.y - y;
    const double t = (ax * ey - ay * ex) / den;
    const double s = (ax * uy - ay * ux) / den;
    if (t > 0.0 && t < best && s >= 0.0 && s <= 1.0) best = t;
  }
  // The ray against a box (slab test); a ray exactly along a box edge misses it (open boxes).
  auto box = [&](double bx, double by, double r, double& t_enter) {
    double t0 = 0.0;
    double t1 = best;
    const double lo[2] = {bx - r, by - r};
    const double hi[2] = {bx + r, by + r};
    const double o[2] = {x, y};
    const double u[2] = {ux, uy};
    for (int k = 0; k < 2; ++k) {
      if (u[k] == 0.0) {
        if (o[k] <= lo[k] || o[k] >= hi[k]) return false;
        continue;
      }
      double ta = (lo[k] - o[k]) / u[k];
      double tb = (hi[k] - o[k]) / u[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 >= t1) return false;
    }
    t_enter = t0;
    return true;
  };
  for (std::size_t i = 0; i < mobj_end_; ++i) {
    const Mobj& m = mobjs_[i];
    if (!m.active || !m.shootable || &m == shooter) continue;
    double t = 0.0;
    if (box(m.x, m.y, m.radius, t) && t < best) {
      best = t;
      hit = static_cast<int>(i);
    }
  }
  if (hit_player && !player_.dead) {
    double t = 0.0;
    if (box(player_.x, player_.y, player_.radius, t) && t < best) {
      best = t;
      hit = kHitPlayer;
    }
  }
  return best;
}

void DoomGame::spawn_puff(double x, double y, double z) {
  // P_SpawnPuff: z jitter of (P_Random - P_Random) / 64, rising 1 unit per tic, first frame shortened.
  const int r1 = p_random();
  const int r2 = p_random();
  Mobj* th = spawn_mobj(MobjKind::kPuff, x, y, z + (r1 - r2) / 64.0, 0);
  if (th == nullptr) return;
  th->vz = 1.0;
  th->tics = std::max(1, th->tics - (p_random() & 3));
}

void DoomGame::spawn_blood(double x, double y, double z, int damage) {
  // P_SpawnBlood: BLUD C-B-A, shorter for smaller hits; thrown up at 2 units per tic, then falls.
  const int r1 = p_random();
  const int r2 = p_random();
  Mobj* th = spawn_mobj(MobjKind::kBlood, x, y, z + (r1 - r2) / 64.0, 0);
  if (th == nullptr) return;
  th->vz = 2.0;
  th->tics = std::max(1, th->tics - (p_random() & 3));
  if (damage <= 12 && damage >= 9) {
    set_mobj_state(*th, kSBlood2);
  } else if (damage < 9) {
    set_mobj_state(*th, kSBlood3);
  }
}

}  // namespace tpg::vizdoom
