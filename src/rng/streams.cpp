#include "tpg/rng/streams.hpp"

#include <array>

namespace tpg {

Rng make_stream(std::uint64_t run_seed, Purpose purpose, std::uint64_t generation, std::uint64_t index) {
  const std::array<std::uint32_t, 7> key{
      static_cast<std::uint32_t>(run_seed),         static_cast<std::uint32_t>(run_seed >> 32),
      static_cast<std::uint32_t>(purpose),          static_cast<std::uint32_t>(generation),
      static_cast<std::uint32_t>(generation >> 32), static_cast<std::uint32_t>(index),
      static_cast<std::uint32_t>(index >> 32)};
  return Rng(SeedSequence(key));
}

std::uint64_t training_episode_seed(std::uint64_t run_seed, std::uint64_t generation, std::uint64_t slot) {
  Rng rng = make_stream(run_seed, Purpose::kEpisodeSeeds, generation, slot);
  return kTrainSeedBase + (rng.next_uint64() % kTrainSeedBase);
}

std::uint64_t sbb_episode_seed(std::uint64_t run_seed, std::uint64_t phase, std::uint64_t phase_generation,
                               std::uint64_t slot, std::uint64_t e) {
  Rng rng = make_stream(run_seed, Purpose::kSbbPhase, phase, phase_generation * e + slot);
  return kTrainSeedBase + (rng.next_uint64() % kTrainSeedBase);
}

}  // namespace tpg
