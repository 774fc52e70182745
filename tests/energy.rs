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

/// The power the road puts in, Σᵢ wᵢ Gv(fᵢ) Re F(fᵢ) on the model's grid: F the
/// force of the road on the tyre per unit road velocity, from the reference
/// complex solves (none of the band kernel's algebra).
fn road_input_power(net: &suspension::Network, road: &suspension::Road) -> f64 {
    use num_complex::Complex64;
    use suspension::frequency::reference::node_response;
    use suspension::network::Node;
    let grid = suspension::FrequencyGrid::paper();
    let mut total = 0.0;
    for (&f, &w) in grid.hz().iter().zip(grid.weights()) {
        let z = node_response(net, f).unwrap();
        let jw = Complex64::new(0.0, 2.0 * std::f64::consts::PI * f);
        let zr = Complex64::new(1.0, 0.0) / jw;
        let across = |a: Node, b: Node| match (a, b) {
            (Node::Mass(i), Node::Road) | (Node::Road, Node::Mass(i)) => Some(zr - z[i]),
            _ => None,
        };
        let mut force = Complex64::new(0.0, 0.0);
        for l in net.springs() {
            force += across(l.a, l.b).map_or(Complex64::new(0.0, 0.0), |d| d * l.value);
        }
        for l in net.dampers() {
            force += across(l.a, l.b).map_or(Complex64::new(0.0, 0.0), |d| d * jw * l.value);
        }
        total += w * road.velocity_psd_at(f) * force.re;
    }
    total
}

/// With waviness w ≠ 2 the road-velocity spectrum is not white: energy still
/// balances (every watt dissipated is put in by the road through the tyre),
/// but what the road puts in depends on the design, so the HVRS moves the
/// total, and class and speed no longer only scale it.
#[test]
fn non_white_roads_balance_energy_but_the_input_depends_on_the_design() {
    use suspension::{Blend, FrequencyGrid, Road, Vehicle};
    let mut spread: f64 = 0.0;
    for w in [1.5, 2.0, 2.5, 3.0] {
        let road = Road::paper().with_waviness(w).unwrap();
        let model =
            FrequencyModel::new(Vehicle::paper(), road, FrequencyGrid::paper(), Blend::None)
                .unwrap();
        let mut worst: f64 = 0.0;
        for d in random_designs(20, 2024) {
            let m = model.evaluate(&d).unwrap();
            let (trad, hvrs) = model.networks(&d).unwrap();
            for (name, net, total) in [
                ("traditional", &trad, m.traditional.power_total),
                ("hvrs", &hvrs, m.hvrs_linear.power_total),
            ] {
                let input = road_input_power(net, &road);
                // Per frequency the balance is exact; the band kernel and the
                // complex solves round differently, to ~1e-12 of the total.
                assert!(
                    (total / input - 1.0).abs() < 1e-9,
                    "w {w}, {name}, {d:?}: dissipated {total} W, put in {input} W"
                );
            }
            let rel = (m.hvrs_linear.power_total / m.traditional.power_total - 1.0).abs();
            worst = worst.max(rel);
        }
        if w == 2.0 {
            assert!(worst < 2e-3, "white: totals differ by {worst}");
        } else {
            spread = spread.max(worst);
        }
        eprintln!("w {w}: HVRS total vs traditional, worst {worst:.3e}");
    }
    assert!(spread > 1e-2, "non-white totals differ by at most {spread}");
}

/// A single-slope spectrum is a power law in f, so speed only scales it:
/// Gv(f) = 4π² Gq(n0) n0^w v^(w−1) f^(2−w), every power ×(v₂/v₁)^(w−1) for
/// every design (white or not). A road that bends at n0 (two slopes) has its
/// bend at f = n0·v: speed reshapes it, and designs no longer scale alike.
#[test]
fn speed_scales_a_single_slope_road_and_reshapes_a_bent_one() {
    use suspension::{Blend, FrequencyGrid, Road, RoadClass, Vehicle};
    let ratios = |w: (f64, f64)| -> Vec<f64> {
        let at = |kmh: f64| {
            let road = Road::from_kmh(RoadClass::D, kmh)
                .unwrap()
                .with_two_slopes(w.0, w.1)
                .unwrap();
            FrequencyModel::new(Vehicle::paper(), road, FrequencyGrid::paper(), Blend::None)
                .unwrap()
        };
        let (slow, fast) = (at(30.0), at(90.0));
        random_designs(10, 7)
            .iter()
            .map(|d| {
                fast.evaluate(d).unwrap().hvrs_linear.power_damper
                    / slow.evaluate(d).unwrap().hvrs_linear.power_damper
            })
            .collect()
    };
    for w in [2.0, 2.5, 1.5] {
        let r = ratios((w, w));
        let scale = 3f64.powf(w - 1.0);
        assert!(
            r.iter().all(|r| (r / scale - 1.0).abs() < 1e-12),
            "w {w}: {r:?} vs {scale}"
        );
    }
    let bent = ratios((2.0, 1.5));
    let (lo, hi) = bent
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi / lo - 1.0 > 1e-2, "{bent:?}");
}
