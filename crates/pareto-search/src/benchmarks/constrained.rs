//! Two objectives under constraints: BNH, TNK, OSY, SRN, CONSTR.

use super::*;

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
