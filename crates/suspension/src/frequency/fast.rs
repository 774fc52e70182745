//! The fast path: band sums of |H|² and |H| for a traditional/HVRS pair in
//! one pass over the grid, from the x = ω² polynomials of [`TransferSet`].
//!
//! Frequencies are processed in blocks of [`LANES`] with per-lane
//! accumulators, so the inner loops have a fixed length and vectorise. The
//! P(H) blend is computed only in blocks where some lane has P < 1; elsewhere
//! the blended integrand equals the HVRS one exactly, so the blended sums are
//! the HVRS sums plus the corrections of those lanes.

// Explicit lane indices over fixed-size blocks are the idiom the
// auto-vectoriser turns into packed arithmetic; iterator chains over several
// arrays at once obscure that.
#![allow(clippy::needless_range_loop)]

use super::blend::Blend;
use super::grid::{FrequencyGrid, LANES};
use super::transfer::TransferSet;
use crate::network::OutputKind;

const KINDS: usize = 7;
/// Outputs whose average amplitude is a metric (acceleration, load, deflection).
const AVERAGED: usize = 3;
const DEFORMATION: usize = OutputKind::HvrsDeformation as usize;
const HVRS_ONLY: [usize; 2] = [OutputKind::HvrsVelocity as usize, DEFORMATION];

type Block = [f64; LANES];

/// Σ w·|H|² (trapezoid, Hz) and Σ |H|/N per output, in [`OutputKind::ALL`] order.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BandSums {
    /// Σ wᵢ |H(fᵢ)|², (unit/(m/s))²·Hz.
    pub squares: [f64; KINDS],
    /// Σ |H(fᵢ)| / N.
    pub means: [f64; AVERAGED],
}

/// Band sums of a pair and of its blend.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairSums {
    /// The traditional suspension.
    pub traditional: BandSums,
    /// The unblended HVRS.
    pub hvrs: BandSums,
    /// The blended HVRS (equal to `hvrs` when the blend is off).
    pub blended: BandSums,
    /// Number of grid points at which P(H) < 1.
    pub blended_points: usize,
}

/// Σ cₖ xᵏ from precomputed powers `pw[k] = xᵏ`: independent products and two
/// partial sums, so the evaluation is not one long multiply-add dependency
/// chain (as Horner's rule is) and many polynomials share the powers.
#[inline(always)]
fn eval_powers(c: &[f64], pw: &[Block]) -> Block {
    let mut even = [0.0; LANES];
    let mut odd = [0.0; LANES];
    let mut pairs = c.chunks_exact(2);
    for (k, pair) in pairs.by_ref().enumerate() {
        let (p0, p1) = (&pw[2 * k], &pw[2 * k + 1]);
        for l in 0..LANES {
            even[l] += pair[0] * p0[l];
            odd[l] += pair[1] * p1[l];
        }
    }
    if let [last] = pairs.remainder() {
        let p = &pw[c.len() - 1];
        for l in 0..LANES {
            even[l] += last * p[l];
        }
    }
    for l in 0..LANES {
        even[l] += odd[l];
    }
    even
}

/// Per-lane accumulators of one network, and its outputs flattened for the loop.
struct Accumulator<'a> {
    den: &'a [f64],
    outputs: Vec<(usize, &'a [f64], bool)>,
    squares: [Block; KINDS],
    means: [Block; AVERAGED],
}

impl<'a> Accumulator<'a> {
    fn new(set: &'a TransferSet) -> Self {
        let outputs = OutputKind::ALL
            .iter()
            .enumerate()
            .filter_map(|(k, kind)| {
                set.get(*kind)
                    .map(|t| (k, t.numerator_abs2.coeffs(), t.over_s))
            })
            .collect();
        Self {
            den: set.determinant_abs2.coeffs(),
            outputs,
            squares: [[0.0; LANES]; KINDS],
            means: [[0.0; LANES]; AVERAGED],
        }
    }

    /// Evaluates |H|² of every output on one block into `h2`, and accumulates.
    #[inline(always)]
    fn block(
        &mut self,
        pw: &[Block],
        inv_x: &Block,
        w: &Block,
        wm: &Block,
        h2: &mut [Block; KINDS],
    ) {
        let den = eval_powers(self.den, pw);
        let mut inv = [0.0; LANES];
        let mut inv_s = [0.0; LANES];
        for l in 0..LANES {
            inv[l] = 1.0 / den[l];
            inv_s[l] = inv[l] * inv_x[l];
        }
        for &(k, num, over_s) in &self.outputs {
            let scale = if over_s { &inv_s } else { &inv };
            let v = eval_powers(num, pw);
            let out = &mut h2[k];
            let sq = &mut self.squares[k];
            for l in 0..LANES {
                out[l] = v[l] * scale[l];
                sq[l] += w[l] * out[l];
            }
            if k < AVERAGED {
                let mean = &mut self.means[k];
                for l in 0..LANES {
                    mean[l] += wm[l] * out[l].sqrt();
                }
            }
        }
    }

    /// The longest coefficient list of this network.
    fn max_len(&self) -> usize {
        self.outputs
            .iter()
            .map(|o| o.1.len())
            .fold(self.den.len(), usize::max)
    }

    fn reduce(&self) -> BandSums {
        let mut s = BandSums::default();
        for k in 0..KINDS {
            s.squares[k] = self.squares[k].iter().sum();
        }
        for k in 0..AVERAGED {
            s.means[k] = self.means[k].iter().sum();
        }
        s
    }
}

/// Band sums of the traditional suspension, the HVRS and the blend, in one pass.
///
/// `mh` = u_h·M is the blend's amplitude limit (ignored with [`Blend::None`]).
pub fn pair_sums(
    traditional: &TransferSet,
    hvrs: &TransferSet,
    grid: &FrequencyGrid,
    blend: Blend,
    mh: f64,
) -> PairSums {
    let mut at = Accumulator::new(traditional);
    let mut ah = Accumulator::new(hvrs);
    let powers = at.max_len().max(ah.max_len()).max(1);
    let mut pw = vec![[1.0; LANES]; powers];
    let mut ht = [[0.0; LANES]; KINDS];
    let mut hh = [[0.0; LANES]; KINDS];
    let mut corr = BandSums::default();
    let mut blended_points = 0;
    let mh2 = mh * mh;
    let blocks = grid.x.len() / LANES;
    let chunk = |v: &[f64], b: usize| -> Block {
        let mut out = [0.0; LANES];
        out.copy_from_slice(&v[b * LANES..(b + 1) * LANES]);
        out
    };
    for b in 0..blocks {
        let x = chunk(&grid.x, b);
        let ix = chunk(&grid.inv_x, b);
        let w = chunk(&grid.trapezoid, b);
        let wm = chunk(&grid.mean, b);
        for k in 1..powers {
            let (lo, hi) = pw.split_at_mut(k);
            for l in 0..LANES {
                hi[0][l] = lo[k - 1][l] * x[l];
            }
        }
        at.block(&pw, &ix, &w, &wm, &mut ht);
        ah.block(&pw, &ix, &w, &wm, &mut hh);
        if blend == Blend::None {
            continue;
        }
        // Sh² per lane; P < 1 where Sh² > Mh².
        let mut sh2 = hh[DEFORMATION];
        if blend == Blend::Displacement {
            for l in 0..LANES {
                sh2[l] *= x[l];
            }
        }
        if !sh2.iter().zip(&wm).any(|(s, m)| *s > mh2 && *m > 0.0) {
            continue;
        }
        for l in 0..LANES {
            if !(sh2[l] > mh2 && wm[l] > 0.0) {
                continue;
            }
            blended_points += 1;
            let p = mh / sh2[l].sqrt();
            for k in 0..KINDS {
                if HVRS_ONLY.contains(&k) {
                    corr.squares[k] += w[l] * (p * p - 1.0) * hh[k][l];
                    continue;
                }
                let h = hh[k][l].sqrt();
                let bl = p * h + (1.0 - p) * ht[k][l].sqrt();
                corr.squares[k] += w[l] * (bl * bl - hh[k][l]);
                if k < AVERAGED {
                    corr.means[k] += wm[l] * (bl - h);
                }
            }
        }
    }
    let traditional = at.reduce();
    let hvrs = ah.reduce();
    let mut blended = hvrs;
    if blend != Blend::None {
        for k in 0..KINDS {
            blended.squares[k] += corr.squares[k];
        }
        for k in 0..AVERAGED {
            blended.means[k] += corr.means[k];
        }
    }
    PairSums {
        traditional,
        hvrs,
        blended,
        blended_points,
    }
}
