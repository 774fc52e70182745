//! Settings that validate, refusals kept with their designs, and one reason
//! for every way a piece of work ends, through the public API.

use pareto_search::settings::Value;
use pareto_search::{
    Evaluation, Problem, Reason, Refused, SettingsError, Silent, minimise, pareto, sqp,
};

/// min (x², (x − 2)²) on [−5, 5] whose evaluation fails for x < −4 (a design
/// the model cannot take), so that a sample has refusals.
struct Refusing;

#[derive(Debug, thiserror::Error)]
#[error("x = {0} is below −4")]
struct Below(f64);

impl Problem for Refusing {
    type Payload = ();
    type Error = Below;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(-5.0, 5.0)]
    }
    fn objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Below> {
        if x[0] < -4.0 {
            return Err(Below(x[0]));
        }
        Ok(Evaluation {
            objectives: vec![x[0] * x[0], (x[0] - 2.0).powi(2)],
            constraints: vec![],
            payload: (),
        })
    }
}

fn field(e: SettingsError) -> String {
    e.path()
}

#[test]
fn the_builders_refuse_each_bad_value_by_its_name() {
    let b = pareto::Settings::builder;
    assert_eq!(b().samples(0).build().map_err(field), Err("samples".into()));
    assert_eq!(b().starts(0).build().map_err(field), Err("starts".into()));
    assert_eq!(b().budget(0).build().map_err(field), Err("budget".into()));
    assert_eq!(b().points(1).build().map_err(field), Err("points".into()));
    assert_eq!(
        b().spacing(Some(0.0)).build().map_err(field),
        Err("spacing".into())
    );
    assert_eq!(
        b().spacing(Some(1.0)).build().map_err(field),
        Err("spacing".into())
    );
    assert_eq!(
        b().max_evaluations(Some(1)).build().map_err(field),
        Err("max_evaluations".into())
    );
    assert_eq!(
        b().max_seconds(Some(f64::NAN)).build().map_err(field),
        Err("max_seconds".into())
    );
    let s = sqp::Settings::builder;
    assert_eq!(
        s().max_iterations(0).build().map_err(field),
        Err("max_iterations".into())
    );
    assert_eq!(s().radius(1.5).build().map_err(field), Err("radius".into()));
    assert_eq!(
        s().min_radius(0.2).build().map_err(field),
        Err("min_radius".into())
    );
    assert_eq!(
        s().fd_step(0.0).build().map_err(field),
        Err("fd_step".into())
    );
    assert_eq!(
        s().step_tolerance(-1.0).build().map_err(field),
        Err("step_tolerance".into())
    );
    assert_eq!(
        s().reduction_tolerance(f64::INFINITY)
            .build()
            .map_err(field),
        Err("reduction_tolerance".into())
    );
    // Nested: the SQP's settings inside a front's are named `sqp.…`.
    let bad_sqp = sqp::Settings {
        radius: 0.0,
        ..sqp::Settings::default()
    };
    assert_eq!(
        b().sqp(bad_sqp).build().map_err(field),
        Err("sqp.radius".into())
    );
    let m = minimise::Settings::builder;
    assert_eq!(
        m().start(Some(vec![1.5])).build().map_err(field),
        Err("start".into())
    );
    // The value and the words come with the name.
    let e = b().samples(0).build().unwrap_err();
    assert_eq!(e.value, Value::Count(0));
    assert!(
        e.to_string().starts_with("samples = 0: must be at least 1"),
        "{e}"
    );
    // The defaults are valid, and a valid change builds to what was asked.
    let ok = b()
        .samples(512)
        .points(20)
        .spacing(Some(0.05))
        .build()
        .unwrap();
    assert_eq!((ok.samples, ok.points, ok.spacing), (512, 20, Some(0.05)));
    assert!(sqp::Settings::builder().build().is_ok());
    assert!(minimise::Settings::builder().build().is_ok());
}

#[test]
fn a_struct_literal_is_held_to_the_same_rules() {
    let settings = pareto::Settings {
        samples: 64,
        points: 0,
        ..pareto::Settings::default()
    };
    match pareto::run(&Refusing, &settings, &Silent) {
        Err(pareto::Error::Settings(e)) => assert_eq!(e.field, "points"),
        other => panic!(
            "expected a settings error, got {:?}",
            other.map(|r| r.front.len())
        ),
    }
    let settings = pareto::Settings {
        samples: 64,
        ..pareto::Settings::default()
    };
    assert!(matches!(
        pareto::explore(&Refusing, &settings, 32..65, &Silent),
        Err(pareto::Error::Range {
            start: 32,
            end: 65,
            samples: 64
        })
    ));
    let bad = minimise::Settings {
        samples: 0,
        ..minimise::Settings::default()
    };
    assert_eq!(
        minimise::run(&Refusing, &bad, &Silent)
            .err()
            .map(field)
            .as_deref(),
        Some("samples")
    );
}

#[test]
fn refusals_are_counted_and_the_first_kept_with_their_designs() {
    let settings = pareto::Settings::builder()
        .samples(256)
        .points(10)
        .spacing(Some(0.1))
        .build()
        .unwrap();
    let run = pareto::run(&Refusing, &settings, &Silent).unwrap();
    // A tenth of the box [−5, 5] refuses: about 26 of 256 samples.
    assert!(
        (15..=40).contains(&run.refused.count),
        "{}",
        run.refused.count
    );
    assert_eq!(run.refused.first.len(), Refused::KEPT);
    for f in &run.refused.first {
        assert!(f.x[0] < -4.0 && f.x[0] >= -5.0, "{:?}", f.x);
        assert_eq!(f.error, format!("x = {} is below −4", f.x[0]));
    }
    assert_eq!(run.termination, Reason::Completed);
    // The same refusals from pieces of the sample, added in order.
    let a = pareto::explore(&Refusing, &settings, 0..128, &Silent).unwrap();
    let b = pareto::explore(&Refusing, &settings, 128..256, &Silent).unwrap();
    let mut both = a.refused.clone();
    both.add(b.refused.clone());
    assert_eq!(both.count, run.refused.count);
    assert_eq!(both.first, run.refused.first);
}

#[test]
fn every_reason_has_a_code_and_words() {
    let run = pareto::run(
        &Refusing,
        &pareto::Settings::builder()
            .samples(256)
            .points(10)
            .spacing(Some(0.1))
            .build()
            .unwrap(),
        &Silent,
    )
    .unwrap();
    assert_eq!(run.spacing.stopped, Reason::SpacingMet);
    assert_eq!(run.spacing.stopped.code(), "spacing_met");
    assert!(!run.spacing.stopped.cut_short());
    assert!(Reason::EvaluationBudget.cut_short() && Reason::SubproblemBudget.cut_short());
    assert!(Reason::Stalled.converged() && !Reason::IterationLimit.converged());
}
