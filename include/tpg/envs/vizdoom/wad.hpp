#pragma once
// A reader for Doom WAD files (IWAD/PWAD) and decoders for the lump formats the renderer needs
// (vizdoom-scenarios.md section 5): pictures in the column/post format, 64x64 raw flats, PLAYPAL,
// COLORMAP, and wall textures composed from TEXTURE1 + PNAMES. Every failure (missing file, truncated
// or corrupt lump, missing lump) throws std::runtime_error naming the file, the lump and what was
// expected, since a WAD is an input boundary (style.md "Errors and inputs").

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace tpg::vizdoom {

/// One directory entry: lump name (up to 8 characters, upper case as stored) and its bytes' place.
struct WadLump {
  std::string name;
  std::uint32_t offset = 0;
  std::uint32_t size = 0;
};

/// A WAD file, memory-mapped read-only (only the lumps used are paged in). Name look-ups return the last lump of that name, as Doom's
/// W_CheckNumForName does (later lumps override earlier ones).
class Wad {
 public:
  /// Reads and validates the header and directory of `path`.
  static Wad open(const std::string& path);
  /// Parses WAD bytes already in memory; `source` names them in error messages.
  static Wad from_bytes(std::vector<std::uint8_t> bytes, std::string source);

  const std::string& source() const { return source_; }
  bool is_iwad() const { return iwad_; }
  const std::vector<WadLump>& lumps() const { return lumps_; }

  /// Index of the last lump called `name` (case-insensitive), if any.
  std::optional<std::size_t> find(std::string_view name) const;
  /// Index of the last lump called `name` strictly between the markers `start` and `end` (e.g.
  /// "S_START"/"S_END"); nullopt if the markers or the lump are absent.
  std::optional<std::size_t> find_between(std::string_view name, std::string_view start, std::string_view end) const;
  /// Indices of the lumps strictly between the first `start` marker and the following `end`
  /// marker; nested markers (F1_START ...) and empty lumps are left out. Throws if `start` is absent.
  std::vector<std::size_t> lumps_between(std::string_view start, std::string_view end) const;

  std::span<const std::uint8_t> lump(std::size_t index) const;
  /// The bytes of the last lump called `name`; throws naming the file and the lump if absent.
  std::span<const std::uint8_t> lump(std::string_view name) const;

 private:
  static Wad parse(std::shared_ptr<const void> storage, std::span<const std::uint8_t> bytes, std::string source);

  std::string source_;
  bool iwad_ = false;
  std::shared_ptr<const void> storage_;  ///< the mapping or the vector that owns the bytes
  std::span<const std::uint8_t> bytes_;
  std::vector<WadLump> lumps_;
  std::unordered_map<std::string, std::size_t> last_;  ///< name -> index of its last lump
};

/// A decoded picture (or composed texture), stored column-major for the column renderers:
/// pixel (x, y) is pixels[x * height + y]; opaque[] is 1 where a post covers the pixel.
struct Picture {
  int width = 0;
  int height = 0;
  int left_offset = 0;  ///< Doom's leftoffset: the picture's origin is this many pixels right of its left edge
  int top_offset = 0;   ///< Doom's topoffset: the origin is this many pixels below its top edge
  std::vector<std::uint8_t> pixels;
  std::vector<std::uint8_t> opaque;
  std::vector<std::uint16_t> col_top;     ///< first opaque row of each column (== height if empty)
  std::vector<std::uint16_t> col_bottom;  ///< one past the last opaque row of each column

  /// Fills col_top/col_bottom from `opaque`.
  void compute_column_extents();
};

using Palette = std::array<std::uint8_t, 768>;  ///< 256 RGB triples
using Colormap = std::array<std::uint8_t, 256>;

inline constexpr int kPlaypalCount = 14;   ///< normal, red 1..8, gold 9..12, green 13
inline constexpr int kColormapCount = 34;  ///< 32 light levels, invulnerability, black
inline constexpr int kFlatSize = 64;
/// Largest picture (patch, sprite) side, composed wall texture side and patches per texture a WAD may
/// declare (docs/vizdoom.md): Freedoom's largest texture is 1024x128 and its most patched one has 64.
/// A 1024x1024 texture costs 2 MB once composed, and composing it touches at most 256 x 1024 x 1024 pixels.
inline constexpr int kMaxPictureSide = 4096;
inline constexpr int kMaxTextureSide = 1024;
inline constexpr int kMaxTexturePatches = 256;

/// Decodes a picture lump (header w, h, leftoffset, topoffset; column offsets; posts). `file` and
/// `lump` name it in errors.
Picture decode_picture(std::span<const std::uint8_t> data, std::string_view file, std::string_view lump);
/// A flat: 4096 raw palette indices, row-major (row = -world y & 63, column = world x & 63).
std::vector<std::uint8_t> decode_flat(std::span<const std::uint8_t> data, std::string_view file, std::string_view lump);
std::vector<Palette> decode_playpal(std::span<const std::uint8_t> data, std::string_view file);
std::vector<Colormap> decode_colormap(std::span<const std::uint8_t> data, std::string_view file);

/// One TEXTURE1 entry as stored: name, size and the patches placed on it.
struct TextureDef {
  struct Patch {
    int origin_x = 0;
    int origin_y = 0;
    std::string patch_name;  ///< resolved through PNAMES
  };
  std::string name;
  int width = 0;
  int height = 0;
  std::vector<Patch> patches;
};

/// Parses TEXTURE1 (or TEXTURE2) with the names of PNAMES.
std::vector<TextureDef> decode_texture_defs(const Wad& wad, std::string_view texture_lump = "TEXTURE1");
/// Composes one texture from its patches (column-major, as Picture; uncovered pixels stay 0 and not opaque).
Picture compose_texture(const Wad& wad, const TextureDef& def);
/// The same with the patches supplied by `patch(name)` (e.g. from a cache; load time only).
Picture compose_texture(const TextureDef& def, const std::function<const Picture&(const std::string&)>& patch);
/// Decodes the patch `name` (P_START..P_END first, else anywhere), throwing if absent.
Picture decode_patch(const Wad& wad, const std::string& name, std::string_view for_texture);

}  // namespace tpg::vizdoom
