#!/usr/bin/env python3
"""`hvrs.evaluate` beside the CLI's `evaluate` and the numpy peer, one run.

The same 20 000 random designs as `peers/numpy/bench.py` (its seed and
ranges), four metrics (power_damper, accel_rms, dyn_load_rms,
deflection_rms) and every metric, each figure the fastest of several runs
in this one session:

- `hvrs.evaluate(x, metrics=...)`: an (n, 5) float64 array in, arrays out;
- the CLI (`optimize STUDY.json --quiet --out OUT`) on the same designs as
  a study file: the whole process (parse, evaluate, write the JSON) and the
  evaluation inside it (the result's `provenance.wall_time_s`: the kind's
  run with its rows written, the study already parsed);
- `peers/numpy/evaluate.py`'s `evaluate` called in this process on the
  same designs (every metric; it has no way to compute fewer).

It also checks that `hvrs.evaluate`'s numbers are the CLI's bit for bit.

    pip install ./crates/python   # in a virtual environment
    python3 crates/python/bench.py [--optimize target/release/optimize] [--designs 20000]
"""

import argparse
import importlib.util
import json
import os
import random
import subprocess
import sys
import tempfile
import time

import numpy as np

import hvrs

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
FOUR = ["power_damper", "accel_rms", "dyn_load_rms", "deflection_rms"]
SECTIONS = ("traditional", "hvrs", "hvrs_linear")


def fastest(f, runs):
    """The fastest wall time of `runs` calls of f, and f's last result."""
    best, out = float("inf"), None
    for _ in range(runs):
        t = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t)
    return best, out


def numpy_peer():
    spec = importlib.util.spec_from_file_location(
        "numpy_peer", os.path.join(REPO, "peers", "numpy", "evaluate.py")
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--optimize", default=os.path.join(REPO, "target", "release", "optimize"))
    ap.add_argument("--designs", type=int, default=20000)
    ap.add_argument("--runs", type=int, default=5)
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
    x = np.array([[d[v] for v in hvrs.VARIABLES] for d in designs])
    n = a.designs
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        cli = {}
        for name, metrics in (("4 metrics", FOUR), ("every metric", None)):
            study = os.path.join(tmp, "study.json")
            out = os.path.join(tmp, "out.json")
            s = {"kind": "evaluate", "designs": designs}
            if metrics:
                s["metrics"] = metrics
            with open(study, "w") as f:
                json.dump(s, f)
            whole, inside = float("inf"), float("inf")
            for _ in range(3):
                t = time.perf_counter()
                subprocess.run([a.optimize, study, "--quiet", "--out", out], check=True)
                whole = min(whole, time.perf_counter() - t)
                with open(out) as f:
                    doc = json.load(f)
                inside = min(inside, doc["provenance"]["wall_time_s"])
            cli[name] = doc
            ours, got = fastest(lambda: hvrs.evaluate(x, metrics=metrics), a.runs)
            one, _ = fastest(lambda: hvrs.evaluate(x, metrics=metrics, threads=1), a.runs)
            same = all(
                np.array_equal(got[sec][m], np.array([r[sec][m] for r in doc["results"]]))
                for sec in SECTIONS
                for m in doc["metrics"]
            )
            rows.append((name, ours, one, inside, whole, same))
        peer = numpy_peer()
        t_numpy, _ = fastest(lambda: peer.evaluate(designs, cli["every metric"]["conventions"]), 1)

    print(f"evaluate, {n} designs, {os.cpu_count()} cores, fastest of {a.runs} (CLI: of 3; numpy: of 1):")
    print("| metrics | hvrs.evaluate (s) | hvrs.evaluate, 1 thread (s) | CLI, evaluation in its process (s) | CLI, whole process (s) | hvrs / CLI's evaluation | numpy peer / hvrs | bit for bit |")
    print("|---|---:|---:|---:|---:|---:|---:|---|")
    for name, ours, one, inside, whole, same in rows:
        print(
            f"| {name} | {ours:.4f} | {one:.4f} | {inside:.4f} | {whole:.4f} | "
            f"{ours / inside:.2f} | {t_numpy / ours:.1f} | {'yes' if same else 'NO'} |"
        )
    print(f"numpy peer (peers/numpy/evaluate.py, every metric, in this process): {t_numpy:.3f} s, "
          f"{1e6 * t_numpy / n:.1f} us per design")
    if not all(r[-1] for r in rows):
        sys.exit("hvrs.evaluate's numbers differ from the CLI's")


if __name__ == "__main__":
    main()
