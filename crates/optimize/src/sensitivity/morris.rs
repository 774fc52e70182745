//! Morris's elementary effects (Morris 1991; μ* after Campolongo, Cariboni
//! & Saltelli 2007): r one-at-a-time trajectories on a p-level grid of the
//! unit box, each moving every input once by Δ = p/(2(p − 1)); per input
//! the mean effect μ, the mean absolute effect μ* (with a bootstrap
//! interval) and the effects' standard deviation σ, as
//! `SALib.analyze.morris` computes them.

use super::normal::quantile;
use super::rng::SplitMix64;
use super::{Bootstrap, SensitivityError};
use std::ops::Range;

/// A Morris design: `trajectories` trajectories of `dim` + 1 points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MorrisDesign {
    /// Input dimensions d.
    pub dim: usize,
    /// Trajectories r.
    pub trajectories: usize,
    /// Grid levels p (even).
    pub levels: usize,
}

impl MorrisDesign {
    /// A design, checked: d ≥ 1, r ≥ 2 (σ needs two effects), p even ≥ 2
    /// (only an even p makes every level equally likely).
    pub fn new(dim: usize, trajectories: usize, levels: usize) -> Result<Self, SensitivityError> {
        if dim == 0 {
            return Err(SensitivityError::Dimensions(dim));
        }
        if trajectories < 2 {
            return Err(SensitivityError::Trajectories(trajectories));
        }
        if levels < 2 || levels % 2 == 1 {
            return Err(SensitivityError::Levels(levels));
        }
        Ok(Self {
            dim,
            trajectories,
            levels,
        })
    }

    /// The step Δ = p/(2(p − 1)), in the unit box.
    pub fn delta(&self) -> f64 {
        self.levels as f64 / (2.0 * (self.levels as f64 - 1.0))
    }

    /// Rows (model evaluations): r·(d + 1).
    pub fn len(&self) -> usize {
        self.trajectories * (self.dim + 1)
    }

    /// Always false: a design has at least two trajectories.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Trajectory `t` for `seed`: a base point x* on the grid levels
    /// {0, 1/(p−1), …, 1 − Δ}, a random direction per input (a falling
    /// input starts at x*ᵢ + Δ) and a random order; point k + 1 is point k
    /// with input order[k] moved by ±Δ. Drawn from its own stream, so a
    /// trajectory is the same whichever shard holds it.
    fn trajectory(&self, t: usize, seed: u64) -> Vec<Vec<f64>> {
        let (d, p) = (self.dim, self.levels);
        let delta = self.delta();
        let mut g = SplitMix64::new(seed, t as u64);
        let mut x: Vec<f64> = (0..d)
            .map(|_| g.below(p / 2) as f64 / (p - 1) as f64)
            .collect();
        let up: Vec<bool> = (0..d).map(|_| g.below(2) == 1).collect();
        let mut order: Vec<usize> = (0..d).collect();
        for i in (1..d).rev() {
            order.swap(i, g.below(i + 1));
        }
        for i in 0..d {
            if !up[i] {
                x[i] += delta;
            }
        }
        let mut out = Vec::with_capacity(d + 1);
        out.push(x.clone());
        for &i in &order {
            x[i] += if up[i] { delta } else { -delta };
            // Keep the grid's levels exact at the box's edges.
            x[i] = x[i].clamp(0.0, 1.0);
            out.push(x.clone());
        }
        out
    }

    /// Rows `range` of the design in the unit box (trajectory after
    /// trajectory).
    pub fn rows(&self, range: Range<usize>, seed: u64) -> Vec<Vec<f64>> {
        if range.is_empty() {
            return Vec::new();
        }
        let per = self.dim + 1;
        let (first, last) = (range.start / per, (range.end - 1) / per);
        let points: Vec<Vec<f64>> = (first..=last)
            .flat_map(|t| self.trajectory(t, seed))
            .collect();
        let off = first * per;
        points[range.start - off..range.end - off].to_vec()
    }
}

/// The Morris measures of one output, per input.
#[derive(Debug, Clone, PartialEq)]
pub struct MorrisIndices {
    /// μ: the mean elementary effect (output unit per unit of the
    /// normalised input).
    pub mu: Vec<f64>,
    /// μ*: the mean absolute elementary effect.
    pub mu_star: Vec<f64>,
    /// Half-width of μ*'s bootstrap interval.
    pub mu_star_conf: Vec<f64>,
    /// σ: the effects' standard deviation (ddof 1): nonlinearity or
    /// interaction.
    pub sigma: Vec<f64>,
}

/// The elementary effects of outputs `y` at rows `x` (trajectory after
/// trajectory, as [`MorrisDesign::rows`] gives them; any affine scaling of
/// the box is fine, only which input moved and its direction are read):
/// `effects[i][t]` = ±(y_{k+1} − y_k)/Δ, + when input i rose.
pub fn effects(
    design: &MorrisDesign,
    x: &[Vec<f64>],
    y: &[f64],
) -> Result<Vec<Vec<f64>>, SensitivityError> {
    let (d, per) = (design.dim, design.dim + 1);
    if y.len() != design.len() || x.len() != design.len() {
        return Err(SensitivityError::Outputs {
            got: y.len().min(x.len()),
            want: design.len(),
        });
    }
    if let Some(row) = y.iter().position(|v| !v.is_finite()) {
        return Err(SensitivityError::NotFinite { row });
    }
    let delta = design.delta();
    let mut ee = vec![vec![f64::NAN; design.trajectories]; d];
    // t numbers the trajectory's rows in x and, in ee, the effect of whichever
    // input moved; no single slice to iterate.
    #[allow(clippy::needless_range_loop)]
    for t in 0..design.trajectories {
        for k in 0..d {
            let (r0, r1) = (t * per + k, t * per + k + 1);
            let moved: Vec<usize> = (0..d).filter(|&i| x[r1][i] != x[r0][i]).collect();
            let [i] = moved[..] else {
                return Err(SensitivityError::NotOneAtATime { row: r1 });
            };
            if !ee[i][t].is_nan() {
                return Err(SensitivityError::NotOneAtATime { row: r1 });
            }
            let dy = y[r1] - y[r0];
            ee[i][t] = if x[r1][i] > x[r0][i] { dy } else { -dy } / delta;
        }
    }
    Ok(ee)
}

/// μ, μ*, σ and μ*'s bootstrap interval (the r effects of each input
/// resampled `boot.resamples` times with replacement from `boot.seed`;
/// half-width z·sd of the resampled μ*) of outputs `y` at rows `x`.
pub fn analyse(
    design: &MorrisDesign,
    x: &[Vec<f64>],
    y: &[f64],
    boot: &Bootstrap,
) -> Result<MorrisIndices, SensitivityError> {
    boot.check()?;
    let ee = effects(design, x, y)?;
    let r = design.trajectories as f64;
    let z = quantile(0.5 + boot.confidence / 2.0);
    let mut g = SplitMix64::new(boot.seed, 0);
    let mut out = MorrisIndices {
        mu: Vec::new(),
        mu_star: Vec::new(),
        mu_star_conf: Vec::new(),
        sigma: Vec::new(),
    };
    for e in &ee {
        let mu = e.iter().sum::<f64>() / r;
        out.mu.push(mu);
        out.mu_star.push(e.iter().map(|v| v.abs()).sum::<f64>() / r);
        out.sigma
            .push((e.iter().map(|v| (v - mu).powi(2)).sum::<f64>() / (r - 1.0)).sqrt());
        let resampled: Vec<f64> = (0..boot.resamples)
            .map(|_| (0..e.len()).map(|_| e[g.below(e.len())].abs()).sum::<f64>() / r)
            .collect();
        let n = resampled.len() as f64;
        let m = resampled.iter().sum::<f64>() / n;
        let sd = (resampled.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        out.mu_star_conf.push(z * sd);
    }
    Ok(out)
}

/// The Morris measures of `f` over the unit box.
pub fn indices_of<F>(
    f: F,
    design: &MorrisDesign,
    seed: u64,
    boot: &Bootstrap,
) -> Result<MorrisIndices, SensitivityError>
where
    F: Fn(&[f64]) -> f64,
{
    let x = design.rows(0..design.len(), seed);
    let y: Vec<f64> = x.iter().map(|x| f(x)).collect();
    analyse(design, &x, &y, boot)
}
