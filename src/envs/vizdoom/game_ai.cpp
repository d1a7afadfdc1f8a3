// Things and monsters (vizdoom-scenarios.md 1.3 and 1.4): spawning, the state machine
// (P_SetMobjState, P_MobjThinker), vanilla Doom's A_Look / A_Chase / P_NewChaseDir / P_Move,
// P_CheckMeleeRange / P_CheckMissileRange, the attacks, imp fireballs and P_DamageMobj on monsters,
// with infighting: a monster hurt by another turns on it (ZDoom 2.8's P_DamageMobj, BASETHRESHOLD)
// and every action works against a monster target as against the player.
//
// Known simplification: things have no z collision (every body spans the fireballs' flight height).
#include <algorithm>
#include <cmath>
#include <utility>

#include "tpg/envs/vizdoom/game.hpp"
#include "tpg/envs/vizdoom/game_states.hpp"

namespace tpg::vizdoom {

namespace {

constexpr double kStopSpeed = 1.0 / 16.0;
constexpr double kFriction = 0xE800 / 65536.0;
constexpr double kMeleeRange = 64.0;
// BASETHRESHOLD: A_Chase calls during which a monster that has just switched target (or been hit by
// its target) ignores hits from anyone else.
constexpr int kBaseThreshold = 100;
// P_Move's xspeed / yspeed: vanilla uses 47000/65536 for the diagonals.
constexpr double kDiag = 47000.0 / 65536.0;
constexpr double kXSpeed[8] = {1, kDiag, 0, -kDiag, -1, -kDiag, 0, kDiag};
constexpr double kYSpeed[8] = {0, kDiag, 1, kDiag, 0, -kDiag, -1, -kDiag};
constexpr std::uint8_t kOpposite[9] = {4, 5, 6, 7, 0, 1, 2, 3, kNoDir};
constexpr std::uint8_t kDiags[4] = {3, 1, 5, 7};  // NW, NE, SW, SE
constexpr std::uint8_t kEast = 0, kNorth = 2, kWest = 4, kSouth = 6;

void set_angle(Mobj& m, std::uint32_t a) {
  m.angle_bam = a;
  m.angle = bam_to_rad(a);
}

bool is_monster(MobjKind k) {
  return k == MobjKind::kCacodemon || k == MobjKind::kImp || k == MobjKind::kDemon || k == MobjKind::kMarine;
}

}  // namespace

Mobj* DoomGame::spawn_mobj(MobjKind kind, double x, double y, double z, std::uint32_t angle_bam) {
  std::size_t i = 0;
  while (i < kMaxMobjs && mobjs_[i].active) ++i;
  if (i == kMaxMobjs) return nullptr;  // full: the spawn fails (only after very long episodes)
  mobj_end_ = std::max(mobj_end_, i + 1);
  const KindInfo info = kind_info(kind);
  Mobj& m = mobjs_[i];
  m = Mobj{};
  m.kind = kind;
  m.x = x;
  m.y = y;
  m.z = z;
  set_angle(m, angle_bam);
  m.health = info.spawnhealth;
  m.radius = info.radius;
  m.height = info.height;
  m.active = true;
  m.state = info.spawn;
  m.tics = kStates[info.spawn].tics;
  m.movedir = 0;  // vanilla's zeroed mobj: DI_EAST
  m.reactiontime = cfg_.doom_skill == 5 ? 0 : 8;
  m.speed = info.speed;
  m.mass = info.mass;
  m.painchance = info.painchance;
  m.shootable = is_monster(kind);
  m.solid = is_monster(kind);
  m.serial = next_serial_++;
  return &m;
}

Mobj* DoomGame::spawn_monster(MobjKind kind, double x, double y, std::uint32_t angle_bam, int hp, double speed) {
  Mobj* m = spawn_mobj(kind, x, y, 0.0, angle_bam);
  if (m == nullptr) return nullptr;
  m->health = hp;
  m->speed = speed;
  return m;
}

bool DoomGame::set_mobj_state(Mobj& m, StateId st) {
  // P_SetMobjState: enter the state, call its action; 0-tic states chain at once.
  do {
    if (st == kSNull) {
      remove_mobj(m);
      return false;
    }
    const StateDef& d = kStates[st];
    m.state = st;
    m.tics = d.tics;
    run_action(m, static_cast<std::uint8_t>(d.action));
    if (!m.active) return false;
    st = d.next;
  } while (m.tics == 0);
  return true;
}

void DoomGame::run_action(Mobj& m, std::uint8_t action) {
  switch (static_cast<Action>(action)) {
    case Action::kLook: a_look(m); break;
    case Action::kChase: a_chase(m); break;
    case Action::kFaceTarget: a_face_target(m); break;
    case Action::kTroopAttack: a_troop_attack(m); break;
    case Action::kSargAttack: a_sarg_attack(m); break;
    case Action::kSaw: a_saw(m); break;
    case Action::kSawRefire: a_saw_refire(m); break;
    default: break;
  }
}

void DoomGame::mobj_think(Mobj& m) {
  // P_MobjThinker: XY movement (kicks, missiles), Z movement, then the state's tics.
  if (m.vx != 0.0 || m.vy != 0.0) {
    mobj_xy_movement(m);
    if (!m.active) return;
  }
  if (m.vz != 0.0 || m.z > 0.0) {
    if (m.kind == MobjKind::kImpBall || m.kind == MobjKind::kPuff) {
      m.z += m.vz;  // NOGRAVITY
    } else if (m.kind == MobjKind::kBlood || m.kind == MobjKind::kMedikit) {
      // P_ZMovement with gravity 1: the first tic of a fall drops twice the gravity.
      m.z += m.vz;
      if (m.z <= 0.0) {
        m.z = 0.0;
        m.vz = 0.0;
      } else {
        m.vz = m.vz == 0.0 ? -2.0 : m.vz - 1.0;
      }
    }
  }
  if (m.tics != -1 && --m.tics <= 0) set_mobj_state(m, kStates[m.state].next);
}

void DoomGame::mobj_xy_movement(Mobj& m) {
  m.vx = std::clamp(m.vx, -30.0, 30.0);
  m.vy = std::clamp(m.vy, -30.0, 30.0);
  const double nx = m.x + m.vx;
  const double ny = m.y + m.vy;
  if (m.missile) {
    if (!missile_try_move(m, nx, ny)) explode_missile(m);
    return;  // no friction for missiles
  }
  if (!try_move_mobj(m, nx, ny)) m.vx = m.vy = 0.0;
  if (std::fabs(m.vx) < kStopSpeed && std::fabs(m.vy) < kStopSpeed) {
    m.vx = m.vy = 0.0;
  } else {
    m.vx *= kFriction;
    m.vy *= kFriction;
  }
}

bool DoomGame::missile_try_move(Mobj& m, double x, double y) {
  // PIT_CheckThing for a missile: the shooter is passed through, its own species is exploded on
  // without damage, anything shootable takes 3 x (1..8); then PIT_CheckLine: walls explode it.
  const int hit_dice = 3;
  if (!player_.dead) {
    const double bd = m.radius + player_.radius;
    if (std::fabs(player_.x - x) < bd && std::fabs(player_.y - y) < bd) {
      const int damage = (p_random() % 8 + 1) * hit_dice;
      damage_player(damage, &m);
      return false;
    }
  }
  for (std::size_t i = 0; i < mobj_end_; ++i) {
    Mobj& o = mobjs_[i];
    if (!o.active || &o == &m || !(o.solid || o.shootable)) continue;
    const double bd = m.radius + o.radius;
    if (std::fabs(o.x - x) >= bd || std::fabs(o.y - y) >= bd) continue;
    if (o.serial == m.source_serial) continue;
    if (o.kind == m.source_kind) return false;
    if (!o.shootable) return false;
    const int damage = (p_random() % 8 + 1) * hit_dice;
    Mobj* shooter = nullptr;
    if (m.source_index >= 0) {
      Mobj& s = mobjs_[static_cast<std::size_t>(m.source_index)];
      if (s.active && s.serial == m.source_serial) shooter = &s;
    }
    damage_monster(o, damage, true, m.x, m.y, false, shooter);
    return false;
  }
  if (box_hits_wall(x, y, m.radius)) return false;
  m.x = x;
  m.y = y;
  return true;
}

void DoomGame::explode_missile(Mobj& m) {
  // P_ExplodeMissile: stop, BAL1 C-E, the first frame shortened by P_Random & 3.
  m.vx = m.vy = m.vz = 0.0;
  m.missile = false;
  if (set_mobj_state(m, kSTrooShotX1)) m.tics = std::max(1, m.tics - (p_random() & 3));
}

void DoomGame::spawn_missile(Mobj& source) {
  // P_SpawnMissile: at the shooter's centre, 32 up, aimed at its target's position (no lead),
  // speed 10; P_CheckMissileSpawn then moves it half a step on (5 units) and explodes it if blocked.
  double tx = 0.0;
  double ty = 0.0;
  double tr = 0.0;
  target_of(source, tx, ty, tr);
  const std::uint32_t an = point_to_angle(tx - source.x, ty - source.y);
  Mobj* th = spawn_mobj(MobjKind::kImpBall, source.x, source.y, source.z + 32.0, an);
  if (th == nullptr) return;
  const double speed = cfg_.doom_skill == 5 ? 20.0 : 10.0;
  double c = 0.0;
  double s = 0.0;
  bam_cos_sin(an, c, s);
  th->vx = speed * c;
  th->vy = speed * s;
  th->vz = 0.0;  // vanilla: (target z - shooter z) / flight tics, both on the floor
  th->missile = true;
  th->source_serial = source.serial;
  th->source_index = static_cast<std::int16_t>(&source - mobjs_.data());
  th->source_kind = source.kind;
  th->tics = std::max(1, th->tics - (p_random() & 3));
  if (!missile_try_move(*th, th->x + th->vx / 2, th->y + th->vy / 2)) explode_missile(*th);
}

void DoomGame::noise_alert() {
  // P_NoiseAlert in one sector: every monster present hears the shot (ZDoom's LastHeard).
  for (std::size_t i = 0; i < mobj_end_; ++i) {
    Mobj& m = mobjs_[i];
    if (m.active && m.shootable) m.heard = true;
  }
}

bool DoomGame::look_for_player(Mobj& m, bool allaround) {
  // P_LookForPlayers: sight, and in front (180 degrees) unless within MELEERANGE.
  if (player_.dead) return false;
  if (!check_sight(m.x, m.y, player_.x, player_.y)) return false;
  if (!allaround) {
    const std::uint32_t an = point_to_angle(player_.x - m.x, player_.y - m.y) - m.angle_bam;
    if (an > kAng90 && an < kAng270) {
      if (aprox_distance(player_.x - m.x, player_.y - m.y) > kMeleeRange) return false;
    }
  }
  set_target_player(m);
  return true;
}

void DoomGame::set_target_player(Mobj& m) {
  m.has_target = true;
  m.target_index = -1;
  m.target_serial = 0;
}

const Mobj* DoomGame::target_monster(const Mobj& m) const {
  // The slot still holds the same monster (its serial), alive: corpses are removed at once.
  if (!m.has_target || m.target_index < 0) return nullptr;
  const Mobj& t = mobjs_[static_cast<std::size_t>(m.target_index)];
  return t.active && t.serial == m.target_serial && t.shootable && t.health > 0 ? &t : nullptr;
}

Mobj* DoomGame::target_monster(const Mobj& m) {
  const Mobj* t = std::as_const(*this).target_monster(m);
  return t == nullptr ? nullptr : &mobjs_[static_cast<std::size_t>(t - mobjs_.data())];
}

bool DoomGame::has_target_thing(const Mobj& m) const {
  // ZDoom nulls a pointer to a removed actor: a monster whose monster target is gone has none.
  return m.has_target && (m.target_index < 0 || target_monster(m) != nullptr);
}

bool DoomGame::target_of(const Mobj& m, double& x, double& y, double& radius) const {
  if (const Mobj* t = target_monster(m)) {
    x = t->x;
    y = t->y;
    radius = t->radius;
    return true;
  }
  x = player_.x;
  y = player_.y;
  radius = player_.radius;
  // A monster target that died (its corpse is removed at once) leaves the monster with none.
  return m.has_target && m.target_index < 0 && !player_.dead;
}

void DoomGame::melee_hit(Mobj& m, int damage) {
  if (Mobj* t = target_monster(m)) {
    damage_monster(*t, damage, true, m.x, m.y, false, &m);
  } else if (m.has_target && m.target_index < 0) {
    damage_player(damage, &m);
  }
}

void DoomGame::a_look(Mobj& m) {
  // A_Look: a heard shot, or sight of the player, switches to the See state; any hit wakes it.
  m.threshold = 0;
  if (m.kind == MobjKind::kCacodemon) return;  // Basic's caco hates a thing that does not exist
  if (m.heard && !player_.dead) {
    set_target_player(m);
  } else if (!look_for_player(m, false)) {
    return;
  }
  set_mobj_state(m, kind_info(m.kind).see);
}

void DoomGame::a_face_target(Mobj& m) {
  if (!has_target_thing(m)) return;
  double tx = 0.0;
  double ty = 0.0;
  double tr = 0.0;
  target_of(m, tx, ty, tr);
  set_angle(m, point_to_angle(tx - m.x, ty - m.y));
}

bool DoomGame::check_melee_range(const Mobj& m) const {
  // P_CheckMeleeRange: AproxDistance < MELEERANGE - 20 + the target's radius (60 for the player,
  // 64 for an imp, 74 for a demon), and sight.
  double tx = 0.0;
  double ty = 0.0;
  double tr = 0.0;
  if (!target_of(m, tx, ty, tr)) return false;
  const double dist = aprox_distance(tx - m.x, ty - m.y);
  if (dist >= kMeleeRange - 20.0 + tr) return false;
  return check_sight(m.x, m.y, tx, ty);
}

bool DoomGame::check_missile_range(Mobj& m) {
  // P_CheckMissileRange: sight; fight back at once when just hit; not before reactiontime runs out;
  // then fire unless P_Random < min(distance - 64, 200).
  double tx = 0.0;
  double ty = 0.0;
  double tr = 0.0;
  target_of(m, tx, ty, tr);
  if (!check_sight(m.x, m.y, tx, ty)) return false;
  if (m.just_hit) {
    m.just_hit = false;
    return true;
  }
  if (m.reactiontime) return false;
  double dist = aprox_distance(tx - m.x, ty - m.y) - 64.0;
  if (kind_info(m.kind).melee == kSNull) dist -= 128.0;
  int d = static_cast<int>(std::floor(dist));
  d = std::min(d, 200);
  return p_random() >= d;
}

bool DoomGame::p_move(Mobj& m) {
  if (m.movedir == kNoDir) return false;
  const double tx = m.x + m.speed * kXSpeed[m.movedir];
  const double ty = m.y + m.speed * kYSpeed[m.movedir];
  return try_move_mobj(m, tx, ty);
}

bool DoomGame::try_walk(Mobj& m) {
  if (!p_move(m)) return false;
  m.movecount = p_random() & 15;
  return true;
}

void DoomGame::new_chase_dir(Mobj& m) {
  // P_NewChaseDir, vanilla: the diagonal toward the target, the two axes (order swapped when
  // |dy| > |dx| or with probability 55/256), the old direction, a scan in random order, turning
  // around last.
  const std::uint8_t olddir = m.movedir;
  const std::uint8_t turnaround = kOpposite[olddir];
  double tx = 0.0;
  double ty = 0.0;
  double tr = 0.0;
  target_of(m, tx, ty, tr);
  const double dx = tx - m.x;
  const double dy = ty - m.y;
  std::uint8_t d1 = dx > 10.0 ? kEast : dx < -10.0 ? kWest : kNoDir;
  std::uint8_t d2 = dy < -10.0 ? kSouth : dy > 10.0 ? kNorth : kNoDir;
  if (d1 != kNoDir && d2 != kNoDir) {
    m.movedir = kDiags[((dy < 0) << 1) + (dx > 0)];
    if (m.movedir != turnaround && try_walk(m)) return;
  }
  if (p_random() > 200 || std::fabs(dy) > std::fabs(dx)) std::swap(d1, d2);
  if (d1 == turnaround) d1 = kNoDir;
  if (d2 == turnaround) d2 = kNoDir;
  if (d1 != kNoDir) {
    m.movedir = d1;
    if (try_walk(m)) return;
  }
  if (d2 != kNoDir) {
    m.movedir = d2;
    if (try_walk(m)) return;
  }
  if (olddir != kNoDir) {
    m.movedir = olddir;
    if (try_walk(m)) return;
  }
  if (p_random() & 1) {
    for (int t = 0; t <= 7; ++t) {
      if (t == turnaround) continue;
      m.movedir = static_cast<std::uint8_t>(t);
      if (try_walk(m)) return;
    }
  } else {
    for (int t = 7; t >= 0; --t) {
      if (t == turnaround) continue;
      m.movedir = static_cast<std::uint8_t>(t);
      if (try_walk(m)) return;
    }
  }
  if (turnaround != kNoDir) {
    m.movedir = turnaround;
    if (try_walk(m)) return;
  }
  m.movedir = kNoDir;
}

void DoomGame::a_chase(Mobj& m) {
  // A_Chase, vanilla order.
  const KindInfo info = kind_info(m.kind);
  if (m.reactiontime) --m.reactiontime;
  double tx = 0.0;
  double ty = 0.0;
  double tr = 0.0;
  const bool target_alive = target_of(m, tx, ty, tr);
  if (m.threshold) {
    if (target_alive) {
      --m.threshold;
    } else {
      m.threshold = 0;
    }
  }
  if (m.movedir < 8) {
    // Turn 45 degrees toward the movement direction.
    std::uint32_t a = m.angle_bam & (7u << 29);
    const auto delta = static_cast<std::int32_t>(a - (static_cast<std::uint32_t>(m.movedir) << 29));
    if (delta > 0) {
      a -= kAng45;
    } else if (delta < 0) {
      a += kAng45;
    }
    set_angle(m, a);
  }
  if (!target_alive) {
    // The target is gone (a dead monster's corpse is removed at once): back to the player.
    if (look_for_player(m, true)) return;
    m.has_target = false;
    set_mobj_state(m, info.spawn);
    return;
  }
  if (m.just_attacked) {
    m.just_attacked = false;
    if (cfg_.doom_skill != 5) new_chase_dir(m);
    return;
  }
  if (info.melee != kSNull && check_melee_range(m)) {
    set_mobj_state(m, info.melee);
    return;
  }
  if (info.missile != kSNull && (cfg_.doom_skill == 5 || m.movecount == 0) && check_missile_range(m)) {
    set_mobj_state(m, info.missile);
    m.just_attacked = true;
    return;
  }
  if (--m.movecount < 0 || !p_move(m)) new_chase_dir(m);
}

void DoomGame::a_troop_attack(Mobj& m) {
  // A_TroopAttack: the claw, 3 x (1..8), in melee range, else a fireball.
  if (!has_target_thing(m)) return;
  a_face_target(m);
  if (check_melee_range(m)) {
    melee_hit(m, (p_random() % 8 + 1) * 3);
    return;
  }
  spawn_missile(m);
}

void DoomGame::a_sarg_attack(Mobj& m) {
  // A_SargAttack: the bite, 4 x (1..10), when still in melee range.
  if (!has_target_thing(m)) return;
  a_face_target(m);
  if (check_melee_range(m)) melee_hit(m, (p_random() % 10 + 1) * 4);
}

void DoomGame::a_saw(Mobj& m) {
  // A_M_Saw: face the target; in melee range, a line attack of range MELEERANGE + 1 with a spread
  // of (P_Random - P_Random) << 18, damage 2 x (1..10).
  if (!has_target_thing(m)) return;
  a_face_target(m);
  if (!check_melee_range(m)) return;
  const int r1 = p_random();
  const int r2 = p_random();
  const std::uint32_t angle = m.angle_bam + static_cast<std::uint32_t>((r1 - r2) * (1 << 18));
  const int damage = 2 * (p_random() % 10 + 1);
  int hit = kHitWall;
  trace(m.x, m.y, angle, kMeleeRange + 1.0, &m, true, hit);
  if (hit == kHitPlayer) {
    damage_player(damage, &m);
  } else if (hit >= 0) {
    damage_monster(mobjs_[static_cast<std::size_t>(hit)], damage, true, m.x, m.y, false, &m);
  }
}

void DoomGame::a_saw_refire(Mobj& m) {
  // A_M_SawRefire: back to the See state once the target is dead or out of melee range.
  if (!check_melee_range(m)) set_mobj_state(m, kind_info(m.kind).see);
}

void DoomGame::damage_monster(Mobj& target, int damage, bool kick, double from_x, double from_y, bool by_player,
                              Mobj* source) {
  // P_DamageMobj on a monster: the kick (damage * 100 / (8 * mass) away from the inflictor), the
  // health, death, pain with probability painchance / 256, reactiontime 0, then the retaliation.
  if (!target.active || !target.shootable || target.invulnerable || damage <= 0) return;
  if (kick) {
    const std::uint32_t ang = point_to_angle(target.x - from_x, target.y - from_y);
    const double thrust = damage * 100.0 / (8.0 * target.mass);
    double c = 0.0;
    double s = 0.0;
    bam_cos_sin(ang, c, s);
    target.vx += thrust * c;
    target.vy += thrust * s;
  }
  target.health -= damage;
  if (target.health <= 0) {
    on_monster_death(target, by_player);
    return;
  }
  const KindInfo info = kind_info(target.kind);
  if (p_random() < target.painchance && info.pain != kSNull) {
    target.just_hit = true;
    set_mobj_state(target, info.pain);
    if (!target.active) return;
  }
  target.reactiontime = 0;
  // ZDoom 2.8: a hit from its current target renews threshold; a hit from anyone else (the player
  // or another monster, never itself) makes it the target only once threshold has run out (vanilla
  // switches whenever threshold is 0). Either way a monster still in its spawn state wakes.
  const bool from_player = by_player && !player_.dead;
  const bool from_monster = !by_player && source != nullptr && source != &target && source->active &&
                            source->shootable && source->health > 0;
  if (!from_player && !from_monster) return;
  const bool is_target = from_player ? target.has_target && target.target_index < 0 : target_monster(target) == source;
  if (!is_target) {
    if (target.threshold != 0) return;
    if (from_player) {
      set_target_player(target);
    } else {
      target.has_target = true;
      target.target_index = static_cast<std::int16_t>(source - mobjs_.data());
      target.target_serial = source->serial;
    }
  }
  target.threshold = kBaseThreshold;
  if (target.state == info.spawn && info.see != kSNull) set_mobj_state(target, info.see);
}

}  // namespace tpg::vizdoom
