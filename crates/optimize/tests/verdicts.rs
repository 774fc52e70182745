//! Verdicts against independent evidence: every shipped front point judged
//! again by the readable complex-solve path, the physically held front
//! against the paper's method, constraints exactly at their limits, and the
//! time-domain tolerance against the measured agreement.

use optimize::kinds::pareto::Pareto;
use optimize::problem::Evaluated;
use optimize::study::element::ElementChoice;
use optimize::verdict::Verdict;
use optimize::verify::{
    TIME_DOMAIN_TOLERANCE, TimeDomainCheck, VerifySpec, road, time_domain, time_domain_many,
};
use optimize::{RunOptions, run};
use pareto_search::{Point, Problem, Space};
use serde_json::Value;
use std::path::{Path, PathBuf};
use suspension::{Design, FrequencyModel};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn run_study(name: &str) -> (Value, String) {
    let path = repo().join("studies").join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let study = optimize::kinds::parse(&text, &path).unwrap();
    let out = run(
        study.as_ref(),
        &text,
        &path,
        RunOptions {
            quiet: true,
            ..RunOptions::default()
        },
    )
    .unwrap();
    (out.json(), out.summary())
}

fn design(v: &Value) -> Design {
    let g = |k: &str| v[k].as_f64().unwrap();
    Design::new(g("delta"), g("chi"), g("varsigma"), g("u_h"), g("xi")).unwrap()
}

/// Each point's linear verdict equals the constraints re-evaluated by
/// complex solves per frequency (no polynomial, no blend); returns how many
/// points hold.
fn check_linear_verdicts(result: &Value) -> usize {
    let model = FrequencyModel::new(
        suspension::Vehicle::paper(),
        suspension::Road::paper(),
        suspension::FrequencyGrid::paper(),
        suspension::Blend::None,
    )
    .unwrap();
    let limits: Vec<(String, f64)> = result["constraints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["metric"].as_str().unwrap().to_string(),
                c["max_si"].as_f64().unwrap(),
            )
        })
        .collect();
    let mut holding = 0;
    for p in result["front"].as_array().unwrap() {
        let m = model
            .evaluate_reference(&design(&p["design"]))
            .unwrap()
            .hvrs;
        let value = |name: &str| suspension::Metric::from_name(name).unwrap().get(&m);
        let holds = limits
            .iter()
            .all(|(name, max)| value(name) / max - 1.0 <= 1e-9);
        let verdict = &p["verdict"]["linear"];
        assert_eq!(verdict["feasible"].as_bool(), Some(holds), "{p}");
        for v in verdict["violations"].as_array().unwrap() {
            let name = v["metric"].as_str().unwrap();
            let ratio = v["ratio"].as_f64().unwrap();
            let max = limits.iter().find(|l| l.0 == name).unwrap().1;
            assert!((ratio / (value(name) / max) - 1.0).abs() < 1e-10, "{v}");
        }
        for (name, x) in verdict["objectives"].as_object().unwrap() {
            let x = x.as_f64().unwrap();
            assert!((x / value(name) - 1.0).abs() < 1e-10, "{name}: {x}");
        }
        holding += usize::from(holds);
    }
    holding
}

#[test]
fn shipped_fronts_are_judged_as_the_reference_path_judges_them() {
    let (physical, summary) = run_study("pareto.json");
    let n = physical["front"].as_array().unwrap().len();
    assert!(n >= 10, "{n} points");
    assert_eq!(
        check_linear_verdicts(&physical),
        n,
        "pareto.json holds physically"
    );
    assert_eq!(
        physical["verdicts"]["linear"]["feasible"].as_u64(),
        Some(n as u64)
    );
    assert!(
        physical["front"]
            .as_array()
            .unwrap()
            .iter()
            .all(|p| p["verdict"]["time_domain"]["feasible"] == true),
        "and in the time domain"
    );
    assert!(summary.contains(&format!(
        "linear model: {n} of {n} points hold every constraint"
    )));

    let (paper, summary) = run_study("paper-method.json");
    let m = paper["front"].as_array().unwrap().len();
    let holding = check_linear_verdicts(&paper);
    assert!(holding < m, "the paper's method fails physically somewhere");
    assert_eq!(
        paper["verdicts"]["model"]["feasible"].as_u64(),
        Some(m as u64)
    );
    assert!(
        summary.contains(&format!(
            "linear model: {holding} of {m} points hold every constraint"
        )),
        "{summary}"
    );
    let who = if holding == 0 {
        format!("all {m}")
    } else {
        format!("{} of {m}", m - holding)
    };
    assert!(
        summary.contains(&format!(
            "warning: {who} points break the constraints physically"
        )),
        "{summary}"
    );
}

fn pareto_with_limit(metric: &str, max: f64) -> Pareto {
    let text = format!(
        r#"{{"kind": "pareto", "variables": {{"xi": [0.1, 0.6]}},
            "objectives": ["power_total", "accel_rms"],
            "constraints": [{{"metric": "{metric}", "max": {max}}}], "verify": false}}"#
    );
    Pareto::from_text(&text, Path::new("limit.json")).unwrap()
}

#[test]
fn a_constraint_at_its_limit_holds_and_one_a_millionth_over_does_not() {
    // The paper's design (only ξ free, at the paper's value); the limit of
    // RMS Fd/G set to the design's own value in one model, then 1e-6 below.
    let x = [Design::paper().xi()];
    let probe = pareto_with_limit("dyn_load_rms", 1.0);
    let e: Evaluated = probe.space.problem.evaluate(&x).unwrap().payload;
    let (blended, linear) = (e.metrics.dyn_load_rms, e.linear.unwrap().dyn_load_rms);
    assert!(blended < linear);
    let judge = |limit: f64| {
        let study = pareto_with_limit("dyn_load_rms", limit);
        let space = Space::new(&study.space.problem);
        let p: Point<Evaluated> = space.evaluate(&space.scaled(&x)).unwrap();
        (Verdict::of(&study.space.problem, &e, None), p.feasible())
    };
    // At the blended value: the study model holds, the linear model does not.
    let (v, search) = judge(blended);
    assert!(v.model.feasible && !v.linear.feasible && !search);
    let (v, _) = judge(blended * (1.0 - 1e-6));
    assert!(!v.model.feasible, "1e-6 over in the study model");
    // At the linear value: both hold, so does the search's own test.
    let (v, search) = judge(linear);
    assert!(v.model.feasible && v.linear.feasible && search);
    let (v, search) = judge(linear * (1.0 - 1e-6));
    assert!(
        v.model.feasible && !v.linear.feasible && !search,
        "1e-6 over in the linear model"
    );
    assert!((v.linear.violations[0].ratio - 1.0 / (1.0 - 1e-6)).abs() < 1e-12);
}

#[test]
fn verify_tolerance_covers_the_linear_time_domain_agreement() {
    // The time-domain verdict allows TIME_DOMAIN_TOLERANCE for the finite
    // road; linear models on that road must agree with the frequency domain
    // to within it (measured 3.2e-3 at most, see verify.rs).
    let model = FrequencyModel::paper().unwrap();
    let spec = VerifySpec {
        element: ElementChoice::Linear,
        duration_s: 20.0,
    };
    let r = road(&model, &spec, 1).unwrap();
    let mut designs = suspension::samples::random_designs(6, 7);
    designs.push(Design::paper());
    let mut worst: f64 = 0.0;
    for d in &designs {
        let f = model.evaluate(d).unwrap();
        let TimeDomainCheck::Simulated {
            traditional, hvrs, ..
        } = time_domain(&model, &spec, &r, 1, d)
        else {
            panic!("{d:?} not simulated");
        };
        for (t, f) in [(traditional, f.traditional), (hvrs, f.hvrs_linear)] {
            for (a, b) in [
                (t.accel_rms, f.accel_rms),
                (t.dyn_load_rms, f.dyn_load_rms),
                (t.deflection_rms, f.deflection_rms),
                (t.power_damper, f.power_damper),
                (t.power_total, f.power_total),
            ] {
                worst = worst.max((a / b - 1.0).abs());
            }
        }
    }
    assert!(worst < TIME_DOMAIN_TOLERANCE, "worst {worst}");
}

#[test]
fn verification_in_lanes_is_each_design_alone() {
    // Seven designs: one full batch of lanes and a short one; each check
    // must be the one-design check exactly (every digit of its JSON).
    let model = FrequencyModel::paper().unwrap();
    let spec = VerifySpec {
        element: ElementChoice::Linear,
        duration_s: 10.0,
    };
    let r = road(&model, &spec, 3).unwrap();
    let mut designs = suspension::samples::random_designs(6, 11);
    designs.insert(2, Design::paper());
    let many = time_domain_many(&model, &spec, &r, 3, &designs);
    assert_eq!(many.len(), designs.len());
    for (d, got) in designs.iter().zip(&many) {
        let want = time_domain(&model, &spec, &r, 3, d);
        assert!(
            matches!(want, TimeDomainCheck::Simulated { .. }),
            "{want:?}"
        );
        assert_eq!(
            serde_json::to_string(got).unwrap(),
            serde_json::to_string(&want).unwrap(),
            "{d:?}"
        );
    }
}
