//! The paper's Eq. 8 turning frequencies with Table 1 (NOTES section 4).

use hvrs_explorer::assert_printed;
use suspension::turning::{TyreDamping, turning_frequencies};
use suspension::{Design, Vehicle};

#[test]
fn three_roots_with_epsilon_fixed() {
    let v = Vehicle::paper();
    let eps = v.cu() / Design::paper().physical(&v).cs;
    let roots = turning_frequencies(
        &v,
        0.2,
        0.6,
        TyreDamping::RatioFixed(eps),
        (0.1, 100.0),
        4000,
    )
    .unwrap();
    assert_eq!(roots.len(), 3, "{roots:?}");
    assert_printed("first root", roots[0], "1.675");
    assert_printed("second root", roots[1], "20.08");
    assert_printed("third root", roots[2], "21.03");
}

#[test]
fn one_root_with_cu_fixed() {
    let roots = turning_frequencies(
        &Vehicle::paper(),
        0.2,
        0.6,
        TyreDamping::Fixed,
        (0.1, 100.0),
        4000,
    )
    .unwrap();
    assert_eq!(roots.len(), 1, "{roots:?}");
    assert_printed("root", roots[0], "1.674");
}
