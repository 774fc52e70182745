//! The normalisation of the objectives and one Pascoletti–Serafini
//! subproblem solved by the SQP from several starts.

use super::*;
use crate::front::lexicographic;

/// Bounds of the scalarisation's t, in normalised objective units.
pub(super) const T_RANGE: (f64, f64) = (-1.5, 1.5);

/// The same for the augmented (k ≥ 3) subproblems: their rays run from
/// the ideal point with components as small as 0.01, so a start off the
/// ray needs a t of several units to satisfy its rows (a start clamped to
/// a smaller t begins infeasible).
pub(super) const T_RANGE_AUGMENTED: (f64, f64) = (-1.5, 10.0);

/// The normalisation: f̂ⱼ = (fⱼ − idealⱼ)/rangeⱼ.
#[derive(Debug, Clone)]
pub(super) struct Scale {
    pub(super) ideal: Vec<f64>,
    pub(super) range: Vec<f64>,
}

impl Scale {
    pub(super) fn of<T>(ends: &[&Point<T>], k: usize) -> Self {
        let ideal: Vec<f64> = (0..k)
            .map(|j| {
                ends.iter()
                    .map(|p| p.objectives[j])
                    .fold(f64::MAX, f64::min)
            })
            .collect();
        let range = (0..k)
            .map(|j| {
                let hi = ends
                    .iter()
                    .map(|p| p.objectives[j])
                    .fold(f64::MIN, f64::max);
                let r = hi - ideal[j];
                if r > 1e-12 * ideal[j].abs().max(1e-300) {
                    r
                } else {
                    ideal[j].abs().max(1e-12)
                }
            })
            .collect();
        Self { ideal, range }
    }

    pub(super) fn norm(&self, f: &[f64]) -> Vec<f64> {
        f.iter()
            .zip(&self.ideal)
            .zip(&self.range)
            .map(|((v, i), r)| (v - i) / r)
            .collect()
    }
}

/// The last evaluated design and its point.
pub(super) type Cached<T> = (Vec<f64>, Point<T>);

/// The Pascoletti–Serafini subproblem as a problem of its own: variables
/// the unit box of the original and t, objective t, constraints the
/// original's and f̂ − z − t·d ≤ 0.
pub(super) struct Scalarised<'s, 'p, P: Problem> {
    pub(super) space: &'s Space<'p, P>,
    pub(super) scale: &'s Scale,
    pub(super) z: Vec<f64>,
    pub(super) d: Vec<f64>,
    /// The last inner evaluation: a start that is a known point, or a
    /// trial in t alone, is not evaluated again.
    pub(super) last: std::sync::Mutex<Option<Cached<P::Payload>>>,
    /// The forward-difference step of the inner Jacobian (scaled units).
    pub(super) fd_step: f64,
    /// ρ of the augmented objective t + ρ·Σ f̂ⱼ (0: plain t). With ρ > 0
    /// the solution is Pareto optimal, never only weakly (k ≥ 3, where
    /// rays and lexicographic ends meet flat pieces of the front).
    pub(super) augment: f64,
}

impl<P: Problem> Scalarised<'_, '_, P> {
    /// The bounds of t: [`T_RANGE`], or [`T_RANGE_AUGMENTED`] when augmented.
    pub(super) fn t_range(&self) -> (f64, f64) {
        if self.augment == 0.0 {
            T_RANGE
        } else {
            T_RANGE_AUGMENTED
        }
    }
}

impl<P: Problem> Problem for Scalarised<'_, '_, P> {
    type Payload = Point<P::Payload>;
    type Error = EvaluationError<P::Error>;
    fn bounds(&self) -> Vec<(f64, f64)> {
        let mut b = vec![(0.0, 1.0); self.space.dim()];
        b.push(self.t_range());
        b
    }
    fn objectives(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<Point<P::Payload>>, Self::Error> {
        let n = self.space.dim();
        let cached = self.last.lock().ok().and_then(|c| {
            c.as_ref()
                .filter(|(cx, _)| cx[..] == x[..n])
                .map(|c| c.1.clone())
        });
        let inner = match cached {
            Some(p) => p,
            None => {
                let p = self.space.evaluate(&x[..n])?;
                if let Ok(mut c) = self.last.lock() {
                    *c = Some((x[..n].to_vec(), p.clone()));
                }
                p
            }
        };
        let t = x[n];
        let f = self.scale.norm(&inner.objectives);
        let mut constraints = inner.constraints.clone();
        constraints.extend((0..f.len()).map(|j| f[j] - self.z[j] - t * self.d[j]));
        let objective = if self.augment == 0.0 {
            t
        } else {
            t + self.augment * f.iter().sum::<f64>()
        };
        Ok(Evaluation {
            objectives: vec![objective],
            constraints,
            payload: inner,
        })
    }
    /// The inner problem's Jacobian ([`Space::jacobian`]), the rows in t
    /// exact: ∂t = (0, 1), ∂g = (∂g, 0), ∂(f̂ⱼ − zⱼ − t·dⱼ) = (∂fⱼ/rangeⱼ, −dⱼ).
    fn jacobian(
        &self,
        _x: &[f64],
        at: &Evaluation<Point<P::Payload>>,
    ) -> Option<Result<Jacobian, Self::Error>> {
        let n = self.space.dim();
        let inner = match self.space.jacobian(&at.payload, self.fd_step) {
            Ok(j) => j,
            Err(e) => return Some(Err(e)),
        };
        let mut objective = vec![0.0; n + 1];
        objective[n] = 1.0;
        if self.augment != 0.0 {
            for (j, row) in inner.objectives.iter().enumerate() {
                for (o, v) in objective.iter_mut().zip(row) {
                    *o += self.augment * v / self.scale.range[j];
                }
            }
        }
        let mut constraints: Vec<Vec<f64>> = inner
            .constraints
            .into_iter()
            .map(|mut r| {
                r.push(0.0);
                r
            })
            .collect();
        for (j, row) in inner.objectives.into_iter().enumerate() {
            let mut r: Vec<f64> = row.iter().map(|v| v / self.scale.range[j]).collect();
            r.push(-self.d[j]);
            constraints.push(r);
        }
        Some(Ok(Jacobian {
            objectives: vec![objective],
            constraints,
        }))
    }
}

impl<P: Problem> Scalarised<'_, '_, P> {
    /// The smallest t that makes a known point satisfy the scalarisation's rows.
    pub(super) fn t_of(&self, f: &[f64]) -> f64 {
        let f = self.scale.norm(f);
        (0..f.len())
            .filter(|&j| self.d[j] > 1e-12)
            .map(|j| (f[j] - self.z[j]) / self.d[j])
            .fold(self.t_range().0, f64::max)
            .min(self.t_range().1)
    }
}

/// How far off its ray (normalised units) an augmented subproblem's
/// solution may end and still count (the SQP's own feasibility tolerance
/// is looser than [`crate::FEASIBILITY_TOL`]).
pub(super) const RAY_TOL: f64 = 1e-6;

/// One subproblem's outcome.
pub(super) struct Solved<T> {
    pub(super) best: Option<Point<T>>,
    /// The SQP's state at the best point, for a neighbouring subproblem.
    pub(super) warm: Option<sqp::Warm>,
    pub(super) counts: RefinementCounts,
}

/// Solves the subproblem (z, d) from each start; keeps the best feasible
/// point (least t).
pub(super) fn solve_at<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    z: Vec<f64>,
    d: Vec<f64>,
    starts: &[&Point<P::Payload>],
    settings: &sqp::Settings,
    observer: &dyn Observer,
) -> Solved<P::Payload> {
    let warm = vec![None; starts.len()];
    solve_warm(space, scale, z, d, starts, &warm, settings, observer)
}

/// [`solve_at`] with the augmented objective t + ρ·Σ f̂ⱼ
/// ([`Scalarised::augment`]).
#[allow(clippy::too_many_arguments)]
pub(super) fn solve_augmented<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    z: Vec<f64>,
    d: Vec<f64>,
    augment: f64,
    starts: &[&Point<P::Payload>],
    settings: &sqp::Settings,
    observer: &dyn Observer,
) -> Solved<P::Payload> {
    let warm = vec![None; starts.len()];
    solve_inner(
        space, scale, z, d, augment, starts, &warm, settings, observer,
    )
}

/// [`solve_at`], each start with the SQP state of the run that found it
/// (when known): its quasi-Newton matrix, multipliers and trust region.
/// A start is a known point: it is not evaluated again.
#[allow(clippy::too_many_arguments)]
pub(super) fn solve_warm<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    z: Vec<f64>,
    d: Vec<f64>,
    starts: &[&Point<P::Payload>],
    warm: &[Option<&sqp::Warm>],
    settings: &sqp::Settings,
    observer: &dyn Observer,
) -> Solved<P::Payload> {
    solve_inner(space, scale, z, d, 0.0, starts, warm, settings, observer)
}

#[allow(clippy::too_many_arguments)]
fn solve_inner<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    z: Vec<f64>,
    d: Vec<f64>,
    augment: f64,
    starts: &[&Point<P::Payload>],
    warm: &[Option<&sqp::Warm>],
    settings: &sqp::Settings,
    observer: &dyn Observer,
) -> Solved<P::Payload> {
    let problem = Scalarised {
        space,
        scale,
        z,
        d,
        last: std::sync::Mutex::new(None),
        fd_step: settings.fd_step,
        augment,
    };
    let outer = Space::new(&problem);
    let target = sqp::Target {
        space: &outer,
        objective: 0,
        epsilon: Vec::new(),
        scale: 1.0,
    };
    let mut counts = RefinementCounts {
        subproblems: 1,
        ..RefinementCounts::default()
    };
    let mut best: Option<(f64, Point<P::Payload>, sqp::Warm)> = None;
    for (i, s) in starts.iter().enumerate() {
        if observer.interrupted() {
            break;
        }
        let t0 = problem.t_of(&s.objectives);
        let mut x0 = s.x.clone();
        let (lo, hi) = problem.t_range();
        x0.push((t0 - lo) / (hi - lo));
        if let Ok(mut c) = problem.last.lock() {
            *c = Some((s.x.clone(), (*s).clone()));
        }
        counts.runs += 1;
        let w = warm.get(i).copied().flatten();
        match target.solve_warm(&x0, w, settings, observer) {
            Ok(out) => {
                counts.converged += usize::from(out.converged());
                counts.polished += usize::from(out.polished);
                counts.iterations += out.iterations;
                counts.qps += out.qps;
                counts.gradients += out.gradients;
                // Feasible in the original problem and on its ray.
                let t = out.point.objectives[0];
                // The original problem's feasibility is checked on the
                // inner point; the ray's rows, with k ≥ 3 (augmented), to
                // RAY_TOL: a point a hair off its ray is still a front point.
                let on_ray = if augment == 0.0 {
                    out.point.feasible()
                } else {
                    out.point.constraints.iter().all(|g| *g <= RAY_TOL)
                };
                let inner = out.point.payload;
                if inner.feasible() && on_ray {
                    if best.as_ref().is_none_or(|(bt, _, _)| t < *bt) {
                        best = Some((t, inner, out.warm));
                    }
                } else {
                    counts.failed += 1;
                }
            }
            Err(_) => counts.failed += 1,
        }
    }
    let (best, warm) = match best {
        Some((_, p, w)) => (Some(p), Some(w)),
        None => (None, None),
    };
    Solved { best, warm, counts }
}

pub(super) fn add(a: &mut RefinementCounts, b: RefinementCounts) {
    a.subproblems += b.subproblems;
    a.runs += b.runs;
    a.converged += b.converged;
    a.polished += b.polished;
    a.failed += b.failed;
    a.iterations += b.iterations;
    a.qps += b.qps;
    a.gradients += b.gradients;
    a.gradient_evaluations += b.gradient_evaluations;
}

/// a dominates b in normalised objectives, beyond the duplicate tolerance.
pub(super) fn dominates_norm(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| *x <= y + DUPLICATE)
        && a.iter().zip(b).any(|(x, y)| *x < y - DUPLICATE)
}

/// Chebyshev distance between two points in normalised objectives (a gap
/// between neighbours, a hole of a surface).
pub(super) fn chebyshev(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

pub(super) fn same(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= DUPLICATE)
}

/// The feasible non-dominated subset (normalised tolerance), sorted by the
/// objectives; ties keep the earlier point.
pub(super) fn nondominated<T: Clone>(points: &[Point<T>], scale: &Scale) -> Vec<Point<T>> {
    let feasible: Vec<(&Point<T>, Vec<f64>)> = points
        .iter()
        .filter(|p| p.feasible())
        .map(|p| (p, scale.norm(&p.objectives)))
        .collect();
    let mut out: Vec<(&Point<T>, &Vec<f64>)> = Vec::new();
    for (i, (p, f)) in feasible.iter().enumerate() {
        let dominated = feasible
            .iter()
            .enumerate()
            .any(|(j, (_, g))| j != i && dominates_norm(g, f));
        if !dominated && !out.iter().any(|(_, g)| same(g, f)) {
            out.push((p, f));
        }
    }
    let mut out: Vec<Point<T>> = out.into_iter().map(|(p, _)| p.clone()).collect();
    out.sort_by(|a, b| lexicographic(&a.objectives, &b.objectives));
    out
}

/// The sampled points best suited as starts for the subproblem (z, d): the
/// feasible ones with the least t, or, when none is feasible, the least
/// violating.
pub(super) fn sample_starts<'a, T>(
    pool: &'a [&'a Point<T>],
    scale: &Scale,
    z: &[f64],
    d: &[f64],
    n: usize,
) -> Vec<&'a Point<T>> {
    let t = |p: &Point<T>| {
        let f = scale.norm(&p.objectives);
        (0..f.len())
            .filter(|&j| d[j] > 1e-12)
            .map(|j| (f[j] - z[j]) / d[j])
            .fold(f64::MIN, f64::max)
    };
    let mut ranked: Vec<(&Point<T>, (f64, f64))> =
        pool.iter().map(|p| (*p, (p.violation(), t(p)))).collect();
    ranked.sort_by(|a, b| a.1.partial_cmp(&b.1).unwrap_or(std::cmp::Ordering::Equal));
    ranked.into_iter().take(n).map(|(p, _)| p).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Silent;

    /// min (x₀, 1 − √x₀ + (x₁ − 0.3)²) on the unit square, optionally
    /// with x₀ ≤ `cap`: the front is f₂ = 1 − √f₁ (x₁ = 0.3), f₁ ≤ cap.
    struct Root {
        cap: Option<f64>,
    }

    impl Problem for Root {
        type Payload = ();
        type Error = std::convert::Infallible;
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(0.0, 1.0), (0.0, 1.0)]
        }
        fn objectives(&self) -> usize {
            2
        }
        fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Self::Error> {
            Ok(Evaluation {
                objectives: vec![x[0], 1.0 - x[0].sqrt() + (x[1] - 0.3).powi(2)],
                constraints: self.cap.map(|c| vec![x[0] - c]).unwrap_or_default(),
                payload: (),
            })
        }
    }

    fn point(objectives: Vec<f64>, constraints: Vec<f64>) -> Point<()> {
        Point {
            x: Vec::new(),
            objectives,
            constraints,
            payload: (),
        }
    }

    fn unit() -> Scale {
        Scale {
            ideal: vec![0.0, 0.0],
            range: vec![1.0, 1.0],
        }
    }

    fn scalarised<'s, 'p>(
        space: &'s Space<'p, Root>,
        scale: &'s Scale,
        augment: f64,
    ) -> Scalarised<'s, 'p, Root> {
        Scalarised {
            space,
            scale,
            z: vec![0.1, 0.2],
            d: vec![0.6, 0.8],
            last: std::sync::Mutex::new(None),
            fd_step: 1e-7,
            augment,
        }
    }

    #[test]
    fn the_scale_maps_the_ends_onto_the_unit_box() {
        let a = point(vec![2.0, 30.0], vec![]);
        let b = point(vec![6.0, 10.0], vec![]);
        let s = Scale::of(&[&a, &b], 2);
        assert_eq!(s.ideal, vec![2.0, 10.0]);
        assert_eq!(s.range, vec![4.0, 20.0]);
        assert_eq!(s.norm(&[2.0, 30.0]), vec![0.0, 1.0]);
        assert_eq!(s.norm(&[6.0, 10.0]), vec![1.0, 0.0]);
        assert_eq!(s.norm(&[4.0, 15.0]), vec![0.5, 0.25]);
        // Ends that coincide in an objective: its range is its magnitude.
        let c = point(vec![-3.0, 30.0], vec![]);
        let d = point(vec![-3.0, 10.0], vec![]);
        assert_eq!(Scale::of(&[&c, &d], 2).range, vec![3.0, 20.0]);
    }

    #[test]
    fn the_scalarisation_is_t_under_the_rays_rows() {
        let problem = Root { cap: Some(0.5) };
        let space = Space::new(&problem);
        let scale = Scale {
            ideal: vec![0.0, 0.5],
            range: vec![2.0, 0.5],
        };
        let x = [0.25, 0.5, 0.7];
        for augment in [0.0, 1e-3] {
            let s = scalarised(&space, &scale, augment);
            let (lo, hi) = s.t_range();
            let t = lo + 0.7 * (hi - lo);
            let e = s.evaluate(&[x[0], x[1], t]).expect("evaluates");
            let f = [0.25, 1.0 - 0.5 + 0.04];
            let f_hat = [(f[0] - 0.0) / 2.0, (f[1] - 0.5) / 0.5];
            assert_eq!(e.constraints.len(), 3);
            assert!((e.constraints[0] - (0.25 - 0.5)).abs() < 1e-15);
            for (j, f) in f_hat.iter().enumerate() {
                let row = f - s.z[j] - t * s.d[j];
                assert!((e.constraints[1 + j] - row).abs() < 1e-12, "row {j}");
            }
            let objective = t + augment * (f_hat[0] + f_hat[1]);
            assert!((e.objectives[0] - objective).abs() < 1e-12);
        }
    }

    #[test]
    fn the_scalarisations_jacobian_is_its_derivative() {
        let problem = Root { cap: Some(0.5) };
        let space = Space::new(&problem);
        let scale = Scale {
            ideal: vec![0.0, 0.5],
            range: vec![2.0, 0.5],
        };
        let s = scalarised(&space, &scale, 1e-2);
        let x = [0.4, 0.6, 1.0];
        let at = s.evaluate(&x).expect("evaluates");
        let j = s.jacobian(&x, &at).expect("exact").expect("evaluates");
        let h = 1e-6;
        for k in 0..3 {
            let (mut up, mut down) = (x, x);
            up[k] += h;
            down[k] -= h;
            let (eu, ed) = (
                s.evaluate(&up).expect("evaluates"),
                s.evaluate(&down).expect("evaluates"),
            );
            let df = (eu.objectives[0] - ed.objectives[0]) / (2.0 * h);
            assert!((j.objectives[0][k] - df).abs() < 1e-5, "∂t/∂x{k}");
            for (r, row) in j.constraints.iter().enumerate() {
                let dg = (eu.constraints[r] - ed.constraints[r]) / (2.0 * h);
                assert!(
                    (row[k] - dg).abs() < 1e-5,
                    "∂g{r}/∂x{k}: {} vs {dg}",
                    row[k]
                );
            }
        }
    }

    #[test]
    fn t_of_is_the_least_t_that_satisfies_every_row() {
        let problem = Root { cap: None };
        let space = Space::new(&problem);
        let scale = unit();
        let s = scalarised(&space, &scale, 0.0);
        let f = [0.7, 0.5];
        let t = s.t_of(&f);
        // Rows f̂ⱼ − zⱼ − t·dⱼ: (0.6 − 0.6t, 0.3 − 0.8t), the first binding.
        assert!((t - 1.0).abs() < 1e-12);
        let rows = [f[0] - 0.1 - t * 0.6, f[1] - 0.2 - t * 0.8];
        assert!(rows.iter().all(|r| *r <= 1e-12) && rows[0].abs() < 1e-12);
        // Clamped to t's bounds.
        assert_eq!(s.t_of(&[100.0, 0.0]), T_RANGE.1);
        assert_eq!(s.t_of(&[-100.0, -100.0]), T_RANGE.0);
    }

    #[test]
    fn a_subproblem_lands_where_its_ray_meets_the_front() {
        // From z = 0 along d = (1, 1)/√2 the ray meets f₂ = 1 − √f₁ where
        // x = 1 − √x: √x = (√5 − 1)/2, x = ((√5 − 1)/2)², t = √2·x.
        let problem = Root { cap: None };
        let space = Space::new(&problem);
        let scale = unit();
        let starts: Vec<Point<()>> = [[0.9, 0.9], [0.05, 0.1]]
            .iter()
            .map(|x| space.evaluate(x).expect("evaluates"))
            .collect();
        let refs: Vec<&Point<()>> = starts.iter().collect();
        let d = vec![std::f64::consts::FRAC_1_SQRT_2; 2];
        let r = solve_at(
            &space,
            &scale,
            vec![0.0, 0.0],
            d.clone(),
            &refs,
            &sqp::Settings::default(),
            &Silent,
        );
        let p = r.best.expect("a front point");
        let x = ((5f64.sqrt() - 1.0) / 2.0).powi(2);
        assert!((p.x[0] - x).abs() < 1e-6, "x₀ = {} vs {x}", p.x[0]);
        assert!((p.x[1] - 0.3).abs() < 1e-4, "x₁ = {}", p.x[1]);
        assert!((p.objectives[0] - p.objectives[1]).abs() < 1e-6);
        assert_eq!((r.counts.subproblems, r.counts.runs), (1, 2));
        assert!(r.warm.is_some());
        // With x₀ ≤ 0.3 the ray's point is cut off: the least t is where
        // the front ends, f = (0.3, 1 − √0.3).
        let capped = Root { cap: Some(0.3) };
        let space = Space::new(&capped);
        let starts: Vec<Point<()>> = [[0.2, 0.9], [0.05, 0.1]]
            .iter()
            .map(|x| space.evaluate(x).expect("evaluates"))
            .collect();
        let refs: Vec<&Point<()>> = starts.iter().collect();
        let r = solve_at(
            &space,
            &scale,
            vec![0.0, 0.0],
            d,
            &refs,
            &sqp::Settings::default(),
            &Silent,
        );
        let p = r.best.expect("a front point");
        assert!((p.x[0] - 0.3).abs() < 1e-6, "x₀ = {}", p.x[0]);
        assert!((p.objectives[1] - (1.0 - 0.3f64.sqrt())).abs() < 1e-6);
        assert!(p.feasible());
    }

    #[test]
    fn nondominated_keeps_exactly_the_feasible_undominated_points() {
        // A deterministic cloud with duplicates and infeasible points.
        let mut points = Vec::new();
        let mut v = 0.37_f64;
        for i in 0..60 {
            v = (v * 7.31 + 0.113).fract();
            let w = (v * 13.7 + 0.29).fract();
            let g = if i % 7 == 0 { 1.0 } else { -1.0 };
            points.push(point(vec![v, w], vec![g]));
            if i % 11 == 0 {
                points.push(point(vec![v, w], vec![g]));
            }
        }
        let scale = unit();
        let front = nondominated(&points, &scale);
        // By brute force, without tolerances (the cloud has no near ties).
        let dominated = |p: &Point<()>| {
            points.iter().any(|q| {
                q.feasible()
                    && q.objectives.iter().zip(&p.objectives).all(|(a, b)| a <= b)
                    && q.objectives != p.objectives
            })
        };
        let mut expected: Vec<Vec<f64>> = points
            .iter()
            .filter(|p| p.feasible() && !dominated(p))
            .map(|p| p.objectives.clone())
            .collect();
        expected.sort_by(|a, b| lexicographic(a, b));
        expected.dedup();
        let got: Vec<Vec<f64>> = front.iter().map(|p| p.objectives.clone()).collect();
        assert_eq!(got, expected);
        assert!(front.len() >= 3);
    }

    #[test]
    fn sample_starts_rank_feasible_points_by_their_t() {
        let pool_points = [
            point(vec![0.5, 0.5], vec![-1.0]), // t = max(0.5/0.6, 0.5/0.8) = 0.833
            point(vec![0.2, 0.9], vec![-1.0]), // t = 1.125
            point(vec![0.3, 0.3], vec![0.5]),  // infeasible, t = 0.5
            point(vec![0.4, 0.2], vec![-1.0]), // t = 0.667
        ];
        let pool: Vec<&Point<()>> = pool_points.iter().collect();
        let picked = sample_starts(&pool, &unit(), &[0.0, 0.0], &[0.6, 0.8], 3);
        let order: Vec<&[f64]> = picked.iter().map(|p| p.objectives.as_slice()).collect();
        assert_eq!(order, vec![&[0.4, 0.2][..], &[0.5, 0.5], &[0.2, 0.9]]);
    }

    #[test]
    fn domination_and_sameness_have_the_duplicate_tolerance() {
        let a = [0.1, 0.2];
        assert!(dominates_norm(&a, &[0.1, 0.3]));
        assert!(!dominates_norm(&a, &[0.1, 0.2 + 0.5 * DUPLICATE]));
        assert!(!dominates_norm(&a, &a));
        assert!(same(&a, &[0.1 + 0.5 * DUPLICATE, 0.2]));
        assert!(!same(&a, &[0.1 + 2.0 * DUPLICATE, 0.2]));
        assert_eq!(chebyshev(&[0.0, 1.0], &[0.3, 0.5]), 0.5);
    }
}
