//! The `optimize` binary on good and bad studies: exit codes, one-line
//! errors naming the field, results written whole or not at all.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn optimize(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_optimize"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs")
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn reproduce_writes_json_and_markdown() {
    let dir = tempfile::tempdir().unwrap();
    let study = repo().join("studies/paper.json");
    let out = dir.path().join("r.json");
    let md = dir.path().join("r.md");
    let o = optimize(
        &[
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--markdown",
            md.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), v["total"].as_u64().unwrap() as usize);
    for r in rows {
        for key in ["source", "quantity", "paper", "ours", "status", "reason"] {
            assert!(!r[key].is_null(), "{key} missing in {r}");
        }
    }
    assert!(
        std::fs::read_to_string(&md)
            .unwrap()
            .starts_with("# Reproduction")
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("numbers reproduced"));
}

#[test]
fn evaluate_writes_every_metric_to_the_default_path() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        repo().join("studies/evaluate.json"),
        dir.path().join("ev.json"),
    )
    .unwrap();
    let o = optimize(&["ev.json", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "--quiet prints nothing");
    let text = std::fs::read_to_string(dir.path().join("results/ev.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), 3);
    let names = [
        "power_total",
        "power_damper",
        "power_tyre",
        "power_hvrs",
        "accel_rms",
        "dyn_load_rms",
        "deflection_rms",
        "accel_avg",
        "dyn_load_avg",
        "deflection_avg",
    ];
    for r in results {
        for config in ["traditional", "hvrs", "hvrs_linear"] {
            for n in names {
                assert!(r[config][n].as_f64().unwrap().is_finite(), "{config}.{n}");
            }
        }
    }
    // The first design is the paper's (at ξ = 0.25 exactly: cs = 9612.5 N·s/m).
    let first = &results[0];
    assert!((first["hvrs"]["power_total"].as_f64().unwrap() - 3717.5).abs() < 0.1);
    assert_eq!(first["design"]["chi"].as_f64(), Some(5.0));
}

/// `"metrics"` limits what evaluate and sweep write (JSON, CSV, units) to the
/// metrics named, with the same values as the full run, whatever the
/// order they are listed in; a misspelt metric is a one-line error.
#[test]
fn metrics_limits_evaluate_and_sweep_to_the_metrics_named() {
    let dir = tempfile::tempdir().unwrap();
    let read = |name: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.path().join(name)).unwrap()).unwrap()
    };
    let run = |study: &str, text: &str| {
        std::fs::write(dir.path().join(study), text).unwrap();
        let o = optimize(
            &[study, "--quiet", "--out", &format!("out-{study}")],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
    };
    let designs = std::fs::read_to_string(repo().join("studies/evaluate.json")).unwrap();
    let full: serde_json::Value = serde_json::from_str(&designs).unwrap();
    let mut some = full.clone();
    some["metrics"] = serde_json::json!(["dyn_load_rms", "power_damper"]);
    run("full.json", &full.to_string());
    run("some.json", &some.to_string());
    let (a, b) = (read("out-full.json"), read("out-some.json"));
    assert_eq!(
        b["metrics"],
        serde_json::json!(["power_damper", "dyn_load_rms"])
    );
    assert_eq!(
        b["units"],
        serde_json::json!({"power_damper": "W", "dyn_load_rms": "1"})
    );
    assert_eq!(a["units"]["accel_rms"], "m/s^2");
    for (ra, rb) in a["results"]
        .as_array()
        .unwrap()
        .iter()
        .zip(b["results"].as_array().unwrap())
    {
        for model in ["traditional", "hvrs", "hvrs_linear"] {
            let kept = rb[model].as_object().unwrap();
            assert_eq!(kept.len(), 2, "{kept:?}");
            for m in ["power_damper", "dyn_load_rms"] {
                assert_eq!(kept[m], ra[model][m], "{model}.{m}");
            }
        }
    }
    let sweep = r#"{"kind": "sweep", "sweep": {"samples": 16},
        "constraints": [{"metric": "dyn_load_rms", "max": 1.05, "relative_to": "traditional_reference"}],
        "metrics": ["accel_avg", "power_total"]}"#;
    run("sweep.json", sweep);
    let s = read("out-sweep.json");
    let d = &s["designs"][0];
    assert_eq!(d["metrics"].as_object().unwrap().len(), 2);
    assert!(d["metrics"]["accel_avg"].as_f64().unwrap() > 0.0);
    assert!(d["linear"]["power_total"].as_f64().unwrap() > 0.0);
    let csv = std::fs::read_to_string(dir.path().join("out-sweep.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "delta,chi,varsigma,u_h,xi,feasible_model,feasible_linear,feasible_time_domain,power_total_W,accel_avg_per_s,linear_power_total_W,linear_accel_avg_per_s"
    );
    let mut bad = full.clone();
    bad["metrics"] = serde_json::json!(["power_damper", "acel_rms"]);
    std::fs::write(dir.path().join("bad.json"), bad.to_string()).unwrap();
    let o = optimize(&["bad.json", "--quiet"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.contains("metrics[1]") && e.contains("acel_rms") && e.contains("accel_rms"),
        "{e}"
    );
    assert!(!dir.path().join("results/bad.json").exists());
}

/// A parallel evaluate writes the same bytes (timing and thread count aside)
/// on one and two threads, in study order, across several parallel chunks.
#[test]
fn evaluate_is_byte_identical_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let designs: Vec<serde_json::Value> = (0..9000)
        .map(|i| {
            let t = f64::from(i) / 9000.0;
            serde_json::json!({"delta": 0.5 + 4.0 * t, "chi": 1.0 + 19.0 * (1.0 - t),
                "varsigma": 0.005 + 0.04 * ((7.0 * t) % 1.0), "u_h": 0.05 + 0.4 * ((3.0 * t) % 1.0),
                "xi": 0.15 + 0.3 * ((11.0 * t) % 1.0)})
        })
        .collect();
    std::fs::write(
        dir.path().join("ev.json"),
        serde_json::json!({"kind": "evaluate", "designs": designs, "metrics": ["power_damper", "accel_rms"]})
            .to_string(),
    )
    .unwrap();
    let body = |threads: &str| {
        let out = format!("t{threads}.json");
        let o = optimize(
            &["ev.json", "--quiet", "--threads", threads, "--out", &out],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let text = std::fs::read_to_string(dir.path().join(&out)).unwrap();
        let cut = text.find("\"provenance\"").unwrap();
        text[..cut].to_string()
    };
    let (one, two) = (body("1"), body("2"));
    assert!(one == two, "results differ between 1 and 2 threads");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("t2.json")).unwrap())
            .unwrap();
    let r = v["results"].as_array().unwrap();
    assert_eq!(r.len(), 9000);
    assert_eq!(r[8999]["design"]["delta"], designs[8999]["delta"]);
}

/// Every bad study: exit 2, one line on stderr naming what is wrong, no panic,
/// no output file, an existing output file untouched.
#[test]
fn bad_studies_fail_cleanly() {
    let design = r#"{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}"#;
    let cases: Vec<(&str, String, &str)> = vec![
        ("malformed", "{\"kind\": \"evaluate\", ".into(), "line 1 column"),
        ("trailing comma", format!("{{\"kind\": \"evaluate\", \"designs\": [{design},]}}"), "trailing comma"),
        ("empty file", String::new(), "EOF"),
        ("array", "[]".into(), "a study must be a JSON object"),
        ("no kind", "{}".into(), "kind: missing"),
        ("misspelt kind", "{\"kind\": \"evaluat\"}".into(), "kind: unknown study kind"),
        ("unknown key", format!("{{\"kind\": \"evaluate\", \"designz\": [{design}]}}"), "unknown field `designz`"),
        (
            "unknown nested key",
            format!("{{\"kind\": \"evaluate\", \"road\": {{\"clas\": \"D\"}}, \"designs\": [{design}]}}"),
            "road.clas: unknown field",
        ),
        (
            "string for number",
            "{\"kind\": \"evaluate\", \"designs\": [{\"delta\": \"1.5\", \"chi\": 5, \"varsigma\": 0.01, \"u_h\": 0.1, \"xi\": 0.25}]}".into(),
            "designs[0].delta: expected a number, got the string \"1.5\"",
        ),
        (
            "null",
            format!("{{\"kind\": \"evaluate\", \"vehicle\": {{\"ms\": null}}, \"designs\": [{design}]}}"),
            "vehicle.ms: expected a number, got null",
        ),
        (
            "too large",
            format!("{{\"kind\": \"evaluate\", \"vehicle\": {{\"ms\": 1e999}}, \"designs\": [{design}]}}"),
            "number out of range",
        ),
        (
            "negative mass",
            format!("{{\"kind\": \"evaluate\", \"vehicle\": {{\"mu\": -125}}, \"designs\": [{design}]}}"),
            "vehicle.mu: must be finite and positive (got -125.0)",
        ),
        (
            "zero stiffness",
            format!("{{\"kind\": \"evaluate\", \"vehicle\": {{\"ks\": 0}}, \"designs\": [{design}]}}"),
            "vehicle.ks: must be finite and positive (got 0.0)",
        ),
        (
            "negative damping",
            format!("{{\"kind\": \"evaluate\", \"vehicle\": {{\"cu\": -1}}, \"designs\": [{design}]}}"),
            "vehicle.cu: must be finite and non-negative (got -1.0)",
        ),
        (
            "zero speed",
            format!("{{\"kind\": \"evaluate\", \"road\": {{\"speed_kmh\": 0}}, \"designs\": [{design}]}}"),
            "road.speed_kmh: must be finite and positive (got 0.0)",
        ),
        (
            "road class",
            format!("{{\"kind\": \"evaluate\", \"road\": {{\"class\": \"J\"}}, \"designs\": [{design}]}}"),
            "road.class: must be an ISO 8608 class",
        ),
        (
            "xi zero",
            "{\"kind\": \"evaluate\", \"designs\": [{\"delta\": 1.5, \"chi\": 5, \"varsigma\": 0.01, \"u_h\": 0.1, \"xi\": 0}]}".into(),
            "designs[0].xi: must be finite and positive (got 0.0)",
        ),
        ("no designs", "{\"kind\": \"evaluate\", \"designs\": []}".into(), "designs: needs at least one design"),
        (
            "inverted grid",
            format!("{{\"kind\": \"evaluate\", \"model\": {{\"grid\": {{\"f_min_hz\": 10, \"f_max_hz\": 1}}}}, \"designs\": [{design}]}}"),
            "model.grid.f_max_hz: must be finite and above f_min_hz",
        ),
        (
            "misspelt metric",
            r#"{"kind": "pareto", "variables": {"xi": [0.1, 0.6]}, "objectives": ["power_totl", "accel_rms"]}"#.into(),
            "objectives[0]: unknown metric",
        ),
        (
            "duplicate objectives",
            r#"{"kind": "pareto", "variables": {"xi": [0.1, 0.6]}, "objectives": ["accel_rms", "accel_rms"]}"#.into(),
            "objectives[1]: duplicate objective",
        ),
        (
            "zero objectives",
            r#"{"kind": "pareto", "variables": {"xi": [0.1, 0.6]}, "objectives": []}"#.into(),
            "objectives: needs two or three objectives",
        ),
        (
            "misspelt constraint metric",
            r#"{"kind": "optimise", "variables": {"xi": [0.1, 0.6]}, "objectives": ["accel_rms"], "constraints": [{"metric": "dyn_lod_rms", "max": 1}]}"#.into(),
            "constraints[0].metric: unknown metric",
        ),
        (
            "inverted bounds",
            r#"{"kind": "optimise", "variables": {"xi": [0.6, 0.1]}, "objectives": ["accel_rms"]}"#.into(),
            "variables.xi[1]: upper bound must be finite and above the lower bound",
        ),
        (
            "bound outside the physical range",
            r#"{"kind": "optimise", "variables": {"varsigma": [0, 0.05]}, "objectives": ["accel_rms"]}"#.into(),
            "variables.varsigma[0]: lower bound must be finite and positive",
        ),
        (
            "zero budget",
            r#"{"kind": "optimise", "variables": {"xi": [0.1, 0.6]}, "objectives": ["accel_rms"], "exploration": {"samples": 0}}"#.into(),
            "exploration.samples: must be at least 1",
        ),
        (
            "plots not a string",
            r#"{"kind": "reproduce", "plots": 3}"#.into(),
            "plots: expected a string, got 3",
        ),
        (
            "exact spectrum with an infinite metric",
            r#"{"kind": "pareto", "model": {"spectrum": "exact", "blend": "none"}, "variables": {"xi": [0.1, 0.6]}, "objectives": ["power_total", "accel_rms"]}"#.into(),
            "objectives[0]: is infinite with the exact spectrum",
        ),
        (
            "exact spectrum with an infinite constraint",
            r#"{"kind": "optimise", "model": {"spectrum": "exact", "blend": "none"}, "variables": {"xi": [0.1, 0.6]}, "objectives": ["accel_rms"], "constraints": [{"metric": "dyn_load_rms", "max": 1}]}"#.into(),
            "constraints[0].metric: is infinite with the exact spectrum",
        ),
        (
            "empty feasible_in",
            r#"{"kind": "pareto", "variables": {"xi": [0.1, 0.6]}, "objectives": ["power_total", "accel_rms"], "feasible_in": []}"#.into(),
            "feasible_in: needs at least one model",
        ),
        (
            "time domain in feasible_in",
            r#"{"kind": "pareto", "variables": {"xi": [0.1, 0.6]}, "objectives": ["power_total", "accel_rms"], "feasible_in": ["time_domain"]}"#.into(),
            "feasible_in[0]: unknown variant `time_domain`",
        ),
        (
            "object for road",
            format!("{{\"kind\": \"evaluate\", \"road\": \"D\", \"designs\": [{design}]}}"),
            "road: expected an object with keys \"class\", \"speed_kmh\"",
        ),
        (
            "negative count",
            r#"{"kind": "sweep", "sweep": {"samples": -3}}"#.into(),
            "sweep.samples: expected a whole number ≥ 0, got -3",
        ),
        (
            "fractional count",
            r#"{"kind": "sweep", "sweep": {"samples": 1.5}}"#.into(),
            "sweep.samples: expected a whole number ≥ 0, got 1.5",
        ),
        (
            "object for list",
            r#"{"kind": "evaluate", "designs": {"delta": 1}}"#.into(),
            "designs: expected a list [...], got an object",
        ),
        (
            "variable neither number nor range",
            r#"{"kind": "pareto", "variables": {"xi": "a"}, "objectives": ["power_total", "accel_rms"]}"#.into(),
            "variables.xi: is none of the allowed forms (a number to fix the variable, or [min, max] to search it)",
        ),
        (
            "unknown blend",
            format!("{{\"kind\": \"evaluate\", \"model\": {{\"blend\": \"probability\"}}, \"designs\": [{design}]}}"),
            "model.blend: unknown variant `probability`",
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    let existing = dir.path().join("existing.json");
    for (name, text, expected) in &cases {
        let study = dir.path().join("s.json");
        std::fs::write(&study, text).unwrap();
        // Fresh output path: must not be created.
        let fresh = dir.path().join("fresh.json");
        let o = optimize(
            &[study.to_str().unwrap(), "--out", fresh.to_str().unwrap()],
            dir.path(),
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert_eq!(
            err.lines().count(),
            1,
            "{name}: one line expected, got {err}"
        );
        assert!(
            err.starts_with("error: ") && err.contains("s.json: "),
            "{name}: {err}"
        );
        assert!(
            err.contains(expected),
            "{name}: expected {expected:?} in {err}"
        );
        // The user's words, never Rust's types.
        for rust in [
            "f64", "usize", "u64", "struct ", "sequence", "untagged", "Value",
        ] {
            assert!(!err.contains(rust), "{name}: {rust:?} in {err}");
        }
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(!fresh.exists(), "{name}: output created");
        // Existing output: left untouched.
        std::fs::write(&existing, "keep me").unwrap();
        let o = optimize(
            &[study.to_str().unwrap(), "--out", existing.to_str().unwrap()],
            dir.path(),
        );
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert_eq!(
            std::fs::read_to_string(&existing).unwrap(),
            "keep me",
            "{name}"
        );
    }
}

#[test]
fn missing_file_directory_study_and_directory_out() {
    let dir = tempfile::tempdir().unwrap();
    let o = optimize(&["nope.json"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("nope.json: cannot read"),
        "{}",
        stderr(&o)
    );
    let o = optimize(&[dir.path().to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let study = repo().join("studies/paper.json");
    let o = optimize(
        &[
            study.to_str().unwrap(),
            "--out",
            dir.path().to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--out: is a directory"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("results").exists());
}

/// Directories named on the command line must exist (a typo creates none),
/// the default `results/` is created; `--seed` on a kind without randomness
/// is a note, not an error; `"description": null` is accepted (as absent);
/// implausible values are one-line errors naming them.
#[test]
fn command_line_directories_seed_note_and_plausibility() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("ev.json");
    std::fs::write(
        &study,
        r#"{"kind": "evaluate", "description": null, "designs": [{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}]}"#,
    )
    .unwrap();
    for (flag, path) in [
        ("--out", "typo/r.json"),
        ("--plots", "typo/deeper/figs"),
        ("--markdown", "typo/r.md"),
    ] {
        let o = optimize(&["ev.json", flag, path], dir.path());
        assert_eq!(o.status.code(), Some(2), "{flag}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(&format!("{flag}: ")) && stderr(&o).contains("does not exist"),
            "{}",
            stderr(&o)
        );
        assert!(
            !dir.path().join("typo").exists(),
            "{flag} created a directory"
        );
        assert!(!dir.path().join("results").exists());
    }
    let o = optimize(&["ev.json", "--seed", "7"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stderr(&o).trim(),
        "note: --seed has no effect: evaluate studies draw no random numbers"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("results/ev.json")).unwrap())
            .unwrap();
    assert!(v["description"].is_null());
    for (text, want) in [
        (
            r#"{"kind": "evaluate", "designs": [{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 1e6}]}"#,
            "designs[0].xi: is not plausible for the damping ratio ξ: at most 10",
        ),
        (
            r#"{"kind": "evaluate", "road": {"speed_kmh": 1e6}, "designs": [{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}]}"#,
            "road.speed_kmh: is not plausible",
        ),
        (
            r#"{"kind": "pareto", "variables": {"xi": [0.1, 600]}, "objectives": ["power_total", "accel_rms"]}"#,
            "variables.xi[1]: is not plausible",
        ),
    ] {
        std::fs::write(dir.path().join("bad.json"), text).unwrap();
        let o = optimize(&["bad.json"], dir.path());
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
        assert!(stderr(&o).contains(want), "{}", stderr(&o));
    }
}

/// A reader that goes away early (`optimize schema | head`) ends the
/// output quietly: exit 0, no panic, no backtrace.
#[test]
fn a_closed_pipe_ends_output_quietly() {
    use std::process::Stdio;
    let dir = tempfile::tempdir().unwrap();
    let evaluate = repo().join("studies/evaluate.json");
    let evaluate = evaluate.to_str().unwrap();
    for args in [vec!["schema"], vec![evaluate, "--out", "r.json"]] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_optimize"))
            .args(&args)
            .current_dir(dir.path())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{args:?}: {}", stderr(&o));
    }
    assert!(dir.path().join("r.json").exists());
}

#[test]
fn simulate_writes_time_metrics_and_spectra() {
    let dir = tempfile::tempdir().unwrap();
    let study = repo().join("studies/time-domain.json");
    let out = dir.path().join("td.json");
    let o = optimize(
        &[
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let r = &v["results"][0];
    for config in ["traditional", "hvrs"] {
        for n in [
            "power_total",
            "power_damper",
            "power_tyre",
            "power_hvrs",
            "accel_rms",
            "accel_wk_rms",
            "dyn_load_rms",
            "deflection_rms",
            "power_road",
            "energy_residual",
            "hvrs_stroke_peak",
            "hvrs_stroke_rms",
            "endstop_fraction",
            "vdv_wk",
            "mtvv_wk",
            "crest_factor_wk",
        ] {
            assert!(r[config][n].as_f64().unwrap().is_finite(), "{config}.{n}");
        }
        assert!(r[config]["energy_residual"].as_f64().unwrap().abs() < 1e-4);
        let psd = &r["spectra"][config]["psd"];
        assert_eq!(
            psd["frequency_hz"].as_array().unwrap().len(),
            psd["accel"].as_array().unwrap().len()
        );
    }
    assert_eq!(v["conventions"]["hvrs_element"]["type"], "gas_spring");
    assert_eq!(v["units"]["hvrs_stroke_peak"], "m");
    assert_eq!(v["units"]["energy_residual"], "1");
    assert_eq!(v["units"]["vdv_wk"], "m/s^1.75");
    // --seed draws another road: recorded, and the metrics move.
    let o = optimize(
        &[
            study.to_str().unwrap(),
            "--out",
            "s2.json",
            "--quiet",
            "--seed",
            "2",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let w: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("s2.json")).unwrap())
            .unwrap();
    assert_eq!(w["conventions"]["profile"]["seed"], 2);
    assert_eq!(w["provenance"]["seed"], 2);
    assert_eq!(v["provenance"]["seed"], v["conventions"]["profile"]["seed"]);
    assert_ne!(
        w["results"][0]["hvrs"]["power_total"],
        r["hvrs"]["power_total"]
    );
}

#[test]
fn bad_simulate_studies_fail_cleanly() {
    let design = r#"{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}"#;
    let cases = [
        (
            format!(r#"{{"kind": "simulate", "hvrs_element": {{"type": "air_spring"}}, "designs": [{design}]}}"#),
            "hvrs_element",
        ),
        (
            format!(r#"{{"kind": "simulate", "hvrs_element": {{"type": "gas_spring", "retrun_ratio": 0.1}}, "designs": [{design}]}}"#),
            "retrun_ratio",
        ),
        (
            format!(r#"{{"kind": "simulate", "integrator": {{"method": "rk4", "dt_s": 0}}, "designs": [{design}]}}"#),
            "integrator.dt_s: must be finite and positive (got 0.0)",
        ),
        (
            format!(r#"{{"kind": "simulate", "integrator": {{"method": "rk4", "dt_s": 3e-4}}, "designs": [{design}]}}"#),
            "integrator.dt_s: must divide road.duration_s",
        ),
        (
            r#"{"kind": "simulate", "designs": [{"delta": 1.5, "chi": 20, "varsigma": 0.002, "u_h": 0.1, "xi": 0.6}]}"#.to_string(),
            "integrator.dt_s: designs[0]: too long for this design: RK4 needs dt < ",
        ),
        (
            format!(r#"{{"kind": "simulate", "road": {{"band_hz": [10, 1]}}, "designs": [{design}]}}"#),
            "road.band_hz[1]: must be finite and above band_hz[0]",
        ),
        (
            format!(r#"{{"kind": "simulate", "hvrs_element": {{"type": "gas_spring", "p0_pa": -4e6}}, "designs": [{design}]}}"#),
            "gas_spring.p0_pa: must be finite and positive",
        ),
        (
            format!(r#"{{"kind": "simulate", "endstop": {{"suspension_stroke_m": -1}}, "designs": [{design}]}}"#),
            "endstop.suspension_stroke_m: must be finite and positive",
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (text, expected) in &cases {
        let study = dir.path().join("s.json");
        std::fs::write(&study, text).unwrap();
        let out = dir.path().join("out.json");
        let o = optimize(
            &[study.to_str().unwrap(), "--out", out.to_str().unwrap()],
            dir.path(),
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{text}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(expected), "expected {expected:?} in {err}");
        assert!(
            err.matches("(got ").count() <= 1,
            "the value given twice: {err}"
        );
        assert!(!out.exists());
    }
}

#[test]
fn pareto_front_is_byte_identical_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    // studies/pareto.json with a coarser front (same exploration, refinement
    // and time-domain verification, a quarter of the points): the full front
    // costs minutes on CI's two cores and exercises no other code.
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(repo().join("studies/pareto.json")).unwrap())
            .unwrap();
    v["front"] = serde_json::json!({"points": 25, "spacing": 0.04});
    let study = dir.path().join("pareto-coarse.json");
    std::fs::write(&study, v.to_string()).unwrap();
    let mut outs = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.path().join(format!("p{threads}.json"));
        let o = optimize(
            &[
                study.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--threads",
                threads,
                "--quiet",
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        // Timing and the thread count itself aside.
        v["provenance"]["wall_time_s"] = serde_json::Value::Null;
        v["provenance"]["threads"] = serde_json::Value::Null;
        outs.push(serde_json::to_string(&v).unwrap());
    }
    assert!(outs[0] == outs[1], "results differ between 1 and 2 threads");
    assert!(
        outs[0].contains("\"time_domain\""),
        "front points are verified in the time domain"
    );
}

#[test]
fn ctrl_c_writes_a_partial_result_and_exits_130() {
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
    let pid = child.id().to_string();
    let killed = Command::new("kill").args(["-INT", &pid]).status().unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["complete"], false);
    assert!(v["reason"].as_str().unwrap().contains("interrupted"));
    assert!(v["provenance"]["wall_time_s"].as_f64().unwrap() < 2.0);
}

#[test]
fn format_csv_writes_the_front_beside_the_json() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("small.json");
    std::fs::write(
        &study,
        r#"{"kind": "pareto", "variables": {"delta": [0.3, 5], "xi": [0.1, 0.6]},
            "objectives": ["power_damper", "accel_rms"], "model": {"blend": "none"},
            "exploration": {"samples": 256}, "front": {"points": 8, "spacing": 0.1}, "refinement": {"starts": 1, "max_iterations": 20},
            "verify": {"duration_s": 20}}"#,
    )
    .unwrap();
    let out = dir.path().join("small-out.json");
    let o = optimize(
        &[
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--format",
            "csv",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // The summary: units, the reference row, variables as in study files,
    // verdicts in words, the hypervolume's reference point, both files.
    let summary = String::from_utf8_lossy(&o.stdout);
    for want in [
        "power_damper (W)",
        "accel_rms (m/s^2)",
        "varsigma",
        "\n  ref ",
        "linear model",
        "holds",
        "W·m/s^2 against the reference point (power_damper ",
        "small-out.json and ",
        "small-out.csv",
    ] {
        assert!(summary.contains(want), "{want:?} missing in\n{summary}");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("small-out.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with(
        "delta,chi,varsigma,u_h,xi,feasible_model,feasible_linear,feasible_time_domain,\
         objective_power_damper_W,objective_accel_rms_m_s2,power_total"
    ));
    assert!(header.contains("linear_accel_rms_m_s2") && header.contains("power_damper_W"));
    // The time-domain columns of the verification, filled for every point.
    let td = header
        .split(',')
        .position(|c| c == "time_domain_power_damper_W")
        .unwrap();
    for row in csv.lines().skip(1) {
        let v: f64 = row.split(',').nth(td).unwrap().parse().unwrap();
        assert!(v > 0.0, "{row}");
    }
    assert_eq!(v["units"]["accel_rms"], "m/s^2");
    assert_eq!(v["units"]["power_damper"], "W");
    assert_eq!(lines.count(), v["front"].as_array().unwrap().len());
}

#[test]
fn an_inert_variable_is_reported_and_fixed() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("inert.json");
    std::fs::write(
        &study,
        r#"{"kind": "optimise", "model": {"blend": "none"},
            "variables": {"u_h": [0.02, 0.5], "xi": [0.1, 0.6]}, "objectives": ["accel_rms"],
            "exploration": {"samples": 64}, "verify": false}"#,
    )
    .unwrap();
    let out = dir.path().join("inert-out.json");
    let o = optimize(
        &[study.to_str().unwrap(), "--out", out.to_str().unwrap()],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("warning: ")
            && err.contains("variables.u_h: no objective or constraint depends on it"),
        "{err}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["inert_variables"], serde_json::json!(["u_h"]));
    // Fixed at the range's midpoint.
    assert_eq!(v["optimum"]["design"]["u_h"].as_f64(), Some(0.26));
    // --quiet silences the warning.
    let o = optimize(
        &[
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success() && o.stderr.is_empty(), "{}", stderr(&o));
}

#[test]
fn messages_name_the_kinds_the_registry_knows() {
    let dir = tempfile::tempdir().unwrap();
    let studies = repo().join("studies");
    let paper = studies.join("paper.json");
    let evaluate = studies.join("evaluate.json");
    let md = dir.path().join("t.md");
    // Markdown: the kinds that write one (reproduce), not a list of the CLI's own.
    let o = optimize(
        &[
            evaluate.to_str().unwrap(),
            "--markdown",
            md.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("only reproduce studies have a Markdown table"),
        "{}",
        stderr(&o)
    );
    // Shards: every kind with a work list, in the registry's order.
    let o = optimize(&[paper.to_str().unwrap(), "--shard", "0/2"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(
            "reproduce studies run whole; evaluate, simulate, pareto, sweep and sensitivity studies can be sharded"
        ),
        "{}",
        stderr(&o)
    );
    assert!(!md.exists());
    // The help names the same kinds, from the registry.
    let o = optimize(&["--help"], dir.path());
    let help = String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    let sharding = optimize::kinds::kinds_where(|k| !k.sharding.is_none());
    assert!(
        help.contains(&format!("points ({sharding} studies);")),
        "{help}"
    );
}
