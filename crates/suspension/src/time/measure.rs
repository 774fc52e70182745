//! The measuring loop, written once for every stepper: warm up to t = 0,
//! then measure one road period, handing each point to the observers with
//! its trapezoid weight, and keep the energy balance.

use super::model::{System, role_index};
use super::road::RoadSamples;
use super::simulate::Series;
use super::stepper::{Point, State, Stepper, interpolate};
use crate::error::Result;
use crate::metrics::TimeMetrics;

/// The outputs at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs {
    /// Sprung acceleration, m/s².
    pub accel: f64,
    /// Relative dynamic load Fd/G, –.
    pub dyn_load: f64,
    /// Suspension deflection zs − zu, m.
    pub deflection: f64,
    /// HVRS stroke zh − zu, m (zero without HVRS).
    pub hvrs_stroke: f64,
}

/// Instantaneous powers, W.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Powers {
    /// Dissipated by the shock absorber.
    pub shock_absorber: f64,
    /// Dissipated by the tyre damping.
    pub tyre: f64,
    /// Dissipated by the HVRS damper.
    pub hvrs: f64,
    /// Delivered by the road through the tyre.
    pub road: f64,
}

/// One measured instant as the observers see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Instant {
    /// Time since the measurement began, s.
    pub t: f64,
    /// The outputs.
    pub outputs: Outputs,
    /// The powers.
    pub powers: Powers,
    /// True while an element's limit (the end-stop) is engaged.
    pub engaged: bool,
}

#[inline(always)]
fn instant<const N: usize>(sys: &System<N>, p: &Point<N>) -> Instant {
    let (q, v) = (&p.x.q, &p.x.v);
    let mut load = 0.0;
    let mut tyre = 0.0;
    for &(i, k, c) in &sys.tyre {
        load += k * (p.zr - q[i]) + c * (p.vr - v[i]);
        tyre += c * (v[i] - p.vr) * (v[i] - p.vr);
    }
    let nl = &p.rates.nonlinear;
    load += nl.tyre_force;
    let linear = sys.linear_damper_power(v);
    let power = |i: usize| linear[i] + nl.power[i];
    use crate::network::Role;
    Instant {
        t: p.t,
        outputs: Outputs {
            accel: p.rates.a[sys.sprung],
            dyn_load: load / sys.weight,
            deflection: q[sys.sprung] - q[sys.wheel],
            hvrs_stroke: sys.stroke.map_or(0.0, |(h, w)| q[h] - q[w]),
        },
        powers: Powers {
            shock_absorber: power(role_index(Role::Suspension)),
            tyre: tyre + nl.power[role_index(Role::Tyre)],
            hvrs: power(role_index(Role::Hvrs)),
            road: load * p.vr,
        },
        engaged: nl.engaged,
    }
}

/// Weighted sums over the measured period (the trapezoid rule on the points).
#[derive(Debug, Clone, Copy, Default)]
struct Sums {
    time: f64,
    accel: f64,
    dyn_load: f64,
    deflection: f64,
    hvrs_stroke: f64,
    shock_absorber: f64,
    tyre: f64,
    hvrs: f64,
    road: f64,
    peak_stroke: f64,
    engaged_time: f64,
}

impl Sums {
    #[inline(always)]
    fn add(&mut self, w: f64, s: &Instant) {
        let o = &s.outputs;
        self.accel += w * o.accel * o.accel;
        self.dyn_load += w * o.dyn_load * o.dyn_load;
        self.deflection += w * o.deflection * o.deflection;
        self.hvrs_stroke += w * o.hvrs_stroke * o.hvrs_stroke;
        let p = &s.powers;
        self.shock_absorber += w * p.shock_absorber;
        self.tyre += w * p.tyre;
        self.hvrs += w * p.hvrs;
        self.road += w * p.road;
        self.peak_stroke = self.peak_stroke.max(o.hvrs_stroke.abs());
        if s.engaged {
            self.engaged_time += w;
        }
        self.time += w;
    }

    fn finish(&self, stored_change: f64) -> TimeMetrics {
        let t = self.time;
        let mean = |x: f64| x / t;
        let (shock, tyre, hvrs, road) = (
            mean(self.shock_absorber),
            mean(self.tyre),
            mean(self.hvrs),
            mean(self.road),
        );
        let dissipated = shock + tyre + hvrs;
        TimeMetrics {
            power_total: dissipated,
            power_damper: shock,
            power_tyre: tyre,
            power_hvrs: hvrs,
            accel_rms: mean(self.accel).sqrt(),
            dyn_load_rms: mean(self.dyn_load).sqrt(),
            deflection_rms: mean(self.deflection).sqrt(),
            power_road: road,
            energy_residual: (road - dissipated - stored_change / t) / road,
            hvrs_stroke_peak: self.peak_stroke,
            hvrs_stroke_rms: mean(self.hvrs_stroke).sqrt(),
            endstop_fraction: self.engaged_time / t,
        }
    }
}

/// What the loop returns.
pub(crate) struct Measured {
    pub(crate) metrics: TimeMetrics,
    pub(crate) series: Option<Series>,
    pub(crate) steps: usize,
    pub(crate) rejected: usize,
}

/// Runs `stepper` from rest at t = −`warmup` to 0, then over one road
/// period, measuring every point and recording series every `record_dt` s.
pub(crate) fn measure<const N: usize>(
    sys: &System<N>,
    road: &RoadSamples,
    stepper: &mut impl Stepper<N>,
    warmup: f64,
    record_dt: Option<f64>,
) -> Result<Measured> {
    let t_end = road.period();
    stepper.init(sys, road, -warmup, State::rest());
    let mut reached = stepper.current().t >= 0.0;
    while !reached {
        reached = stepper.step(sys, road, 0.0)?.reached;
    }
    // Records: a fixed-step method records its own points when the spacing
    // is a whole number of steps; otherwise states are interpolated.
    let every = match (record_dt, stepper.fixed_step()) {
        (Some(r), Some(dt)) => Some(((r / dt).round() as usize).max(1)),
        _ => None,
    };
    let mut series = record_dt.map(|r| Series {
        dt: every.map_or(r, |e| e as f64 * stepper.fixed_step().unwrap_or(r)),
        ..Series::default()
    });
    let record = |series: &mut Option<Series>, s: &Instant| {
        if let Some(out) = series.as_mut() {
            out.accel.push(s.outputs.accel);
            out.dyn_load.push(s.outputs.dyn_load);
            out.deflection.push(s.outputs.deflection);
            out.hvrs_stroke.push(s.outputs.hvrs_stroke);
        }
    };
    let mut sums = Sums::default();
    let p = stepper.current();
    let e_start = sys.energy(&p.x.q, &p.x.v, p.zr, &p.rates);
    let mut current = instant(sys, p);
    let mut pending = 0.0;
    let mut k = 0usize;
    let mut next_record = 0.0;
    let mut previous = *p;
    stepper.advance(sys, road, t_end, |now: &Point<N>, h: f64| {
        let half = 0.5 * h;
        sums.add(pending + half, &current);
        pending = half;
        match (every, record_dt) {
            (Some(e), _) if k % e == 0 => record(&mut series, &current),
            (None, Some(rd)) => {
                while next_record < now.t && next_record < t_end - 0.5 * rd {
                    let x = interpolate(&previous, now, h, next_record);
                    let (zr, vr) = road.at_time(next_record);
                    let at = Point {
                        t: next_record,
                        x,
                        rates: sys.rates(&x.q, &x.v, zr, vr),
                        zr,
                        vr,
                    };
                    record(&mut series, &instant(sys, &at));
                    next_record += rd;
                }
                previous = *now;
            }
            _ => {}
        }
        k += 1;
        current = instant(sys, now);
    })?;
    sums.add(pending, &current);
    let p = stepper.current();
    let e_end = sys.energy(&p.x.q, &p.x.v, p.zr, &p.rates);
    let (steps, rejected) = stepper.counts();
    Ok(Measured {
        metrics: sums.finish(e_end - e_start),
        series,
        steps,
        rejected,
    })
}
