//! Welch's averaged periodogram: one-sided power spectral density.

use realfft::RealFftPlanner;
use std::f64::consts::PI;

/// The window applied to each segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Window {
    /// Hann (periodic form): the usual choice for random signals.
    #[default]
    Hann,
    /// No window: exact for a record holding whole periods of a periodic signal.
    Rectangular,
}

/// One-sided PSD of `x` sampled at `fs` Hz by Welch's method: Hann window,
/// segments of `segment` samples (even), 50 % overlap, mean removed per
/// segment. Returns (frequencies Hz, PSD in unit²/Hz); empty when `x` is
/// shorter than one segment.
pub fn welch(x: &[f64], fs: f64, segment: usize) -> (Vec<f64>, Vec<f64>) {
    welch_with(x, fs, segment, Window::Hann)
}

/// [`welch`] with a choice of window.
pub fn welch_with(x: &[f64], fs: f64, segment: usize, window: Window) -> (Vec<f64>, Vec<f64>) {
    let n = segment - segment % 2;
    if n < 4 || x.len() < n {
        return (Vec::new(), Vec::new());
    }
    let window: Vec<f64> = (0..n)
        .map(|i| match window {
            Window::Hann => 0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos(),
            Window::Rectangular => 1.0,
        })
        .collect();
    let u: f64 = window.iter().map(|w| w * w).sum();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let mut input = fft.make_input_vec();
    let mut output = fft.make_output_vec();
    let mut psd = vec![0.0; n / 2 + 1];
    let step = n / 2;
    let mut segments = 0;
    let mut start = 0;
    while start + n <= x.len() {
        let seg = &x[start..start + n];
        let mean = seg.iter().sum::<f64>() / n as f64;
        for ((slot, v), w) in input.iter_mut().zip(seg).zip(&window) {
            *slot = (v - mean) * w;
        }
        // process() fails only on wrong buffer lengths, which make_*_vec rule out.
        if fft.process(&mut input, &mut output).is_ok() {
            for (p, c) in psd.iter_mut().zip(&output) {
                *p += c.norm_sqr();
            }
            segments += 1;
        }
        start += step;
    }
    let scale = 1.0 / (fs * u * segments.max(1) as f64);
    for (k, p) in psd.iter_mut().enumerate() {
        let one_sided = if k == 0 || k == n / 2 { 1.0 } else { 2.0 };
        *p *= scale * one_sided;
    }
    let freqs = (0..=n / 2).map(|k| k as f64 * fs / n as f64).collect();
    (freqs, psd)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_power_lands_in_its_bin() {
        // A sine of amplitude a has mean square a²/2: the PSD integrates to it.
        let fs = 1000.0;
        let a = 3.0;
        let x: Vec<f64> = (0..100_000)
            .map(|i| a * (2.0 * PI * 50.0 * i as f64 / fs).sin())
            .collect();
        let (f, p) = welch(&x, fs, 1000);
        let df = f[1] - f[0];
        let total: f64 = p.iter().sum::<f64>() * df;
        assert!((total - a * a / 2.0).abs() < 1e-3 * a * a, "{total}");
        let peak = p
            .iter()
            .enumerate()
            .max_by(|x, y| x.1.total_cmp(y.1))
            .map(|(i, _)| f[i]);
        assert_eq!(peak, Some(50.0));
    }
}
