//! Energy: in the physical (unblended) model the HVRS redistributes
//! dissipation but cannot change the total the road puts in.

use suspension::samples::random_designs;
use suspension::{Design, FrequencyModel};

#[test]
fn unblended_total_power_matches_traditional_within_0_2_percent() {
    let model = FrequencyModel::paper().unwrap();
    let mut worst: f64 = 0.0;
    for d in random_designs(50, 2024) {
        let m = model.evaluate(&d).unwrap();
        let rel = (m.hvrs_linear.power_total - m.traditional.power_total).abs()
            / m.traditional.power_total;
        worst = worst.max(rel);
        assert!(
            rel < 2e-3,
            "{d:?}: HVRS {} W vs traditional {} W",
            m.hvrs_linear.power_total,
            m.traditional.power_total
        );
        // The redistribution is real: the shock absorber always sheds less.
        assert!(
            m.hvrs_linear.power_damper < m.traditional.power_damper,
            "{d:?}"
        );
    }
    assert!(worst > 0.0);
}

#[test]
fn the_blend_is_what_moves_the_total() {
    let m = FrequencyModel::paper()
        .unwrap()
        .evaluate(&Design::paper())
        .unwrap();
    let physical = (m.hvrs_linear.power_total / m.traditional.power_total - 1.0).abs();
    let blended = (m.hvrs.power_total / m.traditional.power_total - 1.0).abs();
    assert!(
        physical < 1e-3 && blended > 5e-3,
        "physical {physical}, blended {blended}"
    );
}
