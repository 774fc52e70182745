//! Simulation: the configuration, the public entry point and its results.
//! The model ([`super::model`]) is assembled into a fixed-size system, a
//! stepper (`time::stepper`) advances it, and the measuring loop
//! ([`super::measure`]) warms it up and measures one road period.

use super::comfort::WkFilter;
use super::compiled::HvrsCar;
pub use super::lanes::batch_lanes;
use super::lanes::{NARROW, Shape, WIDE, measure_lanes};
use super::measure::{Measured, measure, measure_reading};
use super::model::TimeModel;
use super::road::RoadSamples;
use super::stepper::{Dopri5, Rk4, Rk4Linear, Rk4With};
use super::system::System;
use super::welch::welch;
use crate::error::{ModelError, Result, positive};
use crate::metrics::TimeMetrics;

/// The energy residual (–) within which a simulation's balance is taken to
/// close: the shipped models give about 1e-9 (linear, periodic road),
/// 1e-12 (linear, measured record) and 3e-7 (gas spring and one-way valve,
/// RK4 at 1e-4 s), falling as dt⁴; beyond it something is wrong with the run
/// (a step too long for the design, a road read past its record), and
/// [`energy_warning`] says so.
pub const ENERGY_TOLERANCE: f64 = 1e-5;

/// A warning when `metrics`' energy residual exceeds [`ENERGY_TOLERANCE`]
/// (or is not finite); `what` names the simulation ("the HVRS car").
pub fn energy_warning(metrics: &TimeMetrics, what: &str) -> Option<String> {
    let r = metrics.energy_residual;
    (r.is_nan() || r.abs() > ENERGY_TOLERANCE).then(|| {
        format!(
            "{what}: the energy balance does not close (residual {r:.2e}, tolerance {ENERGY_TOLERANCE:.0e}): \
             its metrics hold to no better than that (a shorter dt_s, or tighter tolerances, closes it)"
        )
    })
}

/// RK4's stability limit on the negative real axis, |λ|·dt (2.785…), with margin.
pub const RK4_STABILITY: f64 = 2.5;

/// The integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical Runge–Kutta, fixed step `dt` (s); the road is sampled at dt/2.
    Rk4 {
        /// Step, s.
        dt: f64,
    },
    /// Dormand–Prince 5(4), adaptive step.
    Adaptive {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (on displacements, m, and velocities, m/s).
        atol: f64,
        /// Largest step, s.
        dt_max: f64,
    },
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator::Rk4 { dt: 1e-4 }
    }
}

/// How to run a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationConfig {
    /// The integrator.
    pub integrator: Integrator,
    /// Simulated time before measuring (transients decay), s.
    pub warmup_s: f64,
    /// Record time series every this many seconds (None: no series, no PSD).
    pub record_dt: Option<f64>,
    /// Welch segment length, s (PSDs need `record_dt`).
    pub welch_segment_s: f64,
    /// With RK4 and a linear model: split each step into as many RK4
    /// substeps as stability needs (the road interpolated quadratically
    /// through its samples at the step's start, middle and end) instead of
    /// refusing a `dt` too long for the design. The step map is built once,
    /// so a stiff design (a light, heavily damped HVRS mass) costs no more
    /// per step than any other. No effect on nonlinear models.
    pub linear_substeps: bool,
    /// Weight the sprung acceleration by ISO 2631-1's Wk and measure it:
    /// `accel_wk_rms`, `vdv_wk`, `mtvv_wk`, `crest_factor_wk`
    /// (`time::comfort`). Off (the default), those four are NaN: the
    /// filter's eight states and the measures cost some 9 ns a step, a
    /// third of a linear car's RK4 map and outputs (a linear run takes
    /// 30–45 % longer with them, the gas-spring HVRS 3 %: the `*_comfort`
    /// benches of `cargo bench -p suspension --bench time_domain`). A
    /// result without them is not `==` to itself (NaN ≠ NaN): compare such
    /// results metric by metric, or ask for comfort.
    pub comfort: bool,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        Self {
            integrator: Integrator::default(),
            warmup_s: 10.0,
            record_dt: None,
            welch_segment_s: 10.0,
            linear_substeps: false,
            comfort: false,
        }
    }
}

/// Time series sampled every `dt` seconds over the measured period.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Sample spacing, s.
    pub dt: f64,
    /// Sprung acceleration, m/s².
    pub accel: Vec<f64>,
    /// Relative dynamic load Fd/G, –.
    pub dyn_load: Vec<f64>,
    /// Deflection zs − zu, m.
    pub deflection: Vec<f64>,
    /// HVRS stroke zh − zu, m (zeros without HVRS).
    pub hvrs_stroke: Vec<f64>,
}

/// Welch PSDs of the recorded series (the paper's Fig. 9).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Spectra {
    /// Frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Sprung acceleration PSD, (m/s²)²/Hz.
    pub accel: Vec<f64>,
    /// Relative dynamic load PSD, 1/Hz.
    pub dyn_load: Vec<f64>,
    /// Deflection PSD, m²/Hz.
    pub deflection: Vec<f64>,
}

/// What a simulation returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// The metrics over the measured period.
    pub metrics: TimeMetrics,
    /// Recorded series, if asked for.
    pub series: Option<Series>,
    /// Their PSDs, if series were recorded.
    pub spectra: Option<Spectra>,
    /// Accepted steps (warm-up included).
    pub steps: usize,
    /// Rejected steps (adaptive only).
    pub rejected: usize,
    /// RK4 substeps per step of a linear model's step map (1 unless
    /// [`SimulationConfig::linear_substeps`] needed more).
    pub rk4_substeps: usize,
    /// Switches of a law's piece located and stepped to (the one-way
    /// valve's, the end-stop's; warm-up included).
    pub switches: usize,
    /// Time measured after the warm-up, s: the window integrated (for RK4
    /// a whole number of steps).
    pub measured_s: f64,
}

/// Simulates `model` on `road` (one period measured after the warm-up).
pub fn simulate(
    model: &TimeModel,
    road: &RoadSamples,
    cfg: &SimulationConfig,
) -> Result<Simulation> {
    match model.dof() {
        2 => run::<2>(model, road, cfg),
        3 => run::<3>(model, road, cfg),
        4 => run::<4>(model, road, cfg),
        5 => run::<5>(model, road, cfg),
        n => Err(ModelError::InvalidNetwork {
            reason: format!("simulation supports 2 to 5 masses (got {n})"),
        }),
    }
}

/// RK4 substeps per step of `dt` that keep a model whose fastest mode is
/// `fastest` (rad/s) within 90 % of RK4's stability limit.
pub fn rk4_substeps(fastest: f64, dt: f64) -> usize {
    ((dt * fastest / (0.9 * RK4_STABILITY)).ceil() as usize).max(1)
}

/// Checks a configuration against a model and a road before any work.
pub fn validate(model: &TimeModel, road: &RoadSamples, cfg: &SimulationConfig) -> Result<()> {
    crate::error::non_negative("warmup_s", cfg.warmup_s)?;
    if let Some(r) = cfg.record_dt {
        positive("record_dt", r)?;
        positive("welch_segment_s", cfg.welch_segment_s)?;
    }
    match cfg.integrator {
        Integrator::Rk4 { dt } => {
            positive("dt_s", dt)?;
            if (road.spacing() * 2.0 - dt).abs() > 1e-12 * dt {
                return Err(ModelError::InvalidGrid {
                    reason: format!(
                        "RK4 needs the road sampled at dt/2 = {} s (got {} s)",
                        dt / 2.0,
                        road.spacing()
                    ),
                });
            }
            // Every element at its stiffest at rest (a valve's most damped
            // side); the stroke the run reaches is checked after it.
            let fastest = model.fastest_mode_within(|_| 0.0);
            if fastest * dt > RK4_STABILITY && !(cfg.linear_substeps && model.is_linear()) {
                return Err(ModelError::StepTooLong {
                    dt,
                    limit: RK4_STABILITY / fastest,
                });
            }
        }
        Integrator::Adaptive { rtol, atol, dt_max } => {
            positive("rtol", rtol)?;
            positive("atol", atol)?;
            positive("dt_max", dt_max)?;
        }
    }
    Ok(())
}

fn run<const N: usize>(
    model: &TimeModel,
    road: &RoadSamples,
    cfg: &SimulationConfig,
) -> Result<Simulation> {
    validate(model, road, cfg)?;
    let sys = System::<N>::new(model)?;
    let substeps = substeps_of(model, &sys, cfg);
    let measured = match cfg.integrator {
        // A linear model steps by its precomputed RK4 map, measured by the
        // lanes' loop with one lane (the general loop's numbers, bitwise).
        Integrator::Rk4 { dt } if sys.is_linear() && Shape::of(&sys).is_some() => {
            let map = Rk4Linear::new(&sys, dt, substeps);
            let wk = comfort_filter(cfg, dt)?;
            let [m] = measure_lanes::<N, 1>(
                &[&sys],
                &[&map],
                road,
                (dt, wk.as_ref()),
                cfg.warmup_s,
                cfg.record_dt,
            );
            m
        }
        Integrator::Rk4 { dt } if sys.is_linear() => measure(
            &sys,
            road,
            &mut Rk4Linear::new(&sys, dt, substeps),
            cfg.warmup_s,
            cfg.record_dt,
            cfg.comfort,
        )?,
        // The shipped HVRS car with a nonlinear element steps its compiled
        // forces (the general evaluation's numbers, bitwise).
        Integrator::Rk4 { dt } => {
            let (warmup, record, comfort) = (cfg.warmup_s, cfg.record_dt, cfg.comfort);
            let m = if let Some(car) = HvrsCar::<false>::of(&sys) {
                let stepper = &mut Rk4With::new(dt, car);
                measure_reading(&sys, &car, road, stepper, warmup, record, comfort)?
            } else if let Some(car) = HvrsCar::<true>::of(&sys) {
                let stepper = &mut Rk4With::new(dt, car);
                measure_reading(&sys, &car, road, stepper, warmup, record, comfort)?
            } else {
                measure(&sys, road, &mut Rk4::new(dt), warmup, record, comfort)?
            };
            step_held(model, dt, m.metrics.hvrs_stroke_peak)?;
            m
        }
        Integrator::Adaptive { rtol, atol, dt_max } => measure(
            &sys,
            road,
            &mut Dopri5::new(rtol, atol, dt_max),
            cfg.warmup_s,
            cfg.record_dt,
            cfg.comfort,
        )?,
    };
    finish(measured, cfg, substeps)
}

/// The Wk filter at `dt` (s) when `cfg` asks for the comfort metrics.
fn comfort_filter(cfg: &SimulationConfig, dt: f64) -> Result<Option<WkFilter>> {
    cfg.comfort.then(|| WkFilter::new(dt)).transpose()
}

/// Checks a fixed step `dt` (s) against the stiffest state a nonlinear
/// model's HVRS elements reach within the measured period's peak stroke
/// `peak` (m), [`TimeModel::fastest_mode_within`]; the check before the run
/// takes every element at rest. Elements elsewhere, whose strokes the run
/// does not measure, stay checked at rest.
fn step_held(model: &TimeModel, dt: f64, peak: f64) -> Result<()> {
    let fastest = model.fastest_mode_within(|c| {
        if c.role == crate::network::Role::Hvrs {
            peak
        } else {
            0.0
        }
    });
    if fastest * dt > RK4_STABILITY {
        return Err(ModelError::StepTooLongAtStroke {
            dt,
            limit: RK4_STABILITY / fastest,
            stroke: peak,
        });
    }
    Ok(())
}

/// RK4 substeps per step of a linear model's map (1 unless
/// [`SimulationConfig::linear_substeps`] needs more).
fn substeps_of<const N: usize>(
    model: &TimeModel,
    sys: &System<N>,
    cfg: &SimulationConfig,
) -> usize {
    match cfg.integrator {
        Integrator::Rk4 { dt } if cfg.linear_substeps && sys.is_linear() => {
            rk4_substeps(model.fastest_mode(), dt)
        }
        _ => 1,
    }
}

/// The simulation's results from what the measuring loop returned: the
/// metrics checked finite, the spectra of the records.
fn finish(measured: Measured, cfg: &SimulationConfig, substeps: usize) -> Result<Simulation> {
    let metrics = measured.metrics;
    if let Some(bad) = crate::metrics::TimeMetric::ALL
        .iter()
        .filter(|m| cfg.comfort || !m.is_comfort())
        .find(|m| !m.get(&metrics).is_finite())
    {
        return Err(ModelError::NotFinite {
            configuration: "simulation",
            metric: bad.name(),
        });
    }
    let series = measured.series;
    let spectra = series.as_ref().map(|s| {
        let fs = 1.0 / s.dt;
        let seg = ((cfg.welch_segment_s * fs).round() as usize).max(4);
        let (frequency_hz, accel) = welch(&s.accel, fs, seg);
        Spectra {
            frequency_hz,
            accel,
            dyn_load: welch(&s.dyn_load, fs, seg).1,
            deflection: welch(&s.deflection, fs, seg).1,
        }
    });
    Ok(Simulation {
        metrics,
        series,
        spectra,
        steps: measured.steps,
        rejected: measured.rejected,
        rk4_substeps: substeps,
        switches: measured.switches,
        measured_s: measured.duration,
    })
}

/// Simulates each of `models` on the one `road` with the one `cfg`, as
/// [`simulate`] does one at a time and with the same results, bitwise: the
/// linear models under RK4 run [`batch_lanes`] at a time, one per SIMD lane of
/// the measuring loop (the step maps, accelerations and powers each
/// design's own, the road and the loop shared); the others, and models
/// whose masses or links are arranged differently from their neighbours',
/// one by one. The results are in the order of `models`, and do not depend
/// on how the models are batched or on the thread that runs them.
pub fn simulate_many(
    models: &[&TimeModel],
    road: &RoadSamples,
    cfg: &SimulationConfig,
) -> Vec<Result<Simulation>> {
    let mut out: Vec<Option<Result<Simulation>>> = (0..models.len()).map(|_| None).collect();
    for dof in 2..=5 {
        let group: Vec<usize> = (0..models.len())
            .filter(|&i| models[i].dof() == dof && models[i].is_linear())
            .collect();
        match dof {
            2 => batches::<2>(models, &group, road, cfg, &mut out),
            3 => batches::<3>(models, &group, road, cfg, &mut out),
            4 => batches::<4>(models, &group, road, cfg, &mut out),
            _ => batches::<5>(models, &group, road, cfg, &mut out),
        }
    }
    out.into_iter()
        .zip(models)
        .map(|(r, m)| r.unwrap_or_else(|| simulate(m, road, cfg)))
        .collect()
}

/// The linear models `group` (indices into `models`, all of N masses) under
/// RK4, [`batch_lanes`] at a time where they share a [`Shape`]; each result into
/// `out`. Models that cannot join a batch are left for [`simulate`].
fn batches<const N: usize>(
    models: &[&TimeModel],
    group: &[usize],
    road: &RoadSamples,
    cfg: &SimulationConfig,
    out: &mut [Option<Result<Simulation>>],
) {
    let Integrator::Rk4 { dt } = cfg.integrator else {
        return;
    };
    // A step the weighting refuses is left for `simulate` to report.
    let Ok(wk) = comfort_filter(cfg, dt) else {
        return;
    };
    // Those that would fail validation or assembly are simulated alone
    // (which reports why).
    let ready: Vec<(usize, System<N>)> = group
        .iter()
        .filter_map(|&i| {
            validate(models[i], road, cfg).ok()?;
            Some((i, System::<N>::new(models[i]).ok()?))
        })
        .collect();
    let mut shapes: Vec<(Shape, Vec<usize>)> = Vec::new();
    for (k, (_, sys)) in ready.iter().enumerate() {
        let Some(shape) = Shape::of(sys) else {
            continue;
        };
        match shapes.iter_mut().find(|(s, _)| *s == shape) {
            Some((_, members)) => members.push(k),
            None => shapes.push((shape, vec![k])),
        }
    }
    let width = batch_lanes();
    for (_, members) in shapes {
        // A lone design runs alone (one lane), not in a batch of copies.
        for chunk in members.chunks(width).filter(|c| c.len() > 1) {
            let maps: Vec<(usize, Rk4Linear<N>)> = chunk
                .iter()
                .map(|&k| {
                    let (i, sys) = &ready[k];
                    let substeps = substeps_of(models[*i], sys, cfg);
                    (substeps, Rk4Linear::new(sys, dt, substeps))
                })
                .collect();
            let systems: Vec<&System<N>> = chunk.iter().map(|&k| &ready[k].1).collect();
            let lane_maps: Vec<&Rk4Linear<N>> = maps.iter().map(|m| &m.1).collect();
            let run = (road, (dt, wk.as_ref()), cfg);
            let measured: Vec<Measured> = if width == WIDE {
                in_lanes::<N, WIDE>(&systems, &lane_maps, run).into()
            } else {
                in_lanes::<N, NARROW>(&systems, &lane_maps, run).into()
            };
            for ((m, &k), (substeps, _)) in measured.into_iter().zip(chunk).zip(&maps) {
                out[ready[k].0] = Some(finish(m, cfg, *substeps));
            }
        }
    }
}

/// At most `L` linear systems (of N masses, one [`Shape`]) and their maps
/// measured in one batch of `L` lanes: a short batch fills its lanes with
/// its first design (computed and dropped). The results of `systems`, in
/// order (the fillers' after them).
fn in_lanes<const N: usize, const L: usize>(
    systems: &[&System<N>],
    maps: &[&Rk4Linear<N>],
    (road, wk, cfg): (&RoadSamples, (f64, Option<&WkFilter>), &SimulationConfig),
) -> [Measured; L] {
    let lane = |l: usize| if l < systems.len() { l } else { 0 };
    let systems: [&System<N>; L] = std::array::from_fn(|l| systems[lane(l)]);
    let maps: [&Rk4Linear<N>; L] = std::array::from_fn(|l| maps[lane(l)]);
    measure_lanes::<N, L>(&systems, &maps, road, wk, cfg.warmup_s, cfg.record_dt)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time::{EndStop, GasSpring, HvrsElement, ProfileSpec};
    use crate::{Design, FrequencyModel, Vehicle};

    /// A stop that engages (limit 0.5 mm, far inside the run's stroke) and
    /// is too stiff for RK4 at 1e-4 s: free at rest, so the check before
    /// the run passes; the one after it, at the stroke reached, refuses the
    /// run. A stop of 10·kh at the same limit runs.
    #[test]
    fn a_step_too_long_at_the_stroke_reached_is_refused() {
        let (_, hvrs) = FrequencyModel::paper()
            .unwrap()
            .networks(&Design::paper())
            .unwrap();
        let e = Design::paper().physical(&Vehicle::paper());
        let spec = ProfileSpec {
            duration_s: 2.0,
            ..ProfileSpec::paper()
        };
        let road = RoadSamples::generate(&spec, 5e-5).unwrap();
        let cfg = SimulationConfig {
            warmup_s: 0.0,
            ..SimulationConfig::default()
        };
        let with_stop = |k: f64| {
            let element = HvrsElement::gas(GasSpring::paper(), e.ch, 0.1)
                .unwrap()
                .with_endstop(EndStop::new(5e-4, k).unwrap());
            TimeModel::with_element(&hvrs, element).unwrap()
        };
        assert!(simulate(&with_stop(10.0 * e.kh), &road, &cfg).is_ok());
        let stiff = with_stop(1e10);
        validate(&stiff, &road, &cfg).unwrap();
        match simulate(&stiff, &road, &cfg) {
            Err(ModelError::StepTooLongAtStroke { dt, limit, stroke }) => {
                assert!(limit < dt && stroke > 5e-4, "{limit} {dt} {stroke}")
            }
            other => panic!("{other:?}"),
        }
    }
}
