/*
 * A champion exported by `tpg export --lang c` controlling Pendulum-v1, with no runtime: Gymnasium's
 * Pendulum dynamics (gymnasium/envs/classic_control/pendulum.py, as src/envs/classic/pendulum.cpp
 * ports them) in plain C99 around the exported policy_reset / policy_act (README, "C export").
 *
 *   tpg export runs/pendulum/champion.json --lang c -o policy.c --header policy.h
 *   cc -std=c99 -O2 -ffp-contract=off -I. examples/c_export/pendulum.c policy.c -lm -o pendulum
 *   ./pendulum THETA THETADOT      (the start state: angle in rad, 0 = upright, and angular velocity)
 *
 * Prints the return of the 200-step episode. From the start state that Gymnasium's reset(seed=S)
 * draws, it is the return `tpg eval CHAMPION --seed S --episodes 1` reports, to the last bit
 * (tests/c_export_example.py checks this).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "policy.h"

/* Gymnasium hands out float32 observations; the volatile keeps the compiler from folding the round
   trip away. */
static double to_f32(double x) {
  volatile float f = (float)x;
  return (double)f;
}

/* Python's x ** 2 on a float is the C library's pow(x, 2.0), which is not always x * x. */
static double pow2(double x) {
  static volatile double two = 2.0;
  return pow(x, two);
}

/* Python's float %: the result takes the sign of the divisor. */
static double py_mod(double a, double b) {
  double m = fmod(a, b);
  if (m != 0.0) {
    if ((b < 0.0) != (m < 0.0)) m += b;
  } else {
    m = b < 0.0 ? -0.0 : 0.0;
  }
  return m;
}

static double clip(double x, double lo, double hi) {
  const double y = lo > x ? lo : x;
  return hi < y ? hi : y;
}

int main(int argc, char **argv) {
  const double pi = 3.141592653589793, g = 10.0, m = 1.0, l = 1.0, dt = 0.05;
  double th, thdot, ret = 0.0, obs[POLICY_OBS_DIM], action[POLICY_ACTION_DIM];
  policy_state s;
  int t;
  if (argc != 3) {
    fprintf(stderr, "usage: %s THETA THETADOT\n", argv[0]);
    return 2;
  }
  th = strtod(argv[1], NULL);
  thdot = strtod(argv[2], NULL);
  policy_reset(&s, 0);
  for (t = 0; t < 200; ++t) {
    double u, costs, newthdot;
    obs[0] = to_f32(cos(th));
    obs[1] = to_f32(sin(th));
    obs[2] = to_f32(thdot);
    policy_act(&s, obs, action); /* the torque, clipped to the action space [-2, 2] */
    u = clip(action[0], -2.0, 2.0);
    costs = pow2(py_mod(th + pi, 2 * pi) - pi) + 0.1 * pow2(thdot) + 0.001 * pow2(u);
    newthdot = thdot + (3 * g / (2 * l) * sin(th) + 3.0 / (m * (l * l)) * u) * dt;
    newthdot = clip(newthdot, -8.0, 8.0);
    th = th + newthdot * dt;
    thdot = newthdot;
    ret += -costs;
  }
  printf("return %.17g\n", ret);
  return 0;
}
