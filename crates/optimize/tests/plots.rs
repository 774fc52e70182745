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

/// The Okabe–Ito palette every line and plain marker is drawn in.
const OKABE_ITO: [&str; 8] = [
    "#000000", "#E69F00", "#56B4E9", "#009E73", "#F0E442", "#0072B2", "#D55E00", "#CC79A7",
];
/// The axes' colour (axis lines and tick marks, 1 px).
const AXIS: &str = "#3C3C3C";
/// Every metric identifier: none may appear in a figure (words instead).
const METRIC_NAMES: [&str; 11] = [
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
    "hvrs_stroke_rms",
];

/// A tick label's value: a decimal (`0.25`, `2500`) or a power of ten
/// (`10⁻⁴`, `2×10⁻⁴`, `-10³`).
fn tick_value(t: &str) -> Option<f64> {
    if let Ok(v) = t.parse::<f64>() {
        return Some(v);
    }
    let (m, power) = match t.split_once('×') {
        Some((m, p)) => (m.parse::<f64>().ok()?, p),
        None if t.starts_with('-') => (-1.0, &t[1..]),
        None => (1.0, t),
    };
    let e: String = power
        .strip_prefix("10")?
        .chars()
        .map(|c| match c {
            '⁻' => Some('-'),
            c => "⁰¹²³⁴⁵⁶⁷⁸⁹"
                .chars()
                .position(|d| d == c)
                .map(|d| (b'0' + d as u8) as char),
        })
        .collect::<Option<String>>()?;
    Some(m * 10f64.powi(e.parse().ok()?))
}

fn num(n: roxmltree::Node, a: &str) -> Option<f64> {
    n.attribute(a).and_then(|v| v.parse::<f64>().ok())
}

fn points(n: roxmltree::Node) -> Vec<(f64, f64)> {
    n.attribute("points")
        .unwrap_or("")
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect()
}

/// Report scale and style, in every figure: the canvas is at most 1000 px
/// wide and every text at least 1.8 % of its width (8 pt when the figure
/// is 16 cm wide); no metric identifier anywhere; axis titles end with a
/// unit; each axis's tick labels in one format; every line in the
/// Okabe–Ito palette and at least 1.5 px wide (the axes aside); plain
/// markers in the palette too (a colour bar's markers aside).
///
/// Parallel coordinates (`*-parallel.svg`) have no x or y axis: each of
/// their axes has its name under it and its two ends labelled in one format
/// (the plot module's unit tests hold those), and their lines take the
/// colour bar's colours or the light grey of designs that break a limit.
fn check_report_scale(path: &Path, doc: &roxmltree::Document) {
    let parallel = path
        .file_stem()
        .and_then(|s| s.to_str())
        .is_some_and(|s| s.ends_with("-parallel"));
    let root = doc.root_element();
    let width = num(root, "width").unwrap();
    assert!(width <= 1000.0, "{}: {width} px wide", path.display());
    let texts: Vec<roxmltree::Node> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .collect();
    for n in &texts {
        let t = n.text().unwrap_or("").trim();
        let size = num(*n, "font-size").unwrap();
        assert!(
            size >= 0.018 * width,
            "{}: {t:?} at {size} px, under 1.8 % of {width} px",
            path.display()
        );
        for m in METRIC_NAMES {
            assert!(
                !t.contains(m),
                "{}: identifier {m} in {t:?}",
                path.display()
            );
        }
    }
    // The y axis titles (turned upright; wrapped ones end with the unit).
    let upright: Vec<&str> = texts
        .iter()
        .filter(|n| n.attribute("transform").is_some())
        .map(|n| n.text().unwrap_or("").trim())
        .collect();
    if parallel {
        assert!(
            upright.is_empty(),
            "{}: parallel coordinates with a y axis title",
            path.display()
        );
    } else {
        assert!(!upright.is_empty(), "{}: no y axis title", path.display());
        assert!(
            upright.last().unwrap().ends_with(')'),
            "{}: y axis title {upright:?} without a unit",
            path.display()
        );
    }
    // Tick labels: numbers on one row (x) or one column (y, colour bar).
    let mut axes: std::collections::BTreeMap<String, Vec<&str>> = Default::default();
    for n in &texts {
        let t = n.text().unwrap_or("").trim();
        if parallel || tick_value(t).is_none() || n.attribute("transform").is_some() {
            continue;
        }
        let key = match n.attribute("text-anchor") {
            Some("middle") => format!("x {}", n.attribute("y").unwrap()),
            a => format!("{a:?} {}", n.attribute("x").unwrap()),
        };
        axes.entry(key).or_default().push(t);
    }
    for (axis, labels) in &axes {
        let nonzero: Vec<&&str> = labels.iter().filter(|t| **t != "0").collect();
        let sci = nonzero
            .iter()
            .filter(|t| {
                t.contains('e') || t.contains('⁰') || t.chars().any(|c| "¹²³⁴⁵⁶⁷⁸⁹⁻".contains(c))
            })
            .count();
        assert!(
            sci == 0 || sci == nonzero.len(),
            "{}: axis {axis} mixes formats: {labels:?}",
            path.display()
        );
        // Evenly spaced (a linear axis): the same number of decimals.
        let v: Vec<f64> = labels.iter().map(|t| tick_value(t).unwrap()).collect();
        let even = v.len() >= 3
            && v.windows(3)
                .all(|w| ((w[2] - w[1]) - (w[1] - w[0])).abs() <= 1e-9 * (w[1] - w[0]).abs());
        if even && sci == 0 {
            let decimals = |t: &str| t.split_once('.').map_or(0, |(_, d)| d.len());
            assert!(
                labels.iter().all(|t| decimals(t) == decimals(labels[0])),
                "{}: linear axis {axis} with unequal decimals: {labels:?}",
                path.display()
            );
        }
    }
    // A colour bar (a gradient of rectangles) colours its markers.
    let coloured = doc.descendants().filter(|n| n.has_tag_name("rect")).count() > 20;
    for n in doc.descendants().filter(|n| n.has_tag_name("polyline")) {
        let stroke = n.attribute("stroke").unwrap_or("");
        if stroke == AXIS {
            continue;
        }
        assert!(
            OKABE_ITO.contains(&stroke) || (parallel && (coloured || stroke == INFEASIBLE)),
            "{}: line colour {stroke} outside the palette",
            path.display()
        );
        let w = num(n, "stroke-width").unwrap_or(1.0);
        assert!(w >= 1.5, "{}: a {w} px line", path.display());
    }
    if !coloured {
        for n in doc.descendants().filter(|n| n.has_tag_name("circle")) {
            let c = match n.attribute("fill") {
                Some("none") | None => n.attribute("stroke").unwrap_or(""),
                Some(f) => f,
            };
            assert!(
                OKABE_ITO.contains(&c),
                "{}: marker colour {c} outside the palette",
                path.display()
            );
        }
    }
}

/// Where `entry` is among `texts`: one text, or consecutive ones (a
/// wrapped legend entry) joined by spaces; (first index, how many).
fn find(texts: &[String], entry: &str) -> Option<(usize, usize)> {
    (0..texts.len()).find_map(|k| {
        (1..=5).find_map(|m| {
            let end = k + m;
            (end <= texts.len() && texts[k..end].join(" ") == entry).then_some((k, m))
        })
    })
}

/// `entry` is among `texts`, whole or wrapped.
fn has(texts: &[String], entry: &str) -> bool {
    find(texts, entry).is_some()
}

/// The layout every figure keeps: texts inside the canvas; tick labels
/// numbers of at most 4 significant digits left of the legend panel (or as
/// many as their axis's step needs, where ticks less than a 4th digit apart
/// keep the step's digits: 3744.0, 3744.2, …, `plot/ticks.rs`); every
/// plotted line and marker left of the panel, every legend entry in it (so
/// no legend covers data), the panel as wide as its widest entry needs.
fn check_layout(path: &Path, doc: &roxmltree::Document, legends: &[&str]) {
    let root = doc.root_element();
    let (width, height) = (num(root, "width").unwrap(), num(root, "height").unwrap());
    let texts: Vec<roxmltree::Node> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .collect();
    let estimate = |n: &roxmltree::Node| {
        let t = n.text().unwrap_or("").trim();
        0.6 * num(*n, "font-size").unwrap_or(12.0) * t.chars().count() as f64
    };
    // The panel starts a sample strip (40 px) left of its entries.
    let strings: Vec<String> = texts
        .iter()
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    let entries: Vec<&roxmltree::Node> = legends
        .iter()
        .flat_map(|l| {
            let (k, m) = find(&strings, l)
                .unwrap_or_else(|| panic!("{}: legend {l:?} missing", path.display()));
            &texts[k..k + m]
        })
        .collect();
    let panel_left = entries
        .iter()
        .filter_map(|n| num(**n, "x"))
        .fold(width, f64::min)
        - 40.0;
    if !legends.is_empty() {
        let widest = entries.iter().map(|n| estimate(n)).fold(0.0, f64::max);
        assert!(
            width - panel_left <= 40.0 + widest + 200.0_f64.min(0.3 * width),
            "{}: a legend panel {} px wide for entries of {widest} px",
            path.display(),
            width - panel_left
        );
    }
    // Each axis's tick values (a row of x labels, a column of y labels),
    // and the digits its step needs.
    let axis_of = |n: &roxmltree::Node| match n.attribute("text-anchor") {
        Some("middle") => format!("x {}", n.attribute("y").unwrap_or("")),
        a => format!("{a:?} {}", n.attribute("x").unwrap_or("")),
    };
    let mut axes: std::collections::BTreeMap<String, Vec<f64>> = Default::default();
    for n in &texts {
        let t = n.text().unwrap_or("").trim();
        if let (Some(v), None) = (tick_value(t), n.attribute("transform")) {
            axes.entry(axis_of(n)).or_default().push(v);
        }
    }
    let step_digits = |key: &str, v: f64| -> usize {
        let mut vs = axes.get(key).cloned().unwrap_or_default();
        vs.sort_by(f64::total_cmp);
        let step = vs
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|g| *g > 0.0)
            .fold(f64::INFINITY, f64::min);
        if !step.is_finite() || v == 0.0 {
            return 0;
        }
        (v.abs().log10().floor() - (step * (1.0 + 1e-9)).log10().floor() + 1.0).max(0.0) as usize
    };
    for n in &texts {
        let t = n.text().unwrap_or("").trim();
        let (x, y) = (num(*n, "x").unwrap(), num(*n, "y").unwrap());
        let w = estimate(n);
        if n.attribute("transform").is_some() {
            // A y axis title, turned upright: its length runs along y.
            assert!(
                y - w / 2.0 >= 0.0 && y + w / 2.0 <= height && x >= 0.0,
                "{}: axis title {t:?} leaves the canvas",
                path.display()
            );
            continue;
        }
        let left = match n.attribute("text-anchor") {
            Some("end") => x - w,
            Some("middle") => x - w / 2.0,
            _ => x,
        };
        assert!(
            left >= 0.0 && left + w <= width + 1.0 && (0.0..=height).contains(&y),
            "{}: text {t:?} at ({x}, {y}) leaves the canvas",
            path.display()
        );
        if let (Some(v), true) = (tick_value(t), x < panel_left) {
            // Significant digits of the value (to 6, trailing zeros dropped).
            let shortest = format!("{v:.6e}");
            let mantissa = shortest.split('e').next().unwrap().replace(['-', '.'], "");
            let significant = mantissa.trim_end_matches('0').len();
            let allowed = 4.max(step_digits(&axis_of(n), v));
            assert!(significant <= allowed, "{}: tick {t:?}", path.display());
            assert!(v.is_finite());
            assert!(
                left + w <= panel_left,
                "{}: tick {t:?} in the legend panel",
                path.display()
            );
        }
    }
    if legends.is_empty() {
        return;
    }
    // Lines and markers: in the plot, or a legend entry's sample (in the
    // panel's sample strip, on the row of a legend text).
    let rows: Vec<f64> = texts
        .iter()
        .filter(|n| num(**n, "x").is_some_and(|x| x >= panel_left + 30.0))
        .filter_map(|n| num(*n, "y"))
        .collect();
    let placed = |x: f64, y: f64, what: &str| {
        let sample = (panel_left..=panel_left + 40.0).contains(&x)
            && rows.iter().any(|r| (y - (r + 8.0)).abs() <= 10.0);
        assert!(
            x < panel_left || sample,
            "{}: {what} at ({x}, {y}) outside the plot",
            path.display()
        );
    };
    for n in doc.descendants().filter(|n| n.has_tag_name("polyline")) {
        for (x, y) in points(n) {
            placed(x, y, "line point");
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
    check_report_scale(path, &doc);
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

/// The y axis titles of a figure, each joined from its wrapped lines (upright
/// texts at the same height).
fn y_titles(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let mut titles: Vec<(String, String)> = Vec::new();
    for n in doc
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.attribute("transform").is_some())
    {
        let (y, t) = (
            n.attribute("y").unwrap().to_string(),
            n.text().unwrap().trim(),
        );
        match titles.iter_mut().find(|(at, _)| *at == y) {
            Some((_, s)) => {
                s.push(' ');
                s.push_str(t);
            }
            None => titles.push((y, t.to_string())),
        }
    }
    titles.into_iter().map(|(_, t)| t).collect()
}

#[test]
fn evaluate_and_simulate_figures() {
    let dir = tempfile::tempdir().unwrap();
    plots("studies/evaluate.json", dir.path());
    plots("studies/time-domain.json", dir.path());
    let figs = dir.path().join("figs");
    for (file, legends, y) in [
        (
            "response_accel.svg",
            vec!["traditional", "HVRS, linear", "HVRS, P(H) blend (velocity)"],
            "sprung-mass acceleration / road velocity (1/s)",
        ),
        (
            "response_dyn_load.svg",
            vec!["traditional", "HVRS, linear"],
            "relative dynamic load Fd/G / road velocity (s/m)",
        ),
        (
            "response_deflection.svg",
            vec!["traditional", "HVRS, linear"],
            "suspension deflection / road velocity (s)",
        ),
        (
            "response_velocities.svg",
            vec![
                "shock absorber, traditional",
                "HVRS damper, HVRS (linear)",
                "tyre, HVRS (linear)",
            ],
            "damper velocity / road velocity (–)",
        ),
        (
            "power_vs_speed.svg",
            vec![
                "traditional: total",
                "traditional: tyre",
                "HVRS (linear): total",
                "HVRS, P(H) blend (velocity): total",
            ],
            "mean power (W)",
        ),
        (
            "psd_accel.svg",
            vec!["traditional", "HVRS, gas spring"],
            "PSD of sprung-mass acceleration ((m/s²)²/Hz)",
        ),
        (
            "psd_dyn_load.svg",
            vec!["traditional", "HVRS, gas spring"],
            "PSD of relative dynamic load Fd/G (1/Hz)",
        ),
        (
            "psd_deflection.svg",
            vec!["traditional", "HVRS, gas spring"],
            "PSD of suspension deflection (m²/Hz)",
        ),
    ] {
        let (lines, _, texts) = inspect_with(&figs.join(file), &legends);
        // One polyline per series plus one per legend entry at least.
        assert!(lines >= legends.len(), "{file}: {lines} polylines");
        for l in legends {
            assert!(has(&texts, l), "{file}: legend {l:?} missing in {texts:?}");
        }
        assert!(
            texts
                .iter()
                .any(|t| t.contains("frequency (Hz)") || t.contains("speed (km/h)")),
            "{file}: axis label"
        );
        let titles = y_titles(&figs.join(file));
        assert_eq!(titles.first().map(String::as_str), Some(y), "{file}");
    }
}

/// The responses are drawn on a log-spaced grid: on a log frequency axis
/// the curve's points are evenly spaced (about 600 of them), not crowded
/// at the top of the band as the study's linear grid is.
#[test]
fn responses_are_drawn_on_a_log_spaced_grid() {
    let dir = tempfile::tempdir().unwrap();
    plots("studies/evaluate.json", dir.path());
    let text = std::fs::read_to_string(dir.path().join("figs/response_accel.svg")).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let curve = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(points)
        .max_by_key(|p| p.len())
        .unwrap();
    assert!(curve.len() >= 500, "{} points", curve.len());
    // Points per tenth of the x extent: even (a linear grid on a log axis
    // puts 90 % of its points in the last third).
    let (x0, x1) = (curve[0].0, curve[curve.len() - 1].0);
    let first = curve.iter().filter(|p| p.0 < x0 + 0.1 * (x1 - x0)).count();
    let last = curve.iter().filter(|p| p.0 > x1 - 0.1 * (x1 - x0)).count();
    assert!(
        first * 2 > last && last * 2 > first,
        "{first} points in the first tenth, {last} in the last"
    );
}

/// `power_vs_speed`: the three totals within a percent of each other get a
/// lower plot of each total's difference from the traditional car's, where
/// the blend's curve stands apart from the zero line.
#[test]
fn power_vs_speed_shows_each_totals_difference() {
    let dir = tempfile::tempdir().unwrap();
    plots("studies/evaluate.json", dir.path());
    let path = dir.path().join("figs/power_vs_speed.svg");
    let titles = y_titles(&path);
    assert_eq!(
        titles,
        ["mean power (W)", "total − traditional total (W)"],
        "{titles:?}"
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    // The lower plot's middle: its upright title's y.
    let lower_mid: f64 = doc
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.attribute("transform").is_some())
        .filter_map(|n| num(n, "y"))
        .fold(0.0, f64::max);
    let panel_left = doc
        .descendants()
        .filter(|n| {
            n.has_tag_name("text") && n.text().is_some_and(|t| t.trim() == "traditional: total")
        })
        .filter_map(|n| num(n, "x"))
        .fold(f64::MAX, f64::min)
        - 40.0;
    let lower = |colour: &str| -> Vec<(f64, f64)> {
        doc.descendants()
            .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(colour))
            .flat_map(points)
            .filter(|(x, y)| *x < panel_left && (y - lower_mid).abs() < 120.0)
            .collect()
    };
    let (blend, zero) = (lower("#D55E00"), lower("#000000"));
    assert!(!blend.is_empty() && !zero.is_empty(), "no lower plot");
    let apart = blend
        .iter()
        .filter(|b| zero.iter().all(|z| (b.1 - z.1).abs() > 20.0))
        .count();
    assert!(apart > 0, "the blend's difference lies on the zero line");
}

/// Every figure of every shipped study, at report scale (checked in
/// `inspect`: text size, words on the axes, one tick format per axis, the
/// palette, line widths); searches on coarser fronts, unverified.
#[test]
fn every_shipped_figure_is_at_report_scale() {
    let dir = tempfile::tempdir().unwrap();
    let mut figures = 0;
    for entry in std::fs::read_dir(repo().join("studies")).unwrap() {
        let study = entry.unwrap().path();
        let stem = study.file_stem().unwrap().to_str().unwrap().to_string();
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&study).unwrap()).unwrap();
        if v["kind"] == "pareto" {
            v["front"] = serde_json::json!({"points": 12});
            v["verify"] = serde_json::Value::Bool(false);
        }
        let copy = dir.path().join(format!("{stem}.json"));
        std::fs::write(&copy, v.to_string()).unwrap();
        let out = dir.path().join(&stem);
        std::fs::create_dir(&out).unwrap();
        plots(copy.to_str().unwrap(), &out);
        let Ok(files) = std::fs::read_dir(out.join("figs")) else {
            continue;
        };
        for f in files {
            let f = f.unwrap().path();
            inspect(&f);
            figures += 1;
        }
    }
    assert!(figures >= 20, "{figures} figures");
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
        // Which limits the paper's design breaks, in which models.
        "paper's design, breaks RMS dynamic load and RMS deflection in the P(H)-blended model and the linear model",
        "traditional reference (ξ\u{a0}0.25)",
    ];
    let path = dir.path().join("figs/front.svg");
    let (_, markers, texts) = inspect_with(&path, &legends);
    assert!(markers >= 12, "{markers} markers");
    // The figure names the problem, the road, the model and the limits
    // with their units.
    for note in [
        "road: ISO 8608 class D, 60 km/h",
        "limit: suspension deflection, RMS ≤ 1.05 × the traditional reference (0.02203\u{a0}m)",
        "paper's design over its limits: RMS dynamic load by",
    ] {
        assert!(
            texts.iter().any(|t| t.starts_with(note)),
            "{note:?} missing in {texts:?}"
        );
    }
    let all = texts.join(" ");
    assert!(
        all.contains("Pareto front, the paper's problem held physically"),
        "title: {all}"
    );
    let x: Vec<&String> = texts.iter().filter(|t| t.contains("(W)")).collect();
    assert!(
        has(&texts, "suspension power, P(H)-blended (W)"),
        "x axis label in {x:?}"
    );
    assert_eq!(
        y_titles(&path),
        ["sprung-mass acceleration, RMS, P(H)-blended (m/s²)"]
    );
}

/// The paper's method names itself, and the paper's design breaks the
/// limits in the linear model (which the method does not hold).
#[test]
fn paper_method_front_names_its_problem() {
    let dir = tempfile::tempdir().unwrap();
    let mut v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("studies/paper-method.json")).unwrap(),
    )
    .unwrap();
    v["front"] = serde_json::json!({"points": 12});
    v["verify"] = serde_json::Value::Bool(false);
    let study = dir.path().join("method.json");
    std::fs::write(&study, v.to_string()).unwrap();
    plots(study.to_str().unwrap(), dir.path());
    let (_, _, texts) = inspect(&dir.path().join("figs/front.svg"));
    let all = texts.join(" ");
    assert!(all.contains("Pareto front, the paper's method"), "{all}");
    assert!(all.contains("in the linear model"), "{all}");
    // Its parallel coordinates: the designs that fail physically light
    // grey, the others coloured, one line each.
    let result: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("result.json")).unwrap())
            .unwrap();
    let front = result["front"].as_array().unwrap();
    let failing = front
        .iter()
        .filter(|p| p["verdict"]["linear"]["feasible"] == false)
        .count();
    assert!(failing > 0, "no design fails physically");
    let mut legends = vec!["a design that fails physically"];
    if failing < front.len() {
        legends.push("a design of the front");
    }
    let path = dir.path().join("figs/front-parallel.svg");
    let (_, _, texts) = inspect_with(&path, &legends);
    let lines = polylines(&path);
    let across: Vec<&String> = lines
        .iter()
        .filter(|(_, p)| p.len() == 7)
        .map(|(c, _)| c)
        .collect();
    assert_eq!(across.len(), front.len());
    assert_eq!(across.iter().filter(|c| **c == INFEASIBLE).count(), failing);
    let all = texts.join(" ");
    assert!(
        all.contains(&format!(
            "{failing} of the front's {} designs fail physically",
            front.len()
        )),
        "{all}"
    );
}

/// A robust front with a mean over its scenarios: the axes say "mean", and
/// each scenario's line breaks where the front jumps (one piece more than
/// the front's discontinuities, no line drawn across a gap).
#[test]
fn robust_front_says_mean_and_breaks_lines_at_jumps() {
    let dir = tempfile::tempdir().unwrap();
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(repo().join("studies/pareto.json")).unwrap())
            .unwrap();
    v["scenarios"] =
        serde_json::json!([{"name": "nominal"}, {"name": "laden", "vehicle": {"ms": 3000}}]);
    v["aggregate"] = serde_json::json!("mean");
    v["verify"] = serde_json::Value::Bool(false);
    let study = dir.path().join("robust-mean.json");
    std::fs::write(&study, v.to_string()).unwrap();
    plots(study.to_str().unwrap(), dir.path());
    let path = dir.path().join("figs/front.svg");
    let (_, _, texts) = inspect_with(&path, &["nominal", "laden"]);
    assert_eq!(
        y_titles(&path),
        ["sprung-mass acceleration, RMS, P(H)-blended, mean of 2 scenarios or each one (m/s²)"]
    );
    assert!(
        has(
            &texts,
            "suspension power, P(H)-blended, mean of 2 scenarios or each one (W)"
        ),
        "{texts:?}"
    );
    let result: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("result.json")).unwrap())
            .unwrap();
    let jumps = result["spacing"]["discontinuities"]
        .as_array()
        .unwrap()
        .len();
    assert!(jumps >= 1, "the front has no discontinuity to break at");
    let text = std::fs::read_to_string(&path).unwrap();
    // The first scenario's pieces, and its legend sample.
    let pieces = text.matches("stroke=\"#56B4E9\"").count();
    assert_eq!(pieces, jumps + 1 + 1, "{jumps} discontinuities");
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
    let power = "shock-absorber power (W)";
    let accel = "sprung-mass acceleration, RMS (m/s²)";
    let load = "relative dynamic tyre load Fd/G, RMS (–)";
    for (file, x, y, colour) in [
        ("front-1-2.svg", power, accel, load),
        ("front-1-3.svg", power, load, accel),
        ("front-2-3.svg", accel, load, power),
    ] {
        let path = dir.path().join("figs").join(file);
        let (_, markers, texts) = inspect(&path);
        assert!(markers >= 10, "{file}: {markers} markers");
        for l in [
            x,
            colour,
            "front, holds physically",
            "traditional reference (ξ\u{a0}0.25)",
        ] {
            assert!(has(&texts, l), "{file}: {l:?} missing in {texts:?}");
        }
        assert_eq!(y_titles(&path), [y], "{file}");
        // The third objective as colour: a colour bar (a gradient of
        // rectangles) and markers in many colours.
        let text = std::fs::read_to_string(&path).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        let bar: std::collections::BTreeSet<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("rect"))
            .filter_map(|n| n.attribute("fill"))
            .collect();
        assert!(
            bar.len() >= 20,
            "{file}: no colour bar ({} fills)",
            bar.len()
        );
        let fills: std::collections::BTreeSet<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("circle"))
            .filter_map(|n| n.attribute("fill"))
            .collect();
        assert!(
            fills.len() >= 5,
            "{file}: markers in {} colours",
            fills.len()
        );
    }
    assert!(!dir.path().join("figs/front.svg").exists());
}

/// The polylines of a figure by stroke colour: (colour, points).
fn polylines(path: &Path) -> Vec<(String, Vec<(f64, f64)>)> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| (n.attribute("stroke").unwrap_or("").to_string(), points(n)))
        .collect()
}

/// The light grey of designs that break a limit.
const INFEASIBLE: &str = "#BBBBBB";

/// A front's design variables along it (`front-variables.svg`): each free
/// variable a line in its own colour between the bounds, named with its
/// range; its parallel coordinates (`front-parallel.svg`): an axis per
/// free variable and objective, a line per design of the front.
#[test]
fn a_front_draws_its_variables_and_parallel_coordinates() {
    let dir = tempfile::tempdir().unwrap();
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(repo().join("studies/pareto.json")).unwrap())
            .unwrap();
    v["front"] = serde_json::json!({"points": 25, "spacing": 0.04});
    v["verify"] = serde_json::Value::Bool(false);
    let study = dir.path().join("pareto-coarse.json");
    std::fs::write(&study, v.to_string()).unwrap();
    plots(study.to_str().unwrap(), dir.path());
    let result: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("result.json")).unwrap())
            .unwrap();
    let n = result["front"].as_array().unwrap().len();
    assert!(n >= 10, "{n} front points");
    let jumps = result["spacing"]["discontinuities"]
        .as_array()
        .unwrap()
        .len();
    let variables = [
        ("δ (0.3 to 5)", "#0072B2"),
        ("χ (0.5 to 20)", "#E69F00"),
        ("ς (0.002 to 0.05)", "#009E73"),
        ("u_h (0.02 to 0.5)", "#CC79A7"),
        ("ξ (0.1 to 0.6)", "#D55E00"),
    ];
    let mut legends = vec!["bounds: 0 lower, 1 upper"];
    legends.extend(variables.iter().map(|v| v.0));
    let path = dir.path().join("figs/front-variables.svg");
    let (_, _, texts) = inspect_with(&path, &legends);
    assert!(
        texts
            .join(" ")
            .contains("Design variables along the Pareto front"),
        "{texts:?}"
    );
    assert!(
        has(&texts, "suspension power, P(H)-blended (W)"),
        "{texts:?}"
    );
    assert_eq!(
        y_titles(&path),
        ["design variable, normalised: 0 at its lower bound, 1 at its upper (–)"]
    );
    // The bounds: two dashed lines (dashes 10 px long, in the axes' grey)
    // at two heights; every variable's points between them, left of the
    // legend panel; a solid line in as many pieces as the front has
    // stretches between its jumps.
    let lines = polylines(&path);
    let mut dashes: std::collections::BTreeMap<i64, Vec<f64>> = Default::default();
    for (c, p) in &lines {
        if c == "#3C3C3C" && p.len() == 2 && p[0].1 == p[1].1 && (p[1].0 - p[0].0).abs() <= 12.0 {
            dashes
                .entry(p[0].1 as i64)
                .or_default()
                .push(p[0].0.max(p[1].0));
        }
    }
    dashes.retain(|_, xs| xs.len() >= 5);
    assert_eq!(dashes.len(), 2, "bounds at {:?}", dashes.keys());
    let right = dashes.values().flatten().fold(f64::MIN, |a, b| a.max(*b));
    let (top, bottom) = (
        *dashes.keys().next().unwrap() as f64,
        *dashes.keys().last().unwrap() as f64,
    );
    for (name, colour) in variables {
        let pieces: Vec<&Vec<(f64, f64)>> = lines
            .iter()
            .filter(|(c, p)| c == colour && p.iter().all(|q| q.0 <= right + 1.0))
            .map(|(_, p)| p)
            .collect();
        assert!(!pieces.is_empty(), "{name}: no line in {colour}");
        for (_, y) in pieces.iter().flat_map(|p| p.iter()) {
            assert!(
                *y >= top - 1.0 && *y <= bottom + 1.0,
                "{name}: a point at {y} outside the bounds {top}–{bottom}"
            );
        }
        if !matches!(colour, "#009E73" | "#CC79A7") {
            // Solid lines: a point per design, one piece per stretch.
            let points: usize = pieces.iter().map(|p| p.len()).sum();
            assert_eq!(points, n, "{name}: {points} points for {n} designs");
            assert_eq!(pieces.len(), jumps + 1, "{name}: {} pieces", pieces.len());
        }
    }
    // Parallel coordinates: an axis per free variable and objective (its
    // line and two end ticks, in the axes' grey), named under it; a
    // coloured line per design across all seven; a colour bar.
    let path = dir.path().join("figs/front-parallel.svg");
    let (_, _, texts) = inspect_with(&path, &["a design of the front"]);
    for name in ["δ", "χ", "ς", "u_h", "ξ"] {
        assert!(texts.iter().any(|t| t == name), "axis {name} in {texts:?}");
    }
    assert!(has(&texts, "suspension power (W)"), "{texts:?}");
    assert!(has(&texts, "RMS acceleration (m/s²)"), "{texts:?}");
    let lines = polylines(&path);
    let axes = lines
        .iter()
        .filter(|(c, p)| c == "#3C3C3C" && p.len() == 2 && p[0].0 == p[1].0)
        .count();
    assert_eq!(axes, 7, "{axes} axes");
    let designs: Vec<&Vec<(f64, f64)>> = lines
        .iter()
        .filter(|(c, p)| c != "#3C3C3C" && p.len() == 7)
        .map(|(_, p)| p)
        .collect();
    assert_eq!(designs.len(), n, "a line per design of the front");
    let colours: std::collections::BTreeSet<&str> = lines
        .iter()
        .filter(|(_, p)| p.len() == 7)
        .map(|(c, _)| c.as_str())
        .collect();
    assert!(colours.len() >= 5, "lines in {} colours", colours.len());
    assert!(!colours.contains(INFEASIBLE));
}

/// A front on a model without the blend: u_h is inert, not drawn and named
/// in a note with why.
#[test]
fn a_fronts_variables_name_the_inert_ones() {
    let dir = tempfile::tempdir().unwrap();
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(repo().join("studies/pareto.json")).unwrap())
            .unwrap();
    v["model"] = serde_json::json!({"blend": "none"});
    v["front"] = serde_json::json!({"points": 12});
    v["verify"] = serde_json::Value::Bool(false);
    let study = dir.path().join("linear.json");
    std::fs::write(&study, v.to_string()).unwrap();
    plots(study.to_str().unwrap(), dir.path());
    for file in ["front-variables.svg", "front-parallel.svg"] {
        let (_, _, texts) = inspect(&dir.path().join("figs").join(file));
        let all = texts.join(" ");
        assert!(
            all.contains("inert, not drawn: u_h\u{a0}0.26 (u_h enters only the paper's P(H) blend"),
            "{file}: {all}"
        );
        assert!(
            !texts.iter().any(|t| t == "u_h" || t.starts_with("u_h (")),
            "{file}"
        );
    }
}

/// A sweep in parallel coordinates (`sweep-parallel.svg`): an axis per
/// variable and minimised metric, a coloured line per feasible design and
/// a grey one per infeasible one; a large sample drawn one in every k.
#[test]
fn a_sweep_draws_its_designs_in_parallel_coordinates() {
    let dir = tempfile::tempdir().unwrap();
    for (samples, stride) in [(200, 1), (2500, 3)] {
        let text = format!(
            r#"{{"kind": "sweep",
              "variables": {{"delta": [0.3, 5], "chi": [0.5, 20], "varsigma": [0.002, 0.05], "u_h": [0.02, 0.5], "xi": [0.1, 0.6]}},
              "constraints": [{{"metric": "dyn_load_rms", "max": 1.05, "relative_to": "traditional_reference"}}],
              "metrics": ["power_total", "power_hvrs", "accel_rms", "dyn_load_rms"],
              "sweep": {{"samples": {samples}}}, "seed": 2}}"#
        );
        let run = dir.path().join(format!("s{samples}"));
        std::fs::create_dir(&run).unwrap();
        let study = run.join("sweep.json");
        std::fs::write(&study, text).unwrap();
        plots(study.to_str().unwrap(), &run);
        let result: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(run.join("result.json")).unwrap())
                .unwrap();
        let designs = result["designs"].as_array().unwrap();
        let kept: Vec<&serde_json::Value> = designs.iter().step_by(stride).collect();
        let feasible = kept.iter().filter(|d| d["feasible"] == true).count();
        assert!(
            feasible > 0 && feasible < kept.len(),
            "{feasible} of {}",
            kept.len()
        );
        let path = run.join("figs/sweep-parallel.svg");
        let (_, _, texts) =
            inspect_with(&path, &["a feasible design", "a design breaking a limit"]);
        // Five variables and the three minimised metrics reported.
        for name in ["δ", "χ", "ς", "u_h", "ξ"] {
            assert!(texts.iter().any(|t| t == name), "axis {name}");
        }
        for name in [
            "suspension power (W)",
            "RMS acceleration (m/s²)",
            "RMS dynamic load (–)",
        ] {
            assert!(has(&texts, name), "{name} in {texts:?}");
        }
        let lines = polylines(&path);
        let axes = lines
            .iter()
            .filter(|(c, p)| c == "#3C3C3C" && p.len() == 2 && p[0].0 == p[1].0)
            .count();
        assert_eq!(axes, 8);
        let across: Vec<&String> = lines
            .iter()
            .filter(|(_, p)| p.len() == 8)
            .map(|(c, _)| c)
            .collect();
        let grey = across.iter().filter(|c| **c == INFEASIBLE).count();
        assert_eq!(across.len(), kept.len(), "a line per design drawn");
        assert_eq!(grey, kept.len() - feasible, "grey: the infeasible ones");
        let all = texts.join(" ");
        let said = if stride > 1 {
            format!(
                "{} of the {samples} designs drawn (one in every {stride})",
                kept.len()
            )
        } else {
            format!("all {samples} designs drawn")
        };
        assert!(all.contains(&said), "{said:?} in {all}");
    }
}
