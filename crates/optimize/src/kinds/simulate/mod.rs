//! `"kind": "simulate"`: the traditional suspension and the HVRS of each
//! design on one random road in the time domain.
//!
//! One idea a file: `file.rs` the study file as written (serde, schema),
//! `validate.rs` its validation into [`Simulate`], `road.rs` the road a run
//! drives, `run.rs` the run, `report.rs` the result's types, `csv.rs` the
//! CSV beside it, `summary.rs` the terminal summary, `charts.rs` the PSD
//! figures; here the study and its [`StudyKind`] impl.

mod charts;
mod csv;
mod file;
mod report;
mod road;
mod run;
mod summary;
mod validate;

pub use file::SimulateFile;
pub use report::{
    DesignRun, FitReport, IntegratorReport, MeasuredReport, OctaveReport, ProfileReport, Psd,
    Recorded, SeriesReport, SimulateConventions, SimulateOutput, SimulateScenario, SpectraPair,
};
pub use road::ADAPTIVE_ROAD_SPACING;

use crate::error::StudyError;
use crate::study::element::{ElementChoice, EndstopChoice};
use crate::study::{Ctx, Env, Figure, Sharding, StudyKind};
use suspension::time::{ProfileSpec, SimulationConfig};
use suspension::{Design, FrequencyModel};

/// The study.
#[derive(Debug, Clone)]
pub struct Simulate {
    /// Vehicle and road (the road's frequency-domain model gives defaults such
    /// as the suspension stroke).
    pub model: FrequencyModel,
    /// The road profile to generate.
    pub profile: ProfileSpec,
    /// A measured profile instead (the file as written, its points).
    pub measured: Option<(String, suspension::time::MeasuredProfile)>,
    /// The HVRS element.
    pub element: ElementChoice,
    /// The end-stop, if any.
    pub endstop: Option<EndstopChoice>,
    /// Integrator, warm-up, recording.
    pub config: SimulationConfig,
    /// Export the recorded time series (large) besides their PSDs.
    pub export_series: bool,
    /// The designs.
    pub designs: Vec<Design>,
    /// The scenarios (empty: the study's vehicle, road and element alone).
    pub scenarios: Vec<crate::study::scenario::Scenario>,
    /// What each scenario simulates: the study's alone without scenarios.
    cases: Vec<ScenarioSetup>,
}

/// What one scenario simulates: its model (vehicle and road; the hardware
/// on the study's vehicle), its profile and its element.
#[derive(Debug, Clone)]
struct ScenarioSetup {
    name: Option<String>,
    model: FrequencyModel,
    profile: ProfileSpec,
    measured: Option<(String, suspension::time::MeasuredProfile)>,
    element: ElementChoice,
}

impl StudyKind for Simulate {
    const NAME: &'static str = "simulate";
    const SHARDING: Sharding = Sharding::Rows("results");
    const SEEDED: bool = true;
    type File = SimulateFile;
    type Output = SimulateOutput;

    fn validate(f: SimulateFile, ctx: &Ctx) -> Result<Self, StudyError> {
        validate::validate(f, ctx)
    }

    fn inputs(&self) -> Vec<String> {
        let mut files: Vec<String> = Vec::new();
        for (file, _) in self.cases.iter().filter_map(|c| c.measured.as_ref()) {
            if !files.contains(file) {
                files.push(file.clone());
            }
        }
        files
    }

    fn seed(&self, env: &Env) -> Option<u64> {
        Some(self.profile_for(env).seed)
    }

    fn work_len(&self) -> usize {
        self.designs.len() * self.cases.len()
    }

    fn run(&self, env: &Env) -> anyhow::Result<SimulateOutput> {
        self.run_rows(env)
    }

    fn done(&self, out: &SimulateOutput) -> Option<String> {
        Some(format!(
            "{} of {} {} written",
            out.written.0,
            out.written.1,
            if self.scenarios.is_empty() {
                "designs"
            } else {
                "scenario-design rows"
            }
        ))
    }

    fn evaluations(&self, out: &SimulateOutput) -> usize {
        out.evaluations
    }

    fn summary(&self, out: &SimulateOutput) -> String {
        self.summary_text(out)
    }

    fn no_figures(&self, out: &SimulateOutput) -> String {
        self.no_figures_reason(out)
    }

    /// PSDs of the first design (the paper's Fig. 9), when recorded.
    fn charts(&self, out: &SimulateOutput) -> anyhow::Result<Vec<Figure>> {
        self.psd_charts(out)
    }
}
