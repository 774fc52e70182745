//! Dormand–Prince 5(4) with error control and FSAL, the road interpolated
//! between its samples (cubic Hermite, [`RoadSamples::at_time`]).

use super::{Point, State, Step, Stepper};
use crate::error::{ModelError, Result};
use crate::time::model::System;
use crate::time::road::RoadSamples;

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
/// displacement (m) and velocity (m/s), steps at most `dt_max` s.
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
        }
    }
}

fn point<const N: usize>(sys: &System<N>, road: &RoadSamples, t: f64, x: State<N>) -> Point<N> {
    let (zr, vr) = road.at_time(t);
    Point {
        t,
        x,
        rates: sys.rates(&x.q, &x.v, zr, vr),
        zr,
        vr,
    }
}

impl<const N: usize> Stepper<N> for Dopri5<N> {
    fn init(&mut self, sys: &System<N>, road: &RoadSamples, t0: f64, x0: State<N>) {
        self.current = point(sys, road, t0, x0);
    }

    fn current(&self) -> &Point<N> {
        &self.current
    }

    fn step(&mut self, sys: &System<N>, road: &RoadSamples, stop: f64) -> Result<Step> {
        let p = self.current;
        let (t, x) = (p.t, p.x);
        loop {
            let h = self.dt.min(stop - t).min(self.dt_max);
            let mut kq = [[0.0; N]; 7];
            let mut kv = [[0.0; N]; 7];
            kq[0] = x.v;
            kv[0] = p.rates.a;
            let mut xs = x;
            let mut last = p;
            for s in 1..7 {
                xs = x;
                for (j, a) in A[s].iter().enumerate().take(s) {
                    if *a != 0.0 {
                        xs = xs.axpy(h * a, &kq[j], &kv[j]);
                    }
                }
                let ps = point(sys, road, t + C[s] * h, xs);
                kq[s] = xs.v;
                kv[s] = ps.rates.a;
                if s == 6 {
                    // FSAL: stage 7 is at the new point.
                    last = ps;
                }
            }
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
            let accepted = err <= 1.0;
            let factor = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            self.dt = (h * factor).min(self.dt_max);
            let t_new = if accepted { t + h } else { t };
            if self.dt < 1e-12 * (1.0 + t_new.abs()) {
                return Err(ModelError::StepTooSmall { time: t_new });
            }
            if accepted {
                self.accepted += 1;
                self.current = Point { t: t_new, ..last };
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
}
