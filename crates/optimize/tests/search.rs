//! The optimiser against hand-known answers and independent evidence.

use optimize::search::front::{dominates, hypervolume};
use optimize::study::parse;
use optimize::{RunOptions, run};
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
            seed: None,
            csv: false,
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

fn front_objectives(result: &Value) -> Vec<Vec<f64>> {
    result["front"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            vec![
                p["objectives"]["power_total"].as_f64().unwrap(),
                p["objectives"]["accel_rms"].as_f64().unwrap(),
            ]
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
    assert!(front.len() >= 10, "{} points", front.len());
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
            .find(|p| p[0] < f[0] * (1.0 - 1e-3) && p[1] < f[1] * (1.0 - 1e-3));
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

#[test]
fn seeds_one_to_five_give_the_same_hypervolume_within_half_a_percent() {
    let reference = [3800.0, 3.0];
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
    assert!(hi / lo - 1.0 < 5e-3, "hypervolumes {hv:?}");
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
