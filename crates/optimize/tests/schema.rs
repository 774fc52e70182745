//! `optimize schema`: the JSON Schema accepts every shipped study and
//! rejects what the parser rejects for its shape (unknown keys, wrong kinds).

use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn validator() -> jsonschema::Validator {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_optimize"))
        .arg("schema")
        .output()
        .unwrap();
    assert!(o.status.success());
    let schema: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    jsonschema::validator_for(&schema).unwrap()
}

#[test]
fn every_shipped_study_is_valid() {
    let v = validator();
    let mut n = 0;
    for entry in std::fs::read_dir(repo().join("studies")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("json") {
            continue;
        }
        let study: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let errors: Vec<String> = v.iter_errors(&study).map(|e| e.to_string()).collect();
        assert!(errors.is_empty(), "{}: {errors:?}", path.display());
        n += 1;
    }
    assert!(n >= 6, "{n} studies");
}

#[test]
fn shape_errors_are_invalid() {
    let v = validator();
    for bad in [
        serde_json::json!({"kind": "evaluat", "designs": []}),
        serde_json::json!({"kind": "evaluate", "designs": [], "designz": []}),
        serde_json::json!({"kind": "evaluate", "road": {"clas": "D"}, "designs": []}),
        serde_json::json!({"kind": "simulate", "hvrs_element": {"type": "air"}, "designs": []}),
        serde_json::json!({"kind": "pareto", "variables": {"delta": "1"}}),
        serde_json::json!([]),
    ] {
        assert!(!v.is_valid(&bad), "{bad} should be invalid");
    }
}
