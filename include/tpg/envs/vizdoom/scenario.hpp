#pragma once
// The five ViZDoom scenarios the thesis uses (section 5.1), with the settings of their .cfg files
// (vizdoom-scenarios.md section 2) and the project's decisions (section 0): the six-button union
// of the multi-task action space, the 2100-tic cap of the two scenarios that have no timeout.

#include <array>
#include <cstdint>
#include <string_view>

namespace tpg::vizdoom {

/// The union of the scenarios' buttons, in the order of vizdoom-scenarios.md section 0. Bit i of a
/// button mask is Button i.
enum Button : std::uint8_t {
  kMoveLeft = 0,
  kMoveRight = 1,
  kAttack = 2,
  kTurnLeft = 3,
  kTurnRight = 4,
  kMoveForward = 5,
};
inline constexpr std::size_t kButtonCount = 6;
inline constexpr std::array<std::string_view, kButtonCount> kButtonNames{
    "MOVE_LEFT", "MOVE_RIGHT", "ATTACK", "TURN_LEFT", "TURN_RIGHT", "MOVE_FORWARD"};
constexpr std::uint32_t button_bit(Button b) { return std::uint32_t{1} << b; }

/// Which simulator the env parameter `sim` asks for (docs/vizdoom.md, "Versions"): 1 is the simulator
/// of the committed chapter 5 study (issues 14-33); 2 adds what real ViZDoom 1.2.5 showed (issue 34):
/// the player's reactiontime at spawn (Take Cover's start freeze), Defend the Line's bullets counted
/// from map tic 1, and observations without the damage and pickup flashes.
inline constexpr std::uint32_t kSimLatest = 2;

enum class Scenario : std::uint8_t { kBasic, kDefendCenter, kDefendLine, kHealthGathering, kTakeCover };
inline constexpr std::size_t kScenarioCount = 5;

/// What a scenario's .cfg file sets (vizdoom-scenarios.md section 2), plus the project's caps.
struct ScenarioConfig {
  Scenario scenario;
  std::string_view id;    ///< Gymnasium id, e.g. "VizdoomBasic-v0"
  std::string_view name;  ///< ViZDoom's scenario name, e.g. "basic"
  std::uint32_t buttons;  ///< mask over Button: the task's available_buttons
  double living_reward;
  double death_penalty;
  std::uint32_t start_time;  ///< episode_start_time S (tics the engine runs before the first state)
  /// episode_timeout T in tics of control; 0 = none in the .cfg. `default_cap` applies then.
  std::uint32_t timeout;
  /// The project's default cap for scenarios without a timeout (section 0: 2100, as the old Gym
  /// wrappers did); equal to `timeout` where the .cfg has one.
  std::uint32_t default_cap;
  int doom_skill;  ///< 1..5 as in the .cfg (ZDoom skill = doom_skill - 1)
  bool render_hud;
  bool render_weapon;
};

inline constexpr std::array<ScenarioConfig, kScenarioCount> kScenarioConfigs{{
    {Scenario::kBasic, "VizdoomBasic-v0", "basic", button_bit(kMoveLeft) | button_bit(kMoveRight) | button_bit(kAttack),
     -1.0, 0.0, 14, 300, 300, 5, true, true},
    {Scenario::kDefendCenter, "VizdoomDefendCenter-v0", "defend_the_center",
     button_bit(kTurnLeft) | button_bit(kTurnRight) | button_bit(kAttack), 0.0, 1.0, 10, 2100, 2100, 3, true, true},
    {Scenario::kDefendLine, "VizdoomDefendLine-v0", "defend_the_line",
     button_bit(kTurnLeft) | button_bit(kTurnRight) | button_bit(kAttack), 0.0, 1.0, 10, 0, 2100, 3, true, true},
    {Scenario::kHealthGathering, "VizdoomHealthGathering-v0", "health_gathering",
     button_bit(kTurnLeft) | button_bit(kTurnRight) | button_bit(kMoveForward), 1.0, 100.0, 1, 2100, 2100, 3, false,
     false},
    {Scenario::kTakeCover, "VizdoomTakeCover-v0", "take_cover", button_bit(kMoveLeft) | button_bit(kMoveRight), 1.0,
     0.0, 1, 0, 2100, 4, false, false},
}};

constexpr const ScenarioConfig& scenario_config(Scenario s) { return kScenarioConfigs[static_cast<std::size_t>(s)]; }

}  // namespace tpg::vizdoom
