#include <gtest/gtest.h>

#include "tpg/rng/numpy_random.hpp"

TEST(NumpyRandom, StateRoundTrip) {
  tpg::NumpyGenerator g(42);
  g.next_uint32();
  tpg::NumpyGenerator h;
  h.set_state_hex(g.state_hex());
  EXPECT_EQ(g, h);
  EXPECT_EQ(g.next_uint64(), h.next_uint64());
}
