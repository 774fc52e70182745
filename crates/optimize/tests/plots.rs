//! `--plots DIR`: every figure is well-formed SVG holding its series.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs a study with --plots and returns the directory.
fn plots(study: &str, dir: &Path) {
    let out = dir.join("result.json");
    let o = Command::new(env!("CARGO_BIN_EXE_optimize"))
        .args([
            repo().join(study).to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .args(["--plots", dir.join("figs").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// The SVG parses as XML; returns (number of line/marker series drawn, texts).
fn inspect(path: &Path) -> (usize, usize, Vec<String>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{}: not XML: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let lines = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .count();
    let markers = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle"))
        .count();
    let texts = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(|t| t.trim().to_string())
        .collect();
    (lines, markers, texts)
}

#[test]
fn evaluate_and_simulate_figures() {
    let dir = tempfile::tempdir().unwrap();
    plots("studies/evaluate.json", dir.path());
    plots("studies/time-domain.json", dir.path());
    let figs = dir.path().join("figs");
    for (file, legends) in [
        (
            "response_accel.svg",
            vec![
                "traditional",
                "HVRS (linear)",
                "HVRS, P(H) blend (velocity)",
            ],
        ),
        (
            "response_dyn_load.svg",
            vec!["traditional", "HVRS (linear)"],
        ),
        (
            "response_deflection.svg",
            vec!["traditional", "HVRS (linear)"],
        ),
        (
            "response_velocities.svg",
            vec!["shock absorber, traditional", "HVRS damper", "tyre, HVRS"],
        ),
        (
            "power_vs_speed.svg",
            vec!["traditional: total", "HVRS (linear): total"],
        ),
        ("psd_accel.svg", vec!["traditional", "HVRS"]),
        ("psd_dyn_load.svg", vec!["traditional", "HVRS"]),
        ("psd_deflection.svg", vec!["traditional", "HVRS"]),
    ] {
        let (lines, _, texts) = inspect(&figs.join(file));
        // One polyline per series plus one per legend entry at least.
        assert!(lines >= legends.len(), "{file}: {lines} polylines");
        for l in legends {
            assert!(
                texts.iter().any(|t| t == l),
                "{file}: legend {l:?} missing in {texts:?}"
            );
        }
        assert!(
            texts
                .iter()
                .any(|t| t.contains("frequency (Hz)") || t.contains("speed (km/h)")),
            "{file}: axis label"
        );
    }
}

#[test]
fn pareto_front_figure() {
    let dir = tempfile::tempdir().unwrap();
    // studies/pareto.json with a coarser front: the figure's series and
    // labels are the same, at a tenth of the time.
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(repo().join("studies/pareto.json")).unwrap())
            .unwrap();
    v["front"] = serde_json::json!({"points": 25, "spacing": 0.04});
    let study = dir.path().join("pareto-coarse.json");
    std::fs::write(&study, v.to_string()).unwrap();
    plots(study.to_str().unwrap(), dir.path());
    let (_, markers, texts) = inspect(&dir.path().join("figs/front.svg"));
    assert!(markers >= 12, "{markers} markers");
    for l in [
        "front",
        "paper's design (infeasible)",
        "traditional reference (ξ 0.25)",
        "power_total (W)",
        "accel_rms (m/s^2)",
    ] {
        assert!(
            texts.iter().any(|t| t == l),
            "legend or label {l:?} missing in {texts:?}"
        );
    }
}

#[test]
fn the_plots_study_key_works_like_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let mut v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("studies/evaluate.json")).unwrap(),
    )
    .unwrap();
    v["plots"] = serde_json::json!("figures");
    std::fs::write(dir.path().join("s.json"), v.to_string()).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_optimize"))
        .args(["s.json", "--quiet"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (lines, _, _) = inspect(&dir.path().join("figures/response_accel.svg"));
    assert!(lines >= 3);
}

#[test]
fn three_objectives_draw_their_pairwise_projections() {
    let dir = tempfile::tempdir().unwrap();
    let mut v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("studies/three-objectives.json")).unwrap(),
    )
    .unwrap();
    v["front"] = serde_json::json!({"points": 15});
    v["verify"] = serde_json::Value::Bool(false);
    let study = dir.path().join("three.json");
    std::fs::write(&study, v.to_string()).unwrap();
    plots(study.to_str().unwrap(), dir.path());
    for (file, x, y) in [
        ("front-1-2.svg", "power_damper (W)", "accel_rms (m/s^2)"),
        ("front-1-3.svg", "power_damper (W)", "dyn_load_rms (1)"),
        ("front-2-3.svg", "accel_rms (m/s^2)", "dyn_load_rms (1)"),
    ] {
        let (_, markers, texts) = inspect(&dir.path().join("figs").join(file));
        assert!(markers >= 10, "{file}: {markers} markers");
        for l in [x, y, "front", "traditional reference (ξ 0.25)"] {
            assert!(texts.iter().any(|t| t == l), "{file}: {l:?} missing");
        }
    }
    assert!(!dir.path().join("figs/front.svg").exists());
}
