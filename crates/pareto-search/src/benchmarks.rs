//! Standard test problems with known Pareto fronts, for checking the engine
//! on problems it was not written for.
//!
//! Two objectives, constrained: BNH (Binh & Korn 1997), TNK (Tanaka 1995, a
//! disconnected front), OSY (Osyczka & Kundu 1995, six variables, six
//! constraints, a front of five pieces on different constraint boundaries),
//! SRN (Srinivas & Deb 1994, a front of three pieces) and CONSTR (Deb 2001,
//! two pieces); unconstrained: ZDT1 (Zitzler, Deb & Thiele 2000, 30
//! variables) and Kursawe (1991, a disconnected front without a closed
//! form). Three and four objectives: DTLZ2 (Deb, Thiele, Laumanns & Zitzler,
//! "Scalable test problems for evolutionary multiobjective optimization",
//! 2005) and C2-DTLZ2 (Jain & Deb, IEEE TEVC 18(4), 2014, a front of four
//! patches). Definitions as in Deb, *Multi-Objective Optimization using
//! Evolutionary Algorithms* (2001), and as pymoo 0.6.2 codes them
//! (`pymoo/problems/multi/`, `pymoo/problems/many/`); constraints are
//! rescaled to g ≤ 0 of order one (value/limit − 1), which moves no front.
//!
//! Each problem gives its analytic front sampled densely, so the hypervolume
//! of a found front can be compared with the front's own (same reference
//! point), and where it can, points of its Pareto set.

use super::{Evaluation, Problem, front};
use rayon::prelude::*;
use std::convert::Infallible;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// A test problem with an analytic front.
pub trait Benchmark: Problem<Payload = (), Error = Infallible> {
    /// Its name.
    fn name(&self) -> &'static str;
    /// The hypervolume reference point (one value per objective).
    fn reference(&self) -> Vec<f64>;
    /// Points of the analytic front, non-dominated, sorted by f1 for two
    /// objectives; `n` sets the density, as each problem says (two
    /// objectives: about `n` points along the front).
    fn analytic_front(&self, n: usize) -> Vec<Vec<f64>>;
    /// The density at which [`Benchmark::analytic_hypervolume`] samples the
    /// front by default.
    fn density(&self) -> usize {
        200_000
    }
    /// The hypervolume of the analytic front: by default that of
    /// [`Benchmark::analytic_front`] at [`Benchmark::density`] (for two
    /// objectives 200 000 points, whose staircase error is below 1e-5
    /// relative); a closed form where there is one.
    fn analytic_hypervolume(&self) -> f64 {
        front::hypervolume(&self.analytic_front(self.density()), &self.reference())
    }
    /// Decision vectors of the Pareto set whose images lie on the analytic
    /// front (density `n` as for the front), where the problem can construct
    /// them; empty otherwise.
    fn pareto_set(&self, _n: usize) -> Vec<Vec<f64>> {
        Vec::new()
    }
}

fn eval(objectives: Vec<f64>, constraints: Vec<f64>) -> Result<Evaluation<()>, Infallible> {
    Ok(Evaluation {
        objectives,
        constraints,
        payload: (),
    })
}

/// The non-dominated subset of `pts`, sorted by f1.
fn non_dominated(pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    non_dominated_with(pts.into_iter().map(|p| (p, ())).collect())
        .into_iter()
        .map(|(p, ())| p)
        .collect()
}

/// The non-dominated subset of two-objective images, each carried with
/// what made it (its decision vector), sorted by f1.
fn non_dominated_with<T>(mut pts: Vec<([f64; 2], T)>) -> Vec<([f64; 2], T)> {
    pts.sort_by(|a, b| a.0[0].total_cmp(&b.0[0]).then(a.0[1].total_cmp(&b.0[1])));
    let mut out: Vec<([f64; 2], T)> = Vec::new();
    for p in pts {
        if out.last().is_none_or(|q| p.0[1] < q.0[1]) {
            out.push(p);
        }
    }
    out
}

fn vecs(pts: Vec<[f64; 2]>) -> Vec<Vec<f64>> {
    pts.into_iter().map(|p| p.to_vec()).collect()
}

/// BNH: min 4x₁² + 4x₂², (x₁−5)² + (x₂−5)² on [0, 5]×[0, 3], subject to
/// (x₁−5)² + x₂² ≤ 25 and (x₁−8)² + (x₂+3)² ≥ 7.7. Front: x₁ = x₂ ∈ [0, 3],
/// then x₂ = 3, x₁ ∈ [3, 5].
#[derive(Debug, Clone, Copy, Default)]
pub struct Bnh;

impl Problem for Bnh {
    type Payload = ();
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 5.0), (0.0, 3.0)]
    }
    fn objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Infallible> {
        let (a, b) = (x[0], x[1]);
        eval(
            vec![
                4.0 * a * a + 4.0 * b * b,
                (a - 5.0).powi(2) + (b - 5.0).powi(2),
            ],
            vec![
                ((a - 5.0).powi(2) + b * b) / 25.0 - 1.0,
                1.0 - ((a - 8.0).powi(2) + (b + 3.0).powi(2)) / 7.7,
            ],
        )
    }
}

impl Benchmark for Bnh {
    fn name(&self) -> &'static str {
        "BNH"
    }
    fn reference(&self) -> Vec<f64> {
        vec![140.0, 55.0]
    }
    fn analytic_front(&self, n: usize) -> Vec<Vec<f64>> {
        let f = |a: f64, b: f64| {
            [
                4.0 * a * a + 4.0 * b * b,
                (a - 5.0).powi(2) + (b - 5.0).powi(2),
            ]
        };
        let half = n / 2;
        let mut pts: Vec<[f64; 2]> = (0..=half)
            .map(|i| {
                let t = 3.0 * i as f64 / half as f64;
                f(t, t)
            })
            .collect();
        pts.extend((0..=half).map(|i| f(3.0 + 2.0 * i as f64 / half as f64, 3.0)));
        vecs(non_dominated(pts))
    }
}

/// TNK: min x₁, x₂ on [0, π]², subject to
/// x₁² + x₂² − 1 − 0.1 cos(16 atan(x₁/x₂)) ≥ 0 and (x₁−½)² + (x₂−½)² ≤ ½.
/// Front: the non-dominated parts of the first constraint's wavy boundary
/// inside the second (disconnected).
#[derive(Debug, Clone, Copy, Default)]
pub struct Tnk;

fn tnk_c1(a: f64, b: f64) -> f64 {
    a * a + b * b - 1.0 - 0.1 * (16.0 * a.atan2(b)).cos()
}

impl Problem for Tnk {
    type Payload = ();
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, PI), (0.0, PI)]
    }
    fn objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Infallible> {
        let (a, b) = (x[0], x[1]);
        eval(
            vec![a, b],
            vec![
                -tnk_c1(a, b),
                ((a - 0.5).powi(2) + (b - 0.5).powi(2)) / 0.5 - 1.0,
            ],
        )
    }
}

impl Benchmark for Tnk {
    fn name(&self) -> &'static str {
        "TNK"
    }
    fn reference(&self) -> Vec<f64> {
        vec![1.2, 1.2]
    }
    fn analytic_front(&self, n: usize) -> Vec<Vec<f64>> {
        // The boundary r(θ)² = 1 + 0.1 cos 16θ, θ = atan(x₁/x₂) ∈ [0, π/2].
        let pts = (0..=n)
            .map(|i| {
                let th = 0.5 * PI * i as f64 / n as f64;
                let r = (1.0 + 0.1 * (16.0 * th).cos()).sqrt();
                [r * th.sin(), r * th.cos()]
            })
            .filter(|p| (p[0] - 0.5).powi(2) + (p[1] - 0.5).powi(2) <= 0.5)
            .collect();
        vecs(non_dominated(pts))
    }
}

/// OSY: min −[25(x₁−2)² + (x₂−2)² + (x₃−1)² + (x₄−4)² + (x₅−1)²], Σ xᵢ²,
/// subject to x₁ + x₂ ≥ 2, x₁ + x₂ ≤ 6, x₂ − x₁ ≤ 2, x₁ − 3x₂ ≤ 2,
/// (x₃−3)² + x₄ ≤ 4, (x₅−3)² + x₆ ≥ 4; x₁, x₂, x₆ ∈ [0, 10], x₃, x₅ ∈ [1, 5],
/// x₄ ∈ [0, 6]. Front (x₄ = x₆ = 0): five pieces on different boundaries.
#[derive(Debug, Clone, Copy, Default)]
pub struct Osy;

fn osy_f(x: &[f64; 6]) -> [f64; 2] {
    [
        -(25.0 * (x[0] - 2.0).powi(2)
            + (x[1] - 2.0).powi(2)
            + (x[2] - 1.0).powi(2)
            + (x[3] - 4.0).powi(2)
            + (x[4] - 1.0).powi(2)),
        x.iter().map(|v| v * v).sum(),
    ]
}

impl Problem for Osy {
    type Payload = ();
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![
            (0.0, 10.0),
            (0.0, 10.0),
            (1.0, 5.0),
            (0.0, 6.0),
            (1.0, 5.0),
            (0.0, 10.0),
        ]
    }
    fn objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Infallible> {
        let v = [x[0], x[1], x[2], x[3], x[4], x[5]];
        eval(
            osy_f(&v).to_vec(),
            vec![
                (2.0 - v[0] - v[1]) / 2.0,
                (v[0] + v[1] - 6.0) / 6.0,
                (v[1] - v[0] - 2.0) / 2.0,
                (v[0] - 3.0 * v[1] - 2.0) / 2.0,
                ((v[2] - 3.0).powi(2) + v[3] - 4.0) / 4.0,
                (4.0 - (v[4] - 3.0).powi(2) - v[5]) / 4.0,
            ],
        )
    }
}

impl Benchmark for Osy {
    fn name(&self) -> &'static str {
        "OSY"
    }
    fn reference(&self) -> Vec<f64> {
        vec![0.0, 80.0]
    }
    fn analytic_front(&self, n: usize) -> Vec<Vec<f64>> {
        let m = n / 5;
        let t = |i: usize| i as f64 / m as f64;
        let mut pts = Vec::with_capacity(5 * (m + 1));
        for i in 0..=m {
            let s = t(i);
            // AB and BC: x₁ = 5, x₂ = 1, x₃ ∈ [1, 5], x₅ = 5 or 1.
            pts.push(osy_f(&[5.0, 1.0, 1.0 + 4.0 * s, 0.0, 5.0, 0.0]));
            pts.push(osy_f(&[5.0, 1.0, 1.0 + 4.0 * s, 0.0, 1.0, 0.0]));
            // CD: x₁ ∈ [4.056, 5], x₂ = (x₁ − 2)/3, x₃ = x₅ = 1.
            let x1 = 4.056 + (5.0 - 4.056) * s;
            pts.push(osy_f(&[x1, (x1 - 2.0) / 3.0, 1.0, 0.0, 1.0, 0.0]));
            // DE: x₁ = 0, x₂ = 2, x₃ ∈ [1, 3.732], x₅ = 1.
            pts.push(osy_f(&[0.0, 2.0, 1.0 + 2.732 * s, 0.0, 1.0, 0.0]));
            // EF: x₁ ∈ [0, 1], x₂ = 2 − x₁, x₃ = x₅ = 1.
            pts.push(osy_f(&[s, 2.0 - s, 1.0, 0.0, 1.0, 0.0]));
        }
        vecs(non_dominated(pts))
    }
}

/// SRN (Srinivas & Deb 1994; Deb 2001, and pymoo's `SRN`): min
/// f₁ = 2 + (x₁−2)² + (x₂−1)², f₂ = 9x₁ − (x₂−1)² on [−20, 20]², subject to
/// x₁² + x₂² ≤ 225 (g₁ = (x₁² + x₂²)/225 − 1) and x₁ − 3x₂ + 10 ≤ 0
/// (g₂ = (x₁ − 3x₂ + 10)/10).
///
/// Front, three pieces (from the unconstrained Pareto set x₁ = −2.5 and the
/// boundaries it meets): along g₂ = 0 (x₁ = 3x₂ − 10, x₂ ∈ [2.5, 3.7]) from
/// f = (10.1, 2.61) to (24.5, −24.75); the interior piece x₁ = −2.5,
/// x₂ ∈ [2.5, √218.75] to (212.5, −212.7); along g₁ = 0 (the circle of
/// radius 15) to f₂'s least value there, (222.97, −217.74). pymoo's
/// `pareto_front` has the interior piece only. `n`: points on each curve
/// (before the non-dominated filter). Reference point (245, 25): the
/// nadir plus about 10 % of the front's range in each objective.
#[derive(Debug, Clone, Copy, Default)]
pub struct Srn;

fn srn_f(x: [f64; 2]) -> [f64; 2] {
    [
        2.0 + (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2),
        9.0 * x[0] - (x[1] - 1.0).powi(2),
    ]
}

fn srn_front(n: usize) -> Vec<([f64; 2], [f64; 2])> {
    let n = n.max(2);
    let t = |i: usize| i as f64 / (n - 1) as f64;
    let top = 218.75f64.sqrt();
    let start = top.atan2(-2.5);
    let mut xs = Vec::with_capacity(3 * n);
    for i in 0..n {
        // g₂ = 0 between its least f₁ (x₂ = 3.7) and the interior piece.
        let x2 = 2.5 + 1.2 * t(i);
        xs.push([3.0 * x2 - 10.0, x2]);
        // The interior piece.
        xs.push([-2.5, 2.5 + (top - 2.5) * t(i)]);
        // The circle beyond the interior piece (the filter trims it where
        // f₂ turns back up, at θ ≈ 1.8994).
        let th = start + 0.2 * t(i);
        xs.push([15.0 * th.cos(), 15.0 * th.sin()]);
    }
    non_dominated_with(xs.into_iter().map(|x| (srn_f(x), x)).collect())
}

impl Problem for Srn {
    type Payload = ();
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(-20.0, 20.0), (-20.0, 20.0)]
    }
    fn objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Infallible> {
        let (a, b) = (x[0], x[1]);
        eval(
            srn_f([a, b]).to_vec(),
            vec![(a * a + b * b) / 225.0 - 1.0, (a - 3.0 * b + 10.0) / 10.0],
        )
    }
}

impl Benchmark for Srn {
    fn name(&self) -> &'static str {
        "SRN"
    }
    fn reference(&self) -> Vec<f64> {
        vec![245.0, 25.0]
    }
    fn analytic_front(&self, n: usize) -> Vec<Vec<f64>> {
        srn_front(n).into_iter().map(|(f, _)| f.to_vec()).collect()
    }
    fn density(&self) -> usize {
        100_000
    }
    fn pareto_set(&self, n: usize) -> Vec<Vec<f64>> {
        srn_front(n).into_iter().map(|(_, x)| x.to_vec()).collect()
    }
}

/// CONSTR (Deb 2001, §14): min f₁ = x₁, f₂ = (1 + x₂)/x₁ on
/// [0.1, 1] × [0, 5], subject to x₂ + 9x₁ ≥ 6 (g₁ = 1 − (x₂ + 9x₁)/6) and
/// −x₂ + 9x₁ ≥ 1 (g₂ = 1 − (9x₁ − x₂)).
///
/// Front: x₂ = 6 − 9x₁ for x₁ ∈ [7/18, 2/3] (f₂ = 7/f₁ − 9, from 9 to 1.5),
/// then x₂ = 0 for x₁ ∈ [2/3, 1] (f₂ = 1/f₁). `n`: points on the front,
/// half on each piece. Reference point (1.1, 10) (nadir (1, 9) plus about
/// 10 % of the range); closed-form hypervolume
/// 95/18 − 7 ln(12/7) + 10/3 − ln(3/2) + 0.9.
#[derive(Debug, Clone, Copy, Default)]
pub struct Constr;

fn constr_set(n: usize) -> Vec<[f64; 2]> {
    let half = (n / 2).max(1);
    let t = |i: usize| i as f64 / half as f64;
    let mut xs: Vec<[f64; 2]> = (0..=half)
        .map(|i| {
            let x1 = 7.0 / 18.0 + (2.0 / 3.0 - 7.0 / 18.0) * t(i);
            [x1, (6.0 - 9.0 * x1).max(0.0)]
        })
        .collect();
    xs.extend((1..=half).map(|i| [2.0 / 3.0 + t(i) / 3.0, 0.0]));
    xs
}

impl Problem for Constr {
    type Payload = ();
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.1, 1.0), (0.0, 5.0)]
    }
    fn objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Infallible> {
        let (a, b) = (x[0], x[1]);
        eval(
            vec![a, (1.0 + b) / a],
            vec![1.0 - (b + 9.0 * a) / 6.0, 1.0 - (9.0 * a - b)],
        )
    }
}

impl Benchmark for Constr {
    fn name(&self) -> &'static str {
        "CONSTR"
    }
    fn reference(&self) -> Vec<f64> {
        vec![1.1, 10.0]
    }
    fn analytic_front(&self, n: usize) -> Vec<Vec<f64>> {
        vecs(non_dominated(
            constr_set(n)
                .into_iter()
                .map(|[a, b]| [a, (1.0 + b) / a])
                .collect(),
        ))
    }
    fn analytic_hypervolume(&self) -> f64 {
        95.0 / 18.0 - 7.0 * (12.0f64 / 7.0).ln() + 10.0 / 3.0 - 1.5f64.ln() + 0.9
    }
    fn pareto_set(&self, n: usize) -> Vec<Vec<f64>> {
        constr_set(n).into_iter().map(|x| x.to_vec()).collect()
    }
}

/// ZDT1 (Zitzler, Deb & Thiele, Evolutionary Computation 8(2), 2000), 30
/// variables in [0, 1], unconstrained: f₁ = x₁,
/// g = 1 + 9/29 Σᵢ₌₂³⁰ xᵢ, f₂ = g (1 − √(f₁/g)).
///
/// Front: x₂ … x₃₀ = 0, f₂ = 1 − √f₁, f₁ ∈ [0, 1]. `n`: points on it.
/// Reference point (1.1, 1.1); closed-form hypervolume
/// 0.1 + 2/3 + 0.11 = 0.876 666….
#[derive(Debug, Clone, Copy, Default)]
pub struct Zdt1;

impl Problem for Zdt1 {
    type Payload = ();
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 1.0); 30]
    }
    fn objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Infallible> {
        let g = 1.0 + 9.0 / 29.0 * x[1..].iter().sum::<f64>();
        eval(vec![x[0], g * (1.0 - (x[0] / g).sqrt())], Vec::new())
    }
}

impl Benchmark for Zdt1 {
    fn name(&self) -> &'static str {
        "ZDT1"
    }
    fn reference(&self) -> Vec<f64> {
        vec![1.1, 1.1]
    }
    fn analytic_front(&self, n: usize) -> Vec<Vec<f64>> {
        let n = n.max(2);
        (0..n)
            .map(|i| {
                let f = i as f64 / (n - 1) as f64;
                vec![f, 1.0 - f.sqrt()]
            })
            .collect()
    }
    fn analytic_hypervolume(&self) -> f64 {
        0.1 + 2.0 / 3.0 + 0.11
    }
    fn pareto_set(&self, n: usize) -> Vec<Vec<f64>> {
        let n = n.max(2);
        (0..n)
            .map(|i| {
                let mut x = vec![0.0; 30];
                x[0] = i as f64 / (n - 1) as f64;
                x
            })
            .collect()
    }
}

/// Kursawe (1991; Deb 2001, and pymoo's `Kursawe`), three variables in
/// [−5, 5], unconstrained: f₁ = Σᵢ₌₁² −10 exp(−0.2 √(xᵢ² + xᵢ₊₁²)),
/// f₂ = Σᵢ₌₁³ |xᵢ|^0.8 + 5 sin(xᵢ³). A disconnected front (the isolated
/// point x = 0, f = (−20, 0), and three curves) with no closed form.
///
/// The dense front is computed, deterministically: a grid of `n` points per
/// variable (`n`³ evaluations, in parallel), its non-dominated points, then
/// ten rounds of local refinement, each a 7³ grid around each of at most
/// 5 000 front points (the least f₂ in each of 5 000 equal intervals of
/// f₁) with half-width the previous round's step (steps h/3, 2h/9, …, h the
/// first grid's), and the non-dominated set of everything so far. At the
/// default n = 101: about 176 000 points, 1.3 s on one core, hypervolume
/// 37.34906, 8e-6 relative below that of a front ten times denser (n = 201,
/// fourteen rounds around 20 000 points, 1.7 million points: 37.34936; the
/// staircase of a finite front lies under the true one). Cached.
/// Reference point (−14, 1): the nadir (−14.44, 0) plus about 10 % of the
/// range, rounded.
#[derive(Debug, Clone, Copy, Default)]
pub struct Kursawe;

fn kursawe_f(x: &[f64; 3]) -> [f64; 2] {
    let f1 = (0..2)
        .map(|i| -10.0 * (-0.2 * (x[i] * x[i] + x[i + 1] * x[i + 1]).sqrt()).exp())
        .sum();
    let f2 = x
        .iter()
        .map(|v| v.abs().powf(0.8) + 5.0 * (v * v * v).sin())
        .sum();
    [f1, f2]
}

const KURSAWE_DENSITY: usize = 101;
const KURSAWE_ROUNDS: usize = 10;
const KURSAWE_CENTRES: usize = 5000;

fn kursawe_front(n: usize) -> Vec<([f64; 2], [f64; 3])> {
    kursawe_front_with(n, KURSAWE_ROUNDS, KURSAWE_CENTRES, 3)
}

/// Thins a front sorted by f1 to at most `bins` points: in each of `bins`
/// equal intervals of f1 the point of least f2.
fn thin<T: Clone>(front: &[([f64; 2], T)], bins: usize) -> Vec<([f64; 2], T)> {
    let (Some(first), Some(last)) = (front.first(), front.last()) else {
        return Vec::new();
    };
    let (lo, hi) = (first.0[0], last.0[0]);
    let width = (hi - lo) / bins as f64;
    let mut out: Vec<([f64; 2], T)> = Vec::new();
    let mut bin = usize::MAX;
    for p in front {
        let b = if width > 0.0 {
            ((p.0[0] - lo) / width) as usize
        } else {
            0
        };
        if b == bin {
            if let Some(q) = out.last_mut() {
                *q = p.clone();
            }
        } else {
            out.push(p.clone());
            bin = b;
        }
    }
    out
}

/// Kursawe's dense front (images and decision vectors, sorted by f₁) from
/// an `n`³ grid and `rounds` rounds of refinement around at most `centres`
/// front points, each a (2m + 1)³ grid (see [`Kursawe`]); public for the
/// convergence test.
#[doc(hidden)]
pub fn kursawe_front_with(
    n: usize,
    rounds: usize,
    centres: usize,
    m: usize,
) -> Vec<([f64; 2], [f64; 3])> {
    let n = n.max(2);
    let h = 10.0 / (n - 1) as f64;
    let at = |i: usize| -5.0 + h * i as f64;
    let mut front: Vec<([f64; 2], [f64; 3])> = non_dominated_with(
        (0..n)
            .into_par_iter()
            .flat_map_iter(|i| {
                let slice: Vec<([f64; 2], [f64; 3])> = (0..n)
                    .flat_map(|j| (0..n).map(move |k| [at(i), at(j), at(k)]))
                    .map(|x| (kursawe_f(&x), x))
                    .collect();
                non_dominated_with(slice)
            })
            .collect(),
    );
    let mut half = h;
    for _ in 0..rounds {
        let step = half / m as f64;
        let seeds = thin(&front, centres);
        let local: Vec<([f64; 2], [f64; 3])> = seeds
            .par_iter()
            .flat_map_iter(|(_, c)| {
                let c = *c;
                let d = |i: usize| (i as f64 - m as f64) * step;
                let cube: Vec<([f64; 2], [f64; 3])> = (0..=2 * m)
                    .flat_map(|i| {
                        (0..=2 * m).flat_map(move |j| (0..=2 * m).map(move |k| (i, j, k)))
                    })
                    .map(|(i, j, k)| {
                        [
                            (c[0] + d(i)).clamp(-5.0, 5.0),
                            (c[1] + d(j)).clamp(-5.0, 5.0),
                            (c[2] + d(k)).clamp(-5.0, 5.0),
                        ]
                    })
                    .map(|x| (kursawe_f(&x), x))
                    .collect();
                non_dominated_with(cube)
            })
            .collect();
        front.extend(local);
        front = non_dominated_with(front);
        half = 2.0 * step;
    }
    front
}

fn kursawe_cached(n: usize) -> Vec<([f64; 2], [f64; 3])> {
    static CACHE: OnceLock<Vec<([f64; 2], [f64; 3])>> = OnceLock::new();
    if n == KURSAWE_DENSITY {
        CACHE.get_or_init(|| kursawe_front(n)).clone()
    } else {
        kursawe_front(n)
    }
}

impl Problem for Kursawe {
    type Payload = ();
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(-5.0, 5.0); 3]
    }
    fn objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Infallible> {
        eval(kursawe_f(&[x[0], x[1], x[2]]).to_vec(), Vec::new())
    }
}

impl Benchmark for Kursawe {
    fn name(&self) -> &'static str {
        "Kursawe"
    }
    fn reference(&self) -> Vec<f64> {
        vec![-14.0, 1.0]
    }
    /// `n`: grid points per variable before the refinement.
    fn analytic_front(&self, n: usize) -> Vec<Vec<f64>> {
        kursawe_cached(n)
            .into_iter()
            .map(|(f, _)| f.to_vec())
            .collect()
    }
    fn density(&self) -> usize {
        KURSAWE_DENSITY
    }
    fn pareto_set(&self, n: usize) -> Vec<Vec<f64>> {
        kursawe_cached(n)
            .into_iter()
            .map(|(_, x)| x.to_vec())
            .collect()
    }
}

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
