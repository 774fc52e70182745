#!/usr/bin/env python3
"""`just bench`'s whole-process benchmark: `optimize` on a 20 000-design
`evaluate` study (every metric, and four metrics) beside the batched numpy
evaluator (peers/numpy/evaluate.py) on the same designs, each the fastest of
three runs in this one session, and the two evaluators' largest difference.

    python3 peers/numpy/bench.py [--optimize target/release/optimize] [--designs 20000]
"""

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
FOUR = ["power_damper", "accel_rms", "dyn_load_rms", "deflection_rms"]


def fastest(cmd, runs=3):
    best = float("inf")
    for _ in range(runs):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - t)
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--optimize", default="target/release/optimize")
    ap.add_argument("--designs", type=int, default=20000)
    a = ap.parse_args()
    rng = random.Random(1)
    designs = [
        {
            "delta": rng.uniform(0.5, 5), "chi": rng.uniform(1, 20),
            "varsigma": rng.uniform(0.005, 0.05), "u_h": rng.uniform(0.05, 0.5),
            "xi": rng.uniform(0.15, 0.5),
        }
        for _ in range(a.designs)
    ]
    with tempfile.TemporaryDirectory() as d:
        every = os.path.join(d, "every.json")
        four = os.path.join(d, "four.json")
        json.dump({"kind": "evaluate", "designs": designs}, open(every, "w"))
        json.dump({"kind": "evaluate", "designs": designs, "metrics": FOUR}, open(four, "w"))
        out = os.path.join(d, "out.json")
        run = lambda study, *extra: [a.optimize, study, "--quiet", "--out", out, *extra]
        t_every = fastest(run(every))
        t_every_1 = fastest(run(every, "--threads", "1"))
        t_four = fastest(run(four))
        t_four_1 = fastest(run(four, "--threads", "1"))
        subprocess.run(run(every), check=True)
        peer = [sys.executable, os.path.join(HERE, "evaluate.py"), every, out]
        t_numpy = fastest(peer + ["--out", os.path.join(d, "numpy.json"), "--no-compare"], runs=1)
        check = subprocess.run(peer, check=True, capture_output=True, text=True).stdout
    n = a.designs
    print(f"evaluate, {n} designs, whole process (parse, evaluate, write JSON), fastest of 3:")
    print(f"| run | wall (s) | us per design | numpy / this |")
    print(f"|---|---:|---:|---:|")
    for name, t in (
        ("numpy evaluator, every metric (1 thread, fastest of 1)", t_numpy),
        (f"optimize, every metric, {os.cpu_count()} threads", t_every),
        ("optimize, every metric, 1 thread", t_every_1),
        (f"optimize, 4 metrics, {os.cpu_count()} threads", t_four),
        ("optimize, 4 metrics, 1 thread", t_four_1),
    ):
        print(f"| {name} | {t:.3f} | {1e6 * t / n:.1f} | {t_numpy / t:.1f} |")
    print("agreement (numpy against optimize):")
    print(check.split("\n", 1)[1].rstrip())


if __name__ == "__main__":
    main()
