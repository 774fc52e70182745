//! Verification of search results in the time domain: the `verify` key, the
//! road, and the simulation of a design's traditional and HVRS models.

use crate::error::StudyError;
use crate::study::Ctx;
use crate::study::element::{ElementChoice, ElementFile, time_models};
use serde::{Deserialize, Serialize};
use suspension::time::energy_warning;
use suspension::time::simulate::rk4_substeps;
use suspension::time::{
    Integrator, ProfileSpec, RoadSamples, SimulationConfig, TimeModel, simulate, simulate_many,
};
use suspension::{Design, FrequencyModel, TimeMetrics};

/// `"verify"`: `true` (default), `false`, or the element and road length.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(untagged)]
pub enum VerifyFile {
    /// On with the defaults (linear element, 20 s) or off.
    Switch(bool),
    /// On with these settings.
    Spec(VerifySpecFile),
}

impl Default for VerifyFile {
    fn default() -> Self {
        VerifyFile::Switch(true)
    }
}

/// The settings of a time-domain verification.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VerifySpecFile {
    /// The HVRS element simulated (as in `simulate`).
    #[serde(default)]
    hvrs_element: ElementFile,
    /// Road length (one period), s (≥ 10).
    #[serde(default = "default_duration")]
    duration_s: f64,
}

/// Relative excess over a constraint's limit the time-domain verdict allows
/// for its finite road: a linear model on the verification road (20 s,
/// harmonics 1/T apart, RK4 at 1e-4 s after a 5 s warm-up) differs from the
/// frequency domain's band integral on the paper's grid by at most 3.2e-3
/// (measured over the paper's design and 90 random designs, both
/// configurations, road seeds 1–3: RMS acceleration 2.7e-3, deflection
/// 3.2e-3, HVRS stroke 2.8e-3, dynamic load 4.2e-4, powers 9.7e-4; the
/// rectangle rule at 0.05 Hz against the trapezoid at 0.1 Hz over the
/// resonances). 5e-3 holds it with a margin; `verify_tolerance` in
/// `crates/optimize/tests/verdicts.rs` checks it.
pub const TIME_DOMAIN_TOLERANCE: f64 = 5e-3;

/// The verification's RK4 step, s (a nonlinear element's stiff design takes
/// a fraction of it).
const BASE_DT: f64 = 1e-4;

/// The verification's warm-up, s.
const WARMUP_S: f64 = 5.0;

fn default_duration() -> f64 {
    20.0
}

/// Time-domain verification of search results.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerifySpec {
    /// The HVRS element simulated.
    pub element: ElementChoice,
    /// Road length (one period), s.
    pub duration_s: f64,
}

impl VerifyFile {
    /// The validated setting (None: off).
    pub fn resolve(&self, ctx: &Ctx) -> Result<Option<VerifySpec>, StudyError> {
        Ok(match self {
            VerifyFile::Switch(false) => None,
            VerifyFile::Switch(true) => Some(VerifySpec {
                element: ElementChoice::Linear,
                duration_s: default_duration(),
            }),
            VerifyFile::Spec(v) => {
                if !(v.duration_s.is_finite() && v.duration_s >= 10.0) {
                    return Err(ctx.value(
                        "verify.duration_s",
                        "must be at least 10 s (one period of 0.1 Hz)",
                        &serde_json::json!(v.duration_s),
                    ));
                }
                Some(VerifySpec {
                    element: v.hvrs_element.resolve("verify.hvrs_element", ctx)?,
                    duration_s: v.duration_s,
                })
            }
        })
    }
}

/// A design simulated for verification, or why it could not be.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
// One per verified point, never held in bulk: boxing the simulated variant
// would only add an allocation.
#[allow(clippy::large_enum_variant)]
pub enum TimeDomainCheck {
    /// Both configurations simulated.
    Simulated {
        /// The traditional suspension.
        traditional: TimeMetrics,
        /// The HVRS.
        hvrs: TimeMetrics,
        /// The RK4 step used, s.
        dt_s: f64,
        /// RK4 substeps per step of the HVRS's linear step map (1: plain
        /// RK4; more for a stiff design, its road interpolated between the
        /// samples of each step).
        rk4_substeps: usize,
        /// The road's length, s.
        duration_s: f64,
        /// Simulations whose energy balance does not close
        /// ([`suspension::time::energy_warning`]).
        #[serde(skip_serializing_if = "Vec::is_empty")]
        warnings: Vec<String>,
    },
    /// It could not be simulated.
    Failed {
        /// Why.
        error: String,
    },
}

/// Simulates the traditional suspension and the HVRS of `design` on a road of
/// `spec.duration_s` (seeded), RK4 at 1e-4 s after a 5 s warm-up, with the
/// comfort metrics (`SimulationConfig::comfort`: the Wk filter runs from the
/// start of the warm-up, whose 5 s leave 1.4e-4 of its 0.4 Hz high-pass's
/// start, and costs 30–45 % more a step of a linear model). A design
/// whose fastest mode needs a shorter step (a light, heavily damped HVRS
/// mass) steps, when linear, by a precomputed map of as many RK4 substeps as
/// stability needs (`rk4_substeps`; the road interpolated between its
/// samples, 1e-10 from RK4 at the fine step on a finer road); with a
/// nonlinear element it gets 1e-4 s divided by that number, on the same road
/// sampled finer.
pub fn time_domain(
    model: &FrequencyModel,
    spec: &VerifySpec,
    road: &RoadSamples,
    seed: u64,
    design: &Design,
) -> TimeDomainCheck {
    let run = || -> Result<TimeDomainCheck, suspension::ModelError> {
        let (t, h) = time_models(model, spec.element, None, design)?;
        let base = BASE_DT;
        // Linear models step at the base dt on the shared road, each step
        // a precomputed map of as many RK4 substeps as the design's fastest
        // mode needs; a nonlinear element needs the finer step itself (and
        // a road sampled at it).
        let linear = t.is_linear() && h.is_linear();
        let divisions = if linear {
            1
        } else {
            rk4_substeps(t.fastest_mode().max(h.fastest_mode()), base)
        };
        let dt = base / divisions as f64;
        let finer;
        let road = if divisions == 1 {
            road
        } else {
            finer = RoadSamples::generate(&profile(model, spec, seed), dt / 2.0)?;
            &finer
        };
        let cfg = SimulationConfig {
            integrator: Integrator::Rk4 { dt },
            warmup_s: WARMUP_S,
            linear_substeps: true,
            // Every time metric is reported, and a verdict may read a_w.
            comfort: true,
            ..SimulationConfig::default()
        };
        let hvrs = simulate(&h, road, &cfg)?;
        let traditional = simulate(&t, road, &cfg)?.metrics;
        let warnings = energy_warnings(&traditional, &hvrs.metrics);
        Ok(TimeDomainCheck::Simulated {
            traditional,
            hvrs: hvrs.metrics,
            dt_s: dt,
            rk4_substeps: hvrs.rk4_substeps,
            duration_s: spec.duration_s,
            warnings,
        })
    };
    run().unwrap_or_else(|e| TimeDomainCheck::Failed {
        error: e.to_string(),
    })
}

/// [`time_domain`] for each of `designs`, with the same results bitwise:
/// designs whose traditional and HVRS models are both linear are simulated
/// together, one per SIMD lane on the shared road
/// ([`suspension::time::simulate_many`]); the others one by one. The results
/// are in the order of `designs` and do not depend on the batching or the
/// thread count.
pub fn time_domain_many(
    model: &FrequencyModel,
    spec: &VerifySpec,
    road: &RoadSamples,
    seed: u64,
    designs: &[Design],
) -> Vec<TimeDomainCheck> {
    let pairs: Vec<Option<(TimeModel, TimeModel)>> = designs
        .iter()
        .map(|d| {
            time_models(model, spec.element, None, d)
                .ok()
                .filter(|(t, h)| t.is_linear() && h.is_linear())
        })
        .collect();
    let linear: Vec<&(TimeModel, TimeModel)> = pairs.iter().flatten().collect();
    let cfg = SimulationConfig {
        integrator: Integrator::Rk4 { dt: BASE_DT },
        warmup_s: WARMUP_S,
        linear_substeps: true,
        // Every time metric is reported, and a verdict may read a_w.
        comfort: true,
        ..SimulationConfig::default()
    };
    let hvrs = simulate_many(&linear.iter().map(|p| &p.1).collect::<Vec<_>>(), road, &cfg);
    let traditional = simulate_many(&linear.iter().map(|p| &p.0).collect::<Vec<_>>(), road, &cfg);
    let mut batched = hvrs.into_iter().zip(traditional);
    designs
        .iter()
        .zip(&pairs)
        .map(
            |(d, pair)| match pair.as_ref().and_then(|_| batched.next()) {
                Some((h, t)) => match (h, t) {
                    (Ok(h), Ok(t)) => TimeDomainCheck::Simulated {
                        warnings: energy_warnings(&t.metrics, &h.metrics),
                        traditional: t.metrics,
                        hvrs: h.metrics,
                        dt_s: BASE_DT,
                        rk4_substeps: h.rk4_substeps,
                        duration_s: spec.duration_s,
                    },
                    (Err(e), _) | (_, Err(e)) => TimeDomainCheck::Failed {
                        error: e.to_string(),
                    },
                },
                None => time_domain(model, spec, road, seed, d),
            },
        )
        .collect()
}

/// The warnings of a pair of simulations whose energy balance does not
/// close ([`suspension::time::energy_warning`]), traditional car first.
pub fn energy_warnings(traditional: &TimeMetrics, hvrs: &TimeMetrics) -> Vec<String> {
    [
        energy_warning(traditional, "the traditional car"),
        energy_warning(hvrs, "the HVRS car"),
    ]
    .into_iter()
    .flatten()
    .collect()
}

fn profile(model: &FrequencyModel, spec: &VerifySpec, seed: u64) -> ProfileSpec {
    ProfileSpec {
        road: *model.road(),
        band_hz: model.grid().band(),
        duration_s: spec.duration_s,
        seed,
        ..ProfileSpec::paper()
    }
}

/// The verification road: the study's road over its grid's band,
/// `duration_s`, the study's seed, sampled for RK4 at 1e-4 s.
pub fn road(
    model: &FrequencyModel,
    spec: &VerifySpec,
    seed: u64,
) -> Result<RoadSamples, suspension::ModelError> {
    RoadSamples::generate(&profile(model, spec, seed), 5e-5)
}
