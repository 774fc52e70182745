//! One Pareto front end to end: studies/pareto.json without verification
//! (exploration, ends, ε-constraint SQP, continuation, front), beside its
//! exploration stage alone (the same 16 384 Sobol designs as a sweep), the
//! baseline measured in the same run.
//!
//! `cargo bench -p optimize --bench front` (or `just bench`).

use divan::Bencher;
use optimize::kinds::parse;
use optimize::{RunOptions, run};
use serde_json::{Value, json};
use std::path::Path;

fn main() {
    divan::main();
}

fn study() -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies/pareto.json");
    let text = std::fs::read_to_string(path).expect("studies/pareto.json");
    let mut v: Value = serde_json::from_str(&text).expect("JSON");
    v["verify"] = json!(false);
    v
}

fn go(text: &str) -> Value {
    let path = Path::new("pareto.json");
    let s = parse(text, path).expect("study parses");
    run(
        s.as_ref(),
        text,
        path,
        RunOptions {
            quiet: true,
            ..RunOptions::default()
        },
    )
    .expect("runs")
    .json()
}

/// The whole front without verification.
#[divan::bench(sample_count = 5)]
fn pareto_front(b: Bencher) {
    let text = study().to_string();
    b.bench(|| go(&text));
}

/// Exploration alone: the 16 384 Sobol designs evaluated as a sweep.
#[divan::bench(sample_count = 5)]
fn exploration_only(b: Bencher) {
    let mut v = study();
    v["kind"] = json!("sweep");
    v["sweep"] = json!({"method": "sobol", "samples": 16384});
    if let Some(map) = v.as_object_mut() {
        map.remove("objectives");
        map.remove("verify");
    }
    let text = v.to_string();
    b.bench(|| go(&text));
}
