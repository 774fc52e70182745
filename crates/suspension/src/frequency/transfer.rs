//! Transfer functions of a network as ratios of real polynomials in s, and
//! their squared magnitudes as polynomials in x = ω².
//!
//! With unit road velocity, Z_r = 1/s and the node displacements are
//! Z = adj(D)·r / (s·det D), where D(s) = M s² + C s + K and r(s) = kr + cr s.
//! An output Σ Pᵢ Zᵢ + P_r Z_r is then N(s) / (s·det D) with
//! N = Σ Pᵢ (adj(D) r)ᵢ + P_r det D. The factor s cancels in two cases:
//! every Pᵢ and P_r vanish at s = 0 (velocities, accelerations), or the output
//! is relative, Σ Pᵢ(0) + P_r(0) = 0 (deflection, tyre load, HVRS stroke):
//! since K·1 = kr, (adj(K)·kr)ᵢ = det K for every i, so N(0) = det K · 0. The
//! constant term is then rounding noise and is dropped.

use crate::error::Result;
use crate::network::{Network, Output, OutputKind, PerOutput};
use crate::poly::Poly;
use num_complex::Complex64;

/// One output as N(s) / (s^q · det D(s)) with q ∈ {0, 1}.
#[derive(Debug, Clone, PartialEq)]
pub struct Transfer {
    /// Numerator N(s).
    pub numerator: Poly,
    /// True when the denominator keeps the factor s (q = 1).
    pub over_s: bool,
    /// |N(jω)|² as a polynomial in x = ω².
    pub numerator_abs2: Poly,
}

/// An output in factored form for the fast path: |H|² = |m(jω)|² · |H_base|².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FactoredOutput {
    /// Index into [`TransferSet::bases`].
    pub base: usize,
    /// |m(jω)|² of the multiplier, as a polynomial in x = ω².
    pub multiplier_abs2: Poly,
}

/// The transfer functions of every output a network has.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferSet {
    /// det D(s).
    pub determinant: Poly,
    /// |det D(jω)|² as a polynomial in x = ω².
    pub determinant_abs2: Poly,
    /// (adj(D)·r)ᵢ per mass: s·det·Zᵢ.
    node_numerators: Vec<Poly>,
    /// Distinct base motions (Z_a − Z_b or Z_a) of the outputs.
    bases: Vec<Transfer>,
    /// Per [`OutputKind`]: the output as multiplier × base.
    factored: PerOutput<Option<FactoredOutput>>,
}

impl TransferSet {
    /// Builds every output's transfer function for `network`.
    pub fn new(network: &Network) -> Self {
        let (d, r) = network.dynamic_stiffness();
        let n = network.dof();
        let determinant = d.determinant();
        let node_numerators: Vec<Poly> = (0..n)
            .map(|i| {
                (0..n).fold(Poly::zero(), |acc, j| {
                    if r[j].is_zero() {
                        acc
                    } else {
                        &acc + &(&d.adjugate_entry(i, j) * &r[j])
                    }
                })
            })
            .collect();
        let mut set = Self {
            determinant_abs2: determinant.abs2_in_omega2(),
            determinant,
            node_numerators,
            bases: Vec::new(),
            factored: Default::default(),
        };
        let mut keys = Vec::new();
        for kind in OutputKind::ALL {
            let Ok(o) = network.output(kind) else {
                continue;
            };
            let (key, base, multiplier) = match o.factor {
                Some(f) => (
                    Some((f.a, f.b)),
                    network.base_output(f.a, f.b),
                    f.multiplier,
                ),
                None => (None, o.clone(), Poly::constant(1.0)),
            };
            let index = match keys.iter().position(|k| key.is_some() && *k == key) {
                Some(i) => i,
                None => {
                    keys.push(key);
                    set.bases.push(set.transfer(&base));
                    set.bases.len() - 1
                }
            };
            set.factored[kind] = Some(FactoredOutput {
                base: index,
                multiplier_abs2: multiplier.abs2_in_omega2(),
            });
        }
        set
    }

    /// The distinct base motions of the outputs.
    pub fn bases(&self) -> &[Transfer] {
        &self.bases
    }

    /// The output of this kind in factored form, if the network has it.
    pub fn factored(&self, kind: OutputKind) -> Option<&FactoredOutput> {
        self.factored[kind].as_ref()
    }

    /// The transfer function of any linear output of the same network.
    pub fn transfer(&self, output: &Output) -> Transfer {
        let mut num = &self.determinant * &output.road;
        let mut constant_sum = output.road.coeff(0);
        let mut constant_scale = constant_sum.abs();
        for (p, n) in output.nodes.iter().zip(&self.node_numerators) {
            if !p.is_zero() {
                num = &num + &(p * n);
                constant_sum += p.coeff(0);
                constant_scale += p.coeff(0).abs();
            }
        }
        let cancels = constant_sum.abs() <= 1e-14 * constant_scale;
        let (numerator, over_s) = if cancels {
            (num.div_s(), false)
        } else {
            (num, true)
        };
        Transfer {
            numerator_abs2: numerator.abs2_in_omega2(),
            numerator,
            over_s,
        }
    }

    /// The transfer function of one of `network`'s outputs (the network this
    /// set was built from).
    pub fn output(&self, network: &Network, kind: OutputKind) -> Result<Transfer> {
        Ok(self.transfer(&network.output(kind)?))
    }

    /// Complex value H(jω) of an output per unit road velocity.
    pub fn value(&self, t: &Transfer, omega: f64) -> Complex64 {
        let s = Complex64::new(0.0, omega);
        let den = self.determinant.eval(s)
            * if t.over_s {
                s
            } else {
                Complex64::new(1.0, 0.0)
            };
        t.numerator.eval(s) / den
    }

    /// |H(jω)|² of an output per unit road velocity, from the x-polynomials.
    pub fn abs2(&self, t: &Transfer, omega: f64) -> f64 {
        let x = omega * omega;
        let num = horner(t.numerator_abs2.coeffs(), x);
        let den = horner(self.determinant_abs2.coeffs(), x) * if t.over_s { x } else { 1.0 };
        num / den
    }
}

/// Horner evaluation of ascending coefficients at `x`.
pub(crate) fn horner(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &a| acc * x + a)
}
