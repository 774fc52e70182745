//! The CSV beside a front's result (`--format csv`): one line per front
//! point, with each scenario's columns after when the study has them.

use super::Pareto;
use super::report::{FrontPoint, ParetoOutput};
use crate::kinds::search::{
    CsvColumns, CsvPoint, csv_append, csv_of, scenario_csv_cells, scenario_csv_header,
};
use crate::verdict::Verdict;
use crate::verify::TimeDomainCheck;

impl Pareto {
    /// The front as CSV: its points' variables, objectives, metrics and
    /// verdicts, the searched configuration's simulation where verified,
    /// and with scenarios each one's cells.
    pub(super) fn front_csv(&self, out: &ParetoOutput) -> String {
        let v: Vec<&Verdict> = out.front.iter().map(|p| &p.verdict).collect();
        // The searched configuration's simulation, where verified.
        let traditional =
            self.space.problem.configuration == crate::problem::Configuration::Traditional;
        let time: Vec<Option<&suspension::TimeMetrics>> = out
            .front
            .iter()
            .map(|f| match &f.verification.time_domain {
                Some(TimeDomainCheck::Simulated {
                    traditional: t,
                    hvrs,
                    ..
                }) => Some(if traditional { t } else { hvrs }),
                _ => None,
            })
            .collect();
        let robust = !self.space.scenarios.is_empty();
        let all = crate::study::metrics::MetricSet::all();
        let rows: Vec<CsvPoint> = out.front.iter().map(FrontPoint::csv_point).collect();
        let csv = csv_of(
            &rows,
            &v,
            CsvColumns {
                set: &all,
                objectives: &self.space.problem.objectives,
                worst: robust,
            },
            // With scenarios each is simulated: their columns follow.
            (self.verify.is_some() && !robust).then_some(time.as_slice()),
        );
        if !robust {
            return csv;
        }
        let timed = self.verify.is_some();
        let rows: Vec<String> = out
            .front
            .iter()
            .map(|f| {
                let each: Vec<Verdict> = f.scenarios.iter().map(|s| s.verdict.clone()).collect();
                let metrics = f.scenarios.iter().map(|s| &s.metrics);
                scenario_csv_cells(&self.space, metrics, &each, timed)
            })
            .collect();
        csv_append(&csv, &scenario_csv_header(&self.space, timed), &rows)
    }
}
