//! What a series shows and how it is drawn: [`Look`] (one Okabe–Ito colour
//! per configuration in every figure) and [`Mark`] (a line or a marker).
//!
//! The colour rule every figure keeps: what a series shows (a
//! configuration, a verdict, a scenario, a design variable) takes an
//! Okabe–Ito colour ([`OKABE_ITO`]); a continuous value shown on a colour
//! bar takes its colour on the bar's sequential scale
//! ([`super::colour_map`], viridis), and only in a figure with a colour
//! bar; a design that breaks a limit, drawn beneath the others, is light
//! grey ([`INFEASIBLE`]); the frame (axes, references drawn with them) is
//! the axes' dark grey. `tests/plots.rs` holds every shipped figure to it.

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

/// The light grey of designs that break a limit (drawn beneath the
/// feasible ones, which take colours).
pub const INFEASIBLE: (u8, u8, u8) = (187, 187, 187);

/// The Okabe–Ito colour of each design variable, in [`crate::problem::VARIABLES`]'
/// order (δ, χ, ς, u_h, ξ): blue, orange, bluish green, reddish purple,
/// vermillion (no yellow, pale on white).
const VARIABLE_COLOURS: [usize; 5] = [5, 1, 3, 7, 6];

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
    /// A reference drawn with the axes: ISO 2631-1's comfort band edges,
    /// a variable's bounds (the axes' dark grey, outside the data's palette).
    Reference,
    /// Design variable `i` ([`crate::problem::VARIABLES`]' order), the same
    /// colour in every figure.
    Variable(usize),
    /// Designs that break a limit, drawn beneath the feasible ones (light
    /// grey).
    Infeasible,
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
            Look::Variable(i) => okabe_ito(VARIABLE_COLOURS[i % 5]),
            Look::Infeasible => RGBColor(INFEASIBLE.0, INFEASIBLE.1, INFEASIBLE.2),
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
