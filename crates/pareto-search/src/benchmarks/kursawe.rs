//! Kursawe: two objectives, a disconnected front without a closed form,
//! computed densely and cached.

use super::*;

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
