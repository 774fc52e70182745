//! `"metrics"`: which frequency-domain metrics a study reports (evaluate,
//! sweep). The evaluator then computes only what the set needs (the average
//! amplitudes' square root per frequency only when an `*_avg` metric is
//! asked) and the result, its CSV and its summary carry only those metrics.

use super::Ctx;
use crate::error::StudyError;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};
use std::collections::BTreeMap;
use suspension::frequency::fast::Needs;
use suspension::{Metric, Metrics};

/// A result's `"metrics"` (names, in result order) and `"units"` (each
/// one's SI unit, by name), from [`MetricSet::reported`].
#[derive(Debug, Serialize)]
pub struct Reported {
    /// The metrics reported, by name, in result order.
    pub metrics: Vec<&'static str>,
    /// The SI unit of each metric reported.
    pub units: BTreeMap<&'static str, &'static str>,
}

/// The chosen metrics, in the order of [`Metric::ALL`] (the order of the
/// full result), whatever order the file lists them in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MetricSet(Vec<Metric>);

impl Default for MetricSet {
    fn default() -> Self {
        Self::all()
    }
}

impl MetricSet {
    /// Every metric.
    pub fn all() -> Self {
        Self(Metric::ALL.to_vec())
    }

    /// Validates the names of `field` (absent: every metric). Errors name
    /// `field[i]`, the value and the metrics allowed.
    pub fn resolve(names: Option<&[String]>, field: &str, ctx: &Ctx) -> Result<Self, StudyError> {
        let Some(names) = names else {
            return Ok(Self::all());
        };
        if names.is_empty() {
            return Err(ctx.value(
                field,
                "needs at least one metric (leave it out for every metric)",
                &serde_json::json!([]),
            ));
        }
        let mut chosen = Vec::with_capacity(names.len());
        for (i, name) in names.iter().enumerate() {
            let here = format!("{field}[{i}]");
            let m = named(name, &here, ctx)?;
            if chosen.contains(&m) {
                return Err(ctx.value(
                    &here,
                    "is listed twice",
                    &serde_json::Value::String(name.clone()),
                ));
            }
            chosen.push(m);
        }
        chosen.sort();
        Ok(Self(chosen))
    }

    /// The metrics, in [`Metric::ALL`] order.
    pub fn metrics(&self) -> &[Metric] {
        &self.0
    }

    /// Their names, in result order (a result's `"metrics"`).
    pub fn names(&self) -> Vec<&'static str> {
        self.0.iter().map(|m| m.name()).collect()
    }

    /// Each one's SI unit, by name (a result's `"units"`).
    pub fn units(&self) -> BTreeMap<&'static str, &'static str> {
        self.0.iter().map(|m| (m.name(), m.unit())).collect()
    }

    /// A result's `"metrics"` and `"units"` fields, as one object (the
    /// fields a streaming kind writes before its rows).
    pub fn reported(&self) -> Reported {
        Reported {
            metrics: self.names(),
            units: self.units(),
        }
    }

    /// What the evaluator must compute for these metrics.
    pub fn needs(&self) -> Needs {
        Needs {
            means: self.0.iter().any(|m| m.is_average()),
            blend: true,
            traditional: true,
            comfort: self
                .0
                .iter()
                .any(|m| m.measure() == suspension::metrics::Measure::ComfortRms),
        }
    }

    /// `metrics` restricted to this set, for serialising.
    pub fn of<'a>(&'a self, metrics: &'a Metrics) -> Selected<'a> {
        Selected { set: self, metrics }
    }
}

/// The metric called `name` at `field`, or an error naming the field, the
/// value and every metric allowed (objectives, constraints, `"metrics"`).
pub fn named(name: &str, field: &str, ctx: &Ctx) -> Result<Metric, StudyError> {
    Metric::from_name(name).ok_or_else(|| {
        let all: Vec<&str> = Metric::ALL.iter().map(|m| m.name()).collect();
        ctx.value(
            field,
            &format!("unknown metric; one of {}", all.join(", ")),
            &serde_json::Value::String(name.into()),
        )
    })
}

/// A [`Metrics`] seen through a [`MetricSet`]: serialises as an object with
/// the chosen metrics only, named as in study files.
#[derive(Debug, Clone, Copy)]
pub struct Selected<'a> {
    set: &'a MetricSet,
    metrics: &'a Metrics,
}

impl Serialize for Selected<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.set.0.len()))?;
        for m in &self.set.0 {
            map.serialize_entry(m.name(), &m.get(self.metrics))?;
        }
        map.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn absent_means_every_metric_and_serialises_like_metrics() {
        let ctx = Ctx::new(Path::new("s.json"));
        let set = MetricSet::resolve(None, "metrics", &ctx).unwrap();
        assert_eq!(set, MetricSet::all());
        assert_eq!(set.names().len(), Metric::ALL.len());
        assert_eq!(set.units()["accel_rms"], "m/s^2");
        assert_eq!(set.needs(), Needs::ALL);
        let m = Metrics {
            power_total: 1.5,
            accel_avg: 2.0,
            ..Metrics::default()
        };
        assert_eq!(
            serde_json::to_string(&set.of(&m)).unwrap(),
            serde_json::to_string(&m).unwrap()
        );
    }

    #[test]
    fn a_subset_keeps_the_full_order_and_skips_the_averages() {
        let ctx = Ctx::new(Path::new("s.json"));
        let set = MetricSet::resolve(
            Some(&names(&["accel_rms", "power_damper"])),
            "metrics",
            &ctx,
        )
        .unwrap();
        assert_eq!(set.metrics(), &[Metric::PowerDamper, Metric::AccelRms]);
        assert!(!set.needs().means);
        let m = Metrics {
            power_damper: 3.0,
            accel_rms: 0.5,
            ..Metrics::default()
        };
        assert_eq!(
            serde_json::to_string(&set.of(&m)).unwrap(),
            r#"{"power_damper":3.0,"accel_rms":0.5}"#
        );
        let avg = MetricSet::resolve(Some(&names(&["dyn_load_avg"])), "metrics", &ctx).unwrap();
        assert!(avg.needs().means);
    }

    #[test]
    fn bad_lists_name_the_entry() {
        let ctx = Ctx::new(Path::new("s.json"));
        let e = MetricSet::resolve(
            Some(&names(&["power_total", "power_totl"])),
            "metrics",
            &ctx,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("metrics[1]") && e.contains("power_totl"), "{e}");
        assert!(e.contains("accel_rms"), "{e}");
        let e = MetricSet::resolve(Some(&names(&["accel_rms", "accel_rms"])), "metrics", &ctx)
            .unwrap_err()
            .to_string();
        assert!(e.contains("metrics[1]") && e.contains("twice"), "{e}");
        let e = MetricSet::resolve(Some(&[]), "metrics", &ctx)
            .unwrap_err()
            .to_string();
        assert!(e.contains("at least one"), "{e}");
    }
}
