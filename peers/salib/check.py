"""SALib on our sample: the rows and outputs of a `sensitivity` result
(`optimize`'s JSON) analysed by SALib (`SALib.analyze.sobol` or
`SALib.analyze.morris`), every index compared with ours (bootstrap
intervals aside: the resampled rows differ).

    python3 check.py result.json

Prints each comparison and `largest difference: X`; exits 1 when X > 1e-12.
"""

import json
import sys

import numpy as np
from SALib.analyze import morris, sobol


def columns(result):
    """(label, key, outputs(rows, k)) for each set of indices the result holds."""
    plan = result["sample"]
    out = []
    models = [("model", "model", "")]
    if "linear" in plan["models"]:
        models.append(("linear", "linear", "_linear"))
    key = "indices" if plan["method"] == "sobol" else "morris"
    for label, field, tag in models:
        out.append((label, result[key + tag],
                    lambda rows, k, f=field: [r[f][k] for r in rows]))
        for s, name in enumerate(plan["scenarios"]):
            out.append((f"{label}, {name}", result["per_scenario"][name][key + tag],
                        lambda rows, k, f=field, s=s: [r["scenarios"][s][f][k] for r in rows]))
    return out


def main(path):
    result = json.load(open(path))
    plan, rows = result["sample"], result["rows"]
    names = plan["variables"]
    problem = {"num_vars": len(names), "names": names,
               "bounds": [result["bounds"][v] for v in names]}
    x = np.array([r["x"] for r in rows], dtype=float)
    largest = 0.0
    for label, ours_all, outputs in columns(result):
        for k, metric in enumerate(plan["metrics"]):
            y = np.array(outputs(rows, k), dtype=float)
            ours = ours_all[metric]
            if plan["method"] == "sobol":
                theirs = sobol.analyze(problem, y, calc_second_order=plan["second_order"],
                                       num_resamples=10, conf_level=plan["confidence"], seed=1)
                pairs = []
                for i, v in enumerate(names):
                    pairs += [(ours[v]["S1"], theirs["S1"][i]), (ours[v]["ST"], theirs["ST"][i])]
                    if plan["second_order"]:
                        for j, w in enumerate(names):
                            if j > i:
                                pairs.append((ours[v]["S2"][w], theirs["S2"][i, j]))
                                pairs.append((ours[w]["S2"][v], theirs["S2"][i, j]))
            else:
                theirs = morris.analyze(problem, x, y, num_resamples=10,
                                        conf_level=plan["confidence"],
                                        num_levels=plan["levels"], seed=1)
                pairs = []
                for i, v in enumerate(names):
                    pairs += [(ours[v]["mu"], theirs["mu"][i]),
                              (ours[v]["mu_star"], theirs["mu_star"][i]),
                              (ours[v]["sigma"], theirs["sigma"][i])]
            scale = max(1.0, max(abs(b) for _, b in pairs))
            diff = max(abs(a - b) for a, b in pairs) / scale
            print(f"{label}: {metric}: {len(pairs)} indices, largest difference {diff:.3e}")
            largest = max(largest, diff)
    print(f"largest difference: {largest:.3e}")
    return 0 if largest <= 1e-12 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
