//! Classical Runge–Kutta at a fixed step, the road read at its samples
//! (spaced dt/2: the step's start, middle and end).

use super::{Point, State, Step, Stepper};
use crate::error::Result;
use crate::time::model::System;
use crate::time::road::RoadSamples;

/// RK4 at step `dt`; time is kept as a whole number of steps, so the stop
/// times 0 and one road period are met exactly.
#[derive(Debug, Clone)]
pub(crate) struct Rk4<const N: usize> {
    dt: f64,
    /// Current time in steps.
    k: i64,
    /// Road sample index of the current time.
    i: usize,
    current: Option<Point<N>>,
    steps: usize,
}

impl<const N: usize> Rk4<N> {
    pub(crate) fn new(dt: f64) -> Self {
        Self {
            dt,
            k: 0,
            i: 0,
            current: None,
            steps: 0,
        }
    }

    fn point(&self, sys: &System<N>, road: &RoadSamples, x: State<N>) -> Point<N> {
        let (zr, vr) = road.at(self.i);
        Point {
            t: self.k as f64 * self.dt,
            x,
            rates: sys.rates(&x.q, &x.v, zr, vr),
            zr,
            vr,
        }
    }
}

impl<const N: usize> Stepper<N> for Rk4<N> {
    fn init(&mut self, sys: &System<N>, road: &RoadSamples, t0: f64, x0: State<N>) -> Point<N> {
        self.k = (t0 / self.dt).round() as i64;
        // Two road samples per step (periodic road).
        self.i = (2 * self.k).rem_euclid(road.len() as i64) as usize;
        let p = self.point(sys, road, x0);
        self.current = Some(p);
        p
    }

    #[inline]
    fn step(&mut self, sys: &System<N>, road: &RoadSamples, stop: f64) -> Result<Step<N>> {
        let p = self.current.expect("init before step");
        let n = road.len();
        let wrap = |i: usize| if i >= n { i - n } else { i };
        let (dt, h) = (self.dt, 0.5 * self.dt);
        let (x, r1) = (p.x, p.rates);
        let (zh, vh) = road.at(wrap(self.i + 1));
        self.i = wrap(wrap(self.i + 1) + 1);
        let (z1, v1) = road.at(self.i);
        let x2 = x.axpy(h, &x.v, &r1.a);
        let r2 = sys.rates(&x2.q, &x2.v, zh, vh);
        let x3 = x.axpy(h, &x2.v, &r2.a);
        let r3 = sys.rates(&x3.q, &x3.v, zh, vh);
        let x4 = x.axpy(dt, &x3.v, &r3.a);
        let r4 = sys.rates(&x4.q, &x4.v, z1, v1);
        let mut next = x;
        for j in 0..N {
            next.q[j] += dt / 6.0 * (x.v[j] + 2.0 * x2.v[j] + 2.0 * x3.v[j] + x4.v[j]);
            next.v[j] += dt / 6.0 * (r1.a[j] + 2.0 * r2.a[j] + 2.0 * r3.a[j] + r4.a[j]);
        }
        self.k += 1;
        self.steps += 1;
        let point = self.point(sys, road, next);
        self.current = Some(point);
        Ok(Step {
            point,
            h: dt,
            reached: self.k >= (stop / dt).round() as i64,
        })
    }

    fn fixed_step(&self) -> Option<f64> {
        Some(self.dt)
    }

    fn counts(&self) -> (usize, usize) {
        (self.steps, 0)
    }
}
