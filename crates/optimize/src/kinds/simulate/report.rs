//! What a simulation's result holds (the Serialize output): each design's
//! row, the spectra and series recorded, the road profile, integrator and
//! scenarios as the result reports them.

use super::Simulate;
use crate::report::Conventions;
use crate::study::Env;
use crate::study::element::{ElementReport, EndstopChoice};
use serde::Serialize;
use suspension::time::{Generator, Integrator, ProfileSpec, Simulation};
use suspension::{Design, TimeMetrics};

/// A scenario as a simulation's result reports it.
#[derive(Debug, Serialize)]
pub struct SimulateScenario {
    #[serde(flatten)]
    info: crate::study::scenario::ScenarioInfo,
    profile: ProfileReport,
    hvrs_element: ElementReport,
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
    pub(super) fn without_spectra(self) -> Self {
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

pub(super) fn recorded(s: Simulation, export_series: bool) -> Recorded {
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
pub(super) struct SimulateHead {
    /// The SI unit of each metric, by name.
    pub(super) units: std::collections::BTreeMap<&'static str, &'static str>,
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

impl Simulate {
    /// Each scenario as the result reports it: its profile (`--seed` over
    /// its seed) and its element.
    pub(super) fn scenario_reports(&self, env: &Env) -> Vec<SimulateScenario> {
        self.scenarios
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
            .collect()
    }

    pub(super) fn conventions(&self, p: &ProfileSpec) -> SimulateConventions {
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
