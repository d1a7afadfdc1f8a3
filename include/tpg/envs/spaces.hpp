#pragma once
// Typed observation and action spaces, in the spirit of Gymnasium's spaces.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace tpg {

/// Box (real vector with bounds), Discrete (one of n), MultiButton (n buttons pressed independently,
/// ViZDoom; a task may allow only a subset through a mask).
enum class SpaceKind : std::uint8_t { kBox, kDiscrete, kMultiButton };

struct ActionSpace {
  SpaceKind kind = SpaceKind::kDiscrete;
  std::size_t dim = 1;      ///< Box: vector length; Discrete: 1; MultiButton: number of buttons
  /// Discrete: number of actions; MultiButton: the atomic actions of TPGd, dim + 1 (no-op or one
  /// button) or 2^dim (any combination of buttons: atomic a presses the buttons of a's bits)
  std::int64_t n = 0;
  std::vector<double> low;  ///< Box bounds (size dim)
  std::vector<double> high;

  /// The factories check the space (check_action_space); `what` names it in the message.
  static ActionSpace box(std::vector<double> low, std::vector<double> high, std::string_view what = "action_space");
  static ActionSpace discrete(std::int64_t n, std::string_view what = "action_space");
  /// `combinations`: TPGd's atomic actions are every subset of the buttons (2^buttons, buttons <= 16),
  /// else no-op or one button (buttons + 1).
  static ActionSpace multi_button(std::int64_t buttons, std::string_view what = "action_space",
                                  bool combinations = false);
  std::string describe() const;  ///< "Box(2)", "Discrete(3)", ...
};

/// The most buttons a MultiButton space may have: an action is a 64-bit mask (Action::buttons).
inline constexpr std::int64_t kMaxButtons = 64;
/// The most buttons whose every combination may be an atomic action (ActionSpace::multi_button).
inline constexpr std::int64_t kMaxCombinationButtons = 16;

/// Throws std::invalid_argument unless decisions can be mapped into `space` (OutputMapping): Discrete
/// n >= 1 (a register is taken modulo n), MultiButton 1..kMaxButtons buttons, Box bounds finite, of
/// equal length >= 1 and low <= high. The message names `what` ("env.action_space"), the field, its
/// value and what is allowed, e.g. "env.action_space.n = 0; expected an integer >= 1".
void check_action_space(const ActionSpace& space, std::string_view what = "action_space");

struct ObservationSpace {
  std::size_t dim = 0;
  std::vector<double> low;  ///< may hold +-inf
  std::vector<double> high;
};

/// One action as handed to an environment's step. Exactly one member is meaningful, by space kind.
struct Action {
  std::int64_t discrete = 0;           ///< Discrete
  std::span<const double> continuous;  ///< Box, already clipped to the bounds
  std::uint64_t buttons = 0;           ///< MultiButton, bit i = button i pressed
};

/// Result of one environment step (Gymnasium's step tuple without info).
struct StepResult {
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
};

}  // namespace tpg
