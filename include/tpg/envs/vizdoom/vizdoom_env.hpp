#pragma once
// The five ViZDoom scenarios as environments of the project's interface (vizdoom-scenarios.md
// section 0): the game simulation (game.hpp) stepped `frame_skip` tics per action with the rewards
// summed, the last tic rendered (renderer.hpp) into the observation, one double per pixel packed as
// R<<16 | G<<8 | B (thesis section 5.1: 160 x 120 = 19,200 inputs).
//
// Actions: MultiButton(6) over the union of the five tasks' buttons (scenario.hpp, Button); bits a
// task does not have are ignored, which is the multi-task mask of section 0. Rewards follow
// ViZDoom's make_action: the per-tic rewards of the tics actually played plus -death_penalty when
// the player is dead at the end of the step. An episode ends when the player dies or the map exits
// (terminated) or the timeout is reached (truncated; Defend the Line and Take Cover have none in
// their .cfg and are capped at 2100 tics by default).
//
// Parameters: frame_skip (tics per action, default 4), timeout (tics of control; 0 = the scenario's
// cfg timeout or cap), width (160 or 320; height = 3/4 of it).

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>

#include "tpg/envs/env.hpp"
#include "tpg/envs/vizdoom/scenario.hpp"
#include "tpg/envs/vizdoom/scene.hpp"

namespace tpg {

namespace vizdoom {
class DoomGame;
class DoomRenderer;

/// The status bar's rows in a frame `width` wide (160 or 320) under simulator version `sim`: 20 and
/// 32 (unscaled), as ViZDoom's screen buffer, from sim 2; -1 before (DoomRenderer's default:
/// floor(height * 32 / 200), 19 and 38).
constexpr int status_bar_rows(int width, std::uint32_t sim) { return sim >= 2 ? (width >= 320 ? 32 : 20) : -1; }
}  // namespace vizdoom

class VizdoomEnv {
 public:
  static constexpr std::uint32_t kDefaultFrameSkip = 4;

  /// Throws std::invalid_argument naming a parameter that is unknown or out of range.
  VizdoomEnv(vizdoom::Scenario scenario, const std::map<std::string, double>& params);
  ~VizdoomEnv();
  VizdoomEnv(VizdoomEnv&&) noexcept;
  VizdoomEnv& operator=(VizdoomEnv&&) noexcept;

  const EnvInfo& info() const { return info_; }
  /// New episode with the game's RNG seeded by `seed`; writes the first frame's observation.
  void reset(std::uint64_t seed, std::span<double> obs);
  /// Holds a.buttons for frame_skip tics (fewer if the episode ends), renders the last one.
  StepResult step(const Action& a, std::span<double> obs);
  /// Renders and writes only these pixels (sorted observation indices) from now on (ObservesSparsely,
  /// tpg/envs/env.hpp); renderer() then holds them only. A set of a third of the frame or more is
  /// drawn in full (as fast, and the same at those pixels).
  void observe_only(std::span<const std::uint32_t> inputs);
  /// Full frames again (the default).
  void observe_all();
  /// Frames on demand (ObservesOnDemand, tpg/envs/env.hpp): reset and step prepare the frame
  /// (DoomRenderer::prepare) and write no pixel; fill(inputs) writes the named pixels of this frame
  /// into the observation the last reset or step was given (each pixel once per frame; indices past
  /// the frame are ignored). renderer()'s frame buffer is not drawn meanwhile. observe_all() and
  /// observe_only() end it.
  void observe_on_demand();
  void fill(std::span<const std::uint32_t> inputs);

  vizdoom::Scenario scenario() const { return scenario_; }
  const vizdoom::ScenarioConfig& config() const { return vizdoom::scenario_config(scenario_); }
  std::uint32_t frame_skip() const { return frame_skip_; }
  /// The game, for scripted policies, tests and renders.
  const vizdoom::DoomGame& game() const { return *game_; }
  /// The renderer holding the last rendered frame (rgb(), indexed(), packed()).
  const vizdoom::DoomRenderer& renderer() const { return *renderer_; }

 private:
  void observe(std::span<double> obs);

  vizdoom::Scenario scenario_;
  EnvInfo info_;
  std::uint32_t frame_skip_ = kDefaultFrameSkip;
  std::uint32_t sim_ = vizdoom::kSimLatest;  ///< env parameter `sim`
  std::unique_ptr<vizdoom::DoomGame> game_;
  std::unique_ptr<vizdoom::DoomRenderer> renderer_;
  vizdoom::DoomScene scene_;
  // Frames on demand: the observation being filled, this frame's number and each pixel's last.
  bool on_demand_ = false;
  double* demand_obs_ = nullptr;
  std::uint32_t frame_number_ = 0;
  std::vector<std::uint32_t> filled_;
};

#define TPG_VIZDOOM_ENV(Type, Scen)                                                                     \
  class Type : public VizdoomEnv {                                                                      \
   public:                                                                                              \
    static constexpr const char* kId = vizdoom::scenario_config(vizdoom::Scenario::Scen).id.data();     \
    explicit Type(const std::map<std::string, double>& params = {}) : VizdoomEnv(vizdoom::Scenario::Scen, params) {} \
  };
TPG_VIZDOOM_ENV(VizdoomBasic, kBasic)
TPG_VIZDOOM_ENV(VizdoomDefendCenter, kDefendCenter)
TPG_VIZDOOM_ENV(VizdoomDefendLine, kDefendLine)
TPG_VIZDOOM_ENV(VizdoomHealthGathering, kHealthGathering)
TPG_VIZDOOM_ENV(VizdoomTakeCover, kTakeCover)
#undef TPG_VIZDOOM_ENV

}  // namespace tpg
