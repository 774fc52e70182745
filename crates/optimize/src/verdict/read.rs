//! A verdict read back from a result (what `optimize merge` counts): every
//! field as written, each metric name checked against the registry.

use super::{ModelVerdict, Violation};
use crate::named::Named;
use serde::Deserialize;

/// A [`Violation`] as a result spells it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ViolationRead {
    metric: String,
    #[serde(default)]
    scenario: Option<String>,
    value: f64,
    limit: f64,
    ratio: f64,
}

impl TryFrom<ViolationRead> for Violation {
    type Error = String;
    fn try_from(v: ViolationRead) -> Result<Self, String> {
        Ok(Self {
            metric: crate::named::known_metric(&v.metric)?,
            scenario: v.scenario,
            value: v.value,
            limit: v.limit,
            ratio: v.ratio,
        })
    }
}

/// A [`ModelVerdict`] as a result spells it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelVerdictRead {
    feasible: bool,
    violations: Vec<Violation>,
    #[serde(default)]
    objectives: Option<Named>,
    #[serde(default)]
    tolerance: Option<f64>,
    #[serde(default)]
    not_checked: Vec<String>,
    #[serde(default)]
    error: Option<String>,
}

impl TryFrom<ModelVerdictRead> for ModelVerdict {
    type Error = String;
    fn try_from(v: ModelVerdictRead) -> Result<Self, String> {
        Ok(Self {
            feasible: v.feasible,
            violations: v.violations,
            objectives: v.objectives,
            tolerance: v.tolerance,
            not_checked: v
                .not_checked
                .iter()
                .map(|m| crate::named::known_metric(m))
                .collect::<Result<_, _>>()?,
            error: v.error,
        })
    }
}

impl<'de> Deserialize<'de> for Violation {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Self::try_from(ViolationRead::deserialize(d)?).map_err(serde::de::Error::custom)
    }
}

impl<'de> Deserialize<'de> for ModelVerdict {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Self::try_from(ModelVerdictRead::deserialize(d)?).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verdict::{Verdict, Verdicts};

    fn verdict() -> Verdict {
        let broken = ModelVerdict {
            feasible: false,
            violations: vec![Violation {
                metric: "dyn_load_rms",
                scenario: Some("laden".into()),
                value: 1280.0,
                limit: 1000.0,
                ratio: 1.28,
            }],
            objectives: Some(Named(vec![("power_total", 3057.2), ("accel_rms", 2.86)])),
            tolerance: Some(0.05),
            not_checked: vec!["accel_avg"],
            error: None,
        };
        Verdict {
            model: ModelVerdict {
                feasible: true,
                violations: Vec::new(),
                objectives: None,
                tolerance: None,
                not_checked: Vec::new(),
                error: None,
            },
            linear: broken.clone(),
            time_domain: Some(ModelVerdict {
                error: Some("interrupted".into()),
                ..broken
            }),
        }
    }

    #[test]
    fn a_verdict_reads_back_as_it_was_written() {
        let v = verdict();
        let text = serde_json::to_string(&v).unwrap();
        let back: Verdict = serde_json::from_str(&text).unwrap();
        assert_eq!(back, v);
        // And its counts are the counts of the verdict written.
        assert_eq!(Verdicts::of(&[back]), Verdicts::of(&[v]));
    }

    #[test]
    fn an_unknown_metric_or_field_is_refused() {
        let text = serde_json::to_string(&verdict()).unwrap();
        for bad in [
            text.replace("\"dyn_load_rms\"", "\"dyn_load_rmss\""),
            text.replace("\"accel_avg\"", "\"accel_avgg\""),
            text.replace("\"power_total\"", "\"power_totall\""),
            text.replace("\"ratio\"", "\"ratios\""),
        ] {
            let e = serde_json::from_str::<Verdict>(&bad)
                .unwrap_err()
                .to_string();
            assert!(e.contains("unknown"), "{e}");
        }
    }
}
