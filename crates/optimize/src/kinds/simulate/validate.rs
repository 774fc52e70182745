//! The study file validated into the study: the integrator, the profile's
//! coverage, the recording, the scenarios' cases; and every design's models
//! checked against the integrator before a run does any work.

use super::file::{IntegratorFile, RecordFile, SimulateFile};
use super::road::road_spacing;
use super::{ScenarioSetup, Simulate};
use crate::error::StudyError;
use crate::study::Ctx;
use crate::study::designs::resolve_list;
use crate::study::element::{ElementChoice, time_models};
use crate::study::model::{ModelFile, frequency_model};
use crate::study::road::Profile;
use crate::study::scenario::Scenario;
use suspension::time::{Integrator, ProfileSpec, RoadSamples, SimulationConfig};
use suspension::{FrequencyModel, ModelError};

/// The study from its file (errors name the key at fault, in the order the
/// keys are checked).
pub(super) fn validate(f: SimulateFile, ctx: &Ctx) -> Result<Simulate, StudyError> {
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
    let duration = measured_duration(&profile, integrator);
    let (record_dt, welch_segment_s, export_series) = record(&f.record, hi, duration, ctx)?;
    let scenarios = crate::study::scenario::resolve_with_simulation(
        &f.scenarios,
        &f.vehicle,
        &f.road.road_file(),
        ctx,
    )?;
    let cases = cases(&scenarios, &model, &profile, element, integrator, ctx)?;
    Ok(Simulate {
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
            // The summary, the results and the CSV report a_w, VDV, MTVV
            // and the crest factor.
            comfort: true,
        },
        export_series,
    })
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

/// The integrator of the file: RK4's step positive, resolving the band
/// edge `hi` (Hz) and dividing a periodic road's `duration_s`; the adaptive
/// one's tolerances and largest step positive.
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

/// What is measured: the period, or a measured record's window (whole
/// steps after the warm-up; check_covers found it at least 1 s), s.
fn measured_duration(profile: &Profile, integrator: Integrator) -> f64 {
    match &profile.measured {
        Some((_, m)) => m
            .measured_s(
                profile.spec.road.speed(),
                road_spacing(integrator),
                profile.warmup_s,
            )
            .unwrap_or(0.0),
        None => profile.spec.duration_s,
    }
}

/// The recording: its sample spacing (none without `record`; below half
/// the period of the band edge `hi`, Hz), its Welch segment (at most the
/// `duration` measured, s) and whether the series are exported.
fn record(
    record: &Option<RecordFile>,
    hi: f64,
    duration: f64,
    ctx: &Ctx,
) -> Result<(Option<f64>, f64, bool), StudyError> {
    Ok(match record {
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
    })
}

/// What each scenario simulates, in order; without scenarios, the study's
/// vehicle, road and element alone.
fn cases(
    scenarios: &[Scenario],
    model: &FrequencyModel,
    profile: &Profile,
    element: ElementChoice,
    integrator: Integrator,
    ctx: &Ctx,
) -> Result<Vec<ScenarioSetup>, StudyError> {
    let mut cases = Vec::new();
    for (i, sc) in scenarios.iter().enumerate() {
        cases.push(scenario_case(
            i, sc, model, profile, element, integrator, ctx,
        )?);
    }
    if cases.is_empty() {
        cases.push(ScenarioSetup {
            name: None,
            model: model.clone(),
            profile: profile.spec,
            measured: profile.measured.clone(),
            element,
        });
    }
    Ok(cases)
}

/// What scenario `i` simulates: its measured profile (its own, or the
/// study's) covering the window, its model, road and element.
fn scenario_case(
    i: usize,
    sc: &Scenario,
    model: &FrequencyModel,
    profile: &Profile,
    element: ElementChoice,
    integrator: Integrator,
    ctx: &Ctx,
) -> Result<ScenarioSetup, StudyError> {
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
    Ok(ScenarioSetup {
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
    })
}

impl Simulate {
    /// Checks every design's models against the integrator before any work
    /// (a step too long for a design's fastest mode is a study error).
    pub(super) fn check(&self, road: &RoadSamples, ctx: &Ctx) -> Result<(), StudyError> {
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
                if let Err(e) = suspension::time::simulate::validate(m, road, &self.config) {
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
}
