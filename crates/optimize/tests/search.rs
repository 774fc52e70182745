//! The optimiser against hand-known answers and independent evidence.

use optimize::kinds::parse;
use optimize::{RunOptions, run};
use pareto_search::front::{dominates, hypervolume};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn run_text(text: &str) -> Value {
    let path = Path::new("test.json");
    let study = parse(text, path).unwrap();
    run(
        study.as_ref(),
        text,
        path,
        RunOptions {
            quiet: true,
            ..RunOptions::default()
        },
    )
    .unwrap()
    .json()
}

/// studies/pareto.json with extra keys (e.g. no verification, another seed).
fn pareto_with(extra: &[(&str, Value)]) -> String {
    let mut v: Value =
        serde_json::from_str(&std::fs::read_to_string(repo().join("studies/pareto.json")).unwrap())
            .unwrap();
    for (k, x) in extra {
        v[*k] = x.clone();
    }
    v.to_string()
}

/// Each front point's objectives, in the study's order.
fn front_objectives(result: &Value) -> Vec<Vec<f64>> {
    let names: Vec<&str> = result["objectives"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    result["front"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            names
                .iter()
                .map(|n| p["objectives"][*n].as_f64().unwrap())
                .collect()
        })
        .collect()
}

#[test]
fn classic_optimum_of_the_pure_spring_tyre_quarter_car() {
    // Minimising RMS sprung acceleration of the traditional quarter car with
    // cu = 0 under white road velocity over an infinite band gives
    // cs = ks·√((ms + mu)/ku).
    let text = r#"{"kind": "optimise", "configuration": "traditional",
        "vehicle": {"cu": 0}, "model": {"spectrum": "exact", "blend": "none"},
        "variables": {"xi": [0.05, 1.5]}, "objectives": ["accel_rms"],
        "exploration": {"samples": 64}, "verify": false}"#;
    let r = run_text(text);
    let xi = r["optimum"]["design"]["xi"].as_f64().unwrap();
    let (ms, mu, ks, ku) = (2400.0f64, 125.0f64, 154_000.0f64, 1_940_000.0f64);
    let cs = 2.0 * xi * (ks * ms).sqrt();
    let expected = ks * ((ms + mu) / ku).sqrt();
    assert!((cs / expected - 1.0).abs() < 1e-6, "cs {cs} vs {expected}");
    assert_eq!(r["optimum"]["feasible"], true);
}

#[test]
fn no_independent_sample_dominates_the_front_and_every_point_is_feasible() {
    let result = run_text(&pareto_with(&[("verify", Value::Bool(false))]));
    let front = front_objectives(&result);
    assert!(front.len() >= 100, "{} points", front.len());
    check_spacing(&result);
    // An independent sample of 2^16 designs (another seed), every metric.
    let sweep = pareto_with(&[
        ("kind", Value::from("sweep")),
        ("seed", Value::from(99)),
        (
            "sweep",
            serde_json::json!({"method": "sobol", "samples": 65536}),
        ),
    ]);
    let sweep = sweep.replace(r#""objectives":["power_total","accel_rms"],"#, "");
    let s = run_text(&sweep);
    let designs = s["designs"].as_array().unwrap();
    assert_eq!(designs.len(), 65536);
    let sample: Vec<[f64; 2]> = designs
        .iter()
        .filter(|d| d["feasible"] == true)
        .map(|d| {
            [
                d["metrics"]["power_total"].as_f64().unwrap(),
                d["metrics"]["accel_rms"].as_f64().unwrap(),
            ]
        })
        .collect();
    for f in &front {
        let beaten = sample
            .iter()
            .find(|p| p[0] < f[0] * (1.0 - 5e-4) && p[1] < f[1] * (1.0 - 5e-4));
        assert!(
            beaten.is_none(),
            "front point {f:?} dominated by {beaten:?}"
        );
    }
    assert!(
        front
            .windows(2)
            .all(|w| !dominates(&w[0], &w[1]) && !dominates(&w[1], &w[0]))
    );
    // Re-evaluated from scratch, every front point satisfies its constraints
    // in both models (the default feasible_in), against the limits stored.
    let model = suspension::FrequencyModel::paper().unwrap();
    let limit = |name: &str| {
        result["constraints"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["metric"] == name)
            .unwrap()["max_si"]
            .as_f64()
            .unwrap()
    };
    let (dyn_max, defl_max) = (limit("dyn_load_rms"), limit("deflection_rms"));
    // The limits are 1.05 × the traditional car at ξ = 0.25 (cs = 2·0.25·√(ks·ms)).
    let reference = model
        .evaluate(&suspension::Design::new(1.0, 1.0, 0.01, 0.1, 0.25).unwrap())
        .unwrap()
        .traditional;
    assert!((dyn_max / (1.05 * reference.dyn_load_rms) - 1.0).abs() < 1e-12);
    for p in result["front"].as_array().unwrap() {
        let d = &p["design"];
        let g = |k: &str| d[k].as_f64().unwrap();
        let design =
            suspension::Design::new(g("delta"), g("chi"), g("varsigma"), g("u_h"), g("xi"))
                .unwrap();
        let m = model.evaluate(&design).unwrap();
        for (which, x) in [("blended", m.hvrs), ("linear", m.hvrs_linear)] {
            assert!(
                x.dyn_load_rms <= dyn_max * (1.0 + 1e-9),
                "{which} {design:?}"
            );
            assert!(
                x.deflection_rms <= defl_max * (1.0 + 1e-9),
                "{which} {design:?}"
            );
        }
        assert!(
            (m.hvrs.power_total - p["objectives"]["power_total"].as_f64().unwrap()).abs()
                < 1e-9 * m.hvrs.power_total
        );
    }
}

/// The spacing the study asked for holds: no gap between neighbours wider
/// than the target in either normalised objective, discontinuities aside.
fn check_spacing(result: &Value) {
    let sp = &result["spacing"];
    let target = sp["target"].as_f64().unwrap();
    assert_eq!(sp["stopped"], "spacing_met", "{sp}");
    assert!(sp["achieved"].as_f64().unwrap() <= target, "{sp}");
    // Recomputed from the front itself.
    let front = front_objectives(result);
    let (lo, hi): (Vec<f64>, Vec<f64>) = (0..2)
        .map(|j| {
            front
                .iter()
                .map(|p| p[j])
                .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)))
        })
        .unzip();
    let gaps: Vec<[f64; 2]> = sp["discontinuities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| [g[0].as_f64().unwrap(), g[1].as_f64().unwrap()])
        .collect();
    for w in front.windows(2) {
        if gaps.iter().any(|g| g[0] == w[0][0] && g[1] == w[1][0]) {
            continue;
        }
        let gap = (0..2)
            .map(|j| (w[1][j] - w[0][j]).abs() / (hi[j] - lo[j]))
            .fold(0.0, f64::max);
        assert!(
            gap <= target * 1.05,
            "gap {gap} between {:?} and {:?}",
            w[0],
            w[1]
        );
    }
}

#[test]
fn seeds_one_to_five_give_the_same_hypervolume_within_a_tenth_of_a_percent() {
    let reference = [3800.0, 3.1];
    let hv: Vec<f64> = (1..=5)
        .map(|seed| {
            let r = run_text(&pareto_with(&[
                ("verify", Value::Bool(false)),
                ("seed", Value::from(seed)),
            ]));
            hypervolume(&front_objectives(&r), &reference)
        })
        .collect();
    let (lo, hi) = hv
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
    assert!(hi / lo - 1.0 < 1e-3, "hypervolumes {hv:?}");
}

#[test]
fn a_nearly_infeasible_start_still_gives_a_front() {
    // Both limits at 1.00 × the traditional car: with 256 samples at most a
    // few are feasible, with 16 none; the elastic SQP from the
    // least-violating samples still finds the front.
    for (samples, feasible_samples) in [(256, None), (16, Some(0))] {
        let mut v: Value = serde_json::from_str(&pareto_with(&[
            ("verify", Value::Bool(false)),
            ("exploration", serde_json::json!({"samples": samples})),
            // Recovery is the point here, not density (a 100-point front of
            // this narrow problem takes 60-85 s on two cores).
            ("front", serde_json::json!({"points": 20, "spacing": 0.05})),
        ]))
        .unwrap();
        for c in v["constraints"].as_array_mut().unwrap() {
            c["max"] = Value::from(1.0);
        }
        let r = run_text(&v.to_string());
        let n = r["front"].as_array().unwrap().len();
        if let Some(f) = feasible_samples {
            assert_eq!(r["sampled_front"], f, "no sample is feasible");
        }
        assert!(n >= 5, "{samples} samples: {n} points");
        assert!(
            r["front"]
                .as_array()
                .unwrap()
                .iter()
                .all(|p| p["verdict"]["linear"]["feasible"] == true)
        );
    }
}

#[test]
fn shock_absorber_front_is_dense_and_evenly_spread() {
    let text = std::fs::read_to_string(repo().join("studies/shock-absorber.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["verify"] = Value::Bool(false);
    let r = run_text(&v.to_string());
    let front: Vec<Vec<f64>> = r["front"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            vec![
                p["objectives"]["power_damper"].as_f64().unwrap(),
                p["objectives"]["accel_rms"].as_f64().unwrap(),
            ]
        })
        .collect();
    assert!(front.len() >= 100, "{} points", front.len());
    let sp = &r["spacing"];
    assert_eq!(sp["stopped"], "spacing_met", "{sp}");
    assert!(sp["achieved"].as_f64().unwrap() <= sp["target"].as_f64().unwrap());
}

#[test]
fn paper_point_is_infeasible_and_the_optimum_is_not() {
    let text = std::fs::read_to_string(repo().join("studies/paper-point.json")).unwrap();
    let r = run_text(&text);
    assert_eq!(
        r["start"]["feasible"], false,
        "the paper's design breaks the 5 % dynamic-load limit"
    );
    assert_eq!(r["optimum"]["feasible"], true);
    let start = r["start"]["objective"].as_f64().unwrap();
    let best = r["optimum"]["objective"]["power_total"].as_f64().unwrap();
    assert!(best < start);
    assert!(
        !r["optimum"]["active_constraints"]
            .as_array()
            .unwrap()
            .is_empty()
    );
}

/// Exact dominated volume by counting cells: the points' coordinates cut the
/// box under the reference into cells, each inside or outside the union of
/// the points' boxes (O(n⁴), independent of the slicing the engine uses).
fn hypervolume_by_cells(points: &[Vec<f64>], reference: &[f64]) -> f64 {
    let cuts = |j: usize| {
        let mut c: Vec<f64> = points
            .iter()
            .map(|p| p[j])
            .filter(|v| *v < reference[j])
            .collect();
        c.push(reference[j]);
        c.sort_by(f64::total_cmp);
        c.dedup();
        c
    };
    let (x, y, z) = (cuts(0), cuts(1), cuts(2));
    let mut volume = 0.0;
    for i in 0..x.len() - 1 {
        for j in 0..y.len() - 1 {
            for k in 0..z.len() - 1 {
                let corner = [x[i], y[j], z[k]];
                if points
                    .iter()
                    .any(|p| p.iter().zip(&corner).all(|(a, c)| a <= c))
                {
                    volume += (x[i + 1] - x[i]) * (y[j + 1] - y[j]) * (z[k + 1] - z[k]);
                }
            }
        }
    }
    volume
}

#[test]
fn three_objectives_give_a_surface_with_its_exact_hypervolume() {
    let text = std::fs::read_to_string(repo().join("studies/three-objectives.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    // A 28-point grid (6 divisions) keeps the cell count small.
    v["front"] = serde_json::json!({"points": 28});
    v["verify"] = Value::Bool(false);
    let r = run_text(&v.to_string());
    let front = front_objectives(&r);
    assert!(front.len() >= 20, "{} points", front.len());
    assert!(front.iter().all(|p| p.len() == 3));
    for a in &front {
        assert!(!front.iter().any(|b| dominates(b, a)), "{a:?} dominated");
    }
    assert!(
        r["front"]
            .as_array()
            .unwrap()
            .iter()
            .all(|p| p["verdict"]["linear"]["feasible"] == true)
    );
    let reference: Vec<f64> = r["hypervolume"]["reference_point"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let reported = r["hypervolume"]["value"].as_f64().unwrap();
    let cells = hypervolume_by_cells(&front, &reference);
    assert!(
        (reported / cells - 1.0).abs() < 1e-12,
        "reported {reported}, by cells {cells}"
    );
    // Each objective spans a real range: the three conflict on this surface.
    for j in 0..3 {
        let (lo, hi) = front
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p[j]), b.max(p[j])));
        assert!(hi / lo - 1.0 > 0.05, "objective {j}: {lo}..{hi}");
    }
    // The lattice refined until its edges met the spacing, or the budget
    // ended first and a warning says by how much.
    let stopped = r["spacing"]["stopped"].as_str().unwrap();
    let achieved = r["spacing"]["achieved"].as_f64().unwrap();
    let target = r["spacing"]["target"].as_f64().unwrap();
    match stopped {
        "spacing_met" | "only_discontinuities" => assert!(achieved <= target),
        "budget" => assert!(
            r["warnings"]
                .as_array()
                .unwrap()
                .iter()
                .any(|w| w.as_str().unwrap().contains("above the target")),
            "{}",
            r["warnings"]
        ),
        other => panic!("stopped: {other}"),
    }
}

/// Issue 23 item 6: the paper's method has feasible non-dominated designs
/// all along 3562–3639 W (δ on its upper bound, ς on its lower, χ rising
/// from 13 to 17); its main branch used to stop at 3561.7 W and report a
/// discontinuity up to 3639.1 W (seed 1), and seed 2's stopped at 3575 W
/// on a local branch beside it (ς on its upper bound), reporting the same
/// false discontinuity, until a gap's rescue also started from the nearest
/// front point on other bounds than its neighbour.
#[test]
fn paper_method_front_follows_its_branch_from_3562_to_3639_w_on_seeds_1_and_2() {
    let mut v: Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("studies/paper-method.json")).unwrap(),
    )
    .unwrap();
    v["verify"] = Value::Bool(false);
    for seed in [1, 2] {
        v["seed"] = serde_json::json!(seed);
        let r = run_text(&v.to_string());
        let (lo, hi) = (3565.0, 3635.0);
        let gaps: Vec<[f64; 2]> = r["spacing"]["discontinuities"]
            .as_array()
            .unwrap()
            .iter()
            .map(|g| [g[0].as_f64().unwrap(), g[1].as_f64().unwrap()])
            .collect();
        assert!(
            gaps.iter().all(|g| g[1] <= lo || g[0] >= hi),
            "seed {seed}: a discontinuity inside {lo}–{hi} W: {gaps:?}"
        );
        let inside: Vec<&Value> = r["front"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|p| (lo..hi).contains(&p["objectives"]["power_total"].as_f64().unwrap()))
            .collect();
        assert!(
            inside.len() >= 5,
            "seed {seed}: {} front points inside {lo}–{hi} W",
            inside.len()
        );
        // The branch reaches 3635 W at no worse than the 2.486 m/s² known there.
        assert!(
            inside.iter().any(|p| {
                let o = &p["objectives"];
                o["power_total"].as_f64().unwrap() <= 3635.0
                    && o["accel_rms"].as_f64().unwrap() <= 2.4865
            }),
            "seed {seed}: the branch toward 3637 W is missing"
        );
    }
}

/// Issue 24: `refinement.max_evaluations` stops a pareto study's search with
/// its typed reason (the exploration taking at most half, a batch of
/// subproblems overshooting at most), a warning saying so; an optimise
/// study, which has no such budget, rejects the key.
#[test]
fn an_evaluation_budget_in_the_study_stops_the_search_with_its_reason() {
    let text = std::fs::read_to_string(repo().join("studies/pareto.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["refinement"] = serde_json::json!({"max_evaluations": 6000});
    v["verify"] = Value::Bool(false);
    let r = run_text(&v.to_string());
    assert_eq!(
        r["spacing"]["stopped"], "evaluation_budget",
        "{}",
        r["spacing"]
    );
    let evaluations = r["evaluations"].as_u64().unwrap();
    assert!((6000..12000).contains(&evaluations), "{evaluations}");
    assert!(!r["front"].as_array().unwrap().is_empty());
    let warnings = r["warnings"].to_string();
    assert!(
        warnings.contains("half the evaluation budget"),
        "{warnings}"
    );

    let text = std::fs::read_to_string(repo().join("studies/paper-point.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["refinement"] = serde_json::json!({"max_evaluations": 6000});
    let e = parse(&v.to_string(), Path::new("test.json"))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("refinement.max_evaluations") && e.contains("pareto studies only"),
        "{e}"
    );
    // Nor does a subproblem budget, which an optimise study has no use for.
    v["refinement"] = serde_json::json!({"budget": 8});
    let e = parse(&v.to_string(), Path::new("test.json"))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("refinement.budget") && e.contains("pareto studies only"),
        "{e}"
    );
}
