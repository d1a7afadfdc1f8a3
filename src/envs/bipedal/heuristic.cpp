// BipedalWalker's bundled heuristic (bipedal-walker.md section 9), block by block as in the original.

#include "tpg/envs/bipedal/heuristic.hpp"

#include <cassert>
#include <optional>

#include "../classic/classic_common.hpp"

namespace tpg {
namespace {
constexpr double kSpeed = 0.29;
constexpr double kSupportKneeAngle = 0.1;
}  // namespace

std::array<double, 4> BipedalHeuristic::operator()(std::span<const double> s) {
  assert(s.size() >= 14);
  const int m = moving_leg_;
  const int p = supporting_leg_;
  const std::size_t mb = 4 + 5 * static_cast<std::size_t>(m);
  const std::size_t sb = 4 + 5 * static_cast<std::size_t>(p);
  // Targets: "None" is an empty optional; the knee target may be ska while it is a float32 (below).
  std::array<std::optional<double>, 2> hip_t, knee_t;
  std::array<bool, 2> knee_t_f32{false, false};
  auto set_knee_ska = [&](int leg) {
    knee_t[leg] = ska_;
    knee_t_f32[leg] = ska_is_f32_;
  };

  // Three sequential ifs: one call can pass 1 -> 2 -> 3.
  if (state_ == kStayOnOneLeg) {
    hip_t[m] = 1.1;
    knee_t[m] = -0.6;
    ska_ += 0.03;
    if (s[2] > kSpeed) ska_ += 0.03;
    ska_is_f32_ = false;  // a Python float plus a float32 is a float64
    if (kSupportKneeAngle < ska_) ska_ = kSupportKneeAngle;  // min(ska, 0.1)
    set_knee_ska(p);
    if (s[sb] < 0.10) state_ = kPutOtherDown;
  }
  if (state_ == kPutOtherDown) {
    hip_t[m] = 0.1;
    knee_t[m] = kSupportKneeAngle;
    knee_t_f32[m] = false;
    set_knee_ska(p);
    if (s[mb + 4] != 0.0) {
      state_ = kPushOff;
      // min(s[...], 0.1) returns the numpy float32 itself unless 0.1 is smaller.
      if (kSupportKneeAngle < s[mb + 2]) {
        ska_ = kSupportKneeAngle;
        ska_is_f32_ = false;
      } else {
        ska_ = s[mb + 2];
        ska_is_f32_ = true;
      }
    }
  }
  if (state_ == kPushOff) {
    set_knee_ska(m);
    knee_t[p] = 1.0;
    knee_t_f32[p] = false;
    if (s[sb + 2] > 0.88 || s[2] > 1.2 * kSpeed) {
      state_ = kStayOnOneLeg;
      moving_leg_ = 1 - moving_leg_;
      supporting_leg_ = 1 - moving_leg_;
    }
  }

  std::array<double, 2> hip_todo{0.0, 0.0}, knee_todo{0.0, 0.0};
  // "if target:" in Python: None and an exact 0.0 both skip the PD term.
  for (std::size_t leg = 0; leg < 2; ++leg) {
    const std::size_t b = 4 + 5 * leg;
    if (hip_t[leg] && *hip_t[leg] != 0.0) hip_todo[leg] = 0.9 * (*hip_t[leg] - s[b]) - 0.25 * s[b + 1];
    if (knee_t[leg] && *knee_t[leg] != 0.0) {
      // float32 - float32 stays float32 under NumPy 1.x; the difference of two floats is exact in
      // double, so rounding it once to float32 gives the same value.
      double diff = *knee_t[leg] - s[b + 2];
      if (knee_t_f32[leg]) diff = classic_detail::to_f32(diff);
      knee_todo[leg] = 4.0 * diff - 0.25 * s[b + 3];
    }
  }
  for (std::size_t leg = 0; leg < 2; ++leg) {
    hip_todo[leg] -= 0.9 * (0 - s[0]) - 1.5 * s[1];
    knee_todo[leg] -= 15.0 * s[3];
  }
  const std::array<double, 4> raw{hip_todo[0], knee_todo[0], hip_todo[1], knee_todo[1]};
  std::array<double, 4> a{};
  for (std::size_t k = 0; k < 4; ++k) a[k] = classic_detail::clamp_py(0.5 * raw[k], -1.0, 1.0);
  return a;
}

}  // namespace tpg
