//! Variance-based indices from a Saltelli design: first order after
//! Saltelli et al. (2010), total after Jansen (1999), second order after
//! Saltelli (2002), with bootstrap intervals, on outputs standardised as
//! SALib standardises them (`SALib.analyze.sobol`), so that SALib given
//! our sample's outputs returns our indices.

use super::normal::quantile;
use super::rng::SplitMix64;
use super::{Bootstrap, SensitivityError};
use rayon::prelude::*;
use std::ops::Range;

/// The Saltelli design of `base` points of a scrambled Sobol' sequence in
/// 2·`dim` dimensions: row block j holds A_j (the first `dim` coordinates
/// of point j), then AB_j⁽ⁱ⁾ (A_j with coordinate i from B_j) for each i,
/// then with second order BA_j⁽ⁱ⁾ (B_j with coordinate i from A_j), then
/// B_j (the last `dim` coordinates): SALib's order (`SALib.sample.sobol`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SaltelliDesign {
    /// Input dimensions d.
    pub dim: usize,
    /// Base points N (a power of two: Sobol' points balance only in such
    /// numbers, SALib's issue 414).
    pub base: usize,
    /// Whether the BA⁽ⁱ⁾ rows for second-order indices are in the design.
    pub second_order: bool,
}

/// The most input dimensions: the Sobol' generator has 256 dimensions and
/// a design takes two per input.
pub const MAX_DIM: usize = 128;

impl SaltelliDesign {
    /// A design, checked: 1 ≤ dim ≤ [`MAX_DIM`], base a power of two ≥ 2.
    pub fn new(dim: usize, base: usize, second_order: bool) -> Result<Self, SensitivityError> {
        if dim == 0 || dim > MAX_DIM {
            return Err(SensitivityError::Dimensions(dim));
        }
        if base < 2 || !base.is_power_of_two() || base > pareto_search::sample::SOBOL_MAX {
            return Err(SensitivityError::Base(base));
        }
        Ok(Self {
            dim,
            base,
            second_order,
        })
    }

    /// Rows per base point: d + 2, or 2d + 2 with second order.
    pub fn step(&self) -> usize {
        if self.second_order {
            2 * self.dim + 2
        } else {
            self.dim + 2
        }
    }

    /// Rows (model evaluations) of the whole design.
    pub fn len(&self) -> usize {
        self.base * self.step()
    }

    /// Always false: a design has at least 2·3 rows.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Rows `range` of the design in the unit box, scrambled by `seed`;
    /// row i is the same whichever range holds it.
    pub fn rows(&self, range: Range<usize>, seed: u64) -> Vec<Vec<f64>> {
        if range.is_empty() {
            return Vec::new();
        }
        let (d, step) = (self.dim, self.step());
        let first = range.start / step;
        let last = (range.end - 1) / step;
        let base = pareto_search::sample::sobol_range(first..last + 1, 2 * d, seed);
        range
            .map(|r| {
                let p = &base[r / step - first];
                let (a, b) = p.split_at(d);
                match r % step {
                    0 => a.to_vec(),
                    k if k == step - 1 => b.to_vec(),
                    k if k <= d => {
                        let mut x = a.to_vec();
                        x[k - 1] = b[k - 1];
                        x
                    }
                    k => {
                        let mut x = b.to_vec();
                        x[k - 1 - d] = a[k - 1 - d];
                        x
                    }
                }
            })
            .collect()
    }
}

/// The indices of one output.
#[derive(Debug, Clone, PartialEq)]
pub struct SobolIndices {
    /// First-order indices Sᵢ, in input order.
    pub s1: Vec<f64>,
    /// Half-widths of their bootstrap intervals.
    pub s1_conf: Vec<f64>,
    /// Total indices S_Tᵢ.
    pub st: Vec<f64>,
    /// Half-widths of their bootstrap intervals.
    pub st_conf: Vec<f64>,
    /// Second-order indices Sᵢⱼ for i < j, row-major over the pairs
    /// (0,1), (0,2), …, (d−2,d−1), when the design has them.
    pub s2: Option<Vec<f64>>,
    /// Half-widths of their bootstrap intervals.
    pub s2_conf: Option<Vec<f64>>,
    /// The output's variance over the A and B rows (before standardising,
    /// in the output's unit squared): zero for an output constant over the
    /// box, whose indices are then all zero.
    pub variance: f64,
}

/// The pairs (i, j), i < j, of `d` inputs in [`SobolIndices::s2`]'s order.
pub fn pairs(d: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..d).flat_map(move |i| (i + 1..d).map(move |j| (i, j)))
}

/// The A, B, AB⁽ⁱ⁾ and BA⁽ⁱ⁾ columns of a design's outputs.
struct Columns {
    a: Vec<f64>,
    b: Vec<f64>,
    ab: Vec<Vec<f64>>,
    ba: Vec<Vec<f64>>,
}

impl Columns {
    fn of(design: &SaltelliDesign, y: &[f64]) -> Self {
        let (d, step) = (design.dim, design.step());
        let col = |k: usize| {
            y.iter()
                .skip(k)
                .step_by(step)
                .copied()
                .collect::<Vec<f64>>()
        };
        Self {
            a: col(0),
            b: col(step - 1),
            ab: (1..=d).map(col).collect(),
            ba: if design.second_order {
                (d + 1..=2 * d).map(col).collect()
            } else {
                Vec::new()
            },
        }
    }
}

/// The estimators on the rows `rows` (all of them, or a bootstrap
/// resample), as SALib computes them: variance over the rows' A and B
/// values (ddof 0).
struct Estimate<'a> {
    c: &'a Columns,
    rows: &'a [usize],
    var: f64,
}

impl<'a> Estimate<'a> {
    fn new(c: &'a Columns, rows: &'a [usize]) -> Self {
        let n = rows.len() as f64;
        let mean = rows.iter().map(|&r| c.a[r] + c.b[r]).sum::<f64>() / (2.0 * n);
        let var = rows
            .iter()
            .map(|&r| (c.a[r] - mean).powi(2) + (c.b[r] - mean).powi(2))
            .sum::<f64>()
            / (2.0 * n);
        Self { c, rows, var }
    }

    fn mean(&self, f: impl Fn(usize) -> f64) -> f64 {
        self.rows.iter().map(|&r| f(r)).sum::<f64>() / self.rows.len() as f64
    }

    /// Saltelli 2010: mean(B·(ABᵢ − A)) / V.
    fn first(&self, i: usize) -> f64 {
        if self.var == 0.0 {
            return 0.0;
        }
        let c = self.c;
        self.mean(|r| c.b[r] * (c.ab[i][r] - c.a[r])) / self.var
    }

    /// Jansen 1999: mean((A − ABᵢ)²) / 2V.
    fn total(&self, i: usize) -> f64 {
        if self.var == 0.0 {
            return 0.0;
        }
        let c = self.c;
        0.5 * self.mean(|r| (c.a[r] - c.ab[i][r]).powi(2)) / self.var
    }

    /// Saltelli 2002: mean(BAᵢ·ABⱼ − A·B) / V − Sᵢ − Sⱼ.
    fn second(&self, i: usize, j: usize) -> f64 {
        if self.var == 0.0 {
            return 0.0;
        }
        let c = self.c;
        self.mean(|r| c.ba[i][r] * c.ab[j][r] - c.a[r] * c.b[r]) / self.var
            - self.first(i)
            - self.first(j)
    }
}

/// The sample standard deviation (ddof 1).
fn std1(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}

/// The indices of outputs `y`, one per row of `design` in its order, with
/// bootstrap intervals: `boot.resamples` resamples of the N base rows
/// (drawn with replacement from `boot.seed`, the same for every input),
/// each interval z·sd of the resampled estimates, z = Φ⁻¹(½ + confidence/2).
/// Outputs are standardised first ((y − ȳ)/sd over every row, as SALib
/// does); every output must be finite.
pub fn analyse(
    design: &SaltelliDesign,
    y: &[f64],
    boot: &Bootstrap,
) -> Result<SobolIndices, SensitivityError> {
    boot.check()?;
    if y.len() != design.len() {
        return Err(SensitivityError::Outputs {
            got: y.len(),
            want: design.len(),
        });
    }
    if let Some(row) = y.iter().position(|v| !v.is_finite()) {
        return Err(SensitivityError::NotFinite { row });
    }
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let sd = (y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    let standard: Vec<f64> = if sd > 0.0 {
        y.iter().map(|v| (v - mean) / sd).collect()
    } else {
        vec![0.0; y.len()]
    };
    let c = Columns::of(design, &standard);
    let raw = Columns::of(design, y);
    let all: Vec<usize> = (0..design.base).collect();
    let whole = Estimate::new(&c, &all);
    let d = design.dim;
    let resamples: Vec<Vec<usize>> = {
        let mut g = SplitMix64::new(boot.seed, 0);
        (0..boot.resamples)
            .map(|_| (0..design.base).map(|_| g.below(design.base)).collect())
            .collect()
    };
    let z = quantile(0.5 + boot.confidence / 2.0);
    // Each resample's estimates, in parallel (each is independent, so the
    // result does not depend on the thread count).
    let estimates: Vec<Vec<f64>> = resamples
        .par_iter()
        .map(|rows| {
            let e = Estimate::new(&c, rows);
            let mut v: Vec<f64> = (0..d).map(|i| e.first(i)).collect();
            v.extend((0..d).map(|i| e.total(i)));
            if design.second_order {
                v.extend(pairs(d).map(|(i, j)| e.second(i, j)));
            }
            v
        })
        .collect();
    let conf = |k: usize| {
        let column: Vec<f64> = estimates.iter().map(|e| e[k]).collect();
        z * std1(&column)
    };
    let npairs = d * d.saturating_sub(1) / 2;
    Ok(SobolIndices {
        s1: (0..d).map(|i| whole.first(i)).collect(),
        s1_conf: (0..d).map(conf).collect(),
        st: (0..d).map(|i| whole.total(i)).collect(),
        st_conf: (d..2 * d).map(conf).collect(),
        s2: design
            .second_order
            .then(|| pairs(d).map(|(i, j)| whole.second(i, j)).collect()),
        s2_conf: design
            .second_order
            .then(|| (2 * d..2 * d + npairs).map(conf).collect()),
        variance: Estimate::new(&raw, &all).var,
    })
}

/// The indices of `f` over the unit box: the design's rows evaluated in
/// parallel, then [`analyse`]d (scrambled by `seed`).
pub fn indices_of<F>(
    f: F,
    design: &SaltelliDesign,
    seed: u64,
    boot: &Bootstrap,
) -> Result<SobolIndices, SensitivityError>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    let x = design.rows(0..design.len(), seed);
    let y: Vec<f64> = x.par_iter().map(|x| f(x)).collect();
    analyse(design, &y, boot)
}
