//! One step's pieces: the QP in (p, t) and the damped BFGS update.

// Dense small matrices indexed as in the formulas.
#![allow(clippy::needless_range_loop)]

use super::*;

/// The step QP in (p, t): ½pᵀBp + ∇fᵀp + μΣt subject to ∇gⱼᵀp − tⱼ ≤ −gⱼ,
/// t ≥ 0, and the trust region ∩ the unit box on p.
pub(super) fn step_qp(
    x: &[f64],
    g_values: &[f64],
    df: &[f64],
    dg: &[Vec<f64>],
    b: &[f64],
    mu: f64,
    radius: f64,
) -> Qp {
    let n = x.len();
    let m = g_values.len();
    let nv = n + m;
    let mut h = vec![0.0; nv * nv];
    for i in 0..n {
        for j in 0..n {
            h[i * nv + j] = b[i * n + j];
        }
    }
    let mut g = df.to_vec();
    g.extend(std::iter::repeat_n(mu, m));
    let mut a = vec![0.0; m * nv];
    for j in 0..m {
        a[j * nv..j * nv + n].copy_from_slice(&dg[j]);
        a[j * nv + n + j] = -1.0;
    }
    let rhs: Vec<f64> = g_values.iter().map(|v| -v).collect();
    let mut lo: Vec<f64> = x.iter().map(|xi| (-radius).max(-xi)).collect();
    let mut hi: Vec<f64> = x.iter().map(|xi| radius.min(1.0 - xi)).collect();
    lo.extend(std::iter::repeat_n(0.0, m));
    hi.extend(std::iter::repeat_n(1e6, m));
    Qp {
        h,
        g,
        a,
        b: rhs,
        lo,
        hi,
    }
}

pub(super) fn identity(n: usize) -> Vec<f64> {
    let mut b = vec![0.0; n * n];
    for i in 0..n {
        b[i * n + i] = 1.0;
    }
    b
}

/// Powell-damped BFGS update of B (row-major n×n) with step s and gradient change y.
pub(super) fn bfgs_damped(b: &mut [f64], s: &[f64], y: &mut [f64]) {
    let n = s.len();
    let bs: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| b[i * n + j] * s[j]).sum())
        .collect();
    let sbs = dot(s, &bs);
    if sbs <= 1e-300 {
        return;
    }
    let sy = dot(s, y);
    if sy < 0.2 * sbs {
        let theta = 0.8 * sbs / (sbs - sy);
        for i in 0..n {
            y[i] = theta * y[i] + (1.0 - theta) * bs[i];
        }
    }
    let sy = dot(s, y);
    if sy <= 1e-300 {
        return;
    }
    for i in 0..n {
        for j in 0..n {
            b[i * n + j] += y[i] * y[j] / sy - bs[i] * bs[j] / sbs;
        }
    }
}
