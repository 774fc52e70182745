//! The paper's working probability P(H) and its blend of the HVRS and the
//! traditional suspension (Eqs. 17–24). A heuristic of the paper that mixes
//! two systems' magnitudes, not a physical model: see `docs/model.md`.

use super::grid::FrequencyGrid;
use super::spectral::Magnitudes;
use super::transfer::TransferSet;
use crate::error::{ModelError, Result};
use crate::network::{Network, OutputKind};
use crate::vehicle::Vehicle;
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::brent::BrentOpt;
use std::f64::consts::PI;

/// How the paper's P(H) blend is applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Blend {
    /// The plain linear HVRS model, no blend.
    None,
    /// Sh = |zh − zu|/|zr'|, M the first peak of |sd/zr'| (the default reading).
    #[default]
    Velocity,
    /// Sh = |zh − zu|/|zr|, M the first peak of |sd/zr|.
    Displacement,
}

impl Blend {
    /// The name used in study files.
    pub fn name(self) -> &'static str {
        match self {
            Blend::None => "none",
            Blend::Velocity => "velocity",
            Blend::Displacement => "displacement",
        }
    }
}

/// Damping ratio at which the paper takes M (Table 2: ξ = 0.25).
pub const REFERENCE_XI: f64 = 0.25;

/// A first resonance peak: its frequency (Hz) and amplitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Frequency of the peak, Hz.
    pub frequency_hz: f64,
    /// Amplitude at the peak (s for |sd/zr'|, – for |sd/zr|).
    pub amplitude: f64,
}

/// The paper's M: the first peak of |sd/zr'| (velocity reading) or |sd/zr|
/// (displacement reading) of the traditional suspension at ξ = 0.25.
///
/// Found by a log scan from 0.01 to 1000 Hz for the first local maximum, then
/// Brent's method (argmin) inside the bracketing scan interval.
pub fn reference_peak(vehicle: &Vehicle, reading: Blend) -> Result<Peak> {
    let net = Network::traditional(vehicle, vehicle.shock_absorber_for(REFERENCE_XI))?;
    let set = TransferSet::new(&net);
    let defl = set.output(&net, OutputKind::Deflection)?;
    let by_displacement = reading == Blend::Displacement;
    let amplitude = move |hz: f64| {
        let w = 2.0 * PI * hz;
        let a = set.abs2(&defl, w).sqrt();
        if by_displacement { a * w } else { a }
    };
    first_peak(&amplitude, 0.01, 1000.0, 2000)
}

/// The first local maximum of `f` on [lo, hi] Hz, refined by Brent's method.
pub(crate) fn first_peak(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> Result<Peak> {
    let grid = FrequencyGrid::logarithmic(lo, hi, n)?;
    let hz = grid.hz();
    let v: Vec<f64> = hz.iter().map(|&x| f(x)).collect();
    let i = (1..n - 1)
        .find(|&i| v[i] >= v[i - 1] && v[i] > v[i + 1])
        .ok_or_else(|| ModelError::Search {
            what: "first peak",
            reason: format!("no local maximum between {lo} and {hi} Hz"),
        })?;
    struct Negated<'a>(&'a dyn Fn(f64) -> f64);
    impl CostFunction for Negated<'_> {
        type Param = f64;
        type Output = f64;
        fn cost(&self, p: &f64) -> std::result::Result<f64, argmin::core::Error> {
            Ok(-(self.0)(*p))
        }
    }
    let search_err = |e: argmin::core::Error| ModelError::Search {
        what: "first peak",
        reason: e.to_string(),
    };
    let solver = BrentOpt::new(hz[i - 1], hz[i + 1]).set_tolerance(1e-14, 1e-15);
    let res = Executor::new(Negated(f), solver)
        .configure(|s| s.max_iters(500))
        .run()
        .map_err(search_err)?;
    let frequency_hz = *res
        .state()
        .get_best_param()
        .ok_or_else(|| ModelError::Search {
            what: "first peak",
            reason: "Brent's method returned no point".into(),
        })?;
    Ok(Peak {
        frequency_hz,
        amplitude: f(frequency_hz),
    })
}

/// P(H) = 1 where Sh ≤ Mh, else Mh/Sh.
pub fn probability(sh: f64, mh: f64) -> f64 {
    if sh <= mh { 1.0 } else { mh / sh }
}

/// The readable blend: each amplitude becomes P·|H_HVRS| + (1 − P)·|H_traditional|,
/// the HVRS damper velocity and stroke P·|H_HVRS|. `mh` = u_h·M.
pub fn blend_magnitudes(
    hvrs: &Magnitudes,
    traditional: &Magnitudes,
    grid: &FrequencyGrid,
    reading: Blend,
    mh: f64,
) -> Magnitudes {
    if reading == Blend::None {
        return hvrs.clone();
    }
    let def = hvrs.get(OutputKind::HvrsDeformation).unwrap_or(&[]);
    let p: Vec<f64> = def
        .iter()
        .zip(grid.hz())
        .map(|(&a, &f)| {
            let sh = if reading == Blend::Displacement {
                a * 2.0 * PI * f
            } else {
                a
            };
            probability(sh, mh)
        })
        .collect();
    let mut out = Magnitudes::default();
    for kind in OutputKind::ALL {
        let Some(h) = hvrs.get(kind) else { continue };
        let v = match traditional.get(kind) {
            Some(t) => h
                .iter()
                .zip(t)
                .zip(&p)
                .map(|((h, t), p)| p * h + (1.0 - p) * t)
                .collect(),
            None => h.iter().zip(&p).map(|(h, p)| p * h).collect(),
        };
        out.set(kind, v);
    }
    out
}
