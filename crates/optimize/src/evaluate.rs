//! `"kind": "evaluate"`: every metric of each design, for the traditional
//! suspension at the same ξ, the HVRS under the study's blend, and the
//! unblended HVRS.

use crate::report::{design_json, metrics_json};
use crate::study::EvaluateStudy;
use serde_json::{Value, json};
use suspension::{PairMetrics, Result as ModelResult};

/// The results of an evaluate study.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// One entry per design, in study order: metrics or the model's reason.
    pub results: Vec<ModelResult<PairMetrics>>,
}

/// Evaluates every design (fast path).
pub fn run(study: &EvaluateStudy) -> Evaluation {
    Evaluation {
        results: study
            .designs
            .iter()
            .map(|d| study.model.evaluate(d))
            .collect(),
    }
}

impl Evaluation {
    /// `{"results": [...]}` entries; a design the model cannot evaluate is
    /// reported as infeasible with the reason, never as NaN.
    pub fn json(&self, study: &EvaluateStudy) -> Vec<Value> {
        study
            .designs
            .iter()
            .zip(&self.results)
            .map(|(d, r)| match r {
                Ok(m) => json!({
                    "design": design_json(d),
                    "traditional": metrics_json(&m.traditional),
                    "hvrs": metrics_json(&m.hvrs),
                    "hvrs_linear": metrics_json(&m.hvrs_linear),
                }),
                Err(e) => json!({"design": design_json(d), "infeasible": e.to_string()}),
            })
            .collect()
    }

    /// A few lines for the terminal.
    pub fn summary(&self, study: &EvaluateStudy) -> String {
        let mut out = format!(
            "{:>4} {:>6} {:>6} {:>7} {:>6} {:>6} | {:>9} {:>9} {:>9} | {:>8} {:>8}\n",
            "#",
            "delta",
            "chi",
            "vsigma",
            "u_h",
            "xi",
            "P_trad W",
            "P_hvrs W",
            "P_lin W",
            "a_trad",
            "a_hvrs"
        );
        for (i, (d, r)) in study.designs.iter().zip(&self.results).enumerate() {
            let head = format!(
                "{:>4} {:>6.3} {:>6.3} {:>7.4} {:>6.3} {:>6.3}",
                i,
                d.delta(),
                d.chi(),
                d.varsigma(),
                d.u_h(),
                d.xi()
            );
            match r {
                Ok(m) => out.push_str(&format!(
                    "{head} | {:>9.1} {:>9.1} {:>9.1} | {:>8.4} {:>8.4}\n",
                    m.traditional.power_total,
                    m.hvrs.power_total,
                    m.hvrs_linear.power_total,
                    m.traditional.accel_rms,
                    m.hvrs.accel_rms
                )),
                Err(e) => out.push_str(&format!("{head} | infeasible: {e}\n")),
            }
        }
        out
    }
}
