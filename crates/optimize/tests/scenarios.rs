//! Scenarios: a study judged over load cases, tyre states and roads. The
//! nominal scenario alone is the single study; the worst case over two
//! scenarios against metrics computed by hand (complex solves, the hardware
//! built on the nominal car); sweeps and errors.

use optimize::kinds::pareto::Pareto;
use optimize::problem::Evaluated;
use optimize::{RunOptions, run};
use pareto_search::Problem;
use serde_json::Value;
use std::path::Path;
use suspension::frequency::spectral::{DamperCoefficients, Magnitudes, metrics};
use suspension::{Design, FrequencyGrid, Metrics, Network, Road, Vehicle};

fn run_text(text: &str) -> Value {
    run_shard(text, None)
}

/// A study's JSON result, CSV table and summary, run whole with `--format csv`.
fn run_csv(text: &str) -> (Value, String, String) {
    let path = Path::new("scenario-test.json");
    let study = optimize::kinds::parse(text, path).unwrap();
    let out = run(
        study.as_ref(),
        text,
        path,
        RunOptions {
            quiet: true,
            csv: true,
            ..RunOptions::default()
        },
    )
    .unwrap();
    (
        out.json(),
        out.csv().expect("a CSV").to_string(),
        out.summary(),
    )
}

/// A study's JSON result, run whole or as one shard ("I/N").
fn run_shard(text: &str, shard: Option<&str>) -> Value {
    let path = Path::new("scenario-test.json");
    let study = optimize::kinds::parse(text, path).unwrap();
    run(
        study.as_ref(),
        text,
        path,
        RunOptions {
            quiet: true,
            shard: shard.map(|s| s.parse().unwrap()),
            ..RunOptions::default()
        },
    )
    .unwrap()
    .json()
}

/// The physical problem of `studies/shock-absorber.json`, small enough to
/// run in a test, with `extra` keys added.
fn study(kind: &str, extra: &str) -> String {
    format!(
        r#"{{
  "kind": "{kind}",
  "model": {{"blend": "none"}},
  "variables": {{"delta": [0.3, 5], "chi": [0.5, 20], "varsigma": [0.002, 0.05], "u_h": 0.1, "xi": [0.1, 0.6]}},
  "objectives": ["power_damper", "accel_rms"],
  "constraints": [
    {{"metric": "dyn_load_rms", "max": 1.05, "relative_to": "traditional_reference"}},
    {{"metric": "hvrs_stroke_rms", "max": 0.00629}}
  ],
  "exploration": {{"samples": 1024}},
  "front": {{"points": 12}},
  "verify": {{"duration_s": 20}}{extra}
}}"#
    )
}

#[test]
fn the_nominal_scenario_alone_is_the_single_study() {
    let single = run_text(&study("pareto", ""));
    let nominal = run_text(&study(
        "pareto",
        r#", "scenarios": [{"name": "nominal"}], "aggregate": "worst""#,
    ));
    let front = |v: &Value| v["front"].as_array().unwrap().clone();
    let (a, b) = (front(&single), front(&nominal));
    assert!(a.len() >= 10, "{} points", a.len());
    assert_eq!(a.len(), b.len());
    for (p, q) in a.iter().zip(&b) {
        // Bit for bit: the same designs, objectives and metrics.
        assert_eq!(p["design"], q["design"]);
        assert_eq!(p["objectives"], q["objectives"]);
        assert_eq!(p["metrics"], q["metrics"]);
        let s = &q["scenarios"][0];
        assert_eq!(s["metrics"], p["metrics"]);
        assert_eq!(s["objectives"], p["objectives"]);
        // The one scenario's simulation is the single study's.
        assert_eq!(s["time_domain"], p["verification"]["time_domain"]);
        assert_eq!(
            q["verdict"]["time_domain"]["feasible"],
            p["verdict"]["time_domain"]["feasible"]
        );
        assert_eq!(
            q["binding_scenario"]["objectives"][0]["scenario"],
            "nominal"
        );
    }
    assert_eq!(single["hypervolume"], nominal["hypervolume"]);
    assert_eq!(single["evaluations"], nominal["evaluations"]);
    assert_eq!(
        nominal["scenarios"][0]["reference"],
        single["reference"]["metrics"]
    );
    // The mean of one scenario (weight 1) is that scenario too.
    let mean = run_text(&study(
        "pareto",
        r#", "scenarios": [{"name": "nominal"}], "aggregate": "mean""#,
    ));
    assert_eq!(front(&mean).len(), a.len());
    for (p, q) in a.iter().zip(&front(&mean)) {
        assert_eq!(p["objectives"], q["objectives"]);
    }
}

/// Metrics of the HVRS whose hardware is `design` on `nominal`, driven as
/// `vehicle` on `road`, by complex solves on the 0.1–100 Hz grid.
fn by_hand(
    design: &Design,
    nominal: &Vehicle,
    vehicle: &Vehicle,
    road: &Road,
) -> (Metrics, Metrics) {
    let grid = FrequencyGrid::paper();
    let e = design.physical(nominal);
    let hvrs = Network::hvrs(vehicle, &e).unwrap();
    let reference_cs = nominal.shock_absorber_for(0.25);
    let trad = Network::traditional(vehicle, reference_cs).unwrap();
    let gv = road.velocity_psd();
    let of = |n: &Network| {
        metrics(
            &Magnitudes::reference(n, &grid).unwrap(),
            DamperCoefficients::of(n),
            &grid,
            gv,
        )
    };
    (of(&hvrs), of(&trad))
}

#[test]
fn worst_case_over_two_scenarios_is_the_hand_computed_one() {
    let text = study(
        "pareto",
        r#", "scenarios": [
            {"name": "unladen", "vehicle": {"ms": 1800}},
            {"name": "laden, soft tyres", "vehicle": {"ms": 3000, "ku": 1650000}}
        ]"#,
    );
    let pareto = Pareto::from_text(&text, Path::new("t.json")).unwrap();
    let p = &pareto.space.problem;
    let nominal = Vehicle::paper();
    let cases = [
        Vehicle::new(1800.0, 125.0, 154_000.0, 1_940_000.0, 786.0, 9.8).unwrap(),
        Vehicle::new(3000.0, 125.0, 154_000.0, 1_650_000.0, 786.0, 9.8).unwrap(),
    ];
    for design in [
        Design::new(1.5, 5.0, 0.01, 0.1, 0.25).unwrap(),
        Design::new(3.7, 12.0, 0.03, 0.1, 0.45).unwrap(),
    ] {
        let x = p.free_values(&design);
        let e = p.evaluate(&x).unwrap();
        let hand: Vec<(Metrics, Metrics)> = cases
            .iter()
            .map(|v| by_hand(&design, &nominal, v, &Road::paper()))
            .collect();
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-9;
        // Objectives: the larger of the two scenarios' values.
        let want = [
            hand[0].0.power_damper.max(hand[1].0.power_damper),
            hand[0].0.accel_rms.max(hand[1].0.accel_rms),
        ];
        for (got, want) in e.objectives.iter().zip(want) {
            assert!(close(*got, want), "{design:?}: {got} vs {want}");
        }
        // The two scenarios differ, so the worst case picks between them.
        for (a, b) in [
            (hand[0].0.accel_rms, hand[1].0.accel_rms),
            (hand[0].0.power_damper, hand[1].0.power_damper),
        ] {
            assert!((a / b - 1.0).abs() > 1e-2, "{design:?}: {a} vs {b}");
        }
        // Constraints: each in each scenario, against that scenario's
        // traditional car (the reference shock absorber on that vehicle).
        let want_g: Vec<f64> = hand
            .iter()
            .flat_map(|(h, t)| {
                [
                    h.dyn_load_rms / (1.05 * t.dyn_load_rms) - 1.0,
                    h.hvrs_stroke_rms / 0.00629 - 1.0,
                ]
            })
            .collect();
        assert_eq!(e.constraints.len(), want_g.len());
        for (got, want) in e.constraints.iter().zip(&want_g) {
            assert!((got - want).abs() < 1e-9, "{design:?}: g {got} vs {want}");
        }
        let Evaluated { scenarios, .. } = &e.payload;
        assert!(close(
            scenarios[1].metrics.deflection_rms,
            hand[1].0.deflection_rms
        ));
        // A weighted mean of the same two: (1·v₀ + 3·v₁)/4, per objective.
        let mean = Pareto::from_text(
            &study(
                "pareto",
                r#", "aggregate": ["mean", "worst"], "scenarios": [
                    {"name": "unladen", "vehicle": {"ms": 1800}},
                    {"name": "laden, soft tyres", "vehicle": {"ms": 3000, "ku": 1650000}, "weight": 3}
                ]"#,
            ),
            Path::new("t.json"),
        )
        .unwrap();
        let m = mean.space.problem.evaluate(&x).unwrap();
        let want = (hand[0].0.power_damper + 3.0 * hand[1].0.power_damper) / 4.0;
        assert!(
            close(m.objectives[0], want),
            "{} vs {want}",
            m.objectives[0]
        );
        assert!(close(
            m.objectives[1],
            hand[0].0.accel_rms.max(hand[1].0.accel_rms)
        ));
    }
}

#[test]
fn a_sweep_reports_every_scenario() {
    let text = r#"{"kind": "sweep", "variables": {"delta": [0.3, 5], "xi": [0.1, 0.6]},
        "sweep": {"samples": 8}, "metrics": ["power_damper", "dyn_load_rms"],
        "constraints": [{"metric": "dyn_load_rms", "max": 1.05, "relative_to": "traditional_reference"}],
        "scenarios": [{"name": "unladen", "vehicle": {"ms": 1800}},
                      {"name": "rough, wavy", "road": {"class": "E", "waviness": 2.5}}]}"#;
    let out = run_text(text);
    let designs = out["designs"].as_array().unwrap();
    assert_eq!(designs.len(), 8);
    for d in designs {
        let s = d["scenarios"].as_array().unwrap();
        assert_eq!(s.len(), 2);
        for m in ["power_damper", "dyn_load_rms"] {
            let worst = s
                .iter()
                .map(|c| c["metrics"][m].as_f64().unwrap())
                .fold(f64::MIN, f64::max);
            assert_eq!(d["metrics"][m].as_f64().unwrap(), worst);
        }
        let all = s.iter().all(|c| c["feasible_model"].as_bool().unwrap());
        assert_eq!(d["feasible_model"].as_bool().unwrap(), all);
    }
    assert_eq!(
        out["scenarios"][1]["road"]["waviness"],
        serde_json::json!([2.5, 2.5])
    );
}

#[test]
fn bad_scenarios_name_the_field() {
    let err = |extra: &str| {
        let text = study("pareto", extra);
        optimize::kinds::parse(&text, Path::new("t.json"))
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    let cases = [
        (
            r#", "scenarios": [{"name": "a"}, {"name": "b", "vehicle": {"ms": -5}}]"#,
            "scenarios[1].vehicle.ms: must be finite and positive (got -5",
        ),
        (
            r#", "scenarios": [{"name": "a"}, {"name": "a"}]"#,
            "scenarios[1].name: is given to another scenario already",
        ),
        (
            r#", "scenarios": [{"name": "a", "road": {"waviness": 7}}]"#,
            "scenarios[0].road.waviness: must be from 1 to 4",
        ),
        (
            r#", "scenarios": [{"name": "a", "vehicle": {"g": 9}}]"#,
            "scenarios[0].vehicle.g: unknown field",
        ),
        (
            r#", "aggregate": "worst""#,
            "aggregate: is taken over the scenarios, and this study lists none",
        ),
        (
            r#", "scenarios": [{"name": "a"}], "aggregate": ["worst"]"#,
            "aggregate: needs one entry per objective (2)",
        ),
        (
            r#", "scenarios": [{"name": "a", "profile": "road.csv"}]"#,
            "scenarios[0].profile: a measured profile is driven by simulate studies only",
        ),
        (
            r#", "scenarios": [{"name": "a", "weight": 0}]"#,
            "scenarios[0].weight: must be finite and positive (got 0",
        ),
    ];
    for (extra, want) in cases {
        let got = err(extra);
        assert!(got.contains(want), "{extra}: {got}");
    }
}

#[test]
fn evaluate_writes_a_row_per_design_and_scenario() {
    let designs = r#""designs": [{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25},
                               {"delta": 3, "chi": 8, "varsigma": 0.02, "u_h": 0.2, "xi": 0.4}]"#;
    let plain = run_text(&format!(r#"{{"kind": "evaluate", {designs}}}"#));
    let with = run_text(&format!(
        r#"{{"kind": "evaluate", {designs}, "scenarios": [{{"name": "nominal"}},
            {{"name": "laden", "vehicle": {{"ms": 3000}}}}]}}"#
    ));
    let rows = with["results"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    let plain_rows = plain["results"].as_array().unwrap();
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r["scenario"], if i % 2 == 0 { "nominal" } else { "laden" });
        assert_eq!(r["design"], plain_rows[i / 2]["design"]);
        if i % 2 == 0 {
            // The nominal scenario is the study itself, bit for bit.
            for k in ["traditional", "hvrs", "hvrs_linear"] {
                assert_eq!(r[k], plain_rows[i / 2][k]);
            }
        }
    }
    // The laden car keeps the nominal hardware: by hand, as above.
    let laden = Vehicle::new(3000.0, 125.0, 154_000.0, 1_940_000.0, 786.0, 9.8).unwrap();
    let d = Design::new(3.0, 8.0, 0.02, 0.2, 0.4).unwrap();
    let grid = FrequencyGrid::paper();
    let hvrs = Network::hvrs(&laden, &d.physical(&Vehicle::paper())).unwrap();
    let m = metrics(
        &Magnitudes::reference(&hvrs, &grid).unwrap(),
        DamperCoefficients::of(&hvrs),
        &grid,
        Road::paper().velocity_psd(),
    );
    let got = rows[3]["hvrs_linear"]["power_damper"].as_f64().unwrap();
    assert!(
        (got / m.power_damper - 1.0).abs() < 1e-9,
        "{got} vs {}",
        m.power_damper
    );
    assert_eq!(with["scenarios"][1]["vehicle"]["ms"], 3000.0);
}

#[test]
fn simulate_runs_every_scenario_and_shards_over_them() {
    let designs = r#""designs": [{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25},
                               {"delta": 3, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.4},
                               {"delta": 2, "chi": 9, "varsigma": 0.02, "u_h": 0.1, "xi": 0.3}]"#;
    let road = r#""road": {"duration_s": 10, "warmup_s": 2}"#;
    let plain = run_shard(
        &format!(r#"{{"kind": "simulate", {road}, {designs}}}"#),
        None,
    );
    let text = format!(
        r#"{{"kind": "simulate", {road}, {designs}, "scenarios": [{{"name": "nominal"}},
            {{"name": "laden", "vehicle": {{"ms": 3000}}, "road": {{"speed_kmh": 80}}}},
            {{"name": "gas spring", "hvrs_element": {{"type": "gas_spring"}}}}]}}"#
    );
    let whole = run_shard(&text, None);
    let rows = whole["results"].as_array().unwrap();
    assert_eq!(rows.len(), 9);
    let plain_rows = plain["results"].as_array().unwrap();
    for (i, r) in rows.iter().enumerate() {
        // Scenario by scenario, every design in each.
        assert_eq!(r["scenario"], ["nominal", "laden", "gas spring"][i / 3]);
        assert_eq!(r["design"], plain_rows[i % 3]["design"]);
    }
    for i in 0..3 {
        // The nominal scenario is the study itself, bit for bit.
        assert_eq!(rows[i]["hvrs"], plain_rows[i]["hvrs"]);
        assert_eq!(rows[i]["traditional"], plain_rows[i]["traditional"]);
        // Another car, road and element give other figures.
        for j in [i + 3, i + 6] {
            assert_ne!(
                rows[j]["hvrs"]["power_damper"],
                rows[i]["hvrs"]["power_damper"]
            );
        }
        // The gas spring scenario keeps the car: its traditional car is the nominal one.
        assert_eq!(rows[i + 6]["traditional"], rows[i]["traditional"]);
    }
    assert_eq!(whole["scenarios"][2]["hvrs_element"]["type"], "gas_spring");
    assert_eq!(whole["scenarios"][1]["profile"]["generator"], "harmonic");
    // Four shards split the scenario × design list, across scenarios, and
    // their rows in order are the whole run's.
    let mut joined = Vec::new();
    for i in 0..4 {
        let part = run_shard(&text, Some(&format!("{i}/4")));
        joined.extend(part["results"].as_array().unwrap().iter().cloned());
    }
    assert_eq!(&joined, rows);
}

/// The CSV of a robust front: `objective_*` columns equal the JSON's
/// objectives (the worst or the weighted mean), the metric columns are
/// named for what they hold (each metric's worst over the scenarios); the
/// summary's reference row is aggregated like the front and a mean names
/// the scenario contributing most.
#[test]
fn a_robust_front_csv_holds_its_objectives_and_names_its_worst_values() {
    for aggregate in ["worst", "mean"] {
        let text = study(
            "pareto",
            &format!(
                r#", "aggregate": "{aggregate}", "scenarios": [
                {{"name": "unladen", "vehicle": {{"ms": 1800}}}},
                {{"name": "laden", "vehicle": {{"ms": 3000, "ku": 1650000}}, "weight": 3}}]"#
            ),
        );
        let (v, csv, summary) = run_csv(&text);
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |name: &str| {
            header
                .iter()
                .position(|c| *c == name)
                .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
        };
        assert!(!header.contains(&"power_damper_W"), "{header:?}");
        let front = v["front"].as_array().unwrap();
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), front.len());
        assert!(front.len() >= 5, "{} points", front.len());
        let weights: Vec<f64> = v["scenarios"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["weight"].as_f64().unwrap())
            .collect();
        let mut differ = false;
        for (row, p) in rows.iter().zip(front) {
            let cell = |name: &str| row[col(name)].parse::<f64>().unwrap();
            for (m, c) in [
                ("power_damper", "objective_power_damper_W"),
                ("accel_rms", "objective_accel_rms_m_s2"),
            ] {
                assert_eq!(cell(c), p["objectives"][m].as_f64().unwrap(), "{c}");
            }
            let each: Vec<f64> = p["scenarios"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| s["metrics"]["power_damper"].as_f64().unwrap())
                .collect();
            let worst = each.iter().copied().fold(f64::MIN, f64::max);
            assert_eq!(cell("worst_power_damper_W"), worst);
            assert_eq!(
                cell("linear_worst_dyn_load_rms"),
                p["verification"]["linear"]["dyn_load_rms"]
                    .as_f64()
                    .unwrap()
            );
            differ |= cell("objective_power_damper_W") != worst;
            // The scenario setting the objective: for a mean, the largest
            // part weight × value, and its share.
            let b = &p["binding_scenario"]["objectives"][0];
            if aggregate == "mean" {
                let parts: Vec<f64> = each.iter().zip(&weights).map(|(x, w)| x * w).collect();
                let i = if parts[0] > parts[1] { 0 } else { 1 };
                assert_eq!(b["scenario"], ["unladen", "laden"][i]);
                let share = b["share"].as_f64().unwrap();
                assert!((share - parts[i] / (parts[0] + parts[1])).abs() < 1e-12);
            } else {
                assert!(b.get("share").is_none(), "{b}");
            }
        }
        assert_eq!(differ, aggregate == "mean", "{aggregate}");
        // The reference row: the traditional car of each scenario, aggregated.
        let refs: Vec<f64> = v["scenarios"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["reference"]["power_damper"].as_f64().unwrap())
            .collect();
        let want = if aggregate == "worst" {
            refs[0].max(refs[1])
        } else {
            (weights[0] * refs[0] + weights[1] * refs[1]) / (weights[0] + weights[1])
        };
        let line = summary
            .lines()
            .find(|l| l.trim_start().starts_with("ref "))
            .unwrap();
        let sig5 = optimize::report::sig5;
        assert!(line.contains(&format!(" {} ", sig5(want))), "{line}");
        assert!(
            line.ends_with(&format!("{aggregate} over the scenarios")),
            "{line}"
        );
        let words = if aggregate == "mean" {
            "power_damper (weighted mean): the scenario contributing most is "
        } else {
            "power_damper (worst) is set by "
        };
        assert!(summary.contains(words), "{words:?} missing in\n{summary}");
        assert!(!summary.contains("mean; largest"), "{summary}");
    }
}
