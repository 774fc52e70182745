//! Standard constrained two-objective test problems with known Pareto
//! fronts, for checking the engine on problems it was not written for:
//! BNH (Binh & Korn 1997), TNK (Tanaka 1995, a disconnected front) and OSY
//! (Osyczka & Kundu 1995, six variables, six constraints, a front made of
//! five pieces on different constraint boundaries). Definitions as in Deb,
//! *Multi-Objective Optimization using Evolutionary Algorithms* (2001).
//!
//! Each problem gives its analytic front sampled densely, so the hypervolume
//! of a found front can be compared with the front's own.

use super::{Evaluation, Problem, front};
use std::convert::Infallible;
use std::f64::consts::PI;

/// A test problem with an analytic front.
pub trait Benchmark: Problem<Payload = (), Error = Infallible> {
    /// Its name.
    fn name(&self) -> &'static str;
    /// The hypervolume reference point.
    fn reference(&self) -> [f64; 2];
    /// `n` points of the analytic front, non-dominated, sorted by f1.
    fn analytic_front(&self, n: usize) -> Vec<[f64; 2]>;
    /// The hypervolume of the analytic front (dense enough that its own
    /// staircase error is below 1e-5 relative).
    fn analytic_hypervolume(&self) -> f64 {
        let pts: Vec<Vec<f64>> = self
            .analytic_front(200_000)
            .into_iter()
            .map(|p| p.to_vec())
            .collect();
        front::hypervolume(&pts, &self.reference())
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
fn non_dominated(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut out: Vec<[f64; 2]> = Vec::new();
    for p in pts {
        if out.last().is_none_or(|q| p[1] < q[1]) {
            out.push(p);
        }
    }
    out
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
    fn reference(&self) -> [f64; 2] {
        [140.0, 55.0]
    }
    fn analytic_front(&self, n: usize) -> Vec<[f64; 2]> {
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
        non_dominated(pts)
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
    fn reference(&self) -> [f64; 2] {
        [1.2, 1.2]
    }
    fn analytic_front(&self, n: usize) -> Vec<[f64; 2]> {
        // The boundary r(θ)² = 1 + 0.1 cos 16θ, θ = atan(x₁/x₂) ∈ [0, π/2].
        let pts = (0..=n)
            .map(|i| {
                let th = 0.5 * PI * i as f64 / n as f64;
                let r = (1.0 + 0.1 * (16.0 * th).cos()).sqrt();
                [r * th.sin(), r * th.cos()]
            })
            .filter(|p| (p[0] - 0.5).powi(2) + (p[1] - 0.5).powi(2) <= 0.5)
            .collect();
        non_dominated(pts)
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
    fn reference(&self) -> [f64; 2] {
        [0.0, 80.0]
    }
    fn analytic_front(&self, n: usize) -> Vec<[f64; 2]> {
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
        non_dominated(pts)
    }
}
