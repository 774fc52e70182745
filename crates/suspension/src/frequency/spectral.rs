//! Readable spectral metrics: magnitudes on a grid → RMS values, damper powers
//! and average amplitudes (the reference the fast path is tested against).

use super::grid::FrequencyGrid;
use super::reference::{apply, node_response};
use crate::error::Result;
use crate::metrics::Metrics;
use crate::network::{Network, OutputKind, PerOutput, Role};

/// |H| per unit road velocity on a grid, for every output a network has.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Magnitudes {
    by_kind: PerOutput<Option<Vec<f64>>>,
}

impl Magnitudes {
    /// Computes every output of `network` on `grid` by complex linear solves.
    pub fn reference(network: &Network, grid: &FrequencyGrid) -> Result<Self> {
        let outputs = PerOutput::from_fn(|k| network.output(k).ok());
        let mut by_kind =
            PerOutput::from_fn(|k| outputs[k].as_ref().map(|_| Vec::with_capacity(grid.len())));
        for &f in grid.hz() {
            let z = node_response(network, f)?;
            for k in OutputKind::ALL {
                if let (Some(v), Some(o)) = (by_kind[k].as_mut(), &outputs[k]) {
                    v.push(apply(o, &z, f).norm());
                }
            }
        }
        Ok(Self { by_kind })
    }

    /// |H| of one output, if present.
    pub fn get(&self, kind: OutputKind) -> Option<&[f64]> {
        self.by_kind[kind].as_deref()
    }

    /// Sets |H| of one output.
    pub fn set(&mut self, kind: OutputKind, values: Vec<f64>) {
        self.by_kind[kind] = Some(values);
    }
}

/// Damper coefficients by role, N·s/m: the first damper of each role.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DamperCoefficients {
    /// Shock absorber cs.
    pub cs: f64,
    /// HVRS damper ch (0 when absent).
    pub ch: f64,
    /// Tyre damper cu.
    pub cu: f64,
}

impl DamperCoefficients {
    /// Reads the coefficients off a network.
    pub fn of(network: &Network) -> Self {
        let first = |role| {
            network
                .dampers()
                .iter()
                .find(|l| l.role == role)
                .map_or(0.0, |l| l.value)
        };
        Self {
            cs: first(Role::Suspension),
            ch: first(Role::Hvrs),
            cu: first(Role::Tyre),
        }
    }
}

/// Band metrics from magnitudes: RMS = √(Gv ∫|H|² df), P = c·Gv ∫|H_v|² df
/// (trapezoid rule on the grid), averages = arithmetic mean of |H|.
/// `gv` is the one-sided road-velocity PSD, (m/s)²/Hz.
pub fn metrics(m: &Magnitudes, c: DamperCoefficients, grid: &FrequencyGrid, gv: f64) -> Metrics {
    let integral = |k: OutputKind| {
        m.get(k).map_or(0.0, |v| {
            gv * v
                .iter()
                .zip(grid.weights())
                .map(|(a, w)| w * a * a)
                .sum::<f64>()
        })
    };
    let mean = |k: OutputKind| {
        m.get(k)
            .map_or(0.0, |v| v.iter().sum::<f64>() / v.len() as f64)
    };
    let comfort = m.get(OutputKind::SprungAcceleration).map_or(0.0, |v| {
        gv * v
            .iter()
            .zip(grid.comfort_weights())
            .map(|(a, w)| w * a * a)
            .sum::<f64>()
    });
    assemble(integral, mean, comfort, c)
}

/// Metrics from per-output band integrals Gv ∫|H|² df (`integral`),
/// average amplitudes (`mean`) and the sprung acceleration's Wk-weighted
/// integral Gv ∫|Wk·H_a|² df (`comfort`): each metric's [`Measure`](crate::metrics::Measure) evaluated, the one
/// mapping both frequency paths use. A damper's power is c·Gv∫|H_v|² df of the
/// velocity across it ([`velocity_across`]).
pub(crate) fn assemble(
    integral: impl Fn(OutputKind) -> f64,
    mean: impl Fn(OutputKind) -> f64,
    comfort: f64,
    c: DamperCoefficients,
) -> Metrics {
    let power = |role: Role| {
        let coefficient = match role {
            Role::Suspension => c.cs,
            Role::Tyre => c.cu,
            Role::Hvrs => c.ch,
        };
        coefficient * integral(velocity_across(role))
    };
    Metrics::from_parts(power, &integral, mean, comfort)
}

/// The output whose band integral gives the power of a role's damper: the
/// velocity across it.
pub const fn velocity_across(role: Role) -> OutputKind {
    match role {
        Role::Suspension => OutputKind::ShockAbsorberVelocity,
        Role::Tyre => OutputKind::WheelDeformationVelocity,
        Role::Hvrs => OutputKind::HvrsVelocity,
    }
}
