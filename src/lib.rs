//! Test support for the workspace's top-level integration tests: shared
//! helpers only, no model code (that lives in `crates/suspension`).

use std::path::{Path, PathBuf};

/// The repository root (where the workspace `Cargo.toml` is).
pub fn repo_root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A path below the repository root.
pub fn repo_path(rel: &str) -> PathBuf {
    repo_root().join(rel)
}

/// Agreement "to the printed digits": the reproduction table's own rule
/// (ours rounded to the printed decimals equals the printed value).
pub use optimize::paper::matches_printed;

/// Panics with a readable message unless [`matches_printed`] holds.
#[track_caller]
pub fn assert_printed(what: &str, ours: f64, printed: &str) {
    assert!(
        matches_printed(ours, printed),
        "{what}: ours {ours} does not round to the printed {printed}"
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_digits() {
        assert!(matches_printed(2.02039, "2.0204"));
        assert!(!matches_printed(2.02034, "2.0204"));
        assert!(matches_printed(3744.04, "3744.0"));
        assert!(!matches_printed(3744.06, "3744.0"));
        assert!(matches_printed(1504.4, "1504"));
        assert!(!matches_printed(1504.6, "1504"));
    }
}
