//! ISO 8608 road roughness classes and the road-velocity spectrum.
//!
//! ISO 8608's displacement PSD is Gq(n) = Gq(n0)·(n/n0)^(−w) in spatial
//! frequency n (cycles/m), with the waviness w = 2 of the standard's classes.
//! Driven at speed v, the one-sided road-velocity PSD in temporal frequency f
//! (Hz) is Gv(f) = 4π² Gq(n0) n0² v · (f/(n0 v))^(2−w): white (flat) for
//! w = 2, falling with frequency for w > 2 (more long waves), rising for w < 2.
//!
//! A single slope is a power law in f: speed then multiplies the whole
//! spectrum by v^(w−1) and the class by Gq(n0), so neither moves an optimum.
//! Measured roads often bend at n0 (Dodds & Robson; ISO 8608's annex): a
//! waviness w1 below n0 and w2 above. Then the bend sits at f = n0·v and the
//! speed reshapes the spectrum in the suspension's band.

use crate::error::{ModelError, Result, positive};

/// Reference spatial frequency n0 of ISO 8608, cycles/m.
pub const N0: f64 = 0.1;

/// ISO 8608 road classes A (smoothest) to H.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum RoadClass {
    /// Gq(n0) = 16e-6 m³ (geometric mean).
    A,
    /// 64e-6 m³.
    B,
    /// 256e-6 m³.
    C,
    /// 1024e-6 m³.
    D,
    /// 4096e-6 m³.
    E,
    /// 16384e-6 m³.
    F,
    /// 65536e-6 m³.
    G,
    /// 262144e-6 m³.
    H,
}

/// Which value of a class's Gq(n0) range is used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ClassValue {
    /// The geometric mean of the class range (ISO 8608's nominal value; the paper's).
    #[default]
    GeometricMean,
    /// The class upper limit, twice the geometric mean (used by some tools).
    UpperLimit,
}

impl RoadClass {
    /// All classes, A to H.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// Parses "A".."H" (case-sensitive, as ISO 8608 writes them).
    pub fn from_letter(s: &str) -> Result<Self> {
        Self::ALL
            .iter()
            .copied()
            .find(|c| c.letter() == s)
            .ok_or_else(|| ModelError::UnknownRoadClass { got: s.to_string() })
    }

    /// The class letter.
    pub fn letter(self) -> &'static str {
        ["A", "B", "C", "D", "E", "F", "G", "H"][self as usize]
    }

    /// Displacement PSD Gq(n0) at n0 = 0.1 cycles/m, m³.
    pub fn gq_n0(self, value: ClassValue) -> f64 {
        let mean = 16e-6 * 4f64.powi(self as i32);
        match value {
            ClassValue::GeometricMean => mean,
            ClassValue::UpperLimit => 2.0 * mean,
        }
    }
}

/// ISO 8608's waviness of its classes: Gq ∝ n⁻², a white road-velocity spectrum.
pub const STANDARD_WAVINESS: f64 = 2.0;

/// The waviness a road may have: ISO 8608 measurements lie between about
/// 1.5 and 3.5; outside [`WAVINESS_RANGE`] the model refuses it.
pub const WAVINESS_RANGE: (f64, f64) = (1.0, 4.0);

/// A road of a given class driven at a given speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Road {
    class: RoadClass,
    speed: f64,
    value: ClassValue,
    /// Waviness below and above n0.
    waviness: (f64, f64),
}

impl Road {
    /// A road of `class` at `speed_ms` m/s (> 0), with the class's geometric-mean value.
    pub fn new(class: RoadClass, speed_ms: f64) -> Result<Self> {
        Ok(Self {
            class,
            speed: positive("speed", speed_ms)?,
            value: ClassValue::GeometricMean,
            waviness: (STANDARD_WAVINESS, STANDARD_WAVINESS),
        })
    }

    /// A road at `speed_kmh` km/h.
    pub fn from_kmh(class: RoadClass, speed_kmh: f64) -> Result<Self> {
        positive("speed_kmh", speed_kmh)?;
        Self::new(class, speed_kmh / 3.6)
    }

    /// The paper's road: class D at 60 km/h.
    pub fn paper() -> Self {
        Self {
            class: RoadClass::D,
            speed: 60.0 / 3.6,
            value: ClassValue::GeometricMean,
            waviness: (STANDARD_WAVINESS, STANDARD_WAVINESS),
        }
    }

    /// The same road with waviness `w` (–) at every spatial frequency,
    /// within [`WAVINESS_RANGE`].
    pub fn with_waviness(self, w: f64) -> Result<Self> {
        self.with_two_slopes(w, w)
    }

    /// The same road with waviness `below` for n < n0 and `above` for n ≥ n0
    /// (–), each within [`WAVINESS_RANGE`]; Gq(n0) is the class's in both.
    pub fn with_two_slopes(self, below: f64, above: f64) -> Result<Self> {
        let (lo, hi) = WAVINESS_RANGE;
        for w in [below, above] {
            if !(w.is_finite() && (lo..=hi).contains(&w)) {
                return Err(ModelError::OutOfRange {
                    name: "waviness",
                    value: w,
                    range: "from 1 to 4 (ISO 8608 roads measure about 1.5 to 3.5; 2 is the standard's)",
                });
            }
        }
        Ok(Self {
            waviness: (below, above),
            ..self
        })
    }

    /// The same road with another choice of the class value.
    pub fn with_class_value(self, value: ClassValue) -> Self {
        Self { value, ..self }
    }

    /// The same road at another speed, m/s (> 0).
    pub fn at_speed(self, speed_ms: f64) -> Result<Self> {
        Ok(Self {
            speed: positive("speed", speed_ms)?,
            ..self
        })
    }

    /// The class.
    pub fn class(&self) -> RoadClass {
        self.class
    }
    /// Speed, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }
    /// The class value convention.
    pub fn class_value(&self) -> ClassValue {
        self.value
    }
    /// The waviness of Gq(n) = Gq(n0)·(n/n0)^(−w) below and above n0 (–),
    /// equal for a single-slope road.
    pub fn waviness(&self) -> (f64, f64) {
        self.waviness
    }
    /// True for the standard's w = 2: a white road-velocity spectrum.
    pub fn is_white(&self) -> bool {
        self.waviness == (STANDARD_WAVINESS, STANDARD_WAVINESS)
    }
    /// The waviness at spatial frequency n0·(`ratio`), `ratio` = n/n0.
    fn waviness_at(&self, ratio: f64) -> f64 {
        if ratio < 1.0 {
            self.waviness.0
        } else {
            self.waviness.1
        }
    }

    /// Gq(n0), m³.
    pub fn gq_n0(&self) -> f64 {
        self.class.gq_n0(self.value)
    }

    /// The one-sided road-velocity PSD's level Gv = 4π² Gq(n0) n0² v,
    /// (m/s)²/Hz: the whole (white) spectrum for w = 2, its value at the
    /// temporal frequency n0·v otherwise ([`Road::velocity_psd_at`]).
    pub fn velocity_psd(&self) -> f64 {
        4.0 * std::f64::consts::PI.powi(2) * self.gq_n0() * N0 * N0 * self.speed
    }

    /// The spectrum's shape (f/(n0 v))^(2−w) at `f_hz` (–), w the waviness
    /// at n = f/v: exactly 1 for w = 2.
    pub fn velocity_shape(&self, f_hz: f64) -> f64 {
        if self.is_white() {
            1.0
        } else {
            let ratio = f_hz / (N0 * self.speed);
            ratio.powf(STANDARD_WAVINESS - self.waviness_at(ratio))
        }
    }

    /// One-sided road-velocity PSD at temporal frequency `f_hz` (Hz),
    /// Gv(f) = 4π² Gq(n0) n0² v · (f/(n0 v))^(2−w), (m/s)²/Hz.
    pub fn velocity_psd_at(&self, f_hz: f64) -> f64 {
        self.velocity_psd() * self.velocity_shape(f_hz)
    }

    /// One-sided displacement PSD in time at `f_hz`, Gq(f) = Gq(n0)(f/(v n0))^(−w)/v,
    /// m²/Hz (Gv(f)/(2πf)²).
    pub fn displacement_psd_at(&self, f_hz: f64) -> f64 {
        let ratio = f_hz / (self.speed * N0);
        self.gq_n0() * ratio.powf(-self.waviness_at(ratio)) / self.speed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_d_at_60_kmh() {
        let gv = Road::paper().velocity_psd();
        assert!((gv - 6.7376e-3).abs() < 5e-8, "{gv}");
        assert_eq!(RoadClass::D.gq_n0(ClassValue::GeometricMean), 1024e-6);
        assert_eq!(RoadClass::H.gq_n0(ClassValue::UpperLimit), 2.0 * 262144e-6);
    }

    #[test]
    fn waviness_shapes_the_velocity_spectrum() {
        let white = Road::paper();
        assert_eq!(white.velocity_shape(37.0), 1.0);
        let w = Road::paper().with_waviness(2.5).unwrap();
        // At f = n0·v the level is the white one; a decade up it is 10^(−0.5) of it.
        let f0 = N0 * w.speed();
        assert!((w.velocity_psd_at(f0) / white.velocity_psd() - 1.0).abs() < 1e-15);
        assert!(
            (w.velocity_psd_at(10.0 * f0) / white.velocity_psd() - 10f64.powf(-0.5)).abs() < 1e-15
        );
        // Gv = (2πf)² Gq(f) for every waviness.
        let bent = Road::paper().with_two_slopes(3.0, 1.5).unwrap();
        assert!((bent.velocity_psd_at(0.1 * f0) / white.velocity_psd() - 10.0).abs() < 1e-13);
        assert!(
            (bent.velocity_psd_at(10.0 * f0) / white.velocity_psd() - 10f64.powf(0.5)).abs()
                < 1e-13
        );
        for road in [white, w, bent, Road::paper().with_waviness(1.5).unwrap()] {
            for f in [0.3, 2.0, 11.0, 80.0] {
                let gv = (2.0 * std::f64::consts::PI * f).powi(2) * road.displacement_psd_at(f);
                assert!((gv / road.velocity_psd_at(f) - 1.0).abs() < 1e-13, "{f}");
            }
        }
        assert!(Road::paper().with_waviness(0.5).is_err());
        assert!(Road::paper().with_waviness(f64::NAN).is_err());
    }

    #[test]
    fn letters_round_trip() {
        for c in RoadClass::ALL {
            assert_eq!(RoadClass::from_letter(c.letter()), Ok(c));
        }
        assert!(RoadClass::from_letter("I").is_err());
    }
}
