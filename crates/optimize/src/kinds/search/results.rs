//! Pieces of the search kinds' results: named values, constraint states,
//! the CSV of a set of points.

use super::*;

/// Named values serialised as a JSON object in their order
/// (`{"power_total": 3057.2, "accel_rms": 2.86}`).
#[derive(Debug, Clone, PartialEq)]
pub struct Named(pub Vec<(&'static str, f64)>);

impl Serialize for Named {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl Named {
    /// The objectives of a point by name.
    pub fn objectives(space: &Space, values: &[f64]) -> Self {
        Self(
            space
                .problem
                .objectives
                .iter()
                .zip(values)
                .map(|(m, v)| (m.name(), *v))
                .collect(),
        )
    }
}

/// A constraint's state at a point.
#[derive(Debug, Clone, Serialize)]
pub struct ConstraintState {
    /// Metric name.
    pub metric: &'static str,
    /// The model it is evaluated in.
    pub model: ModelKind,
    /// Its value, SI.
    pub value: f64,
    /// Its limit, SI.
    pub max: f64,
    /// value ≤ max (to the feasibility tolerance).
    pub satisfied: bool,
}

impl ConstraintState {
    /// Every constraint of `space` at a point with constraint values `g`.
    pub fn all(space: &Space, metrics: &Metrics, linear: Option<&Metrics>, g: &[f64]) -> Vec<Self> {
        space
            .problem
            .constraint_rows()
            .zip(g)
            .map(|((k, c), g)| Self {
                metric: c.metric.name(),
                model: k,
                value: c.metric.get(match k {
                    ModelKind::Linear => linear.unwrap_or(metrics),
                    _ => metrics,
                }),
                max: c.max,
                satisfied: *g <= crate::search::FEASIBILITY_TOL,
            })
            .collect()
    }
}

/// The CSV of evaluated points: the five variables, whether every
/// constraint holds in the study's model, the linear model and the time
/// domain (empty when not simulated), every metric, and every metric of the
/// unblended model prefixed `linear_`.
pub fn csv_of(
    points: &[crate::problem::Point],
    verdicts: &[&crate::verdict::Verdict],
    set: &crate::study::metrics::MetricSet,
) -> String {
    let mut out = String::from(
        "delta,chi,varsigma,u_h,xi,feasible_model,feasible_linear,feasible_time_domain",
    );
    for m in set.metrics() {
        out.push(',');
        out.push_str(m.name());
    }
    for m in set.metrics() {
        out.push_str(",linear_");
        out.push_str(m.name());
    }
    out.push('\n');
    for (p, v) in points.iter().zip(verdicts) {
        let d = &p.payload.design;
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{}",
            d.delta(),
            d.chi(),
            d.varsigma(),
            d.u_h(),
            d.xi(),
            v.model.feasible,
            v.linear.feasible,
            v.time_domain
                .as_ref()
                .map_or(String::new(), |t| t.feasible.to_string())
        ));
        for m in set.metrics() {
            out.push_str(&format!(",{}", m.get(&p.payload.metrics)));
        }
        for m in set.metrics() {
            match &p.payload.linear {
                Some(l) => out.push_str(&format!(",{}", m.get(l))),
                None => out.push(','),
            }
        }
        out.push('\n');
    }
    out
}
