//! An optimise study's summary: the optimum and whether it holds every
//! constraint, its active constraints with what relaxing each buys, the
//! scenario that sets the objective, the verdicts, and the start's.

use super::Optimise;
use super::report::{ActiveConstraint, OptimiseOutput, StartReport};
use crate::kinds::search::Binding;
use crate::report::{sig, sig5};

/// The summary's text.
pub(super) fn summary(study: &Optimise, out: &OptimiseOutput) -> String {
    let refused: String = out
        .notes
        .iter()
        .map(|w| format!("warning: {w}\n"))
        .collect();
    let Some(o) = &out.optimum else {
        return format!("no optimum: every start failed\n{refused}");
    };
    let metric = study.space.problem.objectives[0];
    let (name, unit) = (metric.name(), crate::report::unit_words(metric.unit()));
    let var = |v: f64| sig(v, 4);
    let d = &o.design;
    let mut s = format!(
        "optimum {name} = {} {unit} ({}) at delta {}, chi {}, varsigma {}, u_h {}, xi {}\n",
        sig5(o.objective.0[0].1),
        holds(o.feasible, "breaks a constraint"),
        var(d.delta()),
        var(d.chi()),
        var(d.varsigma()),
        var(d.u_h()),
        var(d.xi())
    );
    if metric.measure() == suspension::metrics::Measure::ComfortRms
        && let Some(words) = crate::report::comfort_words(o.objective.0[0].1)
    {
        s.push_str(&format!("  {name}: ISO 2631-1 Annex C reads {words}\n"));
    }
    for a in &o.active_constraints {
        s.push_str(&active_line(a, metric));
    }
    if let Some(b) = &o.binding_scenario {
        s.push_str(&binding_lines(b));
    }
    s.push_str(&o.verdict.lines("  optimum"));
    if let Some(StartReport::Evaluated {
        objective,
        feasible,
        verdict,
        ..
    }) = &out.start
    {
        s.push_str(&format!(
            "  start: {name} = {} {unit}, {}\n",
            sig5(*objective),
            holds(*feasible, "breaks a constraint (below)")
        ));
        s.push_str(&verdict.lines("  start"));
    }
    s.push_str(&format!("{} evaluations\n", out.evaluations));
    s.push_str(&refused);
    s
}

/// Whether a design holds every constraint, in words (`breaks` otherwise).
fn holds(feasible: bool, breaks: &'static str) -> &'static str {
    if feasible {
        "holds every constraint"
    } else {
        breaks
    }
}

/// An active constraint's line: its value at its limit, and what relaxing
/// the limit by 1 % changes `objective` by (its multiplier), in its unit.
fn active_line(a: &ActiveConstraint, objective: suspension::Metric) -> String {
    // A unit after a number; none for a dimensionless quantity.
    let after = |u: &str| match u {
        "1" | "" => String::new(),
        u => format!(" {u}"),
    };
    let unit = after(suspension::Metric::from_name(a.metric).map_or("", |m| m.unit()));
    // The change is the objective's, in the objective's unit.
    let objective_unit = after(objective.unit());
    format!(
        "  active: {} = {}{unit} at its limit {}{unit} in the {}{}; relaxing the limit by 1 % changes {} by {}{objective_unit}\n",
        a.metric,
        sig5(a.value),
        sig5(a.max),
        a.model.words(),
        a.scenario
            .as_ref()
            .map_or(String::new(), |n| format!(", scenario {n}")),
        objective.name(),
        sig5(-0.01 * a.multiplier),
    )
}

/// The scenario that sets each aggregated objective.
fn binding_lines(b: &Binding) -> String {
    b.objectives
        .iter()
        .map(|x| match x.share {
            Some(share) => format!(
                "  {} (weighted mean): scenario {} contributes most, {:.1} % of it\n",
                x.objective,
                x.scenario,
                100.0 * share
            ),
            None => format!(
                "  {} (worst) is set by scenario {}\n",
                x.objective, x.scenario
            ),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::ModelKind;
    use suspension::Metric;

    #[test]
    fn an_active_constraint_says_the_objective_changes_in_the_objectives_unit() {
        let a = ActiveConstraint {
            metric: "accel_rms",
            scenario: None,
            model: ModelKind::Linear,
            value: 2.5,
            max: 2.5,
            slack: 0.0,
            multiplier: 1234.5,
        };
        let objective = Metric::from_name("power_damper").unwrap();
        assert_eq!(
            active_line(&a, objective),
            "  active: accel_rms = 2.5000 m/s^2 at its limit 2.5000 m/s^2 in the linear model; relaxing the limit by 1 % changes power_damper by -12.345 W\n"
        );
        // The study's own model is named as the summary names it.
        let study = ActiveConstraint {
            model: ModelKind::Model,
            ..a.clone()
        };
        assert!(active_line(&study, objective).contains("in the study model;"));
        // A dimensionless objective has no unit after its change.
        let objective = Metric::from_name("dyn_load_rms").unwrap();
        assert!(active_line(&a, objective).ends_with("changes dyn_load_rms by -12.345\n"));
    }
}
