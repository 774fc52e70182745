#!/usr/bin/env python3
"""`just bench`'s search benchmark: `optimize` on a pareto study (as shipped,
and without its time-domain verification) beside pymoo's NSGA-II on the same
problem, evaluated by the batched numpy evaluator (peers/numpy/evaluate.py),
in this one session. Prints wall times, evaluations and each front's
hypervolume at our result's reference point.

    python3 peers/pymoo/bench.py [--study studies/pareto.json]
        [--optimize target/release/optimize] [--evaluations 20000] [--seed 1] [--runs 3]

pymoo is installed with pip if missing (`pip install pymoo`). pymoo's problem
is the study's: its variables and bounds, its objectives in the study's
model (the HVRS under the study's blend) and each constraint as
metric / limit - 1 <= 0 (a limit `relative_to` the traditional reference is
that car's metric times `max`: the traditional car at xi = 0.25 in the same
model, read from an `evaluate` run of `optimize`).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "numpy"))

try:
    import numpy as np
except ImportError:
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "numpy"], check=True)
    import numpy as np
try:
    import pymoo  # noqa: F401
except ImportError:
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "pymoo"], check=True)

from pymoo.algorithms.moo.nsga2 import NSGA2  # noqa: E402
from pymoo.core.problem import Problem  # noqa: E402
from pymoo.indicators.hv import HV  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402
from pymoo.termination import get_termination  # noqa: E402

import evaluate as peer  # noqa: E402  (peers/numpy/evaluate.py)

VARIABLES = ["delta", "chi", "varsigma", "u_h", "xi"]


def fastest(cmd, runs):
    best = float("inf")
    for _ in range(runs):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - t)
    return best


class StudyProblem(Problem):
    """The pareto study's problem on the numpy evaluator."""

    def __init__(self, study, conv, reference):
        self.conv = conv
        self.objectives = study["objectives"]
        self.limits = []
        for c in study.get("constraints", []):
            limit = c["max"] * (reference[c["metric"]] if c.get("relative_to") else 1.0)
            self.limits.append((c["metric"], limit))
        bounds = [study["variables"][v] for v in VARIABLES]
        super().__init__(
            n_var=5, n_obj=len(self.objectives), n_ieq_constr=len(self.limits),
            xl=np.array([b[0] for b in bounds]), xu=np.array([b[1] for b in bounds]),
        )

    def _evaluate(self, x, out, *args, **kwargs):
        designs = [dict(zip(VARIABLES, row)) for row in x.tolist()]
        m = peer.evaluate(designs, self.conv)["hvrs"]
        out["F"] = np.column_stack([m[o] for o in self.objectives])
        if self.limits:
            out["G"] = np.column_stack([m[k] / lim - 1.0 for k, lim in self.limits])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--study", default="studies/pareto.json")
    ap.add_argument("--optimize", default="target/release/optimize")
    ap.add_argument("--evaluations", type=int, default=20000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--runs", type=int, default=3, help="runs of ours (the fastest is kept)")
    a = ap.parse_args()
    study = json.load(open(a.study))
    with tempfile.TemporaryDirectory() as d:
        # Ours: as shipped, and without the time-domain verification.
        ours = os.path.join(d, "ours.json")
        quick = os.path.join(d, "quick.json")
        json.dump(dict(study, verify=False), open(quick, "w"))
        t_shipped = fastest([a.optimize, a.study, "--quiet", "--out", ours], a.runs)
        t_quick = fastest([a.optimize, quick, "--quiet", "--out", os.path.join(d, "q.json")], a.runs)
        res = json.load(open(ours))
        # The model's conventions and the traditional reference, from an
        # `evaluate` run of the same vehicle, road and model at xi = 0.25.
        ev = {k: study[k] for k in ("vehicle", "road", "model") if k in study}
        ev.update(kind="evaluate", designs=[dict(delta=1, chi=1, varsigma=0.01, u_h=0.1, xi=0.25)])
        evs, evr = os.path.join(d, "ev.json"), os.path.join(d, "evr.json")
        json.dump(ev, open(evs, "w"))
        subprocess.run([a.optimize, evs, "--quiet", "--out", evr], check=True)
        er = json.load(open(evr))
        reference = er["results"][0]["traditional"]
        problem = StudyProblem(study, er["conventions"], reference)
        t = time.perf_counter()
        r = minimize(problem, NSGA2(pop_size=100), get_termination("n_eval", a.evaluations),
                     seed=a.seed, verbose=False)
        t_pymoo = time.perf_counter() - t
    ref = np.array(res["hypervolume"]["reference_point"])
    front = np.array([[p["objectives"][o] for o in study["objectives"]] for p in res["front"]])
    hv = HV(ref_point=ref)
    hv_pymoo = hv(r.F) if r.F is not None and len(r.F) else 0.0
    hv_ours = hv(front)
    print(f"search benchmark: {a.study}, seed {a.seed}, this session")
    print(f"  pymoo NSGA-II (population 100, {r.algorithm.evaluator.n_eval} evaluations, numpy evaluator): "
          f"{t_pymoo:.2f} s, {0 if r.F is None else len(r.F)} points, hypervolume {hv_pymoo:.4f}")
    print(f"  optimize, no verification: {t_quick:.2f} s ({t_pymoo / t_quick:.1f} x faster)")
    print(f"  optimize, as shipped (verified): {t_shipped:.2f} s ({t_pymoo / t_shipped:.1f} x faster), "
          f"{res['evaluations']} evaluations, {len(front)} points, hypervolume {hv_ours:.4f} "
          f"(the result's own: {res['hypervolume']['value']:.4f})")
    print(f"  hypervolume at the result's reference point {ref.tolist()}; pymoo / ours = {hv_pymoo / hv_ours:.4f}")


if __name__ == "__main__":
    main()
