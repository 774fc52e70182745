//! Steppers: one accepted step of an ODE method at a time, after diffsol's
//! `OdeSolverMethod` (step towards a stop time, say when it is reached).
//! The measuring loop ([`super::measure`]) drives them; adding a method is one
//! file here plus one arm in [`super::simulate::simulate`], and one line in
//! the contract suite (`contract/mod.rs`) to test it.

// Index loops over the masses of fixed-size state arrays read as the
// equations they implement; iterator chains would hide that.
#![allow(clippy::needless_range_loop)]

#[cfg(test)]
mod contract;
mod dopri;
mod rk4;
mod rk4_linear;

pub(crate) use dopri::Dopri5;
pub(crate) use rk4::{Rk4, Rk4With};
pub(crate) use rk4_linear::Rk4Linear;

use super::road::RoadSamples;
use super::system::{Pieces, Rates, System};
use crate::error::Result;

/// Displacements (m) and velocities (m/s) of the masses.
#[derive(Debug, Clone, Copy)]
pub(crate) struct State<const N: usize> {
    pub(crate) q: [f64; N],
    pub(crate) v: [f64; N],
}

impl<const N: usize> State<N> {
    /// At rest.
    pub(crate) fn rest() -> Self {
        Self {
            q: [0.0; N],
            v: [0.0; N],
        }
    }

    /// self + h·(dq, dv).
    #[inline(always)]
    pub(crate) fn axpy(&self, h: f64, dq: &[f64; N], dv: &[f64; N]) -> Self {
        let mut out = *self;
        for i in 0..N {
            out.q[i] += h * dq[i];
            out.v[i] += h * dv[i];
        }
        out
    }
}

/// One point of the trajectory: time, state, rates and the road there.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Point<const N: usize> {
    /// Time, s.
    pub(crate) t: f64,
    /// The state.
    pub(crate) x: State<N>,
    /// Accelerations and the nonlinear elements' state.
    pub(crate) rates: Rates<N>,
    /// Road displacement, m.
    pub(crate) zr: f64,
    /// Road velocity, m/s.
    pub(crate) vr: f64,
    /// The pieces the laws are held in at this point (its rates are theirs).
    pub(crate) pieces: Pieces,
}

impl<const N: usize> Point<N> {
    /// A placeholder before the first point (everything zero).
    pub(crate) fn zero() -> Self {
        Self {
            t: 0.0,
            x: State::rest(),
            rates: Rates {
                a: [0.0; N],
                nonlinear: Default::default(),
            },
            zr: 0.0,
            vr: 0.0,
            pieces: 0,
        }
    }
}

/// The outcome of one accepted step (the new point is the stepper's
/// [`Stepper::current`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Step {
    /// The step taken, s.
    pub(crate) h: f64,
    /// True when the step reached the stop time.
    pub(crate) reached: bool,
}

/// An ODE method advancing a [`System`] on a road, one accepted step at a time.
pub(crate) trait Stepper<const N: usize> {
    /// Starts at time `t0` (s) from `x0` (the first point is then
    /// [`Stepper::current`]).
    fn init(&mut self, sys: &System<N>, road: &RoadSamples, t0: f64, x0: State<N>);

    /// One accepted step towards `stop` (s), never beyond it. A step may
    /// end at a switch of a law's piece ([`System::pieces`]); the point
    /// there is then given twice, the second time with the new piece's
    /// rates and a step of zero.
    fn step(&mut self, sys: &System<N>, road: &RoadSamples, stop: f64) -> Result<Step>;

    /// The current point.
    fn current(&self) -> &Point<N>;

    /// Steps until `stop` (s) is reached, handing each new point, the point
    /// before it and the step between them to `visit(before, now, h)`.
    fn advance(
        &mut self,
        sys: &System<N>,
        road: &RoadSamples,
        stop: f64,
        mut visit: impl FnMut(&Point<N>, &Point<N>, f64),
    ) -> Result<()> {
        loop {
            let before = *self.current();
            let s = self.step(sys, road, stop)?;
            visit(&before, self.current(), s.h);
            if s.reached {
                return Ok(());
            }
        }
    }

    /// The fixed step, s, for methods that have one (their own points then
    /// serve as record points when the record spacing is a multiple of it).
    fn fixed_step(&self) -> Option<f64>;

    /// Accepted and rejected steps so far.
    fn counts(&self) -> (usize, usize);

    /// Switches of a law's piece located so far (none for a method that
    /// does not locate them, or a model without such laws).
    fn switches(&self) -> usize {
        0
    }
}

/// Cubic Hermite interpolation of a state inside a step from `p0` to `p1`
/// (their velocities and accelerations as slopes) at time `t`.
pub(crate) fn interpolate<const N: usize>(
    p0: &Point<N>,
    p1: &Point<N>,
    h: f64,
    t: f64,
) -> State<N> {
    hermite(&p0.x, &p0.rates.a, &p1.x, &p1.rates.a, h, (t - p0.t) / h)
}

/// Cubic Hermite interpolation between states `x0` and `x1` (accelerations
/// `a0`, `a1`), a step `h` apart, at the fraction `u` of the step.
#[inline]
pub(crate) fn hermite<const N: usize>(
    x0: &State<N>,
    a0: &[f64; N],
    x1: &State<N>,
    a1: &[f64; N],
    h: f64,
    u: f64,
) -> State<N> {
    let (u2, u3) = (u * u, u * u * u);
    let (h00, h10, h01, h11) = (
        2.0 * u3 - 3.0 * u2 + 1.0,
        u3 - 2.0 * u2 + u,
        -2.0 * u3 + 3.0 * u2,
        u3 - u2,
    );
    let mut out = *x0;
    for i in 0..N {
        out.q[i] = h00 * x0.q[i] + h10 * h * x0.v[i] + h01 * x1.q[i] + h11 * h * x1.v[i];
        out.v[i] = h00 * x0.v[i] + h10 * h * a0[i] + h01 * x1.v[i] + h11 * h * a1[i];
    }
    out
}
