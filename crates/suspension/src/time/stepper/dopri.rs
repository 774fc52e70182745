//! Dormand–Prince 5(4) with error control and FSAL, the road interpolated
//! between its samples (cubic Hermite, [`RoadSamples::at_time`]).
//!
//! A law that switches between pieces is held in its piece through every
//! stage of a step; an accepted step that ends in another piece is cut at
//! the switch (located by bisection on the step's cubic Hermite
//! interpolant) and taken again to it, after which the new piece is held:
//! the switch is a point of the trajectory, given twice (the left and the
//! right rates), and no step straddles a jump of the right-hand side.

use super::{Point, State, Step, Stepper};
use crate::error::{ModelError, Result};
use crate::time::road::RoadSamples;
use crate::time::system::{Pieces, System};

// The Dormand–Prince 5(4) tableau.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights minus fourth-order weights: the error estimate.
const E: [f64; 7] = [
    35.0 / 384.0 - 5179.0 / 57600.0,
    0.0,
    500.0 / 1113.0 - 7571.0 / 16695.0,
    125.0 / 192.0 - 393.0 / 640.0,
    -2187.0 / 6784.0 + 92097.0 / 339200.0,
    11.0 / 84.0 - 187.0 / 2100.0,
    -1.0 / 40.0,
];

/// Adaptive Dormand–Prince 5(4): relative and absolute tolerances on every
/// displacement (m) and velocity (m/s), steps at most `dt_max` s. A step
/// that would leave less than the floor, [`min_step`], before its stop is
/// stretched to land on it; a step the error control shrinks below the
/// floor is [`ModelError::StepTooSmall`].
#[derive(Debug, Clone)]
pub(crate) struct Dopri5<const N: usize> {
    rtol: f64,
    atol: f64,
    dt_max: f64,
    /// The next step to try, s.
    dt: f64,
    current: Point<N>,
    accepted: usize,
    rejected: usize,
    /// The pieces the nonlinear laws are held in.
    held: Pieces,
    /// A step cut at a switch being taken: its length (s) and the pieces after it.
    to_switch: Option<(f64, Pieces)>,
    /// The switch just reached: the pieces to hold from it on.
    at_switch: Option<Pieces>,
    /// The time of the last switch taken at a step's start.
    switched_at: Option<f64>,
    switches: usize,
}

impl<const N: usize> Dopri5<N> {
    pub(crate) fn new(rtol: f64, atol: f64, dt_max: f64) -> Self {
        Self {
            rtol,
            atol,
            dt_max,
            dt: dt_max.min(1e-4),
            current: Point::zero(),
            accepted: 0,
            rejected: 0,
            held: 0,
            to_switch: None,
            at_switch: None,
            switched_at: None,
            switches: 0,
        }
    }
}

/// One trial step: its end and its error norm.
struct Trial<const N: usize> {
    /// The fifth-order state at the step's end.
    xs: State<N>,
    /// The point there (FSAL: the seventh stage's).
    last: Point<N>,
    /// The error estimate over the tolerances (≤ 1 accepts the step).
    err: f64,
}

/// What an accepted step does about its end's pieces.
enum Switch {
    /// They are the held pieces: nothing.
    None,
    /// The step is to be taken again, cut at the switch (`to_switch`).
    Cut,
    /// At the step's start: the switch is taken there (`at_switch`).
    AtStart,
    /// Switching back and forth at one instant: the step taken as it is, and
    /// its end's pieces (the step, s, and the pieces) after it.
    Through((f64, Pieces)),
}

impl<const N: usize> Dopri5<N> {
    /// The switch just reached: the same point again with the rates of the
    /// pieces `after`, a step of zero.
    #[inline(always)]
    fn switch_to(&mut self, sys: &System<N>, after: Pieces, stop: f64) -> Step {
        self.held = after;
        self.switches += 1;
        let p = self.current;
        self.current = Point {
            rates: sys.rates_on(after, &p.x.q, &p.x.v, p.zr, p.vr),
            pieces: after,
            ..p
        };
        Step {
            h: 0.0,
            reached: p.t >= stop,
        }
    }

    /// The step to try from `t` (s) and whether it lands on `stop`: a step
    /// cut at a switch, else the controller's, to the stop if it is within
    /// the step or if the step would leave less than the floor before it
    /// (a step of dt_max from t ≈ stop − dt_max, t off by its rounding).
    #[inline(always)]
    fn length(&self, t: f64, stop: f64) -> (f64, bool) {
        match self.to_switch {
            Some((h, _)) => (h, false),
            None => {
                let (h, left) = (self.dt.min(self.dt_max), stop - t);
                if left <= h || left - h < min_step(stop) {
                    (left, true)
                } else {
                    (h, false)
                }
            }
        }
    }

    /// The seven stages of a step of `h` (s) from `p`, the laws held, and
    /// the error norm of its end.
    #[inline(always)]
    fn trial(&self, sys: &System<N>, road: &RoadSamples, p: &Point<N>, h: f64) -> Trial<N> {
        let (t, x) = (p.t, p.x);
        let mut kq = [[0.0; N]; 7];
        let mut kv = [[0.0; N]; 7];
        kq[0] = x.v;
        kv[0] = p.rates.a;
        let mut xs = x;
        let mut last = *p;
        for s in 1..7 {
            xs = x;
            for (j, a) in A[s].iter().enumerate().take(s) {
                if *a != 0.0 {
                    xs = xs.axpy(h * a, &kq[j], &kv[j]);
                }
            }
            let ps = point(sys, road, self.held, t + C[s] * h, xs);
            kq[s] = xs.v;
            kv[s] = ps.rates.a;
            if s == 6 {
                // FSAL: stage 7 is at the new point.
                last = ps;
            }
        }
        let err = self.error(&x, &xs, &kq, &kv, h);
        Trial { xs, last, err }
    }

    /// The largest error estimate of a step of `h` (s) from `x` to `xs`
    /// (stage slopes `kq`, `kv`) over its tolerance, displacements and
    /// velocities alike.
    #[inline(always)]
    fn error(
        &self,
        x: &State<N>,
        xs: &State<N>,
        kq: &[[f64; N]; 7],
        kv: &[[f64; N]; 7],
        h: f64,
    ) -> f64 {
        let mut err: f64 = 0.0;
        for i in 0..N {
            let (mut eq, mut ev) = (0.0, 0.0);
            for (k, e) in E.iter().enumerate() {
                eq += e * kq[k][i];
                ev += e * kv[k][i];
            }
            let sq = self.atol + self.rtol * x.q[i].abs().max(xs.q[i].abs());
            let sv = self.atol + self.rtol * x.v[i].abs().max(xs.v[i].abs());
            err = err.max((h * eq / sq).abs()).max((h * ev / sv).abs());
        }
        err
    }

    /// Whether the accepted step of `h` (s) from `p` ends in other pieces
    /// than the held ones, and what it does then (the cut, or the switch at
    /// its start, recorded here).
    #[inline(always)]
    fn switch_in(
        &mut self,
        sys: &System<N>,
        road: &RoadSamples,
        p: &Point<N>,
        trial: &Trial<N>,
        h: f64,
    ) -> Switch {
        let (t, xs, last) = (p.t, &trial.xs, &trial.last);
        let code = sys.pieces(&xs.q, &xs.v, last.zr, last.vr);
        if code == self.held {
            return Switch::None;
        }
        // Cut the step at the switch and take it again to there.
        let (u, after) = locate(sys, road, self.held, p, last, code);
        if u * h > 1e-10 * (1.0 + t.abs()) {
            self.to_switch = Some((u * h, after));
            return Switch::Cut;
        }
        if self.switched_at != Some(t) {
            // At the step's start: switch there.
            self.switched_at = Some(t);
            self.at_switch = Some(after);
            return Switch::AtStart;
        }
        Switch::Through((h, code))
    }

    /// The time after a step of `h` from `t` (s), on `stop` if the step
    /// was to it, or `t` if rejected; and the next step's length from the
    /// error `err` (a step cut at a switch leaves it be, and so does one
    /// shortened below the floor to meet the stop: its error tells nothing
    /// of the step after it). A next step below the floor is
    /// [`ModelError::StepTooSmall`].
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn adapt(
        &mut self,
        err: f64,
        h: f64,
        t: f64,
        stop: f64,
        accepted: bool,
        to_stop: bool,
        switching: bool,
    ) -> Result<f64> {
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        let t_new = match (accepted, to_stop) {
            // On the stop, not an ulp short of it.
            (true, true) => (t + h).max(stop),
            (true, false) => t + h,
            (false, _) => t,
        };
        if !(accepted && switching) {
            let next = (h * factor).min(self.dt_max);
            if !(accepted && to_stop && next < min_step(t_new)) {
                self.dt = next;
            }
        }
        if self.dt < min_step(t_new) {
            return Err(ModelError::StepTooSmall { time: t_new });
        }
        Ok(t_new)
    }
}

/// The shortest step the error control may ask for at time `t`, s.
fn min_step(t: f64) -> f64 {
    1e-12 * (1.0 + t.abs())
}

/// The point at time `t` and state `x`, the laws held in `held`.
fn point<const N: usize>(
    sys: &System<N>,
    road: &RoadSamples,
    held: Pieces,
    t: f64,
    x: State<N>,
) -> Point<N> {
    let (zr, vr) = road.at_time(t);
    Point {
        t,
        x,
        rates: sys.rates_on(held, &x.q, &x.v, zr, vr),
        zr,
        vr,
        pieces: held,
    }
}

/// Where in the step from `p0` to `p1` (rates in the pieces `held`) the
/// pieces first change: the fraction of the step just past the switch, and
/// the pieces there.
fn locate<const N: usize>(
    sys: &System<N>,
    road: &RoadSamples,
    held: Pieces,
    p0: &Point<N>,
    p1: &Point<N>,
    code: Pieces,
) -> (f64, Pieces) {
    let h = p1.t - p0.t;
    let (mut lo, mut hi, mut after) = (0.0, 1.0, code);
    while hi - lo > super::rk4::LOCATE_TOLERANCE {
        let mid = 0.5 * (lo + hi);
        let t = p0.t + mid * h;
        let x = super::interpolate(p0, p1, h, t);
        let c = sys.pieces_at_time(road, t, &x.q, &x.v);
        if c == held {
            lo = mid;
        } else {
            (hi, after) = (mid, c);
        }
    }
    (hi, after)
}

impl<const N: usize> Stepper<N> for Dopri5<N> {
    fn init(&mut self, sys: &System<N>, road: &RoadSamples, t0: f64, x0: State<N>) {
        let (zr, vr) = road.at_time(t0);
        self.held = sys.pieces(&x0.q, &x0.v, zr, vr);
        self.current = point(sys, road, self.held, t0, x0);
    }

    fn current(&self) -> &Point<N> {
        &self.current
    }

    fn step(&mut self, sys: &System<N>, road: &RoadSamples, stop: f64) -> Result<Step> {
        if let Some(after) = self.at_switch.take() {
            return Ok(self.switch_to(sys, after, stop));
        }
        let p = self.current;
        let t = p.t;
        loop {
            let (h, to_stop) = self.length(t, stop);
            let trial = self.trial(sys, road, &p, h);
            let accepted = trial.err <= 1.0;
            let mut switching = None;
            if accepted && self.to_switch.is_none() {
                match self.switch_in(sys, road, &p, &trial, h) {
                    Switch::None => {}
                    Switch::Cut => continue,
                    Switch::AtStart => {
                        return Ok(Step {
                            h: 0.0,
                            reached: false,
                        });
                    }
                    Switch::Through(s) => switching = Some(s),
                }
            }
            let switching = self.to_switch.take().or(switching);
            let t_new = self.adapt(
                trial.err,
                h,
                t,
                stop,
                accepted,
                to_stop,
                switching.is_some(),
            )?;
            if accepted {
                self.accepted += 1;
                self.current = Point {
                    t: t_new,
                    ..trial.last
                };
                self.at_switch = switching.map(|(_, after)| after);
                return Ok(Step {
                    h,
                    reached: t_new >= stop,
                });
            }
            self.rejected += 1;
        }
    }

    fn fixed_step(&self) -> Option<f64> {
        None
    }

    fn counts(&self) -> (usize, usize) {
        (self.accepted, self.rejected)
    }

    fn switches(&self) -> usize {
        self.switches
    }
}
