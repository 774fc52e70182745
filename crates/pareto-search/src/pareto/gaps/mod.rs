//! Two objectives: the widest gap between neighbours gets the next
//! subproblem (z its middle, d its normal) until the spacing holds; chord
//! passes re-solve points their neighbours' chord dominates; a sampled pass
//! re-solves every 16th point from the samples (a dominated local branch).

use super::*;

mod passes;
mod split;
use passes::{Pass, Passes, chord_pass, sampled_pass};
use split::{Found, Gap};

/// Subproblems solved at a time (one per gap, the widest first).
const BATCH: usize = 8;

/// Gaps known to be discontinuities, by their normalised ends.
type Discontinuous = Vec<(Vec<f64>, Vec<f64>)>;

/// Two objectives: bisect the widest gaps until the spacing holds.
#[allow(clippy::too_many_arguments)]
pub(super) fn refine_gaps<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    mut all: Vec<Point<P::Payload>>,
    pool: &[&Point<P::Payload>],
    settings: &Settings,
    limits: &Limits,
    budget: &mut usize,
    counts: &mut RefinementCounts,
) -> (Vec<Point<P::Payload>>, Spacing) {
    let observer: &dyn Observer = limits;
    let spacing = settings.spacing_target(2);
    observer.stage("refinement", *budget);
    let mut discontinuous: Discontinuous = Vec::new();
    let mut solved = 0;
    let mut front = nondominated(&all, scale);
    let mut passes = Passes::default();
    // The SQP state at each point a subproblem found, by its variables.
    let mut warms: Warms = Vec::new();
    let stopped = loop {
        if let Some(stop) = limits.stop(space) {
            break stop;
        }
        let norms = norms_of(&front, scale);
        let gaps = ranked_gaps(&norms, &discontinuous);
        let widest = gaps.first().map_or(0.0, |g| g.0);
        if let Some(stop) = finished(widest, gaps.len(), front.len(), spacing, settings.points) {
            let changed = passes.again(|pass| match pass {
                Pass::Chord => chord_pass(
                    space, scale, &mut all, &mut front, &mut warms, settings, observer, counts,
                ),
                Pass::Sampled => sampled_pass(
                    space, scale, &mut all, &mut front, pool, settings, observer, counts,
                ),
            });
            if changed {
                continue;
            }
            break stop;
        }
        if solved >= *budget {
            break Reason::SubproblemBudget;
        }
        let take = BATCH.min(*budget - solved).min(gaps.len());
        let results = Gap {
            space,
            scale,
            front: &front,
            norms: &norms,
            warms: &warms,
            pool,
            settings,
            observer,
        }
        .split_all(&gaps[..take]);
        solved += take;
        let found = Found {
            all: &mut all,
            warms: &mut warms,
            discontinuous: &mut discontinuous,
        };
        found.record(results, &norms, scale, counts);
        front = nondominated(&all, scale);
    };
    *budget = budget.saturating_sub(solved);
    let spacing = spacing_of(
        &front,
        scale,
        &discontinuous,
        spacing,
        settings.points,
        stopped,
    );
    (front, spacing)
}

/// Each point's objectives, normalised.
fn norms_of<T>(front: &[Point<T>], scale: &Scale) -> Vec<Vec<f64>> {
    front.iter().map(|p| scale.norm(&p.objectives)).collect()
}

/// True when gap `i` (between points `i − 1` and `i`) is a known discontinuity.
fn is_discontinuous(norms: &[Vec<f64>], discontinuous: &Discontinuous, i: usize) -> bool {
    discontinuous
        .iter()
        .any(|(a, b)| same(a, &norms[i - 1]) && same(b, &norms[i]))
}

/// The gaps between neighbours (their Chebyshev width in normalised
/// objectives, the index of their second point), widest first (ties: the
/// earlier gap), known discontinuities left out.
fn ranked_gaps(norms: &[Vec<f64>], discontinuous: &Discontinuous) -> Vec<(f64, usize)> {
    let mut gaps: Vec<(f64, usize)> = (1..norms.len())
        .filter(|&i| !is_discontinuous(norms, discontinuous, i))
        .map(|i| (chebyshev(&norms[i - 1], &norms[i]), i))
        .collect();
    gaps.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    gaps
}

/// Why the bisection is over, if it is: the widest of `gaps` gaps is within
/// `spacing` with at least `points` front points, or nothing but
/// discontinuities (and duplicates) is left.
fn finished(widest: f64, gaps: usize, front: usize, spacing: f64, points: usize) -> Option<Reason> {
    if widest <= spacing && front >= points {
        Some(Reason::SpacingMet)
    } else if gaps == 0 || widest <= DUPLICATE * 10.0 {
        Some(Reason::OnlyDiscontinuities)
    } else {
        None
    }
}

/// The spacing a refined front reached: its widest gap, discontinuities
/// aside, and those (by their ends' first objective).
fn spacing_of<T>(
    front: &[Point<T>],
    scale: &Scale,
    discontinuous: &Discontinuous,
    target: f64,
    points_target: usize,
    stopped: Reason,
) -> Spacing {
    let norms = norms_of(front, scale);
    let mut achieved: f64 = 0.0;
    let mut discontinuities = Vec::new();
    for i in 1..front.len() {
        if is_discontinuous(&norms, discontinuous, i) {
            discontinuities.push([front[i - 1].objectives[0], front[i].objectives[0]]);
        } else {
            achieved = achieved.max(chebyshev(&norms[i - 1], &norms[i]));
        }
    }
    Spacing {
        target,
        achieved,
        points_target,
        discontinuities,
        stopped,
    }
}

/// True when `p` is neither one of the front's points `norms` nor
/// dominated by one (normalised objectives): it splits a gap.
fn is_new<T>(norms: &[Vec<f64>], scale: &Scale, p: &Point<T>) -> bool {
    let f = scale.norm(&p.objectives);
    !norms.iter().any(|g| same(g, &f) || dominates_norm(g, &f))
}

/// The unit normal of the segment between normalised neighbours `a` and
/// `b`, pointing away from the ideal point.
fn normal(a: &[f64], b: &[f64]) -> Vec<f64> {
    let (d0, d1) = ((a[1] - b[1]).abs(), (b[0] - a[0]).abs());
    let norm = (d0 * d0 + d1 * d1).sqrt().max(1e-300);
    vec![d0 / norm, d1 / norm]
}

/// The SQP state at points found, by their variables.
pub(super) type Warms = Vec<(Vec<f64>, sqp::Warm)>;

/// The SQP state at `p`, when a subproblem found it.
fn warm_of<'a, T>(warms: &'a Warms, p: &Point<T>) -> Option<&'a sqp::Warm> {
    warms.iter().rev().find(|(x, _)| *x == p.x).map(|(_, w)| w)
}

/// Steps a variable on a bound takes off it, in scaled units.
const OFF_BOUND: f64 = 0.05;

/// Which bound a scaled variable `v` lies on: −1 the lower, 1 the upper, 0
/// neither (within 1e-6 of the unit box's faces).
fn bound_of(v: f64) -> i8 {
    if v <= 1e-6 {
        -1
    } else if v >= 1.0 - 1e-6 {
        1
    } else {
        0
    }
}

/// `p` with each variable that lies on a bound moved [`OFF_BOUND`] inside,
/// one at a time, evaluated (those the problem refuses left out).
fn off_bounds<P: Problem>(space: &Space<P>, p: &Point<P::Payload>) -> Vec<Point<P::Payload>> {
    let xs: Vec<Vec<f64>> = (0..p.x.len())
        .filter_map(|k| {
            let moved = match bound_of(p.x[k]) {
                -1 => OFF_BOUND,
                1 => 1.0 - OFF_BOUND,
                _ => return None,
            };
            let mut x = p.x.clone();
            x[k] = moved;
            Some(x)
        })
        .collect();
    xs.iter().filter_map(|x| space.evaluate(x).ok()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Silent;

    fn point(x: Vec<f64>, objectives: Vec<f64>) -> Point<()> {
        Point {
            x,
            objectives,
            constraints: Vec::new(),
            payload: (),
        }
    }

    /// A front whose objectives have ranges 1000 and 1: the widest gap in
    /// raw numbers is not the widest once normalised.
    fn skewed() -> (Vec<Point<()>>, Scale) {
        let f = [
            [0.0, 1.0],
            [300.0, 0.9],  // gap 1: (0.3, 0.1) normalised
            [400.0, 0.45], // gap 2: (0.1, 0.45), the widest
            [800.0, 0.25], // gap 3: (0.4, 0.2), the widest in raw numbers
            [1000.0, 0.0], // gap 4: (0.2, 0.25)
        ];
        let front: Vec<Point<()>> = f.iter().map(|f| point(vec![], f.to_vec())).collect();
        let ends = [&front[0], &front[4]];
        let scale = Scale::of(&ends, 2);
        (front, scale)
    }

    #[test]
    fn the_gaps_rank_by_their_normalised_chebyshev_width() {
        let (front, scale) = skewed();
        let norms = norms_of(&front, &scale);
        let gaps = ranked_gaps(&norms, &Vec::new());
        let order: Vec<usize> = gaps.iter().map(|g| g.1).collect();
        assert_eq!(order, vec![2, 3, 1, 4]);
        for (width, want) in gaps.iter().map(|g| g.0).zip([0.45, 0.4, 0.3, 0.25]) {
            assert!((width - want).abs() < 1e-12, "{width} vs {want}");
        }
        // Ties keep the earlier gap first; a discontinuity is left out.
        let flat = vec![vec![0.0, 1.0], vec![0.5, 0.5], vec![1.0, 0.0]];
        assert_eq!(ranked_gaps(&flat, &Vec::new())[0].1, 1);
        let known = vec![(norms[1].clone(), norms[2].clone())];
        let order: Vec<usize> = ranked_gaps(&norms, &known).iter().map(|g| g.1).collect();
        assert_eq!(order, vec![3, 1, 4]);
    }

    #[test]
    fn a_gaps_normal_is_a_unit_vector_across_it() {
        let (a, b) = ([0.2, 0.9], [0.5, 0.3]);
        let d = normal(&a, &b);
        assert!((d[0].hypot(d[1]) - 1.0).abs() < 1e-15);
        let along = (b[0] - a[0]) * d[0] + (b[1] - a[1]) * d[1];
        assert!(along.abs() < 1e-15, "not across the gap: {along}");
        assert!(d.iter().all(|v| *v > 0.0), "points towards the nadir");
        // Equal neighbours: no NaN.
        assert!(normal(&a, &a).iter().all(|v| v.is_finite()));
    }

    #[test]
    fn the_spacing_is_the_widest_gap_but_the_discontinuities() {
        let (front, scale) = skewed();
        let norms = norms_of(&front, &scale);
        let known = vec![(norms[1].clone(), norms[2].clone())];
        let s = spacing_of(&front, &scale, &known, 0.01, 100, Reason::SpacingMet);
        assert!((s.achieved - 0.4).abs() < 1e-12);
        assert_eq!(s.discontinuities, vec![[300.0, 400.0]]);
        assert_eq!((s.target, s.points_target), (0.01, 100));
        assert_eq!(s.stopped, Reason::SpacingMet);
    }

    #[test]
    fn the_bisection_ends_when_the_spacing_holds_or_only_discontinuities_are_left() {
        assert_eq!(finished(0.01, 5, 100, 0.01, 100), Some(Reason::SpacingMet));
        assert_eq!(finished(0.01, 5, 99, 0.01, 100), None);
        assert_eq!(
            finished(0.0, 0, 3, 0.01, 100),
            Some(Reason::OnlyDiscontinuities)
        );
        assert_eq!(
            finished(DUPLICATE, 4, 3, 0.01, 100),
            Some(Reason::OnlyDiscontinuities)
        );
        assert_eq!(finished(0.02, 4, 200, 0.01, 100), None);
    }

    /// min (x₀, 1 − x₀ + x₁) on [0, 1]² × [−1, 1]: the front is f₁ + f₂ = 1
    /// (x₁ = 0), x₂ inert.
    struct Line;
    impl Problem for Line {
        type Payload = ();
        type Error = std::convert::Infallible;
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(0.0, 1.0), (0.0, 1.0), (-1.0, 1.0)]
        }
        fn objectives(&self) -> usize {
            2
        }
        fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Self::Error> {
            Ok(Evaluation {
                objectives: vec![x[0], 1.0 - x[0] + x[1]],
                constraints: Vec::new(),
                payload: (),
            })
        }
    }

    #[test]
    fn off_bounds_moves_each_bound_variable_inside_one_at_a_time() {
        let space = Space::new(&Line);
        let p = space.evaluate(&[0.0, 0.4, 1.0]).expect("evaluates");
        let moved: Vec<Vec<f64>> = off_bounds(&space, &p).into_iter().map(|q| q.x).collect();
        assert_eq!(
            moved,
            vec![vec![OFF_BOUND, 0.4, 1.0], vec![0.0, 0.4, 1.0 - OFF_BOUND]]
        );
    }

    #[test]
    fn a_warm_start_is_the_latest_found_at_those_variables() {
        let space = Space::new(&Line);
        let p = space.evaluate(&[0.5, 0.5, 0.5]).expect("evaluates");
        let target = sqp::Target {
            space: &space,
            objective: 0,
            epsilon: Vec::new(),
            scale: 1.0,
        };
        let run = |x: &[f64]| {
            target
                .solve_warm(x, None, &sqp::Settings::default(), &Silent)
                .expect("solves")
                .warm
        };
        let (w1, w2) = (run(&[0.5, 0.5, 0.5]), run(&[0.9, 0.1, 0.5]));
        let warms: Warms = vec![
            (p.x.clone(), w1),
            (vec![0.1; 3], w2.clone()),
            (p.x.clone(), w2),
        ];
        assert!(warm_of(&warms, &p).is_some_and(|w| std::ptr::eq(w, &warms[2].1)));
        let elsewhere = point(vec![0.2; 3], vec![0.0, 0.0]);
        assert!(warm_of(&warms, &elsewhere).is_none());
    }

    #[test]
    fn a_gaps_subproblem_lands_on_its_middle_on_a_straight_front() {
        // Neighbours (0.2, 0.8) and (0.6, 0.4) on f₁ + f₂ = 1: the ray
        // from the gap's middle along its normal meets the front there.
        let space = Space::new(&Line);
        let front: Vec<Point<()>> = [[0.2, 0.0, 0.9], [0.6, 0.0, 0.1]]
            .iter()
            .map(|x| space.evaluate(x).expect("evaluates"))
            .collect();
        let scale = Scale {
            ideal: vec![0.0, 0.0],
            range: vec![1.0, 1.0],
        };
        let norms = norms_of(&front, &scale);
        let settings = Settings::default();
        let refs: Vec<&Point<()>> = front.iter().collect();
        let gap = Gap {
            space: &space,
            scale: &scale,
            front: &front,
            norms: &norms,
            warms: &Vec::new(),
            pool: &refs,
            settings: &settings,
            observer: &Silent,
        };
        let r = gap.split(1);
        let p = r.best.expect("splits the gap");
        assert!((p.objectives[0] - 0.4).abs() < 1e-6, "{:?}", p.objectives);
        assert!((p.objectives[1] - 0.6).abs() < 1e-6, "{:?}", p.objectives);
        assert!(gap.splits(&Solved {
            best: Some(p),
            warm: None,
            counts: RefinementCounts::default(),
        }));
    }

    #[test]
    fn a_straight_front_refines_to_the_spacing_on_the_line() {
        // The front is f₁ + f₂ = 1 (x₁ at its lower bound, x₂ free: a
        // flat direction the subproblems must not wander along).
        let space = Space::new(&Line);
        let ends: Vec<Point<()>> = [[0.0, 0.0, 0.5], [1.0, 0.0, 0.5]]
            .iter()
            .map(|x| space.evaluate(x).expect("evaluates"))
            .collect();
        let refs: Vec<&Point<()>> = ends.iter().collect();
        let scale = Scale::of(&refs, 2);
        let settings = Settings {
            points: 12,
            spacing: Some(0.1),
            ..Settings::default()
        };
        let limits = Limits::new(&settings, &Silent);
        let mut budget = 200;
        let mut counts = RefinementCounts::default();
        let (front, spacing) = refine_gaps(
            &space,
            &scale,
            ends.clone(),
            &refs,
            &settings,
            &limits,
            &mut budget,
            &mut counts,
        );
        assert_eq!(spacing.stopped, Reason::SpacingMet);
        assert!(front.len() >= 12, "{} points", front.len());
        assert!(spacing.achieved <= 0.1 && spacing.discontinuities.is_empty());
        let norms = norms_of(&front, &scale);
        let widest = (1..front.len())
            .map(|i| chebyshev(&norms[i - 1], &norms[i]))
            .fold(0.0, f64::max);
        assert_eq!(spacing.achieved, widest);
        for p in &front {
            let f = &p.objectives;
            assert!((f[0] + f[1] - 1.0).abs() < 1e-6, "off the front: {f:?}");
        }
        // The chord and sampled passes solve subproblems beyond the budget's.
        assert!(budget < 200 && counts.subproblems >= 200 - budget);
    }
}
