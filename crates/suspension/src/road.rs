//! ISO 8608 road roughness classes and the white road-velocity spectrum.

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

/// A road of a given class driven at a given speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Road {
    class: RoadClass,
    speed: f64,
    value: ClassValue,
}

impl Road {
    /// A road of `class` at `speed_ms` m/s (> 0), with the class's geometric-mean value.
    pub fn new(class: RoadClass, speed_ms: f64) -> Result<Self> {
        Ok(Self {
            class,
            speed: positive("speed", speed_ms)?,
            value: ClassValue::GeometricMean,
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
        }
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

    /// Gq(n0), m³.
    pub fn gq_n0(&self) -> f64 {
        self.class.gq_n0(self.value)
    }

    /// One-sided road-velocity PSD, white in temporal frequency,
    /// Gv = 4π² Gq(n0) n0² v, (m/s)²/Hz.
    pub fn velocity_psd(&self) -> f64 {
        4.0 * std::f64::consts::PI.powi(2) * self.gq_n0() * N0 * N0 * self.speed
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
    fn letters_round_trip() {
        for c in RoadClass::ALL {
            assert_eq!(RoadClass::from_letter(c.letter()), Ok(c));
        }
        assert!(RoadClass::from_letter("I").is_err());
    }
}
