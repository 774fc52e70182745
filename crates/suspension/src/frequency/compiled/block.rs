//! Polynomials of a network's closed form evaluated over a block of
//! [`LANES`] frequencies, lane by lane (fixed trip counts the
//! auto-vectoriser packs).

// Explicit lane indices over fixed-size blocks are the idiom the
// auto-vectoriser turns into packed arithmetic.
#![allow(clippy::needless_range_loop)]

use super::Block;
use super::closed_form::Coefficients;
use crate::frequency::grid::LANES;

/// D = re² + x·im² per lane.
#[inline(always)]
pub(super) fn determinant<const R: usize, const I: usize, const M: usize>(
    n: &Coefficients<R, I, M>,
    x: &Block,
) -> Block {
    let mut re = [n.re[R - 1]; LANES];
    for k in (0..R - 1).rev() {
        for l in 0..LANES {
            re[l] = re[l] * x[l] + n.re[k];
        }
    }
    let mut im = [n.im[I - 1]; LANES];
    for k in (0..I - 1).rev() {
        for l in 0..LANES {
            im[l] = im[l] * x[l] + n.im[k];
        }
    }
    let mut d = [0.0; LANES];
    for l in 0..LANES {
        d[l] = re[l] * re[l] + x[l] * (im[l] * im[l]);
    }
    d
}

/// x·Σ cₖ xᵏ per lane (a fixed trip count: the zero coefficients above an
/// output's degree cost a multiply-add each, and change nothing).
#[inline(always)]
pub(super) fn numerator<const M: usize>(c: &[f64; M], x: &Block) -> Block {
    let mut p = [c[M - 1]; LANES];
    for k in (0..M - 1).rev() {
        for l in 0..LANES {
            p[l] = p[l] * x[l] + c[k];
        }
    }
    for l in 0..LANES {
        p[l] *= x[l];
    }
    p
}

/// A block of a padded grid array.
#[inline(always)]
pub(super) fn at(s: &[f64], i: usize) -> &Block {
    s.get(i..i + LANES)
        .and_then(|b| b.try_into().ok())
        .unwrap_or(&[0.0; LANES])
}

/// Σ over lanes, in lane order.
#[inline(always)]
pub(super) fn total(b: &Block) -> f64 {
    b.iter().sum()
}
