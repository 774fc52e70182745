//! Ride comfort in the measuring loops: the sprung acceleration weighted by
//! ISO 2631-1's Wk at a fixed step and measured as the standard reads it
//! (a_w, VDV, MTVV, crest factor; [`crate::comfort`]), `L` designs at a
//! time, one per lane, as [`super::lanes`] runs them.
//!
//! **The signal.** A fixed-step method weights its own points, one a step
//! (the RK4 step: the filter's magnitude error is 1e-7 at 1e-4 s, 0.089 %
//! at 1 ms); the adaptive method's acceleration is sampled every
//! [`COMFORT_STEP_S`] on the step's cubic Hermite interpolant, as the
//! series recorder does ([`Sampler`]). The filter runs from the start of
//! the warm-up (its 0.4 Hz high-pass has a time constant of
//! 1/(ζω₁) = 0.56 s, so 10 s of warm-up leave e^{−17.8} = 2e-8 of its
//! start, 5 s 1.4e-4); the measures take the measured period's samples,
//! t in [0, T), each standing for its step (the rectangle rule of
//! [`crate::comfort::measures`]; over a periodic road's period it is the
//! trapezoid rule).
//!
//! **The filter** is [`crate::comfort::DiscreteWeighting`]'s (the exact
//! first-order hold and its two-tap correction) in parallel form: W(s) as
//! the sum of one second-order section per pole pair (the partial
//! fractions of its four factors' denominators), each discretised exactly
//! by the hold. The hold commutes with a change of state basis, so this is
//! the same discrete filter as the cascade's up to rounding (its response
//! to 3e-13, its samples to 1e-13 of their scale: tested), at a third of its arithmetic: 2 × 2 blocks instead of the
//! cascade's block-triangular 8 × 8, and the input's two taps folded into
//! one by the state ξ_k = x_k − g₁u_k (ξ_{k+1} = Φξ_k + (Φg₁ + g₀)u_k,
//! y_k = cᵀξ_k + (cᵀg₁)u_k).
//!
//! Every lane does the same operations in the same order, so a lane's
//! measures are those of the design alone, bitwise, whatever `L`.

// Index loops over sections and lanes read as the equations they implement.
#![allow(clippy::needless_range_loop)]

use crate::comfort::{DiscreteWeighting, MTVV_WINDOW_S, StateSpace, Weighting};
use crate::error::{ModelError, Result, positive};
use crate::metrics::TimeMetrics;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// The step at which an adaptive run's sprung acceleration is sampled for
/// the weighting, s: the RK4 step of the shipped studies, where the
/// discrete Wk's magnitude is within 1e-7 of the analog one up to 80 Hz.
pub const COMFORT_STEP_S: f64 = 1e-4;

/// The sections of Wk in parallel (one a factor's pole pair).
const SECTIONS: usize = 4;

/// Wk discretised at a fixed step in parallel form: the coefficients
/// every lane shares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WkFilter {
    /// The step, s.
    h: f64,
    /// Φ = e^{A h}, `phi[r][k][s]` the entry (r, k) of section s's (the
    /// sections innermost, so that one section's arithmetic is a vector
    /// operation over all four).
    phi: [[[f64; SECTIONS]; 2]; 2],
    /// Φg₁ + g₀, `g[r][s]`.
    g: [[f64; SECTIONS]; 2],
    /// The output c, `c[r][s]`.
    c: [[f64; SECTIONS]; 2],
    /// cᵀg₁ summed over the sections.
    d: f64,
    /// The correction's taps β₀, β₁.
    taps: (f64, f64),
}

/// The poles of s² + a₁s + a₀ (complex or real, in the order of the
/// square root's sign).
fn roots(a0: f64, a1: f64) -> (Complex64, Complex64) {
    let disc = Complex64::new(a1 * a1 - 4.0 * a0, 0.0).sqrt();
    ((-a1 + disc) / 2.0, (-a1 - disc) / 2.0)
}

/// `wk` as the sum of one second-order section per factor's
/// denominator, (αs + β)/(s² + (ω/Q)s + ω²), each realised with its states
/// scaled by ω (as `Section::state_space`: x₁ = ω²/den·u, x₂ = ωs/den·u,
/// so c = [β/ω², α/ω]); checked against `wk` itself on the analog
/// responses (a repeated pole would break the partial fractions).
fn parallel_form(wk: &Weighting) -> Result<Vec<StateSpace>> {
    let sections = wk.sections();
    if sections.len() != SECTIONS {
        return Err(ModelError::InvalidNetwork {
            reason: format!("Wk has {} sections, not {SECTIONS}", sections.len()),
        });
    }
    let mut parallel = Vec::with_capacity(SECTIONS);
    for (i, sec) in sections.iter().enumerate() {
        // The numerator's values at this denominator's two poles,
        // K·Nᵢ(p)·Π_{j≠i} Sⱼ(p), give α and β.
        let [a0, a1, _] = sec.den();
        let (p1, p2) = roots(a0, a1);
        let value = |p: Complex64| {
            let [n0, n1, n2] = sec.num;
            let others: Complex64 = sections
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, s)| s.response(p))
                .product();
            (n0 + p * (n1 + p * n2)) * others * wk.params().k
        };
        let (v1, v2) = (value(p1), value(p2));
        let alpha = ((v1 - v2) / (p1 - p2)).re;
        let beta = (v1 - p1 * alpha).re;
        let w = sec.omega;
        parallel.push(StateSpace {
            a: DMatrix::from_row_slice(2, 2, &[0.0, w, -w, -a1]),
            b: DVector::from_column_slice(&[0.0, w]),
            c: DVector::from_column_slice(&[beta / a0, alpha / w]),
            d: 0.0,
        });
    }
    for f_hz in [0.1, 1.0, 4.0, 12.5, 80.0] {
        let s = Complex64::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
        let mut sum = Complex64::new(0.0, 0.0);
        for ss in &parallel {
            sum += ss.response_s(s)?;
        }
        let want = wk.response_s(s);
        let err = (sum - want).norm();
        if err.is_nan() || err > 1e-9 * want.norm() {
            return Err(ModelError::InvalidNetwork {
                reason: format!("Wk's parallel form misses it at {f_hz} Hz ({sum} for {want})"),
            });
        }
    }
    Ok(parallel)
}

impl WkFilter {
    /// Wk for samples `h` s apart.
    pub(crate) fn new(h: f64) -> Result<Self> {
        positive("comfort step", h)?;
        let wk = Weighting::wk();
        let parallel = parallel_form(&wk)?;
        let mut out = Self {
            h,
            phi: [[[0.0; SECTIONS]; 2]; 2],
            g: [[0.0; SECTIONS]; 2],
            c: [[0.0; SECTIONS]; 2],
            d: 0.0,
            taps: (1.0, 0.0),
        };
        for (i, ss) in parallel.iter().enumerate() {
            let disc = DiscreteWeighting::from_state_space(ss, h)?;
            let (phi, g0, g1) = disc.hold();
            let g = phi * g1 + g0;
            for r in 0..2 {
                for k in 0..2 {
                    out.phi[r][k][i] = phi[(r, k)];
                }
                out.g[r][i] = g[r];
                out.c[r][i] = ss.c[r];
            }
            out.d += ss.c.dot(g1);
            out.taps = disc.taps();
        }
        Ok(out)
    }

    /// The step, s.
    pub(crate) fn step_s(&self) -> f64 {
        self.h
    }
}

/// The filter's state, lane by lane.
#[derive(Debug, Clone, Copy)]
struct Weighted<const L: usize> {
    /// ξ = x − g₁u, `xi[l][r][s]`: lane l's state r of section s.
    xi: [[[f64; SECTIONS]; 2]; L],
    /// The hold's last output y, before the correction.
    y_prev: [f64; L],
}

impl<const L: usize> Weighted<L> {
    const REST: Self = Self {
        xi: [[[0.0; SECTIONS]; 2]; L],
        y_prev: [0.0; L],
    };

    /// The next sample u of each lane in, its weighted sample out (at
    /// rest before the first, as [`crate::comfort::WeightingFilter`]).
    /// Each lane alone, the four sections side by side; the sections'
    /// outputs summed pairwise, ((s₀ + s₁) + (s₂ + s₃)).
    #[inline(always)]
    fn push(&mut self, f: &WkFilter, u: &[f64; L]) -> [f64; L] {
        let mut z = [0.0; L];
        for l in 0..L {
            let [x0, x1] = self.xi[l];
            let u = u[l];
            let s: [f64; SECTIONS] = std::array::from_fn(|s| f.c[0][s] * x0[s] + f.c[1][s] * x1[s]);
            let y = f.d * u + ((s[0] + s[1]) + (s[2] + s[3]));
            z[l] = f.taps.0 * y + f.taps.1 * self.y_prev[l];
            self.y_prev[l] = y;
            let p = &f.phi;
            self.xi[l] = [
                std::array::from_fn(|s| p[0][0][s] * x0[s] + p[0][1][s] * x1[s] + f.g[0][s] * u),
                std::array::from_fn(|s| p[1][0][s] * x0[s] + p[1][1][s] * x1[s] + f.g[1][s] * u),
            ];
        }
        z
    }
}

/// The measures of the weighted signal, lane by lane: the operations of
/// [`crate::comfort::ComfortMeter`], in its order.
#[derive(Debug, Clone)]
struct Meter<const L: usize> {
    /// The squares of the last N samples (the running window).
    window: Vec<[f64; L]>,
    pos: usize,
    filled: bool,
    since_resync: usize,
    window_sum: [f64; L],
    max_window_sum: [f64; L],
    samples: usize,
    sum2: [f64; L],
    sum4: [f64; L],
    peak: [f64; L],
}

impl<const L: usize> Meter<L> {
    /// A meter whose window is `n` samples.
    fn new(n: usize) -> Self {
        Self {
            window: vec![[0.0; L]; n.max(1)],
            pos: 0,
            filled: false,
            since_resync: 0,
            window_sum: [0.0; L],
            max_window_sum: [0.0; L],
            samples: 0,
            sum2: [0.0; L],
            sum4: [0.0; L],
            peak: [0.0; L],
        }
    }

    #[inline(always)]
    fn push(&mut self, a: &[f64; L]) {
        self.samples += 1;
        let n = self.window.len();
        let slot = &mut self.window[self.pos];
        for l in 0..L {
            let a2 = a[l] * a[l];
            self.sum2[l] += a2;
            self.sum4[l] += a2 * a2;
            self.peak[l] = self.peak[l].max(a[l].abs());
            self.window_sum[l] += a2 - slot[l];
            slot[l] = a2;
        }
        self.pos += 1;
        if self.pos == n {
            self.pos = 0;
            self.filled = true;
        }
        // Re-added once per pass, so rounding cannot drift.
        self.since_resync += 1;
        if self.since_resync == n {
            self.since_resync = 0;
            self.resync();
        }
        if self.filled {
            for l in 0..L {
                self.max_window_sum[l] = self.max_window_sum[l].max(self.window_sum[l].max(0.0));
            }
        }
    }

    /// Each lane's window sum again, in window order (every lane's sum at
    /// once; the same additions as a sum over the lane alone, from −0.0).
    #[cold]
    fn resync(&mut self) {
        let mut sum = [-0.0; L];
        for w in &self.window {
            for l in 0..L {
                sum[l] += w[l];
            }
        }
        self.window_sum = sum;
    }
}

/// The four comfort measures of one run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ComfortValues {
    /// a_w, m/s².
    pub(crate) rms: f64,
    /// VDV, m/s^1.75.
    pub(crate) vdv: f64,
    /// MTVV, m/s².
    pub(crate) mtvv: f64,
    /// Crest factor, –.
    pub(crate) crest: f64,
}

impl ComfortValues {
    /// Not measured: NaN.
    pub(crate) const NOT_MEASURED: Self = Self {
        rms: f64::NAN,
        vdv: f64::NAN,
        mtvv: f64::NAN,
        crest: f64::NAN,
    };

    /// Into `m`'s comfort metrics.
    pub(crate) fn write(&self, m: &mut TimeMetrics) {
        m.accel_wk_rms = self.rms;
        m.vdv_wk = self.vdv;
        m.mtvv_wk = self.mtvv;
        m.crest_factor_wk = self.crest;
    }
}

/// The weighting and the measures of `L` designs' sprung accelerations
/// sampled together.
#[derive(Debug, Clone)]
pub(crate) struct Comfort<const L: usize> {
    filter: WkFilter,
    state: Weighted<L>,
    meter: Meter<L>,
}

impl<const L: usize> Comfort<L> {
    /// At rest, for samples `filter.step_s()` apart (the 1 s window in
    /// round(1/h) samples).
    pub(crate) fn new(filter: &WkFilter) -> Self {
        let n = (MTVV_WINDOW_S / filter.h).round().clamp(1.0, 1e9) as usize;
        Self {
            filter: *filter,
            state: Weighted::REST,
            meter: Meter::new(n),
        }
    }

    /// A sample of the warm-up: weighted, not measured.
    #[inline(always)]
    pub(crate) fn warm(&mut self, a: &[f64; L]) {
        self.state.push(&self.filter, a);
    }

    /// A sample of the measured period: weighted and measured.
    #[inline(always)]
    pub(crate) fn measure(&mut self, a: &[f64; L]) {
        let aw = self.state.push(&self.filter, a);
        self.meter.push(&aw);
    }

    /// Lane `l`'s measures: a_w = (Σa²/n)^½, VDV = (Σa⁴h)^¼, MTVV (the RMS
    /// itself for a measured period shorter than the window), crest factor
    /// max|a|/a_w (NaN for a zero signal). NaN before any measured sample.
    pub(crate) fn finish(&self, l: usize) -> ComfortValues {
        let m = &self.meter;
        let rms = (m.sum2[l] / m.samples as f64).sqrt();
        ComfortValues {
            rms,
            vdv: (m.sum4[l] * self.filter.h).powf(0.25),
            mtvv: if m.filled {
                (m.max_window_sum[l] / m.window.len() as f64).sqrt()
            } else {
                rms
            },
            crest: m.peak[l] / rms,
        }
    }
}

/// What the lanes loop does with its sprung accelerations: weighs them
/// ([`Comfort`]) or not ([`Unweighted`]), each its own type so that the
/// loop is compiled for each and the one without pays nothing.
pub(crate) trait Weigh<const L: usize> {
    /// A sample of the warm-up, `a()` the lanes' accelerations.
    fn warm(&mut self, a: impl FnOnce() -> [f64; L]);
    /// A sample of the measured period.
    fn measure(&mut self, a: &[f64; L]);
    /// Lane `l`'s measures.
    fn finish(&self, l: usize) -> ComfortValues;
}

impl<const L: usize> Weigh<L> for Comfort<L> {
    #[inline(always)]
    fn warm(&mut self, a: impl FnOnce() -> [f64; L]) {
        Comfort::warm(self, &a());
    }
    #[inline(always)]
    fn measure(&mut self, a: &[f64; L]) {
        Comfort::measure(self, a);
    }
    fn finish(&self, l: usize) -> ComfortValues {
        Comfort::finish(self, l)
    }
}

/// No weighting: the comfort metrics NaN.
pub(crate) struct Unweighted;

impl<const L: usize> Weigh<L> for Unweighted {
    #[inline(always)]
    fn warm(&mut self, _: impl FnOnce() -> [f64; L]) {}
    #[inline(always)]
    fn measure(&mut self, _: &[f64; L]) {}
    fn finish(&self, _: usize) -> ComfortValues {
        ComfortValues::NOT_MEASURED
    }
}

/// How the general loop's points become the weighting's fixed-step samples:
/// a fixed-step method's own points (the first at or after each whole
/// step: a step's end, not a switch inside it), or an adaptive method's
/// states interpolated every [`COMFORT_STEP_S`].
pub(crate) struct Sampler {
    comfort: Comfort<1>,
    /// True when the method's own points are the samples.
    own: bool,
    /// The sample step, s.
    h: f64,
    /// The next sample's time in steps.
    next: i64,
}

impl Sampler {
    /// Samples a method whose fixed step, if any, is `fixed_step` (s),
    /// starting at `t0` (s); the adaptive method's at
    /// [`COMFORT_STEP_S`].
    pub(crate) fn new(fixed_step: Option<f64>, t0: f64) -> Result<Self> {
        let h = fixed_step.unwrap_or(COMFORT_STEP_S);
        let filter = WkFilter::new(h)?;
        let next = match fixed_step {
            Some(dt) => (t0 / dt).round(),
            None => (t0 / h - 1e-9).ceil(),
        } as i64;
        Ok(Self {
            comfort: Comfort::new(&filter),
            own: fixed_step.is_some(),
            h,
            next,
        })
    }

    /// The step from `before` to `now` (`h`, s): the samples due in it,
    /// weighted, and measured when `window_end` (s, the end of the measured
    /// period) is given; `sample(t)` gives the interpolated acceleration
    /// at time t inside the step (adaptive methods).
    #[inline(always)]
    pub(crate) fn visit(
        &mut self,
        before_t: f64,
        before_accel: f64,
        now_t: f64,
        window_end: Option<f64>,
        mut sample: impl FnMut(f64) -> f64,
    ) {
        if self.own {
            if before_t >= (self.next as f64 - 1e-6) * self.h {
                self.take(before_accel, window_end.is_some());
                self.next += 1;
            }
            return;
        }
        let end = window_end.map_or(f64::INFINITY, |t| t - 0.5 * self.h);
        loop {
            let t = self.next as f64 * self.h;
            if !(t < now_t && t < end) {
                return;
            }
            let a = if t == before_t {
                before_accel
            } else {
                sample(t)
            };
            self.take(a, window_end.is_some());
            self.next += 1;
        }
    }

    #[inline(always)]
    fn take(&mut self, a: f64, measuring: bool) {
        if measuring {
            self.comfort.measure(&[a]);
        } else {
            self.comfort.warm(&[a]);
        }
    }

    /// The measures.
    pub(crate) fn finish(&self) -> ComfortValues {
        self.comfort.finish(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The parallel filter's response to a sampled sinusoid of `f_hz`.
    fn response(f: &WkFilter, f_hz: f64) -> Complex64 {
        let z = Complex64::from_polar(1.0, 2.0 * PI * f_hz * f.h);
        let mut y = Complex64::new(f.d, 0.0);
        for s in 0..SECTIONS {
            // ξ = (zI − Φ)⁻¹ g, a 2 × 2 solve.
            let p = |r: usize, k: usize| f.phi[r][k][s];
            let (m00, m01, m10, m11) = (z - p(0, 0), -p(0, 1), -p(1, 0), z - p(1, 1));
            let det = m00 * m11 - m01 * m10;
            let (g0, g1) = (f.g[0][s], f.g[1][s]);
            let x0 = (m11 * g0 - m01 * g1) / det;
            let x1 = (m00 * g1 - m10 * g0) / det;
            y += x0 * f.c[0][s] + x1 * f.c[1][s];
        }
        y * (f.taps.0 + f.taps.1 / z)
    }

    /// The parallel form is the cascade's discrete filter: the same
    /// response to 3e-13 (the hold commutes with the change of basis; |W|
    /// is at most 1.05), and the same samples out to 1e-13 of their scale.
    #[test]
    fn the_parallel_form_is_the_cascade() {
        for h in [1e-4, 5e-4, 1e-3] {
            let par = WkFilter::new(h).unwrap();
            let cascade = DiscreteWeighting::new(&Weighting::wk(), h).unwrap();
            for i in 0..200 {
                let f = 0.05 * (100.0f64 / 0.05).powf(i as f64 / 199.0);
                let want = cascade.response(f).unwrap();
                let got = response(&par, f);
                // Measured: at most 1.2e-13, at 1e-4 s about 0.34 Hz, where
                // both evaluations solve with z − Φ near singular (|W| is
                // at most 1.05).
                assert!((got - want).norm() < 3e-13, "{h} s, {f} Hz");
            }
            let u: Vec<f64> = (0..20_000)
                .map(|k| ((k * 7919) % 1000) as f64 / 500.0 - 1.0)
                .collect();
            let want = cascade.filter(&u);
            let mut w = Weighted::<1>::REST;
            let scale = want.iter().fold(0.0f64, |m, y| m.max(y.abs()));
            // Measured: 1e-14 of the scale at most.
            for (k, (&u, &y)) in u.iter().zip(&want).enumerate() {
                let got = w.push(&par, &[u])[0];
                assert!((got - y).abs() < 1e-13 * scale, "{h} s, sample {k}");
            }
        }
    }

    /// Steps that are not finite and positive are refused.
    #[test]
    fn refused_steps() {
        assert!(WkFilter::new(0.0).is_err());
        assert!(WkFilter::new(f64::NAN).is_err());
        assert!(Sampler::new(Some(-1.0), 0.0).is_err());
    }

    /// The meter is `ComfortMeter`, bitwise, on the same samples (a burst
    /// in a sine: every measure moves).
    #[test]
    fn the_meter_is_the_comfort_meter() {
        let h = 1e-3;
        let x: Vec<f64> = (0..7_500)
            .map(|k| {
                let s = (2.0 * PI * 3.3 * k as f64 * h).sin();
                if (2000..2100).contains(&k) {
                    40.0 * s
                } else {
                    s
                }
            })
            .collect();
        let want = crate::comfort::measure(&x, h).unwrap();
        let mut c = Comfort::<3>::new(&WkFilter::new(h).unwrap());
        for &a in &x {
            c.meter.push(&[a, 2.0 * a, a]);
        }
        let got = c.finish(0);
        assert_eq!(got.rms, want.rms_m_s2);
        assert_eq!(got.vdv, want.vdv_m_s1_75);
        assert_eq!(Some(got.mtvv), want.mtvv_m_s2);
        assert_eq!(Some(got.crest), want.crest_factor);
        assert_eq!(c.finish(2), got);
        assert_eq!(c.finish(1).rms, 2.0 * got.rms);
    }
}
