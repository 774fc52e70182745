//! A weighting for a signal sampled at a fixed step h: the analog
//! state-space discretised exactly under a first-order (triangle) hold, then
//! a two-tap correction of the hold's sinc² droop.
//!
//! **The hold.** Between two samples the input is taken as the straight line
//! through them; the state then advances exactly:
//! x_{k+1} = Φ x_k + g₀ u_k + g₁ u_{k+1}, Φ = e^{Ah}, from the exponential of
//! the augmented matrix [[A, b, 0], [0, 0, 1], [0, 0, 0]]·h (its blocks
//! E₁₂, E₁₃ give g₀ = E₁₂ − E₁₃/h, g₁ = E₁₃/h), and y_k = cᵀx_k + d u_k.
//! The samples out are exactly those of the analog weighting driven by the
//! piecewise-linear interpolant of the samples in. The interpolant's
//! spectrum is the samples' times the triangle's transform, sinc²(fh)
//! (sinc x = sin πx/πx), plus images at f ± k/h that the weighting, falling
//! as f⁻³ above 100 Hz, all but removes: so y's response is W(j2πf)·sinc²(fh)
//! to 1e-4 (tested), 2.1 % low at 80 Hz for h = 1 ms.
//!
//! **The correction.** z_k = β₀ y_k + β₁ y_{k−1}, β₀ + β₁ = 1 (unit gain at
//! 0 Hz), has |·|² = 1 − 4β₀β₁ sin²(Ω/2), Ω = 2πfh; 1/sinc⁴(fh) = 1 + Ω²/6 +
//! O(Ω⁴), so β₀β₁ = −1/6: β₀ = (1 + √(5/3))/2 ≈ 1.1455, β₁ ≈ −0.1455. It is
//! causal (no look-ahead) and advances the phase by about 0.145·h, a time
//! shift that no RMS, VDV or MTVV sees.
//!
//! **Accuracy** (tested by a sweep of 0.1–80 Hz against |W|): 0.089 % at h =
//! 1 ms (the time domain's record step), 0.006 % at 0.5 ms, under 1e-6 at
//! 0.1 ms (the RK4 step). The bilinear transform with each section
//! prewarped at its own frequency reaches only 1.4 % at 1 ms and 0.35 % at
//! 0.5 ms (a test keeps that figure), which is why it is not used.

use super::state_space::StateSpace;
use super::weighting::Weighting;
use crate::error::{ModelError, Result, positive};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;

/// The correction's taps β₀, β₁: β₀ + β₁ = 1, β₀β₁ = −1/6.
fn correction_taps() -> (f64, f64) {
    let b0 = 0.5 * (1.0 + (5.0f64 / 3.0).sqrt());
    (b0, 1.0 - b0)
}

/// The discretised weighting at a fixed step: its coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteWeighting {
    h: f64,
    phi: DMatrix<f64>,
    g0: DVector<f64>,
    g1: DVector<f64>,
    c: DVector<f64>,
    d: f64,
    taps: (f64, f64),
}

impl DiscreteWeighting {
    /// `weighting` for samples `h` s apart.
    pub fn new(weighting: &Weighting, h: f64) -> Result<Self> {
        Self::from_state_space(&weighting.state_space(), h)
    }

    /// Any stable analog system for samples `h` s apart (first-order hold
    /// and the same correction).
    pub fn from_state_space(sys: &StateSpace, h: f64) -> Result<Self> {
        positive("h", h)?;
        let n = sys.order();
        let finite = sys
            .a
            .iter()
            .chain(sys.b.iter())
            .chain(sys.c.iter())
            .all(|v| v.is_finite())
            && sys.d.is_finite();
        if !finite {
            return Err(ModelError::InvalidNetwork {
                reason: "the state-space system to discretise has a non-finite entry".into(),
            });
        }
        let mut f = DMatrix::zeros(n + 2, n + 2);
        f.view_mut((0, 0), (n, n)).copy_from(&(&sys.a * h));
        f.view_mut((0, n), (n, 1)).copy_from(&(&sys.b * h));
        f[(n, n + 1)] = h;
        let e = f.exp();
        let phi = e.view((0, 0), (n, n)).into_owned();
        let e12: DVector<f64> = e.view((0, n), (n, 1)).column(0).into_owned();
        let e13: DVector<f64> = e.view((0, n + 1), (n, 1)).column(0).into_owned();
        let g1 = &e13 / h;
        let g0 = &e12 - &g1;
        if !phi
            .iter()
            .chain(g0.iter())
            .chain(g1.iter())
            .all(|v| v.is_finite())
        {
            return Err(ModelError::OutOfRange {
                name: "h",
                value: h,
                range: "short enough for a finite e^{Ah}",
            });
        }
        Ok(Self {
            h,
            phi,
            g0,
            g1,
            c: sys.c.clone(),
            d: sys.d,
            taps: correction_taps(),
        })
    }

    /// The sample step h, s.
    pub fn step_s(&self) -> f64 {
        self.h
    }

    /// The hold's coefficients (Φ = e^{Ah}, g₀, g₁, –): the state advances
    /// as x_{k+1} = Φ x_k + g₀ u_k + g₁ u_{k+1}.
    pub fn hold(&self) -> (&DMatrix<f64>, &DVector<f64>, &DVector<f64>) {
        (&self.phi, &self.g0, &self.g1)
    }

    /// The output's c and d, –: y_k = cᵀx_k + d u_k.
    pub fn output(&self) -> (&DVector<f64>, f64) {
        (&self.c, self.d)
    }

    /// The correction's taps (β₀, β₁), –: z_k = β₀ y_k + β₁ y_{k−1}.
    pub fn taps(&self) -> (f64, f64) {
        self.taps
    }

    /// The response to a sampled sinusoid of `f_hz`, Hz:
    /// [cᵀ(zI − Φ)⁻¹(g₀ + g₁z) + d]·(β₀ + β₁z⁻¹), z = e^{j2πfh}.
    pub fn response(&self, f_hz: f64) -> Result<Complex64> {
        let n = self.g0.len();
        let z = Complex64::from_polar(1.0, 2.0 * PI * f_hz * self.h);
        let m = DMatrix::from_fn(n, n, |i, j| {
            let diag = if i == j { z } else { Complex64::new(0.0, 0.0) };
            diag - self.phi[(i, j)]
        });
        let rhs = DVector::from_fn(n, |i, _| self.g0[i] + z * self.g1[i]);
        let x = m
            .lu()
            .solve(&rhs)
            .ok_or(ModelError::Singular { frequency_hz: f_hz })?;
        let y: Complex64 = self.c.iter().zip(x.iter()).map(|(&c, x)| x * c).sum();
        Ok((y + self.d) * (self.taps.0 + self.taps.1 / z))
    }

    /// |response(f_hz)|, –.
    pub fn magnitude(&self, f_hz: f64) -> Result<f64> {
        Ok(self.response(f_hz)?.norm())
    }

    /// A filter at rest (zero state, zero input before the first sample).
    pub fn start(&self) -> WeightingFilter {
        WeightingFilter::from_discrete(self.clone())
    }

    /// The weighted signal of `signal` (samples h apart, from rest): one
    /// output per input, aligned with it.
    pub fn filter(&self, signal: &[f64]) -> Vec<f64> {
        let mut f = self.start();
        signal.iter().map(|&u| f.push(u)).collect()
    }
}

/// The weighting applied sample by sample, for a measuring loop.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightingFilter {
    coeffs: DiscreteWeighting,
    x: DVector<f64>,
    next: DVector<f64>,
    u_prev: f64,
    y_prev: f64,
}

impl WeightingFilter {
    /// `weighting` for samples `h` s apart, at rest.
    pub fn new(weighting: &Weighting, h: f64) -> Result<Self> {
        Ok(Self::from_discrete(DiscreteWeighting::new(weighting, h)?))
    }

    /// The filter of `coeffs`, at rest.
    pub fn from_discrete(coeffs: DiscreteWeighting) -> Self {
        let n = coeffs.g0.len();
        Self {
            coeffs,
            x: DVector::zeros(n),
            next: DVector::zeros(n),
            u_prev: 0.0,
            y_prev: 0.0,
        }
    }

    /// The coefficients.
    pub fn coefficients(&self) -> &DiscreteWeighting {
        &self.coeffs
    }

    /// Takes the next sample u (h after the last) and returns the weighted
    /// sample at the same instant.
    pub fn push(&mut self, u: f64) -> f64 {
        let c = &self.coeffs;
        self.next.gemv(1.0, &c.phi, &self.x, 0.0);
        self.next.axpy(self.u_prev, &c.g0, 1.0);
        self.next.axpy(u, &c.g1, 1.0);
        std::mem::swap(&mut self.x, &mut self.next);
        let y = c.c.dot(&self.x) + c.d * u;
        let out = c.taps.0 * y + c.taps.1 * self.y_prev;
        self.u_prev = u;
        self.y_prev = y;
        out
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.x.fill(0.0);
        self.u_prev = 0.0;
        self.y_prev = 0.0;
    }
}

impl Weighting {
    /// This weighting for samples `h` s apart ([`DiscreteWeighting`]).
    pub fn discretise(&self, h: f64) -> Result<DiscreteWeighting> {
        DiscreteWeighting::new(self, h)
    }

    /// The weighted signal of `signal`, samples `h` s apart, from rest.
    pub fn filter(&self, signal: &[f64], h: f64) -> Result<Vec<f64>> {
        Ok(self.discretise(h)?.filter(signal))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest |H_d|/|W| − 1 over a log sweep of `points` from 0.1 Hz to
    /// `f_max`, with the frequency it occurs at.
    fn sweep(w: &Weighting, d: impl Fn(f64) -> f64, f_max: f64, points: usize) -> (f64, f64) {
        (0..points)
            .map(|i| {
                let f = 0.1 * (f_max / 0.1).powf(i as f64 / (points - 1) as f64);
                ((d(f) / w.magnitude(f) - 1.0).abs(), f)
            })
            .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
    }

    #[test]
    fn magnitude_within_half_a_percent_up_to_80_hz() {
        for w in [Weighting::wk(), Weighting::wd()] {
            for (h, bound) in [(1e-3, 9.0e-4), (5e-4, 6.0e-5), (1e-4, 1e-6)] {
                let d = w.discretise(h).expect("valid step");
                let (err, at) = sweep(&w, |f| d.magnitude(f).unwrap_or(f64::NAN), 80.0, 400);
                assert!(err < bound, "h = {h}: {:.4} % at {at:.2} Hz", err * 100.0);
                assert!(err < 0.005);
            }
        }
    }

    #[test]
    fn the_uncorrected_hold_is_the_analog_times_sinc_squared() {
        // With the taps (1, 0) the response is W·sinc²(fh) to the images.
        let w = Weighting::wk();
        let h = 1e-3;
        let mut d = w.discretise(h).expect("valid step");
        d.taps = (1.0, 0.0);
        for f in [1.0, 10.0, 40.0, 80.0] {
            let x = PI * f * h;
            let sinc2 = (x.sin() / x).powi(2);
            let got = d.response(f).expect("regular") / w.response(f);
            assert!((got - sinc2).norm() < 1e-4, "{f} Hz: {got}");
        }
        let (err, _) = sweep(&w, |f| d.magnitude(f).unwrap_or(f64::NAN), 80.0, 100);
        assert!(err > 0.02, "the correction matters at 1 ms: {err}");
    }

    /// Bilinear transform with each section prewarped at its own pole
    /// frequency, cascaded: the usual alternative, for the record.
    fn bilinear_magnitude(w: &Weighting, h: f64, f_hz: f64) -> f64 {
        let z1 = Complex64::from_polar(1.0, -2.0 * PI * f_hz * h); // z⁻¹
        w.sections()
            .iter()
            .map(|s| {
                let k = s.omega / (s.omega * h / 2.0).tan();
                // s → k(1 − z⁻¹)/(1 + z⁻¹), times (1 + z⁻¹)²
                let map = |p: [f64; 3]| {
                    let (p0, p1, p2) = (p[0], p[1] * k, p[2] * k * k);
                    let (a, b, c) = (p0 + p1 + p2, 2.0 * (p0 - p2), p0 - p1 + p2);
                    a + z1 * (b + z1 * c)
                };
                map(s.num) / map(s.den())
            })
            .product::<Complex64>()
            .norm()
            * w.params().k
    }

    #[test]
    fn the_prewarped_bilinear_cascade_misses_at_1_ms() {
        let w = Weighting::wk();
        let (err, at) = sweep(&w, |f| bilinear_magnitude(&w, 1e-3, f), 80.0, 200);
        assert!(err > 0.013 && err < 0.015, "{err} at {at}");
        let (err, _) = sweep(&w, |f| bilinear_magnitude(&w, 5e-4, f), 80.0, 200);
        assert!(err > 0.003 && err < 0.004, "{err}");
        let (err, _) = sweep(&w, |f| bilinear_magnitude(&w, 1e-4, f), 80.0, 200);
        assert!(err < 2e-4, "{err}");
    }

    #[test]
    fn a_sampled_sine_comes_out_scaled_by_the_weighting() {
        // Steady state after the 0.4 Hz high-pass has settled (~25 s).
        let w = Weighting::wk();
        let h = 1e-3;
        for f in [1.0, 5.0, 50.0] {
            let n = 40_000;
            let u: Vec<f64> = (0..n)
                .map(|k| (2.0 * PI * f * k as f64 * h).sin())
                .collect();
            let y = w.filter(&u, h).expect("valid step");
            // The last 10 s: whole periods of each f.
            let tail = &y[n - 10_000..];
            let rms = (tail.iter().map(|v| v * v).sum::<f64>() / tail.len() as f64).sqrt();
            let want = w.magnitude(f) / 2f64.sqrt();
            assert!((rms / want - 1.0).abs() < 2e-3, "{f} Hz: {rms} vs {want}");
        }
    }

    #[test]
    fn streaming_equals_batch_and_resets() {
        let w = Weighting::wd();
        let h = 5e-4;
        let u: Vec<f64> = (0..3000)
            .map(|k| ((k * 7919) % 1000) as f64 / 500.0 - 1.0)
            .collect();
        let batch = w.filter(&u, h).expect("valid step");
        let mut f = WeightingFilter::new(&w, h).expect("valid step");
        let streamed: Vec<f64> = u.iter().map(|&v| f.push(v)).collect();
        assert_eq!(batch, streamed);
        f.reset();
        assert_eq!(f.push(u[0]), batch[0]);
        assert_eq!(f.coefficients().step_s(), h);
    }

    #[test]
    fn invalid_steps_are_refused() {
        let w = Weighting::wk();
        for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
            assert!(w.discretise(h).is_err(), "{h}");
            assert!(w.filter(&[1.0], h).is_err());
        }
    }
}
