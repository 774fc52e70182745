//! The contract every stepper keeps, checked by one harness for each of
//! them (after diffsol's `test_ode_solver`): a new stepper is tested by
//! adding one line to the [`stepper_contracts!`] list at the end.
//!
//! A line names the stepper, a constructor `|sys, h| …` taking the method at
//! a fixed step h (Dormand–Prince with tolerances so loose that every step
//! is accepted, and h ≤ 1e-4 s, its first step, so that every step is h:
//! its fixed-step order is the order of the fifth-order solution it
//! propagates; an adaptive run's error scales with the tolerance in a way
//! that depends on the controller, not the method), the method's order p,
//! the coefficients of its stability polynomial R(z) (the factor one step
//! applies to y′ = λy, z = λh), the models it runs (`any_model`, or
//! `linear_models` for a linear map), and the contracts it is known to
//! break (then asserted to still fail, and printed: a fix is noticed).
//! The contracts, each a test of the stepper's module:
//!
//! - **Order of accuracy** (`order_of_accuracy`): two free oscillators
//!   (ωh = 0.2 and 0.15 at h = 2⁻¹⁴ s, the second damped at ζ = 0.02), the
//!   error at t = 1024·h against the closed form, in each oscillator's
//!   energy norm relative to its exact state. Between h, h/2 and h/4 each
//!   halving's log₂ error ratio must be p ± 0.3: the ratio is 2ᵖ·(1 + O(ωh)²)
//!   (the measured orders are within 0.015 of p), and the finest error (RK4 about 1e-5,
//!   Dormand–Prince about 1e-8) is far above the rounding of 4096 steps
//!   (about 1e-13), so the band leaves no room for a method of the wrong
//!   order. The run must end at t = 1024·h exactly (the times are exact sums).
//! - **Energy drift** (`energy_drift`): two undamped oscillators (ωh = 0.2
//!   and 0.1 at h = 2⁻¹⁴ s) over 3200 steps, a hundred periods of the faster.
//!   Each step multiplies an oscillator's energy by exactly |R(iωh)|², so the
//!   method's bound on the drift is attained: |R|²ⁿ − 1 (RK4 ≈ −n(ωh)⁶/72,
//!   −2.8e-3 and −4.4e-5 here; Dormand–Prince ≈ −n(ωh)⁶/1800, −1.1e-4 and
//!   −1.8e-6). The measured
//!   drift must be that within 1e-3 of it (the prediction is exact; the
//!   thousandth is far above the rounding, allowed for separately at 16 ε
//!   per step): more drift, or a different one, is a different method.
//! - **Advance visits the steps** (`advance_visits_the_steps`, and on a
//!   model whose laws switch, `advance_visits_the_steps_through_switches`):
//!   `Stepper::advance`, which the measuring loop drives, gives the same
//!   trajectory as repeated `Stepper::step` calls, bitwise: every step's end
//!   visited in order, any other point visited inside a step (a switch,
//!   given twice), each visit chained to the one before with its step the
//!   time between its points (to 1e-12·(1 + |t|) s, the rounding of a time),
//!   the same last point and counts. The switching model is the paper's HVRS
//!   car with its gas spring, one-way valve (r = 0.1) and an end-stop at
//!   2 mm, 0.5 s from rest on the paper's road at 1e-4 s; the switches must
//!   occur.
//! - **Stop times are met** (`stop_times_are_met`): from t = −0.1 s, steps of
//!   1e-4 s (times then rounded sums) to the stops 0, 0.1, 0.3 and 1 s in
//!   turn, as the measuring loop asks for the warm-up's end and the period's:
//!   no step fails, none passes its stop, every stop is reached, to
//!   1e-12·(1 + |t|) s (the resolution Dormand–Prince takes for a step).

mod checks;
mod oscillator;

use super::{Dopri5, Rk4, Rk4Linear};

/// RK4's stability polynomial: the Taylor series of eᶻ to z⁴.
const RK4: &[f64] = &[1.0, 1.0, 1.0 / 2.0, 1.0 / 6.0, 1.0 / 24.0];

/// Dormand–Prince 5(4)'s (the fifth-order solution): eᶻ to z⁵, and z⁶/600.
const DOPRI5: &[f64] = &[
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 600.0,
];

/// The paper's HVRS car with a gas spring, the shipped valve and an
/// end-stop at 2 mm, and 2 s of the paper's road sampled at 5e-5 s.
fn switching_car() -> (crate::time::system::System<3>, crate::time::RoadSamples) {
    use crate::time::{EndStop, GasSpring, HvrsElement, ProfileSpec, RoadSamples, TimeModel};
    let design = crate::Design::paper();
    let (_, hvrs) = crate::FrequencyModel::paper()
        .unwrap()
        .networks(&design)
        .unwrap();
    let e = design.physical(&crate::Vehicle::paper());
    let element = HvrsElement::gas(GasSpring::paper(), e.ch, 0.1)
        .unwrap()
        .with_endstop(EndStop::new(0.002, 10.0 * e.kh).unwrap());
    let model = TimeModel::with_element(&hvrs, element).unwrap();
    let spec = ProfileSpec {
        duration_s: 2.0,
        ..ProfileSpec::paper()
    };
    (
        crate::time::system::System::new(&model).unwrap(),
        RoadSamples::generate(&spec, 5e-5).unwrap(),
    )
}

/// A contract's outcome against the stepper's known violations.
fn verdict(contract: &str, known: &[&str], outcome: Result<(), String>) {
    match (outcome, known.contains(&contract)) {
        (Ok(()), false) => {}
        (Err(why), false) => panic!("{contract}: {why}"),
        (Err(why), true) => eprintln!("{contract}, known to fail: {why}"),
        (Ok(()), true) => {
            panic!("{contract} now holds: remove it from the stepper's known violations")
        }
    }
}

macro_rules! stepper_contracts {
    (@models any_model, $make:expr) => {
        #[test]
        fn advance_visits_the_steps_through_switches() {
            let (sys, road) = switching_car();
            let outcome = checks::advance_visits_the_steps(
                $make,
                &sys,
                &road,
                1e-4,
                0.0,
                super::super::State::rest(),
                0.5,
            )
            .and_then(|switches| match switches {
                0 => Err("no switch in the run".to_string()),
                _ => Ok(()),
            });
            verdict("advance_visits_the_steps_through_switches", KNOWN, outcome);
        }
    };
    (@models linear_models, $make:expr) => {};
    ($($name:ident: $make:expr, order $order:literal, stability $r:expr, $models:ident,
        known [$($known:ident),*];)*) => {$(
        mod $name {
            use super::*;

            const KNOWN: &[&str] = &[$(stringify!($known)),*];

            #[test]
            fn order_of_accuracy() {
                verdict("order_of_accuracy", KNOWN, checks::order_of_accuracy($make, $order));
            }

            #[test]
            fn energy_drift() {
                verdict("energy_drift", KNOWN, checks::energy_drift($make, $r));
            }

            #[test]
            fn advance_visits_the_steps() {
                let outcome = checks::advance_visits_the_steps_on_oscillators($make);
                verdict("advance_visits_the_steps", KNOWN, outcome);
            }

            #[test]
            fn stop_times_are_met() {
                verdict("stop_times_are_met", KNOWN, checks::stop_times_are_met($make));
            }

            stepper_contracts!(@models $models, $make);
        }
    )*};
}

// One line a stepper: name, constructor at a fixed step, order, stability
// polynomial, the models it runs, the contracts it is known to break.
stepper_contracts! {
    rk4: |_, h| Rk4::new(h), order 4.0, stability RK4, any_model, known [];
    rk4_linear: |sys, h| Rk4Linear::new(sys, h, 1), order 4.0, stability RK4, linear_models, known [];
    dopri5: |_, h| Dopri5::new(1e30, 1e30, h), order 5.0, stability DOPRI5, any_model, known [];
}
