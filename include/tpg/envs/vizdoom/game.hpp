#pragma once
// The game simulation of the five ViZDoom scenarios (vizdoom-scenarios.md sections 1.1-1.4 and 2):
// the player's movement and pistol, the monsters' AI, projectiles, pickups and the scenario
// scripts, one Doom tic (1/35 s) per call of DoomGame::tic. Rendering is not here: scene() fills
// the plain-data DoomScene (scene.hpp) that the renderer draws.
//
// Numbers: positions, velocities and heights are doubles in Doom map units (vanilla Doom uses
// 16.16 fixed point; doubles keep the same formulas without the rounding, which matters less than
// the rules). Angles that must be exact are integer BAMs as in Doom (2^32 per circle): the player's
// view angle, so that turning by 320 or 640 units of 1/65536 circle is exact, and the monsters'
// facing, which A_Chase turns in steps of 45 degrees. Radians are exposed beside them.
//
// Determinism: every random draw (spawn positions, damage rolls, AI decisions) comes from one
// NumpyGenerator per episode, seeded by new_episode(seed); there is no global or static mutable
// state, so games run in parallel threads and an episode is a pure function of
// (scenario, seed, buttons per tic). No allocation happens per tic: things live in a fixed array.
// The generator is not Doom's P_Random table, so no episode matches a ViZDoom recording draw for
// draw; the distributions (P_Random in 0..255, U(lo, hi) spawns) are the same.
//
// Infighting (vanilla Doom as ZDoom 2.8 keeps it): a monster's target is the player or another
// monster (Mobj::target_index / target_serial). P_DamageMobj: a monster that survives a hit from
// its own target sets threshold = BASETHRESHOLD (100) and wakes; a hit from anyone else (the player,
// or a monster other than itself: the fireball's shooter, the biter, the sawyer) makes that one its
// target, with threshold 100, only when threshold is 0 (vanilla would also not renew it on a hit by
// the current target), and a monster still in its spawn state goes to its See state. A_Look clears
// threshold; A_Chase counts it down once per call (to 0 at once if the target is gone), and a
// target that died (the scripts remove corpses at once) sends the monster back to P_LookForPlayers
// (all around), else to its spawn state. While the target lives the monster stays on it when
// threshold reaches 0 (only the next hit can switch it), as in single-player vanilla. Melee range
// (44 + the target's radius), the missile decision, A_FaceTarget, P_NewChaseDir, the imp's claw and
// fireball aim, the bite and the saw all use the target. An imp's fireball bursts harmlessly on any
// imp (same species) and hurts other kinds; a monster's kill pays the scenario's death-script reward but is not a player kill. Where it shows:
// Defend the Line, where a respawned demon (HP 5, 9, ...) that survives a fireball goes back and
// bites its imp. Defend the Center's monsters have health 1 (a stray saw kills, nobody survives to
// retaliate); Take Cover's imps take no damage; Basic has one monster.
//
// Order within a tic (P_Ticker): the player thinks (turn, thrust, view bob, the acid floor, the
// weapon psprites, the flash counters), the player moves, every other thing thinks in slot order
// (things spawned during the tic start next tic), then the scenario scripts run, then the map
// time advances.
//
// Where the spec is silent and this file had to choose (each is also noted where it is coded):
// - The weapon's first A_Raise runs on map tic 0 (the ENTER script's re-raise), so the pistol is
//   ready on map tic 15, the 16th tic; in Basic the first possible shot lands on control tic 6.
// - The player's slide along walls keeps the velocity along the wall in full (vanilla P_SlideMove
//   also scales it by the unused fraction of the move); it stops 1e-7 units short of a wall.
// - Against monsters the player does not slide, it falls back to P_SlideMove's stairstep.
// - Things have no z collision (every body spans the fireballs' flight height of 32..40).
// - An imp's fireball still spares imps after its shooter has died (vanilla reads the freed
//   shooter's type; in ZDoom the shooter pointer reads null then, which would let it hurt them);
//   a victim of such a ball has no one to turn on.
// - A medikit is picked up only when the player moves onto it (P_TryMove touches specials).
// - The ScriptedMarine's Pain state returns to See (ZDoom: Idle); with health 1 it never flinches.
// - Palettes are vanilla ST_doPaletteStuff's: red = 1 + min((damagecount + 7) >> 3, 7) (2..8),
//   gold = 9 + min((bonuscount + 7) >> 3, 3) (10..12); the HUD's "ouch" face shows while the red
//   flash of a hit of more than 20 lasts.

#include <array>
#include <cstdint>
#include <span>

#include "tpg/envs/vizdoom/scenario.hpp"
#include "tpg/envs/vizdoom/scene.hpp"
#include "tpg/rng/numpy_random.hpp"

namespace tpg::vizdoom {

struct GameOptions {
  /// Tics of control per episode; 0 = the scenario's default_cap (scenario.hpp).
  std::uint32_t timeout = 0;
  std::uint32_t sim = kSimLatest;
};

enum class MobjKind : std::uint8_t { kCacodemon, kImp, kDemon, kMarine, kImpBall, kMedikit, kPuff, kBlood };

/// A state of a thing's animation (Doom's state_t): an index into the state table (game_states.hpp).
using StateId = std::uint16_t;

/// Doom's eight movement directions (DI_EAST ... DI_SOUTHEAST) plus DI_NODIR.
inline constexpr std::uint8_t kNoDir = 8;

/// One thing in the world (Doom's mobj_t), plain data. Skip slots with active == false.
struct Mobj {
  MobjKind kind = MobjKind::kPuff;
  double x = 0.0, y = 0.0, z = 0.0;
  double vx = 0.0, vy = 0.0, vz = 0.0;
  double angle = 0.0;  ///< facing, radians (mirrors angle_bam)
  int health = 0;
  double radius = 0.0, height = 0.0;
  bool active = false;  ///< false = removed, pending respawn or a free slot

  std::uint32_t angle_bam = 0;  ///< facing as a Doom BAM angle
  StateId state = 0;            ///< current animation state (game_states.hpp)
  int tics = 0;                 ///< tics left in the state; -1 = forever
  std::uint8_t movedir = 0;     ///< 0..7 = DI_EAST..DI_SOUTHEAST, kNoDir (A_Chase, P_NewChaseDir)
  int movecount = 0;            ///< steps left before P_NewChaseDir
  int reactiontime = 0;         ///< A_Chase: no missile attack until 0 (8 at spawn)
  double speed = 0.0;           ///< units per P_Move step (Speed), 0 for stationary script monsters
  int mass = 100;
  int painchance = 0;
  bool shootable = false;       ///< a monster that takes damage (Doom MF_SHOOTABLE)
  bool solid = false;           ///< blocks movement (MF_SOLID)
  bool invulnerable = false;    ///< DamageFactor 0 (Take Cover's imps)
  bool has_target = false;      ///< has a target: the player, or another monster (target_index >= 0)
  std::int16_t target_index = -1;  ///< infighting: slot of the monster it is after; -1 = the player
  std::uint32_t target_serial = 0; ///< that monster's serial (its slot is reused after it dies)
  int threshold = 0;            ///< A_Chase calls before another attacker can draw it away (BASETHRESHOLD)
  bool heard = false;           ///< LastHeard is the player: heard a shot (1.3)
  bool just_attacked = false;   ///< MF_JUSTATTACKED
  bool just_hit = false;        ///< MF_JUSTHIT
  bool missile = false;         ///< a flying projectile (MF_MISSILE)
  std::uint32_t serial = 0;     ///< spawn number, unique within an episode
  std::uint32_t source_serial = 0;  ///< projectiles: serial of the shooter
  std::int16_t source_index = -1;   ///< projectiles: slot of the shooter (valid while its serial matches)
  MobjKind source_kind = MobjKind::kImp;  ///< projectiles: kind of the shooter (same species is not hurt)
  int script_slot = -1;         ///< the scenario spawn slot that owns this monster, -1 = none
};

/// The player weapon's psprite state (Doom pspdef_t for ps_weapon and ps_flash).
struct PlayerWeapon {
  bool owned = false;     ///< the pistol (Health Gathering and Take Cover clear the inventory)
  StateId state = 0;      ///< pistol state (game_states.hpp)
  int tics = 0;
  StateId flash_state = 0;  ///< 0 = no flash
  int flash_tics = 0;
  double sx = 0.0;          ///< psprite x offset from its rest position (bob)
  double sy = 128.0;        ///< psprite y: 128 lowered, kWeaponTop raised, plus bob
  int refire = 0;           ///< consecutive held refires (A_ReFire); > 0 makes shots inaccurate
};

/// The player (Doom player_t plus its mobj).
struct Player {
  double x = 0.0, y = 0.0, z = 0.0;
  double vx = 0.0, vy = 0.0;
  double angle = 0.0;  ///< view angle, radians (mirrors angle_bam)
  int health = 100;
  int ammo = 0;        ///< AMMO2 (bullets)
  bool dead = false;

  std::uint32_t angle_bam = 0;  ///< view angle, Doom BAM
  double radius = 16.0, height = 56.0;
  int turnheld = 0;        ///< consecutive tics with a turn key held (two-stage turning)
  double bob = 0.0;        ///< P_CalcHeight's bob amplitude, min((vx^2+vy^2)/4, 16)
  double viewz = 41.0;     ///< eye z with the view bob
  int damagecount = 0;     ///< red screen flash (palettes 2..8)
  int bonuscount = 0;      ///< gold screen flash (palettes 10..12)
  int last_damage = 0;     ///< size of the last hit taken (HUD face)
  /// sim >= 2: ZDoom's reactiontime, 8 at spawn like every actor's; while it counts down the player
  /// neither moves nor turns (P_PlayerThink), and damage clears it (P_DamageMobj).
  int reactiontime = 0;
  double damage_factor = 1.0;  ///< DamageFactor (7 in Take Cover)
  PlayerWeapon weapon;
};

/// The game: one scenario's map, rules and scripts. Not copyable across threads concurrently, but
/// any number of games may run in parallel.
class DoomGame {
 public:
  static constexpr std::size_t kMaxMobjs = 256;

  explicit DoomGame(Scenario s, GameOptions opt = {});

  const ScenarioConfig& config() const { return cfg_; }
  /// The scenario's map (geometry and art names); lives as long as the game.
  const DoomMap& map() const { return map_; }

  /// Map start and its OPEN/ENTER scripts, then the engine runs alone until the map tic reaches
  /// episode_start_time (section 1.1).
  void new_episode(std::uint64_t seed);
  /// One tic with these Button bits held (bits outside config().buttons are ignored). Returns the
  /// tic's reward: the change of the ACS reward plus living_reward (not the death penalty, which
  /// the environment adds). Does nothing and returns 0 once finished().
  double tic(std::uint32_t buttons);

  /// Player dead, map exited (Basic's kill) or tics() >= timeout.
  bool finished() const { return player_.dead || exited_ || tics_ >= timeout_; }
  bool player_dead() const { return player_.dead; }
  bool map_exited() const { return exited_; }
  bool timed_out() const { return !player_.dead && !exited_ && tics_ >= timeout_; }
  std::uint32_t timeout() const { return timeout_; }
  /// Tics of control played in this episode.
  std::uint32_t tics() const { return tics_; }
  /// Map time in tics (level.maptime).
  std::uint32_t level_tic() const { return level_tic_; }
  int ammo() const { return player_.ammo; }
  int health() const { return player_.health; }
  /// Monsters killed by the player.
  int kill_count() const { return kill_count_; }
  /// ACS global 0 (the scenario's script reward) so far.
  double acs_reward() const { return acs_reward_; }
  /// ACS global 1: Health Gathering's shaping reward (+100 per medikit), not part of tic()'s reward.
  double shaping_reward() const { return shaping_reward_; }
  /// Whether the pistol is in its ready state (A_WeaponReady), so ATTACK would fire.
  bool weapon_ready() const;
  /// Shots fired this episode (A_FirePistol calls).
  int shots_fired() const { return shots_fired_; }

  const Player& player() const { return player_; }
  /// The fixed-capacity thing array; check Mobj::active.
  std::span<const Mobj> mobjs() const { return mobjs_; }

  /// Fills the render contract for the current tic; no allocation once out.things has capacity.
  void scene(DoomScene& out) const;

 private:
  friend struct DoomGameTestAccess;  // the rule tests (test_vizdoom_rules.cpp) stage fights directly

  // A scenario spawn slot: which monster the scripts keep (re)spawning and when.
  struct SpawnSlot {
    MobjKind kind = MobjKind::kImp;
    double x = 0.0, y = 0.0;
    int hp = 1;
    double speed = 0.0;
    std::int64_t respawn_at = -1;  ///< level tic of the next spawn attempt; -1 = alive or none
    std::uint32_t angle16 = 0;     ///< Defend the Center: the ACS fixed angle of the spot (0..65535)
    bool retrying = false;         ///< a spawn attempt failed; Defend the Center keeps its angle
  };

  // game.cpp: episode, scripts, player, weapon.
  void run_tic(std::uint32_t buttons);
  void open_scripts();
  void run_scripts();
  void player_think(std::uint32_t buttons);
  void move_psprites(std::uint32_t buttons);
  void set_weapon_state(StateId st, std::uint32_t buttons);
  void set_flash_state(StateId st);
  void fire_weapon();
  void fire_pistol();
  void damage_player(int damage, const Mobj* inflictor);
  void gun_shot(bool accurate);
  bool missile_try_move(Mobj& m, double x, double y);
  void spawn_medikit();
  void respawn_slots();
  void on_monster_death(Mobj& m, bool by_player);
  int p_random() { return static_cast<int>(gen_.next_uint32() & 255u); }

  // game_ai.cpp: thinkers, states, monsters, projectiles.
  Mobj* spawn_mobj(MobjKind kind, double x, double y, double z, std::uint32_t angle_bam);
  Mobj* spawn_monster(MobjKind kind, double x, double y, std::uint32_t angle_bam, int hp, double speed);
  void remove_mobj(Mobj& m) { m.active = false; }
  void mobj_think(Mobj& m);
  bool set_mobj_state(Mobj& m, StateId st);
  void run_action(Mobj& m, std::uint8_t action);
  void a_look(Mobj& m);
  void a_chase(Mobj& m);
  void a_face_target(Mobj& m);
  void a_troop_attack(Mobj& m);
  void a_sarg_attack(Mobj& m);
  void a_saw(Mobj& m);
  void a_saw_refire(Mobj& m);
  bool look_for_player(Mobj& m, bool allaround);
  bool check_melee_range(const Mobj& m) const;
  bool check_missile_range(Mobj& m);
  bool p_move(Mobj& m);
  bool try_walk(Mobj& m);
  void new_chase_dir(Mobj& m);
  void spawn_missile(Mobj& source);
  void explode_missile(Mobj& m);
  void mobj_xy_movement(Mobj& m);
  /// P_DamageMobj on a monster; the kick pushes it away from (from_x, from_y) when `kick`. The
  /// source it may turn on is the player (by_player) or `source` (another monster, or nullptr when
  /// the shooter of a fireball is gone).
  void damage_monster(Mobj& target, int damage, bool kick, double from_x, double from_y, bool by_player,
                      Mobj* source);
  /// The monster that m is after, if its target is another monster still in play; else nullptr.
  Mobj* target_monster(const Mobj& m);
  const Mobj* target_monster(const Mobj& m) const;
  /// Whether m has a target still in play (the player, even dead, or a monster not yet removed).
  bool has_target_thing(const Mobj& m) const;
  /// Whether m's target is alive (the player, or a monster still in play), and its position and
  /// radius; the player's when it has none.
  bool target_of(const Mobj& m, double& x, double& y, double& radius) const;
  void set_target_player(Mobj& m);
  /// A melee hit of m on its target (P_DamageMobj(target, m, m, damage)).
  void melee_hit(Mobj& m, int damage);
  void noise_alert();

  // game_physics.cpp: collision, movement, hitscan.
  bool box_hits_wall(double x, double y, double r) const;
  /// A solid thing (or the player when check_player) overlaps the box at (x, y); `self` is skipped.
  bool box_hits_thing(double x, double y, double r, const Mobj* self, bool check_player) const;
  bool try_move_mobj(Mobj& m, double x, double y);
  bool spot_free(double x, double y, double r) const;
  bool check_sight(double x0, double y0, double x1, double y1) const;
  void player_xy_movement(bool move_keys);
  void player_touch_specials();
  /// Traces a hitscan from (x, y) along `angle` up to `range` (P_LineAttack in 2-D): returns the
  /// distance to the first monster box (or the player's, when hit_player) or wall; `hit` is the
  /// mobj index, kHitPlayer, or kHitWall (a wall or nothing within range).
  double trace(double x, double y, std::uint32_t angle, double range, const Mobj* shooter, bool hit_player,
               int& hit) const;
  static constexpr int kHitWall = -1;
  static constexpr int kHitPlayer = -2;
  void spawn_puff(double x, double y, double z);
  void spawn_blood(double x, double y, double z, int damage);

  Scenario scenario_;
  ScenarioConfig cfg_;
  DoomMap map_;
  bool map_convex_ = true;  ///< every wall pair convex: sight is never blocked inside the sector
  std::uint32_t timeout_ = 0;
  std::uint32_t sim_ = kSimLatest;  ///< GameOptions::sim

  NumpyGenerator gen_;
  std::array<Mobj, kMaxMobjs> mobjs_{};
  std::size_t mobj_end_ = 0;  ///< one past the highest slot ever used this episode (loops stop there)
  std::array<SpawnSlot, 8> slots_{};
  std::size_t slot_count_ = 0;
  Player player_;
  std::uint32_t tics_ = 0;
  std::uint32_t level_tic_ = 0;
  std::uint32_t next_serial_ = 1;
  int extralight_ = 0;
  int kill_count_ = 0;
  int shots_fired_ = 0;
  int last_ammo_ = 0;  ///< Basic's ammo-polling script
  double acs_reward_ = 0.0;
  double shaping_reward_ = 0.0;
  bool exited_ = false;
};

}  // namespace tpg::vizdoom
