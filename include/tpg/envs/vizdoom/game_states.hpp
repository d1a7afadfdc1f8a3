#pragma once
// The state tables of the things the five scenarios use (Doom's info.c states[] and mobjinfo[],
// ZDoom's DECORATE for the ScriptedMarine): sprite, frame, duration in tics, the action called on
// entering the state, and the next state. game.cpp and game_ai.cpp run them exactly as Doom's
// P_SetMobjState / P_SetPsprite do: entering a state calls its action; a state's tics count down
// once per tic and at 0 the next state is entered (0-tic states chain at once).

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "tpg/envs/vizdoom/game.hpp"
#include "tpg/envs/vizdoom/scene.hpp"

namespace tpg::vizdoom {

enum class Action : std::uint8_t {
  kNone,
  kLook,         // A_Look (A_MarineLook)
  kChase,        // A_Chase (A_MarineChase)
  kFaceTarget,   // A_FaceTarget
  kTroopAttack,  // A_TroopAttack: claw in melee range, else a fireball
  kSargAttack,   // A_SargAttack: the demon's bite
  kSaw,          // A_M_Saw: the chainsaw marine's hit
  kSawRefire,    // A_M_SawRefire: back to chasing when out of range
  kPain,         // A_Pain (a sound only)
  kWeaponReady,  // A_WeaponReady
  kRaise,        // A_Raise
  kFirePistol,   // A_FirePistol
  kReFire,       // A_ReFire
  kLight1,       // A_Light1
  kLight0,       // A_Light0
};

/// The states, named as in Doom's info.h (S_TROO_RUN1 ...). 0 is S_NULL (the thing is removed).
enum State : StateId {
  kSNull,
  kSHeadStnd,
  kSTrooStnd, kSTrooStnd2,
  kSTrooRun1, kSTrooRun2, kSTrooRun3, kSTrooRun4, kSTrooRun5, kSTrooRun6, kSTrooRun7, kSTrooRun8,
  kSTrooAtk1, kSTrooAtk2, kSTrooAtk3,
  kSTrooPain, kSTrooPain2,
  kSSargStnd, kSSargStnd2,
  kSSargRun1, kSSargRun2, kSSargRun3, kSSargRun4, kSSargRun5, kSSargRun6, kSSargRun7, kSSargRun8,
  kSSargAtk1, kSSargAtk2, kSSargAtk3,
  kSSargPain, kSSargPain2,
  kSPlayStnd, kSPlayStnd2,
  kSPlayRun1, kSPlayRun2, kSPlayRun3, kSPlayRun4,
  kSPlaySaw1, kSPlaySaw2, kSPlaySaw3,
  kSPlayPain, kSPlayPain2,
  kSTrooShot1, kSTrooShot2,
  kSTrooShotX1, kSTrooShotX2, kSTrooShotX3,
  kSPuff1, kSPuff2, kSPuff3, kSPuff4,
  kSBlood1, kSBlood2, kSBlood3,
  kSMedi,
  // The pistol's psprite states (weapon layer) and its flash.
  kSPistolUp,
  kSPistolReady,
  kSPistol1, kSPistol2, kSPistol3, kSPistol4,
  kSPistolFlash, kSLightDone,
  kStateCount,
};

struct StateDef {
  SpriteId sprite;     // for weapon states: unused (PISG / PISF)
  std::uint8_t frame;  // 0 = 'A'
  bool bright;
  int tics;            // -1 = forever
  Action action;
  StateId next;
};

inline constexpr std::array<StateDef, kStateCount> kStates = [] {
  std::array<StateDef, kStateCount> t{};
  using S = SpriteId;
  auto set = [&t](StateId id, S sp, std::uint8_t fr, bool br, int tics, Action a, StateId next) {
    t[id] = StateDef{sp, fr, br, tics, a, next};
  };
  set(kSNull, S::kPuff, 0, false, -1, Action::kNone, kSNull);
  // Cacodemon: Basic's target never moves, targets or attacks (2.1), so it only idles.
  set(kSHeadStnd, S::kCacodemon, 0, false, 10, Action::kNone, kSHeadStnd);
  // Imp (DoomImp): TROO A-D walk, E-G attack, H pain.
  set(kSTrooStnd, S::kImp, 0, false, 10, Action::kLook, kSTrooStnd2);
  set(kSTrooStnd2, S::kImp, 1, false, 10, Action::kLook, kSTrooStnd);
  for (int i = 0; i < 8; ++i)
    set(static_cast<StateId>(kSTrooRun1 + i), S::kImp, static_cast<std::uint8_t>(i / 2), false, 3, Action::kChase,
        static_cast<StateId>(i == 7 ? kSTrooRun1 : kSTrooRun1 + i + 1));
  set(kSTrooAtk1, S::kImp, 4, false, 8, Action::kFaceTarget, kSTrooAtk2);
  set(kSTrooAtk2, S::kImp, 5, false, 8, Action::kFaceTarget, kSTrooAtk3);
  set(kSTrooAtk3, S::kImp, 6, false, 6, Action::kTroopAttack, kSTrooRun1);
  set(kSTrooPain, S::kImp, 7, false, 2, Action::kNone, kSTrooPain2);
  set(kSTrooPain2, S::kImp, 7, false, 2, Action::kPain, kSTrooRun1);
  // Demon: SARG A-D walk, E-G bite (on the third frame), H pain.
  set(kSSargStnd, S::kDemon, 0, false, 10, Action::kLook, kSSargStnd2);
  set(kSSargStnd2, S::kDemon, 1, false, 10, Action::kLook, kSSargStnd);
  for (int i = 0; i < 8; ++i)
    set(static_cast<StateId>(kSSargRun1 + i), S::kDemon, static_cast<std::uint8_t>(i / 2), false, 2, Action::kChase,
        static_cast<StateId>(i == 7 ? kSSargRun1 : kSSargRun1 + i + 1));
  set(kSSargAtk1, S::kDemon, 4, false, 8, Action::kFaceTarget, kSSargAtk2);
  set(kSSargAtk2, S::kDemon, 5, false, 8, Action::kFaceTarget, kSSargAtk3);
  set(kSSargAtk3, S::kDemon, 6, false, 8, Action::kSargAttack, kSSargRun1);
  set(kSSargPain, S::kDemon, 7, false, 2, Action::kNone, kSSargPain2);
  set(kSSargPain2, S::kDemon, 7, false, 2, Action::kPain, kSSargRun1);
  // Chainsaw marine (ScriptedMarine, Melee.Chainsaw): PLAY A 4 look / A 4 noise; A-D 4 chase;
  // E 4 refire-check, F 4 saw, F 0 refire-check, loop to the saw (a hit every 4 tics); G pain.
  set(kSPlayStnd, S::kMarine, 0, false, 4, Action::kLook, kSPlayStnd2);
  set(kSPlayStnd2, S::kMarine, 0, false, 4, Action::kNone, kSPlayStnd);
  for (int i = 0; i < 4; ++i)
    set(static_cast<StateId>(kSPlayRun1 + i), S::kMarine, static_cast<std::uint8_t>(i), false, 4, Action::kChase,
        static_cast<StateId>(i == 3 ? kSPlayRun1 : kSPlayRun1 + i + 1));
  set(kSPlaySaw1, S::kMarine, 4, false, 4, Action::kSawRefire, kSPlaySaw2);
  set(kSPlaySaw2, S::kMarine, 5, true, 4, Action::kSaw, kSPlaySaw3);
  set(kSPlaySaw3, S::kMarine, 5, true, 0, Action::kSawRefire, kSPlaySaw2);
  set(kSPlayPain, S::kMarine, 6, false, 4, Action::kNone, kSPlayPain2);
  set(kSPlayPain2, S::kMarine, 6, false, 4, Action::kPain, kSPlayRun1);
  // Imp fireball: BAL1 A/B in flight, C-E explosion, all full bright.
  set(kSTrooShot1, S::kImpBall, 0, true, 4, Action::kNone, kSTrooShot2);
  set(kSTrooShot2, S::kImpBall, 1, true, 4, Action::kNone, kSTrooShot1);
  set(kSTrooShotX1, S::kImpBall, 2, true, 6, Action::kNone, kSTrooShotX2);
  set(kSTrooShotX2, S::kImpBall, 3, true, 6, Action::kNone, kSTrooShotX3);
  set(kSTrooShotX3, S::kImpBall, 4, true, 6, Action::kNone, kSNull);
  // Bullet puff PUFF A (bright) - D, blood BLUD C, B, A.
  set(kSPuff1, S::kPuff, 0, true, 4, Action::kNone, kSPuff2);
  set(kSPuff2, S::kPuff, 1, false, 4, Action::kNone, kSPuff3);
  set(kSPuff3, S::kPuff, 2, false, 4, Action::kNone, kSPuff4);
  set(kSPuff4, S::kPuff, 3, false, 4, Action::kNone, kSNull);
  set(kSBlood1, S::kBlood, 2, false, 8, Action::kNone, kSBlood2);
  set(kSBlood2, S::kBlood, 1, false, 8, Action::kNone, kSBlood3);
  set(kSBlood3, S::kBlood, 0, false, 8, Action::kNone, kSNull);
  set(kSMedi, S::kMedikit, 0, false, -1, Action::kNone, kSMedi);
  // Pistol (PISG A 1 raise / ready; A 4, B 6 fire, C 4, B 5 refire; flash PISF A 7, +1 light).
  set(kSPistolUp, S::kPuff, 0, false, 1, Action::kRaise, kSPistolUp);
  set(kSPistolReady, S::kPuff, 0, false, 1, Action::kWeaponReady, kSPistolReady);
  set(kSPistol1, S::kPuff, 0, false, 4, Action::kNone, kSPistol2);
  set(kSPistol2, S::kPuff, 1, false, 6, Action::kFirePistol, kSPistol3);
  set(kSPistol3, S::kPuff, 2, false, 4, Action::kNone, kSPistol4);
  set(kSPistol4, S::kPuff, 1, false, 5, Action::kReFire, kSPistolReady);
  set(kSPistolFlash, S::kPuff, 0, true, 7, Action::kLight1, kSLightDone);
  set(kSLightDone, S::kPuff, 0, false, 0, Action::kLight0, kSNull);
  return t;
}();

/// Per-kind constants (Doom's mobjinfo_t): the states A_Look / A_Chase / P_DamageMobj switch to,
/// and the body (section 1.4).
struct KindInfo {
  StateId spawn, see, melee, missile, pain;
  double radius, height, speed;
  int mass, painchance, spawnhealth;
};

inline constexpr KindInfo kind_info(MobjKind k) {
  switch (k) {
    case MobjKind::kCacodemon: return {kSHeadStnd, kSNull, kSNull, kSNull, kSNull, 31, 56, 8, 400, 128, 400};
    case MobjKind::kImp: return {kSTrooStnd, kSTrooRun1, kSTrooAtk1, kSTrooAtk1, kSTrooPain, 20, 56, 8, 100, 200, 60};
    case MobjKind::kDemon: return {kSSargStnd, kSSargRun1, kSSargAtk1, kSNull, kSSargPain, 30, 56, 10, 400, 180, 150};
    case MobjKind::kMarine: return {kSPlayStnd, kSPlayRun1, kSPlaySaw1, kSNull, kSPlayPain, 16, 56, 8, 100, 160, 100};
    case MobjKind::kImpBall: return {kSTrooShot1, kSNull, kSNull, kSNull, kSNull, 6, 8, 10, 100, 0, 1000};
    case MobjKind::kMedikit: return {kSMedi, kSNull, kSNull, kSNull, kSNull, 20, 16, 0, 100, 0, 1000};
    case MobjKind::kPuff: return {kSPuff1, kSNull, kSNull, kSNull, kSNull, 20, 16, 0, 100, 0, 1000};
    case MobjKind::kBlood: return {kSBlood1, kSNull, kSNull, kSNull, kSNull, 20, 16, 0, 100, 0, 1000};
  }
  return {};
}

/// Pistol psprite constants (Doom p_pspr.c; WEAPONTOP as the spec's 1.2 gives it).
inline constexpr double kWeaponBottom = 128.0;
inline constexpr double kWeaponTop = 32.375;
inline constexpr double kRaiseSpeed = 6.0;

/// BAM angles (Doom angle_t: 2^32 per circle, counter-clockwise from east).
inline constexpr std::uint32_t kAng45 = 0x20000000u;
inline constexpr std::uint32_t kAng90 = 0x40000000u;
inline constexpr std::uint32_t kAng180 = 0x80000000u;
inline constexpr std::uint32_t kAng270 = 0xC0000000u;

inline double bam_to_rad(std::uint32_t a) { return static_cast<double>(a) * (std::numbers::pi / 2147483648.0); }

/// cos and sin of a BAM angle, exact at multiples of 90 degrees (the quadrant is applied by swaps
/// and sign changes, as Doom's finesine table is symmetric), so strafing at 0 degrees moves along y only.
inline void bam_cos_sin(std::uint32_t a, double& c, double& s) {
  const double r = static_cast<double>(a & 0x3FFFFFFFu) * (std::numbers::pi / 2147483648.0);
  const double c0 = (a & 0x3FFFFFFFu) ? std::cos(r) : 1.0;
  const double s0 = (a & 0x3FFFFFFFu) ? std::sin(r) : 0.0;
  switch (a >> 30) {
    case 0: c = c0; s = s0; break;
    case 1: c = -s0; s = c0; break;
    case 2: c = -c0; s = -s0; break;
    default: c = s0; s = -c0; break;
  }
}

/// R_PointToAngle2: the BAM angle from the origin to (dx, dy).
inline std::uint32_t point_to_angle(double dx, double dy) {
  if (dx == 0.0 && dy == 0.0) return 0;
  const double a = std::atan2(dy, dx) * (2147483648.0 / std::numbers::pi);  // -2^31 .. 2^31
  return static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(a)));
}

/// P_AproxDistance: |dx| + |dy| - min(|dx|, |dy|) / 2.
inline double aprox_distance(double dx, double dy) {
  dx = std::fabs(dx);
  dy = std::fabs(dy);
  return dx + dy - (dx < dy ? dx : dy) / 2;
}

}  // namespace tpg::vizdoom
