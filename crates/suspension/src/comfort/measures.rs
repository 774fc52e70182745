//! What ISO 2631-1 reads off a weighted acceleration a_w (m/s²) sampled at a
//! fixed step h (s): the RMS (§6.1), the running RMS and its maximum, the
//! MTVV (§6.3.1), the vibration dose value VDV (§6.3.2) and the crest factor
//! (§6.2.1).
//!
//! Each sample stands for h seconds (the rectangle rule; over whole periods
//! of a periodic signal it is the trapezoid rule), so a record of n samples
//! lasts n·h:
//! - RMS = (Σ a² / n)^½, m/s²;
//! - VDV = (Σ a⁴ · h)^¼, m/s^1.75;
//! - running RMS at t₀ = ((1/τ) ∫_{t₀−τ}^{t₀} a² dt)^½ with τ = 1 s, linear
//!   integration (§6.3.1's rectangular window, not the exponential running
//!   average the standard also allows), over the last N = round(τ/h)
//!   samples; defined from the first full window on;
//! - MTVV = its maximum, m/s²;
//! - crest factor = max |a| / RMS, –. §6.2.1: up to 9 the basic (RMS)
//!   method is normally enough; above, VDV or MTVV is the measure to read.

use super::bands::{ComfortReading, comfort_reading};
use crate::error::{ModelError, Result, positive};

/// τ of the running RMS, s (ISO 2631-1 §6.3.1).
pub const MTVV_WINDOW_S: f64 = 1.0;

/// The crest factor up to which the basic RMS method is normally enough
/// (ISO 2631-1 §6.2.1).
pub const CREST_FACTOR_LIMIT: f64 = 9.0;

/// The measures of one weighted record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComfortMeasures {
    /// Samples taken.
    pub samples: usize,
    /// Duration n·h, s.
    pub duration_s: f64,
    /// a_w, the RMS, m/s².
    pub rms_m_s2: f64,
    /// VDV, m/s^1.75.
    pub vdv_m_s1_75: f64,
    /// MTVV, m/s²; `None` when the record is shorter than the window.
    pub mtvv_m_s2: Option<f64>,
    /// Peak |a_w|, m/s².
    pub peak_m_s2: f64,
    /// Peak / RMS, –; `None` for a zero signal.
    pub crest_factor: Option<f64>,
}

impl ComfortMeasures {
    /// True when the crest factor is at most [`CREST_FACTOR_LIMIT`] (a zero
    /// signal counts as true): the RMS is then the measure to read.
    pub fn basic_method_suffices(&self) -> bool {
        self.crest_factor.is_none_or(|c| c <= CREST_FACTOR_LIMIT)
    }

    /// MTVV / a_w, –; ISO 2631-1 §6.3.3 suggests the additional methods
    /// matter when it exceeds 1.5.
    pub fn mtvv_ratio(&self) -> Option<f64> {
        self.mtvv_m_s2
            .filter(|_| self.rms_m_s2 > 0.0)
            .map(|m| m / self.rms_m_s2)
    }

    /// The Annex C comfort band(s) of the RMS.
    pub fn reading(&self) -> Result<ComfortReading> {
        comfort_reading(self.rms_m_s2)
    }
}

/// Accumulates the measures sample by sample, for a measuring loop.
#[derive(Debug, Clone, PartialEq)]
pub struct ComfortMeter {
    h: f64,
    window: Vec<f64>,
    pos: usize,
    filled: bool,
    window_sum: f64,
    since_resync: usize,
    samples: usize,
    sum2: f64,
    sum4: f64,
    peak: f64,
    max_window_sum: Option<f64>,
}

impl ComfortMeter {
    /// A meter for samples `h` s apart with the 1 s window.
    pub fn new(h: f64) -> Result<Self> {
        Self::with_window(h, MTVV_WINDOW_S)
    }

    /// A meter for samples `h` s apart, running RMS over `tau_s` s
    /// (round(τ/h) samples, at least one).
    pub fn with_window(h: f64, tau_s: f64) -> Result<Self> {
        positive("h", h)?;
        positive("tau_s", tau_s)?;
        let n = (tau_s / h).round();
        if !(1.0..=1e9).contains(&n) {
            return Err(ModelError::OutOfRange {
                name: "tau_s / h",
                value: tau_s / h,
                range: "between 0.5 and 1e9 samples",
            });
        }
        Ok(Self {
            h,
            window: vec![0.0; n as usize],
            pos: 0,
            filled: false,
            window_sum: 0.0,
            since_resync: 0,
            samples: 0,
            sum2: 0.0,
            sum4: 0.0,
            peak: 0.0,
            max_window_sum: None,
        })
    }

    /// The window's length N, samples.
    pub fn window_samples(&self) -> usize {
        self.window.len()
    }

    /// Takes the next weighted sample a_w (m/s²); returns the running RMS at
    /// this instant once the window is full.
    pub fn push(&mut self, a: f64) -> Option<f64> {
        let a2 = a * a;
        self.samples += 1;
        self.sum2 += a2;
        self.sum4 += a2 * a2;
        self.peak = self.peak.max(a.abs());
        let n = self.window.len();
        self.window_sum += a2 - self.window[self.pos];
        self.window[self.pos] = a2;
        self.pos += 1;
        if self.pos == n {
            self.pos = 0;
            self.filled = true;
        }
        // Re-add the window once per pass, so rounding cannot drift.
        self.since_resync += 1;
        if self.since_resync == n {
            self.since_resync = 0;
            self.window_sum = self.window.iter().sum();
        }
        if !self.filled {
            return None;
        }
        let s = self.window_sum.max(0.0);
        self.max_window_sum = Some(self.max_window_sum.map_or(s, |m| m.max(s)));
        Some((s / n as f64).sqrt())
    }

    /// The measures so far; an error before the first sample.
    pub fn finish(&self) -> Result<ComfortMeasures> {
        if self.samples == 0 {
            return Err(ModelError::OutOfRange {
                name: "samples",
                value: 0.0,
                range: "at least one",
            });
        }
        let n = self.samples as f64;
        let rms = (self.sum2 / n).sqrt();
        Ok(ComfortMeasures {
            samples: self.samples,
            duration_s: n * self.h,
            rms_m_s2: rms,
            vdv_m_s1_75: (self.sum4 * self.h).powf(0.25),
            mtvv_m_s2: self
                .max_window_sum
                .map(|s| (s / self.window.len() as f64).sqrt()),
            peak_m_s2: self.peak,
            crest_factor: (rms > 0.0).then(|| self.peak / rms),
        })
    }
}

/// All the measures of `signal`, a_w sampled `h` s apart.
pub fn measure(signal: &[f64], h: f64) -> Result<ComfortMeasures> {
    let mut m = ComfortMeter::new(h)?;
    for &a in signal {
        m.push(a);
    }
    m.finish()
}

/// RMS of `signal`, m/s²; an error when it is empty.
pub fn rms(signal: &[f64]) -> Result<f64> {
    if signal.is_empty() {
        return Err(ModelError::OutOfRange {
            name: "samples",
            value: 0.0,
            range: "at least one",
        });
    }
    Ok((signal.iter().map(|a| a * a).sum::<f64>() / signal.len() as f64).sqrt())
}

/// VDV = (Σ a⁴ h)^¼ of `signal`, samples `h` s apart, m/s^1.75.
pub fn vdv(signal: &[f64], h: f64) -> Result<f64> {
    positive("h", h)?;
    Ok((signal.iter().map(|a| (a * a) * (a * a)).sum::<f64>() * h).powf(0.25))
}

/// The running RMS of `signal` (samples `h` s apart) over `tau_s` s, linear
/// integration: one value per sample from the first full window on (empty
/// when the record is shorter).
pub fn running_rms(signal: &[f64], h: f64, tau_s: f64) -> Result<Vec<f64>> {
    let mut m = ComfortMeter::with_window(h, tau_s)?;
    Ok(signal.iter().filter_map(|&a| m.push(a)).collect())
}

/// MTVV: the maximum of the 1 s running RMS, m/s²; an error when the record
/// is shorter than the window.
pub fn mtvv(signal: &[f64], h: f64) -> Result<f64> {
    let m = measure(signal, h)?;
    m.mtvv_m_s2.ok_or(ModelError::OutOfRange {
        name: "record duration (s)",
        value: m.duration_s,
        range: "at least the 1 s window",
    })
}

/// Crest factor max |a| / RMS, –; an error for an empty or zero signal.
pub fn crest_factor(signal: &[f64]) -> Result<f64> {
    let r = rms(signal)?;
    if r > 0.0 {
        Ok(signal.iter().fold(0.0f64, |m, a| m.max(a.abs())) / r)
    } else {
        Err(ModelError::OutOfRange {
            name: "RMS",
            value: r,
            range: "positive for a crest factor",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sine(amp: f64, f: f64, h: f64, duration: f64) -> Vec<f64> {
        let n = (duration / h).round() as usize;
        (0..n)
            .map(|k| amp * (2.0 * PI * f * k as f64 * h).sin())
            .collect()
    }

    #[test]
    fn vdv_of_a_sine_is_the_closed_form() {
        // ∫₀ᵀ A⁴ sin⁴ = 3A⁴T/8 over whole periods: VDV = A (3T/8)^¼.
        for (amp, f, h, t) in [(1.3, 5.0, 1e-3, 20.0), (0.4, 2.5, 5e-4, 8.0)] {
            let x = sine(amp, f, h, t);
            let want = amp * (3.0 * t / 8.0).powf(0.25);
            let got = vdv(&x, h).expect("valid step");
            assert!((got / want - 1.0).abs() < 1e-12, "{got} vs {want}");
            assert_eq!(measure(&x, h).expect("samples").vdv_m_s1_75, got);
        }
    }

    #[test]
    fn mtvv_of_a_steady_sine_is_its_rms() {
        // Whole periods in the window: every running value is A/√2.
        let x = sine(2.0, 5.0, 1e-3, 10.0);
        let m = measure(&x, 1e-3).expect("samples");
        let want = 2.0 / 2f64.sqrt();
        assert!((m.rms_m_s2 / want - 1.0).abs() < 1e-12);
        assert!((m.mtvv_m_s2.expect("10 s") / want - 1.0).abs() < 1e-12);
        // Not whole periods: the window's mean of sin² is
        // 1/2 − [sin 2ωt₀ − sin 2ω(t₀ − τ)]/(4ωτ), at most
        // (1/2)(1 + |sin ωτ|/(ωτ)) with ω = 2πf: 2.86 % above at 5.3 Hz.
        let f = 5.3;
        let x = sine(2.0, f, 1e-3, 10.0);
        let got = mtvv(&x, 1e-3).expect("10 s");
        let wt = 2.0 * PI * f * MTVV_WINDOW_S;
        let leak = (wt.sin() / wt).abs();
        assert!(((got / want).powi(2) - 1.0 - leak).abs() < 1e-4, "{got}");
        let running = running_rms(&x, 1e-3, 1.0).expect("valid");
        assert_eq!(running.len(), x.len() - 1000 + 1);
    }

    #[test]
    fn a_burst_raises_mtvv_above_the_rms() {
        // 0.2 s at 10 m/s² amplitude in 20 s at 0.1 m/s²: a shock.
        let h = 1e-3;
        let mut x = sine(0.1, 4.0, h, 20.0);
        for v in &mut x[5000..5200] {
            *v *= 100.0;
        }
        let m = measure(&x, h).expect("samples");
        assert!(m.mtvv_ratio().expect("positive") > 3.0);
        assert!(m.crest_factor.expect("positive") > CREST_FACTOR_LIMIT);
        assert!(!m.basic_method_suffices());
    }

    #[test]
    fn crest_factor_of_a_sine_is_root_two() {
        // 5 Hz at 1 ms: the samples include the peaks.
        let x = sine(0.7, 5.0, 1e-3, 4.0);
        let c = crest_factor(&x).expect("nonzero");
        assert!((c - 2f64.sqrt()).abs() < 1e-12, "{c}");
        let m = measure(&x, 1e-3).expect("samples");
        assert_eq!(m.crest_factor, Some(c));
        assert!(m.basic_method_suffices());
    }

    #[test]
    fn the_window_follows_the_step() {
        let m = ComfortMeter::new(1e-4).expect("valid");
        assert_eq!(m.window_samples(), 10_000);
        let m = ComfortMeter::new(3e-4).expect("valid");
        assert_eq!(m.window_samples(), 3333);
    }

    #[test]
    fn the_running_sum_does_not_drift() {
        // A large burst, then quiet: the running value returns to the quiet
        // level exactly (the re-added window), not to rounding noise.
        let h = 1e-3;
        let mut x = vec![1e-3; 5000];
        for v in &mut x[..1000] {
            *v = 1e4;
        }
        let r = running_rms(&x, h, 1.0).expect("valid");
        let last = r.last().copied().unwrap_or(f64::NAN);
        assert!((last / 1e-3 - 1.0).abs() < 1e-9, "{last}");
    }

    #[test]
    fn short_or_empty_records() {
        let h = 1e-3;
        let x = sine(1.0, 5.0, h, 0.5);
        assert_eq!(measure(&x, h).expect("samples").mtvv_m_s2, None);
        assert!(mtvv(&x, h).is_err());
        assert!(measure(&[], h).is_err());
        assert!(rms(&[]).is_err());
        assert!(crest_factor(&[0.0, 0.0]).is_err());
        assert!(vdv(&x, 0.0).is_err());
        assert!(ComfortMeter::with_window(1.0, 0.1).is_err());
        let zero = measure(&[0.0; 10], h).expect("samples");
        assert_eq!(zero.crest_factor, None);
        assert!(zero.basic_method_suffices());
    }
}
