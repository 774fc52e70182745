//! The measuring loop, written once for every stepper: warm up to t = 0,
//! then measure one road period, handing each point to the observers with
//! its trapezoid weight, and keep the energy balance.
//!
//! The means divide by the time integrated (the last point's time: a whole
//! number of steps for RK4), not by the weights summed step by step, which
//! drift by rounding (1.5e-11 over 6.2e5 steps). A switch of a law's piece
//! is a point with a step of zero after it (`Stepper::step`):
//! its left rates close the trapezoid before it, its right rates open the
//! one after.
//!
//! The rule is the trapezoid with its end corrections (the two-point
//! Hermite rule, h/2·(f₀ + f₁) + h²/12·(f₀′ − f₁′) on each step): where
//! steps are equal the slopes cancel, so only the points where the step
//! changes carry one, (h_after² − h_before²)/12·f′: the window's ends, the
//! points around a switch, every point of an adaptive run. Without them
//! the rule errs by h²/12·[f′] at each of those points (9.5e-8 of the
//! energy balance on a measured record at 1e-4 s, and second order through
//! a valve); with them by O(h⁴). The slopes f′ are central differences
//! along the trajectory's tangent (the state moved by ±ε·(v, a), the road
//! by ±ε·(zr′, zr″), the point's pieces held).

use super::comfort::{ComfortValues, Sampler};
use super::road::RoadSamples;
use super::simulate::Series;
use super::stepper::{Point, State, Stepper, interpolate};
use super::system::{Forces, System, role_index};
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

/// How the measuring loop reads a system's outputs and powers at a point:
/// the general reading of any [`System`] (the one `measure` uses), or one
/// compiled for a model's shape
/// ([`HvrsCar`](super::compiled::HvrsCar)), bitwise the same numbers. With
/// the same object's [`Forces`] the loop takes the slopes of its end
/// corrections.
pub(crate) trait Reading<const N: usize> {
    /// The outputs and powers of `sys` at `p`.
    fn instant(&self, sys: &System<N>, p: &Point<N>) -> Instant;
}

/// The general reading.
impl<const N: usize> Reading<N> for System<N> {
    #[inline(always)]
    fn instant(&self, sys: &System<N>, p: &Point<N>) -> Instant {
        instant(sys, p)
    }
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
pub(super) struct Sums {
    pub(super) accel: f64,
    pub(super) dyn_load: f64,
    pub(super) deflection: f64,
    pub(super) hvrs_stroke: f64,
    pub(super) shock_absorber: f64,
    pub(super) tyre: f64,
    pub(super) hvrs: f64,
    pub(super) road: f64,
    pub(super) peak_stroke: f64,
    engaged_time: f64,
    /// The end corrections of the integrands ([`integrands`]), summed.
    corrections: [f64; INTEGRANDS],
}

/// The quantities the rule integrates, in order: squared acceleration,
/// dynamic load, deflection and HVRS stroke, then the powers of the shock
/// absorber, the tyre, the HVRS and the road.
const INTEGRANDS: usize = 8;

#[inline]
fn integrands(s: &Instant) -> [f64; INTEGRANDS] {
    let (o, p) = (&s.outputs, &s.powers);
    [
        o.accel * o.accel,
        o.dyn_load * o.dyn_load,
        o.deflection * o.deflection,
        o.hvrs_stroke * o.hvrs_stroke,
        p.shock_absorber,
        p.tyre,
        p.hvrs,
        p.road,
    ]
}

/// The time step of the central differences behind the slopes, s (their
/// error, ε²·f‴/6, is below 1e-6 of f′ up to 150 Hz).
const SLOPE_STEP: f64 = 1e-6;

/// The integrands' time derivatives at `p` ([`integrands`]).
#[cold]
fn slopes<const N: usize>(
    sys: &System<N>,
    eval: &(impl Forces<N> + Reading<N>),
    road: &RoadSamples,
    p: &Point<N>,
) -> [f64; INTEGRANDS] {
    let ar = road.acceleration_at_time(p.t);
    let at = |e: f64| {
        let x = p.x.axpy(e, &p.x.v, &p.rates.a);
        let (zr, vr) = (p.zr + e * p.vr, p.vr + e * ar);
        let q = Point {
            t: p.t + e,
            x,
            rates: eval.rates_on(p.pieces, &x.q, &x.v, zr, vr),
            zr,
            vr,
            pieces: p.pieces,
        };
        integrands(&eval.instant(sys, &q))
    };
    let (plus, minus) = (at(SLOPE_STEP), at(-SLOPE_STEP));
    std::array::from_fn(|i| (plus[i] - minus[i]) / (2.0 * SLOPE_STEP))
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
    }

    /// The end correction of a point where the step changes from
    /// `before` to `after` (s).
    #[inline(always)]
    pub(super) fn correct<const N: usize>(
        &mut self,
        (sys, eval): (&System<N>, &(impl Forces<N> + Reading<N>)),
        road: &RoadSamples,
        p: &Point<N>,
        before: f64,
        after: f64,
    ) {
        if before != after {
            let c = (after * after - before * before) / 12.0;
            let f = slopes(sys, eval, road, p);
            for (acc, f) in self.corrections.iter_mut().zip(f) {
                *acc += c * f;
            }
        }
    }

    /// The metrics over `t` seconds integrated, with the stored energy
    /// changed by `stored_change` J.
    /// The comfort metrics are left at zero ([`super::comfort`] writes them).
    pub(super) fn finish(&self, t: f64, stored_change: f64) -> TimeMetrics {
        let c = &self.corrections;
        let mean = |x: f64, i: usize| (x + c[i]) / t;
        let (shock, tyre, hvrs, road) = (
            mean(self.shock_absorber, 4),
            mean(self.tyre, 5),
            mean(self.hvrs, 6),
            mean(self.road, 7),
        );
        let dissipated = shock + tyre + hvrs;
        TimeMetrics {
            power_total: dissipated,
            power_damper: shock,
            power_tyre: tyre,
            power_hvrs: hvrs,
            accel_rms: mean(self.accel, 0).sqrt(),
            dyn_load_rms: mean(self.dyn_load, 1).sqrt(),
            deflection_rms: mean(self.deflection, 2).sqrt(),
            power_road: road,
            energy_residual: (road - dissipated - stored_change / t) / road,
            hvrs_stroke_peak: self.peak_stroke,
            hvrs_stroke_rms: mean(self.hvrs_stroke, 3).sqrt(),
            endstop_fraction: self.engaged_time / t,
            ..TimeMetrics::default()
        }
    }
}

/// What the loop returns.
pub(crate) struct Measured {
    pub(crate) metrics: TimeMetrics,
    pub(crate) series: Option<Series>,
    pub(crate) steps: usize,
    pub(crate) rejected: usize,
    pub(crate) switches: usize,
    /// Time integrated after the warm-up, s.
    pub(crate) duration: f64,
}

/// Runs `stepper` from rest at t = −`warmup` to 0, then over one road
/// period, measuring every point and recording series every `record_dt` s;
/// with `comfort`, the sprung acceleration weighted by Wk from the start
/// ([`super::comfort`]; without, its four metrics are NaN).
pub(crate) fn measure<const N: usize>(
    sys: &System<N>,
    road: &RoadSamples,
    stepper: &mut impl Stepper<N>,
    warmup: f64,
    record_dt: Option<f64>,
    comfort: bool,
) -> Result<Measured> {
    measure_reading(sys, sys, road, stepper, warmup, record_dt, comfort)
}

/// [`measure`] with each step's outputs and powers read by `reading`, and
/// the end corrections' slopes taken on its forces (bitwise the general
/// reading's and forces').
pub(crate) fn measure_reading<const N: usize>(
    sys: &System<N>,
    reading: &(impl Forces<N> + Reading<N>),
    road: &RoadSamples,
    stepper: &mut impl Stepper<N>,
    warmup: f64,
    record_dt: Option<f64>,
    comfort: bool,
) -> Result<Measured> {
    let t_end = road.period();
    let mut comfort = warm_up(sys, road, stepper, warmup, comfort)?;
    let mut recorder = Recorder::new(record_dt, stepper.fixed_step(), t_end);
    let mut sums = Sums::default();
    let p = stepper.current();
    let e_start = sys.energy(&p.x.q, &p.x.v, (p.zr, p.vr), p.pieces);
    let mut current = reading.instant(sys, p);
    let t_start = p.t;
    let mut pending = 0.0;
    stepper.advance(
        sys,
        road,
        t_end,
        |before: &Point<N>, now: &Point<N>, h: f64| {
            let half = 0.5 * h;
            sums.add(pending + half, &current);
            sums.correct((sys, reading), road, before, 2.0 * pending, h);
            pending = half;
            recorder.visit(sys, road, before, now, h, &current);
            if let Some(c) = comfort.as_mut() {
                c.visit(
                    before.t,
                    before.rates.a[sys.sprung],
                    now.t,
                    Some(t_end),
                    |t| interpolated(sys, road, before, now, h, t).rates.a[sys.sprung],
                );
            }
            current = reading.instant(sys, now);
        },
    )?;
    sums.add(pending, &current);
    let p = stepper.current();
    sums.correct((sys, reading), road, p, 2.0 * pending, 0.0);
    let e_end = sys.energy(&p.x.q, &p.x.v, (p.zr, p.vr), p.pieces);
    let (steps, rejected) = stepper.counts();
    let duration = p.t - t_start;
    let mut metrics = sums.finish(duration, e_end - e_start);
    comfort
        .map_or(ComfortValues::NOT_MEASURED, |c| c.finish())
        .write(&mut metrics);
    Ok(Measured {
        metrics,
        series: recorder.series,
        steps,
        rejected,
        switches: stepper.switches(),
        duration,
    })
}

/// Starts `stepper` from rest at t = −`warmup` (s) and steps it to 0,
/// with `comfort` weighting the sprung acceleration from the start: the
/// sampler, ready for the measured period.
fn warm_up<const N: usize>(
    sys: &System<N>,
    road: &RoadSamples,
    stepper: &mut impl Stepper<N>,
    warmup: f64,
    comfort: bool,
) -> Result<Option<Sampler>> {
    stepper.init(sys, road, -warmup, State::rest());
    let mut sampler = comfort
        .then(|| Sampler::new(stepper.fixed_step(), stepper.current().t))
        .transpose()?;
    if stepper.current().t < 0.0 {
        stepper.advance(sys, road, 0.0, |before, now, h| {
            if let Some(c) = sampler.as_mut() {
                c.visit(before.t, before.rates.a[sys.sprung], now.t, None, |t| {
                    interpolated(sys, road, before, now, h, t).rates.a[sys.sprung]
                });
            }
        })?;
    }
    Ok(sampler)
}

/// The point at time `t` (s) inside the step of `h` (s) from `before` to
/// `now`: the state on the step's cubic Hermite interpolant, the road
/// there, the laws in the pieces that state is in.
#[inline]
fn interpolated<const N: usize>(
    sys: &System<N>,
    road: &RoadSamples,
    before: &Point<N>,
    now: &Point<N>,
    h: f64,
    t: f64,
) -> Point<N> {
    let x = interpolate(before, now, h, t);
    let (zr, vr) = road.at_time(t);
    let pieces = sys.pieces(&x.q, &x.v, zr, vr);
    Point {
        t,
        x,
        rates: sys.rates_on(pieces, &x.q, &x.v, zr, vr),
        zr,
        vr,
        pieces,
    }
}

/// The series the loop records. A fixed-step method records its own points
/// when the spacing is a whole number of steps (the first point at or
/// after each record time: a step's end, not a switch inside it);
/// otherwise states are interpolated.
struct Recorder {
    series: Option<Series>,
    /// Steps between records and the step (s), when the method's own
    /// points are recorded.
    every: Option<(usize, f64)>,
    /// The spacing asked for, s.
    record_dt: Option<f64>,
    /// The end of the measured period, s.
    t_end: f64,
    /// The next record time, s.
    next_record: f64,
    /// Steps to the next record (own points).
    k_record: usize,
}

impl Recorder {
    /// Records every `record_dt` s (none if None) of a method whose fixed
    /// step, if any, is `fixed_step` s, over a period ending at `t_end` s.
    fn new(record_dt: Option<f64>, fixed_step: Option<f64>, t_end: f64) -> Self {
        let every = match (record_dt, fixed_step) {
            (Some(r), Some(dt)) => Some((((r / dt).round() as usize).max(1), dt)),
            _ => None,
        };
        let series = record_dt.map(|r| Series {
            dt: every.map_or(r, |(e, dt)| e as f64 * dt),
            ..Series::default()
        });
        Self {
            series,
            every,
            record_dt,
            t_end,
            next_record: 0.0,
            k_record: 0,
        }
    }

    /// The outputs of one instant.
    #[inline(always)]
    fn record(&mut self, s: &Instant) {
        if let Some(out) = self.series.as_mut() {
            out.accel.push(s.outputs.accel);
            out.dyn_load.push(s.outputs.dyn_load);
            out.deflection.push(s.outputs.deflection);
            out.hvrs_stroke.push(s.outputs.hvrs_stroke);
        }
    }

    /// A step of `h` (s) from `before` to `now`, `current` the instant at
    /// `before`: records it if due (own points), or the interpolated
    /// states of the record times inside the step.
    #[inline(always)]
    fn visit<const N: usize>(
        &mut self,
        sys: &System<N>,
        road: &RoadSamples,
        before: &Point<N>,
        now: &Point<N>,
        h: f64,
        current: &Instant,
    ) {
        match (self.every, self.record_dt) {
            (Some((e, dt)), _) if current.t >= self.next_record - 1e-6 * dt => {
                self.record(current);
                self.k_record += e;
                self.next_record = self.k_record as f64 * dt;
            }
            (None, Some(rd)) => {
                while self.next_record < now.t && self.next_record < self.t_end - 0.5 * rd {
                    let at = interpolated(sys, road, before, now, h, self.next_record);
                    self.record(&instant(sys, &at));
                    self.next_record += rd;
                }
            }
            _ => {}
        }
    }
}
