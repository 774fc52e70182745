//! Verdicts counted over a set of results, and their summary lines.

use super::{ModelVerdict, Verdict};
use crate::problem::ModelKind;
use serde::Serialize;

/// The worst violation over a set of results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Worst {
    /// Metric name.
    pub metric: &'static str,
    /// value / limit.
    pub ratio: f64,
}

/// How many results hold in one model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelCount {
    /// Results that hold every constraint.
    pub feasible: usize,
    /// Results judged.
    pub points: usize,
    /// The largest ratio of a broken constraint to its limit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub worst: Option<Worst>,
    /// Results the model could not judge (failed simulations).
    #[serde(skip_serializing_if = "is_zero")]
    pub unchecked: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// Counts per model over a set of results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdicts {
    /// The study's own model.
    pub model: ModelCount,
    /// The linear model.
    pub linear: ModelCount,
    /// The time domain (when verification is on).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_domain: Option<ModelCount>,
    /// Results that break a constraint in the linear model or the time
    /// domain ([`Verdict::holds_physically`] false).
    #[serde(skip)]
    pub fails_physically: usize,
}

fn count<'a>(verdicts: impl Iterator<Item = &'a ModelVerdict>) -> ModelCount {
    let mut c = ModelCount {
        feasible: 0,
        points: 0,
        worst: None,
        unchecked: 0,
    };
    for v in verdicts {
        c.points += 1;
        c.feasible += usize::from(v.feasible);
        c.unchecked += usize::from(v.error.is_some());
        for x in &v.violations {
            if c.worst.as_ref().is_none_or(|w| x.ratio > w.ratio) {
                c.worst = Some(Worst {
                    metric: x.metric,
                    ratio: x.ratio,
                });
            }
        }
    }
    c
}

impl Verdicts {
    /// Counts the verdicts of a set of results.
    pub fn of(verdicts: &[Verdict]) -> Self {
        let simulated = verdicts.iter().any(|v| v.time_domain.is_some());
        Self {
            model: count(verdicts.iter().map(|v| &v.model)),
            linear: count(verdicts.iter().map(|v| &v.linear)),
            time_domain: simulated
                .then(|| count(verdicts.iter().filter_map(|v| v.time_domain.as_ref()))),
            fails_physically: verdicts.iter().filter(|v| !v.holds_physically()).count(),
        }
    }

    /// One line per model, and a plain warning when results fail physically
    /// (`blended`: the study's model is the paper's P(H) blend, not the
    /// linear model).
    pub fn summary(&self, what: &str, blended: bool) -> String {
        let mut s = String::new();
        let mut line = |kind: ModelKind, c: &ModelCount| {
            s.push_str(&format!(
                "{}: {} of {} {what} hold every constraint",
                kind.words(),
                c.feasible,
                c.points
            ));
            if let Some(w) = &c.worst {
                s.push_str(&format!(" (worst {} {:.3} × its limit)", w.metric, w.ratio));
            }
            if c.unchecked > 0 {
                s.push_str(&format!(", {} could not be simulated", c.unchecked));
            }
            s.push('\n');
        };
        line(ModelKind::Model, &self.model);
        line(ModelKind::Linear, &self.linear);
        if let Some(t) = &self.time_domain {
            line(ModelKind::TimeDomain, t);
        }
        let (failing, of) = (self.fails_physically, self.linear.points);
        if failing > 0 {
            let (who, verb, they) = match (failing, of) {
                (1, 1) => ("the only one of the".to_string(), "breaks", "it holds"),
                (f, n) if f == n => (format!("all {n}"), "break", "they hold"),
                (1, n) => (format!("1 of {n}"), "breaks", "it holds"),
                (f, n) => (format!("{f} of {n}"), "break", "they hold"),
            };
            // Where they hold, when every one holds in the study's model.
            let held = if self.model.feasible < self.model.points {
                String::new()
            } else if blended {
                format!(": {they} only in the study's model (the paper's P(H) blend)")
            } else {
                format!(": {they} in the linear model, not in the time domain")
            };
            s.push_str(&format!(
                "warning: {who} {what} {verb} the constraints physically{held}\n"
            ));
        }
        s
    }
}
