#!/usr/bin/python3
"""The Python module tpgr (issue 16): a champion acts through Python exactly as through `tpg eval`;
tpgr.make episodes equal `tpg play` episodes (Box, Discrete and multi-button spaces); bad files and
arguments raise Python exceptions with the engine's message and never crash the interpreter.
Run by ctest with PYTHONPATH = build/python and TPG_BINARY = build/tpg."""

import json
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import tpgr

TPG = os.environ["TPG_BINARY"]
DATA = os.environ["TPG_TEST_DATA_DIR"]
MOD = re.escape(__name__)  # the module of the test environments: their ids are python:MOD.Class


def tpg(*args):
    r = subprocess.run([TPG, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"tpg {' '.join(args)}: {r.stderr}")
    return r.stdout


def play(agent, env, seed, policy=None):
    """One episode with Gymnasium's loop; returns (return, length)."""
    obs, info = env.reset(seed=seed)
    if agent is not None:
        agent.reset(seed=seed)
    ret, n = 0.0, 0
    while True:
        action = agent.act(obs) if agent is not None else policy(obs)
        obs, r, terminated, truncated, info = env.step(action)
        ret += r
        n += 1
        if terminated or truncated:
            return ret, n


def untimed(path):
    """log.csv without its wall_s / cpu_s columns."""
    with open(path) as f:
        return [",".join(c for i, c in enumerate(line.split(",")) if i not in (1, 2)) for line in f]


class Box:
    def __init__(self, low, high):
        self.low, self.high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
        self.shape = self.low.shape


class Walk:
    """A 1-D walk to a target drawn from the reset seed: reward -|x - target| per step, 50 steps."""
    observation_space = Box([-10.0, -10.0], [10.0, 10.0])
    action_space = Box([-1.0], [1.0])
    max_episode_steps = 50

    def reset(self, seed=None, options=None):
        self.rng = np.random.default_rng(seed)
        self.x, self.target, self.t = 0.0, float(self.rng.uniform(-5, 5)), 0
        return np.array([self.x, self.target]), {}

    def step(self, action):
        self.x += float(np.clip(action[0], -1, 1))
        self.t += 1
        return np.array([self.x, self.target]), -abs(self.x - self.target), False, self.t >= 50, {}


class BrokenWalk(Walk):
    def step(self, action):
        raise ZeroDivisionError("broken step")


class Discrete:
    def __init__(self, n, start=0):
        self.n, self.start = n, start


class MultiBinary:
    def __init__(self, n):
        self.n = n
        self.shape = (n,)


class Choose:
    """Ten steps of one action each; reward `reward` at step 3, observation `obs` from step 2 on."""
    observation_space = Box([-1.0], [1.0])
    max_episode_steps = 10

    def __init__(self, action_space=None, reward=1.0, obs=0.5):
        self.action_space = Discrete(2) if action_space is None else action_space
        self.reward, self.obs, self.actions = reward, obs, []

    def reset(self, seed=None, options=None):
        self.t = 0
        return np.array([0.0]), {}

    def step(self, action):
        self.t += 1
        self.actions.append(action)
        return (np.array([self.obs if self.t >= 2 else 0.0]), self.reward if self.t == 3 else 0.0, False,
                self.t >= 10, {})


class NoSpaces:
    def reset(self, seed=None, options=None):
        return np.zeros(1), {}

    def step(self, action):
        return np.zeros(1), 0.0, False, True, {}


class OldStep(Choose):
    def step(self, action):
        return np.array([0.0]), 0.0, False, {}  # gym's 4-tuple


class Tpgr(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.champions = {}
        for name, text in {
            "pendulum": 'env = "Pendulum-v1"\naction = "program"\nN = 16\nG = 4\ne = 2\nseed = 3\n',
            "cartpole": 'env = "CartPole-v1"\naction = "discrete"\nN = 16\nG = 4\ne = 2\nseed = 4\n',
            "memory": 'env = "CartPoleNoVel-v1"\naction = "discrete"\nN = 16\nG = 4\ne = 2\nseed = 5\n'
                      'ops = "memory"\nmemory_scope = "population"\n',
        }.items():
            cfg = os.path.join(cls.tmp.name, name + ".toml")
            with open(cfg, "w") as f:
                f.write(text)
            out = os.path.join(cls.tmp.name, name)
            tpg("train", cfg, "--out", out, "--threads", "1")
            cls.champions[name] = os.path.join(out, "champion.json")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_champions_act_as_in_tpg_eval(self):
        for name, env_id in (("pendulum", "Pendulum-v1"), ("cartpole", "CartPole-v1"), ("memory", "CartPoleNoVel-v1")):
            with self.subTest(name):
                want = json.loads(tpg("eval", self.champions[name], "--episodes", "4", "--seed", "7", "--json"))
                agent, env = tpgr.load(self.champions[name]), tpgr.make(env_id)
                got = [play(agent, env, 7 + k) for k in range(4)]
                self.assertEqual([r for r, _ in got], want["returns"])
                self.assertEqual([n for _, n in got], want["lengths"])

    def test_make_env_is_the_agents_recorded_environment(self):
        # A walker champion trained with the harness's periodic inputs and physics "2.3": make_env gives
        # its 30-value observation and physics without the user naming them, and plays as `tpg eval`.
        champion = os.path.join(DATA, "bipedal", "main_job_agents", "main_seed1.json")
        agent = tpgr.load(champion)
        env = agent.make_env()
        self.assertEqual(env.observation_space.shape, agent.observation_space.shape)
        want = json.loads(tpg("eval", champion, "--episodes", "1", "--seed", "4", "--json"))
        self.assertEqual(play(agent, env, 4)[0], want["returns"][0])
        for name in ("pendulum", "cartpole"):
            a = tpgr.load(self.champions[name])
            self.assertEqual(a.make_env().id, a.env_id)
        with self.assertRaises(ValueError):
            agent.make_env(task=1)
        with self.assertRaises(TypeError):
            agent.make_env(task="0")

    def test_make_equals_tpg_play(self):
        # A multi-button ViZDoom task with the idle policy (no button), a Box task played by a champion.
        want = json.loads(tpg("play", "VizdoomBasic-v0", "--policy", "idle", "--episodes", "2", "--seed", "3", "--json"))
        env = tpgr.make("VizdoomBasic-v0", frame_skip=4)
        self.assertEqual(env.action_space.kind, "MultiBinary")
        got = [play(None, env, 3 + k, policy=lambda obs: np.zeros(env.action_space.n, dtype=np.int64)) for k in range(2)]
        self.assertEqual([r for r, _ in got], want["returns"])
        self.assertEqual([n for _, n in got], want["lengths"])
        want = json.loads(tpg("play", "Pendulum-v1", "--policy", self.champions["pendulum"], "--episodes", "2",
                              "--seed", "11", "--json"))
        agent, env = tpgr.load(self.champions["pendulum"]), tpgr.make("Pendulum-v1")
        self.assertEqual([play(agent, env, 11 + k)[0] for k in range(2)], want["returns"])

    def test_spaces_and_agent_info(self):
        env = tpgr.make("BipedalWalker-v3", physics="2.3")
        self.assertEqual(env.observation_space.shape, (24,))
        self.assertEqual(env.action_space.kind, "Box")
        self.assertEqual(list(env.action_space.high), [1.0, 1.0, 1.0, 1.0])
        self.assertEqual(env.max_episode_steps, 1600)
        obs, info = env.reset(seed=0)
        self.assertEqual(obs.shape, (24,))
        self.assertEqual(tpgr.make("CartPole-v1").action_space.n, 2)
        a = tpgr.load(self.champions["pendulum"])
        self.assertEqual((a.env_id, a.algorithm, a.action_kind), ("Pendulum-v1", "tpg", "program"))
        c = a.complexity()
        self.assertGreaterEqual(c["learners"], 2)
        self.assertGreaterEqual(c["instructions"], c["effective_instructions"])
        self.assertTrue(a.dot().startswith("digraph tpg {"))
        # The C export from Python is the command's, byte for byte.
        with tempfile.TemporaryDirectory() as tmp:
            c = os.path.join(tmp, "walker.c")
            subprocess.run([TPG, "export", self.champions["pendulum"], "--lang", "c", "-o", c, "--name", "walker"],
                           check=True, capture_output=True)
            with open(c) as f:
                self.assertEqual(a.export_c("walker"), f.read())
        with self.assertRaises(ValueError):
            a.export_c("9lives")
        self.assertEqual(a.act(np.zeros(3)).shape, (1,))
        self.assertEqual(tpgr.load(self.champions["cartpole"]).act([0.0, 0.0, 0.0, 0.0]).shape, ())

    def test_errors_are_exceptions(self):
        a = tpgr.load(self.champions["pendulum"])
        with self.assertRaisesRegex(ValueError, "expected an observation of 3 numbers for Pendulum-v1, got 2"):
            a.act(np.zeros(2))
        with self.assertRaisesRegex(ValueError, "expected a number"):
            tpgr.make("Pendulum-v1", g="heavy")
        with self.assertRaises(Exception) as e:
            tpgr.make("CartPol-v1")
        self.assertIn("CartPole-v1", str(e.exception))  # did-you-mean
        env = tpgr.make("CartPole-v1")
        with self.assertRaisesRegex(ValueError, "call reset"):
            env.step(0)
        env.reset(seed=0)
        with self.assertRaisesRegex(ValueError, "outside Discrete"):
            env.step(5)
        with self.assertRaises(Exception) as e:
            tpgr.load(os.path.join(self.tmp.name, "missing.json"))
        self.assertIn("missing.json", str(e.exception))

    def test_train_gives_the_cli_run_and_the_same_run_twice(self):
        text = 'env = "Pendulum-v1"\naction = "program"\nN = 16\nG = 4\ne = 2\nseed = 9\n'
        cfg = os.path.join(self.tmp.name, "train.toml")
        with open(cfg, "w") as f:
            f.write(text)
        runs = [os.path.join(self.tmp.name, f"py{k}") for k in range(2)]
        seen = []
        self.assertEqual(tpgr.train(text, runs[0], threads=2, progress=lambda s: seen.append(s["generation"])),
                         os.path.join(runs[0], "champion.json"))
        self.assertEqual(seen, [0, 1, 2, 3])
        tpgr.train(cfg, runs[1], threads=1)  # a path this time
        cli = os.path.join(self.tmp.name, "cli")
        tpg("train", cfg, "--out", cli, "--threads", "2")
        for other in (runs[1], cli):
            for name in ("champion.json", "checkpoint.json", "config.toml"):
                with open(os.path.join(runs[0], name)) as a, open(os.path.join(other, name)) as b:
                    self.assertEqual(a.read(), b.read(), f"{other}/{name}")
            self.assertEqual(untimed(os.path.join(runs[0], "log.csv")), untimed(os.path.join(other, "log.csv")))

    def test_train_stops_on_a_callback_exception_after_a_checkpoint(self):
        out = os.path.join(self.tmp.name, "stopped")

        def stop(s):
            if s["generation"] == 1:
                raise KeyError("enough")
        with self.assertRaisesRegex(KeyError, "enough"):
            tpgr.train('env = "Pendulum-v1"\nN = 16\nG = 50\ne = 2\n', out, progress=stop)
        self.assertTrue(os.path.exists(os.path.join(out, "checkpoint.json")))
        tpg("train", "--resume", out, "--generations", "3")  # resumable as any run
        with self.assertRaisesRegex(Exception, "out of range"):
            tpgr.train("N = -1\n", os.path.join(self.tmp.name, "bad"))

    def test_train_on_python_environments(self):
        cfg = 'env = "CartPole-v1"\naction = "discrete"\nN = 16\nG = 4\ne = 2\nseed = 4\n'
        # The C++ CartPole as a Python object: the same evolution as the built-in environment.
        builtin = os.path.join(self.tmp.name, "cp_builtin")
        python = os.path.join(self.tmp.name, "cp_python")
        tpgr.train(cfg, builtin, threads=1)
        champion = tpgr.train(cfg, python, env=tpgr.make("CartPole-v1"), threads=1)
        self.assertEqual(untimed(os.path.join(builtin, "log.csv")), untimed(os.path.join(python, "log.csv")))
        with open(os.path.join(python, "config.toml")) as f:
            self.assertIn('env = "python:tpgr.Env"', f.read())
        # tpg eval cannot build a Python environment, and says where to go.
        r = subprocess.run([TPG, "eval", champion], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("is a Python environment, which only Python can supply", r.stderr)
        agent = tpgr.load(champion, env=tpgr.make("CartPole-v1"))
        want = json.loads(tpg("eval", os.path.join(builtin, "champion.json"), "--episodes", "2", "--json"))
        env = tpgr.make("CartPole-v1")
        self.assertEqual([play(agent, env, k)[0] for k in range(2)], want["returns"])
        # A Python env's time limit is the object's, not the file's: a file that recorded another one
        # (an older module recorded `frames` for an env without a limit) loads with env= as before.
        with open(champion) as f:
            doc = json.load(f)
        doc["env"]["max_episode_steps"] = 123
        older = os.path.join(self.tmp.name, "older_limit.json")
        with open(older, "w") as f:
            json.dump(doc, f)
        self.assertEqual([play(tpgr.load(older, env=tpgr.make("CartPole-v1")), env, k)[0] for k in range(2)],
                         want["returns"])
        # A pure-Python environment class (called once): deterministic runs, and clear refusals.
        runs = [os.path.join(self.tmp.name, f"walk{k}") for k in range(2)]
        for run in runs:
            tpgr.train('N = 12\nG = 3\ne = 2\nseed = 2\naction = "program"\n', run, env=Walk, threads=1)
        for name in ("champion.json", "checkpoint.json", "config.toml"):
            with open(os.path.join(runs[0], name)) as a, open(os.path.join(runs[1], name)) as b:
                self.assertEqual(a.read(), b.read(), name)
        self.assertEqual(untimed(os.path.join(runs[0], "log.csv")), untimed(os.path.join(runs[1], "log.csv")))
        with self.assertRaisesRegex(ValueError, "evaluated on one thread"):
            tpgr.train('N = 12\nG = 3\n', os.path.join(self.tmp.name, "walk_threads"), env=Walk, threads=2)
        with self.assertRaisesRegex(ZeroDivisionError, "broken step"):
            tpgr.train('N = 12\nG = 3\naction = "program"\n', os.path.join(self.tmp.name, "walk_broken"),
                       env=BrokenWalk, threads=1)

    def cfg(self, action="program"):
        return f'N = 8\nG = 2\ne = 2\nseed = 1\naction = "{action}"\n'

    def out(self, name):
        return os.path.join(self.tmp.name, name)

    def test_python_action_spaces_are_checked_where_they_enter(self):
        # Issue 31: Discrete(0) was a modulo by zero (SIGFPE) in the output mapping.
        cases = [
            (Discrete(0), ValueError, r"env\.action_space\.n = 0; expected an integer >= 1"),
            (Discrete(-3), ValueError, r"env\.action_space\.n = -3; expected an integer >= 1"),
            (Discrete(2.5), TypeError, r"env\.action_space\.n = 2\.5 \(float\); expected an integer"),
            (Discrete("2"), TypeError, r"env\.action_space\.n = '2' \(str\); expected an integer"),
            (Discrete(2**70), ValueError, r"env\.action_space\.n = 1180591620717411303424; expected an integer"),
            (Discrete(2, start=2**63 - 1), ValueError, r"env\.action_space\.start = 9223372036854775807"),
            (MultiBinary(0), ValueError, r"env\.action_space\.n = 0; expected an integer in \[1, 64\]"),
            (MultiBinary(65), ValueError, r"env\.action_space\.n = 65; expected an integer in \[1, 64\]"),
            (Box([], []), ValueError, r"env\.action_space: low and high are empty; expected at least one dimension"),
            (Box([0.0, 0.0], [1.0]), ValueError, r"env\.action_space: low has 2 values and high 1; expected"),
            (Box([np.nan], [1.0]), ValueError, r"env\.action_space\.low\[0\] = nan; expected a finite number"),
            (Box([-1.0], [np.inf]), ValueError, r"env\.action_space\.high\[0\] = inf; expected a finite number"),
            (Box([1.0, 1.0], [2.0, 0.0]), ValueError, r"env\.action_space: low\[1\] = 1 > high\[1\] = 0; expected"),
            (object(), ValueError, r"env\.action_space: expected a Box \(low, high\), Discrete \(n\) or MultiBinary"),
        ]
        for space, error, message in cases:
            for action in ("program", "discrete"):
                with self.subTest(f"{type(space).__name__} {getattr(space, '__dict__', '')} {action}"):
                    with self.assertRaisesRegex(error, message):
                        tpgr.train(self.cfg(action), self.out("space"), env=lambda: Choose(space), threads=1)
        with self.assertRaisesRegex(ValueError, r"env\.observation_space\.low\[0\] = nan"):
            env = Choose()
            env.observation_space = Box([np.nan], [1.0])
            tpgr.train(self.cfg(), self.out("space"), env=env, threads=1)
        # An agent file played on an environment whose space changed since.
        champion = tpgr.train(self.cfg(), self.out("choose"), env=Choose, threads=1)
        for space in (Discrete(0), MultiBinary(0), Box([], [])):
            with self.subTest(f"load {space.__class__.__name__}"), self.assertRaisesRegex(ValueError, "env.action_space"):
                tpgr.load(champion, env=Choose(space)).act([0.0])

    def test_a_discrete_start_offsets_the_actions(self):
        env = Choose(Discrete(2, start=5))
        tpgr.train(self.cfg("discrete"), self.out("start"), env=env, threads=1)
        self.assertTrue(env.actions)
        self.assertTrue(all(a in (5, 6) for a in env.actions), set(env.actions))

    def test_discrete_actions_are_integers_as_in_gymnasium(self):
        env = tpgr.make("CartPole-v1")
        env.reset(seed=0)
        for action, shown in ((1.5, r"1\.5 \(float\)"), ("1", r"'1' \(str\)"), (np.float64(1.0), r"1\.0 \(numpy\.float64\)"),
                              (np.array([1]), r"array\(\[1\]\) \(numpy\.ndarray\)"), (None, r"None \(NoneType\)"),
                              (np.bool_(True), r"True \(numpy\.bool_\)")):
            with self.subTest(repr(action)), self.assertRaisesRegex(
                    TypeError, rf"step: action = {shown}; expected an int or a numpy integer in \[0, 2\) for Discrete\(2\)"):
                env.step(action)
        with self.assertRaisesRegex(ValueError, r"step: action = 1180591620717411303424 is outside Discrete\(2\)"):
            env.step(2**70)
        for action in (1, np.int64(0), np.uint8(1), np.array(1), True):  # what Gymnasium's Discrete.contains accepts
            env.step(action)

    def test_box_actions_and_observations_are_numbers(self):
        # numpy's forced cast turned None into NaN and parsed strings; both are refused now.
        env = tpgr.make("Pendulum-v1")
        env.reset(seed=0)
        for action in (None, "1.5", ["0.5"]):
            with self.subTest(repr(action)), self.assertRaisesRegex(
                    TypeError, rf"step: action = {re.escape(repr(action))} \(\w+\); expected 1 numbers for Box\(1\)"):
                env.step(action)
        agent = tpgr.load(self.champions["pendulum"])
        for obs in (None, "0 0 0", ["0", "0", "0"]):
            with self.subTest(repr(obs)), self.assertRaisesRegex(
                    TypeError, rf"act: expected an observation of 3 numbers for Pendulum-v1, got {re.escape(repr(obs))}"):
                agent.act(obs)
        env.step(np.array([0.5]))
        env.step([True])

    def test_button_actions_are_zeros_and_ones(self):
        env = tpgr.make("VizdoomBasic-v0")
        env.reset(seed=0)
        for bad, shown in (([np.nan, 0, 0, 0, 0, 0], "nan"), ([0, 2, 0, 0, 0, 0], "2"), ([0, 0, 0.5, 0, 0, 0], "0.5")):
            k = [str(x) for x in bad].index(shown) if shown != "nan" else 0
            with self.subTest(shown), self.assertRaisesRegex(
                    ValueError, rf"step: action\[{k}\] = {shown}; expected 0 or 1 for MultiButton\(6\)"):
                env.step(np.array(bad, dtype=float))
        with self.assertRaisesRegex(TypeError, r"step: action = 'x' \(str\); expected 6 button values"):
            env.step("x")
        with self.assertRaisesRegex(TypeError, r"step: action = \['1', '0', '0', '0', '0', '0'\] \(list\); expected 6"):
            env.step(["1", "0", "0", "0", "0", "0"])
        env.step(np.ones(6, dtype=bool))
        env.step([0.0, 1.0, 0.0, 0.0, 0.0, 0.0])

    def test_python_env_rewards_and_observations_must_be_finite(self):
        for k, (env, message) in enumerate((
                (Choose(reward=np.nan), rf"python:{MOD}\.Choose: env\.step returned reward = nan at step 3 of the "
                                        r"episode with seed \d+; expected a finite number"),
                (Choose(reward=-np.inf), r"reward = -inf at step 3"),
                (Choose(obs=np.inf), rf"python:{MOD}\.Choose: env\.step returned observation\[0\] = inf at step 2 of "
                                     r"the episode with seed \d+; expected finite numbers"))):
            with self.subTest(message), self.assertRaisesRegex(ValueError, message):
                tpgr.train(self.cfg(), self.out(f"nan{k}"), env=env, threads=1)
        with self.assertRaisesRegex(TypeError, r"env\.step returned reward = 'x' \(str\) at step 3 .*; expected a number"):
            tpgr.train(self.cfg(), self.out("reward_str"), env=Choose(reward="x"), threads=1)
        with self.assertRaisesRegex(ValueError, r"env\.step returned a tuple of 4 values at step 1 of the episode with seed \d+; expected 5: \(obs, reward, "
                                                r"terminated, truncated, info\)"):
            tpgr.train(self.cfg(), self.out("old"), env=OldStep, threads=1)

    def test_train_checks_its_arguments_as_the_cli_does(self):
        text = 'env = "CartPole-v1"\nN = 8\nG = 1\ne = 2\n'
        out = self.out("args")
        cases = [
            (dict(seed=2**63), ValueError, r"seed = 9223372036854775808; expected an integer in \[0, 9223372036854775807\]"),
            (dict(seed=-1), ValueError, r"seed = -1; expected an integer in \[0, 9223372036854775807\]"),
            (dict(seed=1.5), TypeError, r"seed = 1\.5 \(float\); expected an integer in \[0, 9223372036854775807\]"),
            (dict(seed=True), TypeError, r"seed = True \(bool\); expected an integer"),
            (dict(generations=0), ValueError, r"generations = 0; expected an integer in \[1, 4294967295\]"),
            (dict(generations=2**32), ValueError, r"generations = 4294967296; expected an integer in \[1, 4294967295\]"),
            (dict(threads=-1), ValueError, r"threads = -1; expected an integer in \[0, 1024\]"),
            (dict(threads="2"), TypeError, r"threads = '2' \(str\); expected an integer in \[0, 1024\]"),
            (dict(progress=5), TypeError, r"progress = 5 \(int\); expected a callable or None"),
        ]
        for kwargs, error, message in cases:
            with self.subTest(kwargs), self.assertRaisesRegex(error, message):
                tpgr.train(text, out, **kwargs)
        missing = self.out("missing.toml")
        for config, error, message in (
                ("", ValueError, r"config = '': expected a TOML file's path or TOML text"),
                ("  \n", ValueError, r"config = '  \\n': expected a TOML file's path or TOML text"),
                (missing, RuntimeError, rf"config = '{missing}': no such file; expected a TOML file's path or TOML text"),
                (self.tmp.name, RuntimeError, rf"config = '{self.tmp.name}' is a directory; expected a TOML file"),
                (5, TypeError, r"config = 5 \(int\); expected a TOML file's path \(str or os\.PathLike\) or TOML text"),
                ("N = 8\n", RuntimeError, r"<config string>: key 'env' is missing"),  # as `tpg train` says of a file
                ('env = "Pendulum-v1"\nenv_params = { gravity = 3.0 }\n', RuntimeError,
                 r"<config string>: key 'env_params': Pendulum-v1: unknown parameter 'gravity'")):
            with self.subTest(config), self.assertRaisesRegex(error, message):
                tpgr.train(config, out)
        with self.assertRaisesRegex(TypeError, r"out = None \(NoneType\); expected a folder's path"):
            tpgr.train(text, None)
        with self.assertRaisesRegex(ValueError, r"out = '': expected a folder's path"):
            tpgr.train(text, "")
        cfg = self.out("args.toml")
        with open(cfg, "w") as f:
            f.write(text)
        # As `tpg train --out`: the run's config.toml would replace the config being read.
        folder = self.out("own_config")
        os.makedirs(folder)
        with open(os.path.join(folder, "config.toml"), "w") as f:
            f.write(text)
        with self.assertRaisesRegex(ValueError, rf"out: '{folder}' holds the config file {folder}/config\.toml, which "
                                                r"the run would replace"):
            tpgr.train(os.path.join(folder, "config.toml"), folder)
        self.assertEqual(tpgr.train(pathlib.Path(cfg), pathlib.Path(out), seed=2**63 - 1),
                         os.path.join(out, "champion.json"))

    def test_env_arguments_that_are_not_environments_are_named(self):
        text, out = self.cfg(), self.out("notenv")
        for env, message in (
                (5, r"env = 5 \(int\); expected a Gymnasium-like environment"),
                (lambda: 5, r"env: the factory <lambda> returned 5 \(int\); expected a Gymnasium-like environment"),
                (NoSpaces, r"env: a NoSpaces object has no observation_space; expected a Gymnasium-like environment")):
            with self.subTest(message), self.assertRaisesRegex(TypeError, message):
                tpgr.train(text, out, env=env, threads=1)
        champion = tpgr.train(text, self.out("choose2"), env=Choose, threads=1)
        with self.assertRaisesRegex(ValueError, rf"env: a Walk object \(python:{MOD}\.Walk\), but the agent was "
                                                rf"trained on python:{MOD}\.Choose; expected that environment"):
            tpgr.load(champion, env=Walk())
        with self.assertRaisesRegex(ValueError, rf"was trained on the Python environment python:{MOD}\.Choose; "
                                                r"expected it as env="):
            tpgr.load(champion)
        with self.assertRaisesRegex(ValueError, r"env: the agent plays CartPole-v1, a built-in environment; env= is "
                                                r"only for agents trained on a Python environment"):
            tpgr.load(self.champions["cartpole"], env=tpgr.make("CartPole-v1"))
        with self.assertRaisesRegex(TypeError, r"env = 5 \(int\); expected a Gymnasium-like environment"):
            tpgr.load(champion, env=5)
        with self.assertRaisesRegex(TypeError, r"path = 5 \(int\); expected a file's path \(str or os\.PathLike\)"):
            tpgr.load(5)
        with self.assertRaisesRegex(TypeError, r"env_id = 5 \(int\); expected a Gymnasium id string"):
            tpgr.make(5)
        agent, env = tpgr.load(self.champions["cartpole"]), tpgr.make("CartPole-v1")
        for obj in (agent, env):
            with self.subTest(type(obj).__name__):
                with self.assertRaisesRegex(ValueError, r"seed = -1; expected an integer in \[0, 9223372036854775807\]"):
                    obj.reset(seed=-1)
                with self.assertRaisesRegex(TypeError, r"seed = 'a' \(str\); expected an integer"):
                    obj.reset(seed="a")

    def test_malformed_agent_files_raise_and_never_crash(self):
        folder = os.path.join(DATA, "malformed", "agent")
        files = sorted(os.listdir(folder))
        self.assertGreater(len(files), 10)
        for name in files:
            with self.subTest(name), self.assertRaises(Exception) as e:
                tpgr.load(os.path.join(folder, name))
            self.assertIn(name, str(e.exception))


if __name__ == "__main__":
    unittest.main()
