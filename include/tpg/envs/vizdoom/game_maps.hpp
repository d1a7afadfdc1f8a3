#pragma once
// The five scenarios' maps (vizdoom-scenarios.md section 2): one sector each, walls wound with the
// sector on the right of a -> b (Doom's convention), heights, light and art names.

#include <cstdint>

#include "tpg/envs/vizdoom/scenario.hpp"
#include "tpg/envs/vizdoom/scene.hpp"

namespace tpg::vizdoom {

/// The map of scenario `s` under simulator version `sim` (the env parameter; docs/vizdoom.md).
DoomMap build_map(Scenario s, std::uint32_t sim = kSimLatest);

/// True when no two consecutive walls make a reflex corner, so that nothing inside the sector can
/// hide anything else from sight (line of sight is then never blocked).
bool map_is_convex(const DoomMap& m);

}  // namespace tpg::vizdoom
