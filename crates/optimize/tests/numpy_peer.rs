//! `evaluate` against an independent model: the batched numpy evaluator of
//! `peers/numpy/evaluate.py` (Cramer's rule on complex dynamic stiffness
//! matrices, rebuilt from docs/model.md, no shared code) on 300 random
//! designs, every metric of the three models, blend included. The two agree
//! to about 3e-14 (rounding in different formulations); the test allows 1e-12.
//!
//! Needs python3 with numpy; `.ci/run` installs numpy and sets
//! `HVRS_REQUIRE_NUMPY=1`, so CI cannot skip it. Elsewhere, without numpy, it
//! says so on stderr and passes.

use std::path::Path;
use std::process::Command;

#[test]
fn evaluate_matches_the_numpy_peer() {
    let has_numpy = Command::new("python3")
        .args(["-c", "import numpy"])
        .status()
        .is_ok_and(|s| s.success());
    if !has_numpy {
        assert!(
            std::env::var_os("HVRS_REQUIRE_NUMPY").is_none(),
            "HVRS_REQUIRE_NUMPY is set but python3 cannot import numpy"
        );
        eprintln!("skipped: python3 with numpy is not on this machine");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    // A deterministic spread of designs over the shipped studies' ranges.
    let mut s = 0x9e37_79b9_7f4a_7c15_u64;
    let mut u = |lo: f64, hi: f64| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        lo + (hi - lo) * (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let designs: Vec<serde_json::Value> = (0..300)
        .map(|_| {
            serde_json::json!({"delta": u(0.3, 6.0), "chi": u(0.5, 25.0),
                "varsigma": u(0.003, 0.06), "u_h": u(0.02, 0.6), "xi": u(0.1, 0.6)})
        })
        .collect();
    let study = dir.path().join("ev.json");
    std::fs::write(
        &study,
        serde_json::json!({"kind": "evaluate", "designs": designs}).to_string(),
    )
    .unwrap();
    let out = dir.path().join("out.json");
    let o = Command::new(env!("CARGO_BIN_EXE_optimize"))
        .args([
            study.to_str().unwrap(),
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let peer = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../peers/numpy/evaluate.py");
    let o = Command::new("python3")
        .args([
            peer.to_str().unwrap(),
            study.to_str().unwrap(),
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let largest: f64 = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("overall largest: "))
        .unwrap_or_else(|| panic!("no comparison in {text}"))
        .parse()
        .unwrap();
    assert!(largest < 1e-12, "{text}");
    // Every metric optimize defines was compared: a metric added to
    // `define_metrics!` must also be computed by the peer.
    let compared: Vec<&str> = text
        .lines()
        .filter(|l| l.contains("largest relative difference"))
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    let ours: Vec<&str> = suspension::Metric::ALL.iter().map(|m| m.name()).collect();
    assert_eq!(
        compared, ours,
        "the numpy peer must compare every metric (peers/numpy/evaluate.py, METRICS):\n{text}"
    );
}
