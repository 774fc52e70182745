//! The paper's turning frequencies (Eq. 8): where |zs''/zr'| of two damping
//! ratios cross.

use crate::error::{ModelError, Result};
use crate::frequency::grid::FrequencyGrid;
use crate::frequency::transfer::{Transfer, TransferSet};
use crate::network::{Network, OutputKind};
use crate::vehicle::Vehicle;
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::brent::BrentRoot;
use std::f64::consts::PI;

/// How the tyre damping follows the damping ratio in the comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TyreDamping {
    /// ε = cu/cs held at this value, so cu = ε·cs(ξ) (the paper's dimensionless form).
    RatioFixed(f64),
    /// cu stays the vehicle's.
    Fixed,
}

/// Frequencies (Hz, ascending) in `band` where |zs''/zr'| at ξ₁ and at ξ₃ are
/// equal: a scan of `scan_points` log-spaced points brackets each sign change
/// of the magnitude difference, Brent's method (argmin) refines it.
pub fn turning_frequencies(
    vehicle: &Vehicle,
    xi1: f64,
    xi3: f64,
    tyre: TyreDamping,
    band: (f64, f64),
    scan_points: usize,
) -> Result<Vec<f64>> {
    let set = |xi: f64| -> Result<(TransferSet, Transfer)> {
        let cs = vehicle.shock_absorber_for(crate::error::positive("xi", xi)?);
        let v = match tyre {
            TyreDamping::RatioFixed(eps) => vehicle.with_cu(eps * cs)?,
            TyreDamping::Fixed => *vehicle,
        };
        let net = Network::traditional(&v, cs)?;
        let set = TransferSet::new(&net);
        let t = set.output(&net, OutputKind::SprungAcceleration)?;
        Ok((set, t))
    };
    let ((s1, t1), (s3, t3)) = (set(xi1)?, set(xi3)?);
    let diff = move |hz: f64| {
        let w = 2.0 * PI * hz;
        s1.abs2(&t1, w).sqrt() - s3.abs2(&t3, w).sqrt()
    };
    let grid = FrequencyGrid::logarithmic(band.0, band.1, scan_points)?;
    let hz = grid.hz();
    let values: Vec<f64> = hz.iter().map(|&f| diff(f)).collect();
    let mut roots = Vec::new();
    for i in 0..hz.len() - 1 {
        let (a, b) = (values[i], values[i + 1]);
        if a == 0.0 {
            roots.push(hz[i]);
        } else if a * b < 0.0 {
            roots.push(brent_root(&diff, hz[i], hz[i + 1])?);
        }
    }
    Ok(roots)
}

/// A root of `f` in [lo, hi] (a sign change), by argmin's Brent root finder.
pub(crate) fn brent_root(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64) -> Result<f64> {
    struct Problem<'a>(&'a dyn Fn(f64) -> f64);
    impl CostFunction for Problem<'_> {
        type Param = f64;
        type Output = f64;
        fn cost(&self, p: &f64) -> std::result::Result<f64, argmin::core::Error> {
            Ok((self.0)(*p))
        }
    }
    let err = |reason: String| ModelError::Search {
        what: "turning frequency",
        reason,
    };
    let res = Executor::new(Problem(f), BrentRoot::new(lo, hi, 1e-13))
        .configure(|s| s.param(0.5 * (lo + hi)).max_iters(200))
        .run()
        .map_err(|e| err(e.to_string()))?;
    res.state()
        .get_best_param()
        .copied()
        .ok_or_else(|| err("Brent's method returned no point".into()))
}
