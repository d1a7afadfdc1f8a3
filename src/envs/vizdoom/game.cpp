// The episode loop, the player (G_BuildTiccmd, P_PlayerThink, P_MovePlayer, P_CalcHeight), the
// pistol (p_pspr.c), the scenario scripts (vizdoom-scenarios.md section 2) and scene() for the
// renderer.
#include "tpg/envs/vizdoom/game.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tpg/envs/vizdoom/game_maps.hpp"
#include "tpg/envs/vizdoom/game_states.hpp"

namespace tpg::vizdoom {

namespace {

constexpr double kViewHeight = 41.0;
constexpr double kMaxBob = 16.0;
constexpr double kMoveScale = 2048.0 / 65536.0;  // thrust per unit of forwardmove / sidemove
constexpr int kForwardMove = 25;                 // forwardmove[0] = 0x19
constexpr int kSideMove = 24;                    // sidemove[0] = 0x18
constexpr int kSlowTurnTics = 6;                 // SLOWTURNTICS
constexpr int kAngleTurnSlow = 320;              // angleturn[2]
constexpr int kAngleTurnNormal = 640;            // angleturn[0]
constexpr std::uint32_t kRespawnDelay = 90;      // Defend the Center / Line: Delay(90) after a kill
constexpr double kMonsterRing = 735.0;           // Defend the Center's spawn circle

bool held(std::uint32_t buttons, Button b) { return (buttons & button_bit(b)) != 0; }

// finesine over Doom's 8192 fine angles.
double fine_sine(std::uint32_t fine) {
  return std::sin(static_cast<double>(fine & 8191u) * (2.0 * std::numbers::pi / 8192.0));
}
double fine_cosine(std::uint32_t fine) {
  return std::cos(static_cast<double>(fine & 8191u) * (2.0 * std::numbers::pi / 8192.0));
}

}  // namespace

DoomGame::DoomGame(Scenario s, GameOptions opt)
    : scenario_(s), cfg_(scenario_config(s)), map_(build_map(s, opt.sim)), map_convex_(map_is_convex(map_)) {
  timeout_ = opt.timeout != 0 ? opt.timeout : cfg_.default_cap;
  sim_ = opt.sim;
  new_episode(0);
}

void DoomGame::new_episode(std::uint64_t seed) {
  gen_ = NumpyGenerator(seed);
  for (std::size_t i = 0; i < mobj_end_; ++i) mobjs_[i] = Mobj{};
  mobj_end_ = 0;
  slots_ = {};
  slot_count_ = 0;
  player_ = Player{};
  tics_ = 0;
  level_tic_ = 0;
  next_serial_ = 1;
  extralight_ = 0;
  kill_count_ = 0;
  shots_fired_ = 0;
  acs_reward_ = 0.0;
  shaping_reward_ = 0.0;
  exited_ = false;

  // Player starts (section 2), all facing east.
  Player& p = player_;
  switch (scenario_) {
    case Scenario::kBasic: p.x = -384; p.y = 32; break;
    case Scenario::kDefendCenter: p.x = 0; p.y = 0; break;
    case Scenario::kDefendLine: p.x = -480; p.y = 288; break;
    case Scenario::kHealthGathering: p.x = 608; p.y = 608; break;
    case Scenario::kTakeCover: p.x = -416; p.y = 384; break;
  }
  p.angle_bam = 0;
  p.angle = 0.0;
  p.viewz = kViewHeight;
  // Inventory (2.x): Basic keeps the default pistol + 50 bullets; Defend the Center clears it and
  // gives the pistol (20) and 6 bullets; Defend the Line gives 20 more (its +1 per tic is a
  // script); Health Gathering and Take Cover clear it (no weapon). Take Cover's DamageFactor is 7.
  p.weapon.owned = scenario_ == Scenario::kBasic || scenario_ == Scenario::kDefendCenter ||
                   scenario_ == Scenario::kDefendLine;
  p.ammo = scenario_ == Scenario::kBasic ? 50 : scenario_ == Scenario::kDefendCenter ? 26
           : scenario_ == Scenario::kDefendLine ? 70 : 0;
  p.damage_factor = scenario_ == Scenario::kTakeCover ? 7.0 : 1.0;
  // sim 2 (issue 34): in ZDoom every actor spawns with reactiontime 8, the player too. It counts down
  // during the engine's start tics, so only a scenario whose first state comes before tic 8 (Take
  // Cover: the player is frozen for its first 7 control tics) sees it.
  p.reactiontime = sim_ >= 2 ? 8 : 0;
  // The weapon rises from the bottom: A_Raise once per tic from the first tic, ready after 16.
  p.weapon.state = kSPistolUp;
  p.weapon.tics = 1;
  p.weapon.sy = kWeaponBottom;
  last_ammo_ = p.ammo;

  open_scripts();
  // Section 1.1: the engine runs alone until the map tic reaches episode_start_time (0 counts as 1).
  const std::uint32_t start = std::max<std::uint32_t>(cfg_.start_time, 1);
  while (level_tic_ < start && !player_.dead && !exited_) run_tic(0);
}

double DoomGame::tic(std::uint32_t buttons) {
  if (finished()) return 0.0;
  const double before = acs_reward_;
  run_tic(buttons & cfg_.buttons);
  ++tics_;
  return (acs_reward_ - before) + cfg_.living_reward;
}

void DoomGame::run_tic(std::uint32_t buttons) {
  // P_Ticker: the player thinks, then every thing's thinker in slot order (things spawned during
  // this tic start thinking next tic), then the scripts; then the map time advances.
  const std::uint32_t first_new = next_serial_;
  player_think(buttons);
  if (!player_.dead) {
    // "No move key" means forwardmove == sidemove == 0: MOVE_LEFT with MOVE_RIGHT cancel to none.
    const bool move_keys = held(buttons, kMoveForward) || held(buttons, kMoveLeft) != held(buttons, kMoveRight);
    player_xy_movement(move_keys);
  }
  for (std::size_t i = 0; i < mobj_end_; ++i) {
    Mobj& m = mobjs_[i];
    if (m.active && m.serial < first_new) mobj_think(m);
  }
  run_scripts();
  ++level_tic_;
}

void DoomGame::player_think(std::uint32_t buttons) {
  Player& p = player_;
  if (p.dead) return;
  // G_BuildTiccmd: two-stage turning (slow for the first 5 tics of a hold), opposite keys cancel.
  const bool tl = held(buttons, kTurnLeft);
  const bool tr = held(buttons, kTurnRight);
  p.turnheld = (tl || tr) ? p.turnheld + 1 : 0;
  const int rate = p.turnheld < kSlowTurnTics ? kAngleTurnSlow : kAngleTurnNormal;
  int angleturn = 0;
  if (tr) angleturn -= rate;
  if (tl) angleturn += rate;
  const int forward = held(buttons, kMoveForward) ? kForwardMove : 0;
  int side = 0;
  if (held(buttons, kMoveRight)) side += kSideMove;
  if (held(buttons, kMoveLeft)) side -= kSideMove;
  // P_PlayerThink: a player whose reactiontime runs (sim 2) is frozen; else P_MovePlayer: turn, then
  // thrust along the facing and facing - 90 degrees.
  if (p.reactiontime > 0) {
    --p.reactiontime;
  } else {
    p.angle_bam += static_cast<std::uint32_t>(angleturn) << 16;
    p.angle = bam_to_rad(p.angle_bam);
    double c = 0.0;
    double s = 0.0;
    if (forward != 0) {
      bam_cos_sin(p.angle_bam, c, s);
      p.vx += forward * kMoveScale * c;
      p.vy += forward * kMoveScale * s;
    }
    if (side != 0) {
      bam_cos_sin(p.angle_bam - kAng90, c, s);
      p.vx += side * kMoveScale * c;
      p.vy += side * kMoveScale * s;
    }
  }
  // P_CalcHeight: the view bob.
  p.bob = std::min((p.vx * p.vx + p.vy * p.vy) / 4.0, kMaxBob);
  const double bob = p.bob / 2.0 * fine_sine((8192u / 20u) * level_tic_);
  p.viewz = std::min(p.z + kViewHeight + bob, map_.ceiling_z - 4.0);
  // P_PlayerInSpecialSector: Health Gathering's acid floor (special 83), 8 damage every 32 tics.
  if (scenario_ == Scenario::kHealthGathering && level_tic_ % 32 == 0) damage_player(8, nullptr);
  if (p.dead) return;
  if (p.weapon.owned) move_psprites(buttons);
  if (p.damagecount) --p.damagecount;
  if (p.bonuscount) --p.bonuscount;
}

bool DoomGame::weapon_ready() const { return player_.weapon.owned && player_.weapon.state == kSPistolReady; }

void DoomGame::move_psprites(std::uint32_t buttons) {
  // P_MovePsprites: the weapon layer, then the flash layer.
  PlayerWeapon& w = player_.weapon;
  if (w.tics != -1 && --w.tics == 0) set_weapon_state(kStates[w.state].next, buttons);
  if (w.flash_state != kSNull && --w.flash_tics == 0) set_flash_state(kStates[w.flash_state].next);
}

void DoomGame::set_weapon_state(StateId st, std::uint32_t buttons) {
  // P_SetPsprite: enter, act, chain 0-tic states (the next state is read after the action, which
  // may have switched the state).
  PlayerWeapon& w = player_.weapon;
  const bool attack = held(buttons, kAttack);
  do {
    const StateDef& d = kStates[st];
    w.state = st;
    w.tics = d.tics;
    switch (d.action) {
      case Action::kRaise:
        // A_Raise: up 6 per tic; at the top the ready state.
        w.sy -= kRaiseSpeed;
        if (w.sy <= kWeaponTop) {
          w.sy = kWeaponTop;
          set_weapon_state(kSPistolReady, buttons);
        }
        break;
      case Action::kWeaponReady:
        // A_WeaponReady: fire when ATTACK is held, else bob (sx, sy follow the player's bob).
        if (attack) {
          fire_weapon();
        } else {
          const std::uint32_t fine = (128u * level_tic_) & 8191u;
          w.sx = player_.bob * fine_cosine(fine);
          w.sy = kWeaponTop + player_.bob * fine_sine(fine & 4095u);
        }
        break;
      case Action::kFirePistol: fire_pistol(); break;
      case Action::kReFire:
        // A_ReFire: still held, fire again (inaccurately); else reset the refire count.
        if (attack && !player_.dead) {
          ++w.refire;
          fire_weapon();
        } else {
          w.refire = 0;
        }
        break;
      default: break;
    }
    st = kStates[w.state].next;
  } while (w.tics == 0);
}

void DoomGame::set_flash_state(StateId st) {
  PlayerWeapon& w = player_.weapon;
  do {
    if (st == kSNull) {
      w.flash_state = kSNull;
      w.flash_tics = 0;
      return;
    }
    const StateDef& d = kStates[st];
    w.flash_state = st;
    w.flash_tics = d.tics;
    if (d.action == Action::kLight1) extralight_ = 1;
    if (d.action == Action::kLight0) extralight_ = 0;
    st = d.next;
  } while (w.flash_tics == 0);
}

void DoomGame::fire_weapon() {
  // P_FireWeapon: needs a bullet; the attack state, and the noise alert (at the trigger pull).
  if (player_.ammo < 1) return;
  set_weapon_state(kSPistol1, 0);
  noise_alert();
}

void DoomGame::fire_pistol() {
  // A_FirePistol: one bullet, the flash, P_GunShot (accurate unless refiring).
  --player_.ammo;
  ++shots_fired_;
  set_flash_state(kSPistolFlash);
  gun_shot(player_.weapon.refire == 0);
}

void DoomGame::gun_shot(bool accurate) {
  // P_GunShot: damage 5 x (1..3); held refires spread by (P_Random - P_Random) << 18; P_LineAttack
  // hits the first monster box along the ray (vertical autoaim makes height irrelevant), else the
  // wall: blood 10 units before a monster hit, a puff 4 units before a wall.
  const int damage = 5 * (p_random() % 3 + 1);
  std::uint32_t angle = player_.angle_bam;
  if (!accurate) {
    const int r1 = p_random();
    const int r2 = p_random();
    angle += static_cast<std::uint32_t>((r1 - r2) * (1 << 18));
  }
  int hit = kHitWall;
  const double dist = trace(player_.x, player_.y, angle, 8192.0, nullptr, false, hit);
  double c = 0.0;
  double s = 0.0;
  bam_cos_sin(angle, c, s);
  const double shootz = player_.z + player_.height / 2 + 8;
  if (hit >= 0) {
    Mobj& target = mobjs_[static_cast<std::size_t>(hit)];
    spawn_blood(player_.x + c * (dist - 10), player_.y + s * (dist - 10), shootz, damage);
    damage_monster(target, damage, true, player_.x, player_.y, true, nullptr);
  } else if (dist < 8192.0) {
    spawn_puff(player_.x + c * (dist - 4), player_.y + s * (dist - 4), shootz);
  }
}

void DoomGame::damage_player(int damage, const Mobj* inflictor) {
  // P_DamageMobj on the player: skill 1 halves, DamageFactor multiplies; the kick (damage / 8 for
  // mass 100) away from the inflictor; damagecount for the red flash (capped at 100).
  Player& p = player_;
  if (p.dead) return;
  if (cfg_.doom_skill == 1) damage >>= 1;
  damage = static_cast<int>(damage * p.damage_factor);
  if (damage <= 0) return;
  if (inflictor != nullptr) {
    const std::uint32_t ang = point_to_angle(p.x - inflictor->x, p.y - inflictor->y);
    const double thrust = damage * 100.0 / (8.0 * 100.0);
    double c = 0.0;
    double s = 0.0;
    bam_cos_sin(ang, c, s);
    p.vx += thrust * c;
    p.vy += thrust * s;
  }
  p.health = std::max(0, p.health - damage);
  p.last_damage = damage;
  p.reactiontime = 0;  // P_DamageMobj: "we're awake now"
  p.damagecount = std::min(100, p.damagecount + damage);
  if (p.health <= 0) p.dead = true;
}

void DoomGame::on_monster_death(Mobj& m, bool by_player) {
  // The scenarios' death scripts: the corpse goes at once; Basic pays 106 and exits, the defend
  // scenarios pay 1 and respawn the slot 90 tics later (Defend the Line with 4 more HP).
  remove_mobj(m);
  if (by_player) ++kill_count_;
  switch (scenario_) {
    case Scenario::kBasic:
      acs_reward_ += 106.0;
      exited_ = true;
      break;
    case Scenario::kDefendCenter:
    case Scenario::kDefendLine:
      acs_reward_ += 1.0;
      if (m.script_slot >= 0) {
        SpawnSlot& sl = slots_[static_cast<std::size_t>(m.script_slot)];
        if (scenario_ == Scenario::kDefendLine) sl.hp += 4;
        sl.respawn_at = static_cast<std::int64_t>(level_tic_) + kRespawnDelay;
        sl.retrying = false;
      }
      break;
    default: break;
  }
}

void DoomGame::spawn_medikit() {
  // Health Gathering: x, y ~ U(1, 1215), retried until the medikit (radius 20) fits, z = 20.
  double x = 0.0;
  double y = 0.0;
  do {
    x = gen_.uniform(1.0, 1215.0);
    y = gen_.uniform(1.0, 1215.0);
  } while (box_hits_wall(x, y, 20.0));
  spawn_mobj(MobjKind::kMedikit, x, y, 20.0, 0);
}

void DoomGame::open_scripts() {
  switch (scenario_) {
    case Scenario::kBasic: {
      // One static Cacodemon at x = 0, y ~ U[-161, 224], facing west, health 1, Speed 0.
      const double y = gen_.uniform(-161.0, 224.0);
      spawn_monster(MobjKind::kCacodemon, 0.0, y, kAng180, 1, 0.0);
      break;
    }
    case Scenario::kDefendCenter: {
      // Five on r = 735 at ACS angles 0.0, 0.2, ..., marine / demon alternating, health 1. The
      // spawn's byte angle is (fixed angle + 128) & 255: the low byte of 0x3333 etc. happens to face
      // the centre.
      static constexpr std::uint32_t angles[5] = {0x0000, 0x3333, 0x6666, 0x9999, 0xCCCC};
      for (std::size_t i = 0; i < 5; ++i) {
        SpawnSlot& sl = slots_[i];
        sl.kind = i % 2 == 0 ? MobjKind::kMarine : MobjKind::kDemon;
        sl.hp = 1;
        sl.speed = kind_info(sl.kind).speed;
        sl.angle16 = angles[i];
        sl.respawn_at = static_cast<std::int64_t>(level_tic_);
      }
      slot_count_ = 5;
      respawn_slots();
      break;
    }
    case Scenario::kDefendLine: {
      // Stationary imps at (64, 90 / 200 / 400), walking demons at (64, 150 / 300 / 450), west, HP 1.
      static constexpr double imp_y[3] = {90, 200, 400};
      static constexpr double demon_y[3] = {150, 300, 450};
      for (std::size_t i = 0; i < 6; ++i) {
        SpawnSlot& sl = slots_[i];
        sl.kind = i < 3 ? MobjKind::kImp : MobjKind::kDemon;
        sl.x = 64;
        sl.y = i < 3 ? imp_y[i] : demon_y[i - 3];
        sl.hp = 1;
        sl.speed = i < 3 ? 0.0 : kind_info(MobjKind::kDemon).speed;
        sl.respawn_at = static_cast<std::int64_t>(level_tic_);
      }
      slot_count_ = 6;
      respawn_slots();
      break;
    }
    case Scenario::kHealthGathering:
      // 16 medikits at open, then one at once (and one every 30 tics, run_scripts).
      for (int i = 0; i < 17; ++i) spawn_medikit();
      break;
    case Scenario::kTakeCover:
      for (double y : {20.0, 278.0, 652.0}) {
        Mobj* m = spawn_monster(MobjKind::kImp, 64.0, y, kAng180, kind_info(MobjKind::kImp).spawnhealth, 0.0);
        if (m != nullptr) m->invulnerable = true;
      }
      break;
  }
}

void DoomGame::respawn_slots() {
  for (std::size_t i = 0; i < slot_count_; ++i) {
    SpawnSlot& sl = slots_[i];
    if (sl.respawn_at < 0 || static_cast<std::int64_t>(level_tic_) < sl.respawn_at) continue;
    double x = sl.x;
    double y = sl.y;
    std::uint32_t facing = kAng180;
    if (scenario_ == Scenario::kDefendCenter) {
      // A respawn draws a new ACS angle in [0, 1) (16-bit fixed) on its first attempt and keeps
      // it while the spot is blocked; facing = byte angle (fixed + 128) & 255.
      if (sl.respawn_at > 0 && !sl.retrying) sl.angle16 = static_cast<std::uint32_t>(gen_.integers(0, 65536));
      const double a = sl.angle16 * (2.0 * std::numbers::pi / 65536.0);
      x = kMonsterRing * std::cos(a);
      y = kMonsterRing * std::sin(a);
      facing = ((sl.angle16 + 128u) & 255u) << 24;
    }
    const double r = kind_info(sl.kind).radius;
    if (!spot_free(x, y, r)) {
      sl.retrying = true;
      sl.respawn_at = static_cast<std::int64_t>(level_tic_) + (scenario_ == Scenario::kDefendLine ? 2 : 1);
      continue;
    }
    Mobj* m = spawn_monster(sl.kind, x, y, facing, sl.hp, sl.speed);
    if (m == nullptr) continue;
    m->script_slot = static_cast<int>(i);
    sl.respawn_at = -1;
    sl.retrying = false;
  }
}

void DoomGame::run_scripts() {
  switch (scenario_) {
    case Scenario::kBasic:
      // The ammo-polling script: any decrease since the last tic costs 5.
      if (player_.ammo < last_ammo_) acs_reward_ -= 5.0;
      last_ammo_ = player_.ammo;
      break;
    case Scenario::kDefendCenter: respawn_slots(); break;
    case Scenario::kDefendLine:
      respawn_slots();
      // +1 bullet per tic, Clip's maxamount 200. sim 2: from map tic 1, as in real ViZDoom, whose first
      // frame shows 79 bullets (the ENTER script starts a tic after the map; sim 1 shows 80).
      if (sim_ >= 2 && level_tic_ == 0) break;
      player_.ammo = std::min(200, player_.ammo + 1);
      break;
    case Scenario::kHealthGathering:
      if (level_tic_ > 0 && level_tic_ % 30 == 0) spawn_medikit();
      break;
    case Scenario::kTakeCover:
      // Every 60 tics an imp at x = 64, y ~ U[20, 652], unless the spot is taken (|dy| < 40).
      if (level_tic_ > 0 && level_tic_ % 60 == 0) {
        const double y = gen_.uniform(20.0, 652.0);
        if (spot_free(64.0, y, kind_info(MobjKind::kImp).radius)) {
          Mobj* m = spawn_monster(MobjKind::kImp, 64.0, y, kAng180, kind_info(MobjKind::kImp).spawnhealth, 0.0);
          if (m != nullptr) m->invulnerable = true;
        }
      }
      break;
  }
}

void DoomGame::scene(DoomScene& out) const {
  const Player& p = player_;
  out.map = &map_;
  out.view_x = p.x;
  out.view_y = p.y;
  out.view_z = p.viewz;
  out.view_angle = p.angle;
  out.level_tic = level_tic_;
  out.extralight = extralight_;
  // ST_doPaletteStuff: red for damage, else gold for a pickup.
  if (p.damagecount > 0) {
    // ST_doPaletteStuff: STARTREDPALS + min((damagecount + 7) >> 3, NUMREDPALS - 1), i.e. 2..8 for
    // any hit (palette 1 is never chosen by vanilla's formula).
    out.palette = 1 + std::min((p.damagecount + 7) >> 3, 7);
  } else if (p.bonuscount > 0) {
    // STARTBONUSPALS + min((bonuscount + 7) >> 3, NUMBONUSPALS - 1): 10..12.
    out.palette = 9 + std::min((p.bonuscount + 7) >> 3, 3);
  } else {
    out.palette = 0;
  }
  out.things.clear();
  for (std::size_t i = 0; i < mobj_end_; ++i) {
    const Mobj& m = mobjs_[i];
    if (!m.active) continue;
    const StateDef& d = kStates[m.state];
    SceneThing t;
    t.x = m.x;
    t.y = m.y;
    t.z = m.z;
    t.angle = m.angle;
    t.sprite = d.sprite;
    t.frame = d.frame;
    t.fullbright = d.bright;
    out.things.push_back(t);
  }
  const PlayerWeapon& w = p.weapon;
  out.weapon.visible = cfg_.render_weapon && w.owned && !p.dead;
  out.weapon.frame = kStates[w.state].frame;
  out.weapon.flash = w.flash_state == kSPistolFlash;
  out.weapon.sx = w.sx;
  out.weapon.sy = w.sy;
  out.hud.visible = cfg_.render_hud;
  out.hud.ammo = p.ammo;
  out.hud.health = std::max(0, p.health);
  out.hud.armor = 0;
  for (bool& a : out.hud.arms) a = false;
  out.hud.arms[0] = w.owned;  // weapon 2, the pistol
  out.hud.face_pain = (100 - std::clamp(p.health, 0, 100)) * 5 / 101;  // ST_calcPainOffset
  out.hud.face_look = 1;
  out.hud.face_ouch = p.damagecount > 0 && p.last_damage > 20;  // ST_MUCHPAIN
}

}  // namespace tpg::vizdoom
