#include "tpg/envs/spaces.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace tpg {

ActionSpace ActionSpace::box(std::vector<double> low, std::vector<double> high, std::string_view what) {
  ActionSpace s;
  s.kind = SpaceKind::kBox;
  s.dim = low.size();
  s.low = std::move(low);
  s.high = std::move(high);
  check_action_space(s, what);
  return s;
}

ActionSpace ActionSpace::discrete(std::int64_t n, std::string_view what) {
  ActionSpace s;
  s.kind = SpaceKind::kDiscrete;
  s.dim = 1;
  s.n = n;
  check_action_space(s, what);
  return s;
}

ActionSpace ActionSpace::multi_button(std::int64_t buttons, std::string_view what, bool combinations) {
  if (buttons < 1 || buttons > kMaxButtons)
    throw std::invalid_argument(fmt::format("{}.n = {}; expected an integer in [1, {}] (the buttons of a {}-bit mask)",
                                            what, buttons, kMaxButtons, kMaxButtons));
  ActionSpace s;
  s.kind = SpaceKind::kMultiButton;
  s.dim = static_cast<std::size_t>(buttons);
  s.n = buttons + 1;  // TPGd: no-op or one button (OutputMapping)
  if (combinations) {
    if (buttons > kMaxCombinationButtons)
      throw std::invalid_argument(fmt::format("{}: {} buttons for atomic actions over every combination; expected at "
                                              "most {} (2^{} actions)",
                                              what, buttons, kMaxCombinationButtons, kMaxCombinationButtons));
    s.n = std::int64_t{1} << buttons;  // TPGd: atomic a presses the buttons of its bits
  }
  check_action_space(s, what);
  return s;
}

void check_action_space(const ActionSpace& s, std::string_view what) {
  const auto fail = [&](const std::string& text) { throw std::invalid_argument(fmt::format("{}{}", what, text)); };
  switch (s.kind) {
    case SpaceKind::kDiscrete:
      if (s.n < 1) fail(fmt::format(".n = {}; expected an integer >= 1", s.n));
      if (s.dim != 1) fail(fmt::format(": Discrete({}) with dim = {}; expected dim = 1", s.n, s.dim));
      return;
    case SpaceKind::kMultiButton:
      if (s.dim < 1 || s.dim > static_cast<std::size_t>(kMaxButtons))
        fail(fmt::format(".n = {}; expected an integer in [1, {}] (the buttons of a {}-bit mask)", s.dim, kMaxButtons,
                         kMaxButtons));
      if (s.n != static_cast<std::int64_t>(s.dim) + 1 &&
          (s.dim > static_cast<std::size_t>(kMaxCombinationButtons) || s.n != std::int64_t{1} << s.dim))
        fail(fmt::format(": MultiButton({}) with n = {}; expected n = {} (no-op or one button){}", s.dim, s.n,
                         s.dim + 1,
                         s.dim <= static_cast<std::size_t>(kMaxCombinationButtons)
                             ? fmt::format(" or {} (every combination)", std::int64_t{1} << s.dim)
                             : std::string()));
      return;
    case SpaceKind::kBox:
      if (s.low.size() != s.high.size())
        fail(fmt::format(": low has {} values and high {}; expected bounds of equal length", s.low.size(),
                         s.high.size()));
      if (s.low.empty()) fail(": low and high are empty; expected at least one dimension");
      if (s.dim != s.low.size())
        fail(fmt::format(": Box with dim = {} and bounds of {} values; expected them equal", s.dim, s.low.size()));
      for (std::size_t i = 0; i < s.dim; ++i) {
        if (!std::isfinite(s.low[i])) fail(fmt::format(".low[{}] = {}; expected a finite number", i, s.low[i]));
        if (!std::isfinite(s.high[i])) fail(fmt::format(".high[{}] = {}; expected a finite number", i, s.high[i]));
        if (s.low[i] > s.high[i])
          fail(fmt::format(": low[{}] = {} > high[{}] = {}; expected low <= high", i, s.low[i], i, s.high[i]));
      }
      return;
  }
  fail(fmt::format(": unknown space kind {}", static_cast<int>(s.kind)));
}

std::string ActionSpace::describe() const {
  switch (kind) {
    case SpaceKind::kBox:
      return fmt::format("Box({})", dim);
    case SpaceKind::kDiscrete:
      return fmt::format("Discrete({})", n);
    case SpaceKind::kMultiButton:
      return fmt::format("MultiButton({})", dim);
  }
  return "?";
}

}  // namespace tpg
