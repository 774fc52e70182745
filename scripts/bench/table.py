#!/usr/bin/env python3
"""`just bench`'s summary: the issue-23 targets table, read from the logs
`just bench` wrote into one folder in this one session (divan's output, the
whole-process and search benchmarks, the yardsticks' CSV lines).

    python3 scripts/bench/table.py results/bench

A figure whose log is missing is shown as "not run". Ratios are ours over the
baseline's (lower is better) unless the row says "faster".
"""

import csv
import os
import re
import sys

UNITS = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}
TREE = "│├╰─ "


def divan(path):
    """{"bench" or "bench/arg": fastest seconds} from divan's text output."""
    out, stack = {}, []
    if not os.path.exists(path):
        return out
    for line in open(path, encoding="utf-8"):
        line = line.rstrip("\n")
        if "fastest" in line or "│" not in line and "─" not in line:
            continue
        body = line.lstrip(TREE)
        depth = max((len(line) - len(body)) // 3 - 1, 0)
        first = body.split("│")[0].rstrip()
        m = re.match(r"^(.*?)\s+([\d.]+)\s*(ns|µs|us|ms|s)$", first)
        name = (m.group(1) if m else first).strip()
        if not name:
            continue
        del stack[depth:]
        stack.append(name)
        if m:
            out["/".join(stack)] = float(m.group(2)) * UNITS[m.group(3)]
    return out


def yardstick(path, key_cols, value_col):
    """{key tuple: seconds-ish value} from a yardstick's CSV lines."""
    out = {}
    if not os.path.exists(path):
        return out
    for row in csv.reader(open(path)):
        if len(row) <= value_col or row[1] in ("tag", "label"):
            continue
        try:
            out[tuple(row[c] for c in key_cols)] = float(row[value_col])
        except ValueError:
            pass
    return out


def grep(path, pattern, group=1, cast=float):
    if not os.path.exists(path):
        return None
    m = re.search(pattern, open(path, encoding="utf-8").read())
    return cast(m.group(group)) if m else None


def ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


def fmt(x, spec="{:.2f}"):
    return "not run" if x is None else spec.format(x)


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else "results/bench"
    freq = divan(os.path.join(d, "frequency.txt"))
    time_d = divan(os.path.join(d, "time_domain.txt"))
    # Frequency yardstick: CSV,tag,kernel,us_med_1t,us_min_1t,... (µs per design).
    yf = yardstick(os.path.join(d, "yardstick-frequency.csv"), (1, 2), 4)
    fast2_native = yf.get(("native", "fast2"))
    fast2_portable = yf.get(("portable", "fast2"))
    # Time-domain yardstick: CSV,label,run,variant,med_ms,min_ms,... per 1.1e6 steps.
    yt = yardstick(os.path.join(d, "yardstick-time-domain.csv"), (1, 2, 3), 5)

    def best_time(run):
        v = [ms for (label, r, _), ms in yt.items() if label == "portable" and r == run]
        return min(v) / 1.1e3 if v else None  # seconds per 1e6 steps

    us = lambda name: None if name not in freq else freq[name] * 1e6
    ev = os.path.join(d, "evaluate.txt")
    se = os.path.join(d, "search.txt")
    cores = os.cpu_count()
    rows = [
        ("search evaluation (paper design), dispatched beside yardstick fast2 native",
         us("fast_paper_design_search"), fast2_native, "µs", "≤ 2 ×"),
        ("every metric, one design, beside yardstick fast2 native",
         us("fast_paper_design"), fast2_native, "µs", "≤ 4 ×"),
        ("search evaluation, portable kernel beside yardstick fast2 portable",
         us("compiled_kernel_only/search portable"), fast2_portable, "µs", "(guide)"),
        ("set-up, both networks (compiled)", us("compiled_setup"), None, "µs", "≤ 1 k instructions"),
        ("gas spring, 1e6 RK4 steps, beside the yardstick's best portable variant",
         time_d.get("hvrs_gas_spring"), best_time("gas_spring_one_way"), "s", "≤ 2 ×"),
        ("linear HVRS, 1e6 steps", time_d.get("hvrs_linear"), best_time("hvrs_linear"), "s", "≤ 1.5 ×"),
        ("traditional, 1e6 steps", time_d.get("traditional"), best_time("traditional"), "s", "≤ 1.5 ×"),
    ]
    print(f"Issue 23's targets, this session ({d}; {cores} cores)")
    print()
    print("| what | ours | baseline | ours / baseline | target |")
    print("|---|---:|---:|---:|---|")
    for what, ours, base, unit, target in rows:
        print(f"| {what} | {fmt(ours, '{:.3g} ' + unit)} | {fmt(base, '{:.3g} ' + unit)} | "
              f"{fmt(ratio(ours, base), '{:.2f} ×')} | {target} |")
    every = grep(ev, rf"optimize, every metric, {cores} threads \| [\d.]+ \| [\d.]+ \| ([\d.]+)")
    four = grep(ev, rf"optimize, 4 metrics, {cores} threads \| [\d.]+ \| [\d.]+ \| ([\d.]+)")
    print(f"| `evaluate` 20 000, every metric, {cores} threads: times faster than peers/numpy | "
          f"{fmt(every, '{:.1f} ×')} | | | ≥ 40 × |")
    print(f"| `evaluate` 20 000, four metrics, {cores} threads: times faster than peers/numpy | "
          f"{fmt(four, '{:.1f} ×')} | | | ≥ 100 × |")
    evals = grep(se, r"([\d]+) evaluations, [\d]+ points", cast=int)
    points = grep(se, r"[\d]+ evaluations, ([\d]+) points", cast=int)
    print(f"| evaluations per front point, the pareto study | "
          f"{fmt(ratio(evals, points), '{:.0f}')} ({fmt(evals, '{}')} for {fmt(points, '{}')} points) | | | ≤ 100 |")
    quick = grep(se, r"no verification: [\d.]+ s \(([\d.]+) x faster\)")
    shipped = grep(se, r"as shipped \(verified\): [\d.]+ s \(([\d.]+) x faster\)")
    print(f"| pareto search, `\"verify\": false`: times faster than one pymoo NSGA-II run of 20 000 | "
          f"{fmt(quick, '{:.1f} ×')} | | | ≥ 20 × |")
    print(f"| pareto as shipped (verified): times faster than that pymoo run | "
          f"{fmt(shipped, '{:.1f} ×')} | | | ≥ 5 × |")
    hv = grep(se, r"pymoo / ours = ([\d.]+)")
    print(f"| hypervolume at our reference point, pymoo / ours | {fmt(hv, '{:.3f}')} | | | (`just compare` for every front and seed) |")
    if os.path.exists(os.path.join(d, "yardsticks-missing.txt")):
        print()
        print(open(os.path.join(d, "yardsticks-missing.txt")).read().strip())


if __name__ == "__main__":
    main()
