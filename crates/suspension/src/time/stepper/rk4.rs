//! Classical Runge–Kutta at a fixed step, the road read at its samples
//! (spaced dt/2: the step's start, middle and end).
//!
//! A nonlinear law that switches between pieces (the one-way valve, the
//! end-stop: [`ForceElement::piece`](crate::time::ForceElement::piece)) is
//! held in the piece it was in at the step's start through all four
//! stages; when the step ends in another piece, the switch is located on
//! the step's cubic Hermite interpolant (bisection to 1e-10 of the step),
//! and the step is taken again in two parts, to the switch in the old
//! piece and on from it in the new one (the road there interpolated,
//! [`RoadSamples::at_time`]). Each part is smooth, so the method keeps its
//! order; the measuring loop sees the switch as a point of its own, once
//! with each piece's rates (the left and right limits of the powers),
//! so the trapezoid rule does not straddle the jump either.

use super::{Point, State, Step, Stepper, hermite};
use crate::error::Result;
use crate::time::road::RoadSamples;
use crate::time::system::{Forces, Pieces, System};

/// Switches located within one step at most; past them the step ends in
/// the piece its end state is in.
const MAX_SWITCHES_PER_STEP: usize = 4;

/// A step's switch is located to this fraction of the step (1e-14 s at
/// 1e-4 s: the jump's error over that time is below the rounding of a
/// step; 33 halvings).
pub(crate) const LOCATE_TOLERANCE: f64 = 1e-10;

/// RK4 at step `dt`; time is kept as a whole number of steps, so the stop
/// times 0 and one road period are met exactly.
#[derive(Debug, Clone)]
pub(crate) struct Rk4<const N: usize> {
    dt: f64,
    /// Current time in steps.
    k: i64,
    /// Road sample index of the current time.
    i: usize,
    current: Point<N>,
    steps: usize,
    /// The last stop time asked for, and it in steps.
    stop: (f64, i64),
    /// The pieces the nonlinear laws are held in.
    held: Pieces,
    /// Switches located so far.
    switches: usize,
}

/// One RK4 step of length `h` from `x` (whose accelerations are `a0`), the
/// laws of `forces` held in `held`, the road `u` at the step's start,
/// middle and end.
#[inline(always)]
fn rk4_on<const N: usize>(
    forces: &impl Forces<N>,
    held: Pieces,
    x: &State<N>,
    a0: &[f64; N],
    u: [(f64, f64); 3],
    h: f64,
) -> State<N> {
    // The weighted sums of the stages' slopes, (((k₁ + 2k₂) + 2k₃) + k₄),
    // accumulated as each stage ends (the same additions in the same order
    // as the one expression, so a stage's values need not live to the end).
    let half = 0.5 * h;
    let x2 = x.axpy(half, &x.v, a0);
    let r2 = forces.accelerations_on(held, &x2.q, &x2.v, u[1].0, u[1].1);
    let mut dq = [0.0; N];
    let mut dv = [0.0; N];
    for j in 0..N {
        dq[j] = x.v[j] + 2.0 * x2.v[j];
        dv[j] = a0[j] + 2.0 * r2[j];
    }
    let x3 = x.axpy(half, &x2.v, &r2);
    let r3 = forces.accelerations_on(held, &x3.q, &x3.v, u[1].0, u[1].1);
    for j in 0..N {
        dq[j] += 2.0 * x3.v[j];
        dv[j] += 2.0 * r3[j];
    }
    let x4 = x.axpy(h, &x3.v, &r3);
    let r4 = forces.accelerations_on(held, &x4.q, &x4.v, u[2].0, u[2].1);
    let mut next = *x;
    for j in 0..N {
        next.q[j] += h / 6.0 * (dq[j] + x4.v[j]);
        next.v[j] += h / 6.0 * (dv[j] + r4[j]);
    }
    next
}

impl<const N: usize> Rk4<N> {
    pub(crate) fn new(dt: f64) -> Self {
        Self {
            dt,
            k: 0,
            i: 0,
            current: Point::zero(),
            steps: 0,
            stop: (f64::NAN, 0),
            held: 0,
            switches: 0,
        }
    }

    /// One RK4 step from point `p`, handing any switch's two points to
    /// `visit` (with the point before and the time since it).
    #[inline(always)]
    fn next(
        &mut self,
        forces: &impl Forces<N>,
        road: &RoadSamples,
        p: &Point<N>,
        visit: &mut impl FnMut(&Point<N>, &Point<N>, f64),
    ) -> Point<N> {
        let n = road.len();
        let wrap = |i: usize| if i >= n { i - n } else { i };
        let half = road.at(wrap(self.i + 1));
        self.i = wrap(wrap(self.i + 1) + 1);
        let end = road.at(self.i);
        let x1 = rk4_on(
            forces,
            self.held,
            &p.x,
            &p.rates.a,
            [(p.zr, p.vr), half, end],
            self.dt,
        );
        self.k += 1;
        self.steps += 1;
        let t1 = self.k as f64 * self.dt;
        let code = forces.pieces(&x1.q, &x1.v, end.0, end.1);
        let x1 = if code == self.held {
            x1
        } else {
            let held = (&mut self.held, &mut self.switches);
            split(forces, road, held, *p, x1, code, (t1, end), visit)
        };
        Point {
            t: t1,
            x: x1,
            rates: forces.rates_on(self.held, &x1.q, &x1.v, end.0, end.1),
            zr: end.0,
            vr: end.1,
            pieces: self.held,
        }
    }

    /// [`Stepper::step`] stepping `forces` (a system's, or its compiled ones).
    #[inline(always)]
    fn step_with(&mut self, forces: &impl Forces<N>, road: &RoadSamples, stop: f64) -> Step {
        if stop != self.stop.0 {
            self.stop = (stop, (stop / self.dt).round() as i64);
        }
        let p = self.current;
        self.current = self.next(forces, road, &p, &mut |_, _, _| {});
        Step {
            h: self.dt,
            reached: self.k >= self.stop.1,
        }
    }

    /// [`Stepper::advance`] stepping `forces` (a system's, or its compiled ones,
    /// bitwise): the same steps as [`Stepper::step`], in one loop that
    /// keeps the state in registers between the visits; a switch inside a
    /// step is visited as two points at its time (the step's end then
    /// follows with the time since the switch).
    #[inline(always)]
    fn advance_with(
        &mut self,
        forces: &impl Forces<N>,
        road: &RoadSamples,
        stop: f64,
        mut visit: impl FnMut(&Point<N>, &Point<N>, f64),
    ) {
        let k_stop = (stop / self.dt).round() as i64;
        let mut p = self.current;
        while self.k < k_stop {
            let mut last = None;
            let end = self.next(forces, road, &p, &mut |a: &Point<N>, b: &Point<N>, h| {
                last = Some(*b);
                visit(a, b, h)
            });
            match last {
                // The step's end after its last switch.
                Some(after) => visit(&after, &end, end.t - after.t),
                None => visit(&p, &end, self.dt),
            }
            p = end;
        }
        self.current = p;
        self.stop = (stop, k_stop);
    }
}

impl<const N: usize> Stepper<N> for Rk4<N> {
    fn init(&mut self, sys: &System<N>, road: &RoadSamples, t0: f64, x0: State<N>) {
        self.k = (t0 / self.dt).round() as i64;
        // Two road samples per step (periodic road).
        self.i = (2 * self.k).rem_euclid(road.len() as i64) as usize;
        let (zr, vr) = road.at(self.i);
        self.held = sys.pieces(&x0.q, &x0.v, zr, vr);
        self.current = Point {
            t: self.k as f64 * self.dt,
            x: x0,
            rates: sys.rates_on(self.held, &x0.q, &x0.v, zr, vr),
            zr,
            vr,
            pieces: self.held,
        };
    }

    #[inline(always)]
    fn current(&self) -> &Point<N> {
        &self.current
    }

    #[inline(always)]
    fn step(&mut self, sys: &System<N>, road: &RoadSamples, stop: f64) -> Result<Step> {
        Ok(self.step_with(sys, road, stop))
    }

    #[inline(always)]
    fn advance(
        &mut self,
        sys: &System<N>,
        road: &RoadSamples,
        stop: f64,
        visit: impl FnMut(&Point<N>, &Point<N>, f64),
    ) -> Result<()> {
        self.advance_with(sys, road, stop, visit);
        Ok(())
    }

    fn fixed_step(&self) -> Option<f64> {
        Some(self.dt)
    }

    fn counts(&self) -> (usize, usize) {
        (self.steps, 0)
    }

    fn switches(&self) -> usize {
        self.switches
    }
}

/// The step of `forces` from `start` ended at `x_end` (time and road
/// `end`) in the pieces `code`, not the ones `held` (`switches` counts
/// them): locates each switch, steps to it and on from it, and returns the
/// step's end state (the new pieces held).
#[allow(clippy::too_many_arguments)]
#[cold]
fn split<const N: usize>(
    forces: &impl Forces<N>,
    road: &RoadSamples,
    (held, switches): (&mut Pieces, &mut usize),
    mut start: Point<N>,
    mut x_end: State<N>,
    mut code: Pieces,
    end: (f64, (f64, f64)),
    visit: &mut impl FnMut(&Point<N>, &Point<N>, f64),
) -> State<N> {
    let (t1, u1) = end;
    for _ in 0..MAX_SWITCHES_PER_STEP {
        if code == *held {
            return x_end;
        }
        let h = t1 - start.t;
        let a_end = forces.accelerations_on(*held, &x_end.q, &x_end.v, u1.0, u1.1);
        let (mut lo, mut hi, mut after) = (0.0, 1.0, code);
        while hi - lo > LOCATE_TOLERANCE {
            let mid = 0.5 * (lo + hi);
            let x = hermite(&start.x, &start.rates.a, &x_end, &a_end, h, mid);
            let c = forces.pieces_at_time(road, start.t + mid * h, &x.q, &x.v);
            if c == *held {
                lo = mid;
            } else {
                (hi, after) = (mid, c);
            }
        }
        // To the switch in the old pieces.
        let hs = hi * h;
        let ts = start.t + hs;
        let us = road.at_time(ts);
        let u = [(start.zr, start.vr), road.at_time(start.t + 0.5 * hs), us];
        let xs = rk4_on(forces, *held, &start.x, &start.rates.a, u, hs);
        let left = Point {
            t: ts,
            x: xs,
            rates: forces.rates_on(*held, &xs.q, &xs.v, us.0, us.1),
            zr: us.0,
            vr: us.1,
            pieces: *held,
        };
        visit(&start, &left, hs);
        // On from it in the new ones.
        *held = after;
        *switches += 1;
        let right = Point {
            rates: forces.rates_on(after, &xs.q, &xs.v, us.0, us.1),
            pieces: after,
            ..left
        };
        visit(&left, &right, 0.0);
        let h2 = t1 - ts;
        let u = [us, road.at_time(ts + 0.5 * h2), u1];
        x_end = rk4_on(forces, after, &right.x, &right.rates.a, u, h2);
        code = forces.pieces(&x_end.q, &x_end.v, u1.0, u1.1);
        start = right;
    }
    // More switches than located: the step ends in its end state's pieces.
    *held = code;
    x_end
}

/// RK4 stepping another evaluation of a system's forces, `forces` (the
/// compiled [`HvrsCar`](crate::time::compiled::HvrsCar)), where the system's
/// own would run: the same steps, points and switches, bitwise, as
/// [`Rk4`] when the two agree bitwise (a switch is located and stepped to
/// on `forces` too).
#[derive(Debug, Clone)]
pub(crate) struct Rk4With<const N: usize, F> {
    rk4: Rk4<N>,
    forces: F,
}

impl<const N: usize, F: Forces<N>> Rk4With<N, F> {
    pub(crate) fn new(dt: f64, forces: F) -> Self {
        Self {
            rk4: Rk4::new(dt),
            forces,
        }
    }
}

impl<const N: usize, F: Forces<N>> Stepper<N> for Rk4With<N, F> {
    fn init(&mut self, sys: &System<N>, road: &RoadSamples, t0: f64, x0: State<N>) {
        self.rk4.init(sys, road, t0, x0)
    }

    #[inline(always)]
    fn current(&self) -> &Point<N> {
        &self.rk4.current
    }

    /// The system's own forces give way to `forces` here.
    #[inline(always)]
    fn step(&mut self, _sys: &System<N>, road: &RoadSamples, stop: f64) -> Result<Step> {
        Ok(self.rk4.step_with(&self.forces, road, stop))
    }

    #[inline(always)]
    fn advance(
        &mut self,
        _sys: &System<N>,
        road: &RoadSamples,
        stop: f64,
        visit: impl FnMut(&Point<N>, &Point<N>, f64),
    ) -> Result<()> {
        self.rk4.advance_with(&self.forces, road, stop, visit);
        Ok(())
    }

    fn fixed_step(&self) -> Option<f64> {
        self.rk4.fixed_step()
    }

    fn counts(&self) -> (usize, usize) {
        self.rk4.counts()
    }

    fn switches(&self) -> usize {
        self.rk4.switches
    }
}
