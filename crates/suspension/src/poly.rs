//! Real polynomials in the Laplace variable s, and their squared magnitude on
//! the imaginary axis as polynomials in x = ω².
//!
//! Coefficients live in a fixed-size array (no heap), which keeps the per-design
//! set-up of the fast path cheap; [`CAPACITY`] bounds the degree, and
//! [`MAX_DOF`] the networks that fit.

use num_complex::Complex64;
use std::ops::{Add, Mul, Neg, Sub};

/// Maximum number of coefficients (degree + 1) of any polynomial.
pub const CAPACITY: usize = 12;

/// Largest network (masses) whose transfer functions fit in [`CAPACITY`]:
/// numerators reach degree 2n + 1.
pub const MAX_DOF: usize = 5;

/// A real polynomial Σ aₖ sᵏ, coefficients in ascending powers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Poly {
    c: [f64; CAPACITY],
    len: usize,
}

impl Default for Poly {
    fn default() -> Self {
        Self::zero()
    }
}

impl Poly {
    /// The zero polynomial.
    pub const fn zero() -> Self {
        Self {
            c: [0.0; CAPACITY],
            len: 0,
        }
    }
    /// From ascending coefficients (at most [`CAPACITY`]).
    ///
    /// # Panics
    /// When more than [`CAPACITY`] coefficients are given.
    pub fn from_coeffs(a: &[f64]) -> Self {
        assert!(
            a.len() <= CAPACITY,
            "polynomial of degree {} exceeds capacity",
            a.len()
        );
        let mut p = Self::zero();
        p.c[..a.len()].copy_from_slice(a);
        p.len = a.len();
        p
    }
    /// A constant.
    pub fn constant(a: f64) -> Self {
        Self::from_coeffs(&[a])
    }
    /// a + b·s.
    pub fn linear(a: f64, b: f64) -> Self {
        Self::from_coeffs(&[a, b])
    }
    /// The monomial c·sᵏ.
    pub fn monomial(c: f64, k: usize) -> Self {
        let mut p = Self::zero();
        p.c[k] = c;
        p.len = k + 1;
        p
    }
    /// The coefficients, ascending (may end with zeros).
    pub fn coeffs(&self) -> &[f64] {
        &self.c[..self.len]
    }
    /// Degree after dropping trailing zeros (0 for the zero polynomial).
    pub fn degree(&self) -> usize {
        self.coeffs().iter().rposition(|&a| a != 0.0).unwrap_or(0)
    }
    /// True when every coefficient is exactly zero.
    pub fn is_zero(&self) -> bool {
        self.coeffs().iter().all(|&a| a == 0.0)
    }
    /// Coefficient of sᵏ (zero past the end).
    pub fn coeff(&self, k: usize) -> f64 {
        if k < self.len { self.c[k] } else { 0.0 }
    }
    /// Multiplies by a scalar.
    pub fn scale(&self, k: f64) -> Self {
        let mut p = *self;
        p.c[..p.len].iter_mut().for_each(|a| *a *= k);
        p
    }
    /// Divides by s, dropping the constant term (the caller knows it is zero).
    pub fn div_s(&self) -> Self {
        if self.len == 0 {
            return *self;
        }
        Self::from_coeffs(&self.coeffs()[1..])
    }
    /// Value at a complex point, by Horner's rule.
    pub fn eval(&self, s: Complex64) -> Complex64 {
        self.coeffs()
            .iter()
            .rev()
            .fold(Complex64::new(0.0, 0.0), |acc, &a| acc * s + a)
    }
    /// The squared magnitude |P(jω)|² as a real polynomial in x = ω²,
    /// coefficients ascending in x.
    ///
    /// |P(jω)|² = P(s)·P(−s) at s = jω; P(s)P(−s) is even, Σ b₂ₘ s²ᵐ, and
    /// s²ᵐ = (−1)ᵐ xᵐ.
    pub fn abs2_in_omega2(&self) -> Poly {
        let n = self.degree();
        let a = &self.c;
        let mut out = Self::zero();
        out.len = n + 1;
        for m in 0..=n {
            // b_{2m} = Σ_{i+j=2m} a_i a_j (−1)^j
            let mut b = 0.0;
            for i in (2 * m).saturating_sub(n)..=(2 * m).min(n) {
                let j = 2 * m - i;
                let term = a[i] * a[j];
                b += if j % 2 == 0 { term } else { -term };
            }
            out.c[m] = if m % 2 == 0 { b } else { -b };
        }
        out
    }
}

impl Add for &Poly {
    type Output = Poly;
    fn add(self, rhs: &Poly) -> Poly {
        let mut p = *self;
        p.len = self.len.max(rhs.len);
        for k in 0..rhs.len {
            p.c[k] += rhs.c[k];
        }
        p
    }
}

impl Sub for &Poly {
    type Output = Poly;
    fn sub(self, rhs: &Poly) -> Poly {
        self + &-rhs
    }
}

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        self.scale(-1.0)
    }
}

impl Mul for &Poly {
    type Output = Poly;
    fn mul(self, rhs: &Poly) -> Poly {
        if self.len == 0 || rhs.len == 0 {
            return Poly::zero();
        }
        let (da, db) = (self.degree(), rhs.degree());
        assert!(da + db < CAPACITY, "polynomial product exceeds capacity");
        let mut out = Poly::zero();
        out.len = da + db + 1;
        for i in 0..=da {
            for j in 0..=db {
                out.c[i + j] += self.c[i] * rhs.c[j];
            }
        }
        out
    }
}

/// A square matrix of polynomials, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct PolyMatrix {
    n: usize,
    e: Vec<Poly>,
}

impl PolyMatrix {
    /// An n×n matrix from a function of (row, column).
    ///
    /// # Panics
    /// When n exceeds [`MAX_DOF`].
    pub fn from_fn(n: usize, f: impl Fn(usize, usize) -> Poly) -> Self {
        assert!(n <= MAX_DOF, "at most {MAX_DOF} rows");
        Self {
            n,
            e: (0..n * n).map(|k| f(k / n, k % n)).collect(),
        }
    }
    /// Entry (i, j).
    pub fn get(&self, i: usize, j: usize) -> &Poly {
        &self.e[i * self.n + j]
    }
    /// Size n.
    pub fn size(&self) -> usize {
        self.n
    }
    /// The determinant, by cofactor expansion (networks have a handful of
    /// masses, so the n! terms stay few).
    pub fn determinant(&self) -> Poly {
        let rows: Vec<usize> = (0..self.n).collect();
        self.det_sub(&rows, (1u32 << self.n) - 1)
    }
    /// Entry (i, j) of the adjugate: (−1)^(i+j) · det(minor without row j, column i).
    pub fn adjugate_entry(&self, i: usize, j: usize) -> Poly {
        let rows: Vec<usize> = (0..self.n).filter(|&r| r != j).collect();
        let d = self.det_sub(&rows, ((1u32 << self.n) - 1) & !(1 << i));
        if (i + j) % 2 == 0 { d } else { -&d }
    }
    /// Determinant of the submatrix on `rows` × the columns in `cols` (a bit
    /// mask with as many bits as rows), expanding along `rows[0]`.
    fn det_sub(&self, rows: &[usize], cols: u32) -> Poly {
        match rows {
            [] => Poly::constant(1.0),
            [r] => *self.get(*r, cols.trailing_zeros() as usize),
            [r, rest @ ..] => {
                let mut acc = Poly::zero();
                let mut sign = 1.0;
                for c in (0..self.n).filter(|c| cols & (1 << c) != 0) {
                    let e = self.get(*r, c);
                    if !e.is_zero() {
                        let term = e * &self.det_sub(rest, cols & !(1 << c));
                        acc = &acc + &term.scale(sign);
                    }
                    sign = -sign;
                }
                acc
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn abs2_matches_complex_evaluation() {
        let p = Poly::from_coeffs(&[3.0, -2.0, 0.5, 7.0, -1.25]);
        let q = p.abs2_in_omega2();
        for &w in &[0.0, 0.3, 1.0, 2.7, 11.0] {
            let direct = p.eval(Complex64::new(0.0, w)).norm_sqr();
            let x: f64 = w * w;
            let via_x: f64 = q.coeffs().iter().rev().fold(0.0, |acc, &c| acc * x + c);
            assert!(
                (direct - via_x).abs() <= 1e-12 * direct.max(1.0),
                "{w}: {direct} vs {via_x}"
            );
        }
    }

    #[test]
    fn determinant_and_adjugate_of_known_matrix() {
        // [[s, 1, 0], [1, s, 1], [0, 1, s]] has determinant s³ − 2s and
        // adjugate entry (0, 2) = det [[1, s], [0, 1]] = 1.
        let m = PolyMatrix::from_fn(3, |i, j| {
            if i == j {
                Poly::linear(0.0, 1.0)
            } else if i.abs_diff(j) == 1 {
                Poly::constant(1.0)
            } else {
                Poly::zero()
            }
        });
        let d = m.determinant();
        assert_eq!(
            [d.coeff(0), d.coeff(1), d.coeff(2), d.coeff(3)],
            [0.0, -2.0, 0.0, 1.0]
        );
        assert_eq!(m.adjugate_entry(0, 2).coeffs(), &[1.0]);
        // adj(0,0) = s² − 1; adj(0,1) = −s.
        assert_eq!(m.adjugate_entry(0, 0).coeffs(), &[-1.0, 0.0, 1.0]);
        assert_eq!(m.adjugate_entry(0, 1).coeffs(), &[0.0, -1.0]);
    }
}
