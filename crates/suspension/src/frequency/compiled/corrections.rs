//! The blend inside the HVRS pass: its plan (the division-free test
//! Sh² > Mh² as a polynomial), the test's verdict on a block, and the
//! corrections of the HVRS sums in the blocks where some lane has P < 1.

// Explicit lane indices over fixed-size blocks are the idiom the
// auto-vectoriser turns into packed arithmetic.
#![allow(clippy::needless_range_loop)]

use super::block::{determinant, numerator};
use super::closed_form::{Coefficients, TraditionalCoefficients, horner};
use super::{
    ACCEL, AVERAGED, Block, DEFLECTION, DEFORMATION, HVRS_VELOCITY, KINDS, LOAD, SHOCK, WHEEL,
};
use crate::frequency::grid::LANES;

/// What the HVRS pass needs for the blend.
#[derive(Clone, Copy)]
pub(super) struct BlendPlan<'a> {
    pub(super) traditional: &'a TraditionalCoefficients,
    pub(super) mh: f64,
    /// The test's polynomial: Sh² > Mh² ⇔ x·q(x) > D(x), with
    /// q = |N_def|²/(x·Mh²) (velocity reading) or x times that (displacement).
    pub(super) q: [f64; TEST + 1],
    pub(super) displacement: bool,
    pub(super) means: bool,
}

/// Coefficients of the HVRS deformation's |N|²/x: |B·R|² has four.
pub(super) const TEST: usize = 4;

/// The blend's corrections of the blocks where some P < 1, per lane.
pub(super) struct Corrections {
    pub(super) squares: [Block; KINDS],
    pub(super) means: [Block; AVERAGED],
    /// Of the comfort sum Σ w|Wk|²|H_a|² (when the pass computes it).
    pub(super) comfort: Block,
    pub(super) points: usize,
}

impl Corrections {
    /// No corrections yet (no block flagged).
    pub(super) const NONE: Self = Self {
        squares: [[0.0; LANES]; KINDS],
        means: [[0.0; LANES]; AVERAGED],
        comfort: [0.0; LANES],
        points: 0,
    };
}

/// The blend in one block: in the lanes with P < 1, each amplitude becomes
/// P·|H_HVRS| + (1 − P)·|H_traditional| and the HVRS's own P·|H_HVRS|; the
/// corrections to the HVRS sums are accumulated per lane. `inv` is the
/// pass's 1/D of the block; `(w, wc)` the trapezoid weights and, when the
/// comfort sum is computed, the same times |Wk|² (the blended acceleration
/// magnitude weighted).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn blend_block<const R: usize, const I: usize, const M: usize>(
    net: &Coefficients<R, I, M>,
    plan: &BlendPlan,
    x: &Block,
    (w, wc): (&Block, Option<&Block>),
    wm: &Block,
    d: &Block,
    inv: &Block,
    c: &mut Corrections,
) {
    let t = plan.traditional;
    let dt = determinant(t, x);
    let def = numerator(&net.out[DEFORMATION], x);
    let mut invt = [0.0; LANES];
    let mut p = [0.0; LANES];
    let mut over = [false; LANES];
    for l in 0..LANES {
        invt[l] = 1.0 / dt[l];
        let sh2 = def[l] * inv[l] * if plan.displacement { x[l] } else { 1.0 };
        over[l] = (x[l] * horner(&plan.q, x[l]) - d[l] > 0.0) & (wm[l] > 0.0);
        p[l] = plan.mh / sh2.sqrt();
    }
    for k in [HVRS_VELOCITY, DEFORMATION] {
        let hh = numerator(&net.out[k], x);
        for l in 0..LANES {
            let v = w[l] * (p[l] * p[l] - 1.0) * (hh[l] * inv[l]);
            c.squares[k][l] += if over[l] { v } else { 0.0 };
        }
    }
    for k in [ACCEL, LOAD, DEFLECTION, SHOCK, WHEEL] {
        let hh = numerator(&net.out[k], x);
        let ht = numerator(&t.out[k], x);
        let mut bl = [0.0; LANES];
        let mut h = [0.0; LANES];
        for l in 0..LANES {
            let h2 = hh[l] * inv[l];
            h[l] = h2.sqrt();
            bl[l] = p[l] * h[l] + (1.0 - p[l]) * (ht[l] * invt[l]).sqrt();
            let v = w[l] * (bl[l] * bl[l] - h2);
            c.squares[k][l] += if over[l] { v } else { 0.0 };
        }
        if let (ACCEL, Some(wc)) = (k, wc) {
            for l in 0..LANES {
                let v = wc[l] * (bl[l] * bl[l] - hh[l] * inv[l]);
                c.comfort[l] += if over[l] { v } else { 0.0 };
            }
        }
        if k < AVERAGED && plan.means {
            for l in 0..LANES {
                let v = wm[l] * (bl[l] - h[l]);
                c.means[k][l] += if over[l] { v } else { 0.0 };
            }
        }
    }
    c.points += over.iter().filter(|o| **o).count();
}

/// Whether some lane is positive (NaN is not): the blend test's verdict
/// on a block, from x·q(x) − D per lane.
#[inline(always)]
pub(super) fn any_positive(g: &Block) -> bool {
    let mut m = [0.0; LANES / 2];
    for l in 0..LANES / 2 {
        m[l] = if g[l] > g[l + LANES / 2] {
            g[l]
        } else {
            g[l + LANES / 2]
        };
    }
    m.iter().fold(false, |a, &v| a | (v > 0.0))
}
