//! DTLZ2 (three or more objectives on a sphere) and C2-DTLZ2 (its front
//! cut to four patches).

use super::*;

/// The DTLZ objectives from the first M − 1 variables and g:
/// f₁ = (1+g) Πⱼ₌₁^{M−1} cos(xⱼπ/2), fₘ = (1+g) Πⱼ₌₁^{M−m} cos(xⱼπ/2) ·
/// sin(x_{M−m+1}π/2), f_M = (1+g) sin(x₁π/2).
fn dtlz_sphere(x: &[f64], m: usize, g: f64) -> Vec<f64> {
    (0..m)
        .map(|i| {
            let cos: f64 = x[..m - 1 - i]
                .iter()
                .map(|v| (v * PI / 2.0).cos())
                .product();
            let sin = if i > 0 {
                (x[m - 1 - i] * PI / 2.0).sin()
            } else {
                1.0
            };
            (1.0 + g) * cos * sin
        })
        .collect()
}

/// The Das–Dennis lattice of the unit simplex in `m` dimensions with
/// `divisions` steps (C(divisions + m − 1, m − 1) points), each scaled onto
/// the unit sphere: pymoo's `generic_sphere` of its reference directions.
fn sphere_lattice(m: usize, divisions: usize) -> Vec<Vec<f64>> {
    fn rec(m: usize, left: usize, prefix: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if prefix.len() == m - 1 {
            prefix.push(left);
            out.push(prefix.clone());
            prefix.pop();
            return;
        }
        for a in 0..=left {
            prefix.push(a);
            rec(m, left - a, prefix, out);
            prefix.pop();
        }
    }
    let divisions = divisions.max(1);
    let mut ints = Vec::new();
    rec(m, divisions, &mut Vec::new(), &mut ints);
    ints.into_iter()
        .map(|a| {
            let norm = a.iter().map(|&v| (v * v) as f64).sum::<f64>().sqrt();
            a.iter().map(|&v| v as f64 / norm).collect()
        })
        .collect()
}

/// The DTLZ2 decision vector (n variables) whose image is the unit-sphere
/// point `f` (x_M … = 0.5, so g = 0): θ₁ = atan2(f_M, |f₁…f_{M−1}|), ….
fn dtlz_inverse(f: &[f64], n: usize) -> Vec<f64> {
    let m = f.len();
    let mut x = vec![0.5; n];
    for (j, xj) in x.iter_mut().enumerate().take(m - 1) {
        let rest = f[..m - 1 - j].iter().map(|v| v * v).sum::<f64>().sqrt();
        *xj = (f[m - 1 - j].atan2(rest) * 2.0 / PI).clamp(0.0, 1.0);
    }
    x
}

/// DTLZ2 with `M` objectives and M + 9 variables in [0, 1] (k = 10;
/// Deb, Thiele, Laumanns & Zitzler 2005, as pymoo's `DTLZ2`),
/// unconstrained: g = Σᵢ₌ₘ (xᵢ − 0.5)², the objectives as in
/// `dtlz_sphere` (f₁ = (1+g) Π cos(xⱼπ/2), …, f_M = (1+g) sin(x₁π/2)).
///
/// Front: the unit sphere's positive orthant part (x_M … = 0.5). `n`: the
/// divisions of the Das–Dennis lattice projected onto it
/// (C(n + M − 1, M − 1) points). Reference point (1.1, …, 1.1); closed-form
/// hypervolume 1.1^M − (the unit ball's positive orthant part), π/6 for
/// M = 3 and π²/32 for M = 4.
#[derive(Debug, Clone, Copy, Default)]
pub struct Dtlz2<const M: usize>;

impl<const M: usize> Problem for Dtlz2<M> {
    type Payload = ();
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 1.0); M + 9]
    }
    fn objectives(&self) -> usize {
        M
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Infallible> {
        let g = x[M - 1..].iter().map(|v| (v - 0.5).powi(2)).sum();
        eval(dtlz_sphere(x, M, g), Vec::new())
    }
}

/// The volume of the unit ball's positive orthant part in `m` dimensions,
/// π^{m/2} / Γ(m/2 + 1) / 2^m.
fn orthant_ball(m: usize) -> f64 {
    // Γ(m/2 + 1) by the recurrence from Γ(1) = 1 or Γ(3/2) = √π/2.
    let mut gamma = if m % 2 == 0 { 1.0 } else { PI.sqrt() / 2.0 };
    let mut a = if m % 2 == 0 { 1.0 } else { 1.5 };
    while a + 0.5 < m as f64 / 2.0 + 1.0 {
        gamma *= a;
        a += 1.0;
    }
    PI.powf(m as f64 / 2.0) / gamma / 2f64.powi(m as i32)
}

impl<const M: usize> Benchmark for Dtlz2<M> {
    fn name(&self) -> &'static str {
        match M {
            3 => "DTLZ2-3",
            4 => "DTLZ2-4",
            _ => "DTLZ2",
        }
    }
    fn reference(&self) -> Vec<f64> {
        vec![1.1; M]
    }
    fn analytic_front(&self, n: usize) -> Vec<Vec<f64>> {
        sphere_lattice(M, n)
    }
    /// Unused by the closed-form hypervolume: a dense front's divisions.
    fn density(&self) -> usize {
        if M <= 3 { 300 } else { 40 }
    }
    fn analytic_hypervolume(&self) -> f64 {
        1.1f64.powi(M as i32) - orthant_ball(M)
    }
    fn pareto_set(&self, n: usize) -> Vec<Vec<f64>> {
        sphere_lattice(M, n)
            .iter()
            .map(|f| dtlz_inverse(f, M + 9))
            .collect()
    }
}

/// C2-DTLZ2's constraint as pymoo codes it (`constraint_c2`, r = 0.4 for
/// three objectives): the least of (fᵢ − 1)² + Σ_{j≠i} fⱼ² − r² over i (a
/// ball around each corner of the unit simplex) and Σ (fᵢ − 1/√M)² − r² (a
/// ball around the centre), feasible when ≤ 0. Unscaled (units of f²).
pub fn c2_constraint(f: &[f64], r: f64) -> f64 {
    let squares: f64 = f.iter().map(|v| v * v).sum();
    let corners = f
        .iter()
        .map(|v| (v - 1.0).powi(2) + squares - v * v - r * r)
        .fold(f64::INFINITY, f64::min);
    let a = 1.0 / (f.len() as f64).sqrt();
    let centre = f.iter().map(|v| (v - a).powi(2)).sum::<f64>() - r * r;
    corners.min(centre)
}

/// C2-DTLZ2 (Jain & Deb, IEEE TEVC 18(4), 2014; pymoo's `C2DTLZ2`): DTLZ2
/// with three objectives and 12 variables in [0, 1], subject to
/// [`c2_constraint`] with r = 0.4, scaled as g = c/r² ≤ 0.
///
/// Front: the parts of the unit sphere's positive orthant within 0.4 of a
/// corner or of the centre (1, 1, 1)/√3: four separate patches. The dense
/// front is, as pymoo builds its `pareto_front`, the sphere lattice of
/// [`Dtlz2`] with `n` divisions kept where the constraint holds; its
/// hypervolume at the default 1 000 divisions (about 125 000 points,
/// 0.2 s) is 0.728726, 0.001 above that at 500 divisions: the lattice's
/// staircase lies under the sphere by an error that halves with the step
/// (DTLZ2's: 0.5 % at 200 divisions, 0.22 % at 447), so about 0.15 % below
/// the true value (extrapolated: 0.72979). Reference point (1.1, 1.1, 1.1).
#[derive(Debug, Clone, Copy, Default)]
pub struct C2Dtlz2;

const C2_R: f64 = 0.4;

impl Problem for C2Dtlz2 {
    type Payload = ();
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 1.0); 12]
    }
    fn objectives(&self) -> usize {
        3
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Infallible> {
        let g = x[2..].iter().map(|v| (v - 0.5).powi(2)).sum();
        let f = dtlz_sphere(x, 3, g);
        let c = c2_constraint(&f, C2_R) / (C2_R * C2_R);
        eval(f, vec![c])
    }
}

impl Benchmark for C2Dtlz2 {
    fn name(&self) -> &'static str {
        "C2-DTLZ2"
    }
    fn reference(&self) -> Vec<f64> {
        vec![1.1; 3]
    }
    fn analytic_front(&self, n: usize) -> Vec<Vec<f64>> {
        sphere_lattice(3, n)
            .into_iter()
            .filter(|f| c2_constraint(f, C2_R) <= 0.0)
            .collect()
    }
    fn density(&self) -> usize {
        1000
    }
    fn pareto_set(&self, n: usize) -> Vec<Vec<f64>> {
        self.analytic_front(n)
            .iter()
            .map(|f| dtlz_inverse(f, 12))
            .collect()
    }
}
