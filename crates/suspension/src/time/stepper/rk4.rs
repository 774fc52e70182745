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
    current: Point<N>,
    steps: usize,
    /// The last stop time asked for, and it in steps.
    stop: (f64, i64),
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
        }
    }

    /// One RK4 step from point `p`.
    #[inline(always)]
    fn next(&mut self, sys: &System<N>, road: &RoadSamples, p: &Point<N>) -> Point<N> {
        let n = road.len();
        let wrap = |i: usize| if i >= n { i - n } else { i };
        let (dt, h) = (self.dt, 0.5 * self.dt);
        let (x, r1) = (p.x, p.rates);
        let (zh, vh) = road.at(wrap(self.i + 1));
        self.i = wrap(wrap(self.i + 1) + 1);
        let (z1, v1) = road.at(self.i);
        let x2 = x.axpy(h, &x.v, &r1.a);
        let r2 = sys.accelerations(&x2.q, &x2.v, zh, vh);
        let x3 = x.axpy(h, &x2.v, &r2);
        let r3 = sys.accelerations(&x3.q, &x3.v, zh, vh);
        let x4 = x.axpy(dt, &x3.v, &r3);
        let r4 = sys.accelerations(&x4.q, &x4.v, z1, v1);
        let mut next = x;
        for j in 0..N {
            next.q[j] += dt / 6.0 * (x.v[j] + 2.0 * x2.v[j] + 2.0 * x3.v[j] + x4.v[j]);
            next.v[j] += dt / 6.0 * (r1.a[j] + 2.0 * r2[j] + 2.0 * r3[j] + r4[j]);
        }
        self.k += 1;
        self.steps += 1;
        self.point(sys, road, next)
    }

    #[inline(always)]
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
    fn init(&mut self, sys: &System<N>, road: &RoadSamples, t0: f64, x0: State<N>) {
        self.k = (t0 / self.dt).round() as i64;
        // Two road samples per step (periodic road).
        self.i = (2 * self.k).rem_euclid(road.len() as i64) as usize;
        self.current = self.point(sys, road, x0);
    }

    #[inline(always)]
    fn current(&self) -> &Point<N> {
        &self.current
    }

    #[inline(always)]
    fn step(&mut self, sys: &System<N>, road: &RoadSamples, stop: f64) -> Result<Step> {
        if stop != self.stop.0 {
            self.stop = (stop, (stop / self.dt).round() as i64);
        }
        let p = self.current;
        self.current = self.next(sys, road, &p);
        Ok(Step {
            h: self.dt,
            reached: self.k >= self.stop.1,
        })
    }

    /// The same steps as [`Stepper::step`], in one loop that keeps the
    /// state in registers between the visits.
    #[inline(always)]
    fn advance(
        &mut self,
        sys: &System<N>,
        road: &RoadSamples,
        stop: f64,
        mut visit: impl FnMut(&Point<N>, f64),
    ) -> Result<()> {
        let k_stop = (stop / self.dt).round() as i64;
        let mut p = self.current;
        while self.k < k_stop {
            p = self.next(sys, road, &p);
            visit(&p, self.dt);
        }
        self.current = p;
        self.stop = (stop, k_stop);
        Ok(())
    }

    fn fixed_step(&self) -> Option<f64> {
        Some(self.dt)
    }

    fn counts(&self) -> (usize, usize) {
        (self.steps, 0)
    }
}
