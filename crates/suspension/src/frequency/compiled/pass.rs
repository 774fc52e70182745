//! One network's pass over the grid, strip by strip: D and 1/D, the
//! moments, the means and (for the HVRS with a blend) the blend's
//! corrections.

// Explicit lane indices over fixed-size blocks are the idiom the
// auto-vectoriser turns into packed arithmetic.
#![allow(clippy::needless_range_loop)]

use super::block::{at, determinant, numerator, total};
use super::closed_form::{Coefficients, horner};
use super::corrections::{BlendPlan, Corrections, TEST, any_positive, blend_block};
use super::{ACCEL, AVERAGED, Block};
use crate::frequency::baseline::BandSums;
use crate::frequency::grid::{FrequencyGrid, LANES, POWERS};
use crate::network::PerOutput;

/// One network's pass: the moments M₁ … M_M, the comfort moments (the same
/// with the weights times |Wk|², when asked), the average amplitudes and
/// the blend's corrections, summed over the lanes.
pub(super) struct Pass<const M: usize> {
    pub(super) moments: [f64; M],
    pub(super) comfort: Option<[f64; M]>,
    pub(super) means: [f64; AVERAGED],
    pub(super) corrections: Corrections,
}

/// The average amplitudes of one block: Σ w̄·|H| of the first outputs.
#[inline(always)]
fn means_block<const R: usize, const I: usize, const M: usize>(
    net: &Coefficients<R, I, M>,
    x: &Block,
    wm: &Block,
    inv: &Block,
    a: &mut [Block; AVERAGED],
) {
    for k in 0..AVERAGED {
        let p = numerator(&net.out[k], x);
        for l in 0..LANES {
            a[k][l] += wm[l] * (p[l] * inv[l]).sqrt();
        }
    }
}

/// Blocks per strip of a pass (even, so that the pairs of a division stay
/// inside a strip): D and 1/D of a strip live on the stack.
const STRIP: usize = 32;

/// One network's pass over the grid, strip by strip: D and 1/D, two blocks
/// per division; then each moment as one dot product over the strip (its
/// accumulator stays in registers); the blend test per block and, where it
/// flags a lane, the blend; the means (`MEANS`); with `comfort`, the
/// moments again with the comfort-weighted powers (`grid.powers_wk`).
#[inline(always)]
pub(super) fn pass<const R: usize, const I: usize, const M: usize, const MEANS: bool>(
    net: &Coefficients<R, I, M>,
    grid: &FrequencyGrid,
    blend: Option<&BlendPlan>,
    comfort: bool,
) -> Pass<M> {
    let mut m = [[0.0; LANES]; POWERS];
    let mut mc = [[0.0; LANES]; POWERS];
    let mut a = [[0.0; LANES]; AVERAGED];
    let mut c = Corrections::NONE;
    // Without a blend the test never fires (q = 0, D > 0).
    let q = blend.map_or([0.0; TEST + 1], |p| p.q);
    let n = grid.x.len();
    let blocks = n / LANES;
    let mut d = [[0.0; LANES]; STRIP];
    let mut inv = [[0.0; LANES]; STRIP];
    let mut start = 0;
    while start < blocks {
        let len = STRIP.min(blocks - start);
        let (lo, hi) = (start * LANES, (start + len) * LANES);
        let x = &grid.x[lo..hi];
        for (dv, x) in d.iter_mut().zip(x.chunks_exact(LANES)) {
            if let Ok(x) = <&Block>::try_from(x) {
                *dv = determinant(net, x);
            }
        }
        let pairs = len / 2;
        for (i, dp) in inv.chunks_exact_mut(2).zip(d.chunks_exact(2)).take(pairs) {
            for l in 0..LANES {
                let r = 1.0 / (dp[0][l] * dp[1][l]);
                i[0][l] = r * dp[1][l];
                i[1][l] = r * dp[0][l];
            }
        }
        if len % 2 == 1 {
            let k = len - 1;
            for l in 0..LANES {
                inv[k][l] = 1.0 / d[k][l];
            }
        }
        moments::<M>(&mut m, &inv, &grid.powers, n, lo, hi);
        if comfort {
            moments::<M>(&mut mc, &inv, &grid.powers_wk, n, lo, hi);
        }
        if blend.is_some() || MEANS {
            for (b, ((x, dv), iv)) in x.chunks_exact(LANES).zip(&d).zip(&inv).enumerate() {
                let Ok(x) = <&Block>::try_from(x) else {
                    continue;
                };
                let i = lo + b * LANES;
                if MEANS {
                    means_block(net, x, at(&grid.mean, i), iv, &mut a);
                }
                if let Some(plan) = blend {
                    let mut g = [0.0; LANES];
                    for l in 0..LANES {
                        g[l] = x[l] * horner(&q, x[l]) - dv[l];
                    }
                    if any_positive(&g) {
                        let (w, wm) = (at(&grid.trapezoid, i), at(&grid.mean, i));
                        let wc = comfort.then(|| at(&grid.trapezoid_wk, i));
                        blend_block(net, plan, x, (w, wc), wm, dv, iv, &mut c);
                    }
                }
            }
        }
        start += len;
    }
    Pass {
        moments: std::array::from_fn(|k| total(&m[k])),
        comfort: comfort.then(|| std::array::from_fn(|k| total(&mc[k]))),
        means: a.map(|b| total(&b)),
        corrections: c,
    }
}

/// Adds one strip (points `lo..hi` of `n`) to each moment's per-lane
/// accumulator: Σ (1/D)·wxᵐ over the strip, `powers` the weighted powers
/// ([m − 1][point]); one dot product a moment, its accumulator in registers.
#[inline(always)]
fn moments<const M: usize>(
    m: &mut [Block; POWERS],
    inv: &[Block; STRIP],
    powers: &[f64],
    n: usize,
    lo: usize,
    hi: usize,
) {
    for (k, acc) in m.iter_mut().enumerate().take(M) {
        let p = &powers[k * n + lo..k * n + hi];
        let mut s = *acc;
        for (iv, p) in inv.iter().zip(p.chunks_exact(LANES)) {
            for l in 0..LANES {
                s[l] += iv[l] * p[l];
            }
        }
        *acc = s;
    }
}

impl<const M: usize> Pass<M> {
    /// The band sums: Σ w|H|² = Σₘ cₘ·Mₘ₊₁ per output, and the comfort
    /// sum Σ w|Wk|²|H_a|² the same way from the comfort moments (NaN when
    /// not asked for).
    #[inline(always)]
    pub(super) fn reduce<const R: usize, const I: usize>(
        &self,
        net: &Coefficients<R, I, M>,
    ) -> BandSums {
        let combine = |c: &[f64; M], moments: &[f64; M]| {
            let mut s = 0.0;
            for k in 0..M {
                s += c[k] * moments[k];
            }
            s
        };
        BandSums {
            squares: PerOutput::from_fn(|kind| combine(&net.out[kind.index()], &self.moments)),
            means: self.means,
            comfort: self
                .comfort
                .as_ref()
                .map_or(f64::NAN, |mc| combine(&net.out[ACCEL], mc)),
        }
    }
}
