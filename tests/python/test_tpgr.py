#!/usr/bin/python3
"""The Python module tpgr (issue 16): a champion acts through Python exactly as through `tpg eval`;
tpgr.make episodes equal `tpg play` episodes (Box, Discrete and multi-button spaces); bad files and
arguments raise Python exceptions with the engine's message and never crash the interpreter.
Run by ctest with PYTHONPATH = build/python and TPG_BINARY = build/tpg."""

import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import tpgr

TPG = os.environ["TPG_BINARY"]
DATA = os.environ["TPG_TEST_DATA_DIR"]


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
