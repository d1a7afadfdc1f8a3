// The ViZDoom scenarios as environments: frame skip, rewards and episode ends of ViZDoom's
// make_action (vizdoom-scenarios.md 1.1), the observation packing of thesis section 5.1.

#include "tpg/envs/vizdoom/vizdoom_env.hpp"

#include "tpg/util/step_profile.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "tpg/envs/vizdoom/art.hpp"
#include "tpg/envs/vizdoom/game.hpp"
#include "tpg/envs/vizdoom/renderer.hpp"

namespace tpg {
namespace {

/// An integer parameter in [lo, hi]; throws naming the parameter, the environment and the range.
std::uint32_t integer_param(const std::map<std::string, double>& params, const std::string& key, std::uint32_t dflt,
                            std::uint32_t lo, std::uint32_t hi, std::string_view env_id) {
  const auto it = params.find(key);
  if (it == params.end()) return dflt;
  const double v = it->second;
  if (!std::isfinite(v) || v != std::floor(v) || v < lo || v > hi)
    throw std::invalid_argument(
        fmt::format("{}: parameter '{}' = {} must be an integer in [{}, {}]", env_id, key, v, lo, hi));
  return static_cast<std::uint32_t>(v);
}

}  // namespace

VizdoomEnv::VizdoomEnv(vizdoom::Scenario scenario, const std::map<std::string, double>& params)
    : scenario_(scenario) {
  const vizdoom::ScenarioConfig& cfg = vizdoom::scenario_config(scenario);
  for (const auto& [key, value] : params)
    if (key != "frame_skip" && key != "timeout" && key != "width" && key != "sim" && key != "atomic_actions")
      throw std::invalid_argument(
          fmt::format("{}: unknown parameter '{}' (= {}); accepted: frame_skip, timeout, width, sim, atomic_actions",
                      cfg.id, key, value));
  // sim (docs/vizdoom.md, "Versions"): "1" the simulator of the committed chapter 5 study, "2" with
  // what real ViZDoom showed (issue 34). Configs get "2"; files recorded without it load as "1".
  const std::uint32_t sim = integer_param(params, "sim", vizdoom::kSimLatest, 1, vizdoom::kSimLatest, cfg.id);
  frame_skip_ = integer_param(params, "frame_skip", kDefaultFrameSkip, 1, 1000, cfg.id);
  const std::uint32_t timeout = integer_param(params, "timeout", 0, 0, 1u << 30, cfg.id);
  const std::uint32_t width = integer_param(params, "width", 160, 160, 320, cfg.id);
  if (width != 160 && width != 320)
    throw std::invalid_argument(fmt::format("{}: parameter 'width' = {} must be 160 or 320", cfg.id, width));
  const std::uint32_t height = width * 3 / 4;

  vizdoom::GameOptions opt;
  opt.timeout = timeout;
  opt.sim = sim;
  sim_ = sim;
  game_ = std::make_unique<vizdoom::DoomGame>(scenario, opt);
  // sim 2 (issue 34): the status bar as ViZDoom's screen buffer has it: unscaled at 320x240 (32 rows),
  // 20 rows at 160x120 (the 3D view one row shorter than vanilla's proportion, 19).
  renderer_ = std::make_unique<vizdoom::DoomRenderer>(vizdoom::default_art(), static_cast<int>(width),
                                                      static_cast<int>(height),
                                                      vizdoom::status_bar_rows(static_cast<int>(width), sim));

  const std::uint32_t cap = timeout != 0 ? timeout : cfg.default_cap;
  info_.id = std::string(cfg.id);
  info_.observation.dim = static_cast<std::size_t>(width) * height;
  info_.observation.low.assign(info_.observation.dim, 0.0);
  info_.observation.high.assign(info_.observation.dim, 16777215.0);
  // TPGd's atomic actions (issue 35): "buttons" (0, the default) no-op or one button of the union,
  // as the committed study; "combinations" (1) any subset of the union's buttons (64), masked by
  // the task like TPGr's, so that TPGd can turn and fire, or turn and walk, at once.
  const bool combinations = integer_param(params, "atomic_actions", 0, 0, 1, cfg.id) == 1;
  info_.action = ActionSpace::multi_button(vizdoom::kButtonCount, "action_space", combinations);
  // ceil(T / k) decisions give exactly T tics of control (1.1).
  info_.max_episode_steps = (cap + frame_skip_ - 1) / frame_skip_;
}

VizdoomEnv::~VizdoomEnv() = default;
VizdoomEnv::VizdoomEnv(VizdoomEnv&&) noexcept = default;
VizdoomEnv& VizdoomEnv::operator=(VizdoomEnv&&) noexcept = default;

void VizdoomEnv::observe(std::span<double> obs) {
  game_->scene(scene_);
  // sim 2 (issue 34): ViZDoom's screen buffer is the frame drawn with the unflashed palette; the red
  // damage and gold pickup flashes (PLAYPAL 1..12, which the game still computes) are not in it.
  if (sim_ >= 2) scene_.palette = 0;
  // Timed only when a benchmark switches step_profile on (one predictable branch otherwise).
  const bool prof = step_profile::on();
  const std::uint64_t t0 = prof ? step_profile::now_ns() : 0;
  if (on_demand_) {
    renderer_->prepare(scene_);
    demand_obs_ = obs.data();
    if (++frame_number_ == 0) {  // after 2^32 frames: every pixel's mark could be this frame's
      std::fill(filled_.begin(), filled_.end(), 0u);
      frame_number_ = 1;
    }
  } else {
    renderer_->render(scene_);
    renderer_->packed(obs);
  }
  if (prof) step_profile::pending_render_ns += step_profile::now_ns() - t0;
}

void VizdoomEnv::observe_on_demand() {
  on_demand_ = true;
  // The next reset or step starts a frame with a new number, so no pixel of it counts as filled.
  filled_.resize(info_.observation.dim, 0u);
  demand_obs_ = nullptr;
}

void VizdoomEnv::fill(std::span<const std::uint32_t> inputs) {
  const bool prof = step_profile::on();
  const std::uint64_t t0 = prof ? step_profile::now_ns() : 0;
  renderer_->packed_pixels_once(inputs, filled_.data(), frame_number_, demand_obs_);
  if (prof) step_profile::pending_fill_ns += step_profile::now_ns() - t0;
}

void VizdoomEnv::observe_only(std::span<const std::uint32_t> inputs) {
  // An agent that reads a third of the frame or more is drawn in full: a sparse fill then visits
  // nearly every column and row anyway and costs more per pixel than the full one (docs/benchmarks.md
  // section 11). The named pixels are the same either way.
  on_demand_ = false;
  if (inputs.size() * 3 >= info_.observation.dim)
    renderer_->set_all_pixels();
  else
    renderer_->set_pixels(inputs);
}

void VizdoomEnv::observe_all() {
  on_demand_ = false;
  renderer_->set_all_pixels();
}

void VizdoomEnv::reset(std::uint64_t seed, std::span<double> obs) {
  game_->new_episode(seed);
  observe(obs);
}

StepResult VizdoomEnv::step(const Action& a, std::span<double> obs) {
  const std::uint32_t buttons = static_cast<std::uint32_t>(a.buttons) & config().buttons;
  StepResult r;
  for (std::uint32_t k = 0; k < frame_skip_ && !game_->finished(); ++k) r.reward += game_->tic(buttons);
  if (game_->player_dead()) r.reward -= config().death_penalty;
  r.terminated = game_->finished() && !game_->timed_out();
  r.truncated = game_->timed_out() && !r.terminated;
  observe(obs);
  return r;
}

}  // namespace tpg
