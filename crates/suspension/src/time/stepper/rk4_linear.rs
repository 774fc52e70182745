//! RK4 on a linear model as the fixed map it is: one step is
//! x⁺ = Φ x + G₀ u₀ + G½ u½ + G₁ u₁ with u = (zr, zr') at the step's start,
//! middle and end. Φ and the G are built once per model by applying the RK4
//! stages to unit states and unit road samples, so a step costs one
//! matrix–vector product instead of four evaluations of the equations. Same
//! method and same road samples as [`super::Rk4`]: the results agree to
//! rounding (about 1e-15).
//!
//! With `substeps` m > 1 the map is m RK4 steps of dt/m, the road between
//! the three samples taken as their quadratic interpolant: a stiff linear
//! model (a light, heavily damped mass) then steps at the road's own dt at
//! the cost of one map per step. With m = 1 it is the plain RK4 map.

use super::{Point, State, Step, Stepper};
use crate::error::Result;
use crate::time::road::RoadSamples;
use crate::time::system::System;

/// The step map of a linear model at step `dt`.
#[derive(Debug, Clone)]
pub(crate) struct Rk4Linear<const N: usize> {
    dt: f64,
    /// Φ in blocks: q⁺ from q and v, v⁺ from q and v.
    pub(crate) qq: [[f64; N]; N],
    pub(crate) qv: [[f64; N]; N],
    pub(crate) vq: [[f64; N]; N],
    pub(crate) vv: [[f64; N]; N],
    /// G for (z, v) of the road at the start, the middle and the end:
    /// `g[s][c]` is the (q⁺, v⁺) response to unit road component c at stage s.
    pub(crate) g: [[([f64; N], [f64; N]); 2]; 3],
    k: i64,
    i: usize,
    current: Point<N>,
    steps: usize,
}

/// One RK4 step of the linear system from x with road samples u (start,
/// middle, end), by its stages.
fn rk4_step<const N: usize>(
    sys: &System<N>,
    x: &State<N>,
    u: [(f64, f64); 3],
    dt: f64,
) -> State<N> {
    let h = 0.5 * dt;
    let r1 = sys.accelerations(&x.q, &x.v, u[0].0, u[0].1);
    let x2 = x.axpy(h, &x.v, &r1);
    let r2 = sys.accelerations(&x2.q, &x2.v, u[1].0, u[1].1);
    let x3 = x.axpy(h, &x2.v, &r2);
    let r3 = sys.accelerations(&x3.q, &x3.v, u[1].0, u[1].1);
    let x4 = x.axpy(dt, &x3.v, &r3);
    let r4 = sys.accelerations(&x4.q, &x4.v, u[2].0, u[2].1);
    let mut next = *x;
    for j in 0..N {
        next.q[j] += dt / 6.0 * (x.v[j] + 2.0 * x2.v[j] + 2.0 * x3.v[j] + x4.v[j]);
        next.v[j] += dt / 6.0 * (r1[j] + 2.0 * r2[j] + 2.0 * r3[j] + r4[j]);
    }
    next
}

/// `substeps` RK4 steps of dt/`substeps` from x, the road the quadratic
/// interpolant of u (start, middle, end); one plain RK4 step when 1.
fn substepped<const N: usize>(
    sys: &System<N>,
    x: &State<N>,
    u: [(f64, f64); 3],
    dt: f64,
    substeps: usize,
) -> State<N> {
    if substeps == 1 {
        return rk4_step(sys, x, u, dt);
    }
    // Lagrange basis on the nodes 0, 1/2, 1.
    let at = |tau: f64| {
        let l = [
            2.0 * (tau - 0.5) * (tau - 1.0),
            -4.0 * tau * (tau - 1.0),
            2.0 * tau * (tau - 0.5),
        ];
        (
            l[0] * u[0].0 + l[1] * u[1].0 + l[2] * u[2].0,
            l[0] * u[0].1 + l[1] * u[1].1 + l[2] * u[2].1,
        )
    };
    let m = substeps as f64;
    let mut y = *x;
    for k in 0..substeps {
        let k = k as f64;
        y = rk4_step(
            sys,
            &y,
            [at(k / m), at((k + 0.5) / m), at((k + 1.0) / m)],
            dt / m,
        );
    }
    y
}

impl<const N: usize> Rk4Linear<N> {
    /// The map of one step of `dt` made of `substeps` RK4 steps (≥ 1).
    pub(crate) fn new(sys: &System<N>, dt: f64, substeps: usize) -> Self {
        let substeps = substeps.max(1);
        let zero = [(0.0, 0.0); 3];
        let mut qq = [[0.0; N]; N];
        let mut qv = [[0.0; N]; N];
        let mut vq = [[0.0; N]; N];
        let mut vv = [[0.0; N]; N];
        for j in 0..N {
            let mut e = State::rest();
            e.q[j] = 1.0;
            let y = substepped(sys, &e, zero, dt, substeps);
            for i in 0..N {
                qq[i][j] = y.q[i];
                vq[i][j] = y.v[i];
            }
            let mut e = State::rest();
            e.v[j] = 1.0;
            let y = substepped(sys, &e, zero, dt, substeps);
            for i in 0..N {
                qv[i][j] = y.q[i];
                vv[i][j] = y.v[i];
            }
        }
        let mut g = [[([0.0; N], [0.0; N]); 2]; 3];
        for (s, gs) in g.iter_mut().enumerate() {
            for (c, gc) in gs.iter_mut().enumerate() {
                let mut u = zero;
                if c == 0 {
                    u[s].0 = 1.0;
                } else {
                    u[s].1 = 1.0;
                }
                let y = substepped(sys, &State::rest(), u, dt, substeps);
                *gc = (y.q, y.v);
            }
        }
        Self {
            dt,
            qq,
            qv,
            vq,
            vv,
            g,
            k: 0,
            i: 0,
            current: Point::zero(),
            steps: 0,
        }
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
            pieces: 0,
        }
    }

    #[inline(always)]
    fn next(&mut self, sys: &System<N>, road: &RoadSamples, p: &Point<N>) -> Point<N> {
        let n = road.len();
        let wrap = |i: usize| if i >= n { i - n } else { i };
        let u0 = (p.zr, p.vr);
        let uh = road.at(wrap(self.i + 1));
        self.i = wrap(wrap(self.i + 1) + 1);
        let u1 = road.at(self.i);
        let x = &p.x;
        let mut next = State::rest();
        for i in 0..N {
            let (mut q, mut v) = (0.0, 0.0);
            for j in 0..N {
                q += self.qq[i][j] * x.q[j] + self.qv[i][j] * x.v[j];
                v += self.vq[i][j] * x.q[j] + self.vv[i][j] * x.v[j];
            }
            for (s, u) in [u0, uh, u1].iter().enumerate() {
                let (gz, gv) = (&self.g[s][0], &self.g[s][1]);
                q += gz.0[i] * u.0 + gv.0[i] * u.1;
                v += gz.1[i] * u.0 + gv.1[i] * u.1;
            }
            next.q[i] = q;
            next.v[i] = v;
        }
        self.k += 1;
        self.steps += 1;
        self.point(sys, road, next)
    }
}

impl<const N: usize> Stepper<N> for Rk4Linear<N> {
    fn init(&mut self, sys: &System<N>, road: &RoadSamples, t0: f64, x0: State<N>) {
        self.k = (t0 / self.dt).round() as i64;
        self.i = (2 * self.k).rem_euclid(road.len() as i64) as usize;
        self.current = self.point(sys, road, x0);
    }

    fn current(&self) -> &Point<N> {
        &self.current
    }

    fn step(&mut self, sys: &System<N>, road: &RoadSamples, stop: f64) -> Result<Step> {
        let p = self.current;
        self.current = self.next(sys, road, &p);
        Ok(Step {
            h: self.dt,
            reached: self.k >= (stop / self.dt).round() as i64,
        })
    }

    #[inline(always)]
    fn advance(
        &mut self,
        sys: &System<N>,
        road: &RoadSamples,
        stop: f64,
        mut visit: impl FnMut(&Point<N>, &Point<N>, f64),
    ) -> Result<()> {
        let k_stop = (stop / self.dt).round() as i64;
        let mut p = self.current;
        while self.k < k_stop {
            let before = p;
            p = self.next(sys, road, &before);
            visit(&before, &p, self.dt);
        }
        self.current = p;
        Ok(())
    }

    fn fixed_step(&self) -> Option<f64> {
        Some(self.dt)
    }

    fn counts(&self) -> (usize, usize) {
        (self.steps, 0)
    }
}
