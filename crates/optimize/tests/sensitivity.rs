//! The `sensitivity` kind on the suspension: SALib given our sample and
//! outputs returns our indices, an inert variable's indices are exactly
//! zero, the indices converge, shards merge to the whole run byte for
//! byte, bad keys are one-line errors. (The estimators on closed forms:
//! `src/sensitivity/tests.rs`.)
//!
//! The SALib comparison needs python3 with SALib; `.ci/run` installs it and
//! sets `HVRS_REQUIRE_SALIB=1`, so CI cannot skip it. Elsewhere, without
//! SALib, it says so on stderr and passes.

use optimize::kinds::parse;
use optimize::{RunOptions, run};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn run_text(text: &str) -> Value {
    let path = Path::new("test.json");
    let study = parse(text, path).unwrap_or_else(|e| panic!("{e}"));
    let quiet = RunOptions {
        quiet: true,
        ..RunOptions::default()
    };
    run(study.as_ref(), text, path, quiet).unwrap().json()
}

/// studies/sensitivity.json with some keys replaced.
fn shipped_with(extra: &[(&str, Value)]) -> Value {
    let text = std::fs::read_to_string(repo().join("studies/sensitivity.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    for (k, x) in extra {
        v[*k] = x.clone();
    }
    v
}

fn optimize(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_optimize"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

const BLENDED: &str = r#"{
  "kind": "sensitivity", "samples": 128, "second_order": true,
  "model": {"blend": "velocity"},
  "variables": {"delta": [0.3, 5], "chi": [0.5, 20], "varsigma": [0.002, 0.05],
                "u_h": [0.02, 0.5], "xi": [0.1, 0.6]},
  "metrics": ["power_damper", "accel_rms", "dyn_load_rms"],
  "scenarios": [{"name": "nominal"}, {"name": "laden, soft tyres", "vehicle": {"ms": 3000, "ku": 1650000}}],
  "seed": 7
}"#;

const MORRIS: &str = r#"{
  "kind": "sensitivity", "method": "morris", "trajectories": 30, "levels": 6,
  "model": {"blend": "velocity"},
  "variables": {"delta": [0.3, 5], "chi": [0.5, 20], "varsigma": 0.01,
                "u_h": [0.02, 0.5], "xi": [0.1, 0.6]},
  "metrics": ["power_total", "accel_wk_rms", "deflection_rms"],
  "scenarios": [{"name": "nominal"}, {"name": "unladen", "vehicle": {"ms": 1800}}],
  "seed": 2
}"#;

#[test]
fn salib_on_our_sample_and_outputs_gives_our_indices_to_1e_12() {
    let has = Command::new("python3")
        .args(["-c", "import SALib"])
        .status()
        .is_ok_and(|s| s.success());
    if !has {
        assert!(
            std::env::var_os("HVRS_REQUIRE_SALIB").is_none(),
            "HVRS_REQUIRE_SALIB is set but python3 cannot import SALib"
        );
        eprintln!("skipped: python3 with SALib is not on this machine");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let shipped = shipped_with(&[]).to_string();
    for (name, study) in [
        ("shipped", shipped.as_str()),
        ("blended", BLENDED),
        ("morris", MORRIS),
    ] {
        let file = dir.path().join(format!("{name}.json"));
        std::fs::write(&file, study).unwrap();
        let out = dir.path().join(format!("{name}-out.json"));
        ok(&optimize(
            &[
                file.to_str().unwrap(),
                "--quiet",
                "--out",
                out.to_str().unwrap(),
            ],
            dir.path(),
        ));
        let check = repo().join("peers/salib/check.py");
        let o = Command::new("python3")
            .args([check.to_str().unwrap(), out.to_str().unwrap()])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success(),
            "{name}: {text}{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let largest: f64 = text
            .lines()
            .find_map(|l| l.strip_prefix("largest difference: "))
            .unwrap_or_else(|| panic!("no comparison in {text}"))
            .parse()
            .unwrap();
        assert!(largest <= 1e-12, "{name}: {text}");
        // Every model and scenario was compared.
        let compared = text
            .lines()
            .filter(|l| l.contains("indices, largest"))
            .count();
        let want = match name {
            "shipped" => 4,
            "blended" => 3 * 2 * 3,
            _ => 3 * 2 * 3,
        };
        assert_eq!(compared, want, "{name}: {text}");
    }
}

#[test]
fn u_h_does_nothing_without_the_blend_and_its_indices_are_exactly_zero() {
    let r = run_text(&shipped_with(&[("samples", json!(256))]).to_string());
    assert_eq!(r["inert_variables"], json!(["u_h"]));
    for m in [
        "power_damper",
        "accel_rms",
        "dyn_load_rms",
        "deflection_rms",
    ] {
        let u = &r["indices"][m]["u_h"];
        for k in ["S1", "ST", "S1_conf", "ST_conf"] {
            assert_eq!(u[k].as_f64(), Some(0.0), "{m} {k}: {u}");
        }
        // ξ, the shock absorber, matters for every one of them.
        assert!(
            r["indices"][m]["xi"]["ST"].as_f64().unwrap() > 0.05,
            "{m}: {}",
            r["indices"][m]
        );
    }
    // Under the blend it matters (the P(H) limit Mh = u_h·M).
    let blended = run_text(
        &shipped_with(&[
            ("samples", json!(256)),
            ("model", json!({"blend": "velocity"})),
        ])
        .to_string(),
    );
    assert_eq!(blended["inert_variables"], json!([]));
    assert!(
        blended["indices"]["power_damper"]["u_h"]["ST"]
            .as_f64()
            .unwrap()
            > 0.01
    );
    // The physical model beside it: u_h does nothing there either.
    assert_eq!(
        blended["indices_linear"]["power_damper"]["u_h"]["ST"].as_f64(),
        Some(0.0)
    );
}

#[test]
fn indices_at_n_and_4n_agree_within_their_intervals() {
    let small = run_text(&shipped_with(&[("samples", json!(512))]).to_string());
    let large = run_text(&shipped_with(&[("samples", json!(2048))]).to_string());
    let mut compared = 0;
    for (m, vars) in large["indices"].as_object().unwrap() {
        for (v, e) in vars.as_object().unwrap() {
            for k in ["S1", "ST"] {
                let (a, b) = (
                    small["indices"][m][v][k].as_f64().unwrap(),
                    e[k].as_f64().unwrap(),
                );
                let (ca, cb) = (
                    small["indices"][m][v][format!("{k}_conf")]
                        .as_f64()
                        .unwrap(),
                    e[format!("{k}_conf")].as_f64().unwrap(),
                );
                assert!(
                    (a - b).abs() <= ca + cb,
                    "{m} {v} {k}: {a} ± {ca} at 512, {b} ± {cb} at 2048"
                );
                // The intervals narrow as 1/√N: about half at 4N.
                if ca > 1e-3 {
                    assert!(cb < 0.8 * ca, "{m} {v} {k}: ±{ca} at 512, ±{cb} at 2048");
                }
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 4 * 5 * 2);
}

fn before_provenance(text: &str) -> &str {
    &text[..text.find("\n  \"provenance\"").expect("a provenance")]
}

#[test]
fn shards_merge_to_the_whole_run_byte_for_byte() {
    for (name, study) in [("blended", BLENDED), ("morris", MORRIS)] {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::write(d.join("s.json"), study).unwrap();
        ok(&optimize(
            &[
                "s.json",
                "--out",
                "whole.json",
                "--quiet",
                "--format",
                "csv",
            ],
            d,
        ));
        let n = 3;
        let mut parts = Vec::new();
        for i in 0..n {
            let out = format!("part{i}.json");
            ok(&optimize(
                &[
                    "s.json",
                    "--out",
                    &out,
                    "--quiet",
                    "--format",
                    "csv",
                    "--shard",
                    &format!("{i}/{n}"),
                ],
                d,
            ));
            let v: Value =
                serde_json::from_str(&std::fs::read_to_string(d.join(&out)).unwrap()).unwrap();
            assert!(
                v["reason"].as_str().unwrap().contains("merge"),
                "{}",
                v["reason"]
            );
            parts.push(out);
        }
        let mut args = vec!["merge"];
        args.extend(parts.iter().map(String::as_str));
        args.extend(["--out", "merged.json"]);
        ok(&optimize(&args, d));
        let read = |f: &str| std::fs::read_to_string(d.join(f)).unwrap();
        assert_eq!(
            before_provenance(&read("whole.json")),
            before_provenance(&read("merged.json")),
            "{name}"
        );
        assert_eq!(read("whole.csv"), read("merged.csv"), "{name}");
        assert!(
            read("whole.csv").lines().count() > 3 * 4 * 6,
            "{name}: {}",
            read("whole.csv")
        );
    }
}

#[test]
fn the_same_seed_gives_the_same_indices_on_any_number_of_threads() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("s.json"), BLENDED).unwrap();
    ok(&optimize(
        &["s.json", "--out", "one.json", "--quiet", "--threads", "1"],
        d,
    ));
    ok(&optimize(
        &["s.json", "--out", "two.json", "--quiet", "--threads", "2"],
        d,
    ));
    let read = |f: &str| std::fs::read_to_string(d.join(f)).unwrap();
    let strip = |t: &str| before_provenance(t).to_string();
    assert_eq!(strip(&read("one.json")), strip(&read("two.json")));
    // Another seed, another sample.
    ok(&optimize(
        &["s.json", "--out", "other.json", "--quiet", "--seed", "8"],
        d,
    ));
    assert_ne!(strip(&read("one.json")), strip(&read("other.json")));
}

#[test]
fn bad_keys_are_one_line_errors_naming_the_field() {
    for (extra, field, words) in [
        (json!({"samples": 1000}), "samples", "power of two"),
        (
            json!({"trajectories": 10}),
            "trajectories",
            "\"method\": \"morris\"",
        ),
        (
            json!({"method": "morris", "samples": 64}),
            "samples",
            "\"method\": \"sobol\"",
        ),
        (json!({"method": "morris", "levels": 5}), "levels", "even"),
        (
            json!({"method": "morris", "trajectories": 1}),
            "trajectories",
            "at least 2",
        ),
        (json!({"confidence": 1.0}), "confidence", "between 0 and 1"),
        (json!({"bootstrap": 1}), "bootstrap", "at least 2"),
        (json!({"metrics": ["power"]}), "metrics[0]", "power"),
        (
            json!({"variables": {"delta": 1, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}}),
            "variables",
            "at least one variable",
        ),
    ] {
        let mut v = shipped_with(&[]);
        if extra["method"] == "morris" {
            // The shipped study is a Sobol' one.
            v.as_object_mut().unwrap().remove("samples");
        }
        for (k, x) in extra.as_object().unwrap() {
            v[k] = x.clone();
        }
        let text = v.to_string();
        let e = match parse(&text, Path::new("s.json")) {
            Ok(_) => panic!("{extra} parsed"),
            Err(e) => e.to_string(),
        };
        assert!(!e.contains('\n'), "{e}");
        assert!(
            e.contains(&format!("{field}:")) && e.contains(words),
            "{extra}: {e}"
        );
    }
}

#[test]
fn wide_intervals_are_warned_of_unless_they_keep_the_index_negligible() {
    // The shipped study: varsigma's indices are ~1e-4 with intervals wider
    // than that, but under 1 % of the variance either way: no warning.
    let shipped = run_text(&shipped_with(&[]).to_string());
    assert_eq!(shipped["warnings"], json!([]), "{}", shipped["warnings"]);
    // Sixteen base points cannot tell most indices from zero.
    let few = run_text(&shipped_with(&[("samples", json!(16))]).to_string());
    let w = few["warnings"].as_array().unwrap();
    assert_eq!(w.len(), 4, "one per metric: {w:?}");
    for (w, metric) in w.iter().zip([
        "power_damper",
        "accel_rms",
        "dyn_load_rms",
        "deflection_rms",
    ]) {
        let w = w.as_str().unwrap();
        assert!(
            w.starts_with(&format!(
                "{metric} in the study's model: intervals wider than their index"
            )),
            "{w}"
        );
        assert!(w.contains("at N = 16"), "{w}");
        assert!(
            !w.contains("u_h"),
            "an inert variable's exact zeros are not noise: {w}"
        );
    }
}

/// The texts of an SVG, trimmed, in order.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..t.find("</text>")?];
            Some(body.trim().to_string())
        })
        .collect()
}

#[test]
fn figures_name_each_variable_under_its_bars_and_colour_its_morris_point() {
    let dir = tempfile::tempdir().unwrap();
    let figs = dir.path().join("figs");
    let out = dir.path().join("r.json");
    let study = repo().join("studies/sensitivity.json");
    ok(&optimize(
        &[
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--plots",
            figs.to_str().unwrap(),
            "--quiet",
        ],
        dir.path(),
    ));
    for metric in [
        "power_damper",
        "accel_rms",
        "dyn_load_rms",
        "deflection_rms",
    ] {
        let svg = std::fs::read_to_string(figs.join(format!("sobol_{metric}.svg"))).unwrap();
        let t = texts(&svg);
        // The x axis: the five symbols in order, as its ticks, in place
        // of round numbers (the y ticks are 0.0, 0.1, …).
        let at = t
            .iter()
            .position(|s| s == "δ")
            .unwrap_or_else(|| panic!("{metric}: {t:?}"));
        assert_eq!(
            t[at..at + 5],
            ["δ", "χ", "ς", "u_h", "ξ"],
            "{metric}: {t:?}"
        );
        assert!(
            t.contains(&"design variable".to_string()),
            "{metric}: {t:?}"
        );
        let integers = t.iter().filter(|s| s.parse::<i64>().is_ok()).count();
        assert_eq!(integers, 0, "{metric}: round x ticks drawn: {t:?}");
    }
    assert!(
        !figs.join("sobol_power_damper_linear.svg").exists(),
        "no blend: one model, one figure per metric"
    );

    // Under the blend: a Morris figure per metric and model, a point per
    // free variable in its colour (the same in both models).
    let text = MORRIS.replace("\"seed\": 2", "\"seed\": 2, \"plots\": \"m\"");
    std::fs::write(dir.path().join("m.json"), text).unwrap();
    ok(&optimize(
        &["m.json", "--out", "m-out.json", "--quiet"],
        dir.path(),
    ));
    for metric in ["power_total", "accel_wk_rms", "deflection_rms"] {
        for tag in ["", "_linear"] {
            let svg =
                std::fs::read_to_string(dir.path().join(format!("m/morris_{metric}{tag}.svg")))
                    .unwrap();
            let fills: Vec<&str> = svg
                .split("<circle")
                .skip(1)
                .filter_map(|c| c.split("fill=\"").nth(1)?.split('"').next())
                .collect();
            // δ χ u_h ξ (ς fixed), each in the plot and in the legend.
            let colours = ["#0072B2", "#E69F00", "#CC79A7", "#D55E00"];
            assert_eq!(fills, [colours, colours].concat(), "{metric}{tag}");
            assert!(texts(&svg).iter().any(|s| s == "σ = μ*/2"), "{metric}{tag}");
        }
    }
}
