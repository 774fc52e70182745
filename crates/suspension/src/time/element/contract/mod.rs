//! The contract every [`ForceElement`] keeps, checked for each element the
//! crate ships by one harness (after diffsol's `test_ode_solver`): a new
//! element is tested by adding one line to [`cases`].
//!
//! An element acts on the stroke s = z_b − z_a; its force F pushes node a
//! by +F and node b by −F, so the power it takes from the nodes is F·ṡ. That
//! power is stored or dissipated: F·ṡ = dE/dt + P = (dE/ds)·ṡ + P. So
//! F = +dE/ds + F_d with F_d·ṡ = P (a spring F = k·s, E = ½k·s² has the
//! sign). The contracts, each a test below, over a grid of strokes and
//! rates spanning the element's working range (41 strokes, the switches
//! of a piecewise law and points a millionth either side of them; 11 rates
//! and ±1e-9 m/s):
//!
//! - **Conservative force** ([`Contract::Conservative`]): the stored energy
//!   depends on the stroke alone (within 4 ε: the balance integrates dE/dt
//!   along s), the force at ṡ = 0 is dE/ds, and the rest of the force at
//!   any rate is the dissipative part, F_d·ṡ = P. dE/ds is the central
//!   difference of the energy at a step h = 1e-5 of the working stroke, the
//!   piece of the law held ([`ForceElement::state_on`]) so that no
//!   difference straddles a switch. Tolerance, from the step's truncation
//!   error: by Taylor's theorem with the integral remainder, the central
//!   difference errs by the force's curvature F″ averaged against the
//!   kernel (h − |τ|)²/4h over |τ| < h, while the force's own second
//!   difference F(s+h) − 2F(s) + F(s−h) is F″ against (h − |τ|); the first
//!   kernel is at most a quarter of the second, so wherever F″ keeps its
//!   sign over the window the error is at most a quarter of the second
//!   difference (exactly; no asymptotics). To that is added 1e-9 of the
//!   element's force scale (the largest |F| on the grid) for rounding: the
//!   energies (each within a few ε of E ≤ F_max·s_max) differenced over 2h
//!   give c·ε·F_max·s_max/h = c·2.2e-11·F_max, so 1e-9 allows c up to 45.
//! - **Passive** ([`Contract::Passive`]): the dissipated power is never
//!   negative (exactly: no tolerance, it is a sign), and the stored energy
//!   is not negative beyond rounding (4 ε of the largest energy on the
//!   grid: zero at rest is a difference of nearly equal terms).
//! - **Linearisation at rest** ([`Contract::AtRest`]):
//!   [`ForceElement::linearised`] is the law's slopes at rest, ∂F/∂s and
//!   ∂F/∂ṡ at s = ṡ = 0 on one of the pieces that hold about rest (a valve's
//!   open or closed side), each a central difference (step 1e-5 of the
//!   range, the piece held), and it is within [`ForceElement::stiffest`]
//!   over the working stroke. Tolerance: 1e-6 of the linearisation plus
//!   4 ε·F_max/h for the difference's rounding; the truncation of the slope's
//!   difference is h²/6·F‴, of order (1e-5)² = 1e-10 of the slope for a law
//!   that changes on the scale of its stroke, so a millionth is the
//!   resolution.
//! - **The bound over the stroke** ([`Contract::Stiffest`]): the
//!   integrators' step limit ([`TimeModel::fastest_mode_within`]) takes
//!   [`ForceElement::stiffest`]`(stroke)` as the stiffest and most damped
//!   state the element takes over |s| ≤ stroke, so |∂F/∂s| ≤ stiffness and
//!   |∂F/∂ṡ| ≤ damping at every point of the grid (the working stroke),
//!   the slopes and tolerance as above: a bound low by 2 is far outside it.
//! - **Pieces** ([`Contract::Pieces`]): `state` is `state_on(piece(s, ṡ),
//!   s, ṡ)`, bitwise, and every piece is ≤ [`MAX_PIECE`] (the inner loop
//!   holds a law's piece in two bits and calls `state_on`).
//! - **Exactly linear** ([`Contract::AsLinear`]): when
//!   [`ForceElement::as_linear`] is `Some`, the model stamps it into its
//!   matrices instead of calling the element, so the law must be exactly
//!   that: it equals [`ForceElement::linearised`], and force k·s + c·ṡ,
//!   power c·ṡ·ṡ and energy ½k·s·s (the model's own formulas) equal the
//!   element's, bitwise.
//! - **Energy balance** ([`Contract::EnergyBalance`]): the element in
//!   parallel with the paper design's linear HVRS spring and damper (which
//!   keep every element's run moderate: a mass on a bare damper or a bare
//!   stop would drift) on the paper's HVRS car, from rest, 10 s of the
//!   paper's road, RK4 at 1e-4 s, as `tests/time_domain.rs` runs the gas
//!   spring from rest: what the road puts in equals what is dissipated plus
//!   the change of what is stored, within [`ENERGY_TOLERANCE`] (1e-5 of the
//!   input), the crate's own threshold for a balance that closes (the
//!   shipped models give 1e-9 to 3e-7; these runs 2e-10 to 1.5e-6). The run
//!   must cross every switch of the law (its peak stroke beyond each one
//!   listed for the element). The balance sees the dissipated power at
//!   every step but the stored energy only at the run's two ends, so it
//!   catches a wrong power (of the element, or of the inner loop's
//!   inlined copy of a shipped law, which the other contracts do not call)
//!   and a wrong integration, not a stored energy off by a factor (1 % on
//!   the gas spring's moves the residual by 3e-7): that is the conservative
//!   contract's to catch.
//!
//! A contract that an element is known to break is listed with it
//! ([`Case::known`]): its test then asserts that the contract still fails
//! for it (so that a fix is noticed and the mark removed), and prints why;
//! the check itself is the same for every element.
//!
//! [`ForceElement`]: super::ForceElement
//! [`ForceElement::state_on`]: super::ForceElement::state_on
//! [`ForceElement::linearised`]: super::ForceElement::linearised
//! [`ForceElement::stiffest`]: super::ForceElement::stiffest
//! [`ForceElement::as_linear`]: super::ForceElement::as_linear
//! [`MAX_PIECE`]: super::MAX_PIECE
//! [`TimeModel::fastest_mode_within`]: crate::time::TimeModel::fastest_mode_within
//! [`ENERGY_TOLERANCE`]: crate::time::ENERGY_TOLERANCE

mod balance;
mod checks;

use super::{EndStop, GasSpring, LinearDamper, LinearSpring, OneWayDamper, ProgressiveSpring};
use checks::{Case, Contract, TabulatedGas};

/// Every element the crate ships over its working range (stroke ±m, rate
/// ±m/s); a new element is one line here.
fn cases() -> Vec<Case> {
    let gas = GasSpring::paper();
    vec![
        Case::new(LinearSpring::new(1.5e5).unwrap(), 0.05, 1.0),
        Case::new(LinearDamper::new(900.0).unwrap(), 0.05, 1.0),
        // Up to 0.999·L0: through the guard at 0.98·L0 and its tangent beyond
        // (stiffer than at rest by (L0/(L0 − |s|))^(m+1): 31 times at the
        // paper's 11.7 mm, 7190 times at the guard).
        Case::new(gas, 0.999 * gas.l0, 1.0),
        // The table the inner loop uses in its place.
        Case::new(TabulatedGas::of(gas), 0.999 * gas.l0, 1.0),
        Case::new(OneWayDamper::new(900.0, 0.1).unwrap(), 0.02, 1.0).edges(&[0.0]),
        Case::new(OneWayDamper::new(900.0, 1.0).unwrap(), 0.02, 1.0),
        // Return ratio above 1 (study files accept it): the return stroke is
        // the more damped, the linearisation its r·c.
        Case::new(OneWayDamper::new(900.0, 2.0).unwrap(), 0.02, 1.0).edges(&[0.0]),
        Case::new(EndStop::new(0.004, 2e6).unwrap(), 0.012, 1.0).edges(&[-0.004, 0.004]),
        Case::new(ProgressiveSpring::new(1.5e5, 0.01).unwrap(), 0.02, 1.0),
    ]
}

/// Checks `contract` for every case: it holds, or fails where it is known
/// to; all the failures are reported together.
fn holds(contract: Contract) {
    let mut failures = Vec::new();
    for case in cases() {
        let name = case.name();
        let outcome = checks::check(contract, &case);
        match (outcome, case.known.contains(&contract)) {
            (Ok(()), false) => {}
            (Err(why), false) => failures.push(format!("{name}: {why}")),
            (Err(why), true) => eprintln!("{contract:?}, known to fail for {name}: {why}"),
            (Ok(()), true) => failures.push(format!(
                "{name}: now keeps the contract it was known to break (remove the mark in cases())"
            )),
        }
    }
    assert!(
        failures.is_empty(),
        "{contract:?}:\n{}",
        failures.join("\n")
    );
}

#[test]
fn force_is_the_slope_of_the_energy_plus_a_dissipative_part() {
    holds(Contract::Conservative);
}

#[test]
fn elements_are_passive() {
    holds(Contract::Passive);
}

#[test]
fn linearisation_is_the_slope_at_rest() {
    holds(Contract::AtRest);
}

#[test]
fn stiffest_bounds_the_slopes_over_the_stroke() {
    holds(Contract::Stiffest);
}

#[test]
fn state_is_the_state_of_its_piece() {
    holds(Contract::Pieces);
}

#[test]
fn exactly_linear_elements_are_their_linearisation() {
    holds(Contract::AsLinear);
}

#[test]
fn energy_balances_in_a_short_run() {
    holds(Contract::EnergyBalance);
}
