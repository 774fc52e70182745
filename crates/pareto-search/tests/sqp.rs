//! One SQP run on problems whose answer is known in closed form: the
//! constrained minimum and its multiplier, an ε-constraint, the typed
//! reasons for an iteration limit and for an interruption, and warm starts.

use pareto_search::{Evaluation, Observer, Problem, Reason, Silent, Space, sqp};
use std::convert::Infallible;

/// min (x − 3)² + (y − 2)² on [0, 4]² subject to x + y ≤ 4, written as
/// g = (x + y)/4 − 1 ≤ 0; second objective x (for the ε-constraint). The
/// minimum is (2.5, 1.5) with f = 0.5; the multiplier of x + y ≤ 4 is 1
/// (∇f = −λ∇(x + y): 2·(3 − 2.5) = 1), that is 4 for g's scaling.
struct Circle;

impl Problem for Circle {
    type Payload = ();
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 4.0), (0.0, 4.0)]
    }
    fn objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, v: &[f64]) -> Result<Evaluation<()>, Infallible> {
        let (x, y) = (v[0], v[1]);
        Ok(Evaluation {
            objectives: vec![(x - 3.0).powi(2) + (y - 2.0).powi(2), x],
            constraints: vec![(x + y) / 4.0 - 1.0],
            payload: (),
        })
    }
}

/// Interrupts at once.
struct Stop;
impl Observer for Stop {
    fn interrupted(&self) -> bool {
        true
    }
}

fn target<'s, 'p>(
    space: &'s Space<'p, Circle>,
    epsilon: Vec<(usize, f64, f64)>,
) -> sqp::Target<'s, 'p, Circle> {
    sqp::Target {
        space,
        objective: 0,
        epsilon,
        scale: 1.0,
    }
}

#[test]
fn the_constrained_minimum_and_its_multiplier() {
    let space = Space::new(&Circle);
    let out = target(&space, Vec::new())
        .solve(&[0.1, 0.1], &sqp::Settings::default(), &Silent)
        .unwrap();
    let v = space.physical(&out.point.x);
    // Finite-difference gradients (step 1e-7 scaled) and the QP's
    // tolerance: f to 1e-8; the minimiser, on the active constraint, to
    // 1e-5 (along the constraint f is flat to second order, so √1e-8 = 1e-4
    // would be the bound; the run does better).
    assert!(
        (v[0] - 2.5).abs() < 1e-5 && (v[1] - 1.5).abs() < 1e-5,
        "{v:?}"
    );
    assert!((out.point.objectives[0] - 0.5).abs() < 1e-8);
    assert!(out.point.feasible());
    assert!(out.status.converged(), "{:?}", out.status);
    // The multiplier of g in the scaled problem: ∂f/∂g = 4 per physical
    // unit of g, and the scaling of x by its width 4 cancels (both the
    // objective's and g's gradients scale by it): 4, to 1e-3.
    assert!(
        (out.multipliers[0] - 4.0).abs() < 1e-3,
        "{:?}",
        out.multipliers
    );
}

#[test]
fn an_epsilon_constraint_moves_the_minimum_along_it() {
    // With x ≤ 1.5 besides: the minimum of (x − 3)² + (y − 2)² on x ≤ 1.5
    // (x + y ≤ 4 then inactive) is (1.5, 2), f = 2.25. x sits on the active
    // ε-constraint (to 1e-6); along y, f is flat to second order, so f met
    // to 1e-8 only pins y to √1e-8 = 1e-4.
    let space = Space::new(&Circle);
    let out = target(&space, vec![(1, 1.5, 1.0)])
        .solve(&[0.1, 0.1], &sqp::Settings::default(), &Silent)
        .unwrap();
    let v = space.physical(&out.point.x);
    assert!(
        (v[0] - 1.5).abs() < 1e-6 && (v[1] - 2.0).abs() < 1e-4,
        "{v:?}"
    );
    assert!((out.point.objectives[0] - 2.25).abs() < 1e-8);
}

#[test]
fn each_way_a_run_ends_has_its_reason() {
    let space = Space::new(&Circle);
    let one = sqp::Settings::builder()
        .max_iterations(1)
        .polish_iterations(0)
        .build()
        .unwrap();
    let out = target(&space, Vec::new())
        .solve(&[0.1, 0.1], &one, &Silent)
        .unwrap();
    assert_eq!(out.status, Reason::IterationLimit);
    assert_eq!(out.iterations, 1);
    let out = target(&space, Vec::new())
        .solve(&[0.1, 0.1], &sqp::Settings::default(), &Stop)
        .unwrap();
    assert_eq!(out.status, Reason::Interrupted);
    assert!(!out.polished, "an interrupted run is not polished");
    // Settings that break the rules are refused before any evaluation.
    let bad = sqp::Settings {
        fd_step: 0.0,
        ..sqp::Settings::default()
    };
    let before = space.evaluations();
    assert!(matches!(
        target(&space, Vec::new()).solve(&[0.1, 0.1], &bad, &Silent),
        Err(sqp::SqpError::Settings(e)) if e.field == "fd_step"
    ));
    assert_eq!(space.evaluations(), before);
}

#[test]
fn a_warm_start_from_the_solution_takes_fewer_iterations() {
    let space = Space::new(&Circle);
    let s = sqp::Settings::default();
    let cold = target(&space, Vec::new())
        .solve(&[0.1, 0.1], &s, &Silent)
        .unwrap();
    let near = [cold.point.x[0] - 0.01, cold.point.x[1] + 0.01];
    let from_scratch = target(&space, Vec::new())
        .solve(&near, &s, &Silent)
        .unwrap();
    let warm = target(&space, Vec::new())
        .solve_warm(&near, Some(&cold.warm), &s, &Silent)
        .unwrap();
    assert!(warm.status.converged());
    assert!(
        warm.iterations <= from_scratch.iterations,
        "warm {} against cold {}",
        warm.iterations,
        from_scratch.iterations
    );
    assert!((warm.point.objectives[0] - 0.5).abs() < 1e-8);
}
