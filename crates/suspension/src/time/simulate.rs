//! Simulation: warm-up, then one full road period measured; RK4 at a fixed
//! step with the road sampled at half steps, or Dormand–Prince 5(4) with
//! error control and the road interpolated between its samples.

// Index loops over the masses of fixed-size state arrays read as the
// equations they implement (f[i] = Σⱼ …); iterator chains would hide that.
#![allow(clippy::needless_range_loop)]

use super::model::{Rates, System, TimeModel};
use super::road::RoadSamples;
use super::welch::welch;
use crate::error::{ModelError, Result, positive};
use crate::metrics::TimeMetrics;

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
}

impl Default for SimulationConfig {
    fn default() -> Self {
        Self {
            integrator: Integrator::default(),
            warmup_s: 10.0,
            record_dt: None,
            welch_segment_s: 10.0,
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
}

/// Simulates `model` on `road` (one period measured after the warm-up).
pub fn simulate(
    model: &TimeModel,
    road: &RoadSamples,
    cfg: &SimulationConfig,
) -> Result<Simulation> {
    match model.network().dof() {
        2 => run::<2>(model, road, cfg),
        3 => run::<3>(model, road, cfg),
        4 => run::<4>(model, road, cfg),
        5 => run::<5>(model, road, cfg),
        n => Err(ModelError::InvalidNetwork {
            reason: format!("simulation supports 2 to 5 masses (got {n})"),
        }),
    }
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
            let fastest = model.fastest_mode();
            if fastest * dt > RK4_STABILITY {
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

/// Accumulates the metrics from samples with quadrature weights.
struct Observer<'a, const N: usize> {
    sys: &'a System<N>,
    time: f64,
    sq: [f64; 4],
    power: [f64; 4],
    peak: f64,
    stop_time: f64,
    series: Option<Series>,
}

/// One instant: state, rates, road.
struct Sample<'a, const N: usize> {
    q: &'a [f64; N],
    v: &'a [f64; N],
    rates: &'a Rates<N>,
    zr: f64,
    vr: f64,
}

impl<'a, const N: usize> Observer<'a, N> {
    fn new(sys: &'a System<N>, record: bool) -> Self {
        Self {
            sys,
            time: 0.0,
            sq: [0.0; 4],
            power: [0.0; 4],
            peak: 0.0,
            stop_time: 0.0,
            series: record.then(Series::default),
        }
    }

    /// (accel, Fd/G, deflection, stroke) and (shock, tyre, hvrs, road) powers.
    #[inline(always)]
    fn outputs(&self, s: &Sample<N>) -> ([f64; 4], [f64; 4]) {
        let sys = self.sys;
        let (q, v) = (s.q, s.v);
        let mut load = 0.0;
        let mut tyre = 0.0;
        for &(i, k, c) in &sys.tyre {
            load += k * (s.zr - q[i]) + c * (s.vr - v[i]);
            tyre += c * (v[i] - s.vr) * (v[i] - s.vr);
        }
        let shock = sys
            .shock
            .map_or(0.0, |(a, b, c)| c * (v[a] - v[b]) * (v[a] - v[b]));
        let hvrs = match (s.rates.element, sys.hvrs_damper) {
            (Some(e), _) => e.power,
            (None, Some((a, b, c))) => c * (v[a] - v[b]) * (v[a] - v[b]),
            _ => 0.0,
        };
        let stroke = sys.stroke.map_or(0.0, |(h, w)| q[h] - q[w]);
        let out = [
            s.rates.a[sys.sprung],
            load / sys.weight,
            q[sys.sprung] - q[sys.wheel],
            stroke,
        ];
        (out, [shock, tyre, hvrs, load * s.vr])
    }

    #[inline(always)]
    fn add(&mut self, w: f64, s: &Sample<N>) {
        let (out, pw) = self.outputs(s);
        for k in 0..4 {
            self.sq[k] += w * out[k] * out[k];
            self.power[k] += w * pw[k];
        }
        self.peak = self.peak.max(out[3].abs());
        if s.rates.element.is_some_and(|e| e.at_stop) {
            self.stop_time += w;
        }
        self.time += w;
    }

    fn record(&mut self, s: &Sample<N>) {
        let (out, _) = self.outputs(s);
        if let Some(series) = self.series.as_mut() {
            series.accel.push(out[0]);
            series.dyn_load.push(out[1]);
            series.deflection.push(out[2]);
            series.hvrs_stroke.push(out[3]);
        }
    }

    fn finish(self, stored_change: f64) -> TimeMetrics {
        let t = self.time;
        let mean = |x: f64| x / t;
        let [shock, tyre, hvrs, road] = self.power.map(mean);
        let dissipated = shock + tyre + hvrs;
        TimeMetrics {
            power_total: dissipated,
            power_damper: shock,
            power_tyre: tyre,
            power_hvrs: hvrs,
            accel_rms: mean(self.sq[0]).sqrt(),
            dyn_load_rms: mean(self.sq[1]).sqrt(),
            deflection_rms: mean(self.sq[2]).sqrt(),
            power_road: road,
            energy_residual: (road - dissipated - stored_change / t) / road,
            hvrs_stroke_peak: self.peak,
            hvrs_stroke_rms: mean(self.sq[3]).sqrt(),
            endstop_fraction: self.stop_time / t,
        }
    }
}

#[derive(Clone, Copy)]
struct State<const N: usize> {
    q: [f64; N],
    v: [f64; N],
}

impl<const N: usize> State<N> {
    #[inline(always)]
    fn axpy(&self, h: f64, dq: &[f64; N], dv: &[f64; N]) -> Self {
        let mut out = *self;
        for i in 0..N {
            out.q[i] += h * dq[i];
            out.v[i] += h * dv[i];
        }
        out
    }
}

fn run<const N: usize>(
    model: &TimeModel,
    road: &RoadSamples,
    cfg: &SimulationConfig,
) -> Result<Simulation> {
    validate(model, road, cfg)?;
    let sys = System::<N>::new(model)?;
    let period = road.period();
    let mut obs = Observer::new(&sys, cfg.record_dt.is_some());
    let result = match cfg.integrator {
        Integrator::Rk4 { dt } => rk4(&sys, road, cfg, dt, period, &mut obs)?,
        Integrator::Adaptive { rtol, atol, dt_max } => {
            dopri(&sys, road, cfg, (rtol, atol, dt_max), period, &mut obs)?
        }
    };
    let (steps, rejected, stored_change) = result;
    let series = obs.series.take();
    let metrics = obs.finish(stored_change);
    if let Some(bad) = crate::metrics::TimeMetric::ALL
        .iter()
        .find(|m| !m.get(&metrics).is_finite())
    {
        return Err(ModelError::NotFinite {
            configuration: "simulation",
            metric: bad.name(),
        });
    }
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
        steps,
        rejected,
    })
}

/// Fixed-step RK4; returns (steps, 0, change of stored energy over the measured period).
fn rk4<const N: usize>(
    sys: &System<N>,
    road: &RoadSamples,
    cfg: &SimulationConfig,
    dt: f64,
    period: f64,
    obs: &mut Observer<N>,
) -> Result<(usize, usize, f64)> {
    let n = road.len();
    let warm = (cfg.warmup_s / dt).round() as usize;
    let steps = (period / dt).round() as usize;
    let record_every = cfg.record_dt.map(|r| ((r / dt).round() as usize).max(1));
    if let (Some(s), Some(every)) = (obs.series.as_mut(), record_every) {
        s.dt = every as f64 * dt;
    }
    // Road sample index of t = −warm-up (periodic road).
    let mut i = (n - (2 * warm) % n) % n;
    let wrap = |i: usize| if i >= n { i - n } else { i };
    let mut x = State {
        q: [0.0; N],
        v: [0.0; N],
    };
    let mut e_start = 0.0;
    let h = 0.5 * dt;
    for step in 0..warm + steps + 1 {
        let (z0, v0) = road.at(i);
        let r1 = sys.rates(&x.q, &x.v, z0, v0);
        if step >= warm {
            let s = Sample {
                q: &x.q,
                v: &x.v,
                rates: &r1,
                zr: z0,
                vr: v0,
            };
            let k = step - warm;
            let w = if k == 0 || k == steps { 0.5 * dt } else { dt };
            obs.add(w, &s);
            if let Some(every) = record_every
                && k < steps
                && k % every == 0
            {
                obs.record(&s);
            }
            if k == 0 {
                e_start = sys.energy(&x.q, &x.v, z0, r1.element);
            }
            if k == steps {
                let e_end = sys.energy(&x.q, &x.v, z0, r1.element);
                return Ok((warm + steps, 0, e_end - e_start));
            }
        }
        let (zh, vh) = road.at(wrap(i + 1));
        i = wrap(wrap(i + 1) + 1);
        let (z1, v1) = road.at(i);
        let x2 = x.axpy(h, &x.v, &r1.a);
        let r2 = sys.rates(&x2.q, &x2.v, zh, vh);
        let x3 = x.axpy(h, &x2.v, &r2.a);
        let r3 = sys.rates(&x3.q, &x3.v, zh, vh);
        let x4 = x.axpy(dt, &x3.v, &r3.a);
        let r4 = sys.rates(&x4.q, &x4.v, z1, v1);
        for j in 0..N {
            x.q[j] += dt / 6.0 * (x.v[j] + 2.0 * x2.v[j] + 2.0 * x3.v[j] + x4.v[j]);
            x.v[j] += dt / 6.0 * (r1.a[j] + 2.0 * r2.a[j] + 2.0 * r3.a[j] + r4.a[j]);
        }
    }
    unreachable!("the loop returns at its last step")
}

// Dormand–Prince 5(4) tableau.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights minus fourth-order weights: the error estimate.
const E: [f64; 7] = [
    35.0 / 384.0 - 5179.0 / 57600.0,
    0.0,
    500.0 / 1113.0 - 7571.0 / 16695.0,
    125.0 / 192.0 - 393.0 / 640.0,
    -2187.0 / 6784.0 + 92097.0 / 339200.0,
    11.0 / 84.0 - 187.0 / 2100.0,
    -1.0 / 40.0,
];

/// Adaptive Dormand–Prince 5(4) with FSAL; returns (accepted, rejected, stored-energy change).
fn dopri<const N: usize>(
    sys: &System<N>,
    road: &RoadSamples,
    cfg: &SimulationConfig,
    (rtol, atol, dt_max): (f64, f64, f64),
    period: f64,
    obs: &mut Observer<N>,
) -> Result<(usize, usize, f64)> {
    let t0 = -cfg.warmup_s;
    let t_end = period;
    let mut t = t0;
    let mut x = State {
        q: [0.0; N],
        v: [0.0; N],
    };
    let rates_at = |t: f64, x: &State<N>| {
        let (z, v) = road.at_time(t);
        (sys.rates(&x.q, &x.v, z, v), z, v)
    };
    let mut dt = dt_max.min(1e-4);
    let (mut r, mut zr, mut vr) = rates_at(t, &x);
    let (mut accepted, mut rejected) = (0usize, 0usize);
    let mut e_start = None;
    let record = cfg.record_dt;
    if let (Some(s), Some(rd)) = (obs.series.as_mut(), record) {
        s.dt = rd;
    }
    let mut next_record = 0.0;
    if t >= 0.0 {
        e_start = Some(sys.energy(&x.q, &x.v, zr, r.element));
    }
    while t < t_end {
        // Never step across the start of the measurement or the end.
        let stop = if t < 0.0 { 0.0 } else { t_end };
        let h = dt.min(stop - t).min(dt_max);
        let mut kq = [[0.0; N]; 7];
        let mut kv = [[0.0; N]; 7];
        kq[0] = x.v;
        kv[0] = r.a;
        let mut xs = x;
        let mut last = (r, zr, vr);
        for s in 1..7 {
            xs = x;
            for (j, a) in A[s].iter().enumerate().take(s) {
                if *a != 0.0 {
                    xs = xs.axpy(h * a, &kq[j], &kv[j]);
                }
            }
            let rs = rates_at(t + C[s] * h, &xs);
            kq[s] = xs.v;
            kv[s] = rs.0.a;
            if s == 6 {
                // FSAL: stage 7 is at the new point.
                last = rs;
            }
        }
        let mut err: f64 = 0.0;
        for i in 0..N {
            let (mut eq, mut ev) = (0.0, 0.0);
            for (k, e) in E.iter().enumerate() {
                eq += e * kq[k][i];
                ev += e * kv[k][i];
            }
            let sq = atol + rtol * x.q[i].abs().max(xs.q[i].abs());
            let sv = atol + rtol * x.v[i].abs().max(xs.v[i].abs());
            err = err.max((h * eq / sq).abs()).max((h * ev / sv).abs());
        }
        if err <= 1.0 {
            let (x_old, r_old, z_old, v_old) = (x, r, zr, vr);
            x = xs;
            (r, zr, vr) = last;
            let t_old = t;
            t += h;
            accepted += 1;
            if t_old >= 0.0 {
                let s0 = Sample {
                    q: &x_old.q,
                    v: &x_old.v,
                    rates: &r_old,
                    zr: z_old,
                    vr: v_old,
                };
                obs.add(0.5 * h, &s0);
                let s1 = Sample {
                    q: &x.q,
                    v: &x.v,
                    rates: &r,
                    zr,
                    vr,
                };
                obs.add(0.5 * h, &s1);
                if let Some(rd) = record {
                    while next_record < t && next_record < t_end - 0.5 * rd {
                        let u = (next_record - t_old) / h;
                        let xi = hermite(&x_old, &r_old.a, &x, &r.a, u, h);
                        let (ri, zi, vi) = rates_at(next_record, &xi);
                        obs.record(&Sample {
                            q: &xi.q,
                            v: &xi.v,
                            rates: &ri,
                            zr: zi,
                            vr: vi,
                        });
                        next_record += rd;
                    }
                }
            }
            if t >= 0.0 && e_start.is_none() {
                e_start = Some(sys.energy(&x.q, &x.v, zr, r.element));
            }
        } else {
            rejected += 1;
        }
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        dt = (h * factor).min(dt_max);
        if dt < 1e-12 * (1.0 + t.abs()) {
            return Err(ModelError::StepTooSmall { time: t });
        }
    }
    let e_end = sys.energy(&x.q, &x.v, zr, r.element);
    Ok((accepted, rejected, e_end - e_start.unwrap_or(e_end)))
}

/// Cubic Hermite interpolation of a state inside a step of length h at u ∈ [0, 1].
fn hermite<const N: usize>(
    x0: &State<N>,
    a0: &[f64; N],
    x1: &State<N>,
    a1: &[f64; N],
    u: f64,
    h: f64,
) -> State<N> {
    let (u2, u3) = (u * u, u * u * u);
    let (h00, h10, h01, h11) = (
        2.0 * u3 - 3.0 * u2 + 1.0,
        u3 - 2.0 * u2 + u,
        -2.0 * u3 + 3.0 * u2,
        u3 - u2,
    );
    let mut out = *x0;
    for i in 0..N {
        out.q[i] = h00 * x0.q[i] + h10 * h * x0.v[i] + h01 * x1.q[i] + h11 * h * x1.v[i];
        out.v[i] = h00 * x0.v[i] + h10 * h * a0[i] + h01 * x1.v[i] + h11 * h * a1[i];
    }
    out
}
