#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <set>
#include <vector>

#include "tpg/rng/numpy_random.hpp"
#include "tpg/rng/streams.hpp"

TEST(NumpyRandom, StateRoundTrip) {
  tpg::NumpyGenerator g(42);
  g.next_uint32();
  tpg::NumpyGenerator h;
  h.set_state_hex(g.state_hex());
  EXPECT_EQ(g, h);
  EXPECT_EQ(g.next_uint64(), h.next_uint64());
}

// --- keyed streams (tpg-semantics.md section 8)

namespace {

std::vector<std::uint64_t> draws(tpg::Rng rng, int n = 4) {
  std::vector<std::uint64_t> out;
  for (int k = 0; k < n; ++k) out.push_back(rng.next_uint64());
  return out;
}

}  // namespace

TEST(Streams, MatchNumpySeedSequenceOfTheSevenKeyWords) {
  // Reference values from numpy 1.24.2:
  // clang-format off
  // /usr/bin/python3 -c "import numpy as np; k=lambda s,p,g,i:[s&0xffffffff,s>>32,p,g&0xffffffff,g>>32,i&0xffffffff,i>>32]; [print(np.random.Generator(np.random.PCG64(np.random.SeedSequence(k(*a)))).bit_generator.random_raw(3)) for a in [(0,1,0,0),(42,4,7,3),(0x123456789ABCDEF0,9,(1<<40)+5,(1<<33)+11)]]"
  // clang-format on
  EXPECT_EQ(draws(tpg::make_stream(0, tpg::Purpose::kInitialPopulation, 0, 0), 3),
            (std::vector<std::uint64_t>{11294912537145057823ull, 9291525643351784964ull, 9732765260952340245ull}));
  EXPECT_EQ(draws(tpg::make_stream(42, tpg::Purpose::kMutation, 7, 3), 3),
            (std::vector<std::uint64_t>{15275065421799873985ull, 4717717489913374275ull, 917656980690118221ull}));
  EXPECT_EQ(
      draws(tpg::make_stream(0x123456789ABCDEF0ull, tpg::Purpose::kEnvAction, (1ull << 40) + 5, (1ull << 33) + 11), 3),
      (std::vector<std::uint64_t>{2747633869335525368ull, 6093734548397982244ull, 16538986902140810107ull}));
}

TEST(Streams, SameKeyGivesTheSameDraws) {
  EXPECT_EQ(draws(tpg::make_stream(7, tpg::Purpose::kSelection, 3, 9)),
            draws(tpg::make_stream(7, tpg::Purpose::kSelection, 3, 9)));
  EXPECT_EQ(tpg::make_stream(7, tpg::Purpose::kSelection, 3), tpg::make_stream(7, tpg::Purpose::kSelection, 3, 0));
}

TEST(Streams, ChangingAnyKeyComponentChangesTheDraws) {
  const std::uint64_t seed = 0x0000000500000003ull, gen = 0x0000000700000002ull, idx = 0x0000000b00000004ull;
  const auto base = draws(tpg::make_stream(seed, tpg::Purpose::kMutation, gen, idx));
  const std::array<std::vector<std::uint64_t>, 7> changed{
      draws(tpg::make_stream(seed + 1, tpg::Purpose::kMutation, gen, idx)),             // seed, low word
      draws(tpg::make_stream(seed + (1ull << 32), tpg::Purpose::kMutation, gen, idx)),  // seed, high word
      draws(tpg::make_stream(seed, tpg::Purpose::kRampancy, gen, idx)),                 // purpose
      draws(tpg::make_stream(seed, tpg::Purpose::kMutation, gen + 1, idx)),             // generation, low
      draws(tpg::make_stream(seed, tpg::Purpose::kMutation, gen + (1ull << 32), idx)),  // generation, high
      draws(tpg::make_stream(seed, tpg::Purpose::kMutation, gen, idx + 1)),             // index, low
      draws(tpg::make_stream(seed, tpg::Purpose::kMutation, gen, idx + (1ull << 32))),  // index, high
  };
  std::set<std::vector<std::uint64_t>> all{base};
  for (std::size_t k = 0; k < changed.size(); ++k) {
    EXPECT_NE(changed[k], base) << k;
    all.insert(changed[k]);
  }
  EXPECT_EQ(all.size(), 8u);
  // Swapped components are different keys too.
  EXPECT_NE(draws(tpg::make_stream(1, tpg::Purpose::kMutation, 2, 3)),
            draws(tpg::make_stream(1, tpg::Purpose::kMutation, 3, 2)));
}

TEST(Streams, TrainingEpisodeSeedsLieInTheTrainingRange) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t gen = 0; gen < 50; ++gen)
    for (std::uint64_t slot = 0; slot < 20; ++slot) {
      const std::uint64_t s = tpg::training_episode_seed(1234, gen, slot);
      EXPECT_GE(s, tpg::kTrainSeedBase);
      EXPECT_LT(s, 1ull << 32);
      seen.insert(s);
    }
  EXPECT_EQ(seen.size(), 1000u);  // different every generation and slot
  EXPECT_EQ(tpg::training_episode_seed(1234, 3, 4), tpg::training_episode_seed(1234, 3, 4));
  EXPECT_NE(tpg::training_episode_seed(1234, 3, 4), tpg::training_episode_seed(1235, 3, 4));
}

TEST(Streams, TrainingEpisodeSeedIsReproducibleFromPython) {
  // 2^31 + (first draw of stream (99, kEpisodeSeeds = 2, generation 5, slot 2)) mod 2^31:
  // clang-format off
  // /usr/bin/python3 -c "import numpy as np; r=np.random.Generator(np.random.PCG64(np.random.SeedSequence([99,0,2,5,0,2,0]))); print(2**31 + int(r.bit_generator.random_raw()) % 2**31)"
  // clang-format on
  EXPECT_EQ(tpg::training_episode_seed(99, 5, 2), 3175798674ull);
}
