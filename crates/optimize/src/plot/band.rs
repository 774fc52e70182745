//! Spectra thinned for drawing on a log axis.

/// A spectrum averaged over bands `1/per_octave` octave wide, for drawing
/// on a log axis: each band's estimate is the mean of the bins in it (so
/// the power in a band is kept), at the mean of their frequencies; where a
/// band holds one bin or none the bins are kept as they are. Averaging n
/// bins divides the estimate's variance by n, so the spectrum reads at
/// high frequencies where a band holds many bins.
pub fn band_average(f: &[f64], p: &[f64], per_octave: f64) -> Vec<(f64, f64)> {
    let ratio = 2f64.powf(1.0 / per_octave);
    let mut out = Vec::new();
    let mut i = 0;
    while i < f.len().min(p.len()) {
        let end = f[i] * ratio;
        let mut j = i + 1;
        while j < f.len().min(p.len()) && f[j] < end {
            j += 1;
        }
        let n = (j - i) as f64;
        let mean = |v: &[f64]| v.iter().sum::<f64>() / n;
        out.push((mean(&f[i..j]), mean(&p[i..j])));
        i = j;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_average_keeps_single_bins_and_averages_many() {
        let f: Vec<f64> = (1..=1000).map(|i| 0.1 * i as f64).collect();
        let p: Vec<f64> = (0..1000)
            .map(|i| if i % 2 == 0 { 1.0 } else { 3.0 })
            .collect();
        let b = band_average(&f, &p, 12.0);
        // Below about 1.7 Hz a twelfth octave holds at most one 0.1 Hz bin.
        assert_eq!(b[0], (0.1, 1.0));
        assert_eq!(b[1], (0.2, 3.0));
        // Higher, a band holds many: the mean, 2 within the alternation's
        // half-step.
        let last = b.last().unwrap();
        assert!(last.0 > 95.0 && (last.1 - 2.0).abs() < 0.1, "{last:?}");
        assert!(b.len() < 150, "{} bands", b.len());
    }
}
