// Reference policies (issue 5 item 3). Angles: radians, counter-clockwise; with the player facing
// east (Basic, Take Cover) MOVE_LEFT moves toward +y.

#include "tpg/envs/vizdoom/scripted_policies.hpp"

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

/// Turn toward a target and fire when the ray would cross its box (Defend the Center / Line).
std::uint32_t aim_and_fire(const DoomGame& g, bool demons_first) {
  const Player& p = g.player();
  const Mobj* best = nullptr;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const Mobj& m : g.mobjs()) {
    if (!m.active || !is_monster(m.kind) || m.health <= 0) continue;
    double cost = std::hypot(m.x - p.x, m.y - p.y);
    if (demons_first && m.kind != MobjKind::kDemon) cost += 10000.0;
    if (cost < best_cost) {
      best_cost = cost;
      best = &m;
    }
  }
  if (best == nullptr) return 0;
  const double dx = best->x - p.x, dy = best->y - p.y;
  const double dist = std::hypot(dx, dy);
  const double err = wrap(std::atan2(dy, dx) - p.angle);
  const double tol = std::atan2(best->radius * 0.6, dist);
  if (std::abs(err) < tol) return g.ammo() > 0 ? button_bit(kAttack) : 0;
  return err > 0 ? button_bit(kTurnLeft) : button_bit(kTurnRight);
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
      return aim_and_fire(game, false);
    case Scenario::kDefendLine:
      return aim_and_fire(game, true);
    case Scenario::kHealthGathering:
      return health_gathering(game);
    case Scenario::kTakeCover:
      return take_cover(game);
  }
  return 0;
}

}  // namespace tpg::vizdoom
