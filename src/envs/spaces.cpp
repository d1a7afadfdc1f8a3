#include "tpg/envs/spaces.hpp"

#include <fmt/format.h>

namespace tpg {

ActionSpace ActionSpace::box(std::vector<double> low, std::vector<double> high) {
  ActionSpace s;
  s.kind = SpaceKind::kBox;
  s.dim = low.size();
  s.low = std::move(low);
  s.high = std::move(high);
  return s;
}

ActionSpace ActionSpace::discrete(std::int64_t n) {
  ActionSpace s;
  s.kind = SpaceKind::kDiscrete;
  s.dim = 1;
  s.n = n;
  return s;
}

ActionSpace ActionSpace::multi_button(std::size_t buttons) {
  ActionSpace s;
  s.kind = SpaceKind::kMultiButton;
  s.dim = buttons;
  s.n = static_cast<std::int64_t>(buttons) + 1;  // TPGd: no-op or one button (OutputMapping)
  return s;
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
