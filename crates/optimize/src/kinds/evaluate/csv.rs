//! The evaluate kind's CSV table: its header and a row's line.

use super::Evaluate;
use super::report::DesignResult;
use crate::kinds::search::{design_csv_header, design_csv_row};

impl Evaluate {
    /// The CSV's header line (with its newline): the scenario (studies
    /// with scenarios), the five variables, why the model refused the
    /// design (empty when it did not), then each reported metric of the
    /// traditional car, the HVRS in the study's model and the unblended
    /// HVRS, named as the JSON's keys with the unit (`hvrs_power_total_W`).
    pub(super) fn csv_header(&self) -> String {
        let metrics: Vec<_> = self
            .metrics
            .metrics()
            .iter()
            .map(|m| (m.name(), m.unit()))
            .collect();
        design_csv_header(
            !self.scenarios.is_empty(),
            &["traditional", "hvrs", "hvrs_linear"],
            &metrics,
        )
    }

    /// One row's CSV line (with its newline), as [`Evaluate::csv_header`].
    pub(super) fn csv_row(&self, r: &DesignResult) -> String {
        let metrics = self.metrics.metrics();
        let (d, scenario, values) = match r {
            DesignResult::Evaluated {
                design,
                scenario,
                traditional,
                hvrs,
                hvrs_linear,
            } => (
                design,
                scenario,
                Ok([traditional, hvrs, hvrs_linear]
                    .iter()
                    .flat_map(|v| metrics.iter().map(|m| m.get(v)))
                    .collect()),
            ),
            DesignResult::Infeasible {
                design,
                scenario,
                infeasible,
            } => (design, scenario, Err(infeasible.as_str())),
        };
        design_csv_row(
            (!self.scenarios.is_empty()).then_some(scenario.as_deref()),
            d,
            values,
            3 * metrics.len(),
        )
    }
}
