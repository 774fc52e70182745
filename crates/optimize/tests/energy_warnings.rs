//! A simulation whose energy balance does not close says so: in its row of
//! the result (`warnings`) and in the summary; one that closes says nothing.

use std::path::Path;
use std::process::Command;

fn run(dir: &Path, integrator: &str) -> (serde_json::Value, String) {
    let study = format!(
        r#"{{"kind": "simulate",
            "road": {{"class": "D", "speed_kmh": 60, "duration_s": 20, "warmup_s": 2}},
            "hvrs_element": {{"type": "gas_spring", "return_ratio": 0.1}},
            "integrator": {integrator},
            "designs": [{{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}}]}}"#
    );
    std::fs::write(dir.join("study.json"), study).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_optimize"))
        .args(["study.json", "--out", "result.json"])
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc = serde_json::from_str(&std::fs::read_to_string(dir.join("result.json")).unwrap());
    (
        doc.unwrap(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
    )
}

#[test]
fn a_balance_that_does_not_close_is_a_warning_in_the_row_and_the_summary() {
    let dir = std::env::temp_dir().join(format!("hvrs-energy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Tolerances far too loose: residuals of 1e-3 to 3e-2.
    let (doc, summary) = run(
        &dir,
        r#"{"method": "adaptive", "rtol": 1e-2, "atol": 1e-3, "dt_max_s": 1e-2}"#,
    );
    let row = &doc["results"][0];
    let warnings = row["warnings"].as_array().expect("the row's warnings");
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    for (w, config) in warnings.iter().zip(["traditional", "HVRS"]) {
        let w = w.as_str().unwrap();
        assert!(
            w.contains(config) && w.contains("energy balance does not close"),
            "{w}"
        );
        assert!(w.contains("tolerance 1e-5"), "{w}");
    }
    assert!(
        summary.contains("warning: row 0: the HVRS car: the energy balance does not close"),
        "{summary}"
    );
    assert!(summary.contains("in all 1 rows written"), "{summary}");
    // The default RK4 closes it to 3e-7: no warning anywhere.
    let (doc, summary) = run(&dir, r#"{"method": "rk4", "dt_s": 1e-4}"#);
    let row = &doc["results"][0];
    assert!(row.get("warnings").is_none(), "{row}");
    assert!(row["hvrs"]["energy_residual"].as_f64().unwrap().abs() < 1e-6);
    assert!(!summary.contains("warning"), "{summary}");
    std::fs::remove_dir_all(&dir).ok();
}
