//! `"kind": "simulate"`: the traditional suspension and the HVRS of each
//! design on one random road in the time domain.

use crate::error::StudyError;
use crate::report::design_json;
use crate::study::{ElementChoice, EndstopChoice, SimulateStudy};
use indicatif::{ParallelProgressIterator, ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde_json::{Map, Value, json};
use suspension::time::{
    EndStop, HvrsElement, RoadSamples, Simulation, TimeModel, simulate, simulate::validate,
};
use suspension::{Design, FrequencyModel, ModelError, TimeMetric, TimeMetrics};

/// Sampling of the road for a study's integrator, s.
pub fn road_spacing(study: &SimulateStudy) -> f64 {
    match study.config.integrator {
        suspension::time::Integrator::Rk4 { dt } => dt / 2.0,
        suspension::time::Integrator::Adaptive { .. } => crate::study::ADAPTIVE_ROAD_SPACING,
    }
}

/// The default suspension stroke: three RMS deflections of the traditional
/// suspension at ξ = 0.25 on the model's road (frequency domain), m.
pub fn reference_stroke(model: &FrequencyModel) -> Result<f64, ModelError> {
    let reference = Design::new(
        1.0,
        1.0,
        0.01,
        0.1,
        suspension::frequency::blend::REFERENCE_XI,
    )?;
    Ok(3.0 * model.evaluate(&reference)?.traditional.deflection_rms)
}

/// The traditional and the HVRS time models of a design.
pub fn time_models(
    model: &FrequencyModel,
    element: ElementChoice,
    endstop: Option<EndstopChoice>,
    design: &Design,
) -> Result<(TimeModel, TimeModel), ModelError> {
    let (trad, hvrs) = model.networks(design)?;
    let e = design.physical(model.vehicle());
    let base = match element {
        ElementChoice::Linear => HvrsElement::linear(e.kh, e.ch)?,
        ElementChoice::GasSpring { gas, return_ratio } => {
            HvrsElement::gas(gas, e.ch, return_ratio)?
        }
    };
    let hvrs_model = match endstop {
        None if element == ElementChoice::Linear => TimeModel::linear(&hvrs),
        None => TimeModel::with_element(&hvrs, base)?,
        Some(stop) => {
            let stroke = match stop.suspension_stroke_m {
                Some(s) => s,
                None => reference_stroke(model)?,
            };
            let k_rest = base.linearised().stiffness;
            let stiffness = stop.stiffness_n_m.unwrap_or(10.0 * k_rest);
            TimeModel::with_element(
                &hvrs,
                base.with_endstop(EndStop::new(design.u_h() * stroke, stiffness)?),
            )?
        }
    };
    Ok((TimeModel::linear(&trad), hvrs_model))
}

/// Every time metric by name, in [`TimeMetric::ALL`] order.
pub fn time_metrics_json(m: &TimeMetrics) -> Value {
    let map: Map<String, Value> = TimeMetric::ALL
        .iter()
        .map(|k| (k.name().to_string(), json!(k.get(m))))
        .collect();
    Value::Object(map)
}

fn spectra_json(s: &Simulation, export_series: bool) -> Value {
    let mut out = Map::new();
    if let Some(p) = &s.spectra {
        out.insert(
            "psd".into(),
            json!({"frequency_hz": p.frequency_hz, "accel": p.accel, "dyn_load": p.dyn_load, "deflection": p.deflection}),
        );
    }
    if export_series && let Some(series) = &s.series {
        out.insert(
            "series".into(),
            json!({"dt_s": series.dt, "accel": series.accel, "dyn_load": series.dyn_load,
                   "deflection": series.deflection, "hvrs_stroke": series.hvrs_stroke}),
        );
    }
    Value::Object(out)
}

/// The outcome of one design: both simulations or the reason there are none.
pub type DesignRun = Result<(Simulation, Simulation), String>;

/// Checks every design's models against the integrator before any work
/// (a step too long for a design's fastest mode is a study error).
pub fn check(
    study: &SimulateStudy,
    road: &RoadSamples,
    file: &std::path::Path,
) -> Result<(), StudyError> {
    for (i, d) in study.designs.iter().enumerate() {
        let (t, h) = time_models(&study.model, study.element, study.endstop, d).map_err(|e| {
            StudyError::Value {
                path: file.to_path_buf(),
                field: format!("designs[{i}]"),
                message: e.to_string(),
                got: "-".into(),
            }
        })?;
        for m in [&t, &h] {
            if let Err(e) = validate(m, road, &study.config) {
                let got = match study.config.integrator {
                    suspension::time::Integrator::Rk4 { dt } => json!(dt).to_string(),
                    _ => "-".into(),
                };
                return Err(StudyError::Value {
                    path: file.to_path_buf(),
                    field: "integrator.dt_s".into(),
                    message: format!("designs[{i}]: {e}"),
                    got,
                });
            }
        }
    }
    Ok(())
}

/// Simulates every design in parallel (results in study order).
pub fn run(study: &SimulateStudy, road: &RoadSamples, progress: &ProgressBar) -> Vec<DesignRun> {
    progress.set_length(study.designs.len() as u64);
    if let Ok(style) =
        ProgressStyle::with_template("simulate {bar:30} {pos}/{len} designs {elapsed}")
    {
        progress.set_style(style);
    }
    let out = study
        .designs
        .par_iter()
        .progress_with(progress.clone())
        .map(|d| {
            if crate::interrupt::interrupted() {
                return Err("interrupted".to_string());
            }
            let run = || -> Result<(Simulation, Simulation), ModelError> {
                let (t, h) = time_models(&study.model, study.element, study.endstop, d)?;
                Ok((
                    simulate(&t, road, &study.config)?,
                    simulate(&h, road, &study.config)?,
                ))
            };
            run().map_err(|e| e.to_string())
        })
        .collect();
    progress.finish_and_clear();
    out
}

/// `results` entries.
pub fn results_json(study: &SimulateStudy, runs: &[DesignRun]) -> Vec<Value> {
    study
        .designs
        .iter()
        .zip(runs)
        .map(|(d, r)| match r {
            Ok((t, h)) => {
                let mut v = json!({
                    "design": design_json(d),
                    "traditional": time_metrics_json(&t.metrics),
                    "hvrs": time_metrics_json(&h.metrics),
                });
                if t.spectra.is_some() {
                    v["spectra"] = json!({"traditional": spectra_json(t, study.export_series), "hvrs": spectra_json(h, study.export_series)});
                }
                v
            }
            Err(e) => json!({"design": design_json(d), "infeasible": e.to_string()}),
        })
        .collect()
}

/// A few lines for the terminal.
pub fn summary(runs: &[DesignRun]) -> String {
    let mut out = format!(
        "{:>4} | {:>9} {:>9} | {:>8} {:>8} | {:>8} {:>8} {:>8} | {:>9}\n",
        "#",
        "P_trad W",
        "P_hvrs W",
        "a_trad",
        "a_hvrs",
        "Pc_hvrs",
        "Pu_hvrs",
        "Ph_hvrs",
        "residual"
    );
    for (i, r) in runs.iter().enumerate() {
        match r {
            Ok((t, h)) => out.push_str(&format!(
                "{:>4} | {:>9.1} {:>9.1} | {:>8.4} {:>8.4} | {:>8.1} {:>8.1} {:>8.1} | {:>9.1e}\n",
                i,
                t.metrics.power_total,
                h.metrics.power_total,
                t.metrics.accel_rms,
                h.metrics.accel_rms,
                h.metrics.power_damper,
                h.metrics.power_tyre,
                h.metrics.power_hvrs,
                h.metrics.energy_residual
            )),
            Err(e) => out.push_str(&format!("{i:>4} | infeasible: {e}\n")),
        }
    }
    out
}
