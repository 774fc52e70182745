//! The reproduction table: the committed docs/reproduction.md is current, and
//! the statuses say what the paper's numbers are.

use hvrs_explorer::repo_path;
use optimize::paper::{Status, reproduce};

#[test]
fn committed_reproduction_page_is_current() {
    let table = reproduce().unwrap();
    let committed = std::fs::read_to_string(repo_path("docs/reproduction.md")).unwrap();
    assert!(
        committed == table.markdown(),
        "docs/reproduction.md is stale: run `just repro` and commit the result"
    );
}

#[test]
fn statuses() {
    let table = reproduce().unwrap();
    let status = |q: &str| {
        table
            .rows
            .iter()
            .find(|r| r.quantity == q)
            .unwrap_or_else(|| panic!("no row {q}"))
            .status
    };
    for q in [
        "mean |zs''/zr'|, without HVRS",
        "mean |(Fd/G)/zr'|, without HVRS",
        "mean |sd/zr'|, without HVRS",
        "fu0 = √((ks+ku)/mu)/2π",
    ] {
        assert_eq!(status(q), Status::Reproduced, "{q}");
    }
    for q in [
        "mean |zs''/zr'|, with HVRS",
        "suspension power without HVRS, 60 km/h",
        "change, 60 km/h",
        "turning frequency root 1, ξ 0.2 vs 0.6, ε fixed",
        "M, first peak of |sd/zr'| at ξ = 0.25",
    ] {
        assert_eq!(status(q), Status::NotReproduced, "{q}");
    }
    assert!(
        table.rows.iter().all(|r| !r.reason.is_empty()),
        "every row has a reason"
    );
}
