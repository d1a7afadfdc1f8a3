#!/usr/bin/python3
"""Strong-scaling model of `tpg train --backend mpi` (issue 18; docs/distributed.md), from measurements.

A generation's time on P worker cores is the serial part on rank 0 (evolution, the champion's traced
episode, files: the generation's wall time minus its evaluation's) plus the makespan of its jobs on a
dynamic queue: each worker takes the next job when it is free (as the backend hands out units), the
jobs' durations are real episode lengths times the measured cost of a step, and rank 0 can hand out
one unit per `unit_us` (its measured cost per unit: encode, send, receive, decode). Efficiency is the
one-core time over P times the P-core time.

  scripts/mpi_scaling_model.py --bench results/bipedal/bench/tpgr_t1.json \\
      --checkpoint results/mpi/episode_lengths_tpgr_pytpg_gen6.json --generations 5 6 7 --unit-us 30

Prints a table (cores, seconds per generation, efficiency, hours for 10,000 generations).
"""

import argparse
import heapq
import json


def makespan(durations, workers, unit_s):
    """Dynamic queue: job i is handed out no earlier than i * unit_s, to the first free worker."""
    free = [0.0] * workers
    heapq.heapify(free)
    end = 0.0
    for i, d in enumerate(durations):
        start = max(heapq.heappop(free), i * unit_s)
        heapq.heappush(free, start + d)
        end = max(end, start + d)
    return end


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", required=True, help="bench_thesis_scale --json output (per-generation split)")
    ap.add_argument("--checkpoint", required=True,
                    help="a checkpoint.json of the same config (its episode records), or a JSON file "
                         "{\"lengths\": [...]} such as results/mpi/episode_lengths_tpgr_pytpg_gen6.json")
    ap.add_argument("--generations", type=int, nargs="+", default=[5, 6, 7], help="bench generations to model")
    ap.add_argument("--unit-us", type=float, default=25.0, help="rank 0's cost per work unit, microseconds")
    ap.add_argument("--cores", type=int, nargs="+", default=[1, 2, 3, 8, 16, 32, 64, 128, 256])
    ap.add_argument("--protocol", type=int, default=10000, help="generations of the full protocol")
    a = ap.parse_args()

    bench = {g["generation"]: g for g in json.load(open(a.bench))["generations"]}
    ck = json.load(open(a.checkpoint))
    lengths = list(ck["lengths"]) if "lengths" in ck else []
    for team in ck.get("teams", []):
        for ep in team.get("episodes", []):  # [task, seed, return, length]
            lengths.append(ep["length"] if isinstance(ep, dict) else ep[3])
    if not lengths:
        raise SystemExit(f"{a.checkpoint}: no episode records")

    print(f"# {len(lengths)} episode lengths from {a.checkpoint}: mean {sum(lengths) / len(lengths):.0f}, "
          f"max {max(lengths)} steps; rank 0 {a.unit_us:g} us per unit")
    print(f"# {'cores':>5} {'s/gen':>8} {'efficiency':>10} {'hours/' + str(a.protocol):>12}")
    rows = {}
    for p in a.cores:
        t_total = t1_total = 0.0
        for g in a.generations:
            b = bench[g]
            step_s = b["eval_wall_s"] / b["steps"]  # one thread: the evaluation's wall time per step
            serial = b["wall_s"] - b["eval_wall_s"]
            jobs = b["episodes"]
            # The generation's jobs, with lengths from the checkpoint in order (cycled), scaled so their
            # total equals the generation's measured steps.
            ls = [lengths[i % len(lengths)] for i in range(jobs)]
            scale = b["steps"] / sum(ls)
            d = [l * scale * step_s for l in ls]
            t1_total += serial + sum(d)
            t_total += serial + makespan(d, p, a.unit_us * 1e-6)
        n = len(a.generations)
        rows[p] = (t_total / n, t1_total / (p * t_total))
        print(f"  {p:>5} {t_total / n:8.3f} {100 * t1_total / (p * t_total):9.1f}% {t_total / n * a.protocol / 3600:12.1f}")
    return rows


if __name__ == "__main__":
    main()
