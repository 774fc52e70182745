//! The energy-balance contract: an element in a short simulation.

use super::super::HvrsElement;
use super::checks::Case;
use crate::time::{
    ENERGY_TOLERANCE, ProfileSpec, RoadSamples, SimulationConfig, TimeModel, simulate,
};
use crate::{Design, FrequencyModel, Vehicle};
use std::sync::{Arc, OnceLock};

/// 10 s of the paper's road, sampled for RK4 at 1e-4 s.
fn road() -> &'static RoadSamples {
    static ROAD: OnceLock<RoadSamples> = OnceLock::new();
    ROAD.get_or_init(|| {
        let spec = ProfileSpec {
            duration_s: 10.0,
            ..ProfileSpec::paper()
        };
        RoadSamples::generate(&spec, 5e-5).unwrap()
    })
}

/// The case's element beside the paper design's linear HVRS spring and
/// damper on the paper's HVRS car, from rest over [`road`] by RK4 at
/// 1e-4 s: the balance closes within [`ENERGY_TOLERANCE`], and the stroke
/// crosses every switch of the law.
pub(super) fn closes(case: &Case) -> Result<(), String> {
    let (_, hvrs) = FrequencyModel::paper()
        .unwrap()
        .networks(&Design::paper())
        .unwrap();
    let e = Design::paper().physical(&Vehicle::paper());
    let element = HvrsElement::linear(e.kh, e.ch)
        .unwrap()
        .with_shared(Arc::clone(&case.element));
    let model = TimeModel::with_element(&hvrs, element).map_err(|e| e.to_string())?;
    let cfg = SimulationConfig {
        warmup_s: 0.0,
        ..SimulationConfig::default()
    };
    let m = simulate(&model, road(), &cfg)
        .map_err(|e| e.to_string())?
        .metrics;
    let r = m.energy_residual;
    if r.is_nan() || r.abs() > ENERGY_TOLERANCE {
        return Err(format!(
            "energy residual {r:.3e} (road {:.4} W, dissipated {:.4} W)",
            m.power_road, m.power_total
        ));
    }
    if let Some(edge) = case
        .edges
        .iter()
        .find(|edge| edge.abs() >= m.hvrs_stroke_peak)
    {
        return Err(format!(
            "the run never reaches the switch at {edge} m (peak stroke {} m)",
            m.hvrs_stroke_peak
        ));
    }
    eprintln!(
        "{}: energy residual {r:.2e}, peak stroke {:.4} m",
        case.name(),
        m.hvrs_stroke_peak
    );
    Ok(())
}
