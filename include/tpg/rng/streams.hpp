#pragma once
// Random streams keyed by (run seed, purpose, generation, index) (tpg-semantics.md section 8).
// Each stream is numpy's Generator(PCG64(SeedSequence([seed_lo, seed_hi, purpose, generation_lo,
// generation_hi, index_lo, index_hi]))), so any draw can be reproduced from Python, and no result
// depends on thread count, scheduling order or resume: there is no RNG state carried between
// generations, only keys.

#include <cstdint>

#include "tpg/rng/numpy_random.hpp"

namespace tpg {

/// What a stream is used for. Values are part of the file format: never renumber.
enum class Purpose : std::uint32_t {
  kInitialPopulation = 1,
  kEpisodeSeeds = 2,
  kSelection = 3,  ///< parent choice during refill
  kMutation = 4,   ///< one stream per child (index = child number in the generation)
  kRampancy = 5,
  kEvalSeeds = 6,              ///< post-training evaluation seeds
  kSbbPhase = 7,               ///< SBBr phase episode seeds (generation = phase, index = phase generation * e + slot)
  kHandover = 8,               ///< hand-over step of a mid-episode start (generation = phase, index as kSbbPhase)
  kEnvAction = 9,              ///< random policies
  kSbbInitialPopulation = 10,  ///< a phase's fresh SBBr population (generation = phase, index = team)
  kSbbMutation = 11,           ///< SBBr refill (generation = run generation, index = child)
  kMemoryWrite = 12,           ///< an episode's memory writes (seeded by the job's memory key)
  kMemoryKey = 13,             ///< memory keys of a batch's jobs (generation = run generation, index = job)
  kCurriculum = 14,            ///< the curriculum's task order (generation = pool cycle, index 0)
};

using Rng = NumpyGenerator;

/// The stream for (run_seed, purpose, generation, index).
Rng make_stream(std::uint64_t run_seed, Purpose purpose, std::uint64_t generation, std::uint64_t index = 0);

/// Training episode seeds live in [kTrainSeedBase, 2^32); the seeds of post-training evaluation
/// (`tpg eval --seed S`) are expected below it, so the two ranges are disjoint.
inline constexpr std::uint64_t kTrainSeedBase = 1ull << 31;

/// Episode seed for (generation, slot) of a run: the same for every agent of the generation
/// (common random numbers), different every generation, always >= kTrainSeedBase.
std::uint64_t training_episode_seed(std::uint64_t run_seed, std::uint64_t generation, std::uint64_t slot);

/// Episode seed of slot `slot` in generation `phase_generation` of SBBr phase `phase` (section 5):
/// the same for every SBBr agent of that generation, in [kTrainSeedBase, 2^32) like training seeds.
std::uint64_t sbb_episode_seed(std::uint64_t run_seed, std::uint64_t phase, std::uint64_t phase_generation,
                               std::uint64_t slot, std::uint64_t e);

}  // namespace tpg
