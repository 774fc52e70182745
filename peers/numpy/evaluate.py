#!/usr/bin/env python3
"""A batched numpy evaluator of the `evaluate` study kind: the peer that
`just bench` times `optimize` against, and an independent check of its numbers.

It rebuilds the model from docs/model.md alone (Cramer's rule on the 2x2 and
3x3 dynamic-stiffness matrices, vectorised over designs x frequencies, the
trapezoid rule, the paper's P(H) blend in the velocity reading) and shares no
code with the Rust crates. The vehicle, road PSD, grid and the blend's M are
read from the `conventions` of a result `optimize` wrote for the same study,
so both evaluate the same model.

    python3 peers/numpy/evaluate.py STUDY.json RESULT.json [--out OUT.json]

prints the evaluator's time, and the largest relative difference from
RESULT.json per metric; with --out it also writes its own results (the whole
process is what `just bench` times).
"""

import argparse
import json
import sys
import time

import numpy as np

METRICS = [
    "power_total", "power_damper", "power_tyre", "power_hvrs", "accel_rms",
    "accel_wk_rms", "dyn_load_rms", "deflection_rms", "accel_avg", "dyn_load_avg",
    "deflection_avg", "hvrs_stroke_rms",
]
CHUNK = 128  # designs per batch (128-256 measured fastest here; 1024 is 50 % slower)


def wk_abs2(hz):
    """|Wk(j2πf)|² of ISO 2631-1's vertical weighting (ISO 8041's factors:
    band limits 0.4 Hz and 100 Hz, second-order Butterworth; the
    acceleration-velocity transition f3 = f4 = 12.5 Hz, Q4 = 0.63; the
    upward step f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91), evaluated
    as complex numbers factor by factor."""
    s = 2j * np.pi * np.asarray(hz, dtype=float)
    w1, w2, w3, w4, w5, w6 = (2 * np.pi * f for f in (0.4, 100.0, 12.5, 12.5, 2.37, 3.35))
    q = 1 / np.sqrt(2)
    high = s * s / (s * s + s * w1 / q + w1 * w1)
    low = 1 / (1 + s / (q * w2) + (s / w2) ** 2)
    transition = (1 + s / w3) / (1 + s / (0.63 * w4) + (s / w4) ** 2)
    step = (w5 / w6) ** 2 * (1 + s / (0.91 * w5) + (s / w5) ** 2) / (
        1 + s / (0.91 * w6) + (s / w6) ** 2
    )
    return np.abs(high * low * transition * step) ** 2


def evaluate(designs, conv, chunk=CHUNK):
    """Every metric of the traditional car, the blended HVRS and the linear
    HVRS, for each design: three dicts of arrays (metric -> values)."""
    v = conv["vehicle"]
    ms, mu, ks, ku, cu, g = (v[k] for k in ("ms", "mu", "ks", "ku", "cu", "g"))
    grid = conv["grid"]
    if grid["quadrature"] != "trapezoid":
        sys.exit("numpy peer: only the trapezoid grid is implemented")
    hz = np.linspace(grid["f_min_hz"], grid["f_max_hz"], grid["points"])
    w = 2 * np.pi * hz
    trap = np.zeros_like(hz)
    h = 0.5 * np.diff(hz)
    trap[:-1] += h
    trap[1:] += h
    trap_wk = trap * wk_abs2(hz)
    gv = conv["road"]["velocity_psd"]
    blend = conv["blend"]
    if blend not in ("velocity", "none"):
        sys.exit(f"numpy peer: blend {blend!r} not implemented")
    m_peak = conv["blend_reference_peak"]["amplitude"] if blend == "velocity" else None
    G = (ms + mu) * g
    jw = 1j * w[None, :]
    x = (w * w)[None, :]
    road = (ku + jw * cu) / jw  # tyre force per unit road velocity, on the wheel

    out = {k: {m: [] for m in METRICS} for k in ("traditional", "hvrs", "hvrs_linear")}
    d = np.array([[e["delta"], e["chi"], e["varsigma"], e["u_h"], e["xi"]] for e in designs])
    for lo in range(0, len(d), chunk):
        b = d[lo:lo + chunk]
        kh = (b[:, 0] * ks)[:, None]
        ch = (b[:, 1] * cu)[:, None]
        mh = (b[:, 2] * mu)[:, None]
        uh = b[:, 3][:, None]
        cs = (2 * b[:, 4] * np.sqrt(ks * ms))[:, None]

        # Traditional: q = [zs, zu].
        a11 = ks + jw * cs - x * ms
        a12 = -(ks + jw * cs)
        a22 = ks + ku + jw * (cs + cu) - x * mu
        det = a11 * a22 - a12 * a12
        zs, zu = -a12 * road / det, a11 * road / det
        trad = {
            "accel": -x * zs,
            "load": (ku + jw * cu) * (1 / jw - zu) / G,
            "defl": zs - zu,
            "v_cs": jw * (zs - zu),
            "v_tyre": jw * zu - 1,
        }
        # HVRS: q = [zs, zh, zu]; cs between body and mh, kh || ch between mh and wheel.
        d11 = ks + jw * cs - x * ms
        d12 = -jw * cs
        d13 = -ks + 0 * jw
        d22 = kh + jw * (cs + ch) - x * mh
        d23 = -(kh + jw * ch)
        d33 = ks + kh + ku + jw * (ch + cu) - x * mu
        c31 = d12 * d23 - d13 * d22
        c32 = d13 * d12 - d11 * d23
        c33 = d11 * d22 - d12 * d12
        det = d13 * c31 + d23 * c32 + d33 * c33
        zs, zh, zu = (c * road / det for c in (c31, c32, c33))
        hv = {
            "accel": -x * zs,
            "load": (ku + jw * cu) * (1 / jw - zu) / G,
            "defl": zs - zu,
            "v_cs": jw * (zs - zh),
            "v_tyre": jw * zu - 1,
            "v_h": jw * (zh - zu),
            "stroke": zh - zu,
        }
        mags_t = {k: np.abs(v) for k, v in trad.items()}
        mags_h = {k: np.abs(v) for k, v in hv.items()}
        if m_peak is None:
            blended = mags_h
        else:
            sh = mags_h["stroke"]
            mh_lim = uh * m_peak
            p = np.where(sh <= mh_lim, 1.0, mh_lim / sh)
            blended = {k: p * mags_h[k] + (1 - p) * mags_t[k] for k in mags_t}
            blended["v_h"] = p * mags_h["v_h"]
            blended["stroke"] = p * mags_h["stroke"]
        for name, mags, c_h in (
            ("traditional", mags_t, None),
            ("hvrs", blended, ch),
            ("hvrs_linear", mags_h, ch),
        ):
            ms2 = {k: gv * (mags[k] ** 2) @ trap for k in mags}
            o = out[name]
            o["power_damper"].append(cs[:, 0] * ms2["v_cs"])
            o["power_tyre"].append(cu * ms2["v_tyre"])
            o["power_hvrs"].append(
                np.zeros(len(b)) if c_h is None else c_h[:, 0] * ms2["v_h"]
            )
            o["power_total"].append(o["power_damper"][-1] + o["power_tyre"][-1] + o["power_hvrs"][-1])
            o["accel_rms"].append(np.sqrt(ms2["accel"]))
            o["accel_wk_rms"].append(np.sqrt(gv * (mags["accel"] ** 2) @ trap_wk))
            o["dyn_load_rms"].append(np.sqrt(ms2["load"]))
            o["deflection_rms"].append(np.sqrt(ms2["defl"]))
            o["accel_avg"].append(mags["accel"].mean(axis=1))
            o["dyn_load_avg"].append(mags["load"].mean(axis=1))
            o["deflection_avg"].append(mags["defl"].mean(axis=1))
            o["hvrs_stroke_rms"].append(
                np.zeros(len(b)) if c_h is None else np.sqrt(ms2["stroke"])
            )
    return {k: {m: np.concatenate(v) for m, v in o.items()} for k, o in out.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("study")
    ap.add_argument("result", help="optimize's result for the same study (its conventions)")
    ap.add_argument("--out", help="write this evaluator's results here")
    ap.add_argument("--no-compare", action="store_true", help="skip the comparison")
    a = ap.parse_args()
    designs = json.load(open(a.study))["designs"]
    ours = json.load(open(a.result))
    t0 = time.perf_counter()
    res = evaluate(designs, ours["conventions"])
    t1 = time.perf_counter()
    if a.out:
        rows = [
            {"design": d, **{k: {m: float(res[k][m][i]) for m in METRICS} for k in res}}
            for i, d in enumerate(designs)
        ]
        with open(a.out, "w") as f:
            json.dump({"kind": "evaluate", "results": rows}, f, indent=2)
    print(f"numpy evaluator: {len(designs)} designs in {t1 - t0:.3f} s "
          f"({1e6 * (t1 - t0) / len(designs):.1f} us per design)")
    if a.no_compare:
        return
    worst = {}
    unknown = set()
    for i, r in enumerate(ours["results"]):
        if "infeasible" in r:
            continue
        for k in ("traditional", "hvrs", "hvrs_linear"):
            for m, v in r[k].items():
                if m not in res[k]:
                    unknown.add(m)
                    continue
                n = res[k][m][i]
                rel = abs(n - v) / max(abs(v), 1e-300) if v != 0 else abs(n)
                if rel > worst.get(m, (0.0,))[0]:
                    worst[m] = (rel, k, i)
    for m in METRICS:
        if m in worst:
            rel, k, i = worst[m]
            print(f"  {m:<16} largest relative difference {rel:.1e} ({k}, design {i})")
    if unknown:
        # A metric optimize reports that this peer does not compute: the
        # comparison is incomplete, and says so (the Rust test names it).
        print(f"  not compared (not in this peer): {', '.join(sorted(unknown))}")
    print(f"  overall largest: {max(v[0] for v in worst.values()):.1e}")


if __name__ == "__main__":
    main()
