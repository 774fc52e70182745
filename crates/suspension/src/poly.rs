//! Real polynomials in the Laplace variable s, and their squared magnitude on
//! the imaginary axis as polynomials in x = ω².

use num_complex::Complex64;
use std::ops::{Add, Mul, Neg, Sub};

/// A real polynomial Σ aₖ sᵏ, coefficients in ascending powers.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Poly(pub Vec<f64>);

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Self {
        Self(Vec::new())
    }
    /// A constant.
    pub fn constant(a: f64) -> Self {
        Self(vec![a])
    }
    /// a + b·s.
    pub fn linear(a: f64, b: f64) -> Self {
        Self(vec![a, b])
    }
    /// The monomial c·sᵏ.
    pub fn monomial(c: f64, k: usize) -> Self {
        let mut v = vec![0.0; k + 1];
        v[k] = c;
        Self(v)
    }
    /// Degree after dropping trailing zeros (0 for the zero polynomial).
    pub fn degree(&self) -> usize {
        self.0.iter().rposition(|&a| a != 0.0).unwrap_or(0)
    }
    /// True when every coefficient is exactly zero.
    pub fn is_zero(&self) -> bool {
        self.0.iter().all(|&a| a == 0.0)
    }
    /// Coefficient of sᵏ (zero past the end).
    pub fn coeff(&self, k: usize) -> f64 {
        self.0.get(k).copied().unwrap_or(0.0)
    }
    /// Multiplies by a scalar.
    pub fn scale(&self, c: f64) -> Self {
        Self(self.0.iter().map(|a| a * c).collect())
    }
    /// Divides by s, dropping the constant term (the caller checks it is zero).
    pub fn div_s(&self) -> Self {
        Self(self.0.iter().skip(1).copied().collect())
    }
    /// Value at a complex point, by Horner's rule.
    pub fn eval(&self, s: Complex64) -> Complex64 {
        self.0
            .iter()
            .rev()
            .fold(Complex64::new(0.0, 0.0), |acc, &a| acc * s + a)
    }
    /// The squared magnitude |P(jω)|² written as a real polynomial in x = ω²,
    /// coefficients ascending in x.
    ///
    /// |P(jω)|² = P(s)·P(−s) at s = jω; P(s)P(−s) is even, Σ b₂ₘ s²ᵐ, and
    /// s²ᵐ = (−1)ᵐ xᵐ.
    pub fn abs2_in_omega2(&self) -> Vec<f64> {
        let n = self.degree();
        let a = &self.0;
        let mut out = vec![0.0; n + 1];
        for (m, slot) in out.iter_mut().enumerate() {
            // b_{2m} = Σ_{i+j=2m} a_i a_j (−1)^j
            let mut b = 0.0;
            for i in 0..=(2 * m).min(n) {
                let j = 2 * m - i;
                if j > n {
                    continue;
                }
                let term = a[i] * a[j];
                b += if j % 2 == 0 { term } else { -term };
            }
            *slot = if m % 2 == 0 { b } else { -b };
        }
        out
    }
}

impl Add for &Poly {
    type Output = Poly;
    fn add(self, rhs: &Poly) -> Poly {
        let n = self.0.len().max(rhs.0.len());
        Poly((0..n).map(|k| self.coeff(k) + rhs.coeff(k)).collect())
    }
}

impl Sub for &Poly {
    type Output = Poly;
    fn sub(self, rhs: &Poly) -> Poly {
        let n = self.0.len().max(rhs.0.len());
        Poly((0..n).map(|k| self.coeff(k) - rhs.coeff(k)).collect())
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
        if self.0.is_empty() || rhs.0.is_empty() {
            return Poly::zero();
        }
        let mut out = vec![0.0; self.0.len() + rhs.0.len() - 1];
        for (i, &a) in self.0.iter().enumerate() {
            for (j, &b) in rhs.0.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        Poly(out)
    }
}

/// Determinant of a square matrix of polynomials, by cofactor expansion along
/// the first row (networks have a handful of masses, so n! terms stay few).
pub fn determinant(m: &[Vec<Poly>]) -> Poly {
    let n = m.len();
    match n {
        0 => Poly::constant(1.0),
        1 => m[0][0].clone(),
        2 => &(&m[0][0] * &m[1][1]) - &(&m[0][1] * &m[1][0]),
        _ => {
            let mut acc = Poly::zero();
            for j in 0..n {
                if m[0][j].is_zero() {
                    continue;
                }
                let term = &m[0][j] * &determinant(&minor(m, 0, j));
                acc = if j % 2 == 0 {
                    &acc + &term
                } else {
                    &acc - &term
                };
            }
            acc
        }
    }
}

/// The matrix without row `r` and column `c`.
pub fn minor(m: &[Vec<Poly>], r: usize, c: usize) -> Vec<Vec<Poly>> {
    m.iter()
        .enumerate()
        .filter(|(i, _)| *i != r)
        .map(|(_, row)| {
            row.iter()
                .enumerate()
                .filter(|(j, _)| *j != c)
                .map(|(_, p)| p.clone())
                .collect()
        })
        .collect()
}

/// Element (i, j) of the adjugate: (−1)^(i+j) · det(minor(j, i)).
pub fn adjugate_entry(m: &[Vec<Poly>], i: usize, j: usize) -> Poly {
    let d = determinant(&minor(m, j, i));
    if (i + j) % 2 == 0 { d } else { -&d }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn abs2_matches_complex_evaluation() {
        let p = Poly(vec![3.0, -2.0, 0.5, 7.0, -1.25]);
        let q = p.abs2_in_omega2();
        for &w in &[0.0, 0.3, 1.0, 2.7, 11.0] {
            let direct = p.eval(Complex64::new(0.0, w)).norm_sqr();
            let x: f64 = w * w;
            let via_x: f64 = q.iter().rev().fold(0.0, |acc, &c| acc * x + c);
            assert!(
                (direct - via_x).abs() <= 1e-12 * direct.max(1.0),
                "{w}: {direct} vs {via_x}"
            );
        }
    }

    #[test]
    fn determinant_of_known_matrix() {
        // [[s, 1, 0], [1, s, 1], [0, 1, s]] has determinant s³ − 2s.
        let s = Poly::linear(0.0, 1.0);
        let one = Poly::constant(1.0);
        let z = Poly::zero();
        let m = vec![
            vec![s.clone(), one.clone(), z.clone()],
            vec![one.clone(), s.clone(), one.clone()],
            vec![z, one, s],
        ];
        let d = determinant(&m);
        assert_eq!(d.0.len(), 4);
        assert_eq!(
            [d.coeff(0), d.coeff(1), d.coeff(2), d.coeff(3)],
            [0.0, -2.0, 0.0, 1.0]
        );
    }
}
