//! The words on a front's figures: the notes under them (the road, the
//! model, the scenarios, the limits), and the limits the paper's design
//! breaks, on its legend entry and in a note.

use super::Pareto;
use crate::kinds::search::{ScenarioReport, model_words};
use crate::plot::tick_label;
use crate::problem::{ModelKind, Point};
use suspension::{Blend, Metric};

/// A limit the paper's design breaks: the metric, the model's words, the
/// scenario (none without scenarios) and the excess (fraction over).
pub(super) type Break = (Metric, &'static str, Option<usize>, f64);

impl Pareto {
    /// The notes under every figure of the front: the road, the model,
    /// what "holds physically" means, the scenarios, a piece of the sample,
    /// the limits.
    pub(super) fn notes(&self, scenarios: &[ScenarioReport], sampled: bool) -> Vec<String> {
        self.notes_for(scenarios, sampled, true)
    }

    /// The notes under a figure of the front's designs (its variables
    /// along it, its parallel coordinates), which draws neither verdicts
    /// nor scenarios: the road, the model, the scenarios, a piece of the
    /// sample, the limits.
    pub(super) fn design_notes(&self, scenarios: &[ScenarioReport], sampled: bool) -> Vec<String> {
        self.notes_for(scenarios, sampled, false)
    }

    /// The notes, with what "holds physically" means and how the scenarios
    /// are drawn on the `front` figures.
    fn notes_for(&self, scenarios: &[ScenarioReport], sampled: bool, front: bool) -> Vec<String> {
        let p = &self.space.problem;
        let mut notes = Vec::from(self.space.road_and_model_notes());
        if front {
            notes.push(
                if self.verify.is_some() {
                    "holds physically: every limit holds in the linear model and in the time-domain simulation"
                } else {
                    "holds physically: every limit holds in the linear model (not simulated: verify is off)"
                }
                .into(),
            );
        }
        if !scenarios.is_empty() {
            notes.push(self.scenarios_note(scenarios.len(), front.then_some(p.objectives.len())));
        }
        if sampled {
            notes.push(
                "exploration only: the feasible samples no other sample dominates, not refined \
                 by subproblems, not simulated"
                    .into(),
            );
        }
        notes.extend(self.space.limit_notes());
        notes
    }

    /// The note of a study with scenarios: how many, how the objectives
    /// are taken over them, and how each is drawn on a front figure of `k`
    /// objectives (none: not drawn).
    fn scenarios_note(&self, n: usize, k: Option<usize>) -> String {
        format!(
            "{} scenarios; objectives {} over them; one hardware, designed on the nominal car{}",
            n,
            match self.space.aggregate_report() {
                Some(a) if a.0.iter().all(|(_, x)| *x == "worst") => "the worst".to_string(),
                Some(a) if a.0.iter().all(|(_, x)| *x == "mean") => "the mean".to_string(),
                Some(a) =>
                    a.0.iter()
                        .map(|(n, x)| format!("{n} {x}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                None => String::new(),
            },
            match k {
                Some(2) =>
                    "; lines (broken at the front's discontinuities): each scenario at the front's designs",
                Some(_) => "; rings: each scenario at the front's designs",
                None => "",
            }
        )
    }

    /// Which limits the paper's design breaks, by how much, in which
    /// model (and scenario): those the search holds, and the linear
    /// model's too where the search does not hold it (`nominal`: the study
    /// has no scenarios).
    pub(super) fn paper_breaks(&self, paper: Option<&Point>, nominal: bool) -> Vec<Break> {
        let p = &self.space.problem;
        let blended = self.space.model.blend() != Blend::None;
        paper
            .map(|q| {
                let mut broken: Vec<_> = p
                    .constraint_rows()
                    .zip(&q.constraints)
                    .filter(|(_, g)| **g > pareto_search::FEASIBILITY_TOL)
                    .map(|(r, g)| {
                        (
                            r.constraint.metric,
                            model_words(r.model, blended),
                            r.case,
                            *g,
                        )
                    })
                    .collect();
                if let (false, true, true, Some(linear)) = (
                    p.feasible_in.contains(&ModelKind::Linear),
                    p.has_separate_linear_model(),
                    nominal,
                    q.payload.linear.as_ref(),
                ) {
                    for c in &p.constraints {
                        let g = c.metric.get(linear) / c.max - 1.0;
                        if g > pareto_search::FEASIBILITY_TOL {
                            broken.push((
                                c.metric,
                                model_words(ModelKind::Linear, blended),
                                None,
                                g,
                            ));
                        }
                    }
                }
                broken
            })
            .unwrap_or_default()
    }
}

/// The paper's design's legend entry: the metrics it breaks, in which
/// models.
pub(super) fn paper_name(paper_breaks: &[Break]) -> String {
    let mut metrics: Vec<&str> = Vec::new();
    let mut models: Vec<&str> = Vec::new();
    for (m, model, _, _) in paper_breaks {
        if !metrics.contains(&m.short()) {
            metrics.push(m.short());
        }
        if !models.contains(model) {
            models.push(model);
        }
    }
    if paper_breaks.is_empty() {
        "paper's design".to_string()
    } else {
        format!(
            "paper's design, breaks {} in {}",
            metrics.join(" and "),
            models.join(" and ")
        )
    }
}

/// The note of the paper's design's excesses: by limit and model, the
/// excess (its range over the scenarios that break it, and which ones).
pub(super) fn excess_note(paper_breaks: &[Break], scenarios: &[ScenarioReport]) -> String {
    // (limit, model, [(scenario, excess)]).
    type Group<'a> = (Metric, &'a str, Vec<(Option<usize>, f64)>);
    let mut groups: Vec<Group> = Vec::new();
    for &(m, model, case, g) in paper_breaks {
        match groups
            .iter_mut()
            .find(|(gm, gmodel, _)| *gm == m && *gmodel == model)
        {
            Some((_, _, v)) => v.push((case, g)),
            None => groups.push((m, model, vec![(case, g)])),
        }
    }
    let pct = |g: f64| tick_label((1000.0 * g).round() / 10.0);
    let words: Vec<String> = groups
        .iter()
        .map(|(m, model, v)| {
            let lo = v.iter().map(|x| x.1).fold(f64::INFINITY, f64::min);
            let hi = v.iter().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max);
            let by = if v.len() > 1 {
                format!("{}–{}", pct(lo), pct(hi))
            } else {
                pct(hi)
            };
            let cases = match (v.len(), v[0].0) {
                (_, None) => String::new(),
                (1, Some(c)) => format!(" ({})", scenarios[c].name),
                (2, _) if scenarios.len() == 2 => " (both scenarios)".to_string(),
                (n, _) if n == scenarios.len() => format!(" (all {n} scenarios)"),
                (n, _) => format!(" ({n} of {} scenarios)", scenarios.len()),
            };
            format!("{} by {by} % in {model}{cases}", m.short())
        })
        .collect();
    format!("paper's design over its limits: {}", words.join(", "))
}
