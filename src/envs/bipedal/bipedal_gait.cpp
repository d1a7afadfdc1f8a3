// Gait figures of a BipedalWalker episode (tpg/envs/bipedal/bipedal_gait.hpp; issue 33, item 3).
#include "tpg/envs/bipedal/bipedal_gait.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

namespace tpg {
namespace {

// The terrain's height at x: its polyline (terrain_x, terrain_y) interpolated; clamped at the ends.
double terrain_height(const BipedalWalkerBase& env, double x) {
  const std::span<const double> tx = env.terrain_x(), ty = env.terrain_y();
  if (tx.empty()) return 0.0;
  if (x <= tx.front()) return ty.front();
  if (x >= tx.back()) return ty.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(tx.begin(), tx.end(), x) - tx.begin());
  const double t = (x - tx[i - 1]) / (tx[i] - tx[i - 1]);
  return ty[i - 1] + t * (ty[i] - ty[i - 1]);
}

}  // namespace

void BipedalGaitMeter::reset(const BipedalWalkerBase& env, std::array<bool, 2> ground_contact) {
  *this = BipedalGaitMeter{};
  start_x_ = env.body_state(0).x;
  sample(env, ground_contact);
}

void BipedalGaitMeter::step(const BipedalWalkerBase& env, std::array<bool, 2> ground_contact) {
  ++steps_;
  sample(env, ground_contact);
  fell_ = env.fallen();
}

std::array<bool, 2> BipedalGaitMeter::contacts_of(std::span<const double> obs) {
  if (obs.size() < BipedalWalker::kObsDim) throw std::invalid_argument("contacts_of: not a BipedalWalker observation");
  return {obs[8] > 0.5, obs[13] > 0.5};
}

void BipedalGaitMeter::sample(const BipedalWalkerBase& env, std::array<bool, 2> ground_contact) {
  const BipedalBodyState hull = env.body_state(0);
  height_ += hull.y - terrain_height(env, hull.x);
  angle_ += std::fabs(hull.angle);
  last_x_ = hull.x;
  for (std::size_t k = 0; k < 2; ++k) {  // lower legs: bodies 2 and 4
    flat_[k] += bipedal_lies_flat(env.body_state(2 + 2 * k).angle);
    ground_[k] += ground_contact[k];
  }
  ++states_;
}

BipedalGait BipedalGaitMeter::result() const {
  BipedalGait g;
  g.steps = steps_;
  if (states_ == 0) return g;
  const double n = states_;
  g.hull_height = height_ / n;
  g.hull_angle = angle_ / n;
  for (std::size_t k = 0; k < 2; ++k) {
    g.shin_flat[k] = flat_[k] / n;
    g.shin_ground[k] = ground_[k] / n;
  }
  g.fell = fell_;
  g.distance = last_x_ - start_x_;
  return g;
}

bool has_bipedal_gait(const std::string& id) {
  return id == BipedalWalker::kId || id == BipedalWalkerHardcore::kId;
}

BipedalGait bipedal_gait(const EnvSpec& env, std::uint64_t seed, std::span<const double> actions) {
  std::unique_ptr<BipedalWalkerBase> w;
  if (env.id == BipedalWalker::kId)
    w = std::make_unique<BipedalWalker>(env.params);
  else if (env.id == BipedalWalkerHardcore::kId)
    w = std::make_unique<BipedalWalkerHardcore>(env.params);
  else
    throw std::invalid_argument("gait figures are for BipedalWalker-v3 and BipedalWalkerHardcore-v3, not " + env.id);
  if (actions.size() % 4 != 0) throw std::invalid_argument("bipedal_gait: actions are 4 numbers per step");
  std::vector<double> obs(BipedalWalker::kObsDim);
  w->reset(seed, obs);
  BipedalGaitMeter meter;
  meter.reset(*w, BipedalGaitMeter::contacts_of(obs));
  for (std::size_t t = 0; t + 4 <= actions.size(); t += 4) {
    Action a;
    a.continuous = actions.subspan(t, 4);
    const StepResult r = w->step(a, obs);
    meter.step(*w, BipedalGaitMeter::contacts_of(obs));
    if (r.terminated || r.truncated) break;
  }
  return meter.result();
}

std::string gait_text(const BipedalGait& g) {
  return fmt::format("hull {:.2f} above the terrain, |angle| {:.2f} rad; shins flat {:.0f} % / {:.0f} % of steps, on the "
                     "ground {:.0f} % / {:.0f} %; {:.1f} m{}",
                     g.hull_height, g.hull_angle, 100 * g.shin_flat[0], 100 * g.shin_flat[1], 100 * g.shin_ground[0],
                     100 * g.shin_ground[1], g.distance, g.fell ? "; fell" : "");
}

}  // namespace tpg
