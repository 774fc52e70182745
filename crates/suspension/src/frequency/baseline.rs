//! The previous fast path, kept as the benchmark's baseline and as a second
//! independent polynomial path in the tests: band sums of |H|² and |H| for
//! a traditional/HVRS pair in one pass over the grid, every output's |H|²
//! evaluated at every frequency from the x = ω² polynomials of
//! [`TransferSet`] (the moments kernel in [`super::fast`] replaces it).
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
use crate::network::{OutputKind, PerOutput};

const KINDS: usize = OutputKind::COUNT;
/// Outputs whose average amplitude is a metric (acceleration, load, deflection).
const AVERAGED: usize = 3;
const DEFORMATION: usize = OutputKind::HvrsDeformation.index();
const HVRS_ONLY: [usize; 2] = [OutputKind::HvrsVelocity.index(), DEFORMATION];

type Block = [f64; LANES];

/// Σ w·|H|² (trapezoid, Hz) per output, and Σ |H|/N of the averaged ones.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BandSums {
    /// Σ wᵢ |H(fᵢ)|², (unit/(m/s))²·Hz.
    pub squares: PerOutput<f64>,
    /// Σ |H(fᵢ)| / N of acceleration, dynamic load and deflection.
    pub means: [f64; AVERAGED],
    /// Σ wᵢ |Wk(fᵢ)|² |H_a(fᵢ)|² of the sprung acceleration (ISO 2631-1's
    /// vertical comfort weighting), (m/s²/(m/s))²·Hz; NaN where not
    /// computed ([`super::fast::Needs::comfort`]; the baseline kernel never
    /// computes it).
    pub comfort: f64,
}

impl BandSums {
    /// A network's sums left out: every one NaN.
    pub const NOT_COMPUTED: Self = Self {
        squares: PerOutput::splat(f64::NAN),
        means: [f64::NAN; AVERAGED],
        comfort: f64::NAN,
    };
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

/// One network's polynomials, flattened for the loop.
struct Plan<'a> {
    den: &'a [f64],
    /// Base |N|² coefficients and whether the denominator keeps a factor s.
    bases: Vec<(&'a [f64], bool)>,
    /// Per output: (base index, multiplier |m|² coefficients); `None` if absent.
    outputs: [Option<(usize, &'a [f64])>; KINDS],
}

impl<'a> Plan<'a> {
    fn new(set: &'a TransferSet) -> Self {
        let mut outputs = [None; KINDS];
        for kind in OutputKind::ALL {
            outputs[kind.index()] = set
                .factored(kind)
                .map(|f| (f.base, f.multiplier_abs2.coeffs()));
        }
        Self {
            den: set.determinant_abs2.coeffs(),
            bases: set
                .bases()
                .iter()
                .map(|b| (b.numerator_abs2.coeffs(), b.over_s))
                .collect(),
            outputs,
        }
    }

    /// The longest coefficient list.
    fn max_len(&self) -> usize {
        self.bases
            .iter()
            .map(|b| b.0.len())
            .chain(self.outputs.iter().flatten().map(|o| o.1.len()))
            .fold(self.den.len(), usize::max)
    }
}

/// Per-lane accumulators of one network.
struct Accumulator {
    squares: [Block; KINDS],
    means: [Block; AVERAGED],
}

impl Accumulator {
    fn new() -> Self {
        Self {
            squares: [[0.0; LANES]; KINDS],
            means: [[0.0; LANES]; AVERAGED],
        }
    }

    /// Evaluates |H|² of every output of `plan` on one block into `h2`, and accumulates.
    #[inline(always)]
    fn block(
        &mut self,
        plan: &Plan,
        pw: &[Block],
        inv_x: &Block,
        w: &Block,
        wm: &Block,
        h2: &mut [Block; KINDS],
    ) {
        let den = eval_powers(plan.den, pw);
        let mut inv = [0.0; LANES];
        let mut inv_s = [0.0; LANES];
        for l in 0..LANES {
            inv[l] = 1.0 / den[l];
            inv_s[l] = inv[l] * inv_x[l];
        }
        let mut base = [[0.0; LANES]; MAX_BASES];
        for (b, &(c, over_s)) in base.iter_mut().zip(&plan.bases) {
            let v = eval_powers(c, pw);
            let scale = if over_s { &inv_s } else { &inv };
            for l in 0..LANES {
                b[l] = v[l] * scale[l];
            }
        }
        for k in 0..KINDS {
            let Some((j, mult)) = plan.outputs[k] else {
                continue;
            };
            let out = &mut h2[k];
            if mult == [1.0] {
                *out = base[j];
            } else {
                let m = eval_powers(mult, pw);
                for l in 0..LANES {
                    out[l] = base[j][l] * m[l];
                }
            }
            let sq = &mut self.squares[k];
            for l in 0..LANES {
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

    fn reduce(&self) -> BandSums {
        let mut s = BandSums {
            squares: PerOutput::from_fn(|k| self.squares[k.index()].iter().sum()),
            comfort: f64::NAN,
            ..BandSums::default()
        };
        for k in 0..AVERAGED {
            s.means[k] = self.means[k].iter().sum();
        }
        s
    }
}

/// Most distinct base motions a network may have in the fast path (one per output).
const MAX_BASES: usize = KINDS;

/// Band sums of the traditional suspension, the HVRS and the blend, in one pass.
///
/// `mh` = u_h·M is the blend's amplitude limit (ignored with [`Blend::None`]).
/// On x86-64 processors with AVX2 the same code runs with 256-bit vectors
/// (no FMA, so every lane computes exactly what the portable build computes:
/// results are bitwise identical, see [`pair_sums_portable`]).
pub fn pair_sums(
    traditional: &TransferSet,
    hvrs: &TransferSet,
    grid: &FrequencyGrid,
    blend: Blend,
    mh: f64,
) -> PairSums {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor supports AVX2, checked just above.
        return unsafe { pair_sums_avx2(traditional, hvrs, grid, blend, mh) };
    }
    pair_sums_portable(traditional, hvrs, grid, blend, mh)
}

/// [`pair_sums`] compiled for the baseline instruction set only.
pub fn pair_sums_portable(
    traditional: &TransferSet,
    hvrs: &TransferSet,
    grid: &FrequencyGrid,
    blend: Blend,
    mh: f64,
) -> PairSums {
    kernel(traditional, hvrs, grid, blend, mh)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn pair_sums_avx2(
    traditional: &TransferSet,
    hvrs: &TransferSet,
    grid: &FrequencyGrid,
    blend: Blend,
    mh: f64,
) -> PairSums {
    kernel(traditional, hvrs, grid, blend, mh)
}

#[inline(always)]
fn kernel(
    traditional: &TransferSet,
    hvrs: &TransferSet,
    grid: &FrequencyGrid,
    blend: Blend,
    mh: f64,
) -> PairSums {
    let (pt, ph) = (Plan::new(traditional), Plan::new(hvrs));
    let mut at = Accumulator::new();
    let mut ah = Accumulator::new();
    let powers = pt.max_len().max(ph.max_len()).max(1);
    let mut pw = vec![[1.0; LANES]; powers];
    let mut ht = [[0.0; LANES]; KINDS];
    let mut hh = [[0.0; LANES]; KINDS];
    let mut corrections = Corrections {
        squares: [0.0; KINDS],
        means: [0.0; AVERAGED],
        points: 0,
    };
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
        fill_powers(&mut pw, &x);
        at.block(&pt, &pw, &ix, &w, &wm, &mut ht);
        ah.block(&ph, &pw, &ix, &w, &wm, &mut hh);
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
        corrections.block(mh, mh2, &sh2, &w, &wm, &hh, &ht);
    }
    let traditional = at.reduce();
    let hvrs = ah.reduce();
    let mut blended = hvrs;
    if blend != Blend::None {
        for k in 0..KINDS {
            blended.squares[OutputKind::ALL[k]] += corrections.squares[k];
        }
        for k in 0..AVERAGED {
            blended.means[k] += corrections.means[k];
        }
    }
    PairSums {
        traditional,
        hvrs,
        blended,
        blended_points: corrections.points,
    }
}

/// xᵏ per lane into `pw[k]`, k ≥ 1 (`pw[0]` stays 1).
#[inline(always)]
fn fill_powers(pw: &mut [Block], x: &Block) {
    for k in 1..pw.len() {
        let (lo, hi) = pw.split_at_mut(k);
        for l in 0..LANES {
            hi[0][l] = lo[k - 1][l] * x[l];
        }
    }
}

/// The blend's corrections to the HVRS sums, over the points where P < 1.
struct Corrections {
    squares: [f64; KINDS],
    means: [f64; AVERAGED],
    points: usize,
}

impl Corrections {
    /// Adds the lanes of a block where Sh² > Mh² (`sh2`, `mh2`; P = Mh/Sh)
    /// and the weight w̄ is positive: each amplitude P·|H_HVRS| + (1 − P)·
    /// |H_traditional| (`hh`, `ht` the |H|²), the HVRS's own P·|H_HVRS|.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn block(
        &mut self,
        mh: f64,
        mh2: f64,
        sh2: &Block,
        w: &Block,
        wm: &Block,
        hh: &[Block; KINDS],
        ht: &[Block; KINDS],
    ) {
        for l in 0..LANES {
            if !(sh2[l] > mh2 && wm[l] > 0.0) {
                continue;
            }
            self.points += 1;
            let p = mh / sh2[l].sqrt();
            for k in 0..KINDS {
                if HVRS_ONLY.contains(&k) {
                    self.squares[k] += w[l] * (p * p - 1.0) * hh[k][l];
                    continue;
                }
                let h = hh[k][l].sqrt();
                let bl = p * h + (1.0 - p) * ht[k][l].sqrt();
                self.squares[k] += w[l] * (bl * bl - hh[k][l]);
                if k < AVERAGED {
                    self.means[k] += wm[l] * (bl - h);
                }
            }
        }
    }
}
