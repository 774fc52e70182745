#!/usr/bin/env python3
"""`just compare`'s benchmark table: our search engine beside pymoo 0.6.2's
NSGA-II on the standard test problems of `pareto_search::benchmarks`.

    python3 peers/pymoo/benchmarks.py [--ours target/release/examples/benchmarks]
        [--seeds 1 2 3 4 5] [--generations 200] [--pop 100]

Ours: `benchmarks --json --seed S` for each seed (build it first:
`cargo build --release -p pareto-search --example benchmarks`). NSGA-II: pop_size
100, 200 generations (20 000 evaluations), the same seeds, on pymoo's own
BNH, TNK, OSY, ZDT1 (30 variables), Kursawe, DTLZ2 (12 variables, 3
objectives; 13 variables, 4 objectives) and C2DTLZ2 (12 variables, r = 0.4),
and SRN and CONSTR written below with our definitions (constraints scaled as
ours; the same feasible sets). Each final front's hypervolume (pymoo's `HV`,
feasible non-dominated points of the final population) is taken at the
reference point our example reports for the problem and divided by the
analytic hypervolume our example reports (`analytic_hv` in its JSON), so both
columns share one yardstick. Prints a markdown table: each problem's ratio
min-max over the seeds for both, our evaluations and both wall times.

pymoo is installed with pip if missing (`pip install pymoo==0.6.2`).
"""

import argparse
import json
import os
import subprocess
import sys
import time

try:
    import pymoo

    if pymoo.__version__ != "0.6.2":
        raise ImportError
except ImportError:
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "pymoo==0.6.2"], check=True)

import numpy as np  # noqa: E402
from pymoo.algorithms.moo.nsga2 import NSGA2  # noqa: E402
from pymoo.core.problem import Problem  # noqa: E402
from pymoo.indicators.hv import HV  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402
from pymoo.problems import get_problem  # noqa: E402
from pymoo.problems.many.cdtlz import C2DTLZ2  # noqa: E402
from pymoo.problems.many.dtlz import DTLZ2  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


class SRN(Problem):
    """Srinivas & Deb: as `pareto_search::benchmarks::Srn`."""

    def __init__(self):
        super().__init__(n_var=2, n_obj=2, n_ieq_constr=2, xl=-20.0, xu=20.0)

    def _evaluate(self, x, out, *args, **kwargs):
        a, b = x[:, 0], x[:, 1]
        out["F"] = np.column_stack([2 + (a - 2) ** 2 + (b - 1) ** 2, 9 * a - (b - 1) ** 2])
        out["G"] = np.column_stack([(a * a + b * b) / 225 - 1, (a - 3 * b + 10) / 10])


class CONSTR(Problem):
    """Deb 2001: as `pareto_search::benchmarks::Constr`."""

    def __init__(self):
        super().__init__(n_var=2, n_obj=2, n_ieq_constr=2, xl=np.array([0.1, 0.0]), xu=np.array([1.0, 5.0]))

    def _evaluate(self, x, out, *args, **kwargs):
        a, b = x[:, 0], x[:, 1]
        out["F"] = np.column_stack([a, (1 + b) / a])
        out["G"] = np.column_stack([1 - (b + 9 * a) / 6, 1 - (9 * a - b)])


PROBLEMS = {
    "BNH": lambda: get_problem("bnh"),
    "TNK": lambda: get_problem("tnk"),
    "OSY": lambda: get_problem("osy"),
    "SRN": SRN,
    "CONSTR": CONSTR,
    "ZDT1": lambda: get_problem("zdt1", n_var=30),
    "Kursawe": lambda: get_problem("kursawe"),
    "DTLZ2-3": lambda: DTLZ2(n_var=12, n_obj=3),
    "C2-DTLZ2": lambda: C2DTLZ2(n_var=12, n_obj=3),
    "DTLZ2-4": lambda: DTLZ2(n_var=13, n_obj=4),
}


def ours(binary, seeds):
    rows = {}
    for s in seeds:
        out = subprocess.run([binary, "--json", "--seed", str(s)], check=True, capture_output=True, text=True)
        for line in out.stdout.splitlines():
            r = json.loads(line)
            rows.setdefault(r["problem"], []).append(r)
    return rows


def nsga2(name, reference, analytic, seed, pop, generations):
    problem = PROBLEMS[name]()
    t = time.perf_counter()
    res = minimize(problem, NSGA2(pop_size=pop), ("n_gen", generations), seed=seed, verbose=False)
    seconds = time.perf_counter() - t
    if res.F is None:
        return 0.0, seconds, res.algorithm.evaluator.n_eval
    F = np.atleast_2d(res.F)
    hv = HV(ref_point=np.array(reference))(F)
    return hv / analytic, seconds, res.algorithm.evaluator.n_eval


def span(values, fmt="{:.4f}"):
    values = [v for v in values if v is not None]
    if not values:
        return "failed"
    lo, hi = min(values), max(values)
    return fmt.format(lo) if lo == hi else fmt.format(lo) + "–" + fmt.format(hi)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ours", default=os.path.join(ROOT, "target", "release", "examples", "benchmarks"))
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--generations", type=int, default=200)
    ap.add_argument("--pop", type=int, default=100)
    args = ap.parse_args()

    mine = ours(args.ours, args.seeds)
    print(
        f"Ours: `benchmarks --json`, seeds {args.seeds}. NSGA-II: pymoo {pymoo.__version__}, "
        f"pop {args.pop} x {args.generations} generations. Hypervolume ratio = front HV / analytic HV "
        "(reference point and analytic HV from our example's JSON).\n"
    )
    print("| problem | k | ours ratio | NSGA-II ratio | our evaluations | our s | NSGA-II evaluations | NSGA-II s |")
    print("|---|---|---|---|---|---|---|---|")
    for name, rows in mine.items():
        reference, analytic = rows[0]["reference"], rows[0]["analytic_hv"]
        theirs = [nsga2(name, reference, analytic, s, args.pop, args.generations) for s in args.seeds]
        print(
            f"| {name} | {rows[0]['objectives']} | {span([r['ratio'] for r in rows])} "
            f"| {span([t[0] for t in theirs])} "
            f"| {span([r['evaluations'] for r in rows], '{:d}')} "
            f"| {span([r['seconds'] for r in rows], '{:.2f}')} "
            f"| {span([t[2] for t in theirs], '{:d}')} "
            f"| {span([t[1] for t in theirs], '{:.2f}')} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
