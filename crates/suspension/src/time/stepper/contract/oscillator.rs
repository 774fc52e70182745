//! The known solution the stepper contracts measure against: two
//! independent linear oscillators (the body and the wheel, each on a spring
//! and a damper to a flat road), free from a given start, in closed form.

use super::super::State;
use crate::network::{Link, Mass, MassRole, Network, Node, Role};
use crate::time::model::TimeModel;
use crate::time::road::RoadSamples;
use crate::time::system::System;

/// Masses of the two oscillators, kg.
const MASS: [f64; 2] = [2.0, 1.0];

/// Two oscillators of natural frequencies ω (rad/s) and damping ratios ζ.
pub(super) struct Oscillators {
    pub(super) sys: System<2>,
    /// A flat road (every sample zero).
    pub(super) road: RoadSamples,
    omega: [f64; 2],
    zeta: [f64; 2],
    /// The start, at t = 0.
    pub(super) x0: State<2>,
}

impl Oscillators {
    pub(super) fn new(omega: [f64; 2], zeta: [f64; 2]) -> Self {
        let roles = [MassRole::Sprung, MassRole::Wheel];
        let masses = (0..2)
            .map(|i| Mass {
                value: MASS[i],
                role: roles[i],
            })
            .collect();
        let link = |i: usize, value: f64| Link {
            a: Node::Mass(i),
            b: Node::Road,
            value,
            role: Role::Tyre,
        };
        let springs = (0..2).map(|i| link(i, MASS[i] * omega[i] * omega[i]));
        let dampers = (0..2)
            .filter(|&i| zeta[i] > 0.0)
            .map(|i| link(i, 2.0 * zeta[i] * MASS[i] * omega[i]));
        let net = Network::new(masses, springs.collect(), dampers.collect(), 1.0).unwrap();
        let sys = System::<2>::new(&TimeModel::linear(&net)).unwrap();
        let zeros = || vec![0.0; 4];
        let road =
            RoadSamples::from_parts(1e-4, (zeros(), zeros(), zeros()), (vec![], vec![], vec![]));
        Self {
            sys,
            road,
            omega,
            zeta,
            x0: State {
                q: [0.01, -0.004],
                v: [0.3, 0.5],
            },
        }
    }

    /// The exact state at time `t` (s): each mass
    /// q = e^(−σt)·(q0·cos ω_d t + (v0 + σ q0)/ω_d·sin ω_d t),
    /// v = e^(−σt)·(v0·cos ω_d t − (ω² q0 + σ v0)/ω_d·sin ω_d t),
    /// σ = ζω, ω_d = ω·√(1 − ζ²).
    pub(super) fn exact(&self, t: f64) -> State<2> {
        let mut x = self.x0;
        for i in 0..2 {
            let (w, z) = (self.omega[i], self.zeta[i]);
            let (sigma, wd) = (z * w, w * (1.0 - z * z).sqrt());
            let (q0, v0) = (self.x0.q[i], self.x0.v[i]);
            let (decay, (sin, cos)) = ((-sigma * t).exp(), (wd * t).sin_cos());
            x.q[i] = decay * (q0 * cos + (v0 + sigma * q0) / wd * sin);
            x.v[i] = decay * (v0 * cos - (w * w * q0 + sigma * v0) / wd * sin);
        }
        x
    }

    /// Each oscillator's energy ½m·v² + ½k·q², J.
    pub(super) fn energy(&self, x: &State<2>) -> [f64; 2] {
        std::array::from_fn(|i| {
            let k = MASS[i] * self.omega[i] * self.omega[i];
            0.5 * MASS[i] * x.v[i] * x.v[i] + 0.5 * k * x.q[i] * x.q[i]
        })
    }

    /// The error of `x` against the exact state at `t`, each oscillator in
    /// its energy norm (ω·q, v) relative to the exact state's, the larger.
    pub(super) fn error(&self, x: &State<2>, t: f64) -> f64 {
        let want = self.exact(t);
        (0..2)
            .map(|i| {
                let w = self.omega[i];
                let norm = (w * want.q[i]).hypot(want.v[i]);
                (w * (x.q[i] - want.q[i])).hypot(x.v[i] - want.v[i]) / norm
            })
            .fold(0.0, f64::max)
    }

    /// ω·h of each oscillator at step `h`.
    pub(super) fn omega_h(&self, h: f64) -> [f64; 2] {
        self.omega.map(|w| w * h)
    }
}
