//! The conventions a result depends on, as stored in every result, and the
//! study's content hash.

use serde::Serialize;
use suspension::{ClassValue, FrequencyModel, Road, Vehicle};

/// The frequency grid of a result.
#[derive(Debug, Clone, Serialize)]
pub struct GridReport {
    /// Number of points.
    pub points: usize,
    /// Lowest frequency, Hz.
    pub f_min_hz: f64,
    /// Highest frequency, Hz.
    pub f_max_hz: f64,
    /// "trapezoid".
    pub quadrature: &'static str,
}

/// The road of a result.
#[derive(Debug, Clone, Serialize)]
pub struct RoadReport {
    /// ISO 8608 class letter.
    pub class: &'static str,
    /// Speed, m/s.
    pub speed_ms: f64,
    /// Gq(n0), m³.
    pub gq_n0_m3: f64,
    /// "geometric_mean" or "upper_limit".
    pub class_value: &'static str,
    /// ISO 8608 waviness w below and above n0 (equal for one slope; 2: white).
    pub waviness: [f64; 2],
    /// One-sided road-velocity PSD Gv, (m/s)²/Hz (its level at f = n0·v when
    /// the spectrum is not white).
    pub velocity_psd: f64,
    /// How Gv is defined.
    pub velocity_psd_convention: &'static str,
}

impl RoadReport {
    /// Of a road.
    pub fn of(road: &Road) -> Self {
        Self {
            class: road.class().letter(),
            speed_ms: road.speed(),
            gq_n0_m3: road.gq_n0(),
            class_value: match road.class_value() {
                ClassValue::GeometricMean => "geometric_mean",
                ClassValue::UpperLimit => "upper_limit",
            },
            waviness: [road.waviness().0, road.waviness().1],
            velocity_psd: road.velocity_psd(),
            velocity_psd_convention: if road.is_white() {
                "one-sided, white: Gv = 4 pi^2 Gq(n0) n0^2 v, (m/s)^2/Hz"
            } else {
                "one-sided: Gv(f) = velocity_psd (f/(n0 v))^(2-w), w = waviness[0] below f = n0 v, waviness[1] above, (m/s)^2/Hz"
            },
        }
    }
}

/// The blend's reference peak M.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PeakReport {
    /// M, s (velocity reading) or – (displacement reading).
    pub amplitude: f64,
    /// Where the peak is, Hz.
    pub frequency_hz: f64,
}

/// The vehicle of a result, SI.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct VehicleReport {
    /// Sprung mass, kg.
    pub ms: f64,
    /// Unsprung mass, kg.
    pub mu: f64,
    /// Suspension stiffness, N/m.
    pub ks: f64,
    /// Tyre stiffness, N/m.
    pub ku: f64,
    /// Tyre damping, N·s/m.
    pub cu: f64,
    /// Gravitational acceleration, m/s².
    pub g: f64,
}

impl VehicleReport {
    /// Of a vehicle.
    pub fn of(v: &Vehicle) -> Self {
        Self {
            ms: v.ms(),
            mu: v.mu(),
            ks: v.ks(),
            ku: v.ku(),
            cu: v.cu(),
            g: v.g(),
        }
    }
}

/// The conventions a frequency-domain result depends on.
#[derive(Debug, Clone, Serialize)]
pub struct Conventions {
    /// The grid (none for time-domain results).
    pub grid: Option<GridReport>,
    /// The road.
    pub road: RoadReport,
    /// The P(H) blend, by name (none for time-domain results).
    pub blend: Option<&'static str>,
    /// The blend's reference peak M.
    pub blend_reference_peak: Option<PeakReport>,
    /// The vehicle.
    pub vehicle: VehicleReport,
    /// "band" or "exact" (searches).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<&'static str>,
    /// "hvrs" or "traditional" (searches).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub configuration: Option<crate::problem::Configuration>,
}

impl Conventions {
    /// Of a frequency-domain model.
    pub fn of(model: &FrequencyModel) -> Self {
        let (lo, hi) = model.grid().band();
        Self {
            grid: Some(GridReport {
                points: model.grid().len(),
                f_min_hz: lo,
                f_max_hz: hi,
                quadrature: "trapezoid",
            }),
            road: RoadReport::of(model.road()),
            blend: Some(model.blend().name()),
            blend_reference_peak: model.peak().map(|p| PeakReport {
                amplitude: p.amplitude,
                frequency_hz: p.frequency_hz,
            }),
            vehicle: VehicleReport::of(model.vehicle()),
            spectrum: None,
            configuration: None,
        }
    }

    /// The vehicle and road only (time-domain results).
    pub fn time_domain(model: &FrequencyModel) -> Self {
        Self {
            grid: None,
            blend: None,
            blend_reference_peak: None,
            ..Self::of(model)
        }
    }
}

/// The model a study's numbers are in, in words: `linear, no blend`, or
/// `the paper's P(H) blend, velocity reading`.
pub fn blend_words(blend: suspension::Blend) -> String {
    match blend {
        suspension::Blend::None => "linear, no blend".into(),
        b => format!("the paper's P(H) blend, {} reading", b.name()),
    }
}

/// ISO 2631-1 Annex C's comfort band of a weighted RMS acceleration a_w
/// (m/s²), in its words: `fairly uncomfortable`, or `a little uncomfortable
/// to fairly uncomfortable` where two bands overlap; none for a value that
/// is not a finite a_w ≥ 0.
pub fn comfort_words(a_w: f64) -> Option<String> {
    suspension::comfort::comfort_reading(a_w)
        .ok()
        .filter(|_| a_w.is_finite())
        .map(|r| r.words())
}

/// The comfort words of a range of a_w (m/s²), lowest to highest: `fairly
/// uncomfortable` when both ends read the same, else `a little
/// uncomfortable … uncomfortable`.
pub fn comfort_range_words(lo: f64, hi: f64) -> Option<String> {
    let (a, b) = (comfort_words(lo)?, comfort_words(hi)?);
    Some(if a == b { a } else { format!("{a} … {b}") })
}

/// The SI unit of every time-domain metric, by name.
pub fn time_units() -> std::collections::BTreeMap<&'static str, &'static str> {
    suspension::TimeMetric::ALL
        .iter()
        .map(|m| (m.name(), m.unit()))
        .collect()
}

/// A stable content hash of the study text (FNV-1a, 64 bit, hex).
pub fn content_hash(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// A unit as a summary shows it: "–" for a dimensionless one (the results'
/// `units` say "1").
pub fn unit_words(unit: &str) -> &str {
    if unit == "1" { "–" } else { unit }
}

/// The unit of a product of metrics (a hypervolume): the units joined by
/// "·", dimensionless factors left out, "–" when nothing is left.
pub fn unit_product<'a>(units: impl IntoIterator<Item = &'a str>) -> String {
    let kept: Vec<&str> = units.into_iter().filter(|u| *u != "1").collect();
    if kept.is_empty() {
        "–".into()
    } else {
        kept.join("·")
    }
}

/// `n` and the noun, singular for one: `1 figure`, `3 figures`.
pub fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// `v` with five significant digits for a terminal table: fixed-point from
/// 1e-3 to below 1e6, scientific outside (`1.2346e-5`), `NaN`/`inf` as such.
pub fn sig5(v: f64) -> String {
    sig(v, 5)
}

/// `v` with `n` (1 to 17) significant digits, as [`sig5`].
pub fn sig(v: f64, n: usize) -> String {
    let n = n.clamp(1, 17) as i32;
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let e = v.abs().log10().floor() as i32;
    // Rounding can carry into the next decade (99999.5 -> 1.0000e5).
    let e = if (v.abs() / 10f64.powi(e)) >= 10.0 - 5.0 * 10f64.powi(-n) {
        e + 1
    } else {
        e
    };
    if (-3..6).contains(&e) {
        format!("{:.*}", (n - 1 - e).max(0) as usize, v)
    } else {
        format!("{v:.*e}", (n - 1) as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::sig5;

    #[test]
    fn five_significant_digits() {
        assert_eq!(sig5(3445.23), "3445.2");
        assert_eq!(sig5(0.406712), "0.40671");
        assert_eq!(sig5(2.0), "2.0000");
        assert_eq!(sig5(123456.7), "123457");
        assert_eq!(sig5(1.23456e-5), "1.2346e-5");
        assert_eq!(sig5(-0.0012345), "-0.0012345");
        assert_eq!(sig5(9.99999), "10.000");
        assert_eq!(sig5(0.0), "0");
        assert_eq!(sig5(f64::NAN), "NaN");
        assert_eq!(sig5(2.5e7), "2.5000e7");
        assert_eq!(super::sig(0.005, 4), "0.005000");
        assert_eq!(super::sig(1000.0, 4), "1000");
        assert_eq!(super::sig(9.9996, 4), "10.00");
    }

    #[test]
    fn units_and_counts_in_words() {
        assert_eq!(super::unit_words("1"), "–");
        assert_eq!(super::unit_words("m/s^2"), "m/s^2");
        assert_eq!(super::unit_product(["W", "m/s^2", "1"]), "W·m/s^2");
        assert_eq!(super::unit_product(["1", "1"]), "–");
        assert_eq!(super::count(1, "figure", "figures"), "1 figure");
        assert_eq!(super::count(0, "figure", "figures"), "0 figures");
    }

    #[test]
    fn comfort_in_the_standards_words() {
        use super::{comfort_range_words, comfort_words};
        assert_eq!(comfort_words(0.2).as_deref(), Some("not uncomfortable"));
        // Overlapping bands are both named.
        assert_eq!(
            comfort_words(0.9).as_deref(),
            Some("fairly uncomfortable to uncomfortable")
        );
        assert_eq!(comfort_words(1.9).as_deref(), Some("very uncomfortable"));
        assert_eq!(comfort_words(f64::NAN), None);
        assert_eq!(comfort_words(-1.0), None);
        assert_eq!(
            comfort_range_words(1.72, 1.97).as_deref(),
            Some("very uncomfortable")
        );
        assert_eq!(
            comfort_range_words(0.3, 0.7).as_deref(),
            Some("not uncomfortable … fairly uncomfortable")
        );
    }
}
