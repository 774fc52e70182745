//! A metric is defined once, by its line in `define_metrics!`
//! (`crates/suspension/src/metrics.rs`); what must be written beside it by
//! hand is checked here against that registry, so adding a metric fails here
//! until it is done: its row in `docs/study-format.md`'s metric table, and its
//! computation in the independent numpy peer (`peers/numpy/evaluate.py`),
//! which `numpy_peer.rs` then compares.

use std::path::Path;
use suspension::Metric;

fn repo_file(path: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The unit as the docs print it.
fn printed(unit: &str) -> String {
    match unit {
        "1" => "–".to_string(),
        u => u.replace("^2", "²"),
    }
}

#[test]
fn the_metric_table_in_the_study_format_lists_every_metric_with_its_unit() {
    let text = repo_file("docs/study-format.md");
    let start = text
        .find("| name | unit | meaning |")
        .expect("the metric table in docs/study-format.md");
    let rows: Vec<(String, String)> = text[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            (cells[1].trim_matches('`').to_string(), cells[2].to_string())
        })
        .collect();
    let ours: Vec<(String, String)> = Metric::ALL
        .iter()
        .map(|m| (m.name().to_string(), printed(m.unit())))
        .collect();
    assert_eq!(rows, ours, "docs/study-format.md's metric table, in order");
}

#[test]
fn the_numpy_peer_computes_every_metric() {
    let text = repo_file("peers/numpy/evaluate.py");
    let start = text.find("METRICS = [").expect("METRICS in the peer") + "METRICS = [".len();
    let end = start + text[start..].find(']').expect("the list's end");
    let listed: Vec<&str> = text[start..end]
        .split(',')
        .map(|n| n.trim().trim_matches('"'))
        .filter(|n| !n.is_empty())
        .collect();
    let ours: Vec<&str> = Metric::ALL.iter().map(|m| m.name()).collect();
    assert_eq!(
        listed, ours,
        "peers/numpy/evaluate.py's METRICS (each computed in its `evaluate`)"
    );
}

/// Every metric asked alone of a kind that takes `"metrics"` is computed:
/// a value, never the null of a sum the evaluator was not asked for (a
/// sweep once left `accel_wk_rms` null unless a constraint used it).
#[test]
fn every_metric_asked_alone_is_computed_by_every_kind_that_takes_metrics() {
    use optimize::kinds::parse;
    use optimize::{RunOptions, run};
    let path = Path::new("test.json");
    for m in Metric::ALL {
        for (kind, rows, extra) in [
            ("sweep", "designs", r#""sweep": {"samples": 2}"#),
            (
                "evaluate",
                "results",
                r#""designs": [{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}]"#,
            ),
        ] {
            let text = format!(
                r#"{{"kind": "{kind}", "metrics": ["{}"], {extra}}}"#,
                m.name()
            );
            let study = parse(&text, path).unwrap_or_else(|e| panic!("{text}: {e}"));
            let quiet = RunOptions {
                quiet: true,
                ..RunOptions::default()
            };
            let out = run(study.as_ref(), &text, path, quiet).unwrap().json();
            let row = &out[rows][0];
            let value = row["metrics"][m.name()]
                .as_f64()
                .or_else(|| row["hvrs"][m.name()].as_f64());
            assert!(
                value.is_some_and(f64::is_finite),
                "{kind}, metrics [{}]: {row}",
                m.name()
            );
        }
    }
}
