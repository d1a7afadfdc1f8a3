#pragma once
// The art the Doom renderer draws with (vizdoom-scenarios.md section 5): palettes, colormaps, wall
// textures, flats, the sprites of the eight SpriteIds with their rotations, the pistol psprites and
// the status-bar pictures. Loaded from freedoom2.wad when it is installed, else built in (flat colours
// and silhouettes of the same sizes, section 0), so tests and CI run without the WAD. A DoomArt is
// immutable after construction and shared read-only by any number of renderers and threads.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "tpg/envs/vizdoom/scene.hpp"
#include "tpg/envs/vizdoom/wad.hpp"

namespace tpg::vizdoom {

/// One frame of a sprite (R_InstallSpriteLump): either rotation 0 (the same picture from every side)
/// or eight rotations, 1 = front ... 5 = back, each a picture and whether it is drawn mirrored (the
/// second half of a lump name like HEADA2A8 is rotation 8 as the mirror of rotation 2).
struct SpriteFrame {
  bool rotates = false;
  std::array<std::int32_t, 8> picture{-1, -1, -1, -1, -1, -1, -1, -1};  ///< index for rotation r+1 (all equal if !rotates)
  std::array<bool, 8> flip{};
};

/// The layout of the fallback palette: index = ramp * 16 + shade, shade 0 brightest and 15 black, so
/// the ramp of a rendered index (index / 16) tells which art it came from, whatever the light.
enum class FallbackRamp : int {
  kGrey,        ///< status bar, puffs, medikit box, generic texture/flat
  kBrick,       ///< BRICK9
  kTan,         ///< TANROCK2, FLOOR0_5
  kBrownBrick,  ///< BRICK12
  kStone,       ///< GSTONE1
  kFloor,       ///< FLOOR0_1
  kCeiling,     ///< FLAT4, CEIL4_1
  kCrate,       ///< CRATOP1
  kRed,         ///< Cacodemon, blood, big digits
  kImpBrown,    ///< Imp
  kPink,        ///< Demon
  kGreen,       ///< marine, Cacodemon eye
  kOrange,      ///< fireball, muzzle flash, eyes, small yellow digits
  kNukage,      ///< NUKAGE1..3
  kBlue,
  kSkin,        ///< hands, status-bar face
};

/// Immutable art; see load_art, fallback_art and default_art.
class DoomArt {
 public:
  bool from_wad() const { return from_wad_; }
  /// The WAD path, or "built-in fallback art".
  std::string source() const { return source_; }

  /// PLAYPAL palette i (0 normal, 1..8 red, 9..12 gold, 13 green), clamped to 0..13.
  const Palette& palette(int i) const;
  /// Palette i as packed doubles R<<16 | G<<8 | B per index (the thesis's observation, section 0).
  const std::array<double, 256>& packed_palette(int i) const;
  /// COLORMAP map `level` (0 brightest .. 31 darkest, 32 invulnerability, 33 black), clamped.
  const Colormap& colormap(int level) const;

  /// Index of a wall texture by TEXTURE1 name (case-insensitive), or -1. The fallback art answers
  /// every name (unknown ones get a generic brick texture).
  int find_texture(std::string_view name) const;
  const Picture& texture(int index) const { return textures_.at(static_cast<std::size_t>(index)); }
  /// Index of a flat by name, or -1; the fallback answers every name.
  int find_flat(std::string_view name) const;
  /// 4096 palette indices, row-major (wad.hpp decode_flat).
  const std::vector<std::uint8_t>& flat(int index) const { return flats_.at(static_cast<std::size_t>(index)); }

  /// Frame `frame` (0 = 'A') of a sprite, or nullptr if the art has no such frame.
  const SpriteFrame* sprite_frame(SpriteId sprite, int frame) const;
  /// Number of frames of a sprite ('A' .. the last letter present).
  int sprite_frame_count(SpriteId sprite) const;
  const Picture& picture(int index) const { return pictures_.at(static_cast<std::size_t>(index)); }

  /// A weapon or status-bar picture by lump name (PISGA0, PISFA0, STBAR, STTNUM0, STFST01, ...), or nullptr.
  const Picture* named_picture(std::string_view name) const;

 private:
  friend struct ArtBuilder;
  DoomArt() = default;

  bool from_wad_ = false;
  std::string source_;
  std::vector<Palette> palettes_;
  std::vector<std::array<double, 256>> packed_;
  std::vector<Colormap> colormaps_;
  std::vector<Picture> textures_;
  std::unordered_map<std::string, int> texture_index_;
  std::vector<std::vector<std::uint8_t>> flats_;
  std::unordered_map<std::string, int> flat_index_;
  int default_texture_ = -1;  ///< answer to unknown names (fallback art only)
  int default_flat_ = -1;
  std::vector<Picture> pictures_;  ///< sprite pictures and the named pictures
  std::array<std::vector<SpriteFrame>, kSpriteCount> sprites_;
  std::unordered_map<std::string, int> named_;
};

/// The wall textures of the five maps (vizdoom-scenarios.md section 5), which load_art always loads.
inline constexpr std::array<std::string_view, 4> kScenarioTextures{"BRICK9", "TANROCK2", "BRICK12", "GSTONE1"};

/// Loads palettes, colormaps, the kScenarioTextures plus `extra_textures` (TEXTURE1 names; composing
/// all 903 would cost ~30 MB and a tenth of a second), all flats, the eight sprites, the pistol and the
/// status bar from a WAD; throws std::runtime_error naming the file and lump on any problem.
std::shared_ptr<const DoomArt> load_art(const std::string& wad_path, std::span<const std::string> extra_textures = {});
/// Built-in art: a synthetic 16-ramp palette with a colormap that fades each ramp (so distance
/// shading works), brick/tile patterns in distinct colours, and coloured silhouettes with the sizes
/// and offsets of the Freedoom sprites. Built once; thread-safe.
std::shared_ptr<const DoomArt> fallback_art();
/// $TPG_FREEDOOM_WAD if set ("none" forces the fallback), else /usr/share/games/doom/freedoom2.wad if
/// readable, else fallback_art(). Loaded once, thread-safe; throws if $TPG_FREEDOOM_WAD names a bad file.
std::shared_ptr<const DoomArt> default_art();

/// Where Debian's freedoom package installs the Freedoom: Phase 2 IWAD.
inline constexpr const char* kSystemFreedoomWad = "/usr/share/games/doom/freedoom2.wad";

}  // namespace tpg::vizdoom
