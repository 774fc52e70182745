//! The closed forms: det D(s) and every output's numerator of the
//! traditional and the HVRS cars as coefficients in x = ω², set up per
//! design on stack arrays ([`QuarterCar::setup`]), and the small polynomial
//! algebra they are written in.

// Explicit indices over fixed-size coefficient arrays read as the formulas.
#![allow(clippy::needless_range_loop)]

use super::{ACCEL, DEFLECTION, DEFORMATION, HVRS_VELOCITY, KINDS, LOAD, SHOCK, WHEEL};
use crate::design::HvrsElements;
use crate::network::OutputKind;
use crate::vehicle::Vehicle;

/// One network in closed form at one design: det(jω) = re(x) + jω·im(x)
/// and, per output, |N(jω)|²/x as coefficients of x⁰ … x^{M−1} (so that
/// |H|² = x·out(x)/D(x) with D = re² + x·im²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients<const R: usize, const I: usize, const M: usize> {
    /// Real part of det(jω) in x, ascending.
    pub re: [f64; R],
    /// Imaginary part of det(jω) over ω, in x, ascending.
    pub im: [f64; I],
    /// Per [`OutputKind`] index: |N|²/x in x, ascending (zeros for an
    /// output the network does not have).
    pub out: [[f64; M]; KINDS],
    /// Whether the network has each output.
    pub present: [bool; KINDS],
}

/// The traditional car's coefficients: det of degree 4, |N|² up to x⁴.
pub type TraditionalCoefficients = Coefficients<3, 2, 4>;
/// The HVRS car's coefficients: det of degree 6, |N|² up to x⁶.
pub type HvrsCoefficients = Coefficients<4, 3, 6>;

impl<const R: usize, const I: usize, const M: usize> Coefficients<R, I, M> {
    /// |det D(jω)|² at ω² = `x` (rad²/s²).
    pub fn determinant_abs2(&self, x: f64) -> f64 {
        let (re, im) = (horner(&self.re, x), horner(&self.im, x));
        re * re + x * (im * im)
    }

    /// |N(jω)|² of output `kind` at ω² = `x` (0 if absent).
    pub fn numerator_abs2(&self, kind: OutputKind, x: f64) -> f64 {
        x * horner(&self.out[kind.index()], x)
    }
}

/// The compiled quarter car of a model: the vehicle's constants that the
/// closed forms use (SI: kg, N/m, N·s/m, N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterCar {
    ms: f64,
    mu: f64,
    ks: f64,
    ku: f64,
    cu: f64,
    /// 1/G², N⁻², G = (ms + mu)·g the static weight.
    inv_weight2: f64,
}

impl QuarterCar {
    /// Compiles the two configurations for `vehicle` (the vehicle driven).
    pub fn new(vehicle: &Vehicle) -> Self {
        let g = vehicle.weight();
        Self {
            ms: vehicle.ms(),
            mu: vehicle.mu(),
            ks: vehicle.ks(),
            ku: vehicle.ku(),
            cu: vehicle.cu(),
            inv_weight2: 1.0 / (g * g),
        }
    }

    /// The per-design set-up of both networks: the traditional car with the
    /// shock absorber `e.cs`, the HVRS car with `e` (SI), on stack arrays.
    #[inline(always)]
    pub fn setup(&self, e: &HvrsElements) -> (TraditionalCoefficients, HvrsCoefficients) {
        (self.traditional(e.cs), self.hvrs(e))
    }

    /// The traditional car: ks ∥ cs between body and wheel, ku ∥ cu to the
    /// road. `cs` in N·s/m.
    #[inline(always)]
    pub fn traditional(&self, cs: f64) -> TraditionalCoefficients {
        let Self {
            ms, mu, ks, ku, cu, ..
        } = *self;
        let r = [ku, cu];
        let m = ms + mu;
        // Cofactors: C_s = ks + cs·s (body), C_u = ks + cs·s + ms·s² (wheel).
        let czs = [ks, cs];
        // S = ms·C_s + mu·C_u.
        let sum = [m * ks, m * cs, mu * ms];
        // det = R·C_u + s²·S.
        let det = [
            ku * ks,
            ku * cs + cu * ks,
            ku * ms + cu * cs + sum[0],
            cu * ms + sum[1],
            sum[2],
        ];
        let mut out = [[0.0; 4]; KINDS];
        // Acceleration: s·C_s·R.
        place(&mut out[ACCEL], 0, &abs2(mul::<2, 2, 3>(czs, r)));
        // Dynamic load: s·S·R/G.
        place(
            &mut out[LOAD],
            0,
            &scale(abs2(mul::<3, 2, 4>(sum, r)), self.inv_weight2),
        );
        // Deflection: C_s − C_u = −ms·s², so s·ms·R (sign dropped).
        let r2 = scale(abs2(r), ms * ms);
        place(&mut out[DEFLECTION], 0, &r2);
        // Shock absorber velocity: s²·ms·R.
        place(&mut out[SHOCK], 1, &r2);
        // Tyre deformation velocity: s·Z_u − 1 = −s²·S/det.
        place(&mut out[WHEEL], 1, &abs2(sum));
        let mut present = [true; KINDS];
        present[HVRS_VELOCITY] = false;
        present[DEFORMATION] = false;
        Coefficients {
            re: [det[0], -det[2], det[4]],
            im: [det[1], -det[3]],
            out,
            present,
        }
    }

    /// The HVRS car (the paper's Eq. 10): ks between body and wheel, cs
    /// between body and mh, kh ∥ ch between mh and the wheel, ku ∥ cu to the
    /// road.
    #[inline(always)]
    pub fn hvrs(&self, e: &HvrsElements) -> HvrsCoefficients {
        let Self {
            ms, mu, ks, ku, cu, ..
        } = *self;
        let HvrsElements { cs, kh, ch, mh } = *e;
        let r = [ku, cu];
        // The cofactors of the wheel's column share k0 + c1·s.
        let k0 = ks * kh;
        let c1 = cs * kh + ks * (cs + ch);
        let czs2 = cs * ch + ks * mh;
        let czh2 = ms * kh + cs * ch;
        let czh3 = ms * ch;
        let czu2 = ms * kh + cs * ch + ks * mh;
        let czu3 = ms * (cs + ch) + cs * mh;
        let czu4 = ms * mh;
        let czs = [k0, c1, czs2];
        let m = ms + mh + mu;
        // S = ms·C_s + mh·C_h + mu·C_u.
        let sum = [
            m * k0,
            m * c1,
            ms * czs2 + mh * czh2 + mu * czu2,
            mh * czh3 + mu * czu3,
            mu * czu4,
        ];
        // det = R·C_u + s²·S.
        let det = [
            ku * k0,
            ku * c1 + cu * k0,
            ku * czu2 + cu * c1 + sum[0],
            ku * czu3 + cu * czu2 + sum[1],
            ku * czu4 + cu * czu3 + sum[2],
            cu * czu4 + sum[3],
            sum[4],
        ];
        // C_s − C_u = −s²·A, C_h − C_u = −s²·B, C_s − C_h = s²·L.
        let a = [ms * kh, czu3, czu4];
        let b = [ks * mh, cs * (ms + mh), czu4];
        let l = [ks * mh - ms * kh, -czh3];
        let br = abs2(mul::<3, 2, 4>(b, r));
        let mut out = [[0.0; 6]; KINDS];
        // Acceleration: s·C_s·R.
        place(&mut out[ACCEL], 0, &abs2(mul::<3, 2, 4>(czs, r)));
        // Dynamic load: R·(1/s − Z_u)/G = s·S·R/(G·det).
        place(
            &mut out[LOAD],
            0,
            &scale(abs2(mul::<5, 2, 6>(sum, r)), self.inv_weight2),
        );
        // Deflection: (C_s − C_u)·R/s = −s·A·R.
        place(&mut out[DEFLECTION], 0, &abs2(mul::<3, 2, 4>(a, r)));
        // Shock absorber velocity: s·(Z_s − Z_h) = s²·L·R.
        place(&mut out[SHOCK], 1, &abs2(mul::<2, 2, 3>(l, r)));
        // HVRS damper velocity: s·(Z_h − Z_u) = −s²·B·R.
        place(&mut out[HVRS_VELOCITY], 1, &br);
        // HVRS deformation: Z_h − Z_u = −s·B·R.
        place(&mut out[DEFORMATION], 0, &br);
        // Tyre deformation velocity: −s²·S.
        place(&mut out[WHEEL], 1, &abs2(sum));
        Coefficients {
            re: [det[0], -det[2], det[4], -det[6]],
            im: [det[1], -det[3], det[5]],
            out,
            present: [true; KINDS],
        }
    }
}

/// Σ cₖ xᵏ (Horner).
#[inline(always)]
pub(super) fn horner<const N: usize>(c: &[f64; N], x: f64) -> f64 {
    let mut acc = c[N - 1];
    for k in (0..N - 1).rev() {
        acc = acc * x + c[k];
    }
    acc
}

/// The product of two polynomials (ascending coefficients); `C` = `A + B − 1`.
#[inline(always)]
fn mul<const A: usize, const B: usize, const C: usize>(a: [f64; A], b: [f64; B]) -> [f64; C] {
    let mut c = [0.0; C];
    for i in 0..A {
        for j in 0..B {
            c[i + j] += a[i] * b[j];
        }
    }
    c
}

/// |P(jω)|² as a polynomial in x = ω² of a real polynomial P(s) with `N`
/// coefficients: cₘ = Σⱼ (−1)^{m+j} p_{2m−j}·pⱼ, m = 0 … N−1.
#[inline(always)]
fn abs2<const N: usize>(p: [f64; N]) -> [f64; N] {
    let mut c = [0.0; N];
    for m in 0..N {
        // Pairs (j, 2m − j), j < m, twice, and the square of p_m.
        let mut s = p[m] * p[m];
        let lo = (2 * m + 1).saturating_sub(N);
        for j in lo..m {
            let t = 2.0 * (p[j] * p[2 * m - j]);
            if (m - j) % 2 == 0 { s += t } else { s -= t }
        }
        c[m] = s;
    }
    c
}

/// Every coefficient times `k`.
#[inline(always)]
fn scale<const N: usize>(mut p: [f64; N], k: f64) -> [f64; N] {
    for c in &mut p {
        *c *= k;
    }
    p
}

/// Writes `p` into `dst` from index `at`.
#[inline(always)]
fn place<const M: usize, const N: usize>(dst: &mut [f64; M], at: usize, p: &[f64; N]) {
    dst[at..at + N].copy_from_slice(p);
}
