//! Verification of front points: the unblended linear model (already known
//! from the evaluation) and a time-domain simulation of the physical model.

use crate::simulate::time_models;
use crate::study::VerifySpec;
use suspension::time::simulate::RK4_STABILITY;
use suspension::time::{Integrator, ProfileSpec, RoadSamples, SimulationConfig, simulate};
use suspension::{Design, FrequencyModel, TimeMetrics};

/// Simulates the traditional suspension and the HVRS of `design` on a road of
/// `spec.duration_s` (seeded), RK4 at 1e-4 s after a 5 s warm-up; a design
/// whose fastest mode needs a shorter step (a light, heavily damped HVRS
/// mass) gets 1e-4 s divided by the smallest whole number that keeps RK4
/// stable, on the same road sampled finer. Returns both metrics and the step.
pub fn time_domain(
    model: &FrequencyModel,
    spec: &VerifySpec,
    road: &RoadSamples,
    seed: u64,
    design: &Design,
) -> Result<(TimeMetrics, TimeMetrics, f64), String> {
    let (t, h) = time_models(model, spec.element, None, design).map_err(|e| e.to_string())?;
    let base = 1e-4;
    let fastest = t.fastest_mode().max(h.fastest_mode());
    let divisions = ((base * fastest / (0.9 * RK4_STABILITY)).ceil() as usize).max(1);
    let dt = base / divisions as f64;
    let finer;
    let road = if divisions == 1 {
        road
    } else {
        finer = RoadSamples::generate(&profile(model, spec, seed), dt / 2.0)
            .map_err(|e| e.to_string())?;
        &finer
    };
    let cfg = SimulationConfig {
        integrator: Integrator::Rk4 { dt },
        warmup_s: 5.0,
        ..SimulationConfig::default()
    };
    let a = simulate(&t, road, &cfg).map_err(|e| e.to_string())?;
    let b = simulate(&h, road, &cfg).map_err(|e| e.to_string())?;
    Ok((a.metrics, b.metrics, dt))
}

fn profile(model: &FrequencyModel, spec: &VerifySpec, seed: u64) -> ProfileSpec {
    ProfileSpec {
        road: *model.road(),
        duration_s: spec.duration_s,
        seed,
        ..ProfileSpec::paper()
    }
}

/// The verification road: the study's road, band 0.1–100 Hz, `duration_s`,
/// the study's seed, sampled for RK4 at 1e-4 s.
pub fn road(model: &FrequencyModel, spec: &VerifySpec, seed: u64) -> Result<RoadSamples, String> {
    RoadSamples::generate(&profile(model, spec, seed), 5e-5).map_err(|e| e.to_string())
}
