#!/usr/bin/env python3
"""Writes a compact copy of the champion traces recorded in the original BipedalWalker-v3
(Gymnasium on pybox2d 2.3.10) for the open-loop replay test and `tpg bipedal-replay`.

Input: champion_traces_shared.json.gz (24 episodes: 8 champions x seeds 0, 1, 2; see its 'about'
and 'encoding' fields). Output: per episode the first --steps steps, each one hex string of
float32 bit patterns (big-endian, 8 hex digits each):

  4 motor commands, then the chosen internals after the step, then one hex digit of the
  foot-contact flags in the step's observation (bit 0: obs[8], leg 0; bit 1: obs[13], leg 1).

A motor command is sign(a) * float32(80 * min(|a|, 1)), which is all of the action the physics
sees (motorSpeed = SPEED * sign(a), maxMotorTorque = float32(80 * clip(|a|, 0, 1))); the replay
passes a = command / 80, which gives back exactly the same float32 torque (checked below). The
rewards' torque cost is therefore not reproduced exactly; the replay compares the physics only.

Usage:
  /usr/bin/python3 scripts/make_bipedal_replay_data.py SRC.json.gz OUT.json [--steps N] [--all-internals]
"""
import argparse
import gzip
import json
import struct

import numpy as np

ALL_INTERNALS = ["hull_x", "hull_y", "hull_angle",
                 "hip0_angle", "hip0_speed", "knee0_angle", "knee0_speed",
                 "hip1_angle", "hip1_speed", "knee1_angle", "knee1_speed"]
POSITION_INTERNALS = [0, 1, 2, 3, 5, 7, 9]  # poses and joint angles, not speeds


def f32hex(v):
    return struct.pack(">f", np.float32(v)).hex()


def command(a):
    s = np.float32(80.0 * min(abs(a), 1.0))
    c = -s if a < 0 else (s if a > 0 else np.float32(0.0))
    back = c / 80.0  # double
    assert np.float32(80.0 * min(abs(float(back)), 1.0)) == s and np.sign(back) == np.sign(a), a
    return c


def main():
    p = argparse.ArgumentParser()
    p.add_argument("src")
    p.add_argument("out")
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--all-internals", action="store_true")
    args = p.parse_args()
    d = json.load(gzip.open(args.src))
    keep = list(range(11)) if args.all_internals else POSITION_INTERNALS
    episodes = []
    for agent in d["agents"]:
        for e in agent["episodes"]:
            n = min(args.steps, e["length"])
            steps = []
            for t in range(n):
                h = "".join(f32hex(command(a)) for a in e["steps"]["actions"][t])
                h += "".join(e["steps"]["internals"][t][k] for k in keep)
                obs = e["steps"]["observations"][t]
                c = (1 if struct.unpack(">f", bytes.fromhex(obs[8]))[0] else 0) | \
                    (2 if struct.unpack(">f", bytes.fromhex(obs[13]))[0] else 0)
                h += "%x" % c
                steps.append(h)
            episodes.append({"run": agent["run"], "seed": e["seed"], "length": e["length"],
                             "return": e["return"], "terminated": e["terminated"],
                             "reset_internals": "".join(e["reset_internals"][k] for k in keep),
                             "steps": steps})
    out = {
        "about": "Open-loop replay data: the first steps of the 24 champion episodes recorded in the "
                 "original BipedalWalker-v3 (" + d["env"]["gymnasium"] + ", pybox2d " + d["env"]["pybox2d"] +
                 "), made by scripts/make_bipedal_replay_data.py from champion_traces_shared.json.gz "
                 "(--steps " + str(args.steps) + (" --all-internals" if args.all_internals else "") + ").",
        "encoding": "each step: one hex string of float32 bit patterns (8 hex digits, big-endian): 4 motor "
                    "commands sign(a)*float32(80*min(|a|,1)) (replay a = command/80), then the internals "
                    "named in 'internals' after the step, then one hex digit: the observation's foot "
                    "contacts (bit 0 leg 0, bit 1 leg 1)",
        "internals": [ALL_INTERNALS[k] for k in keep],
        "episodes": episodes,
    }
    with open(args.out, "w") as f:
        json.dump(out, f, separators=(",", ":"))
        f.write("\n")


if __name__ == "__main__":
    main()
