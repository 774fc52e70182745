//! Measured road profiles: elevation against distance, resampled to an
//! integrator's step at a speed, and their spectrum against the ISO 8608
//! classes.
//!
//! The profile is interpolated by a natural cubic spline through the
//! measured points, so that elevation, slope and curvature exist between
//! them: at speed v the road's displacement is z(v t), its velocity
//! v·z'(v t) and its acceleration v²·z''(v t). The record's first
//! `warmup_s` seconds warm the model up; the rest is measured (not
//! periodic: nothing is wrapped).

use super::road::RoadSamples;
use super::welch::{Window, welch_with};
use crate::error::{ModelError, Result, positive};
use crate::road::{N0, RoadClass};

/// The fewest Welch bins an octave of a measured profile's spectrum must
/// hold to be reported and fitted.
pub const MIN_OCTAVE_BINS: usize = 8;

/// The fewest points a measured profile may have.
pub const MIN_POINTS: usize = 8;

/// A measured road profile: distance (m, strictly increasing) and
/// elevation (m), with its natural cubic spline.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredProfile {
    x: Vec<f64>,
    z: Vec<f64>,
    /// The spline's second derivatives at the points, 1/m.
    m: Vec<f64>,
}

/// Why a measured profile cannot be used: the point (0-based) and the reason.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileProblem {
    /// Index of the offending point, if one is to blame.
    pub point: Option<usize>,
    /// What is wrong.
    pub reason: String,
}

impl MeasuredProfile {
    /// Checks the points (at least [`MIN_POINTS`], finite, distance strictly
    /// increasing) and builds the spline.
    pub fn new(
        distance_m: Vec<f64>,
        elevation_m: Vec<f64>,
    ) -> std::result::Result<Self, ProfileProblem> {
        let n = distance_m.len();
        if n != elevation_m.len() {
            return Err(ProfileProblem {
                point: None,
                reason: format!("{n} distances but {} elevations", elevation_m.len()),
            });
        }
        if n < MIN_POINTS {
            return Err(ProfileProblem {
                point: None,
                reason: format!("has {n} points; at least {MIN_POINTS} are needed"),
            });
        }
        for i in 0..n {
            if !distance_m[i].is_finite() || !elevation_m[i].is_finite() {
                return Err(ProfileProblem {
                    point: Some(i),
                    reason: format!(
                        "distance {} m, elevation {} m: both must be finite numbers",
                        distance_m[i], elevation_m[i]
                    ),
                });
            }
            if i > 0 && distance_m[i] <= distance_m[i - 1] {
                return Err(ProfileProblem {
                    point: Some(i),
                    reason: format!(
                        "distance {} m does not increase (the point before is at {} m)",
                        distance_m[i],
                        distance_m[i - 1]
                    ),
                });
            }
        }
        let m = natural_spline(&distance_m, &elevation_m);
        Ok(Self {
            x: distance_m,
            z: elevation_m,
            m,
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// Never true (at least [`MIN_POINTS`] points).
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// Length from the first point to the last, m.
    pub fn length(&self) -> f64 {
        self.x[self.x.len() - 1] - self.x[0]
    }
    /// Mean spacing of the points, m.
    pub fn spacing(&self) -> f64 {
        self.length() / (self.x.len() - 1) as f64
    }
    /// The points: distance and elevation, m.
    pub fn points(&self) -> (&[f64], &[f64]) {
        (&self.x, &self.z)
    }

    /// Elevation, slope and curvature at distance `s` from the first point
    /// (m, within the record).
    pub fn at(&self, s: f64) -> (f64, f64, f64) {
        let x = self.x[0] + s;
        let n = self.x.len();
        // The interval [x_i, x_{i+1}] holding x.
        let i = match self.x.partition_point(|&p| p <= x) {
            0 => 0,
            k => (k - 1).min(n - 2),
        };
        let h = self.x[i + 1] - self.x[i];
        let (a, b) = ((self.x[i + 1] - x) / h, (x - self.x[i]) / h);
        let (mi, mj) = (self.m[i], self.m[i + 1]);
        let z = a * self.z[i]
            + b * self.z[i + 1]
            + ((a * a * a - a) * mi + (b * b * b - b) * mj) * h * h / 6.0;
        let dz = (self.z[i + 1] - self.z[i]) / h - (3.0 * a * a - 1.0) / 6.0 * h * mi
            + (3.0 * b * b - 1.0) / 6.0 * h * mj;
        let ddz = a * mi + b * mj;
        (z, dz, ddz)
    }

    /// The samples of the warm-up and of the measured window (after which
    /// one more sample ends it) when driven at `speed_ms` (m/s), sampled
    /// every `h` s: an error unless the record covers `warmup_s` and at
    /// least 1 s measured. Both counts are even, so that an integrator that
    /// reads two samples a step (RK4 at dt = 2h) takes whole steps, none
    /// reading past the record: the warm-up is `warmup_s` rounded to whole
    /// steps, the window the whole steps the rest of the record holds (the
    /// part of a step left at its end is not driven).
    pub fn window(&self, speed_ms: f64, h: f64, warmup_s: f64) -> Result<(usize, usize)> {
        positive("speed", speed_ms)?;
        positive("sample spacing", h)?;
        crate::error::non_negative("warmup_s", warmup_s)?;
        let total = self.length() / speed_ms;
        let w = 2 * (warmup_s / (2.0 * h)).round() as usize;
        let m = 2 * ((total - w as f64 * h) / (2.0 * h)).floor().max(0.0) as usize;
        if (m as f64) * h < 1.0 {
            return Err(ModelError::ProfileTooShort {
                length_m: self.length(),
                duration_s: total,
                speed_kmh: speed_ms * 3.6,
                warmup_s,
            });
        }
        Ok((w, m))
    }

    /// The time measured (s) when driven at `speed_ms` (m/s) and sampled
    /// every `h` s after `warmup_s` s: the window of [`MeasuredProfile::window`].
    pub fn measured_s(&self, speed_ms: f64, h: f64, warmup_s: f64) -> Result<f64> {
        let (_, m) = self.window(speed_ms, h, warmup_s)?;
        Ok(m as f64 * h)
    }

    /// The road driven at `speed_ms` (m/s), sampled every `h` s: the first
    /// `warmup_s` s warm the model up, the rest (at least 1 s) is measured
    /// ([`MeasuredProfile::window`]).
    pub fn samples(&self, speed_ms: f64, h: f64, warmup_s: f64) -> Result<RoadSamples> {
        let (w, m) = self.window(speed_ms, h, warmup_s)?;
        let sample = |k: usize| {
            let (z, dz, ddz) = self.at(speed_ms * h * k as f64);
            (z, speed_ms * dz, speed_ms * speed_ms * ddz)
        };
        let part = |range: std::ops::Range<usize>| {
            let (mut z, mut v, mut a) = (Vec::new(), Vec::new(), Vec::new());
            for k in range {
                let (zk, vk, ak) = sample(k);
                z.push(zk);
                v.push(vk);
                a.push(ak);
            }
            (z, v, a)
        };
        Ok(RoadSamples::from_parts(h, part(w..w + m + 1), part(0..w)))
    }

    /// The displacement PSD in spatial frequency (one-sided, m³ = m²/(cycle/m))
    /// by Welch's method (Hann, 8 half-overlapping segments) on the spline
    /// resampled at the mean spacing: (spatial frequencies cycles/m, PSD).
    pub fn spatial_psd(&self) -> (Vec<f64>, Vec<f64>) {
        let dx = self.spacing();
        let n = self.x.len();
        let z: Vec<f64> = (0..n).map(|k| self.at(dx * k as f64).0).collect();
        welch_with(&z, 1.0 / dx, (n / 4).max(8), Window::Hann)
    }

    /// The profile's spectrum per octave against the ISO 8608 classes, and
    /// its least-squares fit Gd(n) = Gd(n0)(n/n0)^(−w) over the octaves held:
    /// one point per octave (its centre and mean PSD), not one per Welch
    /// bin, so that a record made of discrete lines, whose bins between the
    /// lines hold only the window's leakage, is fitted by the power each
    /// octave holds (the mean over an octave of a w = 2 spectrum is its
    /// value at the centre).
    pub fn iso_classes(&self) -> IsoFit {
        let (f, p) = self.spatial_psd();
        // Octaves centred on n0·2^k, from the third Welch bin to half the
        // Nyquist frequency (where the resampling is faithful), holding at
        // least MIN_OCTAVE_BINS bins (fewer, and the window's leakage from
        // the octave below, four times as strong on a w = 2 road, moves the
        // mean by tens of per cent).
        let lowest = f.get(2).copied().unwrap_or(f64::INFINITY);
        let highest = 0.25 / self.spacing();
        let mut octaves = Vec::new();
        for k in -10..=10 {
            let centre = N0 * 2f64.powi(k);
            let (lo, hi) = (centre / 2f64.sqrt(), centre * 2f64.sqrt());
            if lo < lowest || hi > highest {
                continue;
            }
            let band: Vec<(f64, f64)> = f
                .iter()
                .zip(&p)
                .filter(|(n, _)| **n >= lo && **n < hi)
                .map(|(n, g)| (*n, *g))
                .collect();
            if band.len() < MIN_OCTAVE_BINS {
                continue;
            }
            let psd = band.iter().map(|b| b.1).sum::<f64>() / band.len() as f64;
            // The class's Gd(n0) a standard (w = 2) road would need here.
            let gd_n0 =
                band.iter().map(|(n, g)| g * (n / N0).powi(2)).sum::<f64>() / band.len() as f64;
            octaves.push(Octave {
                centre_cycles_per_m: centre,
                psd_m3: psd,
                bins: band.len(),
                gd_n0_m3: gd_n0,
                class: class_of(gd_n0),
            });
        }
        // Fit log G = log Gd(n0) − w log(n/n0) over the octaves' points.
        let pts: Vec<(f64, f64)> = octaves
            .iter()
            .filter(|o| o.psd_m3 > 0.0)
            .map(|o| ((o.centre_cycles_per_m / N0).log10(), o.psd_m3.log10()))
            .collect();
        let fit = (pts.len() >= 2).then(|| {
            let k = pts.len() as f64;
            let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
            let (mx, my) = (sx / k, sy / k);
            let sxx: f64 = pts.iter().map(|(x, _)| (x - mx).powi(2)).sum();
            let sxy: f64 = pts.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
            let slope = sxy / sxx;
            let gd_n0 = 10f64.powf(my - slope * mx);
            Fit {
                gd_n0_m3: gd_n0,
                waviness: -slope,
                class: class_of(gd_n0),
            }
        });
        IsoFit { octaves, fit }
    }
}

/// One octave of a measured profile's spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Octave {
    /// Centre spatial frequency n0·2^k, cycles/m.
    pub centre_cycles_per_m: f64,
    /// Mean displacement PSD over the octave, m³.
    pub psd_m3: f64,
    /// Welch bins averaged.
    pub bins: usize,
    /// The Gd(n0) of a standard (w = 2) road with this octave's level, m³.
    pub gd_n0_m3: f64,
    /// The ISO 8608 class that Gd(n0) falls in ("below A", "A" … "H", "above H").
    pub class: &'static str,
}

/// A least-squares fit of the ISO 8608 form to a measured spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// Gd(n0), m³.
    pub gd_n0_m3: f64,
    /// Waviness w (–).
    pub waviness: f64,
    /// The class Gd(n0) falls in.
    pub class: &'static str,
}

/// A measured profile against ISO 8608: per octave, and fitted.
#[derive(Debug, Clone, PartialEq)]
pub struct IsoFit {
    /// The octaves the record resolves.
    pub octaves: Vec<Octave>,
    /// The fit over them (none with fewer than two octaves).
    pub fit: Option<Fit>,
}

/// The class whose range holds Gd(n0): class k spans a factor 2 either
/// side of its geometric mean 16e-6·4^k m³.
pub fn class_of(gd_n0: f64) -> &'static str {
    let k = ((gd_n0 / 8e-6).ln() / 4f64.ln()).floor();
    if k.is_nan() || k < 0.0 {
        "below A"
    } else if k > 7.0 {
        "above H"
    } else {
        RoadClass::ALL[k as usize].letter()
    }
}

/// Second derivatives of the natural cubic spline through (x, y).
fn natural_spline(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut m = vec![0.0; n];
    // Tridiagonal system for m_1..m_{n-2} (m_0 = m_{n-1} = 0), Thomas algorithm.
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    for i in 1..n - 1 {
        let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
        let a = h0 / 6.0;
        let b = (h0 + h1) / 3.0;
        let cc = h1 / 6.0;
        let r = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
        let denom = b - a * c[i - 1];
        c[i] = cc / denom;
        d[i] = (r - a * d[i - 1]) / denom;
    }
    for i in (1..n - 1).rev() {
        m[i] = d[i] - c[i] * m[i + 1];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spline_is_exact_on_a_cubic_less_its_ends_and_on_lines() {
        let x: Vec<f64> = (0..20)
            .map(|i| i as f64 * 0.5 + 0.01 * (i * i) as f64)
            .collect();
        let line: Vec<f64> = x.iter().map(|x| 0.3 - 0.02 * x).collect();
        let p = MeasuredProfile::new(x.clone(), line).unwrap();
        for s in [0.0, 0.77, 3.3, p.length()] {
            let (z, dz, ddz) = p.at(s);
            assert!((z - (0.3 - 0.02 * (x[0] + s))).abs() < 1e-15);
            assert!((dz + 0.02).abs() < 1e-15 && ddz.abs() < 1e-15);
        }
        // Through every point exactly.
        let wavy: Vec<f64> = x.iter().map(|x| (1.3 * x).sin()).collect();
        let p = MeasuredProfile::new(x.clone(), wavy.clone()).unwrap();
        for (xi, zi) in x.iter().zip(&wavy) {
            assert!((p.at(xi - x[0]).0 - zi).abs() < 1e-15);
        }
    }

    #[test]
    fn bad_profiles_name_the_point() {
        let x: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let z = vec![0.0; 10];
        let mut back = x.clone();
        back[4] = 2.5;
        assert_eq!(
            MeasuredProfile::new(back, z.clone()).unwrap_err().point,
            Some(4)
        );
        let mut nan = z.clone();
        nan[7] = f64::NAN;
        assert_eq!(
            MeasuredProfile::new(x.clone(), nan).unwrap_err().point,
            Some(7)
        );
        assert!(MeasuredProfile::new(x[..5].to_vec(), z[..5].to_vec()).is_err());
        let p = MeasuredProfile::new(x, z).unwrap();
        // 9 m at 36 km/h is 0.9 s: too short for any warm-up and 1 s measured.
        assert!(p.samples(10.0, 5e-5, 0.0).is_err());
    }

    /// A class-D record made of `per_octave` lines in each octave from
    /// n0/8 to 6.4 cycles/m, each octave holding the class's power
    /// (Gd(n0)·n0²·(√2 − 1/√2)/centre), 1200 m at `spacing` m.
    fn lines(per_octave: usize, spacing: f64) -> MeasuredProfile {
        let n = (1200.0 / spacing) as usize;
        let x: Vec<f64> = (0..=n).map(|k| k as f64 * spacing).collect();
        let mut lines = Vec::new();
        for k in -3..=6 {
            let centre = N0 * 2f64.powi(k);
            let power = 1024e-6 * N0 * N0 * (2f64.sqrt() - 0.5f64.sqrt()) / centre;
            for j in 0..per_octave {
                let u = (j as f64 + 0.5) / per_octave as f64 - 0.5;
                let phase =
                    2.0 * std::f64::consts::PI * ((k * 7 + j as i32 * 3) as f64 * 0.137).fract();
                lines.push((
                    centre * 2f64.powf(0.9 * u),
                    (2.0 * power / per_octave as f64).sqrt(),
                    phase,
                ));
            }
        }
        let z = x
            .iter()
            .map(|x| {
                lines
                    .iter()
                    .map(|(n, a, p)| a * (2.0 * std::f64::consts::PI * n * x + p).cos())
                    .sum()
            })
            .collect();
        MeasuredProfile::new(x, z).unwrap()
    }

    #[test]
    fn a_line_spectrum_of_class_d_is_fitted_as_class_d() {
        // Three lines an octave: most Welch bins hold only the window's
        // leakage between them, so a fit over bins found w = 4.8, class F;
        // over the octaves' power it finds the standard's w = 2, class D.
        let iso = lines(3, 0.02).iso_classes();
        assert!(iso.octaves.len() >= 8, "{:?}", iso.octaves);
        for o in &iso.octaves {
            assert_eq!(o.class, "D", "{o:?}");
        }
        let fit = iso.fit.unwrap();
        assert_eq!(fit.class, "D", "{fit:?}");
        assert!((fit.waviness - 2.0).abs() < 0.1, "{fit:?}");
        assert!((fit.gd_n0_m3 / 1024e-6 - 1.0).abs() < 0.2, "{fit:?}");
    }

    #[test]
    fn broadband_noise_of_class_d_is_fitted_as_class_d() {
        // Forty lines an octave, spread as a broadband record's.
        let iso = lines(40, 0.02).iso_classes();
        let fit = iso.fit.unwrap();
        assert_eq!(fit.class, "D", "{fit:?}");
        assert!((fit.waviness - 2.0).abs() < 0.1, "{fit:?}");
        assert!((fit.gd_n0_m3 / 1024e-6 - 1.0).abs() < 0.2, "{fit:?}");
    }

    #[test]
    fn windows_are_whole_steps() {
        let x: Vec<f64> = (0..=1000).map(|i| i as f64).collect();
        let p = MeasuredProfile::new(x, vec![0.0; 1001]).unwrap();
        // 1000 m at 20 m/s is 50 s: 10 s of warm-up and 40 s of window;
        // at 19.99999 m/s 50.0000025 s, the window still 40 s (800000
        // samples of 5e-5 s, not 800000.05 rounded either way).
        for v in [20.0, 19.99999, 19.9999, 20.00001] {
            let (w, m) = p.window(v, 5e-5, 10.0).unwrap();
            assert_eq!(w, 200_000);
            assert_eq!(m % 2, 0, "{v}");
            assert!(((w + m) as f64) * 5e-5 <= 1000.0 / v + 1e-9, "{v}");
            assert!(((w + m + 2) as f64) * 5e-5 > 1000.0 / v, "{v}");
        }
    }

    #[test]
    fn classes_by_their_ranges() {
        assert_eq!(class_of(16e-6), "A");
        assert_eq!(class_of(1024e-6), "D");
        assert_eq!(class_of(2047e-6), "D");
        assert_eq!(class_of(2049e-6), "E");
        assert_eq!(class_of(1e-6), "below A");
        assert_eq!(class_of(1.0), "above H");
    }
}
