//! ISO 2631-1:1997 Annex C, the likely reactions to a weighted acceleration
//! a_w (m/s²) in public transport, in the standard's words:
//!
//! | a_w, m/s² | reaction |
//! |---|---|
//! | less than 0.315 | not uncomfortable |
//! | 0.315 to 0.63 | a little uncomfortable |
//! | 0.5 to 1 | fairly uncomfortable |
//! | 0.8 to 1.6 | uncomfortable |
//! | 1.25 to 2.5 | very uncomfortable |
//! | greater than 2 | extremely uncomfortable |
//!
//! The bands overlap (0.5–0.63, 0.8–1, 1.25–1.6, 2–2.5), never three at once.
//! Edges: "less than 0.315" excludes 0.315 and "greater than 2" excludes 2;
//! the ranges between are closed (0.63 is both a little and fairly
//! uncomfortable).

use crate::error::{Result, non_negative};
use std::fmt;

/// One Annex C band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ComfortBand {
    /// a_w < 0.315 m/s².
    NotUncomfortable,
    /// 0.315 ≤ a_w ≤ 0.63 m/s².
    ALittleUncomfortable,
    /// 0.5 ≤ a_w ≤ 1 m/s².
    FairlyUncomfortable,
    /// 0.8 ≤ a_w ≤ 1.6 m/s².
    Uncomfortable,
    /// 1.25 ≤ a_w ≤ 2.5 m/s².
    VeryUncomfortable,
    /// a_w > 2 m/s².
    ExtremelyUncomfortable,
}

impl ComfortBand {
    /// Every band, mildest first.
    pub const ALL: [Self; 6] = [
        Self::NotUncomfortable,
        Self::ALittleUncomfortable,
        Self::FairlyUncomfortable,
        Self::Uncomfortable,
        Self::VeryUncomfortable,
        Self::ExtremelyUncomfortable,
    ];

    /// The standard's words.
    pub fn words(self) -> &'static str {
        match self {
            Self::NotUncomfortable => "not uncomfortable",
            Self::ALittleUncomfortable => "a little uncomfortable",
            Self::FairlyUncomfortable => "fairly uncomfortable",
            Self::Uncomfortable => "uncomfortable",
            Self::VeryUncomfortable => "very uncomfortable",
            Self::ExtremelyUncomfortable => "extremely uncomfortable",
        }
    }

    /// The band's edges, m/s² (lower, upper; `f64::INFINITY` for the last):
    /// what a figure of a front in a_w draws.
    pub fn edges_m_s2(self) -> (f64, f64) {
        match self {
            Self::NotUncomfortable => (0.0, 0.315),
            Self::ALittleUncomfortable => (0.315, 0.63),
            Self::FairlyUncomfortable => (0.5, 1.0),
            Self::Uncomfortable => (0.8, 1.6),
            Self::VeryUncomfortable => (1.25, 2.5),
            Self::ExtremelyUncomfortable => (2.0, f64::INFINITY),
        }
    }

    /// True when `a_w` (m/s²) lies in the band (edges as in the module docs).
    pub fn contains(self, a_w: f64) -> bool {
        let (lo, hi) = self.edges_m_s2();
        match self {
            Self::NotUncomfortable => a_w >= lo && a_w < hi,
            Self::ExtremelyUncomfortable => a_w > lo,
            _ => a_w >= lo && a_w <= hi,
        }
    }
}

impl fmt::Display for ComfortBand {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.words())
    }
}

/// The band(s) a value falls in: one, or two where the bands overlap.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ComfortReading {
    /// The milder (or only) band.
    pub lower: ComfortBand,
    /// The harsher band, where two overlap.
    pub upper: Option<ComfortBand>,
}

impl ComfortReading {
    /// The words: "fairly uncomfortable", or "a little uncomfortable to
    /// fairly uncomfortable" in an overlap.
    pub fn words(&self) -> String {
        match self.upper {
            None => self.lower.words().to_owned(),
            Some(u) => format!("{} to {}", self.lower.words(), u.words()),
        }
    }

    /// The bands, mildest first.
    pub fn bands(&self) -> impl Iterator<Item = ComfortBand> {
        std::iter::once(self.lower).chain(self.upper)
    }
}

impl fmt::Display for ComfortReading {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.words())
    }
}

/// The Annex C reading of `a_w_m_s2`, a weighted RMS acceleration, m/s²; it
/// must be finite and non-negative.
pub fn comfort_reading(a_w_m_s2: f64) -> Result<ComfortReading> {
    let a = non_negative("a_w_m_s2", a_w_m_s2)?;
    let mut hits = ComfortBand::ALL.into_iter().filter(|b| b.contains(a));
    // The bands cover [0, ∞): every value is in at least one.
    let lower = hits.next().unwrap_or(ComfortBand::ExtremelyUncomfortable);
    Ok(ComfortReading {
        lower,
        upper: hits.next(),
    })
}

#[cfg(test)]
mod tests {
    use super::ComfortBand::*;
    use super::*;

    fn read(a: f64) -> (ComfortBand, Option<ComfortBand>) {
        let r = comfort_reading(a).expect("valid");
        (r.lower, r.upper)
    }

    #[test]
    fn values_at_and_around_every_edge() {
        let cases = [
            (0.0, (NotUncomfortable, None)),
            (0.3149, (NotUncomfortable, None)),
            (0.315, (ALittleUncomfortable, None)),
            (0.4999, (ALittleUncomfortable, None)),
            (0.5, (ALittleUncomfortable, Some(FairlyUncomfortable))),
            (0.63, (ALittleUncomfortable, Some(FairlyUncomfortable))),
            (0.6301, (FairlyUncomfortable, None)),
            (0.7999, (FairlyUncomfortable, None)),
            (0.8, (FairlyUncomfortable, Some(Uncomfortable))),
            (1.0, (FairlyUncomfortable, Some(Uncomfortable))),
            (1.0001, (Uncomfortable, None)),
            (1.25, (Uncomfortable, Some(VeryUncomfortable))),
            (1.6, (Uncomfortable, Some(VeryUncomfortable))),
            (1.6001, (VeryUncomfortable, None)),
            (2.0, (VeryUncomfortable, None)),
            (2.0001, (VeryUncomfortable, Some(ExtremelyUncomfortable))),
            (2.5, (VeryUncomfortable, Some(ExtremelyUncomfortable))),
            (2.5001, (ExtremelyUncomfortable, None)),
            (40.0, (ExtremelyUncomfortable, None)),
        ];
        for (a, want) in cases {
            assert_eq!(read(a), want, "{a} m/s²");
        }
    }

    #[test]
    fn never_three_bands_and_no_gap() {
        for i in 0..=30_000 {
            let a = i as f64 * 1e-4;
            let n = ComfortBand::ALL.iter().filter(|b| b.contains(a)).count();
            assert!((1..=2).contains(&n), "{a}: {n} bands");
        }
    }

    #[test]
    fn words() {
        assert_eq!(
            comfort_reading(0.55).expect("valid").to_string(),
            "a little uncomfortable to fairly uncomfortable"
        );
        assert_eq!(
            comfort_reading(0.1).expect("valid").words(),
            "not uncomfortable"
        );
        assert_eq!(Uncomfortable.to_string(), "uncomfortable");
        let r = comfort_reading(1.3).expect("valid");
        assert_eq!(
            r.bands().collect::<Vec<_>>(),
            [Uncomfortable, VeryUncomfortable]
        );
    }

    #[test]
    fn invalid_values_are_refused() {
        for a in [-0.1, f64::NAN, f64::INFINITY] {
            assert!(comfort_reading(a).is_err(), "{a}");
        }
    }
}
