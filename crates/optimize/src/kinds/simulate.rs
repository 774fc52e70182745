//! `"kind": "simulate"`: the traditional suspension and the HVRS of each
//! design on one random road in the time domain.

use super::search::{design_csv_header, design_csv_row};
use crate::error::StudyError;
use crate::output::row_text;
use crate::plot::{Chart, Look, Mark, Series, design_note, road_note, tick_label};
use crate::report::Conventions;
use crate::study::designs::{DesignFile, resolve_list};
use crate::study::element::{
    ElementChoice, ElementFile, ElementReport, EndstopChoice, EndstopFile, time_models,
};
use crate::study::model::{ModelFile, frequency_model};
use crate::study::road::ProfileFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{Ctx, Env, Figure, Header, Sharding, StudyKind};
use anyhow::Context;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use suspension::time::{
    Generator, Integrator, ProfileSpec, RoadSamples, Simulation, SimulationConfig, TimeModel,
    simulate::validate, simulate_many,
};
use suspension::{Design, FrequencyModel, ModelError, TimeMetric, TimeMetrics};

/// Sample spacing of the road for the adaptive integrator, s.
pub const ADAPTIVE_ROAD_SPACING: f64 = 5e-5;

/// The file.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulateFile {
    #[allow(dead_code)]
    kind: String,
    /// Free text, copied to the result.
    description: Option<String>,
    /// Directory for SVG figures (as `--plots`, which wins).
    plots: Option<String>,
    /// The quarter car (default: the paper's Table 1).
    #[serde(default)]
    vehicle: VehicleFile,
    /// The road and its profile.
    #[serde(default)]
    road: ProfileFile,
    /// The HVRS element (default: linear).
    #[serde(default)]
    hvrs_element: ElementFile,
    /// An end-stop (absent: none).
    endstop: Option<EndstopFile>,
    /// The integrator (default: RK4 at 1e-4 s).
    #[serde(default)]
    integrator: IntegratorFile,
    /// Series and spectra to record (absent: none).
    record: Option<RecordFile>,
    /// The designs (at least one).
    designs: Vec<DesignFile>,
    /// Named cases (load, tyre, road, profile, element) every design is
    /// simulated in: one row per scenario and design, scenario by scenario.
    #[serde(default)]
    scenarios: Vec<crate::study::scenario::ScenarioFile>,
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
enum IntegratorFile {
    Rk4 {
        #[serde(default = "default_dt")]
        dt_s: f64,
    },
    Adaptive {
        #[serde(default = "default_rtol")]
        rtol: f64,
        #[serde(default = "default_atol")]
        atol: f64,
        #[serde(default = "default_dt_max")]
        dt_max_s: f64,
    },
}

impl Default for IntegratorFile {
    fn default() -> Self {
        IntegratorFile::Rk4 { dt_s: default_dt() }
    }
}

fn default_dt() -> f64 {
    1e-4
}
fn default_rtol() -> f64 {
    1e-6
}
fn default_atol() -> f64 {
    1e-9
}
fn default_dt_max() -> f64 {
    1e-3
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct RecordFile {
    dt_s: f64,
    welch_segment_s: f64,
    series: bool,
}

impl Default for RecordFile {
    fn default() -> Self {
        Self {
            dt_s: 1e-3,
            welch_segment_s: 10.0,
            series: false,
        }
    }
}

/// The study.
#[derive(Debug, Clone)]
pub struct Simulate {
    header: Header,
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
    cases: Vec<Case>,
}

/// What one scenario simulates: its model (vehicle and road; the hardware
/// on the study's vehicle), its profile and its element.
#[derive(Debug, Clone)]
struct Case {
    name: Option<String>,
    model: FrequencyModel,
    profile: ProfileSpec,
    measured: Option<(String, suspension::time::MeasuredProfile)>,
    element: ElementChoice,
}

/// A scenario as a simulation's result reports it.
#[derive(Debug, Serialize)]
pub struct SimulateScenario {
    #[serde(flatten)]
    info: crate::study::scenario::ScenarioInfo,
    profile: ProfileReport,
    hvrs_element: ElementReport,
}

/// Sampling of the road for an integrator, s: dt/2 for RK4 (every stage
/// reads a sample), [`ADAPTIVE_ROAD_SPACING`] for the adaptive one.
fn road_spacing(integrator: Integrator) -> f64 {
    match integrator {
        Integrator::Rk4 { dt } => dt / 2.0,
        Integrator::Adaptive { .. } => ADAPTIVE_ROAD_SPACING,
    }
}

/// Checks that a measured profile covers the warm-up and 1 s measured
/// when driven at `speed_ms` and sampled at `spacing` (errors name `field`).
fn check_covers(
    measured: &Option<(String, suspension::time::MeasuredProfile)>,
    speed_ms: f64,
    spacing: f64,
    warmup_s: f64,
    field: &str,
    ctx: &Ctx,
) -> Result<(), StudyError> {
    if let Some((file, m)) = measured {
        m.window(speed_ms, spacing, warmup_s).map_err(|e| {
            ctx.value(
                field,
                &e.to_string(),
                &serde_json::Value::String(file.clone()),
            )
        })?;
    }
    Ok(())
}

fn integrator(
    f: &IntegratorFile,
    duration_s: Option<f64>,
    hi: f64,
    ctx: &Ctx,
) -> Result<Integrator, StudyError> {
    let num = |field: &str, v: f64, msg: &str| ctx.value(field, msg, &serde_json::json!(v));
    Ok(match *f {
        IntegratorFile::Rk4 { dt_s } => {
            ctx.positive("integrator.dt_s", dt_s)?;
            if 0.5 / hi <= dt_s / 2.0 {
                return Err(num(
                    "integrator.dt_s",
                    dt_s,
                    &format!(
                        "the road sampled at dt/2 must resolve the band edge {hi} Hz: dt < {} s",
                        1.0 / hi
                    ),
                ));
            }
            let steps = duration_s.map_or(1.0, |d| d / dt_s);
            if let Some(duration_s) = duration_s
                && (steps - steps.round()).abs() > 1e-6 * steps
            {
                return Err(num(
                    "integrator.dt_s",
                    dt_s,
                    &format!("must divide road.duration_s = {duration_s} s"),
                ));
            }
            Integrator::Rk4 { dt: dt_s }
        }
        IntegratorFile::Adaptive {
            rtol,
            atol,
            dt_max_s,
        } => {
            for (field, v) in [
                ("integrator.rtol", rtol),
                ("integrator.atol", atol),
                ("integrator.dt_max_s", dt_max_s),
            ] {
                ctx.positive(field, v)?;
            }
            Integrator::Adaptive {
                rtol,
                atol,
                dt_max: dt_max_s,
            }
        }
    })
}

/// One design's two simulations, or why there are none.
// Almost every entry is the large variant: boxing it would only add an
// allocation per design.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum DesignRun {
    /// Both simulations.
    Simulated {
        /// The scenario (studies with scenarios).
        #[serde(skip_serializing_if = "Option::is_none")]
        scenario: Option<String>,
        /// The design.
        design: Design,
        /// The traditional suspension at the same ξ.
        traditional: TimeMetrics,
        /// The HVRS with the study's element.
        hvrs: TimeMetrics,
        /// PSDs (and series) when recorded.
        #[serde(skip_serializing_if = "Option::is_none")]
        spectra: Option<SpectraPair>,
        /// Simulations whose energy balance does not close
        /// ([`suspension::time::energy_warning`]).
        #[serde(skip_serializing_if = "Vec::is_empty")]
        warnings: Vec<String>,
    },
    /// The model refused the design.
    Infeasible {
        /// The scenario (studies with scenarios).
        #[serde(skip_serializing_if = "Option::is_none")]
        scenario: Option<String>,
        /// The design.
        design: Design,
        /// Why.
        infeasible: String,
    },
}

impl DesignRun {
    /// The run without its spectra and series (kept for the summary).
    fn without_spectra(self) -> Self {
        match self {
            DesignRun::Simulated {
                scenario,
                design,
                traditional,
                hvrs,
                warnings,
                ..
            } => DesignRun::Simulated {
                scenario,
                design,
                traditional,
                hvrs,
                spectra: None,
                warnings,
            },
            r => r,
        }
    }
}

/// Spectra of both configurations.
#[derive(Debug, Serialize)]
pub struct SpectraPair {
    /// The traditional suspension.
    pub traditional: Recorded,
    /// The HVRS.
    pub hvrs: Recorded,
}

/// What one simulation recorded.
#[derive(Debug, Serialize)]
pub struct Recorded {
    /// Welch PSDs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub psd: Option<Psd>,
    /// The sampled series (with `"series": true`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub series: Option<SeriesReport>,
}

/// Welch PSDs.
#[derive(Debug, Serialize)]
pub struct Psd {
    /// Frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Sprung acceleration, (m/s²)²/Hz.
    pub accel: Vec<f64>,
    /// Relative dynamic load, 1/Hz.
    pub dyn_load: Vec<f64>,
    /// Deflection, m²/Hz.
    pub deflection: Vec<f64>,
}

/// Sampled series.
#[derive(Debug, Serialize)]
pub struct SeriesReport {
    /// Sample spacing, s.
    pub dt_s: f64,
    /// Sprung acceleration, m/s².
    pub accel: Vec<f64>,
    /// Relative dynamic load, –.
    pub dyn_load: Vec<f64>,
    /// Deflection, m.
    pub deflection: Vec<f64>,
    /// HVRS stroke, m.
    pub hvrs_stroke: Vec<f64>,
}

fn recorded(s: Simulation, export_series: bool) -> Recorded {
    Recorded {
        psd: s.spectra.map(|p| Psd {
            frequency_hz: p.frequency_hz,
            accel: p.accel,
            dyn_load: p.dyn_load,
            deflection: p.deflection,
        }),
        series: s.series.filter(|_| export_series).map(|s| SeriesReport {
            dt_s: s.dt,
            accel: s.accel,
            dyn_load: s.dyn_load,
            deflection: s.deflection,
            hvrs_stroke: s.hvrs_stroke,
        }),
    }
}

/// The profile of a result.
#[derive(Debug, Serialize)]
pub struct ProfileReport {
    generator: &'static str,
    band_hz: [f64; 2],
    duration_s: f64,
    periodic: bool,
    seed: u64,
    /// A measured profile: its file, size and spectrum against ISO 8608.
    #[serde(skip_serializing_if = "Option::is_none")]
    measured: Option<MeasuredReport>,
}

/// A measured profile as a result reports it.
#[derive(Debug, Serialize)]
pub struct MeasuredReport {
    /// The file as the study names it.
    file: String,
    /// Points read.
    points: usize,
    /// First to last point, m.
    length_m: f64,
    /// Mean spacing, m.
    spacing_m: f64,
    /// Per octave of spatial frequency (centred on n0·2^k): the mean
    /// displacement PSD, the Gd(n0) of a standard road at that level and the
    /// ISO 8608 class it falls in.
    octaves: Vec<OctaveReport>,
    /// The least-squares ISO 8608 form over those octaves.
    fit: Option<FitReport>,
}

/// One octave of a measured profile.
#[derive(Debug, Serialize)]
pub struct OctaveReport {
    centre_cycles_per_m: f64,
    psd_m3: f64,
    bins: usize,
    gd_n0_m3: f64,
    class: &'static str,
}

/// The ISO 8608 fit of a measured profile.
#[derive(Debug, Serialize)]
pub struct FitReport {
    gd_n0_m3: f64,
    waviness: f64,
    class: &'static str,
}

fn measured_report(file: &str, m: &suspension::time::MeasuredProfile) -> MeasuredReport {
    let iso = m.iso_classes();
    MeasuredReport {
        file: file.to_string(),
        points: m.len(),
        length_m: m.length(),
        spacing_m: m.spacing(),
        octaves: iso
            .octaves
            .iter()
            .map(|o| OctaveReport {
                centre_cycles_per_m: o.centre_cycles_per_m,
                psd_m3: o.psd_m3,
                bins: o.bins,
                gd_n0_m3: o.gd_n0_m3,
                class: o.class,
            })
            .collect(),
        fit: iso.fit.map(|f| FitReport {
            gd_n0_m3: f.gd_n0_m3,
            waviness: f.waviness,
            class: f.class,
        }),
    }
}

/// The integrator of a result.
#[derive(Debug, Serialize)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum IntegratorReport {
    /// RK4.
    Rk4 {
        /// Step, s.
        dt_s: f64,
        /// How the road is read.
        road_sampling: &'static str,
    },
    /// Dormand–Prince.
    Adaptive {
        /// The scheme.
        scheme: &'static str,
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// Largest step, s.
        dt_max_s: f64,
        /// How the road is read.
        road_sampling: &'static str,
    },
}

/// The conventions of a simulation.
#[derive(Debug, Serialize)]
pub struct SimulateConventions {
    #[serde(flatten)]
    base: Conventions,
    profile: ProfileReport,
    integrator: IntegratorReport,
    warmup_s: f64,
    hvrs_element: ElementReport,
    endstop: Option<EndstopChoice>,
}

/// The result's fields before its rows.
#[derive(Serialize)]
struct SimulateHead {
    /// The SI unit of each metric, by name.
    units: std::collections::BTreeMap<&'static str, &'static str>,
}

/// The result, after its rows (which the run writes as it goes, under
/// `"results"`: one entry per design, in study order, with both
/// simulations' metrics, their spectra when recorded, or why there are
/// none).
#[derive(Debug, Serialize)]
pub struct SimulateOutput {
    /// The scenarios every design is simulated in (rows: scenario by
    /// scenario, every design in each).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<SimulateScenario>,
    /// The conventions the numbers depend on.
    pub conventions: SimulateConventions,
    /// Simulations run (two per design).
    pub evaluations: usize,
    /// The first rows (for the summary; the first one's spectra for the
    /// figures).
    #[serde(skip)]
    pub first: Vec<DesignRun>,
    /// The study's index of the first design run (a shard's start).
    #[serde(skip)]
    pub start: usize,
    /// Designs written, and asked for.
    #[serde(skip)]
    pub written: (usize, usize),
    /// Rows whose energy balance does not close (each row says so in its
    /// `warnings`), and the first few of those warnings with their row.
    #[serde(skip)]
    pub energy_warnings: (usize, Vec<(usize, String)>),
}

/// Rows of the summary table at most (the result file has every design).
const SUMMARY_ROWS: usize = 20;

impl Simulate {
    /// The CSV's header line (with its newline): the scenario (studies
    /// with scenarios), the five variables, why the design could not be
    /// simulated (empty when it was), then every time-domain metric of the
    /// traditional car and of the HVRS, named as the JSON's keys with the
    /// unit (`hvrs_power_damper_W`); no spectra or series.
    fn csv_header(&self) -> String {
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
    fn csv_row(&self, r: &DesignRun) -> String {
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

    /// What the summary says is measured: one road period after the
    /// warm-up, or a measured record's window after it.
    fn measured_words(&self) -> String {
        let warmup = tick_label(self.config.warmup_s);
        let windows: Vec<f64> = self
            .cases
            .iter()
            .filter_map(|c| {
                let (_, m) = c.measured.as_ref()?;
                Some(self.window_s(c.profile.road.speed(), m))
            })
            .collect();
        match windows.first() {
            None => format!(
                "one road period ({} s) after the {warmup} s warm-up",
                tick_label(self.profile.duration_s)
            ),
            Some(w) if windows.iter().all(|x| (x - w).abs() <= 1e-9 * w.abs()) => format!(
                "the measured profile driven once: {} s measured after the {warmup} s warm-up",
                crate::report::sig(*w, 4)
            ),
            Some(_) => format!(
                "each scenario's measured profile driven once: the time after the {warmup} s \
                 warm-up measured (its profile.duration_s)"
            ),
        }
    }

    /// The time a measured profile's window integrates at `speed_ms`
    /// (m/s): whole steps of the record after the warm-up (validated to be
    /// at least 1 s), s.
    fn window_s(&self, speed_ms: f64, m: &suspension::time::MeasuredProfile) -> f64 {
        m.measured_s(speed_ms, self.road_spacing(), self.config.warmup_s)
            .unwrap_or(0.0)
    }

    /// Sampling of the road for the study's integrator, s.
    pub fn road_spacing(&self) -> f64 {
        road_spacing(self.config.integrator)
    }

    /// Checks every design's models against the integrator before any work
    /// (a step too long for a design's fastest mode is a study error).
    fn check(&self, road: &RoadSamples, ctx: &Ctx) -> Result<(), StudyError> {
        // Every scenario's models: the road only lends its sample spacing.
        let pairs = self
            .cases
            .iter()
            .flat_map(|c| self.designs.iter().enumerate().map(move |(i, d)| (c, i, d)));
        for (case, i, d) in pairs {
            let at = |i: usize| match &case.name {
                Some(n) => format!("designs[{i}] in scenario {n:?}"),
                None => format!("designs[{i}]"),
            };
            let (t, h) = time_models(&case.model, case.element, self.endstop, d)
                .map_err(|e| ctx.value(&at(i), &e.to_string(), &"-".into()))?;
            for m in [&t, &h] {
                if let Err(e) = validate(m, road, &self.config) {
                    let got = match self.config.integrator {
                        Integrator::Rk4 { dt } => serde_json::json!(dt),
                        _ => "-".into(),
                    };
                    // The study error adds the value given; the model's
                    // message would repeat it.
                    let why = match e {
                        ModelError::StepTooLong { limit, .. } => {
                            format!("too long for this design: RK4 needs dt < {limit:.3e} s")
                        }
                        e => e.to_string(),
                    };
                    return Err(ctx.value("integrator.dt_s", &format!("{}: {why}", at(i)), &got));
                }
            }
        }
        Ok(())
    }

    /// The road a run drives in a scenario: its measured profile at its
    /// road's speed, or its generated one (`--seed` over the seed).
    fn road_of(&self, case: &Case, env: &Env) -> Result<RoadSamples, crate::error::RunError> {
        let profile = ProfileSpec {
            seed: env.seed.unwrap_or(case.profile.seed),
            ..case.profile
        };
        match &case.measured {
            Some((_, m)) => m.samples(
                profile.road.speed(),
                self.road_spacing(),
                self.config.warmup_s,
            ),
            None => RoadSamples::generate(&profile, self.road_spacing()),
        }
        .map_err(|source| crate::error::RunError::Model {
            context: "sampling the road profile".into(),
            source,
        })
    }

    /// The road profile a run uses: the study's, with `--seed` over its seed.
    fn profile_for(&self, env: &Env) -> ProfileSpec {
        ProfileSpec {
            seed: env.seed.unwrap_or(self.profile.seed),
            ..self.profile
        }
    }

    /// Both simulations of each of `designs` on the road of a scenario, with
    /// the numbers [`simulate`](suspension::time::simulate) gives one at a
    /// time, bitwise: linear models under RK4 run one design per SIMD lane
    /// ([`suspension::time::simulate_many`]).
    fn many(&self, case: &Case, designs: &[Design], road: &RoadSamples) -> Vec<DesignRun> {
        let models: Vec<Result<(TimeModel, TimeModel), ModelError>> = designs
            .iter()
            .map(|d| time_models(&case.model, case.element, self.endstop, d))
            .collect();
        let ok: Vec<&(TimeModel, TimeModel)> = models.iter().flatten().collect();
        let hvrs = simulate_many(
            &ok.iter().map(|p| &p.1).collect::<Vec<_>>(),
            road,
            &self.config,
        );
        let traditional = simulate_many(
            &ok.iter().map(|p| &p.0).collect::<Vec<_>>(),
            road,
            &self.config,
        );
        let mut done = traditional.into_iter().zip(hvrs);
        designs
            .iter()
            .zip(models)
            .map(|(&design, m)| {
                // The models' error, else the traditional car's, else the
                // HVRS's.
                let r = m.and_then(|_| {
                    let (t, h) = done.next().ok_or(ModelError::InvalidNetwork {
                        reason: "a simulation went missing".into(),
                    })?;
                    Ok((t?, h?))
                });
                self.design_run(case, design, r)
            })
            .collect()
    }

    /// A design's row from its two simulations, or from why they failed.
    fn design_run(
        &self,
        case: &Case,
        design: Design,
        run: Result<(Simulation, Simulation), ModelError>,
    ) -> DesignRun {
        let scenario = case.name.clone();
        match run {
            Ok((t, h)) => DesignRun::Simulated {
                warnings: crate::verify::energy_warnings(&t.metrics, &h.metrics),
                scenario,
                design,
                traditional: t.metrics,
                hvrs: h.metrics,
                spectra: t.spectra.is_some().then(|| SpectraPair {
                    traditional: recorded(t, self.export_series),
                    hvrs: recorded(h, self.export_series),
                }),
            },
            Err(e) => DesignRun::Infeasible {
                scenario,
                design,
                infeasible: e.to_string(),
            },
        }
    }

    fn conventions(&self, p: &ProfileSpec) -> SimulateConventions {
        SimulateConventions {
            base: Conventions::time_domain(&self.model),
            profile: self.profile_report(p, &self.measured),
            integrator: match self.config.integrator {
                Integrator::Rk4 { dt } => IntegratorReport::Rk4 {
                    dt_s: dt,
                    road_sampling: "samples at dt/2",
                },
                Integrator::Adaptive { rtol, atol, dt_max } => IntegratorReport::Adaptive {
                    scheme: "Dormand-Prince 5(4)",
                    rtol,
                    atol,
                    dt_max_s: dt_max,
                    road_sampling: "cubic Hermite between samples 5e-5 s apart",
                },
            },
            warmup_s: self.config.warmup_s,
            hvrs_element: self.element.report(),
            endstop: self.endstop,
        }
    }

    fn profile_report(
        &self,
        p: &ProfileSpec,
        measured: &Option<(String, suspension::time::MeasuredProfile)>,
    ) -> ProfileReport {
        match measured {
            None => ProfileReport {
                generator: match p.generator {
                    Generator::Harmonic => "harmonic",
                    Generator::FilteredNoise => "filtered_noise",
                },
                band_hz: [p.band_hz.0, p.band_hz.1],
                duration_s: p.duration_s,
                periodic: true,
                seed: p.seed,
                measured: None,
            },
            Some((file, m)) => {
                let v = p.road.speed();
                ProfileReport {
                    generator: "measured",
                    // What the record resolves at this speed: its length,
                    // and twice its mean spacing.
                    band_hz: [v / m.length(), v / (2.0 * m.spacing())],
                    duration_s: self.window_s(v, m),
                    periodic: false,
                    seed: p.seed,
                    measured: Some(measured_report(file, m)),
                }
            }
        }
    }
}

impl StudyKind for Simulate {
    const NAME: &'static str = "simulate";
    const SHARDING: Sharding = Sharding::Rows("results");
    const SEEDED: bool = true;
    type File = SimulateFile;
    type Output = SimulateOutput;

    fn validate(f: SimulateFile, ctx: &Ctx) -> Result<Self, StudyError> {
        use crate::study::All;
        let (profile, vehicle) = (f.road.resolve(ctx), f.vehicle.resolve(ctx)).all()?;
        let defaults = ModelFile::default();
        let model = frequency_model(
            vehicle,
            profile.spec.road,
            defaults.grid.resolve(ctx)?,
            defaults.blend.blend(),
            ctx,
        )?;
        let element = f.hvrs_element.resolve("hvrs_element", ctx)?;
        let endstop = f.endstop.map(|e| e.resolve(ctx)).transpose()?;
        let hi = profile.spec.band_hz.1;
        // A periodic road's period must hold whole steps; a measured
        // profile's window is cut to whole steps (MeasuredProfile::window).
        let periodic = profile
            .measured
            .is_none()
            .then_some(profile.spec.duration_s);
        let integrator = integrator(&f.integrator, periodic, hi, ctx)?;
        check_covers(
            &profile.measured,
            profile.spec.road.speed(),
            road_spacing(integrator),
            profile.warmup_s,
            "road.profile",
            ctx,
        )?;
        // What is measured: the period, or a measured record's window (whole
        // steps after the warm-up; check_covers found it at least 1 s).
        let duration = match &profile.measured {
            Some((_, m)) => m
                .measured_s(
                    profile.spec.road.speed(),
                    road_spacing(integrator),
                    profile.warmup_s,
                )
                .unwrap_or(0.0),
            None => profile.spec.duration_s,
        };
        let (record_dt, welch_segment_s, export_series) = match &f.record {
            None => (None, 10.0, false),
            Some(rec) => {
                if !(rec.dt_s.is_finite() && rec.dt_s > 0.0 && rec.dt_s < 0.5 / hi) {
                    return Err(ctx.value(
                        "record.dt_s",
                        &format!("must be positive and below 1/(2·{hi} Hz)"),
                        &serde_json::json!(rec.dt_s),
                    ));
                }
                if !(rec.welch_segment_s.is_finite()
                    && rec.welch_segment_s > 0.0
                    && rec.welch_segment_s <= duration)
                {
                    return Err(ctx.value(
                        "record.welch_segment_s",
                        &format!("must be positive and at most the measured time, {duration} s"),
                        &serde_json::json!(rec.welch_segment_s),
                    ));
                }
                (Some(rec.dt_s), rec.welch_segment_s, rec.series)
            }
        };
        let scenarios = crate::study::scenario::resolve_with_simulation(
            &f.scenarios,
            &f.vehicle,
            &f.road.road_file(),
            ctx,
        )?;
        let mut cases = Vec::new();
        for (i, sc) in scenarios.iter().enumerate() {
            let prefix = format!("scenarios[{i}].");
            let at = ctx.within(&prefix);
            let measured = match &sc.profile {
                Some(file) => Some((
                    file.clone(),
                    crate::study::road::read_profile(file, "profile", &at)?,
                )),
                None => profile.measured.clone(),
            };
            check_covers(
                &measured,
                sc.road.speed(),
                road_spacing(integrator),
                profile.warmup_s,
                "profile",
                &at,
            )?;
            if measured.is_some() != profile.measured.is_some() {
                return Err(at.value(
                    "profile",
                    "every scenario drives a measured profile when one does (the integrator's checks differ for periodic and measured roads)",
                    &serde_json::Value::String(sc.profile.clone().unwrap_or_default()),
                ));
            }
            cases.push(Case {
                name: Some(sc.name.clone()),
                model: model.scenario(sc.vehicle, sc.road),
                profile: ProfileSpec {
                    road: sc.road,
                    ..profile.spec
                },
                measured,
                element: match &sc.hvrs_element {
                    Some(e) => e.resolve(&format!("{prefix}hvrs_element"), ctx)?,
                    None => element,
                },
            });
        }
        if cases.is_empty() {
            cases.push(Case {
                name: None,
                model: model.clone(),
                profile: profile.spec,
                measured: profile.measured.clone(),
                element,
            });
        }
        Ok(Self {
            header: Header::new(f.description, f.plots),
            designs: resolve_list(&f.designs, ctx)?,
            scenarios,
            cases,
            model,
            profile: profile.spec,
            measured: profile.measured,
            element,
            endstop,
            config: SimulationConfig {
                integrator,
                warmup_s: profile.warmup_s,
                record_dt,
                welch_segment_s,
                // A study's dt is the user's: too long for a design is an
                // error naming the limit, not a silent substep.
                linear_substeps: false,
            },
            export_series,
        })
    }

    fn header(&self) -> &Header {
        &self.header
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
        let profile = self.profile_for(env);
        let n = self.designs.len();
        let range = env.range(self.work_len());
        // One scenario's road at a time (rows go scenario by scenario).
        let first_case = (range.start / n.max(1)).min(self.cases.len() - 1);
        let probe = self.road_of(&self.cases[first_case], env)?;
        // Validation errors here are the study's (exit 2), found before any
        // work: every scenario's models against the integrator.
        self.check(&probe, &Ctx::new(env.path))?;
        let mut road = Some((first_case, probe));
        let obs = env.observer;
        obs.stage("simulate", range.len());
        env.doc.fields(&SimulateHead {
            units: crate::report::time_units(),
        })?;
        env.doc.begin_rows("results")?;
        // With --format csv, a table beside it, row for row (every shard
        // writes the header, so shards' tables merge).
        if env.csv {
            env.doc.csv(&self.csv_header())?;
        }
        // A few designs per worker at a time (each is a long simulation),
        // written in study order; memory holds one chunk's rows.
        let chunk_len = 4 * rayon::current_num_threads();
        let mut first = Vec::new();
        let mut written = 0;
        let mut energy_warnings = (0, Vec::new());
        let mut start = range.start;
        'chunks: while start < range.end {
            // A chunk stays within one scenario.
            let c = start / n;
            let end = (start + chunk_len).min(range.end).min((c + 1) * n);
            if road.as_ref().is_none_or(|(k, _)| *k != c) {
                // The old road goes before the new one is sampled.
                drop(road.take());
                road = Some((c, self.road_of(&self.cases[c], env)?));
            }
            let (case, samples) = (&self.cases[c], &road.as_ref().map(|r| &r.1));
            let Some(samples) = samples else { break };
            let chunk: Vec<Design> = (start..end).map(|i| self.designs[i % n]).collect();
            start = end;
            type Done = Option<(String, Option<String>, DesignRun)>;
            // Batches of designs per worker, each in SIMD lanes where linear.
            let batches: Vec<Vec<Done>> = chunk
                .par_chunks(suspension::time::LANES)
                .map(|batch| {
                    if obs.interrupted() {
                        return Ok(vec![None]);
                    }
                    let runs = self.many(case, batch, samples);
                    obs.advance(batch.len());
                    runs.into_iter()
                        .map(|r| {
                            let csv = env.csv.then(|| self.csv_row(&r));
                            row_text(&r).map(|t| Some((t, csv, r)))
                        })
                        .collect::<std::io::Result<Vec<Done>>>()
                })
                .collect::<std::io::Result<_>>()
                .context("writing a design's simulation")?;
            let rows = batches.into_iter().flatten();
            // The rows before the first one skipped: the result ends there.
            for row in rows {
                let Some((text, csv, r)) = row else {
                    break 'chunks;
                };
                env.doc.row_raw(&text)?;
                if let Some(line) = csv {
                    env.doc.csv(&line)?;
                }
                if let DesignRun::Simulated { warnings, .. } = &r
                    && !warnings.is_empty()
                {
                    energy_warnings.0 += 1;
                    if energy_warnings.1.len() < 5 {
                        let row = range.start + written;
                        energy_warnings
                            .1
                            .extend(warnings.iter().map(|w| (row, w.clone())));
                    }
                }
                if first.len() < SUMMARY_ROWS {
                    // The figures need the first design's spectra only.
                    first.push(if first.is_empty() {
                        r
                    } else {
                        r.without_spectra()
                    });
                }
                written += 1;
            }
        }
        env.doc.end_rows()?;
        obs.finish();
        Ok(SimulateOutput {
            scenarios: self
                .scenarios
                .iter()
                .zip(&self.cases)
                .map(|(sc, c)| SimulateScenario {
                    info: sc.info(),
                    profile: self.profile_report(
                        &ProfileSpec {
                            seed: env.seed.unwrap_or(c.profile.seed),
                            ..c.profile
                        },
                        &c.measured,
                    ),
                    hvrs_element: c.element.report(),
                })
                .collect(),
            conventions: self.conventions(&profile),
            evaluations: 2 * written,
            first,
            start: range.start,
            written: (written, range.len()),
            energy_warnings,
        })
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
        let sig = crate::report::sig5;
        let hvrs = format!("HVRS, {}", self.element.label());
        let mut s = format!(
            "time domain, {}; the traditional car beside the {hvrs}\n{:>5} | {:>21} | {:>21} | {:>32} | {:>10}\n",
            self.measured_words(),
            "#",
            "total power (W)",
            "accel_rms (m/s^2)",
            "HVRS powers (W)",
            "energy"
        );
        s.push_str(&format!(
            "{:>5} | {:>10} {:>10} | {:>10} {:>10} | {:>10} {:>10} {:>10} | {:>10}\n",
            "", "trad", "hvrs", "trad", "hvrs", "shock abs.", "tyre", "HVRS damp.", "residual"
        ));
        // The ride beside it: road holding, rattle space, the HVRS's travel.
        let mut ride = format!(
            "{:>5} | {:>21} | {:>21} | {:>20}\n{:>5} | {:>10} {:>10} | {:>10} {:>10} | {:>20}\n",
            "#",
            "dyn_load_rms (–)",
            "deflection_rms (m)",
            "HVRS stroke peak (m)",
            "",
            "trad",
            "hvrs",
            "trad",
            "hvrs",
            "hvrs"
        );
        for (k, r) in out.first.iter().enumerate() {
            let i = out.start + k;
            let (DesignRun::Simulated { scenario, .. } | DesignRun::Infeasible { scenario, .. }) =
                r;
            let tail = scenario
                .as_ref()
                .map_or(String::new(), |name| format!(" | {name}"));
            match r {
                DesignRun::Simulated {
                    traditional: t,
                    hvrs: h,
                    ..
                } => {
                    s.push_str(&format!(
                        "{:>5} | {:>10} {:>10} | {:>10} {:>10} | {:>10} {:>10} {:>10} | {:>10}{tail}\n",
                        i,
                        sig(t.power_total),
                        sig(h.power_total),
                        sig(t.accel_rms),
                        sig(h.accel_rms),
                        sig(h.power_damper),
                        sig(h.power_tyre),
                        sig(h.power_hvrs),
                        crate::report::sig(h.energy_residual, 2)
                    ));
                    ride.push_str(&format!(
                        "{:>5} | {:>10} {:>10} | {:>10} {:>10} | {:>20}{tail}\n",
                        i,
                        sig(t.dyn_load_rms),
                        sig(h.dyn_load_rms),
                        sig(t.deflection_rms),
                        sig(h.deflection_rms),
                        sig(h.hvrs_stroke_peak)
                    ));
                }
                DesignRun::Infeasible { infeasible, .. } => {
                    s.push_str(&format!("{i:>5} | infeasible: {infeasible}{tail}\n"));
                    ride.push_str(&format!("{i:>5} | infeasible{tail}\n"));
                }
            }
        }
        if !out.first.is_empty() {
            s.push_str(&ride);
        }
        let rows = if self.scenarios.is_empty() {
            "designs"
        } else {
            "scenario-design rows"
        };
        if out.written.0 > out.first.len() {
            s.push_str(&format!(
                "  ... {} more {rows} in the result file\n",
                out.written.0 - out.first.len()
            ));
        }
        if !self.scenarios.is_empty() {
            s.push_str(&format!(
                "  {} scenarios, rows scenario by scenario; one hardware per design (designed on the study's vehicle)\n",
                self.scenarios.len()
            ));
        }
        let (warned, shown) = &out.energy_warnings;
        for (row, w) in shown {
            s.push_str(&format!("warning: row {row}: {w}\n"));
        }
        if *warned > 0 {
            let which = if *warned == out.written.0 {
                format!("all {warned}")
            } else {
                format!("{warned} of {}", out.written.0)
            };
            s.push_str(&format!(
                "warning: the energy balance does not close in {which} rows written (each row's `warnings` says so)\n"
            ));
        }
        s
    }

    fn no_figures(&self, out: &SimulateOutput) -> String {
        if self.config.record_dt.is_none() {
            "simulate draws its PSD figures only when it records spectra (\"record\")".into()
        } else if out.first.is_empty() {
            "this run simulated no design".into()
        } else {
            "the first design run has no recorded spectra (it could not be simulated)".into()
        }
    }

    /// PSDs of the first design (the paper's Fig. 9), when recorded.
    fn charts(&self, out: &SimulateOutput) -> anyhow::Result<Vec<Figure>> {
        let Some(DesignRun::Simulated {
            spectra: Some(pair),
            ..
        }) = out.first.first()
        else {
            return Ok(Vec::new());
        };
        let (Some(t), Some(h)) = (&pair.traditional.psd, &pair.hvrs.psd) else {
            return Ok(Vec::new());
        };
        let mut figures = Vec::new();
        let hvrs_name = format!("HVRS, {}", self.element.label());
        let hvrs_look = match self.element {
            ElementChoice::Linear => Look::HvrsLinear,
            ElementChoice::GasSpring { .. } => Look::GasSpring,
        };
        let notes = vec![
            design_note("first design", &self.designs[out.start]),
            match &self.measured {
                None => format!(
                    "{}, {} s periodic profile (Welch PSD)",
                    road_note(self.model.road()),
                    tick_label(self.profile.duration_s)
                ),
                Some((file, m)) => format!(
                    "measured profile {file} ({} m) at {} km/h (Welch PSD)",
                    tick_label(m.length()),
                    tick_label(self.model.road().speed() * 3.6)
                ),
            },
        ];
        // The figure's spectra: Welch's estimate averaged again over
        // twelfth-octave bands (the result keeps the raw estimate; no metric
        // is taken from a spectrum).
        const PER_OCTAVE: f64 = 12.0;
        let mut notes = notes;
        notes.push(format!(
            "Welch PSD: {} s Hann segments, 50 % overlap; drawn averaged over 1/{} octave bands \
             (bins kept as they are where a band holds one); the result holds the raw estimate.",
            tick_label(self.config.welch_segment_s),
            PER_OCTAVE
        ));
        notes.push(
            "Both curves are the time-domain simulation, not the frequency-domain model.".into(),
        );
        type Pick = fn(&Psd) -> &[f64];
        let picks: [(&str, &str, &str, Pick); 3] = [
            (
                "accel",
                "PSD of sprung-mass acceleration, time domain",
                "PSD of sprung-mass acceleration ((m/s²)²/Hz)",
                |p| &p.accel,
            ),
            (
                "dyn_load",
                "PSD of relative dynamic tyre load Fd/G, time domain",
                "PSD of relative dynamic load Fd/G (1/Hz)",
                |p| &p.dyn_load,
            ),
            (
                "deflection",
                "PSD of suspension deflection, time domain",
                "PSD of suspension deflection (m²/Hz)",
                |p| &p.deflection,
            ),
        ];
        for (key, title, unit, pick) in picks {
            let curve = |p: &Psd| -> Vec<(f64, f64)> {
                let (f, v): (Vec<f64>, Vec<f64>) = p
                    .frequency_hz
                    .iter()
                    .copied()
                    .zip(pick(p).iter().copied())
                    .filter(|(f, _)| *f >= 0.1 && *f <= 100.0)
                    .unzip();
                crate::plot::band_average(&f, &v, PER_OCTAVE)
            };
            figures.push(Figure {
                file: format!("psd_{key}.svg"),
                chart: Chart {
                    title: title.into(),
                    x_label: "frequency (Hz)".into(),
                    y_label: unit.into(),
                    x_log: true,
                    y_log: true,
                    series: vec![
                        Series::new(Look::Traditional, Mark::Solid(4), "traditional", curve(t)),
                        Series::line(hvrs_look, &hvrs_name, curve(h)),
                    ],
                    notes: notes.clone(),
                    ..Chart::default()
                },
            });
        }
        Ok(figures)
    }
}
