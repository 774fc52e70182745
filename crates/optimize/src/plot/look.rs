//! What a series shows and how it is drawn: [`Look`] (one Okabe–Ito colour
//! per configuration in every figure) and [`Mark`] (a line or a marker).

use super::layout::MIN_LINE;
use plotters::style::RGBColor;

/// The Okabe–Ito palette (Okabe & Ito 2008), safe for every common colour
/// vision deficiency: black, orange, sky blue, bluish green, yellow, blue,
/// vermillion, reddish purple. Every line and plain marker takes one of them.
pub const OKABE_ITO: [(u8, u8, u8); 8] = [
    (0, 0, 0),
    (230, 159, 0),
    (86, 180, 233),
    (0, 158, 115),
    (240, 228, 66),
    (0, 114, 178),
    (213, 94, 0),
    (204, 121, 167),
];

const fn okabe_ito(i: usize) -> RGBColor {
    let (r, g, b) = OKABE_ITO[i];
    RGBColor(r, g, b)
}

/// What a series shows, which sets its colour in every figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Look {
    /// The traditional car (black).
    Traditional,
    /// The HVRS, linear and unblended: the physical model (blue).
    HvrsLinear,
    /// The HVRS under the paper's P(H) blend (vermillion).
    HvrsBlend,
    /// The HVRS with a nonlinear element (the gas spring and valve, any
    /// other) in the time domain (bluish green).
    HvrsElement,
    /// Front points that hold in every physical model (blue).
    Front,
    /// Front points that fail in a physical model (vermillion).
    FrontFails,
    /// The paper's design (orange).
    Paper,
    /// One scenario of a robust study: sky blue, reddish purple, bluish
    /// green, yellow, orange, in turn.
    Scenario(usize),
    /// A reference drawn with the axes: ISO 2631-1's comfort band edges
    /// (the axes' dark grey, outside the data's palette).
    Reference,
}

impl Look {
    /// Its colour.
    pub(super) fn colour(self) -> RGBColor {
        match self {
            Look::Traditional => okabe_ito(0),
            Look::HvrsLinear | Look::Front => okabe_ito(5),
            Look::HvrsBlend | Look::FrontFails => okabe_ito(6),
            Look::HvrsElement => okabe_ito(3),
            Look::Paper => okabe_ito(1),
            Look::Scenario(i) => okabe_ito([2, 7, 3, 4, 1][i % 5]),
            Look::Reference => RGBColor(60, 60, 60),
        }
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// A solid line of this width (px; at least 2).
    Solid(u32),
    /// A dashed line, 2 px.
    Dashed,
    /// A dotted line, 2 px.
    Dotted,
    /// Filled circles.
    Circle,
    /// Hollow circles.
    Ring,
    /// Filled squares.
    Square,
    /// Filled triangles.
    Triangle,
}

impl Mark {
    /// The line width (px) of a line, none for markers.
    pub(super) fn width(self) -> Option<u32> {
        match self {
            Mark::Solid(w) => Some(w.max(MIN_LINE)),
            Mark::Dashed | Mark::Dotted => Some(MIN_LINE),
            _ => None,
        }
    }
}
