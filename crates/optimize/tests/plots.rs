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

/// The canvas (px) and the left edge of the legend panel.
const WIDTH: f64 = 980.0;
const HEIGHT: f64 = 500.0;
const PANEL_LEFT: f64 = 710.0;

/// The layout every figure keeps: tick labels are numbers of at most 4
/// significant digits, inside the canvas and left of the legend panel;
/// every plotted line and marker lies left of the panel, every legend entry
/// in it (so no legend covers data).
fn check_layout(path: &Path, doc: &roxmltree::Document, legends: &[&str]) {
    let num = |n: roxmltree::Node, a: &str| n.attribute(a).and_then(|v| v.parse::<f64>().ok());
    for n in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let t = n.text().unwrap_or("").trim();
        let (x, y) = (num(n, "x").unwrap(), num(n, "y").unwrap());
        let size = num(n, "font-size").unwrap_or(12.0);
        let width = 0.6 * size * t.chars().count() as f64;
        if n.attribute("transform").is_some() {
            // The y axis title, turned upright: its length runs along y.
            assert!(
                y - width / 2.0 >= 0.0 && y + width / 2.0 <= HEIGHT && x >= 0.0,
                "{}: axis title {t:?} leaves the canvas",
                path.display()
            );
            continue;
        }
        let left = match n.attribute("text-anchor") {
            Some("end") => x - width,
            Some("middle") => x - width / 2.0,
            _ => x,
        };
        assert!(
            left >= 0.0 && left + width <= WIDTH + 1.0 && (0.0..=HEIGHT).contains(&y),
            "{}: text {t:?} at ({x}, {y}) leaves the canvas",
            path.display()
        );
        if let (Ok(v), true) = (t.parse::<f64>(), x < PANEL_LEFT) {
            let mantissa = t.split('e').next().unwrap().replace(['-', '.'], "");
            let significant = mantissa.trim_start_matches('0').trim_end_matches('0').len();
            assert!(significant <= 4, "{}: tick {t:?}", path.display());
            assert!(v.is_finite());
            assert!(
                left + width <= PANEL_LEFT,
                "{}: tick {t:?} in the legend panel",
                path.display()
            );
        }
        if legends.contains(&t) {
            assert!(
                x >= PANEL_LEFT,
                "{}: legend {t:?} at x = {x} over the plot",
                path.display()
            );
        }
    }
    // Lines and markers: in the plot, or a legend entry's sample (in the
    // panel's sample strip, on the row of a legend text).
    let rows: Vec<f64> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text") && num(*n, "x").is_some_and(|x| x >= PANEL_LEFT + 30.0))
        .filter_map(|n| num(n, "y"))
        .collect();
    let placed = |x: f64, y: f64, what: &str| {
        let sample = (PANEL_LEFT..=PANEL_LEFT + 40.0).contains(&x)
            && rows.iter().any(|r| (y - (r + 7.0)).abs() <= 9.0);
        assert!(
            x < PANEL_LEFT || sample,
            "{}: {what} at ({x}, {y}) outside the plot",
            path.display()
        );
    };
    for n in doc.descendants().filter(|n| n.has_tag_name("polyline")) {
        for p in n.attribute("points").unwrap_or("").split_whitespace() {
            let (x, y) = p.split_once(',').unwrap();
            placed(x.parse().unwrap(), y.parse().unwrap(), "line point");
        }
    }
    for n in doc.descendants().filter(|n| n.has_tag_name("circle")) {
        placed(num(n, "cx").unwrap(), num(n, "cy").unwrap(), "marker");
    }
}

/// The SVG parses as XML; returns (number of line/marker series drawn, texts).
fn inspect(path: &Path) -> (usize, usize, Vec<String>) {
    inspect_with(path, &[])
}

/// As [`inspect`], checking the layout with these legend entries.
fn inspect_with(path: &Path, legends: &[&str]) -> (usize, usize, Vec<String>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{}: not XML: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    check_layout(path, &doc, legends);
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
            vec!["traditional", "HVRS, linear", "HVRS, P(H) blend (velocity)"],
        ),
        ("response_dyn_load.svg", vec!["traditional", "HVRS, linear"]),
        (
            "response_deflection.svg",
            vec!["traditional", "HVRS, linear"],
        ),
        (
            "response_velocities.svg",
            vec![
                "shock absorber, traditional",
                "HVRS damper, HVRS (linear)",
                "tyre, HVRS (linear)",
            ],
        ),
        (
            "power_vs_speed.svg",
            vec![
                "traditional: total",
                "traditional: tyre",
                "HVRS (linear): total",
            ],
        ),
        ("psd_accel.svg", vec!["traditional", "HVRS, gas spring"]),
        ("psd_dyn_load.svg", vec!["traditional", "HVRS, gas spring"]),
        (
            "psd_deflection.svg",
            vec!["traditional", "HVRS, gas spring"],
        ),
    ] {
        let (lines, _, texts) = inspect_with(&figs.join(file), &legends);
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
    let legends = [
        "front, holds physically",
        "paper's design (infeasible)",
        "traditional reference (ξ 0.25)",
    ];
    let (_, markers, texts) = inspect_with(&dir.path().join("figs/front.svg"), &legends);
    assert!(markers >= 12, "{markers} markers");
    // The figure names the study: road, model, constraints.
    for note in [
        "road: ISO 8608 class D, 60 km/h",
        "dyn_load_rms ≤ 1.05 × the traditional",
    ] {
        assert!(
            texts.iter().any(|t| t.starts_with(note)),
            "{note:?} missing in {texts:?}"
        );
    }
    for l in legends
        .into_iter()
        .chain(["power_total (W)", "accel_rms (m/s^2)"])
    {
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
        for l in [
            x,
            y,
            "front, holds physically",
            "traditional reference (ξ 0.25)",
        ] {
            assert!(texts.iter().any(|t| t == l), "{file}: {l:?} missing");
        }
    }
    assert!(!dir.path().join("figs/front.svg").exists());
}
