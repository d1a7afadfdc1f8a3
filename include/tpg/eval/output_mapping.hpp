#pragma once
// From a winning leaf to an environment action (tpg-semantics.md section 2, "TPGr output").

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tpg/envs/spaces.hpp"
#include "tpg/graph/policy.hpp"

namespace tpg {

/// Maps decisions to actions for one action space; owns the buffer a Box action is clipped into.
class OutputMapping {
 public:
  /// Throws std::invalid_argument for a space no decision maps into (check_action_space): the last
  /// line against a Discrete(0) built by hand, whose modulo would be a division by zero.
  explicit OutputMapping(const ActionSpace& space, std::uint64_t button_mask = ~std::uint64_t{0})
      : space_(checked(space)), mask_(button_mask), buffer_(space.kind == SpaceKind::kBox ? space.dim : 0) {}

  /// A single discrete action from a program register: non-finite -> 0, else
  /// floor clamped to int64, then the mathematical modulo ((a mod n) + n) mod n. Throws
  /// std::invalid_argument for n < 1 (never taken through a checked space).
  static std::int64_t discrete_from_register(double r, std::int64_t n) {
    if (n < 1) throw std::invalid_argument("discrete_from_register: n = " + std::to_string(n) + "; expected n >= 1");
    return discrete_index(r, n);
  }

  Action map(const Decision& d) {
    Action a;
    switch (space_.kind) {
      case SpaceKind::kBox:
        for (std::size_t i = 0; i < space_.dim; ++i)
          buffer_[i] = std::clamp(d.action_registers[i], space_.low[i], space_.high[i]);
        a.continuous = buffer_;
        break;
      case SpaceKind::kDiscrete:
        a.discrete = d.action_registers ? discrete_index(d.action_registers[0], space_.n) : d.atomic;
        break;
      case SpaceKind::kMultiButton: {
        std::uint64_t b = 0;
        if (d.action_registers) {
          for (std::size_t i = 0; i < space_.dim; ++i)
            if (d.action_registers[i] > 0.0) b |= std::uint64_t{1} << i;
        } else if (space_.n != static_cast<std::int64_t>(space_.dim) + 1) {
          // TPGd over every combination (n = 2^dim; ViZDoom's atomic_actions = "combinations"): atomic
          // a presses the buttons of a's bits.
          b = static_cast<std::uint64_t>(d.atomic);
        } else if (d.atomic > 0) {
          // TPGd (vizdoom-scenarios.md section 0): atomic action 0 is the no-op, a >= 1 presses
          // button a - 1 alone; a button outside the task's mask is a no-op too.
          b = std::uint64_t{1} << (d.atomic - 1);
        }
        a.buttons = b & mask_;
        break;
      }
    }
    return a;
  }

 private:
  // discrete_from_register for an n >= 1 the constructor has checked: the per-decision path.
  static std::int64_t discrete_index(double r, std::int64_t n) {
    if (!std::isfinite(r)) return 0;
    const double f = std::floor(r);
    std::int64_t a;
    if (f >= 9.2233720368547758e18)
      a = std::numeric_limits<std::int64_t>::max();
    else if (f <= -9.2233720368547758e18)
      a = std::numeric_limits<std::int64_t>::min();
    else
      a = static_cast<std::int64_t>(f);
    return ((a % n) + n) % n;
  }

  static const ActionSpace& checked(const ActionSpace& space) {
    check_action_space(space);
    return space;
  }

  ActionSpace space_;
  std::uint64_t mask_;
  std::vector<double> buffer_;
};

}  // namespace tpg
