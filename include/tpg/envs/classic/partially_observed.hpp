#pragma once
// Partially observable variants of two classic-control tasks (our own ids, not Gymnasium's): the
// velocity components are removed from the observation, so a policy must carry its own estimate of
// them across steps (persistent registers or the indexed memory, thesis 5.4). Dynamics, rewards,
// resets and time limits are the full environment's, untouched.
//   CartPoleNoVel-v1: (x, theta) of CartPole-v1's (x, x_dot, theta, theta_dot)
//   PendulumNoVel-v1: (cos theta, sin theta) of Pendulum-v1's (cos theta, sin theta, theta_dot)

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>

#include "tpg/envs/classic/cartpole.hpp"
#include "tpg/envs/classic/pendulum.hpp"
#include "tpg/envs/env.hpp"

namespace tpg {

/// `Inner` observed through the indices `Spec::kKeep` (ascending), under the id `Spec::kId`.
template <class Inner, class Spec>
class ObservationSubset {
 public:
  static constexpr const char* kId = Spec::kId;

  explicit ObservationSubset(const std::map<std::string, double>& params = {}) : inner_(params) {
    info_ = inner_.info();
    info_.id = kId;
    const ObservationSpace& full = inner_.info().observation;
    info_.observation = ObservationSpace{Spec::kKeep.size(), {}, {}};
    for (std::uint32_t k : Spec::kKeep) {
      if (!full.low.empty()) info_.observation.low.push_back(full.low[k]);
      if (!full.high.empty()) info_.observation.high.push_back(full.high[k]);
    }
  }

  const EnvInfo& info() const { return info_; }
  void reset(std::uint64_t seed, std::span<double> obs) {
    inner_.reset(seed, full_);
    keep(obs);
  }
  StepResult step(const Action& a, std::span<double> obs) {
    const StepResult r = inner_.step(a, full_);
    keep(obs);
    return r;
  }
  const Inner& inner() const { return inner_; }

 private:
  void keep(std::span<double> obs) const {
    for (std::size_t i = 0; i < Spec::kKeep.size(); ++i) obs[i] = full_[Spec::kKeep[i]];
  }

  Inner inner_;
  EnvInfo info_;
  std::array<double, 8> full_{};
};

struct CartPoleNoVelSpec {
  static constexpr const char* kId = "CartPoleNoVel-v1";
  static constexpr std::array<std::uint32_t, 2> kKeep{0, 2};
};
struct PendulumNoVelSpec {
  static constexpr const char* kId = "PendulumNoVel-v1";
  static constexpr std::array<std::uint32_t, 2> kKeep{0, 1};
};

using CartPoleNoVel = ObservationSubset<CartPole, CartPoleNoVelSpec>;
using PendulumNoVel = ObservationSubset<Pendulum, PendulumNoVelSpec>;

}  // namespace tpg
