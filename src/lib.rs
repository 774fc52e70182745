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

/// Checks that `ours`, rounded to the number of decimals of `printed`, equals
/// `printed` (e.g. `"2.0204"` holds 4 decimals): agreement "to the printed
/// digits", no looser.
pub fn matches_printed(ours: f64, printed: &str) -> bool {
    let decimals = printed.split_once('.').map_or(0, |(_, d)| d.len());
    let value: f64 = printed.parse().expect("printed value parses");
    let unit = 10f64.powi(-(decimals as i32));
    // Half a unit of the last printed digit, with a hair of float slack for the
    // decimal representation itself.
    (ours - value).abs() <= 0.5 * unit * (1.0 + 1e-9)
}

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
