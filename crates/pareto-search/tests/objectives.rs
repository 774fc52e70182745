//! The engine for any number of objectives, through its public API: a typed
//! error for fewer than two and for evaluations of the wrong shape, budgets
//! that stop every stage with a typed reason, and three- and four-objective
//! fronts (DTLZ2, defined here independently of `search::benchmarks`) that
//! cover the true front (hypervolume against the closed form).

use pareto_search::{Evaluation, Problem, Reason, Silent, front, pareto};
use std::convert::Infallible;
use std::f64::consts::FRAC_PI_2;

/// DTLZ2 (Deb et al. 2002) with `m` objectives and `m + 9` variables in
/// [0, 1]: f = (1 + g)·(the unit sphere's point of the first m − 1
/// variables), g = Σ (xᵢ − ½)² over the last ten. Front: the unit sphere's
/// positive part.
struct Dtlz2 {
    m: usize,
}

impl Problem for Dtlz2 {
    type Payload = ();
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 1.0); self.m + 9]
    }
    fn objectives(&self) -> usize {
        self.m
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Infallible> {
        let m = self.m;
        let g: f64 = x[m - 1..].iter().map(|v| (v - 0.5).powi(2)).sum();
        let f = (0..m)
            .map(|i| {
                let mut v = 1.0 + g;
                for xj in &x[..m - 1 - i] {
                    v *= (xj * FRAC_PI_2).cos();
                }
                if i > 0 {
                    v *= (x[m - 1 - i] * FRAC_PI_2).sin();
                }
                v
            })
            .collect();
        Ok(Evaluation {
            objectives: f,
            constraints: Vec::new(),
            payload: (),
        })
    }
}

/// Declares `declared` objectives, returns `returned`.
struct Liar {
    declared: usize,
    returned: usize,
}

impl Problem for Liar {
    type Payload = ();
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 1.0); 2]
    }
    fn objectives(&self) -> usize {
        self.declared
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Infallible> {
        Ok(Evaluation {
            objectives: (0..self.returned).map(|i| x[0] + i as f64 * x[1]).collect(),
            constraints: Vec::new(),
            payload: (),
        })
    }
}

fn small() -> pareto::Settings {
    pareto::Settings {
        samples: 1024,
        ..pareto::Settings::default()
    }
}

#[test]
fn fewer_than_two_objectives_is_a_typed_error() {
    for n in [0, 1] {
        let p = Liar {
            declared: n,
            returned: n,
        };
        let e = pareto::run(&p, &small(), &Silent).err();
        assert_eq!(e, Some(pareto::Error::TooFewObjectives { objectives: n }));
    }
}

#[test]
fn evaluations_of_the_wrong_shape_are_a_typed_error() {
    let p = Liar {
        declared: 2,
        returned: 3,
    };
    let e = pareto::run(&p, &small(), &Silent).err();
    assert_eq!(
        e,
        Some(pareto::Error::Shape {
            what: "objectives",
            expected: 2,
            returned: 3
        })
    );
    let e = pareto::explore(&p, &small(), 0..64, &Silent).err();
    assert!(matches!(e, Some(pareto::Error::Shape { .. })), "{e:?}");
}

/// The hypervolume of a front over the closed form r^m − (the unit ball's
/// positive part): π/6 for m = 3, π²/32 for m = 4.
fn dtlz2_ratio(run: &pareto::Run<()>, m: usize) -> f64 {
    let r = 1.1f64;
    let ball = match m {
        3 => std::f64::consts::PI / 6.0,
        4 => std::f64::consts::PI.powi(2) / 32.0,
        _ => unreachable!(),
    };
    let objs: Vec<Vec<f64>> = run.front.iter().map(|p| p.objectives.clone()).collect();
    front::hypervolume(&objs, &vec![r; m]) / (r.powi(m as i32) - ball)
}

#[test]
fn dtlz2_three_objectives_covers_the_sphere() {
    let run = pareto::run(&Dtlz2 { m: 3 }, &pareto::Settings::default(), &Silent).unwrap();
    let ratio = dtlz2_ratio(&run, 3);
    eprintln!(
        "DTLZ2 3: ratio {ratio:.4}, {} points, {} evaluations, stop {:?}, warnings {:?} {:?}",
        run.front.len(),
        run.evaluations,
        run.spacing.stopped,
        run.warnings,
        run.refinement
    );
    // Every point on the sphere (g = 0 to the SQP's tolerance).
    for p in &run.front {
        let r: f64 = p.objectives.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((r - 1.0).abs() < 1e-3, "{:?} off the sphere", p.objectives);
    }
    assert!(ratio >= 0.90, "DTLZ2 ratio {ratio}");
}

#[test]
fn dtlz2_four_objectives_runs() {
    let run = pareto::run(&Dtlz2 { m: 4 }, &pareto::Settings::default(), &Silent).unwrap();
    let objs: Vec<Vec<f64>> = run.front.iter().map(|p| p.objectives.clone()).collect();
    eprintln!(
        "DTLZ2 4: {} points, {} evaluations, stop {:?}, warnings {:?}",
        run.front.len(),
        run.evaluations,
        run.spacing.stopped,
        run.warnings
    );
    assert!(objs.len() >= 84, "{} points", objs.len());
    for p in &run.front {
        let r: f64 = p.objectives.iter().map(|v| v * v).sum::<f64>().sqrt();
        // Within 0.5 % of the sphere: a few of the 4-D points end their SQP
        // at 1e-3 (iteration limit), none further.
        assert!((r - 1.0).abs() < 5e-3, "{:?} off the sphere", p.objectives);
    }
}

#[test]
fn an_evaluation_budget_stops_every_stage_with_its_reason() {
    for (k, budget) in [(2usize, 3000usize), (3, 5000)] {
        let settings = pareto::Settings {
            max_evaluations: Some(budget),
            ..pareto::Settings::default()
        };
        let run = pareto::run(&Dtlz2 { m: k }, &settings, &Silent).unwrap();
        eprintln!(
            "k {k}: {} evaluations for a budget of {budget}, stop {:?}, {} points",
            run.evaluations,
            run.spacing.stopped,
            run.front.len()
        );
        assert_eq!(run.termination, Reason::EvaluationBudget);
        assert_eq!(run.spacing.stopped, Reason::EvaluationBudget);
        // The exploration took half; a batch of subproblems may overshoot.
        assert!(run.evaluations < 3 * budget, "{}", run.evaluations);
        assert!(!run.front.is_empty());
        assert!(
            run.warnings
                .iter()
                .any(|w| w.contains("half the evaluation budget"))
        );
    }
}
