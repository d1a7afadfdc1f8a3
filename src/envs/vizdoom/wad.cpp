#include "tpg/envs/vizdoom/wad.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

namespace tpg::vizdoom {
namespace {

std::int32_t read_i32(std::span<const std::uint8_t> d, std::size_t at) {
  const std::uint32_t v = std::uint32_t{d[at]} | std::uint32_t{d[at + 1]} << 8 | std::uint32_t{d[at + 2]} << 16 |
                          std::uint32_t{d[at + 3]} << 24;
  return static_cast<std::int32_t>(v);
}

std::int16_t read_i16(std::span<const std::uint8_t> d, std::size_t at) {
  return static_cast<std::int16_t>(std::uint16_t{d[at]} | std::uint16_t(d[at + 1] << 8));
}

/// An 8-byte, NUL-padded lump name, upper-cased (Doom compares names case-insensitively).
std::string read_name(std::span<const std::uint8_t> d, std::size_t at) {
  std::string s;
  for (std::size_t i = 0; i < 8 && d[at + i] != 0; ++i) {
    s.push_back(static_cast<char>(std::toupper(d[at + i])));
  }
  return s;
}

std::string upper(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return r;
}

[[noreturn]] void fail(std::string_view file, std::string_view lump, const std::string& what) {
  throw std::runtime_error(fmt::format("WAD '{}', lump '{}': {}", file, lump, what));
}

}  // namespace

Wad Wad::open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(fmt::format("WAD '{}': cannot open the file", path));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || st.st_size < 12) {
    ::close(fd);
    fail(path, "(header)", "expected a file of at least 12 bytes");
  }
  const std::size_t size = static_cast<std::size_t>(st.st_size);
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) throw std::runtime_error(fmt::format("WAD '{}': cannot map the file", path));
  std::shared_ptr<const void> storage(map, [size](const void* p) { ::munmap(const_cast<void*>(p), size); });
  return parse(std::move(storage), std::span<const std::uint8_t>(static_cast<const std::uint8_t*>(map), size), path);
}

Wad Wad::from_bytes(std::vector<std::uint8_t> bytes, std::string source) {
  auto owned = std::make_shared<const std::vector<std::uint8_t>>(std::move(bytes));
  const std::span<const std::uint8_t> view(*owned);
  return parse(std::move(owned), view, std::move(source));
}

Wad Wad::parse(std::shared_ptr<const void> storage, std::span<const std::uint8_t> d, std::string source) {
  Wad w;
  w.source_ = std::move(source);
  w.storage_ = std::move(storage);
  w.bytes_ = d;
  if (d.size() < 12) fail(w.source_, "(header)", fmt::format("expected a 12-byte header, the file has {} bytes", d.size()));
  if (std::memcmp(d.data(), "IWAD", 4) == 0) {
    w.iwad_ = true;
  } else if (std::memcmp(d.data(), "PWAD", 4) != 0) {
    fail(w.source_, "(header)", "expected the magic 'IWAD' or 'PWAD'");
  }
  const std::int32_t count = read_i32(d, 4);
  const std::int32_t dir = read_i32(d, 8);
  if (count < 0 || dir < 0 || std::uint64_t(dir) + std::uint64_t(count) * 16 > d.size()) {
    fail(w.source_, "(directory)",
         fmt::format("{} entries at offset {} do not fit in the file's {} bytes", count, dir, d.size()));
  }
  w.lumps_.reserve(static_cast<std::size_t>(count));
  for (std::int32_t i = 0; i < count; ++i) {
    const std::size_t at = static_cast<std::size_t>(dir) + static_cast<std::size_t>(i) * 16;
    WadLump l;
    const std::int32_t off = read_i32(d, at);
    const std::int32_t size = read_i32(d, at + 4);
    l.name = read_name(d, at + 8);
    if (off < 0 || size < 0 || std::uint64_t(off) + std::uint64_t(size) > d.size()) {
      fail(w.source_, l.name, fmt::format("directory entry {} points at bytes {}..{} outside the file's {} bytes", i,
                                          off, std::int64_t(off) + size, d.size()));
    }
    l.offset = static_cast<std::uint32_t>(off);
    l.size = static_cast<std::uint32_t>(size);
    w.last_[l.name] = w.lumps_.size();
    w.lumps_.push_back(std::move(l));
  }
  return w;
}

std::optional<std::size_t> Wad::find(std::string_view name) const {
  const auto it = last_.find(upper(name));
  if (it == last_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::size_t> Wad::find_between(std::string_view name, std::string_view start,
                                              std::string_view end) const {
  const auto s = find(start);
  const auto e = find(end);
  if (!s || !e || *e <= *s) return std::nullopt;
  const auto last = find(name);
  if (!last) return std::nullopt;
  if (*last > *s && *last < *e) return last;
  const std::string n = upper(name);
  for (std::size_t i = *e; i-- > *s + 1;) {
    if (lumps_[i].name == n) return i;
  }
  return std::nullopt;
}

std::vector<std::size_t> Wad::lumps_between(std::string_view start, std::string_view end) const {
  const std::string s = upper(start), e = upper(end);
  std::size_t i = 0;
  while (i < lumps_.size() && lumps_[i].name != s) ++i;
  if (i == lumps_.size()) fail(source_, s, fmt::format("expected the marker lump (a range {}..{})", s, e));
  std::vector<std::size_t> out;
  for (++i; i < lumps_.size() && lumps_[i].name != e; ++i) {
    const std::string& n = lumps_[i].name;
    const bool marker = n.size() > 6 && (n.ends_with("_START") || n.ends_with("_END"));
    if (lumps_[i].size > 0 && !marker) out.push_back(i);
  }
  if (i == lumps_.size()) fail(source_, e, fmt::format("expected the end marker after {}", s));
  return out;
}

std::span<const std::uint8_t> Wad::lump(std::size_t index) const {
  const WadLump& l = lumps_.at(index);
  return bytes_.subspan(l.offset, l.size);
}

std::span<const std::uint8_t> Wad::lump(std::string_view name) const {
  const auto i = find(name);
  if (!i) fail(source_, upper(name), "missing (no lump of that name in the directory)");
  return lump(*i);
}

void Picture::compute_column_extents() {
  col_top.assign(static_cast<std::size_t>(width), static_cast<std::uint16_t>(height));
  col_bottom.assign(static_cast<std::size_t>(width), 0);
  for (int x = 0; x < width; ++x) {
    const std::uint8_t* o = opaque.data() + static_cast<std::size_t>(x) * static_cast<std::size_t>(height);
    int t = 0;
    while (t < height && !o[t]) ++t;
    int b = height;
    while (b > t && !o[b - 1]) --b;
    col_top[static_cast<std::size_t>(x)] = static_cast<std::uint16_t>(t);
    col_bottom[static_cast<std::size_t>(x)] = static_cast<std::uint16_t>(b);
  }
}

Picture decode_picture(std::span<const std::uint8_t> d, std::string_view file, std::string_view lump) {
  if (d.size() < 8) fail(file, lump, fmt::format("expected a picture header of 8 bytes, the lump has {}", d.size()));
  Picture p;
  p.width = read_i16(d, 0);
  p.height = read_i16(d, 2);
  p.left_offset = read_i16(d, 4);
  p.top_offset = read_i16(d, 6);
  if (p.width <= 0 || p.height <= 0 || p.width > kMaxPictureSide || p.height > kMaxPictureSide) {
    fail(file, lump,
         fmt::format("expected a picture of positive size up to {}, got {}x{}", kMaxPictureSide, p.width, p.height));
  }
  const std::size_t w = static_cast<std::size_t>(p.width), h = static_cast<std::size_t>(p.height);
  if (d.size() < 8 + 4 * w) fail(file, lump, fmt::format("truncated: {} column offsets do not fit in {} bytes", w, d.size()));
  p.pixels.assign(w * h, 0);
  p.opaque.assign(w * h, 0);
  for (std::size_t x = 0; x < w; ++x) {
    std::size_t at = static_cast<std::uint32_t>(read_i32(d, 8 + 4 * x));
    int top = -1;
    for (;;) {
      if (at >= d.size()) fail(file, lump, fmt::format("truncated or corrupt: column {} runs past the lump's end", x));
      const int delta = d[at];
      if (delta == 0xFF) break;
      if (at + 3 > d.size()) fail(file, lump, fmt::format("truncated: post header of column {}", x));
      // Tall patches (DeePsea): a delta not above the previous post's top is relative to it.
      top = delta <= top ? top + delta : delta;
      const std::size_t len = d[at + 1];
      if (at + 3 + len + 1 > d.size()) fail(file, lump, fmt::format("truncated: post of {} pixels in column {}", len, x));
      for (std::size_t i = 0; i < len; ++i) {
        const std::size_t y = static_cast<std::size_t>(top) + i;
        if (y < h) {
          p.pixels[x * h + y] = d[at + 3 + i];
          p.opaque[x * h + y] = 1;
        }
      }
      at += len + 4;
    }
  }
  p.compute_column_extents();
  return p;
}

std::vector<std::uint8_t> decode_flat(std::span<const std::uint8_t> d, std::string_view file, std::string_view lump) {
  if (d.size() < kFlatSize * kFlatSize) {
    fail(file, lump, fmt::format("expected a 64x64 flat of 4096 bytes, the lump has {}", d.size()));
  }
  return {d.begin(), d.begin() + kFlatSize * kFlatSize};
}

std::vector<Palette> decode_playpal(std::span<const std::uint8_t> d, std::string_view file) {
  if (d.size() < std::size_t{768} * kPlaypalCount) {
    fail(file, "PLAYPAL", fmt::format("expected {} palettes of 768 bytes, the lump has {} bytes", kPlaypalCount, d.size()));
  }
  std::vector<Palette> out(kPlaypalCount);
  for (int i = 0; i < kPlaypalCount; ++i) std::copy_n(d.begin() + i * 768, 768, out[static_cast<std::size_t>(i)].begin());
  return out;
}

std::vector<Colormap> decode_colormap(std::span<const std::uint8_t> d, std::string_view file) {
  if (d.size() < std::size_t{256} * kColormapCount) {
    fail(file, "COLORMAP", fmt::format("expected {} maps of 256 bytes, the lump has {} bytes", kColormapCount, d.size()));
  }
  std::vector<Colormap> out(kColormapCount);
  for (int i = 0; i < kColormapCount; ++i) std::copy_n(d.begin() + i * 256, 256, out[static_cast<std::size_t>(i)].begin());
  return out;
}

std::vector<TextureDef> decode_texture_defs(const Wad& wad, std::string_view texture_lump) {
  const auto pn = wad.lump("PNAMES");
  if (pn.size() < 4) fail(wad.source(), "PNAMES", "expected a 4-byte count");
  const std::int32_t np = read_i32(pn, 0);
  if (np < 0 || 4 + std::size_t(np) * 8 > pn.size()) {
    fail(wad.source(), "PNAMES", fmt::format("truncated: {} names do not fit in {} bytes", np, pn.size()));
  }
  std::vector<std::string> pnames(static_cast<std::size_t>(np));
  for (std::size_t i = 0; i < pnames.size(); ++i) pnames[i] = read_name(pn, 4 + 8 * i);

  const auto tx = wad.lump(texture_lump);
  const std::string tname = upper(texture_lump);
  if (tx.size() < 4) fail(wad.source(), tname, "expected a 4-byte count");
  const std::int32_t nt = read_i32(tx, 0);
  if (nt < 0 || 4 + std::size_t(nt) * 4 > tx.size()) {
    fail(wad.source(), tname, fmt::format("truncated: {} offsets do not fit in {} bytes", nt, tx.size()));
  }
  std::vector<TextureDef> defs;
  defs.reserve(static_cast<std::size_t>(nt));
  for (std::int32_t i = 0; i < nt; ++i) {
    const std::int32_t off = read_i32(tx, 4 + 4 * static_cast<std::size_t>(i));
    // maptexture_t: name[8], masked(4), width(2), height(2), columndirectory(4), patchcount(2), then
    // mappatch_t of 10 bytes: originx, originy, patch, stepdir, colormap.
    if (off < 0 || std::size_t(off) + 22 > tx.size()) {
      fail(wad.source(), tname, fmt::format("texture {} at offset {} lies outside the lump", i, off));
    }
    const std::size_t at = static_cast<std::size_t>(off);
    TextureDef t;
    t.name = read_name(tx, at);
    t.width = read_i16(tx, at + 12);
    t.height = read_i16(tx, at + 14);
    const int count = read_i16(tx, at + 20);
    if (t.width <= 0 || t.height <= 0 || count < 0 || at + 22 + std::size_t(count) * 10 > tx.size()) {
      fail(wad.source(), tname, fmt::format("texture '{}' is corrupt ({}x{}, {} patches)", t.name, t.width, t.height, count));
    }
    // A composed texture costs 2 bytes a pixel whatever its patches cover, and each patch placed on it
    // up to its area, so size and patch count are bounded (Freedoom: 1024x128 and 64 at most).
    if (t.width > kMaxTextureSide || t.height > kMaxTextureSide) {
      fail(wad.source(), tname,
           fmt::format("texture '{}' is {}x{}; expected at most {}x{}", t.name, t.width, t.height, kMaxTextureSide,
                       kMaxTextureSide));
    }
    if (count > kMaxTexturePatches) {
      fail(wad.source(), tname,
           fmt::format("texture '{}' has {} patches; expected at most {}", t.name, count, kMaxTexturePatches));
    }
    for (int k = 0; k < count; ++k) {
      const std::size_t pa = at + 22 + static_cast<std::size_t>(k) * 10;
      const int patch = read_i16(tx, pa + 4);
      if (patch < 0 || patch >= np) {
        fail(wad.source(), tname, fmt::format("texture '{}' uses patch number {}, PNAMES has {}", t.name, patch, np));
      }
      t.patches.push_back({read_i16(tx, pa), read_i16(tx, pa + 2), pnames[static_cast<std::size_t>(patch)]});
    }
    defs.push_back(std::move(t));
  }
  return defs;
}

Picture decode_patch(const Wad& wad, const std::string& name, std::string_view for_texture) {
  auto idx = wad.find_between(name, "P_START", "P_END");
  if (!idx) idx = wad.find(name);
  if (!idx) fail(wad.source(), name, fmt::format("missing: patch of texture '{}'", for_texture));
  return decode_picture(wad.lump(*idx), wad.source(), name);
}

Picture compose_texture(const Wad& wad, const TextureDef& def) {
  Picture last;
  return compose_texture(def, [&](const std::string& name) -> const Picture& {
    last = decode_patch(wad, name, def.name);
    return last;
  });
}

Picture compose_texture(const TextureDef& def, const std::function<const Picture&(const std::string&)>& patch) {
  Picture t;
  t.width = def.width;
  t.height = def.height;
  const std::size_t h = static_cast<std::size_t>(def.height);
  t.pixels.assign(static_cast<std::size_t>(def.width) * h, 0);
  t.opaque.assign(t.pixels.size(), 0);
  for (const TextureDef::Patch& pd : def.patches) {
    const Picture& p = patch(pd.patch_name);
    // Only the part of the patch that lands on the texture is visited (a patch may be far larger).
    const int x0 = std::max(0, -pd.origin_x), x1 = std::min(p.width, def.width - pd.origin_x);
    const int y0 = std::max(0, -pd.origin_y), y1 = std::min(p.height, def.height - pd.origin_y);
    for (int x = x0; x < x1; ++x) {
      const int tx = pd.origin_x + x;
      for (int y = y0; y < y1; ++y) {
        const int ty = pd.origin_y + y;
        const std::size_t src = static_cast<std::size_t>(x) * static_cast<std::size_t>(p.height) + static_cast<std::size_t>(y);
        if (!p.opaque[src]) continue;
        const std::size_t dst = static_cast<std::size_t>(tx) * h + static_cast<std::size_t>(ty);
        t.pixels[dst] = p.pixels[src];
        t.opaque[dst] = 1;
      }
    }
  }
  t.compute_column_extents();
  return t;
}

}  // namespace tpg::vizdoom
