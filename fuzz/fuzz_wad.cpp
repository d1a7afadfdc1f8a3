// libFuzzer harness for the WAD reader: the directory, PLAYPAL, COLORMAP, PNAMES + TEXTURE1, the
// composition of every texture, pictures and flats. Any exception other than the runtime_error of a
// refused file, any crash, sanitizer report, leak or hang is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "tpg/envs/vizdoom/wad.hpp"

using namespace tpg::vizdoom;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const Wad wad = Wad::from_bytes(std::vector<std::uint8_t>(data, data + size), "fuzz.wad");
    if (wad.find("PLAYPAL")) decode_playpal(wad.lump("PLAYPAL"), wad.source());
    if (wad.find("COLORMAP")) decode_colormap(wad.lump("COLORMAP"), wad.source());
    if (wad.find("PNAMES") && wad.find("TEXTURE1"))
      for (const TextureDef& def : decode_texture_defs(wad, "TEXTURE1")) {
        try {
          compose_texture(wad, def);
        } catch (const std::runtime_error&) {
        }
      }
    for (std::size_t i = 0; i < wad.lumps().size(); ++i) {
      try {
        decode_picture(wad.lump(i), wad.source(), wad.lumps()[i].name);
      } catch (const std::runtime_error&) {
      }
    }
    if (wad.find("F_START") && wad.find("F_END"))
      for (std::size_t i : wad.lumps_between("F_START", "F_END")) decode_flat(wad.lump(i), wad.source(), "flat");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
