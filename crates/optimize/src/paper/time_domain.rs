//! The paper's Section 4 in the time domain (Table 6), and the linear
//! models' time-domain figures beside the frequency domain's.

use crate::error::RunError;
use serde::Serialize;
use suspension::frequency::spectral::DamperCoefficients;
use suspension::time::road::periodic_mean_square;
use suspension::time::{
    GasSpring, HvrsElement, ProfileSpec, RoadSamples, SimulationConfig, TimeModel, simulate,
};
use suspension::{Design, FrequencyModel, Metrics, Network, OutputKind, TimeMetrics};

/// One line of the time-domain against frequency-domain comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Agreement {
    /// Configuration.
    pub configuration: &'static str,
    /// Metric name.
    pub metric: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Time domain (RK4 1e-4 s, 100 s periodic road after 10 s warm-up).
    pub time_domain: f64,
    /// Frequency domain over the same road's harmonics.
    pub same_harmonics: f64,
    /// Frequency domain on the paper's grid (trapezoid, 0.1–100 Hz).
    pub paper_grid: f64,
}

/// The Section 4 runs and the time/frequency comparison.
pub(super) struct TimeDomain {
    pub(super) traditional: TimeMetrics,
    pub(super) gas: TimeMetrics,
    pub(super) agreement: Vec<Agreement>,
}

/// A model error in `context`, as a run error.
fn err(context: &str) -> impl Fn(suspension::ModelError) -> RunError + '_ {
    move |source| RunError::Model {
        context: context.to_string(),
        source,
    }
}

/// Section 4's runs at the paper's design under `model` (its road and
/// networks): the traditional car and the gas-spring HVRS in the time
/// domain, and the linear models' time domain beside the frequency domain.
pub(super) fn time_domain(model: &FrequencyModel) -> Result<TimeDomain, RunError> {
    let design = Design::paper();
    let road = RoadSamples::generate(&ProfileSpec::paper(), 5e-5).map_err(err("road profile"))?;
    let cfg = SimulationConfig::default();
    let (trad, hvrs) = model.networks(&design).map_err(err("paper networks"))?;
    let e = design.physical(model.design_vehicle());
    let gas = HvrsElement::gas(GasSpring::paper(), e.ch, 0.1).map_err(err("gas spring"))?;
    let gas_model = TimeModel::with_element(&hvrs, gas).map_err(err("gas-spring model"))?;
    let traditional = simulate(&TimeModel::linear(&trad), &road, &cfg)
        .map_err(err("traditional simulation"))?
        .metrics;
    let gas = simulate(&gas_model, &road, &cfg)
        .map_err(err("gas-spring simulation"))?
        .metrics;
    let linear = simulate(&TimeModel::linear(&hvrs), &road, &cfg)
        .map_err(err("linear HVRS simulation"))?
        .metrics;
    let band = model.evaluate(&design).map_err(err("paper design"))?;
    let mut agreement = Vec::new();
    for (configuration, net, tm, fm) in [
        ("traditional", &trad, &traditional, &band.traditional),
        ("HVRS (linear)", &hvrs, &linear, &band.hvrs_linear),
    ] {
        for (metric, unit, time_domain, same_harmonics, paper_grid) in
            agreement_lines(net, &road, tm, fm)?
        {
            if configuration == "traditional" && metric == "power_hvrs" {
                continue;
            }
            agreement.push(Agreement {
                configuration,
                metric,
                unit,
                time_domain,
                same_harmonics,
                paper_grid,
            });
        }
    }
    Ok(TimeDomain {
        traditional,
        gas,
        agreement,
    })
}

/// One line of [`Agreement`] before its configuration: the metric, its
/// unit, and the time domain, same-harmonics and paper-grid values.
type Line = (&'static str, &'static str, f64, f64, f64);

/// The six metrics of one linear network on `road`: its time-domain
/// metrics `tm`, the frequency domain over the road's own harmonics, and
/// its paper-grid metrics `fm`.
fn agreement_lines(
    net: &Network,
    road: &RoadSamples,
    tm: &TimeMetrics,
    fm: &Metrics,
) -> Result<[Line; 6], RunError> {
    let c = DamperCoefficients::of(net);
    let ms = |k: OutputKind| -> Result<f64, RunError> {
        let out = net.output(k).map_err(err("output"))?;
        periodic_mean_square(net, &out, road).map_err(err("harmonic sums"))
    };
    Ok([
        (
            "accel_rms",
            "m/s²",
            tm.accel_rms,
            ms(OutputKind::SprungAcceleration)?.sqrt(),
            fm.accel_rms,
        ),
        (
            "dyn_load_rms",
            "–",
            tm.dyn_load_rms,
            ms(OutputKind::RelativeDynamicLoad)?.sqrt(),
            fm.dyn_load_rms,
        ),
        (
            "deflection_rms",
            "m",
            tm.deflection_rms,
            ms(OutputKind::Deflection)?.sqrt(),
            fm.deflection_rms,
        ),
        (
            "power_damper",
            "W",
            tm.power_damper,
            c.cs * ms(OutputKind::ShockAbsorberVelocity)?,
            fm.power_damper,
        ),
        (
            "power_tyre",
            "W",
            tm.power_tyre,
            c.cu * ms(OutputKind::WheelDeformationVelocity)?,
            fm.power_tyre,
        ),
        (
            "power_hvrs",
            "W",
            tm.power_hvrs,
            if c.ch > 0.0 {
                c.ch * ms(OutputKind::HvrsVelocity)?
            } else {
                0.0
            },
            fm.power_hvrs,
        ),
    ])
}
