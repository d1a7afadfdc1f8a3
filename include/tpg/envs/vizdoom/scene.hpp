#pragma once
// The plain-data contract between the game simulation (game.hpp) and the renderer (renderer.hpp):
// the map a scenario plays on, and one tic's view of the world. The game fills a DoomScene; the
// renderer draws it and knows nothing of the rules. Units: Doom map units, angles in radians
// (0 = east, counter-clockwise positive, as Doom's BAM angles), z up from the floor.

#include <cstdint>
#include <string>
#include <vector>

namespace tpg::vizdoom {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

/// A one-sided wall (Doom linedef with its front sidedef). The sector lies on the right of a -> b,
/// as in Doom; the texture's u coordinate is the distance from a plus `x_offset`, and the texture is
/// top-aligned to the ceiling (no lower-unpegged; vizdoom-scenarios.md 1.5).
struct DoomWall {
  Vec2 a;
  Vec2 b;
  double x_offset = 0.0;
};

/// A scenario's map: one sector (not necessarily convex: Defend the Center's 18-gon has two reflex
/// vertices), floor and ceiling heights, its light level and the names of its art in freedoom2.wad.
struct DoomMap {
  std::vector<DoomWall> walls;  ///< a closed loop, the sector on the right of every wall
  double floor_z = 0.0;
  double ceiling_z = 104.0;
  int light = 210;            ///< sector light level 0..255
  std::string wall_texture;   ///< TEXTURE1 name, e.g. "BRICK9"
  std::string floor_flat;     ///< flat name, e.g. "FLOOR0_1"; "NUKAGE1" animates NUKAGE1..3 every 8 tics
  std::string ceiling_flat;
};

/// The sprites the five scenarios show (4-letter Doom sprite names).
enum class SpriteId : std::uint8_t {
  kCacodemon,  ///< HEAD
  kImp,        ///< TROO
  kDemon,      ///< SARG
  kMarine,     ///< PLAY (the chainsaw marine uses the player sprite)
  kImpBall,    ///< BAL1
  kPuff,       ///< PUFF
  kBlood,      ///< BLUD
  kMedikit,    ///< MEDI
};
inline constexpr const char* kSpriteNames[] = {"HEAD", "TROO", "SARG", "PLAY", "BAL1", "PUFF", "BLUD", "MEDI"};
inline constexpr std::size_t kSpriteCount = 8;

/// One thing to draw as a billboard sprite. The renderer picks the rotation (1..8, or 0 for
/// rotation-less frames) from the angle between the viewer and the thing's facing.
struct SceneThing {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;      ///< bottom of the thing (its floor z, or height above it for flying things)
  double angle = 0.0;  ///< facing, radians
  SpriteId sprite = SpriteId::kImp;
  std::uint8_t frame = 0;  ///< 0 = 'A', 1 = 'B', ...
  bool fullbright = false; ///< drawn at full light (fireballs, puffs, muzzle-lit frames)
};

/// The player weapon sprite layer (Doom psprites), positions in the 320x200 coordinate system.
struct SceneWeapon {
  bool visible = false;
  std::uint8_t frame = 0;    ///< PISG frame: 0 = A (idle), 1 = B, 2 = C, ...
  bool flash = false;        ///< draw PISFA0 (the muzzle flash) over it
  double sx = 0.0;           ///< psprite offset x (0 = centred; bob adds to it)
  double sy = 32.0;          ///< psprite offset y (32 = raised, 128 = lowered; bob adds to it)
};

/// The status bar (STBAR) values.
struct SceneHud {
  bool visible = false;
  int ammo = 0;
  int health = 100;
  int armor = 0;
  bool arms[6] = {true, false, false, false, false, false};  ///< weapons 2..7 owned (STARMS)
  int face_pain = 0;        ///< 0 (healthy) .. 4 (near death), from health as Doom's ST_calcPainOffset
  int face_look = 1;        ///< 0 left, 1 straight, 2 right
  bool face_ouch = false;   ///< the "ouch"/pain face (STFOUCH, STFTL/TR) after a hit
};

/// One tic's view of the world.
struct DoomScene {
  const DoomMap* map = nullptr;
  double view_x = 0.0;
  double view_y = 0.0;
  double view_z = 41.0;  ///< eye z (floor + 41 + view bob)
  double view_angle = 0.0;
  std::uint32_t level_tic = 0;      ///< map time in tics (animates NUKAGE: frame (tic / 8) % 3)
  int extralight = 0;               ///< 0 or 1 while the muzzle flash lights the scene
  int palette = 0;                  ///< PLAYPAL index: 0 normal, 1..8 red (damage), 9..12 gold (pickup)
  std::vector<SceneThing> things;   ///< reused between tics: clear(), not shrink
  SceneWeapon weapon;
  SceneHud hud;
};

}  // namespace tpg::vizdoom
