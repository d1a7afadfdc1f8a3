#!/usr/bin/python3
"""Extracts the subset of the BipedalWalker golden traces that tests/unit/test_bipedal_walker.cpp uses.

The golden files (golden_{normal,hardcore}.json, about 5 MB) were recorded from Gymnasium's
BipedalWalker-v3 on pybox2d 2.3.10 (seeds 0, 1, 2); see the bipedal-walker.md spec. This keeps, per
seed: every RNG draw, the initial force, the terrain, the static bodies, the state after reset, the
50-step fixed-action trace (traceA) and, of the heuristic episode (traceB), the observation, applied
action, reward, hull pose and heuristic state per step. Doubles are written with repr, so nothing is rounded.

Usage: extract_bipedal_golden.py SRC_DIR DST_DIR   (e.g. /work/shared/data/bipedal tests/data/bipedal)
"""
import json
import sys

KEEP = ["rng_draws", "initial_force_x", "terrain_x", "terrain_y", "static_bodies_in_creation_order",
        "obs_after_reset", "bodies_after_reset", "joints_after_reset", "traceA_fixed_actions", "traceB_return"]


def main(src, dst):
    for mode in ("normal", "hardcore"):
        with open(f"{src}/golden_{mode}.json") as f:
            golden = json.load(f)
        out = {"env": golden["env"], "seeds": {}}
        for seed, data in golden["seeds"].items():
            kept = {k: data[k] for k in KEEP}
            kept["traceB_heuristic"] = [{"a": s["a"], "obs": s["obs"], "r": s["r"], "state": s["state"],
                                         "moving_leg": s["moving_leg"], "hull": s["hull"]} for s in data["traceB_heuristic"]]
            out["seeds"][seed] = kept
        with open(f"{dst}/golden_{mode}_subset.json", "w") as f:
            json.dump(out, f, separators=(",", ":"))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
