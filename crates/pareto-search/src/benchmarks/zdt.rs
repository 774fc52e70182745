//! ZDT1: two objectives, thirty variables, unconstrained.

use super::*;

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
