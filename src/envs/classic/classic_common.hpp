#pragma once
// Helpers shared by the classic-control environments (private to src/envs/classic).
//
// The environments reproduce Gymnasium's arithmetic operation by operation, so these helpers name
// the few places where Python/numpy semantics differ from the obvious C++ spelling.

#include <cmath>
#include <initializer_list>
#include <map>
#include <string>

namespace tpg::classic_detail {

inline constexpr double kPi = 3.141592653589793;  // math.pi == np.pi

/// Rounds to float32 (round to nearest even) and widens back: Gymnasium hands observations out as
/// np.float32 arrays and keeps some states in float32; we store those float32 values as doubles.
///
/// The float goes through a volatile on purpose. GCC 12.2 at -O2/-O3 SLP-vectorizes two adjacent
/// `(double)(float)x` round trips into vector conversions and then folds the pair away as if it were
/// the identity, silently dropping the rounding (seen in MountainCarContinuous::step, where it made
/// every step's state differ from Gymnasium's). A volatile access cannot be vectorized or folded.
inline double to_f32(double x) {
  volatile float f = static_cast<float>(x);
  return static_cast<double>(f);
}

/// Python's `x ** 2` on a float or a numpy float64 scalar (and math.pow(x, 2)) calls the C library's
/// pow(x, 2.0). glibc's pow is not correctly rounded in every case (about 1 in 1000 squares differs
/// from x * x in the last bit), and GCC rewrites a literal pow(x, 2.0) into x * x, so the exponent is
/// read through a volatile to keep the real library call. (np.square, used by CartPole, is x * x.)
inline double py_pow2(double x) {
  static volatile double two = 2.0;
  return std::pow(x, two);
}

/// Python's float `%` and numpy's float64 remainder: the result takes the sign of the divisor.
inline double py_mod(double a, double b) {
  double m = std::fmod(a, b);
  if (m != 0.0) {
    if ((b < 0.0) != (m < 0.0)) m += b;
  } else {
    m = std::copysign(0.0, b);
  }
  return m;
}

/// Python's min(max(x, lo), hi) (also np.clip for the scalars used here).
inline double clamp_py(double x, double lo, double hi) {
  const double y = lo > x ? lo : x;
  return hi < y ? hi : y;
}

/// Rejects every parameter not in `accepted`: throws std::invalid_argument naming the environment,
/// the parameter and the accepted ones ("none" when the environment takes no parameter).
void check_params(const char* env_id, const std::map<std::string, double>& params,
                  std::initializer_list<const char*> accepted);

}  // namespace tpg::classic_detail
