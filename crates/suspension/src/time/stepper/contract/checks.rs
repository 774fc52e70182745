//! The stepper contracts' checks (see the module above for what each means
//! and why its tolerance is what it is). Each returns the violation found.

use super::super::{Point, State, Stepper};
use super::oscillator::Oscillators;
use crate::time::road::RoadSamples;
use crate::time::system::System;
use num_complex::Complex64;

const EPS: f64 = f64::EPSILON;

/// The coarsest step of the order and drift checks, s: a power of two, so
/// that times summed step by step are exact, and below 1e-4 s, so that
/// Dormand–Prince takes it from its first step.
const H: f64 = 1.0 / 16384.0;

/// Steps `s` until `stop` is reached.
fn run_to<const N: usize, S: Stepper<N>>(
    s: &mut S,
    sys: &System<N>,
    road: &RoadSamples,
    stop: f64,
) -> Result<(), String> {
    loop {
        let t = s.current().t;
        match s.step(sys, road, stop) {
            Ok(step) if step.reached => return Ok(()),
            Ok(_) => {}
            Err(e) => return Err(format!("stepping from t = {t:e} s to {stop} s: {e}")),
        }
    }
}

/// Order of accuracy: the error at a fixed time against the closed form
/// falls as hᵖ; over h, h/2 and h/4 each halving's log₂ ratio is p ± 0.3.
pub(super) fn order_of_accuracy<S: Stepper<2>>(
    make: impl Fn(&System<2>, f64) -> S,
    order: f64,
) -> Result<(), String> {
    // ωh = 0.2 and 0.15 at the coarsest step; the second damped (ζ = 0.02).
    let osc = Oscillators::new([0.2 / H, 0.15 / H], [0.0, 0.02]);
    let t_end = 1024.0 * H;
    let mut errors = Vec::new();
    for h in [H, H / 2.0, H / 4.0] {
        let mut s = make(&osc.sys, h);
        s.init(&osc.sys, &osc.road, 0.0, osc.x0);
        run_to(&mut s, &osc.sys, &osc.road, t_end)?;
        let p = s.current();
        if p.t != t_end {
            return Err(format!(
                "at step {h:e} s the run ends at {} s, not {t_end} s",
                p.t
            ));
        }
        errors.push(osc.error(&p.x, t_end));
    }
    let slopes: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    if slopes.iter().any(|p| p.is_nan() || (p - order).abs() > 0.3) {
        let errors: Vec<String> = errors.iter().map(|e| format!("{e:.3e}")).collect();
        return Err(format!(
            "observed orders {slopes:.3?} (errors {}), expected {order} ± 0.3",
            errors.join(", ")
        ));
    }
    Ok(())
}

/// Energy drift: on undamped oscillators each step multiplies the energy
/// by |R(iωh)|², R the method's stability polynomial (`stability`, its
/// coefficients from z⁰ up); after n steps the energy is |R|²ⁿ of the start.
pub(super) fn energy_drift<S: Stepper<2>>(
    make: impl Fn(&System<2>, f64) -> S,
    stability: &[f64],
) -> Result<(), String> {
    let osc = Oscillators::new([0.2 / H, 0.1 / H], [0.0, 0.0]);
    // A hundred periods of the faster oscillator (2π/0.2 = 31.4 steps each).
    let n = 3200;
    let mut s = make(&osc.sys, H);
    s.init(&osc.sys, &osc.road, 0.0, osc.x0);
    run_to(&mut s, &osc.sys, &osc.road, n as f64 * H)?;
    let (e0, e1) = (osc.energy(&osc.x0), osc.energy(&s.current().x));
    for (i, wh) in osc.omega_h(H).into_iter().enumerate() {
        let z = Complex64::new(0.0, wh);
        let r = stability
            .iter()
            .rev()
            .fold(Complex64::new(0.0, 0.0), |acc, &c| acc * z + c);
        let bound = r.norm_sqr().powi(n) - 1.0;
        let drift = e1[i] / e0[i] - 1.0;
        let tol = 1e-3 * bound.abs() + 16.0 * EPS * n as f64;
        if drift.is_nan() || (drift - bound).abs() > tol {
            return Err(format!(
                "ωh = {wh}, {n} steps: energy drift {drift:.6e}, the method's {bound:.6e} \
                 (tolerance {tol:.1e})"
            ));
        }
    }
    Ok(())
}

/// Two points equal bitwise (time, state, rates, road, pieces).
fn same<const N: usize>(a: &Point<N>, b: &Point<N>) -> bool {
    let (na, nb) = (&a.rates.nonlinear, &b.rates.nonlinear);
    a.t == b.t
        && a.x.q == b.x.q
        && a.x.v == b.x.v
        && a.rates.a == b.rates.a
        && (na.power, na.tyre_force, na.engaged) == (nb.power, nb.tyre_force, nb.engaged)
        && (a.zr, a.vr, a.pieces) == (b.zr, b.vr, b.pieces)
}

/// `advance` against repeated `step` calls from `x0` at `t0` to `stop`:
/// every step's end is visited, bitwise, in order; any other point visited
/// lies inside a step (a switch, given twice); each visit's `before` is the
/// previous visit's point and its step the time between them; the runs end
/// at the same point with the same counts. Returns the switches located.
#[allow(clippy::too_many_arguments)]
pub(super) fn advance_visits_the_steps<const N: usize, S: Stepper<N>>(
    make: impl Fn(&System<N>, f64) -> S,
    sys: &System<N>,
    road: &RoadSamples,
    h: f64,
    t0: f64,
    x0: State<N>,
    stop: f64,
) -> Result<usize, String> {
    let mut stepped = make(sys, h);
    stepped.init(sys, road, t0, x0);
    let mut ends = vec![*stepped.current()];
    loop {
        let reached = stepped
            .step(sys, road, stop)
            .map_err(|e| e.to_string())?
            .reached;
        ends.push(*stepped.current());
        if reached {
            break;
        }
    }
    let mut advanced = make(sys, h);
    advanced.init(sys, road, t0, x0);
    let mut visits = Vec::new();
    advanced
        .advance(sys, road, stop, |before, now, h| {
            visits.push((*before, *now, h))
        })
        .map_err(|e| e.to_string())?;
    if !same(&ends[0], &visits[0].0) {
        return Err("the first visit does not start at the first point".into());
    }
    let mut next = 1;
    for (k, (before, now, step)) in visits.iter().enumerate() {
        if k > 0 && !same(before, &visits[k - 1].1) {
            return Err(format!(
                "visit {k}: its point before is not the last visited"
            ));
        }
        if (step - (now.t - before.t)).abs() > 1e-12 * (1.0 + now.t.abs()) {
            return Err(format!(
                "visit {k}: step {step:e} s between points {} s apart",
                now.t - before.t
            ));
        }
        if next < ends.len() && same(now, &ends[next]) {
            next += 1;
        } else if next >= ends.len() || now.t < ends[next - 1].t || now.t > ends[next].t {
            return Err(format!(
                "visit {k} at t = {} s is no step's end and not inside a step",
                now.t
            ));
        }
    }
    if next != ends.len() {
        return Err(format!(
            "advance visited {} of the {} step ends (the first missed at t = {} s)",
            next - 1,
            ends.len() - 1,
            ends[next].t
        ));
    }
    if !same(stepped.current(), advanced.current())
        || stepped.counts() != advanced.counts()
        || stepped.switches() != advanced.switches()
    {
        return Err("the runs end at different points or counts".into());
    }
    Ok(stepped.switches())
}

/// [`advance_visits_the_steps`] on the oscillators of the order check.
pub(super) fn advance_visits_the_steps_on_oscillators<S: Stepper<2>>(
    make: impl Fn(&System<2>, f64) -> S,
) -> Result<(), String> {
    let osc = Oscillators::new([0.2 / H, 0.15 / H], [0.0, 0.02]);
    let (sys, road) = (&osc.sys, &osc.road);
    advance_visits_the_steps(make, sys, road, H, 0.0, osc.x0, 1024.0 * H).map(|_| ())
}

/// Stop times: stepping from t = −0.1 s to the stops 0, 0.1, 0.3 and 1 s
/// in turn, at 1e-4 s (not a power of two: the times are rounded sums),
/// no step fails and none passes its stop, and each stop is reached, to
/// 1e-12·(1 + |t|) s (the resolution Dormand–Prince takes for a step).
pub(super) fn stop_times_are_met<S: Stepper<2>>(
    make: impl Fn(&System<2>, f64) -> S,
) -> Result<(), String> {
    let osc = Oscillators::new([1000.0, 700.0], [0.0, 0.1]);
    let (sys, road) = (&osc.sys, &osc.road);
    let mut s = make(sys, 1e-4);
    s.init(sys, road, -0.1, osc.x0);
    for stop in [0.0f64, 0.1, 0.3, 1.0] {
        let tol = 1e-12 * (1.0 + stop.abs());
        loop {
            let t = s.current().t;
            let step = s
                .step(sys, road, stop)
                .map_err(|e| format!("stepping from t = {t:e} s to {stop} s: {e}"))?;
            let now = s.current().t;
            if now > stop + tol {
                return Err(format!("a step to {stop} s ends at {now} s"));
            }
            if step.reached {
                if (now - stop).abs() > tol {
                    return Err(format!("stop {stop} s reached at {now} s"));
                }
                break;
            }
        }
    }
    Ok(())
}
