// Reference policies (issue 5 item 3). Angles: radians, counter-clockwise; with the player facing
// east (Basic, Take Cover) MOVE_LEFT moves toward +y.

#include "tpg/envs/vizdoom/scripted_policies.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "tpg/envs/vizdoom/game.hpp"

namespace tpg::vizdoom {
namespace {

constexpr double kPi = std::numbers::pi;
/// Friction per tic (1.2): a player coasting at speed v covers about v * f / (1 - f) more units.
constexpr double kFriction = 0.90625;
constexpr double kCoast = kFriction / (1.0 - kFriction);

double wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

bool is_monster(MobjKind k) {
  return k == MobjKind::kCacodemon || k == MobjKind::kImp || k == MobjKind::kDemon || k == MobjKind::kMarine;
}

std::uint32_t basic(const DoomGame& g) {
  const Player& p = g.player();
  for (const Mobj& m : g.mobjs()) {
    if (!m.active || m.kind != MobjKind::kCacodemon || m.health <= 0) continue;
    // The bullet leaves 4 tics after the press (1.2): aim with the position the player will have
    // drifted to by then, and stop strafing once the rest position is in line.
    const double y_shot = p.y + p.vy * (kFriction + kFriction * kFriction + std::pow(kFriction, 3) + std::pow(kFriction, 4));
    const double y_rest = p.y + p.vy * kCoast;
    if (std::abs(m.y - y_shot) < m.radius - 8.0) return button_bit(kAttack);
    if (m.y - y_rest > 2.0) return button_bit(kMoveLeft);
    if (m.y - y_rest < -2.0) return button_bit(kMoveRight);
    return 0;
  }
  return 0;
}

/// The view angle turned by holding one turn key for `tics` tics after `held` tics of holding one
/// (G_BuildTiccmd's two-stage turning: 320 BAM units a tic while the hold is shorter than
/// SLOWTURNTICS = 6, then 640), in radians.
double turned(int held, std::uint32_t tics) {
  double a = 0;
  for (std::uint32_t i = 0; i < tics; ++i) a += (++held < 6 ? 320.0 : 640.0) * (2 * kPi / 65536.0);
  return a;
}

/// Turn toward a target and fire when the ray would cross its box (Defend the Center / Line).
/// A decision holds its buttons for `frame_skip` tics, so one step turns by 7 degrees or more at
/// frame skip 4, more than an imp's box subtends across the room: the turn is planned four steps
/// ahead over {left, right, none} with the two-stage turning rule, so that a hold that continues
/// the previous one (faster) and one that restarts it (slower) reach finer headings between them.
/// Defend the Line (`imps_first`): the imps' fireballs are what kills the player, and an imp shoots
/// from afar, so the nearest imp is the target while one is alive; the demons must walk the whole
/// room to bite and are shot when no imp is up. (Demons first, turning one step at a time, scored
/// 10.5 at frame skip 4.)
std::uint32_t aim_and_fire(const DoomGame& g, bool imps_first, std::uint32_t frame_skip) {
  const Player& p = g.player();
  const Mobj* best = nullptr;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const Mobj& m : g.mobjs()) {
    if (!m.active || !is_monster(m.kind) || m.health <= 0) continue;
    double cost = std::hypot(m.x - p.x, m.y - p.y);
    if (imps_first && m.kind != MobjKind::kImp) cost += 10000.0;
    if (cost < best_cost) {
      best_cost = cost;
      best = &m;
    }
  }
  if (best == nullptr) return 0;
  const double dx = best->x - p.x, dy = best->y - p.y;
  const double dist = std::hypot(dx, dy);
  const double err = wrap(std::atan2(dy, dx) - p.angle);
  // Defend the Center has 26 bullets: fire only well inside the box. Defend the Line's ammo is
  // unlimited (+1 a tic): fire at the box's edge too.
  const double tol = std::atan2(best->radius * (imps_first ? 0.8 : 0.6), dist);
  if (std::abs(err) < tol) return g.ammo() > 0 ? button_bit(kAttack) : 0;
  // Up to four steps of {none, left, right}: the first step of the shortest plan that ends in the
  // box, else of the plan that ends closest to it.
  const std::uint32_t k = std::max<std::uint32_t>(frame_skip, 1);
  constexpr int kDepth = 4;
  double best_e = std::numeric_limits<double>::infinity();
  int best_len = kDepth + 1, first = 0;
  for (int code = 0; code < 81; ++code) {  // 3^kDepth plans, digit i = step i (0 none, 1 left, 2 right)
    int held = p.turnheld, c = code, len = 0;
    double e = err;
    int a0 = 0;
    for (int i = 0; i < kDepth; ++i, c /= 3) {
      const int d = c % 3 == 0 ? 0 : (c % 3 == 1 ? 1 : -1);
      if (i == 0) a0 = d;
      if (d == 0) {
        held = 0;
      } else {
        e -= d * turned(held, k);
        held += static_cast<int>(k);
        len = i + 1;
      }
    }
    const bool in = std::abs(e) < tol;
    const bool better = in ? (best_e >= tol || len < best_len) : (best_e >= tol && std::abs(e) < best_e - 1e-12);
    if (better) {
      best_e = std::abs(e);
      best_len = in ? len : kDepth + 1;
      first = a0;
    }
  }
  // No plan turns closer: with unlimited ammo shoot anyway (the spread may reach the box); in Defend
  // the Center wait for the monster to walk into line.
  if (first == 0) return imps_first && g.ammo() > 0 ? button_bit(kAttack) : 0;
  return first > 0 ? button_bit(kTurnLeft) : button_bit(kTurnRight);
}

std::uint32_t health_gathering(const DoomGame& g) {
  const Player& p = g.player();
  const Mobj* best = nullptr;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const Mobj& m : g.mobjs()) {
    if (!m.active || m.kind != MobjKind::kMedikit) continue;
    const double err = wrap(std::atan2(m.y - p.y, m.x - p.x) - p.angle);
    // Distance plus the distance walked while turning round (about 8 units per tic of turning).
    const double cost = std::hypot(m.x - p.x, m.y - p.y) + 8.0 * std::abs(err) / (3.515625 * kPi / 180.0);
    if (cost < best_cost) {
      best_cost = cost;
      best = &m;
    }
  }
  std::uint32_t b = button_bit(kMoveForward);
  if (best == nullptr) return b | button_bit(kTurnLeft);
  const double err = wrap(std::atan2(best->y - p.y, best->x - p.x) - p.angle);
  if (err > 5.0 * kPi / 180.0) b |= button_bit(kTurnLeft);
  if (err < -5.0 * kPi / 180.0) b |= button_bit(kTurnRight);
  return b;
}

std::uint32_t take_cover(const DoomGame& g) {
  const Player& p = g.player();
  double closest = std::numeric_limits<double>::infinity(), pass_y = 0.0;
  for (const Mobj& m : g.mobjs()) {
    if (!m.active || m.kind != MobjKind::kImpBall || m.vx >= 0.0) continue;
    const double t = (m.x - p.x) / -m.vx;  // tics until it reaches the player's x
    if (t < 0.0) continue;
    const double y = m.y + m.vy * t;
    if (std::abs(y - p.y) < std::abs(closest)) {
      closest = y - p.y;
      pass_y = y;
    }
  }
  // 22 = the player's half-size plus the fireball's, plus a margin for the coasting.
  if (std::abs(closest) > 40.0) return 0;
  constexpr double kLow = 40.0, kHigh = 728.0;  // keep away from the side walls (reachable y 16..752)
  const bool go_left = pass_y < p.y ? p.y < kHigh : p.y < kLow;
  return go_left ? button_bit(kMoveLeft) : button_bit(kMoveRight);
}

}  // namespace

std::uint32_t ScriptedPolicy::operator()(const DoomGame& game) const {
  switch (scenario_) {
    case Scenario::kBasic:
      return basic(game);
    case Scenario::kDefendCenter:
      return aim_and_fire(game, false, frame_skip_);
    case Scenario::kDefendLine:
      return aim_and_fire(game, true, frame_skip_);
    case Scenario::kHealthGathering:
      return health_gathering(game);
    case Scenario::kTakeCover:
      return take_cover(game);
  }
  return 0;
}

}  // namespace tpg::vizdoom
