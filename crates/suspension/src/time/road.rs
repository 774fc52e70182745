//! Random ISO 8608 road profiles in time, sampled on a uniform grid.
//!
//! Both generators build the spectrum of a road that is periodic over its
//! duration T (harmonics fₖ = k/T) and synthesise the displacement, velocity
//! and acceleration samples with one inverse real FFT each (realfft):
//!
//! - **harmonic superposition**: zr(t) = Σ Aₖ cos(2π fₖ t + φₖ) over the
//!   harmonics in the band, Aₖ = √(2 Gq,t(fₖ) Δf) with Δf = 1/T and
//!   Gq,t(f) = Gv(f)/(2πf)² the temporal displacement PSD (the ISO 8608 spatial
//!   PSD Gq(n0)(n/n0)^(−w) at n = f/v, divided by v); φₖ uniform, seeded.
//! - **filtered white noise**: Gaussian road velocity of one-sided PSD
//!   Gv(f), band-limited to the upper band edge, through the first-order
//!   high-pass zr' + 2π f_lo zr = w (f_lo the lower band edge): complex
//!   Gaussian harmonic amplitudes, seeded.
//!
//! The velocity PSD of both is the road's Gv(f) = 4π² Gq(n0) n0² v ·
//! (f/(n0 v))^(2−w) inside the band ([`Road::velocity_psd_at`]; white for the
//! standard's w = 2). The same seed gives the same road on every machine (ChaCha8).

use crate::error::{ModelError, Result, positive};
use crate::network::{Network, Output};
use crate::road::Road;
use num_complex::Complex64;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use realfft::RealFftPlanner;
use std::f64::consts::PI;

/// How the road's random harmonics are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Generator {
    /// Deterministic amplitudes from the PSD, random phases.
    #[default]
    Harmonic,
    /// Complex Gaussian amplitudes: white velocity through a first-order high-pass.
    FilteredNoise,
}

/// What to generate: road, generator, band, period and seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileSpec {
    /// The road (class, speed, PSD convention).
    pub road: Road,
    /// The generator.
    pub generator: Generator,
    /// Band of temporal frequencies, Hz.
    pub band_hz: (f64, f64),
    /// Period (and length) of the profile, s.
    pub duration_s: f64,
    /// Seed of the phases or amplitudes.
    pub seed: u64,
}

impl ProfileSpec {
    /// The paper's Section 4 road: class D at 60 km/h, 0.1–100 Hz, 100 s, seed 1.
    pub fn paper() -> Self {
        Self {
            road: Road::paper(),
            generator: Generator::Harmonic,
            band_hz: (0.1, 100.0),
            duration_s: 100.0,
            seed: 1,
        }
    }
}

/// A road profile sampled at spacing `h`: displacement, velocity and
/// acceleration, periodic with `len()` samples per period.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadSamples {
    h: f64,
    /// Samples of the measured window (one period for a generated road;
    /// a measured one keeps its warm-up after it, read at negative times).
    period_samples: usize,
    z: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    /// The harmonics used: (frequency Hz, complex displacement amplitude Zₖ with
    /// zr(t) = Σ Re(Zₖ e^{j2πfₖt})).
    harmonics: Vec<(f64, Complex64)>,
}

impl RoadSamples {
    /// Synthesises the profile on a grid of spacing `h` seconds; the duration
    /// must hold a whole number of samples and `h` must resolve the band
    /// (Nyquist frequency 1/(2h) above the upper band edge).
    pub fn generate(spec: &ProfileSpec, h: f64) -> Result<Self> {
        positive("sample spacing", h)?;
        let t = positive("duration_s", spec.duration_s)?;
        let (lo, hi) = spec.band_hz;
        positive("band_hz[0]", lo)?;
        if !(hi.is_finite() && hi > lo) {
            return Err(ModelError::InvalidGrid {
                reason: format!("band upper edge must exceed the lower {lo} Hz (got {hi})"),
            });
        }
        let ratio = t / h;
        let n = ratio.round() as usize;
        if (ratio - n as f64).abs() > 1e-6 * ratio || n < 4 || n % 2 == 1 {
            return Err(ModelError::InvalidGrid {
                reason: format!(
                    "duration {t} s must hold an even whole number of samples of {h} s"
                ),
            });
        }
        if hi >= 0.5 / h {
            return Err(ModelError::InvalidGrid {
                reason: format!(
                    "band edge {hi} Hz is not below the sampling Nyquist frequency {} Hz",
                    0.5 / h
                ),
            });
        }
        let df = 1.0 / t;
        let k_lo = (lo / df - 1e-9).ceil().max(1.0) as usize;
        let k_hi = (hi / df + 1e-9).floor() as usize;
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        let mut harmonics = Vec::with_capacity(k_hi.saturating_sub(k_lo) + 1);
        for k in k_lo..=k_hi {
            let f = k as f64 * df;
            let w = 2.0 * PI * f;
            let gv = spec.road.velocity_psd_at(f);
            let zk = match spec.generator {
                Generator::Harmonic => {
                    let amp = (2.0 * gv * df).sqrt() / w;
                    let phi = rng.random_range(0.0..2.0 * PI);
                    Complex64::from_polar(amp, phi)
                }
                Generator::FilteredNoise => {
                    let (re, im): (f64, f64) =
                        (rng.sample(StandardNormal), rng.sample(StandardNormal));
                    // white velocity, E|Vₖ|² = 2 Gv Δf, through 1/(jω + ω_lo)
                    let vk = Complex64::new(re, im) * (gv * df).sqrt();
                    vk / Complex64::new(2.0 * PI * lo, w)
                }
            };
            harmonics.push((f, zk));
        }
        let mut planner = RealFftPlanner::<f64>::new();
        let ifft = planner.plan_fft_inverse(n);
        let synth = |order: u32| -> Result<Vec<f64>> {
            let mut spectrum = ifft.make_input_vec();
            for (k, (f, zk)) in (k_lo..).zip(&harmonics) {
                let jw = Complex64::new(0.0, 2.0 * PI * f);
                // realfft's inverse sums X[k] e^{+j2πkt/n} over both halves: use Zₖ/2.
                spectrum[k] = zk * jw.powu(order) * 0.5;
            }
            let mut out = ifft.make_output_vec();
            ifft.process(&mut spectrum, &mut out)
                .map_err(|e| ModelError::InvalidGrid {
                    reason: format!("inverse FFT failed: {e}"),
                })?;
            Ok(out)
        };
        Ok(Self {
            h,
            period_samples: n,
            z: synth(0)?,
            v: synth(1)?,
            a: synth(2)?,
            harmonics,
        })
    }

    /// Sample spacing, s.
    pub fn spacing(&self) -> f64 {
        self.h
    }
    /// Samples held (one period for a generated road; a measured one's
    /// window and warm-up).
    pub fn len(&self) -> usize {
        self.z.len()
    }
    /// Never true for a generated profile.
    pub fn is_empty(&self) -> bool {
        self.z.is_empty()
    }
    /// Period, s: the measured window (for a measured road, its record
    /// after the warm-up).
    pub fn period(&self) -> f64 {
        self.h * self.period_samples as f64
    }

    /// A road from samples at spacing `h`: the measured window's samples
    /// (`window`, its first at t = 0, its last at the window's end) followed
    /// by the warm-up's (read at negative times, as the steppers wrap them).
    pub(crate) fn from_parts(
        h: f64,
        window: (Vec<f64>, Vec<f64>, Vec<f64>),
        warmup: (Vec<f64>, Vec<f64>, Vec<f64>),
    ) -> Self {
        let period_samples = window.0.len() - 1;
        let join = |mut a: Vec<f64>, b: Vec<f64>| {
            a.extend(b);
            a
        };
        Self {
            h,
            period_samples,
            z: join(window.0, warmup.0),
            v: join(window.1, warmup.1),
            a: join(window.2, warmup.2),
            harmonics: Vec::new(),
        }
    }
    /// The harmonics: (frequency Hz, complex displacement amplitude); none
    /// for a measured road.
    pub fn harmonics(&self) -> &[(f64, Complex64)] {
        &self.harmonics
    }

    /// Displacement (m) and velocity (m/s) at sample `i` (periodic index).
    #[inline(always)]
    /// The displacement (m) and velocity (m/s) samples, at `spacing` apart.
    pub(crate) fn samples(&self) -> (&[f64], &[f64]) {
        (&self.z, &self.v)
    }

    pub fn at(&self, i: usize) -> (f64, f64) {
        let i = if i < self.z.len() {
            i
        } else {
            i % self.z.len()
        };
        (self.z[i], self.v[i])
    }

    /// Displacement and velocity at any time t (s), by cubic Hermite
    /// interpolation of the samples (with their derivatives v and a).
    pub fn at_time(&self, t: f64) -> (f64, f64) {
        let n = self.z.len();
        let u = (t / self.h).rem_euclid(n as f64);
        let i = (u.floor() as usize).min(n - 1);
        let s = u - i as f64;
        let j = (i + 1) % n;
        let h = self.h;
        let hermite = |p0: f64, m0: f64, p1: f64, m1: f64| {
            let (s2, s3) = (s * s, s * s * s);
            (2.0 * s3 - 3.0 * s2 + 1.0) * p0
                + (s3 - 2.0 * s2 + s) * h * m0
                + (-2.0 * s3 + 3.0 * s2) * p1
                + (s3 - s2) * h * m1
        };
        let z = hermite(self.z[i], self.v[i], self.z[j], self.v[j]);
        let v = hermite(self.v[i], self.a[i], self.v[j], self.a[j]);
        (z, v)
    }

    /// Acceleration (m/s²) at any time t (s): the slope of the velocity's
    /// cubic Hermite interpolant ([`RoadSamples::at_time`]), the sample's own
    /// acceleration at a sample.
    pub fn acceleration_at_time(&self, t: f64) -> f64 {
        let n = self.z.len();
        let u = (t / self.h).rem_euclid(n as f64);
        let i = (u.floor() as usize).min(n - 1);
        let s = u - i as f64;
        let j = (i + 1) % n;
        let (p0, m0, p1, m1) = (self.v[i], self.a[i], self.v[j], self.a[j]);
        let s2 = s * s;
        ((6.0 * s2 - 6.0 * s) * p0 + (-6.0 * s2 + 6.0 * s) * p1) / self.h
            + (3.0 * s2 - 4.0 * s + 1.0) * m0
            + (3.0 * s2 - 2.0 * s) * m1
    }

    /// The velocity samples over one period, m/s.
    pub fn velocities(&self) -> &[f64] {
        &self.v
    }
}

/// The exact steady-state mean square of a linear output on a periodic road:
/// Σₖ |H(fₖ)|²·|Vₖ|²/2 over the road's harmonics, with H per unit road
/// velocity from complex solves (the frequency-domain counterpart of a
/// time-domain run over one full period).
pub fn periodic_mean_square(network: &Network, output: &Output, road: &RoadSamples) -> Result<f64> {
    road.harmonics().iter().try_fold(0.0, |acc, &(f, z)| {
        let v = z.norm() * 2.0 * PI * f;
        let h = crate::frequency::reference::output_response(network, output, f)?;
        Ok(acc + h.norm_sqr() * v * v / 2.0)
    })
}
