// Action spaces are checked where they are built (issue 31): no space reaches OutputMapping that a
// decision cannot be mapped into (Discrete(0) was a modulo by zero, SIGFPE).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "test_util.hpp"
#include "tpg/envs/spaces.hpp"
#include "tpg/eval/output_mapping.hpp"

using namespace tpg;

TEST(ActionSpaceChecks, FactoriesRefuseSpacesNoDecisionMapsInto) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(test::thrown<std::invalid_argument>([] { ActionSpace::discrete(0); }),
            "action_space.n = 0; expected an integer >= 1");
  EXPECT_EQ(test::thrown<std::invalid_argument>([] { ActionSpace::discrete(-5, "env.action_space"); }),
            "env.action_space.n = -5; expected an integer >= 1");
  EXPECT_EQ(test::thrown<std::invalid_argument>([] { ActionSpace::multi_button(0); }),
            "action_space.n = 0; expected an integer in [1, 64] (the buttons of a 64-bit mask)");
  EXPECT_EQ(test::thrown<std::invalid_argument>([] { ActionSpace::multi_button(65); }),
            "action_space.n = 65; expected an integer in [1, 64] (the buttons of a 64-bit mask)");
  EXPECT_EQ(test::thrown<std::invalid_argument>([] { ActionSpace::multi_button(-1); }),
            "action_space.n = -1; expected an integer in [1, 64] (the buttons of a 64-bit mask)");
  EXPECT_EQ(test::thrown<std::invalid_argument>([] { ActionSpace::box({}, {}); }),
            "action_space: low and high are empty; expected at least one dimension");
  EXPECT_EQ(test::thrown<std::invalid_argument>([] {
              ActionSpace::box({0.0, 0.0}, {1.0});
            }),
            "action_space: low has 2 values and high 1; expected bounds of equal length");
  EXPECT_EQ(test::thrown<std::invalid_argument>([&] { ActionSpace::box({nan}, {1.0}); }),
            "action_space.low[0] = nan; expected a finite number");
  EXPECT_EQ(test::thrown<std::invalid_argument>([&] {
              ActionSpace::box({0.0, 0.0}, {1.0, inf});
            }),
            "action_space.high[1] = inf; expected a finite number");
  EXPECT_EQ(test::thrown<std::invalid_argument>([] {
              ActionSpace::box({0.0, 2.0}, {1.0, 1.5});
            }),
            "action_space: low[1] = 2 > high[1] = 1.5; expected low <= high");
  // The limits themselves are spaces.
  EXPECT_EQ(ActionSpace::discrete(1).n, 1);
  EXPECT_EQ(ActionSpace::multi_button(64).dim, 64u);
  EXPECT_EQ(ActionSpace::box({1.0}, {1.0}).dim, 1u);
}

TEST(ActionSpaceChecks, OutputMappingRefusesASpaceBuiltByHand) {
  ActionSpace zero;  // the default: Discrete with n = 0
  EXPECT_EQ(test::thrown<std::invalid_argument>([&] { OutputMapping m(zero); }),
            "action_space.n = 0; expected an integer >= 1");
  ActionSpace buttons = ActionSpace::multi_button(4);
  buttons.dim = 65;
  buttons.n = 66;
  EXPECT_THROW(OutputMapping{buttons}, std::invalid_argument);
  ActionSpace box = ActionSpace::box({-1.0}, {1.0});
  box.dim = 2;  // the bounds say 1
  EXPECT_THROW(OutputMapping{box}, std::invalid_argument);
  EXPECT_THROW(OutputMapping::discrete_from_register(1.0, 0), std::invalid_argument);
  // A checked Discrete(1) maps every register to action 0.
  OutputMapping one(ActionSpace::discrete(1));
  const double r = 7.5;
  const Decision d{0, &r, 0};
  EXPECT_EQ(one.map(d).discrete, 0);
}
