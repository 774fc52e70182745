//! The CSV beside a simulation's result (`--format csv`): one line per
//! row, no spectra or series.

use super::Simulate;
use super::report::DesignRun;
use crate::kinds::search::{design_csv_header, design_csv_row};
use suspension::TimeMetric;

impl Simulate {
    /// The CSV's header line (with its newline): the scenario (studies
    /// with scenarios), the five variables, why the design could not be
    /// simulated (empty when it was), then every time-domain metric of the
    /// traditional car and of the HVRS, named as the JSON's keys with the
    /// unit (`hvrs_power_damper_W`); no spectra or series.
    pub(super) fn csv_header(&self) -> String {
        let metrics: Vec<_> = TimeMetric::ALL
            .iter()
            .map(|m| (m.name(), m.unit()))
            .collect();
        design_csv_header(
            !self.scenarios.is_empty(),
            &["traditional", "hvrs"],
            &metrics,
        )
    }

    /// One row's CSV line (with its newline), as [`Simulate::csv_header`].
    pub(super) fn csv_row(&self, r: &DesignRun) -> String {
        let (d, scenario, values) = match r {
            DesignRun::Simulated {
                design,
                scenario,
                traditional,
                hvrs,
                ..
            } => (
                design,
                scenario,
                Ok([traditional, hvrs]
                    .iter()
                    .flat_map(|v| TimeMetric::ALL.iter().map(|m| m.get(v)))
                    .collect()),
            ),
            DesignRun::Infeasible {
                design,
                scenario,
                infeasible,
            } => (design, scenario, Err(infeasible.as_str())),
        };
        design_csv_row(
            (!self.scenarios.is_empty()).then_some(scenario.as_deref()),
            d,
            values,
            2 * TimeMetric::ALL.len(),
        )
    }
}
