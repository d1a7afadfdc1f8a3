// The game simulation's rules against vizdoom-scenarios.md sections 1.1-1.4 and 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <vector>

#include "tpg/envs/vizdoom/game.hpp"
#include "tpg/envs/vizdoom/game_states.hpp"

namespace tpg::vizdoom {

// Stages fights in a game: empties the room of monsters, places things, throws fireballs and deals
// hits as the game's own actions do (a friend of DoomGame).
struct DoomGameTestAccess {
  static void clear_monsters(DoomGame& g) {
    for (Mobj& m : g.mobjs_) m.active = false;
    for (auto& sl : g.slots_) sl.respawn_at = -1;
  }
  static Mobj& spawn(DoomGame& g, MobjKind kind, double x, double y, int hp, double speed) {
    Mobj* m = g.spawn_monster(kind, x, y, kAng180, hp, speed);
    EXPECT_NE(m, nullptr);
    return *m;
  }
  static void throw_fireball(DoomGame& g, Mobj& imp) { g.spawn_missile(imp); }
  static void hit(DoomGame& g, Mobj& target, int damage, Mobj* source, bool by_player) {
    const double x = by_player ? g.player_.x : source->x;
    const double y = by_player ? g.player_.y : source->y;
    g.damage_monster(target, damage, true, x, y, by_player, source);
  }
};

namespace {

constexpr std::uint32_t kA = button_bit(kAttack);
constexpr std::uint32_t kL = button_bit(kMoveLeft);
constexpr std::uint32_t kR = button_bit(kMoveRight);
constexpr std::uint32_t kF = button_bit(kMoveForward);
constexpr std::uint32_t kTL = button_bit(kTurnLeft);
constexpr std::uint32_t kTR = button_bit(kTurnRight);

bool is_monster(MobjKind k) {
  return k == MobjKind::kCacodemon || k == MobjKind::kImp || k == MobjKind::kDemon || k == MobjKind::kMarine;
}

int count_kind(const DoomGame& g, MobjKind k) {
  int n = 0;
  for (const Mobj& m : g.mobjs()) n += m.active && m.kind == k;
  return n;
}

double deg(std::uint32_t bam) { return bam * (360.0 / 4294967296.0); }

// Turn toward the nearest monster, fire when within 2 degrees of it (a test policy).
std::uint32_t aim_and_fire(const DoomGame& g) {
  const Player& p = g.player();
  const Mobj* best = nullptr;
  double best_d = 1e30;
  for (const Mobj& m : g.mobjs()) {
    if (!m.active || !is_monster(m.kind)) continue;
    const double d = std::hypot(m.x - p.x, m.y - p.y);
    if (d < best_d) {
      best_d = d;
      best = &m;
    }
  }
  if (best == nullptr) return 0;
  const auto diff = static_cast<std::int32_t>(point_to_angle(best->x - p.x, best->y - p.y) - p.angle_bam);
  const double dd = diff * (360.0 / 4294967296.0);
  if (std::fabs(dd) < 2.0) return kA;
  return dd > 0 ? kTL : kTR;
}

// Basic with a seed whose Cacodemon is (aligned = true) or is not in line with the start.
std::uint64_t basic_seed(bool aligned) {
  for (std::uint64_t s = 0;; ++s) {
    DoomGame g(Scenario::kBasic);
    g.new_episode(s);
    const double dy = std::fabs(g.mobjs()[0].y - g.player().y);
    if (aligned ? dy < 25 : dy > 90) return s;  // refires spread +-5.6 degrees: +-38 units at 384
  }
}

TEST(VizdoomRules, StartTimesAndTimeouts) {
  const std::uint32_t start[] = {14, 10, 10, 1, 1};
  const std::uint32_t cap[] = {300, 2100, 2100, 2100, 2100};
  for (std::size_t i = 0; i < kScenarioCount; ++i) {
    DoomGame g(static_cast<Scenario>(i));
    g.new_episode(7);
    EXPECT_EQ(g.level_tic(), start[i]) << i;
    EXPECT_EQ(g.tics(), 0u);
    EXPECT_EQ(g.timeout(), cap[i]) << i;
    EXPECT_FALSE(g.finished());
  }
  DoomGame g(Scenario::kDefendLine, GameOptions{37});
  g.new_episode(1);
  int n = 0;
  while (!g.finished()) {
    g.tic(0);
    ++n;
  }
  EXPECT_EQ(n, 37);
  EXPECT_TRUE(g.timed_out());
  EXPECT_EQ(g.tic(0), 0.0);  // finished: nothing happens
  EXPECT_EQ(g.tics(), 37u);
}

TEST(VizdoomRules, BasicIdleIsMinus300) {
  DoomGame g(Scenario::kBasic);
  g.new_episode(3);
  EXPECT_EQ(g.ammo(), 50);
  double total = 0;
  while (!g.finished()) {
    const double r = g.tic(0);
    EXPECT_EQ(r, -1.0);
    total += r;
  }
  EXPECT_EQ(total, -300.0);
  EXPECT_EQ(g.tics(), 300u);
  EXPECT_TRUE(g.timed_out());
  EXPECT_FALSE(g.player_dead());
}

TEST(VizdoomRules, BasicEveryShotCostsFive) {
  DoomGame g(Scenario::kBasic);
  g.new_episode(basic_seed(false));
  double total = 0;
  int shots = 0;
  while (!g.finished()) {
    const int ammo = g.ammo();
    const double r = g.tic(kA);
    total += r;
    if (g.ammo() < ammo) {
      EXPECT_EQ(g.ammo(), ammo - 1);
      EXPECT_EQ(r, -6.0);
      ++shots;
    } else {
      EXPECT_EQ(r, -1.0);
    }
  }
  // Map tics 19, 33, ... up to 313 (the last of the 300 tics from 14): 22 shots, none hits.
  EXPECT_EQ(shots, 22);
  EXPECT_EQ(g.ammo(), 50 - 22);
  EXPECT_EQ(total, -300.0 - 5.0 * 22);
  EXPECT_EQ(g.kill_count(), 0);
}

TEST(VizdoomRules, BasicKillPays106AndExits) {
  DoomGame g(Scenario::kBasic);
  g.new_episode(basic_seed(true));
  double total = 0;
  std::vector<double> rewards;
  while (!g.finished()) rewards.push_back(g.tic(kA));
  for (double r : rewards) total += r;
  // The weapon is ready on map tic 15 (control tic 2), the shot lands 4 tics later: control tic 6.
  ASSERT_EQ(rewards.size(), 6u);
  EXPECT_EQ(rewards.back(), -1.0 - 5.0 + 106.0);
  EXPECT_EQ(total, 95.0);
  EXPECT_TRUE(g.map_exited());
  EXPECT_TRUE(g.finished());
  EXPECT_FALSE(g.timed_out());
  EXPECT_EQ(g.kill_count(), 1);
  EXPECT_EQ(count_kind(g, MobjKind::kCacodemon), 0);
}

TEST(VizdoomRules, BasicCacodemonSpawnRange) {
  double lo = 1e9;
  double hi = -1e9;
  std::set<double> ys;
  for (std::uint64_t s = 0; s < 300; ++s) {
    DoomGame g(Scenario::kBasic);
    g.new_episode(s);
    const Mobj& c = g.mobjs()[0];
    ASSERT_TRUE(c.active);
    ASSERT_EQ(c.kind, MobjKind::kCacodemon);
    EXPECT_EQ(c.x, 0.0);
    EXPECT_EQ(c.health, 1);
    lo = std::min(lo, c.y);
    hi = std::max(hi, c.y);
    ys.insert(c.y);
  }
  EXPECT_GE(lo, -161.0);
  EXPECT_LE(hi, 224.0);
  EXPECT_LT(lo, -140.0);
  EXPECT_GT(hi, 200.0);
  EXPECT_EQ(ys.size(), 300u);  // continuous
}

TEST(VizdoomRules, PistolTiming) {
  DoomGame g(Scenario::kDefendCenter);
  g.new_episode(5);
  EXPECT_EQ(g.ammo(), 26);
  // Raised from y = 128 at 6 per tic: not ready after the 10 start tics.
  EXPECT_FALSE(g.weapon_ready());
  std::vector<std::uint32_t> shots;
  std::uint32_t ready_at = 0;
  for (int i = 0; i < 40; ++i) {
    const int before = g.shots_fired();
    const std::uint32_t lt = g.level_tic();
    g.tic(kA);
    if (ready_at == 0 && g.player().weapon.state != kSPistolUp) ready_at = lt;
    if (g.shots_fired() > before) shots.push_back(lt);
  }
  EXPECT_EQ(ready_at, 15u);  // the 16th tic of the map
  ASSERT_GE(shots.size(), 3u);
  EXPECT_EQ(shots[0], ready_at + 4);
  EXPECT_EQ(shots[1] - shots[0], 14u);
  EXPECT_EQ(shots[2] - shots[1], 14u);
  EXPECT_EQ(g.ammo(), 26 - static_cast<int>(shots.size()));

  // One press: the shot 4 tics later, ready again 19 tics after the press.
  DoomGame h(Scenario::kDefendCenter);
  h.new_episode(5);
  while (!h.weapon_ready()) h.tic(0);
  const std::uint32_t press = h.level_tic();
  h.tic(kA);
  std::uint32_t shot = 0;
  while (!h.weapon_ready()) {
    const int before = h.shots_fired();
    const std::uint32_t lt = h.level_tic();
    h.tic(0);
    if (h.shots_fired() > before) shot = lt;
  }
  EXPECT_EQ(shot, press + 4);
  EXPECT_EQ(h.level_tic() - 1, press + 19);
}

TEST(VizdoomRules, PistolDamageIs5Or10Or15) {
  // The blood's first frame tells the damage (P_SpawnBlood): C for 15, B for 9..12, A for < 9.
  std::map<int, int> frames;
  for (std::uint64_t s = 0; s < 400 && frames.size() < 3; ++s) {
    DoomGame g(Scenario::kBasic);
    g.new_episode(s);
    if (std::fabs(g.mobjs()[0].y - g.player().y) > 25) continue;
    while (!g.finished()) g.tic(kA);  // the first, accurate shot kills
    ASSERT_TRUE(g.map_exited());
    for (const Mobj& m : g.mobjs()) {
      if (m.active && m.kind == MobjKind::kBlood) ++frames[kStates[m.state].frame];
    }
  }
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_GT(frames[0], 0);  // 5
  EXPECT_GT(frames[1], 0);  // 10
  EXPECT_GT(frames[2], 0);  // 15
}

TEST(VizdoomRules, ShotWithoutHitLeavesPuffAndFlash) {
  DoomGame g(Scenario::kBasic);
  g.new_episode(basic_seed(false));
  while (g.shots_fired() == 0) g.tic(kA);
  DoomScene sc;
  g.scene(sc);
  EXPECT_EQ(sc.extralight, 1);
  EXPECT_TRUE(sc.weapon.flash);
  EXPECT_EQ(sc.weapon.frame, 1);  // PISG B
  bool puff = false;
  for (const SceneThing& t : sc.things) {
    if (t.sprite == SpriteId::kPuff) {
      puff = true;
      EXPECT_NEAR(t.x, 60.0, 1e-9);  // 4 units before the east wall (x = 64)
    }
  }
  EXPECT_TRUE(puff);
  // PISF A lasts 7 tics from the shot, counted down once already on the shot's tic (the flash
  // layer follows the weapon layer in P_MovePsprites): lit in 6 rendered frames in all.
  int lit = 1;
  for (int i = 0; i < 10; ++i) {
    g.tic(0);
    g.scene(sc);
    EXPECT_EQ(sc.extralight == 1, sc.weapon.flash);
    lit += sc.extralight;
  }
  EXPECT_EQ(lit, 6);
  EXPECT_EQ(sc.extralight, 0);
  EXPECT_FALSE(sc.weapon.flash);
}

TEST(VizdoomRules, TurningRates) {
  DoomGame g(Scenario::kDefendCenter);
  g.new_episode(1);
  std::uint32_t a = g.player().angle_bam;
  for (int i = 1; i <= 12; ++i) {
    g.tic(kTL);
    const std::uint32_t d = g.player().angle_bam - a;
    a = g.player().angle_bam;
    EXPECT_EQ(deg(d), i <= 5 ? 1.7578125 : 3.515625) << i;
  }
  g.tic(0);  // release resets turnheld
  a = g.player().angle_bam;
  g.tic(kTR);
  EXPECT_EQ(deg(a - g.player().angle_bam), 1.7578125);  // clockwise, slow again
  EXPECT_NEAR(g.player().angle, bam_to_rad(g.player().angle_bam), 1e-12);
  // Opposite keys cancel.
  a = g.player().angle_bam;
  g.tic(kTL | kTR);
  EXPECT_EQ(g.player().angle_bam, a);
  // A full circle of holding takes about 105 tics.
  DoomGame h(Scenario::kDefendCenter);
  h.new_episode(1);
  double turned = 0;
  int n = 0;
  for (std::uint32_t prev = 0; turned < 360.0; ++n) {
    h.tic(kTL);
    turned += deg(h.player().angle_bam - prev);
    prev = h.player().angle_bam;
  }
  EXPECT_EQ(n, 105);  // 5 x 1.76 + 100 x 3.52 = 360.35 degrees
}

// Issue 34: in ZDoom every actor spawns with reactiontime 8, the player too, and P_PlayerThink does not
// move or turn a player while it counts down (real ViZDoom: the Take Cover player is frozen for its
// first 7 control tics; held MOVE_RIGHT lives 173.4 tics on seeds 0..999 there, 165.1 without the
// freeze). The other scenarios' first state comes after tic 8, so the freeze has run out there.
// Damage clears it. Sim 1 (the committed study's simulator) has no freeze.
TEST(VizdoomRules, TakeCoverPlayerIsFrozenForSevenTics) {
  DoomGame g(Scenario::kTakeCover);
  g.new_episode(2);
  const double y0 = g.player().y;
  for (int i = 1; i <= 7; ++i) {
    g.tic(kR);
    EXPECT_EQ(g.player().y, y0) << "tic " << i;
    EXPECT_EQ(g.player().reactiontime, 7 - i) << "tic " << i;
  }
  g.tic(kR);
  EXPECT_LT(g.player().y, y0) << "moves from tic 8";
  vizdoom::GameOptions sim1;
  sim1.sim = 1;
  DoomGame old(Scenario::kTakeCover, sim1);
  old.new_episode(2);
  old.tic(kR);
  EXPECT_LT(old.player().y, y0) << "sim 1 moves from tic 1";
  for (const Scenario s : {Scenario::kBasic, Scenario::kDefendCenter, Scenario::kDefendLine, Scenario::kHealthGathering}) {
    DoomGame other(s);
    other.new_episode(2);
    EXPECT_EQ(other.player().reactiontime, 0) << vizdoom::scenario_config(s).id;
  }
}

TEST(VizdoomRules, StrafeDistancesAndTopSpeeds) {
  // Take Cover's long strafing line (y in [16, 752], from 384), from the first tic: sim 1, without the
  // start freeze of sim 2 (VizdoomRules.TakeCoverPlayerIsFrozenForSevenTics).
  vizdoom::GameOptions sim1;
  sim1.sim = 1;
  DoomGame g(Scenario::kTakeCover, sim1);
  g.new_episode(2);
  const double y0 = g.player().y;
  const std::map<int, double> table{{4, 6.8}, {8, 21.9}, {12, 42.4}, {16, 66.7}, {20, 93.5}, {30, 166.7}, {40, 244}};
  for (int i = 1; i <= 40; ++i) {
    g.tic(kL);
    if (table.count(i)) {
      EXPECT_NEAR(g.player().y - y0, table.at(i), i == 40 ? 0.2 : 0.1) << i;  // the table rounds 244.2
    }
  }
  EXPECT_EQ(g.player().x, -416.0);  // strafing at angle 0 moves along y only
  // Coasting after the release at (nearly) full speed: about 77 units over about 49 tics. Basic's
  // room: from the south wall, 50 tics of strafing left, then nothing.
  DoomGame c(Scenario::kBasic);
  c.new_episode(2);
  for (int i = 0; i < 60; ++i) c.tic(kR);
  ASSERT_NEAR(c.player().y, -176.0, 1e-6);
  for (int i = 0; i < 50; ++i) c.tic(kL);
  const double yr = c.player().y;
  int coast = 0;
  while (c.player().vy != 0.0) {
    c.tic(0);
    ++coast;
  }
  EXPECT_NEAR(c.player().y - yr, 77.0, 1.0);
  EXPECT_NEAR(coast, 49, 1);
  // Both strafe keys cancel: the same as holding no key (no thrust, and the stop rule applies).
  for (int i = 0; i < 10; ++i) c.tic(kR);
  DoomGame none = c;
  for (int i = 0; i < 60; ++i) {
    c.tic(kL | kR);
    none.tic(0);
    ASSERT_EQ(c.player().y, none.player().y) << i;
  }
  EXPECT_EQ(c.player().vy, 0.0);
  // Top speeds: the per-tic step after n tics is v_max (1 - 0.90625^n), v_max = thrust / (1 - 0.90625):
  // 8.333 forward, 8.0 strafing.
  DoomGame f(Scenario::kHealthGathering);
  f.new_episode(2);
  double x = f.player().x;
  double step = 0;
  for (int i = 0; i < 45; ++i) {
    f.tic(kF);
    step = f.player().x - x;
    x = f.player().x;
  }
  EXPECT_NEAR(step, 0.78125 / 0.09375 * (1 - std::pow(0.90625, 45)), 1e-9);
  EXPECT_NEAR(0.78125 / 0.09375, 8.333, 0.001);
  DoomGame t(Scenario::kTakeCover, sim1);
  t.new_episode(2);
  double y = t.player().y;
  for (int i = 0; i < 45; ++i) {
    t.tic(kR);
    step = y - t.player().y;
    y = t.player().y;
  }
  EXPECT_NEAR(step, 8.0 * (1 - std::pow(0.90625, 45)), 1e-9);
}

TEST(VizdoomRules, WallsStopAndSlide) {
  DoomGame g(Scenario::kBasic);
  g.new_episode(1);
  for (int i = 0; i < 80; ++i) g.tic(kL);
  EXPECT_NEAR(g.player().y, 240.0, 1e-6);  // north wall 256 - radius 16
  EXPECT_EQ(g.player().vy, 0.0);
  for (int i = 0; i < 120; ++i) g.tic(kR);
  EXPECT_NEAR(g.player().y, -176.0, 1e-6);
  // Health Gathering: walking diagonally into a wall slides along it.
  DoomGame h(Scenario::kHealthGathering);
  h.new_episode(1);
  for (int i = 0; i < 8; ++i) h.tic(kTL);  // about 17.6 degrees left of east
  for (int i = 0; i < 100; ++i) h.tic(kF);
  EXPECT_NEAR(h.player().x, 1200.0, 1e-6);
  EXPECT_GT(h.player().y, 608.0 + 150.0);
}

TEST(VizdoomRules, HealthGatheringAcid) {
  DoomGame g(Scenario::kHealthGathering);
  g.new_episode(4);
  EXPECT_EQ(g.health(), 92);  // hit at map tic 0, before the first state
  EXPECT_FALSE(g.player().weapon.owned);
  double total = 0;
  int hits = 1;
  while (!g.finished()) {
    const std::uint32_t lt = g.level_tic();
    const int h = g.health();
    total += g.tic(0);
    if (lt % 32 == 0) {
      EXPECT_EQ(g.health(), std::max(0, h - 8)) << lt;
      ++hits;
    } else {
      EXPECT_EQ(g.health(), h) << lt;
    }
  }
  EXPECT_TRUE(g.player_dead());
  EXPECT_EQ(hits, 13);
  EXPECT_GE(g.tics(), 384u);
  EXPECT_LE(g.tics(), 416u);
  EXPECT_EQ(total, static_cast<double>(g.tics()));  // +1 per tic; the env adds -100 for the death
  DoomScene sc;
  g.scene(sc);
  EXPECT_FALSE(sc.hud.visible);
  EXPECT_FALSE(sc.weapon.visible);
}

TEST(VizdoomRules, MedikitCadence) {
  DoomGame g(Scenario::kHealthGathering);
  g.new_episode(6);
  // 16 at open, one at once (map tic 0), one more every 30 map tics.
  for (int i = 0; i < 200; ++i) {
    EXPECT_EQ(count_kind(g, MobjKind::kMedikit), 17 + static_cast<int>((g.level_tic() - 1) / 30)) << g.level_tic();
    g.tic(0);  // standing still picks nothing up
  }
  for (const Mobj& m : g.mobjs()) {
    if (!m.active) continue;
    EXPECT_GE(m.x, 20.0);
    EXPECT_LE(m.x, 1196.0);
    EXPECT_GE(m.y, 20.0);
    EXPECT_LE(m.y, 1196.0);
  }
  // Fresh ones fall from z = 20 to the floor.
  DoomGame f(Scenario::kHealthGathering);
  f.new_episode(6);
  while (f.level_tic() % 30 != 0) f.tic(0);
  f.tic(0);
  const Mobj* fresh = nullptr;
  for (const Mobj& m : f.mobjs()) {
    if (m.active && (fresh == nullptr || m.serial > fresh->serial)) fresh = &m;
  }
  ASSERT_NE(fresh, nullptr);
  EXPECT_EQ(fresh->z, 20.0);
  for (int i = 0; i < 10; ++i) f.tic(0);
  EXPECT_EQ(fresh->z, 0.0);
}

// A Health Gathering seed with `n` medikits straight east of the start within x in (lo, hi).
std::uint64_t medikits_east(int n, double lo, double hi) {
  for (std::uint64_t s = 0;; ++s) {
    DoomGame g(Scenario::kHealthGathering);
    g.new_episode(s);
    int k = 0;
    for (const Mobj& m : g.mobjs()) k += m.active && std::fabs(m.y - 608) < 30 && m.x > lo && m.x < hi;
    if (k >= n) return s;
  }
}

TEST(VizdoomRules, MedikitPickup) {
  // +25 when hurt enough.
  DoomGame g(Scenario::kHealthGathering);
  g.new_episode(medikits_east(1, 700, 1150));
  while (g.health() > 68) g.tic(0);
  int gained = 0;
  for (int i = 0; i < 80 && gained == 0; ++i) {
    const int h = g.health();
    const int kits = count_kind(g, MobjKind::kMedikit);
    const std::uint32_t lt = g.level_tic();
    g.tic(kF);
    if (g.health() > h) {
      gained = g.health() - h;
      EXPECT_NE(lt % 32, 0u);
      EXPECT_EQ(count_kind(g, MobjKind::kMedikit), kits - 1 + (lt % 30 == 0 ? 1 : 0));
    }
  }
  EXPECT_EQ(gained, 25);
  EXPECT_EQ(g.shaping_reward(), 100.0);
  EXPECT_GT(g.player().bonuscount, 0);
  DoomScene sc;
  g.scene(sc);
  if (g.player().damagecount == 0) {  // gold flash: ST_doPaletteStuff, 9 + min((bonuscount + 7) >> 3, 3)
    EXPECT_EQ(sc.palette, 9 + std::min((g.player().bonuscount + 7) >> 3, 3));
  }

  // Capped at 100, and at 100 a medikit stays where it is.
  DoomGame c(Scenario::kHealthGathering);
  c.new_episode(medikits_east(2, 640, 790));
  int pickups = 0;
  while (c.level_tic() < 32) {
    const int h = c.health();
    const int before = count_kind(c, MobjKind::kMedikit);
    c.tic(kF);
    if (c.health() > h) {
      ++pickups;
      EXPECT_EQ(c.health(), 100);  // 92 + 25 capped
    }
    if (c.health() == h && h == 100) {
      EXPECT_GE(count_kind(c, MobjKind::kMedikit), before);
    }
  }
  EXPECT_EQ(pickups, 1);
  EXPECT_EQ(c.health(), 100);
  int left = 0;
  for (const Mobj& m : c.mobjs()) left += m.active && std::fabs(m.y - 608) < 30 && m.x > 640 && m.x < 790;
  EXPECT_GE(left, 1);
}

TEST(VizdoomRules, TakeCoverSpawnsAndDamageFactor) {
  int accepted = 0;
  int rejected = 0;
  std::set<int> hits;
  for (std::uint64_t s = 0; s < 30; ++s) {
    DoomGame g(Scenario::kTakeCover);
    g.new_episode(s);
    EXPECT_EQ(count_kind(g, MobjKind::kImp), 3);
    std::set<double> ys;
    for (const Mobj& m : g.mobjs()) {
      if (m.active && m.kind == MobjKind::kImp) ys.insert(m.y);
    }
    EXPECT_EQ(ys, (std::set<double>{20, 278, 652}));
    while (!g.finished()) {
      const int before = count_kind(g, MobjKind::kImp);
      const std::uint32_t lt = g.level_tic();
      const int h = g.health();
      g.tic(0);
      const int after = count_kind(g, MobjKind::kImp);
      if (lt % 60 == 0) {
        EXPECT_LE(after - before, 1);
        (after > before ? accepted : rejected) += 1;
      } else {
        EXPECT_EQ(after, before) << lt;
      }
      if (g.health() < h && g.health() > 0) hits.insert(h - g.health());
    }
    std::vector<double> imp_y;
    for (const Mobj& m : g.mobjs()) {
      if (!m.active || m.kind != MobjKind::kImp) continue;
      EXPECT_EQ(m.x, 64.0);
      EXPECT_GE(m.y, 20.0);
      EXPECT_LE(m.y, 652.0);
      imp_y.push_back(m.y);
    }
    for (std::size_t i = 0; i < imp_y.size(); ++i)
      for (std::size_t j = i + 1; j < imp_y.size(); ++j) EXPECT_GE(std::fabs(imp_y[i] - imp_y[j]), 40.0);
  }
  EXPECT_GT(accepted, 0);
  EXPECT_GT(rejected, 0);
  ASSERT_FALSE(hits.empty());
  for (int d : hits) {
    EXPECT_EQ(d % 21, 0) << d;  // 7 x 3 x (1..8)
    EXPECT_GE(d, 21);
    EXPECT_LE(d, 168);
  }
}

TEST(VizdoomRules, TakeCoverImpsAreInvulnerableAndThrowFireballs) {
  DoomGame g(Scenario::kTakeCover);
  g.new_episode(11);
  int balls = 0;
  DoomScene sc;
  for (int i = 0; i < 150 && !g.finished(); ++i) {
    g.tic(0);
    g.scene(sc);
    for (const SceneThing& t : sc.things) {
      if (t.sprite == SpriteId::kImpBall) {
        ++balls;
        EXPECT_LE(t.frame, 4);
        EXPECT_TRUE(t.fullbright);
      } else {
        EXPECT_EQ(t.sprite, SpriteId::kImp);
        EXPECT_LE(t.frame, 7);
      }
    }
  }
  EXPECT_GT(balls, 0);
  for (const Mobj& m : g.mobjs()) {
    if (m.active && m.kind == MobjKind::kImp) {
      EXPECT_TRUE(m.invulnerable);
    }
    if (m.active && m.kind == MobjKind::kImpBall && m.missile) {
      EXPECT_NEAR(std::hypot(m.vx, m.vy), 10.0, 1e-9);
      EXPECT_EQ(m.z, 32.0);
    }
  }
}

TEST(VizdoomRules, DefendTheCenterSpawnsAndRespawns) {
  DoomGame g(Scenario::kDefendCenter);
  g.new_episode(9);
  const MobjKind kinds[5] = {MobjKind::kMarine, MobjKind::kDemon, MobjKind::kMarine, MobjKind::kDemon,
                             MobjKind::kMarine};
  for (int i = 0; i < 5; ++i) {
    const Mobj& m = g.mobjs()[static_cast<std::size_t>(i)];
    ASSERT_TRUE(m.active);
    EXPECT_EQ(m.kind, kinds[i]);
    EXPECT_EQ(m.health, 1);
    EXPECT_EQ(m.script_slot, i);
    // At 0, 72, ... degrees on r = 735 (they have walked a few steps since waking at map tic 7 or 9).
    EXPECT_NEAR(std::atan2(m.y, m.x) * 180 / std::numbers::pi, std::remainder(72.0 * i, 360.0), 2.0);
    EXPECT_NEAR(std::hypot(m.x, m.y), 735.0, 25.0);
    EXPECT_TRUE(m.has_target);  // they face the centre, so the first A_Look sees the player
  }
  // Kill the marine straight ahead, then wait for the respawn.
  std::int64_t kill_tic = -1;
  double reward = 0;
  while (kill_tic < 0) {
    const std::uint32_t lt = g.level_tic();
    const double r = g.tic(kA);
    if (g.kill_count() == 1) {
      kill_tic = lt;
      reward = r;
    }
  }
  EXPECT_EQ(reward, 1.0);
  EXPECT_EQ(g.acs_reward(), 1.0);
  EXPECT_FALSE(g.mobjs()[0].active);  // the corpse is removed at once
  while (g.level_tic() < kill_tic + 90) {
    g.tic(0);
    EXPECT_EQ(count_kind(g, MobjKind::kMarine), 2);
  }
  g.tic(0);
  EXPECT_EQ(count_kind(g, MobjKind::kMarine), 3);
  const Mobj* fresh = nullptr;
  for (const Mobj& m : g.mobjs()) {
    if (m.active && (fresh == nullptr || m.serial > fresh->serial)) fresh = &m;
  }
  ASSERT_NE(fresh, nullptr);
  EXPECT_EQ(fresh->kind, MobjKind::kMarine);
  EXPECT_EQ(fresh->script_slot, 0);
  EXPECT_NEAR(std::hypot(fresh->x, fresh->y), 735.0, 1e-9);
  EXPECT_GT(std::hypot(fresh->x - 735.0, fresh->y), 1.0);  // a new random angle
  EXPECT_EQ(fresh->angle_bam & 0xFFFFFFu, 0u);           // facing a byte angle, (fixed + 128) & 255
  // New angles differ between seeds.
  std::set<long> angles;
  for (std::uint64_t s = 0; s < 5; ++s) {
    DoomGame h(Scenario::kDefendCenter);
    h.new_episode(s);
    while (h.kill_count() == 0) h.tic(kA);
    while (count_kind(h, MobjKind::kMarine) < 3 && !h.finished()) h.tic(0);
    for (const Mobj& m : h.mobjs()) {
      if (m.active && m.script_slot == 0) angles.insert(std::lround(std::atan2(m.y, m.x) * 1000));
    }
  }
  EXPECT_EQ(angles.size(), 5u);
}

TEST(VizdoomRules, DefendTheLineRespawnsWithMoreHealth) {
  DoomGame g(Scenario::kDefendLine);
  g.new_episode(12);
  // 50 + 20, then +1 per tic from map tic 1: real ViZDoom's first frame shows 79 (issue 34); sim 1,
  // the committed study's simulator, counted from map tic 0 (80).
  EXPECT_EQ(g.ammo(), 79);
  vizdoom::GameOptions sim1;
  sim1.sim = 1;
  DoomGame old(Scenario::kDefendLine, sim1);
  old.new_episode(12);
  EXPECT_EQ(old.ammo(), 80);
  const double slot_y[6] = {90, 200, 400, 150, 300, 450};
  std::map<int, std::vector<int>> spawn_hp;
  std::map<int, std::uint32_t> dead_since;
  std::map<int, std::uint32_t> serial_of;
  int delays_exact = 0;
  for (const Mobj& m : g.mobjs()) {
    if (!m.active) continue;
    spawn_hp[m.script_slot].push_back(m.health);
    serial_of[m.script_slot] = m.serial;
    EXPECT_EQ(m.speed, m.kind == MobjKind::kImp ? 0.0 : 10.0);
  }
  EXPECT_EQ(spawn_hp.size(), 6u);
  while (!g.finished()) {
    const std::uint32_t lt = g.level_tic();
    const int ammo = g.ammo();
    const int kills = g.kill_count();
    const double r = g.tic(aim_and_fire(g));
    EXPECT_EQ(r, std::floor(r));  // +1 per kill (a demon killed by a fireball pays too)
    EXPECT_GE(r, static_cast<double>(g.kill_count() - kills));
    if (g.shots_fired() == 0) {
      EXPECT_EQ(g.ammo(), std::min(200, ammo + 1));
    }
    std::set<int> alive;
    for (const Mobj& m : g.mobjs()) {
      if (!m.active || m.script_slot < 0) continue;
      alive.insert(m.script_slot);
      if (m.serial != serial_of[m.script_slot]) {  // a respawn
        serial_of[m.script_slot] = m.serial;
        spawn_hp[m.script_slot].push_back(m.health);
        EXPECT_EQ(m.x, 64.0);
        EXPECT_EQ(m.y, slot_y[m.script_slot]);
        ASSERT_TRUE(dead_since.count(m.script_slot));
        const std::uint32_t delay = lt - dead_since[m.script_slot];
        EXPECT_GE(delay, 90u);
        EXPECT_EQ((delay - 90) % 2, 0u);
        delays_exact += delay == 90;
        dead_since.erase(m.script_slot);
      }
    }
    for (int s = 0; s < 6; ++s) {
      if (!alive.count(s) && !dead_since.count(s)) dead_since[s] = lt;
    }
  }
  int longest = 0;
  for (const auto& [slot, hps] : spawn_hp) {
    for (std::size_t i = 0; i < hps.size(); ++i) EXPECT_EQ(hps[i], 1 + 4 * static_cast<int>(i)) << slot;
    longest = std::max(longest, static_cast<int>(hps.size()));
  }
  EXPECT_GE(longest, 4);  // 1, 5, 9, 13 at least once
  EXPECT_GT(delays_exact, 0);
  EXPECT_GT(g.kill_count(), 5);
}

TEST(VizdoomRules, DefendTheLineAmmoCap) {
  DoomGame g(Scenario::kDefendLine);
  g.new_episode(1);
  for (int k = 1; k <= 130 && !g.finished(); ++k) {
    g.tic(0);
    EXPECT_EQ(g.ammo(), std::min(200, 79 + k));  // 79 on the first frame (sim 2)
  }
  EXPECT_EQ(g.ammo(), 200);
}

TEST(VizdoomRules, MonstersWakeOnAShot) {
  // Defend the Center: a respawned monster facing away from the player stays idle until a shot.
  int checked = 0;
  for (std::uint64_t s = 0; s < 40 && checked < 2; ++s) {
    DoomGame g(Scenario::kDefendCenter);
    g.new_episode(s);
    while (g.kill_count() == 0) g.tic(kA);
    while (count_kind(g, MobjKind::kMarine) < 3 && !g.finished()) g.tic(0);
    const Mobj* fresh = nullptr;
    for (const Mobj& m : g.mobjs()) {
      if (m.active && m.script_slot == 0) fresh = &m;
    }
    if (g.finished() || fresh == nullptr) continue;
    const std::uint32_t an = point_to_angle(-fresh->x, -fresh->y) - fresh->angle_bam;
    if (an < kAng90 + 0x08000000u || an > kAng270 - 0x08000000u) continue;  // it would see the player
    auto idle = [](const Mobj& m) { return m.state == kSPlayStnd || m.state == kSPlayStnd2; };
    for (int i = 0; i < 30 && !g.finished(); ++i) {
      g.tic(0);
      EXPECT_TRUE(idle(*fresh));
    }
    while (!g.weapon_ready() && !g.finished()) g.tic(0);
    if (g.finished() || g.ammo() == 0) continue;
    EXPECT_FALSE(fresh->heard);
    g.tic(kA);
    EXPECT_TRUE(fresh->heard);
    for (int i = 0; i < 8 && !g.finished(); ++i) g.tic(0);
    EXPECT_FALSE(idle(*fresh));
    EXPECT_TRUE(fresh->has_target);
    ++checked;
  }
  EXPECT_EQ(checked, 2);
}

TEST(VizdoomRules, MonstersAttackThePlayer) {
  // Defend the Center idle: demons walk in and bite (4..40), marines saw (2..20); the player dies.
  DoomGame g(Scenario::kDefendCenter);
  g.new_episode(3);
  std::set<int> drops;
  double total = 0;
  std::uint32_t first_hit = 0;
  while (!g.finished()) {
    const int h = g.health();
    total += g.tic(0);
    if (g.health() < h) {
      if (first_hit == 0) first_hit = g.tics();
      if (g.health() > 0) drops.insert(h - g.health());
    }
  }
  EXPECT_TRUE(g.player_dead());
  EXPECT_EQ(total, 0.0);  // no kills; the env adds the death penalty
  EXPECT_GE(first_hit, 120u);  // a demon needs about 135 tics to arrive
  for (int d : drops) {
    EXPECT_GE(d, 2);
    EXPECT_LE(d, 40);
    EXPECT_EQ(d % 2, 0);
  }
  DoomScene sc;
  g.scene(sc);
  EXPECT_TRUE(sc.hud.visible);
  EXPECT_EQ(sc.hud.health, 0);
  EXPECT_EQ(sc.hud.face_pain, 4);
  // Red flash: 1 + min((damagecount + 7) >> 3, 7), so 2..8 after any hit.
  EXPECT_GT(g.player().damagecount, 0);
  EXPECT_EQ(sc.palette, 1 + std::min((g.player().damagecount + 7) >> 3, 7));
  EXPECT_GE(sc.palette, 2);
}

TEST(VizdoomRules, AttackCycles) {
  // Demon: a bite every 24 tics (8 + 8 + 8) while in range; chainsaw marine: a saw every 4 tics.
  // The player shoots the nearest monster (so the demons die first and the marines get close).
  std::map<std::uint32_t, std::vector<std::uint32_t>> bites;
  std::map<std::uint32_t, std::vector<std::uint32_t>> saws;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    DoomGame g(Scenario::kDefendCenter);
    g.new_episode(seed);
    std::map<std::uint32_t, StateId> last;
    while (!g.finished()) {
      g.tic(aim_and_fire(g));
      for (const Mobj& m : g.mobjs()) {
        if (!m.active) continue;
        const std::uint32_t key = static_cast<std::uint32_t>(seed << 24) + m.serial;
        if (m.state != last[key] || m.tics == kStates[m.state].tics) {
          if (m.state == kSSargAtk3 && m.tics == 8) bites[key].push_back(g.level_tic());
          if (m.state == kSPlaySaw2 && m.tics == 4) saws[key].push_back(g.level_tic());
        }
        last[key] = m.state;
      }
    }
  }
  int demon_24 = 0;
  for (const auto& [serial, t] : bites) {
    for (std::size_t i = 1; i < t.size(); ++i) {
      EXPECT_GE(t[i] - t[i - 1], 24u);
      demon_24 += t[i] - t[i - 1] == 24;
    }
  }
  EXPECT_GT(demon_24, 0);
  int saw_4 = 0;
  for (const auto& [serial, t] : saws) {
    for (std::size_t i = 1; i < t.size(); ++i) {
      EXPECT_GE(t[i] - t[i - 1], 4u);
      saw_4 += t[i] - t[i - 1] == 4;
    }
  }
  EXPECT_GT(saw_4, 0);

  // Imp: the throw comes 16 tics (8 + 8 of A_FaceTarget) after the attack starts, facing the player.
  DoomGame tc(Scenario::kTakeCover);
  tc.new_episode(4);
  std::map<std::uint32_t, std::uint32_t> atk_start;
  int throws = 0;
  while (!tc.finished()) {
    std::uint32_t newest = 0;
    for (const Mobj& m : tc.mobjs()) newest = std::max(newest, m.active ? m.serial : 0u);
    tc.tic(0);
    for (const Mobj& m : tc.mobjs()) {
      if (!m.active) continue;
      if (m.kind == MobjKind::kImp && m.state == kSTrooAtk1 && m.tics == 8) atk_start[m.serial] = tc.level_tic();
      if (m.kind == MobjKind::kImpBall && m.serial > newest && m.missile) {
        // The shooter: the imp in its throw frame at the ball's spawn point.
        for (const Mobj& imp : tc.mobjs()) {
          if (!imp.active || imp.kind != MobjKind::kImp || imp.state != kSTrooAtk3) continue;
          if (imp.serial != m.source_serial) continue;
          EXPECT_EQ(tc.level_tic() - atk_start[imp.serial], 16u);
          EXPECT_EQ(imp.angle_bam, m.angle_bam);
          EXPECT_NEAR(m.y - imp.y, 5.0 * std::sin(m.angle), 1e-9);  // moved half a step on at once
          ++throws;
        }
      }
    }
  }
  EXPECT_GE(throws, 3);
}

TEST(VizdoomRules, MapsAreClosedAndWoundClockwise) {
  for (std::size_t i = 0; i < kScenarioCount; ++i) {
    DoomGame g(static_cast<Scenario>(i));
    const DoomMap& m = g.map();
    ASSERT_GE(m.walls.size(), 4u);
    double area2 = 0;
    for (std::size_t k = 0; k < m.walls.size(); ++k) {
      const DoomWall& w = m.walls[k];
      const DoomWall& nx = m.walls[(k + 1) % m.walls.size()];
      EXPECT_EQ(w.b.x, nx.a.x);
      EXPECT_EQ(w.b.y, nx.a.y);
      area2 += w.a.x * w.b.y - w.b.x * w.a.y;
      // The player start is on the right of every wall's line for the convex maps.
    }
    EXPECT_LT(area2, 0.0) << i;  // clockwise: the sector on the right
    EXPECT_EQ(m.light, 210);
  }
  EXPECT_EQ(DoomGame(Scenario::kDefendCenter).map().walls.size(), 18u);
  EXPECT_EQ(DoomGame(Scenario::kDefendLine).map().walls.size(), 6u);
  EXPECT_EQ(DoomGame(Scenario::kBasic).map().wall_texture, "BRICK9");
  EXPECT_EQ(DoomGame(Scenario::kHealthGathering).map().floor_flat, "NUKAGE1");
  EXPECT_EQ(DoomGame(Scenario::kDefendCenter).map().ceiling_z, 300.0);
}

bool targets(const Mobj& m, const Mobj& other) {
  return m.has_target && m.target_index >= 0 && m.target_serial == other.serial;
}
bool targets_player(const Mobj& m) { return m.has_target && m.target_index < 0; }
bool is_demon_run(StateId s) { return s >= kSSargRun1 && s <= kSSargRun8; }

TEST(VizdoomRules, ImpFireballsSpareImpsAndDrawOthers) {
  // An imp's fireball bursts on another imp without harm; on a demon it deals 3 x (1..8) and the
  // demon (threshold 0) turns on the imp with threshold BASETHRESHOLD = 100.
  using A = DoomGameTestAccess;
  for (MobjKind kind : {MobjKind::kImp, MobjKind::kDemon}) {
    DoomGame g(Scenario::kDefendLine);
    g.new_episode(5);
    A::clear_monsters(g);
    Mobj& shooter = A::spawn(g, MobjKind::kImp, 64, 288, 60, 0.0);
    const int hp = 100;
    Mobj& victim = A::spawn(g, kind, -100, 288, hp, 0.0);  // on the line of fire, standing still
    A::throw_fireball(g, shooter);
    const Mobj* ball = nullptr;
    for (const Mobj& m : g.mobjs()) {
      if (m.active && m.kind == MobjKind::kImpBall) ball = &m;
    }
    ASSERT_NE(ball, nullptr);
    EXPECT_EQ(ball->source_serial, shooter.serial);
    int t = 0;
    while (ball->missile && t < 40) {
      g.tic(0);
      ++t;
      if (ball->missile) continue;
      EXPECT_NEAR(ball->x, victim.x + victim.radius + ball->radius, 10.0);  // burst on the victim
    }
    // From x = 59 (the spawn's half step) at 10 per tic until it would enter the victim's box.
    EXPECT_EQ(t, kind == MobjKind::kImp ? 14 : 13);
    EXPECT_EQ(g.health(), 100);
    if (kind == MobjKind::kImp) {
      EXPECT_EQ(victim.health, hp);
      EXPECT_TRUE(targets_player(victim));  // woke by sight of the player, not by the ball
      EXPECT_EQ(victim.threshold, 0);
    } else {
      EXPECT_LT(victim.health, hp);
      EXPECT_GE(victim.health, hp - 24);
      EXPECT_EQ((hp - victim.health) % 3, 0);
      EXPECT_TRUE(targets(victim, shooter));
      EXPECT_GE(victim.threshold, 99);  // 100, less its A_Chase of this tic if it came after the hit
    }
  }
}

TEST(VizdoomRules, InfightingThresholdAndRetaliation) {
  // A demon on an imp's trail ignores the player's hits while threshold lasts, a hit from its own
  // target renews threshold, it bites the imp (4 x (1..10)), the imp fights back, and the survivor
  // goes back to the player once the other dies; the death pays the script's +1 (no player kill).
  using A = DoomGameTestAccess;
  DoomGame g(Scenario::kDefendLine);
  g.new_episode(8);
  A::clear_monsters(g);
  Mobj& imp = A::spawn(g, MobjKind::kImp, 64, 288, 300, 0.0);
  Mobj& demon = A::spawn(g, MobjKind::kDemon, -100, 288, 300, 10.0);
  for (int i = 0; i < 12; ++i) g.tic(0);
  EXPECT_TRUE(targets_player(demon));  // awake (A_Look saw the player), threshold 0
  EXPECT_EQ(demon.threshold, 0);
  A::hit(g, demon, 3, &imp, false);
  ASSERT_TRUE(targets(demon, imp));
  EXPECT_EQ(demon.threshold, 100);
  A::hit(g, demon, 1, nullptr, true);  // the player: ignored while threshold > 0
  EXPECT_TRUE(targets(demon, imp));
  EXPECT_EQ(demon.threshold, 100);
  // Threshold counts down once per A_Chase call (every 2 tics for a demon) while the imp lives.
  StateId last = demon.state;
  int chases = 0;
  for (int i = 0; i < 20; ++i) {
    g.tic(0);
    if (demon.state != last && (is_demon_run(demon.state) || (demon.state == kSSargAtk1 && is_demon_run(last)))) {
      ++chases;
    }
    last = demon.state;
  }
  EXPECT_GE(chases, 9);
  EXPECT_EQ(demon.threshold, 100 - chases);
  A::hit(g, demon, 1, &imp, false);  // its target hits it again: threshold renewed
  EXPECT_EQ(demon.threshold, 100);
  EXPECT_TRUE(targets(demon, imp));

  const double acs = g.acs_reward();
  int bites = 0;
  int claws = 0;
  bool imp_turned = false;
  for (int i = 0; i < 2000 && imp.active && demon.active && !g.finished(); ++i) {
    const int imp_hp = imp.health;
    const int demon_hp = demon.health;
    const int player_hp = g.health();
    g.tic(0);
    if (imp.health < imp_hp) {
      ++bites;
      EXPECT_EQ(demon.state, kSSargAtk3);
      EXPECT_EQ((imp_hp - imp.health) % 4, 0);
      EXPECT_LE(imp_hp - imp.health, 40);
    }
    if (demon.active && demon.health < demon_hp) {
      ++claws;
      EXPECT_EQ((demon_hp - demon.health) % 3, 0);
    }
    EXPECT_EQ(g.health(), std::min(player_hp, g.health()));
    imp_turned = imp_turned || targets(imp, demon);
    if (demon.active) {
      EXPECT_TRUE(targets(demon, imp));
    }
  }
  EXPECT_GT(bites, 0);
  EXPECT_TRUE(imp_turned);  // bitten while threshold 0 (A_Look cleared it): it turns on the demon
  EXPECT_GT(claws, 0);
  ASSERT_NE(imp.active, demon.active);  // one of them died
  EXPECT_EQ(g.acs_reward(), acs + 1.0);
  EXPECT_EQ(g.kill_count(), 0);
  Mobj& survivor = imp.active ? imp : demon;
  for (int i = 0; i < 8 && !targets_player(survivor); ++i) g.tic(0);
  EXPECT_TRUE(targets_player(survivor));
  EXPECT_EQ(survivor.threshold, 0);
}

TEST(VizdoomRules, DefendTheLineDemonsTurnOnImps) {
  // Idle Defend the Line: a respawned demon (HP 5, 9, ...) that survives an imp's fireball chases
  // that imp, bites it to death (+1 from the death script, no player kill) and then comes back for
  // the player; threshold drops by one per A_Chase call.
  struct Seen {
    int health;
    int target_index;
    std::uint32_t target_serial;
    int threshold;
    StateId state;
  };
  int switches = 0;
  int imp_kills = 0;
  int returns = 0;
  int countdowns = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    DoomGame g(Scenario::kDefendLine);
    g.new_episode(seed);
    std::map<std::uint32_t, Seen> seen;
    std::map<std::uint32_t, int> imp_hp;
    while (!g.finished()) {
      std::set<std::uint32_t> before;
      for (const Mobj& m : g.mobjs()) {
        if (m.active && m.script_slot >= 0) before.insert(m.serial);
      }
      const double r = g.tic(0);
      std::set<std::uint32_t> after;
      for (const Mobj& m : g.mobjs()) {
        if (m.active && m.script_slot >= 0) after.insert(m.serial);
      }
      int deaths = 0;
      for (std::uint32_t s : before) deaths += !after.count(s);
      EXPECT_EQ(r, static_cast<double>(deaths));  // every death pays +1, whoever the killer
      EXPECT_EQ(g.kill_count(), 0);
      auto present = [&](std::uint32_t serial) { return after.count(serial) > 0; };
      for (const Mobj& m : g.mobjs()) {
        if (!m.active || m.kind != MobjKind::kDemon) continue;
        const auto it = seen.find(m.serial);
        if (it != seen.end()) {
          const Seen& p = it->second;
          const bool hurt = m.health < p.health;
          const bool chased = m.state != p.state && (is_demon_run(m.state) || (m.state == kSSargAtk1 && is_demon_run(p.state)));
          if (m.target_index >= 0 && (p.target_index < 0 || p.target_serial != m.target_serial)) {
            // A switch: hit this tic by an imp's fireball that it survived.
            ++switches;
            EXPECT_TRUE(hurt);
            EXPECT_GT(m.health, 0);
            EXPECT_GE(m.threshold, 99);
            const Mobj& t = g.mobjs()[static_cast<std::size_t>(m.target_index)];
            EXPECT_EQ(t.kind, MobjKind::kImp);
            EXPECT_EQ(t.serial, m.target_serial);
            bool burst = false;
            for (const Mobj& b : g.mobjs()) {
              burst = burst || (b.active && b.kind == MobjKind::kImpBall && !b.missile && b.source_serial == t.serial);
            }
            EXPECT_TRUE(burst);
          } else if (m.target_index >= 0) {
            if (!hurt) {
              EXPECT_EQ(m.threshold, chased ? std::max(0, p.threshold - 1) : p.threshold);
            }
            countdowns += chased && !hurt && p.threshold > 0;
            if (m.state == kSSargAtk3 && p.state != kSSargAtk3 && !present(m.target_serial)) {
              ++imp_kills;  // the bite killed the imp: the corpse went at once
              EXPECT_LT(imp_hp[m.target_serial], 40 + 1);
            }
          } else if (p.target_index >= 0) {
            ++returns;  // back to the player: the imp it chased is gone
            EXPECT_FALSE(present(p.target_serial));
            EXPECT_EQ(m.threshold, 0);
            EXPECT_TRUE(chased);
          }
        }
        seen[m.serial] = {m.health, m.target_index, m.target_serial, m.threshold, m.state};
      }
      for (const Mobj& m : g.mobjs()) {
        if (m.active && m.kind == MobjKind::kImp) imp_hp[m.serial] = m.health;
      }
    }
  }
  EXPECT_GE(switches, 3);
  EXPECT_GE(imp_kills, 1);
  EXPECT_GE(returns, 1);
  EXPECT_GT(countdowns, 20);
}

void expect_same(const DoomGame& a, const DoomGame& b) {
  EXPECT_EQ(a.tics(), b.tics());
  EXPECT_EQ(a.level_tic(), b.level_tic());
  EXPECT_EQ(a.health(), b.health());
  EXPECT_EQ(a.ammo(), b.ammo());
  EXPECT_EQ(a.player().x, b.player().x);
  EXPECT_EQ(a.player().y, b.player().y);
  EXPECT_EQ(a.player().angle_bam, b.player().angle_bam);
  for (std::size_t i = 0; i < DoomGame::kMaxMobjs; ++i) {
    const Mobj& m = a.mobjs()[i];
    const Mobj& n = b.mobjs()[i];
    ASSERT_EQ(m.active, n.active) << i;
    if (!m.active) continue;
    EXPECT_EQ(m.kind, n.kind);
    EXPECT_EQ(m.x, n.x);
    EXPECT_EQ(m.y, n.y);
    EXPECT_EQ(m.state, n.state);
    EXPECT_EQ(m.health, n.health);
    EXPECT_EQ(m.target_index, n.target_index);
    EXPECT_EQ(m.target_serial, n.target_serial);
    EXPECT_EQ(m.threshold, n.threshold);
  }
}

TEST(VizdoomRules, Determinism) {
  for (Scenario s : {Scenario::kDefendLine, Scenario::kTakeCover, Scenario::kHealthGathering}) {
    DoomGame a(s);
    DoomGame b(s);
    DoomGame c(s);
    a.new_episode(21);
    b.new_episode(21);
    c.new_episode(22);
    double ra = 0;
    double rb = 0;
    bool differs = false;
    for (int i = 0; i < 600 && !a.finished(); ++i) {
      const std::uint32_t buttons = (i / 7) % 2 ? (kA | kTL | kL | kF) : (kR | kTR);
      ra += a.tic(buttons);
      rb += b.tic(buttons);
      c.tic(buttons);
      differs = differs || a.player().x != c.player().x || a.player().y != c.player().y || a.health() != c.health();
    }
    EXPECT_EQ(ra, rb);
    expect_same(a, b);
    // The same game object replays an episode identically after new_episode.
    a.new_episode(21);
    DoomGame d(s);
    d.new_episode(21);
    for (int i = 0; i < 100; ++i) {
      a.tic(kA | kF);
      d.tic(kA | kF);
    }
    expect_same(a, d);
    bool mobjs_differ = false;
    for (std::size_t i = 0; i < DoomGame::kMaxMobjs; ++i) {
      const Mobj& m = b.mobjs()[i];
      const Mobj& n = c.mobjs()[i];
      mobjs_differ = mobjs_differ || m.active != n.active || (m.active && (m.x != n.x || m.y != n.y));
    }
    EXPECT_TRUE(differs || mobjs_differ) << static_cast<int>(s);
  }
}

TEST(VizdoomRules, SceneMatchesState) {
  DoomGame g(Scenario::kDefendLine);
  g.new_episode(2);
  DoomScene sc;
  sc.things.reserve(DoomGame::kMaxMobjs);
  g.scene(sc);
  EXPECT_EQ(sc.map, &g.map());
  EXPECT_EQ(sc.level_tic, 10u);
  EXPECT_EQ(sc.view_x, -480.0);
  EXPECT_EQ(sc.view_y, 288.0);
  EXPECT_EQ(sc.view_z, 41.0);
  EXPECT_EQ(sc.palette, 0);
  EXPECT_TRUE(sc.weapon.visible);
  EXPECT_EQ(sc.weapon.frame, 0);
  EXPECT_GT(sc.weapon.sy, 60.0);  // still rising
  EXPECT_TRUE(sc.hud.visible);
  EXPECT_EQ(sc.hud.ammo, 79);  // sim 2: counted from map tic 1
  EXPECT_EQ(sc.hud.health, 100);
  EXPECT_EQ(sc.hud.face_pain, 0);
  EXPECT_TRUE(sc.hud.arms[0]);
  ASSERT_EQ(sc.things.size(), 6u);
  int imps = 0;
  for (const SceneThing& t : sc.things) {
    EXPECT_TRUE(t.sprite == SpriteId::kImp || t.sprite == SpriteId::kDemon);
    imps += t.sprite == SpriteId::kImp;
    EXPECT_EQ(t.frame, 0);  // TROO A / SARG A: woke at map tic 9, first A_Chase frame
    // Facing west at spawn, then A_Chase's first 45-degree turn toward movedir east.
    EXPECT_NEAR(t.angle, 1.25 * std::numbers::pi, 1e-9);
  }
  EXPECT_EQ(imps, 3);
  for (int i = 0; i < 30; ++i) g.tic(0);
  g.scene(sc);
  EXPECT_NEAR(sc.weapon.sy, kWeaponTop, 1e-9);
  bool walking = false;
  for (const SceneThing& t : sc.things) walking = walking || (t.sprite == SpriteId::kDemon && t.frame <= 3);
  EXPECT_TRUE(walking);
  const void* data = sc.things.data();
  g.scene(sc);
  EXPECT_EQ(sc.things.data(), data);  // reused, no reallocation
}

}  // namespace
}  // namespace tpg::vizdoom
