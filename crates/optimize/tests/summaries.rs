//! What the `optimize` binary prints: summaries that say in which model each
//! number is, units in words, counts in the right number, figures only
//! where there are some, and the CSV of `evaluate` and `simulate`.

use optimize::report::sig5;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn optimize(args: &[&str], cwd: &Path) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_optimize"));
    c.args(args).current_dir(cwd);
    for k in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_MAX",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_STEP",
    ] {
        c.env_remove(k);
    }
    c.output().expect("the binary runs")
}

/// Runs `text` as `<name>.json` in `dir` with `args` after it; the summary
/// (standard output) and the result document.
fn run(dir: &Path, name: &str, text: &str, args: &[&str]) -> (String, Value) {
    let file = format!("{name}.json");
    std::fs::write(dir.join(&file), text).unwrap();
    let out = format!("{name}-out.json");
    let mut all = vec![file.as_str(), "--out", out.as_str()];
    all.extend(args);
    let o = optimize(&all, dir);
    assert!(
        o.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let doc = std::fs::read_to_string(dir.join(&out)).unwrap();
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        serde_json::from_str(&doc).unwrap(),
    )
}

fn has(summary: &str, want: &str) {
    assert!(summary.contains(want), "{want:?} missing in\n{summary}");
}

fn lacks(summary: &str, unwanted: &str) {
    assert!(
        !summary.contains(unwanted),
        "{unwanted:?} should not be in\n{summary}"
    );
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The CSV at `path` as a header and rows of cells (no quoted cells).
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

#[test]
fn evaluate_explains_its_models_in_at_most_100_columns_and_writes_a_csv() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let text = std::fs::read_to_string(repo().join("studies/evaluate.json")).unwrap();
    let mut study: Value = serde_json::from_str(&text).unwrap();
    study["metrics"] = serde_json::json!([
        "dyn_load_rms",
        "accel_rms",
        "deflection_rms",
        "power_damper"
    ]);
    let (summary, v) = run(d, "ev", &study.to_string(), &["--format", "csv"]);
    has(
        &summary,
        "trad   = the traditional car at the design's ξ (no HVRS)",
    );
    has(
        &summary,
        "hvrs   = the HVRS in the study's model: the paper's P(H) blend, velocity reading",
    );
    has(
        &summary,
        "linear = the same HVRS in the physical linear model (no blend)",
    );
    has(&summary, "dyn_load_rms (–)");
    lacks(&summary, "(1)");
    has(&summary, "3 of the 4 metrics reported shown");
    has(&summary, "wrote ev-out.json and ev-out.csv");
    for line in summary.lines() {
        assert!(
            line.chars().count() <= 100,
            "{} characters: {line}",
            line.chars().count()
        );
    }
    // The CSV: a row per design, the JSON's numbers under the JSON's names.
    let (header, rows) = table(&d.join("ev-out.csv"));
    assert_eq!(
        &header[..7],
        [
            "delta",
            "chi",
            "varsigma",
            "u_h",
            "xi",
            "infeasible",
            "traditional_power_damper_W"
        ]
    );
    let results = v["results"].as_array().unwrap();
    assert_eq!(rows.len(), results.len());
    for (row, r) in rows.iter().zip(results) {
        assert_eq!(row[5], "", "evaluated: no reason");
        for model in ["traditional", "hvrs", "hvrs_linear"] {
            for (m, col) in [
                ("power_damper", "power_damper_W"),
                ("dyn_load_rms", "dyn_load_rms"),
                ("accel_rms", "accel_rms_m_s2"),
            ] {
                let got: f64 = row[column(&header, &format!("{model}_{col}"))]
                    .parse()
                    .unwrap();
                assert_eq!(got, r[model][m].as_f64().unwrap(), "{model}.{m}");
            }
        }
        let delta: f64 = row[0].parse().unwrap();
        assert_eq!(delta, r["design"]["delta"].as_f64().unwrap());
    }
    assert_eq!(header.len(), 6 + 3 * 4);
}

#[test]
fn evaluate_with_scenarios_writes_a_csv_row_per_design_and_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let text = r#"{"kind": "evaluate", "metrics": ["power_damper"],
        "designs": [{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25},
                    {"delta": 3, "chi": 8, "varsigma": 0.02, "u_h": 0.2, "xi": 0.4}],
        "scenarios": [{"name": "nominal"}, {"name": "laden, soft tyres", "vehicle": {"ms": 3000, "ku": 1650000}}]}"#;
    let (summary, v) = run(dir.path(), "evs", text, &["--format", "csv"]);
    has(&summary, "in scenario laden, soft tyres");
    let csv = std::fs::read_to_string(dir.path().join("evs-out.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "scenario,delta,chi,varsigma,u_h,xi,infeasible,traditional_power_damper_W,hvrs_power_damper_W,hvrs_linear_power_damper_W"
    );
    let results = v["results"].as_array().unwrap();
    assert_eq!(lines.len(), 1 + results.len());
    for (line, r) in lines[1..].iter().zip(results) {
        let name = r["scenario"].as_str().unwrap();
        // A name with a comma is quoted.
        let cell = if name.contains(',') {
            format!("\"{name}\",")
        } else {
            format!("{name},")
        };
        assert!(line.starts_with(&cell), "{line}");
        let last: f64 = line.rsplit(',').next().unwrap().parse().unwrap();
        assert_eq!(last, r["hvrs_linear"]["power_damper"].as_f64().unwrap());
    }
}

const SIMULATE: &str = r#"{"kind": "simulate",
  "road": {"class": "D", "speed_kmh": 60, "duration_s": 10, "warmup_s": 1, "seed": 4},
  "designs": [{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25},
              {"delta": 0.5, "chi": 2, "varsigma": 0.02, "u_h": 0.2, "xi": 0.3}]}"#;

#[test]
fn simulate_reports_the_ride_and_what_it_measured_and_writes_a_csv() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (summary, v) = run(d, "sim", SIMULATE, &["--format", "csv", "--plots", "figs"]);
    has(
        &summary,
        "time domain, one road period (10 s) after the 1 s warm-up",
    );
    for want in [
        "dyn_load_rms (–)",
        "deflection_rms (m)",
        "HVRS stroke peak (m)",
    ] {
        has(&summary, want);
    }
    let first = &v["results"][0];
    has(
        &summary,
        &sig5(first["hvrs"]["hvrs_stroke_peak"].as_f64().unwrap()),
    );
    has(
        &summary,
        &sig5(first["traditional"]["dyn_load_rms"].as_f64().unwrap()),
    );
    // The comfort as ISO 2631-1 reads it: a_w with its Annex C band in
    // words, VDV, MTVV, the crest factor and its rule.
    has(
        &summary,
        "comfort, ISO 2631-1: the sprung acceleration weighted by Wk (a_w, its Annex C band), VDV, MTVV (1 s running RMS); a crest factor above 9 says the basic RMS method is not enough and VDV is the measure to read",
    );
    for want in [
        "a_w (m/s^2)",
        "VDV (m/s^1.75)",
        "MTVV (m/s^2)",
        "crest factor (–)",
    ] {
        has(&summary, want);
    }
    for (config, key) in [
        ("traditional", "accel_wk_rms"),
        ("hvrs", "accel_wk_rms"),
        ("hvrs", "vdv_wk"),
        ("traditional", "mtvv_wk"),
    ] {
        has(&summary, &sig5(first[config][key].as_f64().unwrap()));
    }
    let band = |config: &str| {
        suspension::comfort::comfort_reading(first[config]["accel_wk_rms"].as_f64().unwrap())
            .unwrap()
            .words()
    };
    has(
        &summary,
        &format!("trad {}, hvrs {}", band("traditional"), band("hvrs")),
    );
    // Nothing recorded, no figures: said, and no directory made.
    has(
        &summary,
        "no figures: simulate draws its PSD figures only when it records spectra",
    );
    assert!(!d.join("figs").exists());
    let (header, rows) = table(&d.join("sim-out.csv"));
    assert_eq!(rows.len(), 2);
    for (row, r) in rows.iter().zip(v["results"].as_array().unwrap()) {
        for model in ["traditional", "hvrs"] {
            for (m, col) in [
                ("power_damper", "power_damper_W"),
                ("energy_residual", "energy_residual"),
                ("hvrs_stroke_peak", "hvrs_stroke_peak_m"),
                ("accel_wk_rms", "accel_wk_rms_m_s2"),
                ("vdv_wk", "vdv_wk_m_s1_75"),
                ("mtvv_wk", "mtvv_wk_m_s2"),
                ("crest_factor_wk", "crest_factor_wk"),
            ] {
                let got: f64 = row[column(&header, &format!("{model}_{col}"))]
                    .parse()
                    .unwrap();
                assert_eq!(got, r[model][m].as_f64().unwrap(), "{model}.{m}");
            }
        }
    }
    // With spectra recorded: three figures, counted as such.
    let mut recorded: Value = serde_json::from_str(SIMULATE).unwrap();
    recorded["record"] = serde_json::json!({"dt_s": 0.001, "welch_segment_s": 5});
    let (summary, _) = run(d, "rec", &recorded.to_string(), &["--plots", "figs"]);
    has(&summary, "wrote 3 figures to figs");
}

#[test]
fn a_measured_record_says_the_window_it_measured() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 80 m of a smooth profile: at 60 km/h, 4.8 s, 3.8 s after a 1 s warm-up.
    let mut csv = String::from("distance_m,elevation_m\n");
    for k in 0..=4000 {
        let x = 0.02 * f64::from(k);
        let z = 0.004 * (std::f64::consts::TAU * x / 7.0).sin()
            + 0.001 * (std::f64::consts::TAU * x / 1.3).sin();
        csv.push_str(&format!("{x},{z}\n"));
    }
    std::fs::write(d.join("road.csv"), csv).unwrap();
    let text = r#"{"kind": "simulate",
      "road": {"profile": "road.csv", "speed_kmh": 60, "warmup_s": 1},
      "designs": [{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}]}"#;
    let (summary, v) = run(d, "measured", text, &[]);
    lacks(&summary, "road period");
    has(
        &summary,
        "time domain, the measured profile driven once: 3.800 s measured after the 1 s warm-up",
    );
    assert!((v["conventions"]["profile"]["duration_s"].as_f64().unwrap() - 3.8).abs() < 1e-9);
}

#[test]
fn a_sweep_says_its_models_ranges_and_best_designs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let text = r#"{"kind": "sweep",
      "variables": {"delta": [0.3, 5], "chi": [0.5, 20], "varsigma": [0.002, 0.05], "u_h": [0.02, 0.5], "xi": [0.1, 0.6]},
      "constraints": [{"metric": "dyn_load_rms", "max": 1.05, "relative_to": "traditional_reference"}],
      "metrics": ["power_total", "power_hvrs", "accel_rms", "dyn_load_rms"],
      "sweep": {"samples": 256}, "seed": 2}"#;
    let (summary, v) = run(d, "sweep", text, &["--plots", "figs"]);
    has(&summary, "256 designs evaluated");
    has(
        &summary,
        "models: study model = the paper's P(H) blend, velocity reading; linear model = the physical linear model (no blend)",
    );
    has(
        &summary,
        "feasible: every constraint holds in the study model and the linear model",
    );
    // Its one figure, said in the singular.
    has(&summary, "wrote 1 figure to figs");
    assert!(d.join("figs/sweep-parallel.svg").exists());
    let designs = v["designs"].as_array().unwrap();
    let values = |model: &str, m: &str, feasible: bool| -> Vec<f64> {
        designs
            .iter()
            .filter(|x| !feasible || x["feasible"].as_bool().unwrap())
            .map(|x| x[model][m].as_f64().unwrap())
            .collect()
    };
    let min = |v: Vec<f64>| v.into_iter().fold(f64::INFINITY, f64::min);
    let max = |v: Vec<f64>| v.into_iter().fold(f64::NEG_INFINITY, f64::max);
    // Every reported metric's range in both models.
    for (m, label) in [
        ("power_total", "power_total (W)"),
        ("power_hvrs", "power_hvrs (W)"),
        ("dyn_load_rms", "dyn_load_rms (–)"),
    ] {
        let range = |model| {
            format!(
                "{} to {}",
                sig5(min(values(model, m, false))),
                sig5(max(values(model, m, false)))
            )
        };
        let line = summary
            .lines()
            .find(|l| l.starts_with(label))
            .unwrap_or_else(|| panic!("no range line for {m} in\n{summary}"));
        assert!(line.contains(&range("metrics")), "{line}");
        assert!(line.contains(&range("linear")), "{line}");
    }
    // The best feasible design of each metric one minimises (not of the
    // HVRS damper's power, which only says where dissipation goes).
    for (m, label) in [
        ("accel_rms", "accel_rms (m/s^2)"),
        ("dyn_load_rms", "dyn_load_rms (–)"),
    ] {
        has(
            &summary,
            &format!(
                "  {label:<20} {} (linear",
                sig5(min(values("metrics", m, true)))
            ),
        );
    }
    lacks(&summary, "  power_hvrs (W)");
    assert!(v["designs"][0]["feasible"].is_boolean());
}

/// A small front of the paper's method (`studies/paper-method.json`):
/// constraints held in the blend only, `objectives` as given.
fn paper_method(objectives: &str) -> String {
    format!(
        r#"{{"kind": "pareto",
  "variables": {{"delta": [0.3, 5], "chi": [0.5, 20], "varsigma": [0.002, 0.05], "u_h": [0.02, 0.5], "xi": [0.1, 0.6]}},
  "objectives": {objectives},
  "constraints": [{{"metric": "dyn_load_rms", "max": 1.05, "relative_to": "traditional_reference"}},
                  {{"metric": "deflection_rms", "max": 1.05, "relative_to": "traditional_reference"}}],
  "feasible_in": ["model"],
  "exploration": {{"samples": 512}}, "front": {{"points": 8, "spacing": 0.1}},
  "refinement": {{"starts": 1, "max_iterations": 30}},
  "verify": {{"duration_s": 10}}, "seed": 1}}"#
    )
}

/// How many front points break a constraint in the linear model or the
/// time domain.
fn failing(v: &Value) -> usize {
    v["front"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| {
            !p["verdict"]["linear"]["feasible"].as_bool().unwrap()
                || !p["verdict"]["time_domain"]["feasible"].as_bool().unwrap()
        })
        .count()
}

#[test]
fn a_front_says_how_many_points_fail_physically() {
    let dir = tempfile::tempdir().unwrap();
    // The paper's problem: every point breaks the dynamic-load limit physically.
    let (summary, v) = run(
        dir.path(),
        "all",
        &paper_method(r#"["power_total", "accel_rms"]"#),
        &[],
    );
    let n = v["front"].as_array().unwrap().len();
    assert!(n > 1);
    assert_eq!(failing(&v), n);
    has(
        &summary,
        &format!(
            "warning: all {n} points break the constraints physically: they hold only in the \
             study's model (the paper's P(H) blend)"
        ),
    );
    lacks(&summary, "some points");
}

#[test]
fn a_front_gives_units_in_words_counts_its_figures_and_its_csv_objectives() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let study = paper_method(r#"["power_total", "dyn_load_rms"]"#);
    let (summary, v) = run(d, "pm", &study, &["--plots", "figs", "--format", "csv"]);
    // Some points fail physically here, not all: counted.
    let (f, n) = (failing(&v), v["front"].as_array().unwrap().len());
    assert!(f > 0 && f < n, "{f} of {n}");
    let verb = if f == 1 { "breaks" } else { "break" };
    has(
        &summary,
        &format!("warning: {f} of {n} points {verb} the constraints physically"),
    );
    // A dimensionless objective: "–" beside it, no factor "1" in the
    // hypervolume's unit.
    has(&summary, "dyn_load_rms (–)");
    has(&summary, " W against the reference point (power_total ");
    let r = v["hypervolume"]["reference_point"][1].as_f64().unwrap();
    has(&summary, &format!("dyn_load_rms {} –", sig5(r)));
    lacks(&summary, "·1");
    lacks(&summary, "(1)");
    // The front, its variables along it, its parallel coordinates (a
    // sweep's one figure is said in the singular).
    has(&summary, "wrote 3 figures to figs");
    // The CSV: the objectives as the JSON has them.
    let (header, rows) = table(&d.join("pm-out.csv"));
    let front = v["front"].as_array().unwrap();
    assert_eq!(rows.len(), front.len());
    for (row, p) in rows.iter().zip(front) {
        for (m, col) in [
            ("power_total", "objective_power_total_W"),
            ("dyn_load_rms", "objective_dyn_load_rms"),
        ] {
            let got: f64 = row[column(&header, col)].parse().unwrap();
            assert_eq!(got, p["objectives"][m].as_f64().unwrap(), "{col}");
        }
    }
    // No scenarios: the metric columns are plain.
    column(&header, "power_total_W");
    column(&header, "linear_dyn_load_rms");
}

#[test]
fn an_interrupted_front_says_its_points_were_not_verified() {
    let dir = tempfile::tempdir().unwrap();
    let study = repo().join("studies/shock-absorber.json");
    let out = dir.path().join("partial.json");
    let mut child = Command::new(env!("CARGO_BIN_EXE_optimize"))
        .args([
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .current_dir(dir.path())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(400));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    assert_eq!(child.wait().unwrap().code(), Some(130));
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["complete"], false);
    let warnings: Vec<&str> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert!(
        warnings
            .iter()
            .any(|w| w.starts_with("interrupted: the search stopped")
                && w.contains("its points were not verified")),
        "{warnings:?}"
    );
}

#[test]
fn an_optimum_over_a_weighted_mean_names_the_scenario_contributing_most() {
    let dir = tempfile::tempdir().unwrap();
    let text = r#"{"kind": "optimise", "model": {"blend": "none"},
      "variables": {"delta": [0.3, 5], "chi": [0.5, 20], "varsigma": 0.01, "u_h": 0.1, "xi": [0.1, 0.6]},
      "objectives": ["dyn_load_rms"],
      "constraints": [{"metric": "accel_rms", "max": 1.05, "relative_to": "traditional_reference"}],
      "scenarios": [{"name": "unladen", "vehicle": {"ms": 1800}},
                    {"name": "laden", "vehicle": {"ms": 3000}, "weight": 3}],
      "aggregate": "mean", "verify": false, "seed": 1}"#;
    let (summary, v) = run(dir.path(), "opt", text, &[]);
    let b = &v["optimum"]["binding_scenario"]["objectives"][0];
    has(
        &summary,
        &format!(
            "dyn_load_rms (weighted mean): scenario {} contributes most, {:.1} % of it",
            b["scenario"].as_str().unwrap(),
            100.0 * b["share"].as_f64().unwrap()
        ),
    );
    // A dimensionless objective has "–" for its unit.
    let o = v["optimum"]["objective"]["dyn_load_rms"].as_f64().unwrap();
    has(&summary, &format!("optimum dyn_load_rms = {} – (", sig5(o)));
    lacks(&summary, "mean; largest");
}
