#!/usr/bin/python3
"""Reference vectors for the C++ classic-control environments and the numpy PCG64 port.

Writes
  tests/data/classic_control_reference.json  CartPole-v1, Acrobot-v1, Pendulum-v1 and
                                             MountainCarContinuous-v0 trajectories
  tests/data/numpy_random_reference.json     raw numpy Generator / SeedSequence draws

Run with Debian's /usr/bin/python3 (python3-numpy 1.24); Gymnasium itself is not needed and not used.

The environments below are an independent re-statement, in numpy, of the equations of Gymnasium's
gymnasium/envs/classic_control/{cartpole,acrobot,pendulum,continuous_mountain_car}.py (Gymnasium 1.x;
0.29 differs only in CartPole's spelling of the squares and cosines, see cartpole.hpp) plus the
TimeLimit wrapper (gymnasium/wrappers/common.py). They keep
Gymnasium's data types on purpose: which values are numpy float32 and which are float64, numpy
scalars versus Python floats, np.cos versus math.cos, `x ** 2` (C pow) versus np.square (x * x),
because those decide the last bits of every trajectory. Seeding is numpy's real
Generator(PCG64(SeedSequence(seed))), exactly what gymnasium.utils.seeding.np_random(seed) builds.

Two properties of the numpy that runs this script matter and are checked before anything is written:
  * numpy 1.x scalar promotion (before NEP 50): np.float32 combined with a Python int or float gives
    float64. MountainCarContinuous stores its state as float32, so under numpy 2 (NEP 50) two of its
    operations would run in float32 instead (see the C++ header for the list).
  * np.sin / np.cos on float64 must be the C library's sin / cos. numpy 1.22+ dispatches them to
    Intel SVML on AVX-512 CPUs, which differs from glibc by up to ~3 ulp; we switch that dispatch
    off (NPY_DISABLE_CPU_FEATURES, read when numpy is imported) and verify agreement with math.sin /
    math.cos. The vectors are then what Gymnasium computes wherever numpy's float64 sin/cos is glibc's
    (CPUs without AVX-512, ARM Linux, or AVX-512 with the dispatch disabled).

Actions: discrete actions are Python ints; continuous actions are passed as float64 numpy arrays whose
values are float32-representable, so that a caller passing float32 arrays (action_space.sample())
would see the same arithmetic under numpy 1.x.

Usage: /usr/bin/python3 tests/reference/classic_control_reference.py  (from anywhere)
"""

import os
import sys


def _has_avx512() -> bool:
    try:
        with open("/proc/cpuinfo", encoding="ascii", errors="replace") as f:
            return any(line.startswith("flags") and " avx512f" in line for line in f)
    except OSError:
        return False


if _has_avx512():
    # Must be set before numpy is imported; numpy reads it once at import time.
    os.environ["NPY_DISABLE_CPU_FEATURES"] = "AVX512F AVX512CD AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL"

import json  # noqa: E402
import math  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

DATA_DIR = Path(__file__).resolve().parent.parent / "data"
SEEDS = [0, 1, 7, 123456789, 2**31 + 5]


def check_numpy() -> None:
    major = int(np.__version__.split(".")[0])
    if major != 1:
        sys.exit(f"numpy {np.__version__}: this script relies on numpy 1.x scalar promotion (pre NEP 50)")
    if type(np.float32(3) * 3) is not np.float64 or type(np.float32(3) + 0.5) is not np.float64:
        sys.exit("unexpected numpy scalar promotion")
    probe = np.random.Generator(np.random.PCG64(np.random.SeedSequence(99)))
    xs = probe.uniform(-40.0, 40.0, 20000)
    for x in xs:
        x = np.float64(x)
        if np.cos(x) != math.cos(x) or np.sin(x) != math.sin(x):
            sys.exit("np.cos/np.sin (float64) differ from the C library here (SVML dispatch still active?)")
        if x**2 != math.pow(x, 2):
            sys.exit("numpy float64 ** 2 differs from C pow here")


def new_rng(seed):
    """gymnasium.utils.seeding.np_random(seed)."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))


def f64(x) -> float:
    """A numpy or Python number as a Python float (exact for float32 and float64)."""
    return float(x)


# --------------------------------------------------------------------------------------------------
# Environments (Gymnasium semantics, including dtypes), each with Gymnasium's TimeLimit folded in.
# --------------------------------------------------------------------------------------------------


class TimeLimited:
    max_episode_steps = 0

    def _start(self, seed):
        self.np_random = new_rng(seed)
        self.elapsed = 0

    def _tick(self) -> bool:
        self.elapsed += 1
        return self.elapsed >= self.max_episode_steps


class CartPoleRef(TimeLimited):
    """CartPole-v1: euler integration, float64 state, float32 observations, sutton_barto_reward=False."""

    max_episode_steps = 500
    gravity, masscart, masspole, half_length, force_mag, tau = 9.8, 1.0, 0.1, 0.5, 10.0, 0.02
    total_mass = masspole + masscart
    polemass_length = masspole * half_length
    theta_limit = 12 * 2 * math.pi / 360
    x_limit = 2.4

    def reset(self, seed):
        self._start(seed)
        self.state = self.np_random.uniform(low=-0.05, high=0.05, size=(4,))
        self.fell = False  # Gymnasium: steps_beyond_terminated is not None
        return np.array(self.state, dtype=np.float32)

    def step(self, action: int):
        x, x_dot, theta, theta_dot = self.state
        force = self.force_mag if action == 1 else -self.force_mag
        cos_t = np.cos(theta)
        sin_t = np.sin(theta)
        temp = (force + self.polemass_length * np.square(theta_dot) * sin_t) / self.total_mass
        theta_acc = (self.gravity * sin_t - cos_t * temp) / (
            self.half_length * (4.0 / 3.0 - self.masspole * np.square(cos_t) / self.total_mass)
        )
        x_acc = temp - self.polemass_length * theta_acc * cos_t / self.total_mass
        # euler: positions advance with the old velocities
        x = x + self.tau * x_dot
        x_dot = x_dot + self.tau * x_acc
        theta = theta + self.tau * theta_dot
        theta_dot = theta_dot + self.tau * theta_acc
        self.state = np.array((x, x_dot, theta, theta_dot), dtype=np.float64)
        terminated = bool(
            x < -self.x_limit or x > self.x_limit or theta < -self.theta_limit or theta > self.theta_limit
        )
        if not terminated:
            reward = 1.0
        elif not self.fell:
            self.fell = True
            reward = 1.0
        else:
            reward = 0.0
        return np.array(self.state, dtype=np.float32), reward, terminated, self._tick()


def _wrap(x, lo, hi):
    span = hi - lo
    while x > hi:
        x = x - span
    while x < lo:
        x = x + span
    return x


def _bound(x, lo, hi):
    return min(max(x, lo), hi)


class AcrobotRef(TimeLimited):
    """Acrobot-v1: book dynamics, rk4 over one dt = 0.2, no torque noise."""

    max_episode_steps = 500
    dt = 0.2
    l1, m1, m2, lc1, lc2, moi = 1.0, 1.0, 1.0, 0.5, 0.5, 1.0
    max_vel_1, max_vel_2 = 4 * math.pi, 9 * math.pi
    torques = [-1.0, 0.0, +1]  # as in Gymnasium (the last one a Python int)

    def reset(self, seed):
        self._start(seed)
        # The state is float32 right after reset (astype), float64 after the first step.
        self.state = self.np_random.uniform(low=-0.1, high=0.1, size=(4,)).astype(np.float32)
        return self.observe()

    def observe(self):
        s = self.state
        return np.array([np.cos(s[0]), np.sin(s[0]), np.cos(s[1]), np.sin(s[1]), s[2], s[3]], dtype=np.float32)

    def derivs(self, y):
        m1, m2, l1, lc1, lc2, i1, i2, g = self.m1, self.m2, self.l1, self.lc1, self.lc2, self.moi, self.moi, 9.8
        th1, th2, dth1, dth2, a = y[0], y[1], y[2], y[3], y[4]
        d1 = m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * np.cos(th2)) + i1 + i2
        d2 = m2 * (lc2**2 + l1 * lc2 * np.cos(th2)) + i2
        phi2 = m2 * lc2 * g * np.cos(th1 + th2 - math.pi / 2.0)
        phi1 = (
            -m2 * l1 * lc2 * dth2**2 * np.sin(th2)
            - 2 * m2 * l1 * lc2 * dth2 * dth1 * np.sin(th2)
            + (m1 * lc1 + m2 * l1) * g * np.cos(th1 - math.pi / 2)
            + phi2
        )
        ddth2 = (a + d2 / d1 * phi1 - m2 * l1 * lc2 * dth1**2 * np.sin(th2) - phi2) / (
            m2 * lc2**2 + i2 - d2**2 / d1
        )
        ddth1 = -(d2 * ddth2 + phi1) / d1
        return dth1, dth2, ddth1, ddth2, 0.0

    def step(self, action: int):
        y0 = np.append(self.state, self.torques[action])  # float64 whatever the state's dtype
        t0, t1 = 0, self.dt
        h = t1 - t0
        h2 = h / 2.0
        k1 = np.asarray(self.derivs(y0))
        k2 = np.asarray(self.derivs(y0 + h2 * k1))
        k3 = np.asarray(self.derivs(y0 + h2 * k2))
        k4 = np.asarray(self.derivs(y0 + h * k3))
        ns = (y0 + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4))[:4]
        ns[0] = _wrap(ns[0], -math.pi, math.pi)
        ns[1] = _wrap(ns[1], -math.pi, math.pi)
        ns[2] = _bound(ns[2], -self.max_vel_1, self.max_vel_1)
        ns[3] = _bound(ns[3], -self.max_vel_2, self.max_vel_2)
        self.state = ns
        s = self.state
        terminated = bool(-np.cos(s[0]) - np.cos(s[1] + s[0]) > 1.0)
        reward = -1.0 if not terminated else 0.0
        return self.observe(), reward, terminated, self._tick()


class PendulumRef(TimeLimited):
    """Pendulum-v1 with gravity g (default 10.0)."""

    max_episode_steps = 200
    max_speed, max_torque, dt, m, l = 8, 2.0, 0.05, 1.0, 1.0

    def __init__(self, g=10.0):
        self.g = g

    def reset(self, seed):
        self._start(seed)
        high = np.array([np.pi, 1.0])
        self.state = self.np_random.uniform(low=-high, high=high)
        return self.observe()

    def observe(self):
        th, thdot = self.state
        return np.array([np.cos(th), np.sin(th), thdot], dtype=np.float32)

    @staticmethod
    def angle_normalize(x):
        return ((x + np.pi) % (2 * np.pi)) - np.pi

    def step(self, action):
        th, thdot = self.state
        g, m, l, dt = self.g, self.m, self.l, self.dt
        u = np.clip(action, -self.max_torque, self.max_torque)[0]
        costs = self.angle_normalize(th) ** 2 + 0.1 * thdot**2 + 0.001 * (u**2)
        newthdot = thdot + (3 * g / (2 * l) * np.sin(th) + 3.0 / (m * l**2) * u) * dt
        newthdot = np.clip(newthdot, -self.max_speed, self.max_speed)
        newth = th + newthdot * dt
        self.state = np.array([newth, newthdot])
        return self.observe(), -costs, False, self._tick()


class MountainCarContinuousRef(TimeLimited):
    """MountainCarContinuous-v0 (goal_velocity 0). The state is float64 after reset and float32 after
    every step; the step arithmetic is float64 under numpy 1.x promotion."""

    max_episode_steps = 999
    min_action, max_action = -1.0, 1.0
    min_position, max_position, max_speed = -1.2, 0.6, 0.07
    goal_position, goal_velocity, power = 0.45, 0, 0.0015

    def reset(self, seed):
        self._start(seed)
        self.state = np.array([self.np_random.uniform(low=-0.6, high=-0.4), 0])
        return np.array(self.state, dtype=np.float32)

    def step(self, action):
        position = self.state[0]
        velocity = self.state[1]
        force = min(max(action[0], self.min_action), self.max_action)
        velocity += force * self.power - 0.0025 * math.cos(3 * position)
        if velocity > self.max_speed:
            velocity = self.max_speed
        if velocity < -self.max_speed:
            velocity = -self.max_speed
        position += velocity
        if position > self.max_position:
            position = self.max_position
        if position < self.min_position:
            position = self.min_position
        if position == self.min_position and velocity < 0:
            velocity = 0
        terminated = bool(position >= self.goal_position and velocity >= self.goal_velocity)
        reward = 0
        if terminated:
            reward = 100.0
        reward -= math.pow(action[0], 2) * 0.1  # the unclipped action, as in Gymnasium
        self.state = np.array([position, velocity], dtype=np.float32)
        return self.state, reward, terminated, self._tick()


# --------------------------------------------------------------------------------------------------
# Policies: deterministic functions of (observation, a separate numpy generator). The actions taken
# are recorded, so the C++ test replays them and never needs the policy.
# --------------------------------------------------------------------------------------------------


def f32_uniform(rng, lo, hi) -> float:
    return f64(np.float32(rng.uniform(lo, hi)))


def cartpole_policy(kind):
    def random_policy(obs, rng):
        return int(rng.integers(0, 2))

    def balance(obs, rng):
        if rng.random() < 0.1:
            return int(rng.integers(0, 2))
        x, x_dot, th, th_dot = (f64(v) for v in obs)
        return 1 if 0.05 * x + 0.3 * x_dot + 3.0 * th + 1.0 * th_dot > 0 else 0

    return {"random": random_policy, "balance": balance}[kind]


def acrobot_policy(kind):
    def random_policy(obs, rng):
        return int(rng.integers(0, 3))

    def pump(obs, rng):
        # Torque along the second joint's angular velocity pumps energy into the swing.
        if rng.random() < 0.05:
            return int(rng.integers(0, 3))
        return 2 if f64(obs[5]) > 0 else 0

    return {"random": random_policy, "pump": pump}[kind]


def pendulum_policy(kind):
    def random_policy(obs, rng):
        return [f32_uniform(rng, -2.0, 2.0)]

    def wide(obs, rng):  # beyond the Box bounds: exercises the environment's own np.clip
        return [f32_uniform(rng, -3.0, 3.0)]

    return {"random": random_policy, "wide": wide}[kind]


def mcc_policy(kind):
    def random_policy(obs, rng):
        return [f32_uniform(rng, -1.0, 1.0)]

    def wide(obs, rng):  # beyond the Box bounds: clipped force, unclipped reward term
        return [f32_uniform(rng, -1.5, 1.5)]

    def pump(obs, rng):
        # Push along the velocity: reaches the flag in about a hundred steps.
        return [1.0 if f64(obs[1]) >= 0 else -1.0]

    return {"random": random_policy, "wide": wide, "pump": pump}[kind]


def run_case(env, seed, policy, policy_kind, max_steps, extra_after_termination=0):
    action_rng = new_rng(1_000_003 + seed)
    obs = env.reset(seed)
    case = {
        "seed": seed,
        "policy": policy_kind,
        "reset_obs": [f64(v) for v in obs],
        "reset_state": [f64(v) for v in env.state],
        "actions": [],
        "obs": [],
        "state": [],
        "reward": [],
        "terminated": [],
        "truncated": [],
    }
    if isinstance(env, AcrobotRef):
        # What the C++ port computes at reset: cos/sin of the float32 angles in double precision,
        # rounded to float32. Gymnasium (reset_obs) uses numpy's own float32 sin/cos, which is not
        # correctly rounded (up to ~1.5 ulp); the two can differ in the last float32 bit.
        s = env.state
        case["reset_obs_rounded_libm"] = [
            f64(np.float32(math.cos(f64(s[0])))),
            f64(np.float32(math.sin(f64(s[0])))),
            f64(np.float32(math.cos(f64(s[1])))),
            f64(np.float32(math.sin(f64(s[1])))),
            f64(s[2]),
            f64(s[3]),
        ]
    remaining_after_end = None
    for _ in range(max_steps):
        action = policy(obs, action_rng)
        step_action = np.array(action, dtype=np.float64) if isinstance(action, list) else action
        obs, reward, terminated, truncated = env.step(step_action)
        case["actions"].append(action)
        case["obs"].append([f64(v) for v in obs])
        case["state"].append([f64(v) for v in env.state])
        case["reward"].append(f64(reward))
        case["terminated"].append(bool(terminated))
        case["truncated"].append(bool(truncated))
        if remaining_after_end is None and (terminated or truncated):
            remaining_after_end = extra_after_termination if terminated else 0
        elif remaining_after_end is not None:
            remaining_after_end -= 1
        if remaining_after_end is not None and remaining_after_end <= 0:
            break
    return case


def classic_control_reference():
    envs = []

    def add(env_id, params, make, policy_for, plan):
        cases = []
        for seed, kind, steps, extra in plan:
            env = make()
            cases.append(run_case(env, seed, policy_for(kind), kind, steps, extra))
        envs.append({"id": env_id, "params": params, "max_episode_steps": make().max_episode_steps, "cases": cases})

    # (seed, policy, step cap, extra steps after termination). Caps at the time limit run whole episodes.
    add("CartPole-v1", {}, CartPoleRef, cartpole_policy,
        [(0, "random", 500, 3), (1, "balance", 500, 0), (7, "random", 500, 0),
         (123456789, "balance", 500, 0), (2**31 + 5, "random", 500, 0)])
    add("Acrobot-v1", {}, AcrobotRef, acrobot_policy,
        [(0, "random", 500, 0), (1, "pump", 500, 0), (7, "random", 200, 0),
         (123456789, "pump", 500, 0), (2**31 + 5, "random", 200, 0)])
    add("Pendulum-v1", {}, PendulumRef, pendulum_policy,
        [(0, "random", 200, 0), (1, "wide", 200, 0), (7, "random", 200, 0),
         (123456789, "random", 200, 0), (2**31 + 5, "wide", 200, 0)])
    add("Pendulum-v1", {"g": 9.81}, lambda: PendulumRef(g=9.81), pendulum_policy,
        [(7, "wide", 200, 0)])
    add("MountainCarContinuous-v0", {}, MountainCarContinuousRef, mcc_policy,
        [(0, "random", 999, 0), (1, "pump", 999, 0), (7, "wide", 200, 0),
         (123456789, "pump", 999, 0), (2**31 + 5, "random", 200, 0)])
    return {
        "generator": "tests/reference/classic_control_reference.py",
        "numpy_version": np.__version__,
        "envs": envs,
    }


# --------------------------------------------------------------------------------------------------
# Raw numpy draws for the PCG64 / SeedSequence port.
# --------------------------------------------------------------------------------------------------


def lemire32_rejections(seed, lo, hi, count):
    """Counts how often numpy's 32-bit Lemire sampler rejects a draw while producing `count` values of
    integers(lo, hi) (a pure-Python model of the draws, cross-checked against numpy)."""
    bits = np.random.PCG64(np.random.SeedSequence(seed))
    gen = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))
    buffered = []

    def next32():
        if buffered:
            return buffered.pop()
        v = int(bits.random_raw())
        buffered.append(v >> 32)
        return v & 0xFFFFFFFF

    rng = hi - lo - 1
    excl = rng + 1
    threshold = (0xFFFFFFFF - rng) % excl
    rejections = 0
    for _ in range(count):
        m = next32() * excl
        while (m & 0xFFFFFFFF) < threshold:
            rejections += 1
            m = next32() * excl
        value = lo + (m >> 32)
        assert value == int(gen.integers(lo, hi)), "Lemire model disagrees with numpy"
    return rejections


def numpy_random_reference():
    out = {"generator": "tests/reference/classic_control_reference.py", "numpy_version": np.__version__}

    seed_sequences = []
    for entropy in [0, 1, 42, 2**32 - 1, 2**32, 2**32 + 7, 2**63 + 12345, 2**64 - 1,
                    [1, 2, 3], [0xDEADBEEF, 0, 7, 0xFFFFFFFF], [1, 2, 3, 4, 5, 6, 7, 8, 9]]:
        ss = np.random.SeedSequence(entropy)
        entry = {"pool": [int(v) for v in ss.pool],
                 "generate_state_4": [int(v) for v in ss.generate_state(4, np.uint32)],
                 "generate_state_8": [int(v) for v in ss.generate_state(8, np.uint32)],
                 "generate_state_11": [int(v) for v in ss.generate_state(11, np.uint32)]}
        if isinstance(entropy, list):
            entry["entropy_words"] = entropy
        else:
            entry["seed"] = entropy
        g = np.random.Generator(np.random.PCG64(ss))
        entry["random"] = [f64(v) for v in g.random(5)]
        seed_sequences.append(entry)
    out["seed_sequences"] = seed_sequences

    streams = []
    for seed in [0, 1, 7, 42, 123456789, 2**31 + 5, 2**40 + 3]:
        raw = np.random.PCG64(np.random.SeedSequence(seed))
        g = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))
        u = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))
        streams.append({
            "seed": seed,
            "raw_uint64": [int(v) for v in raw.random_raw(16)],
            "random": [f64(v) for v in g.random(16)],
            "uniform_m1_1": [f64(u.uniform(-1.0, 1.0)) for _ in range(8)],
        })
    out["streams"] = streams

    integer_draws = []
    ranges = [(0, 2), (0, 3), (0, 10), (-5, 5), (0, 1000003), (0, 2**31 + 1), (7, 8),
              (0, 2**32), (0, 2**32 + 5), (-2**40, 2**40), (0, 2**62 + 1), (-2**62, 2**62),
              (-2**63, 2**63 - 1)]
    for seed in [0, 123456789]:
        for lo, hi in ranges:
            g = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))
            values = [int(g.integers(lo, hi)) for _ in range(40)]
            entry = {"seed": seed, "low": lo, "high": hi, "values": values}
            if hi - lo - 1 < 0xFFFFFFFF and hi - lo > 1:
                entry["lemire32_rejections"] = lemire32_rejections(seed, lo, hi, 40)
            integer_draws.append(entry)
    assert any(e.get("lemire32_rejections", 0) > 0 for e in integer_draws), "no Lemire rejection recorded"
    out["integers"] = integer_draws

    # Interleaved draws: 32-bit (buffered halves of one 64-bit output) and 64-bit draws mixed.
    mixed = []
    for seed in [3, 2**32 + 9]:
        g = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))
        pattern_rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed + 1)))
        ops = []
        for _ in range(120):
            kind = int(pattern_rng.integers(0, 5))
            if kind == 0:
                ops.append({"op": "random", "value": f64(g.random())})
            elif kind == 1:
                ops.append({"op": "integers", "low": 0, "high": 10, "value": int(g.integers(0, 10))})
            elif kind == 2:
                ops.append({"op": "integers", "low": 0, "high": 2**31 + 1, "value": int(g.integers(0, 2**31 + 1))})
            elif kind == 3:
                ops.append({"op": "integers", "low": 0, "high": 2**40, "value": int(g.integers(0, 2**40))})
            else:
                ops.append({"op": "uniform", "low": -0.05, "high": 0.05, "value": f64(g.uniform(-0.05, 0.05))})
        mixed.append({"seed": seed, "ops": ops})
    out["mixed"] = mixed
    return out


def write_json(path: Path, payload) -> None:
    # json writes Python floats with repr(): the shortest text that reads back to the same double.
    text = json.dumps(payload, separators=(",", ":"), allow_nan=False)
    path.write_text(text + "\n", encoding="ascii")
    print(f"wrote {path} ({len(text)} bytes)")


def main() -> None:
    check_numpy()
    DATA_DIR.mkdir(parents=True, exist_ok=True)
    write_json(DATA_DIR / "classic_control_reference.json", classic_control_reference())
    write_json(DATA_DIR / "numpy_random_reference.json", numpy_random_reference())


if __name__ == "__main__":
    main()
