//! Words on figures: a metric's axis label with its unit and model
//! ([`metric_axis`]; its words and short name are the metric's own,
//! `Metric::words`, `Metric::short`), a limit in words ([`limit_words`]),
//! and the notes naming a design or a road.

use super::ticks::tick_label;
use suspension::{Blend, Design, Metric, Road};

/// The design variables' symbols on figures, in
/// [`crate::problem::VARIABLES`]' order: δ, χ, ς, u_h, ξ.
pub const VARIABLE_SYMBOLS: [&str; 5] = ["δ", "χ", "ς", "u_h", "ξ"];

/// A figure note naming a design's five variables (`{prefix}: δ 1.5, …`),
/// each symbol bound to its value so a wrapped note keeps them together.
pub fn design_note(prefix: &str, d: &Design) -> String {
    format!(
        "{prefix}: δ\u{a0}{}, χ\u{a0}{}, ς\u{a0}{}, u_h\u{a0}{}, ξ\u{a0}{}",
        tick_label(d.delta()),
        tick_label(d.chi()),
        tick_label(d.varsigma()),
        tick_label(d.u_h()),
        tick_label(d.xi())
    )
}

/// A figure note naming the road: `road: ISO 8608 class D, 60 km/h`.
pub fn road_note(road: &Road) -> String {
    format!(
        "road: ISO 8608 class {}, {} km/h",
        road.class().letter(),
        tick_label(road.speed() * 3.6)
    )
}

/// A unit as a reader writes it: `m/s²` for `m/s^2`, `–` for a ratio.
pub fn unit_words(unit: &str) -> String {
    match unit {
        "1" | "" => "–".into(),
        u => u.replace("^2", "²"),
    }
}

/// How the value on an axis was taken over a study's scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Over {
    /// One vehicle and road: the value itself.
    One,
    /// The worst of n scenarios (each scenario's own value also drawn).
    Worst(usize),
    /// The (weighted) mean of n scenarios (each scenario's own also drawn).
    Mean(usize),
}

/// A metric's axis label in words with its unit, the model it is computed
/// in and how it is taken over scenarios: `sprung-mass acceleration, RMS
/// (m/s²)`, `suspension power, P(H)-blended (W)`,
/// `…, worst of 5 scenarios (front) or each one (lines) (W)`.
///
/// `each`: each scenario's own value is drawn on the axis too.
pub fn metric_axis(m: Metric, blend: Blend, over: Over, each: bool) -> String {
    let model = if blend == Blend::None {
        ""
    } else {
        ", P(H)-blended"
    };
    let words = match over {
        Over::One => String::new(),
        Over::Worst(n) => format!(", worst of {n} scenarios"),
        Over::Mean(n) => format!(", mean of {n} scenarios"),
    };
    let each = if each && over != Over::One {
        " or each one"
    } else {
        ""
    };
    format!(
        "{}{model}{words}{each} ({})",
        m.words(),
        unit_words(m.unit())
    )
}

/// A metric's short name with its unit, where an axis has little room (a
/// parallel-coordinates axis): `suspension power (W)`, `RMS dynamic load
/// (–)`; the figure's notes give the axis in full ([`metric_axis`]).
pub fn short_axis(m: Metric) -> String {
    format!("{} ({})", m.short(), unit_words(m.unit()))
}

/// A limit in words with its unit: `relative dynamic tyre load Fd/G, RMS ≤
/// 1.05 × the traditional car's (0.4270 –)`.
pub fn limit_words(m: Metric, factor: Option<f64>, max_si: f64, each_scenario: bool) -> String {
    let value = match m.unit() {
        "1" => tick_label(max_si),
        u => format!("{}\u{a0}{}", tick_label(max_si), unit_words(u)),
    };
    match factor {
        Some(k) if each_scenario => format!(
            "{} ≤ {} × each scenario's traditional car",
            m.words(),
            tick_label(k)
        ),
        Some(k) => format!(
            "{} ≤ {} × the traditional reference ({value})",
            m.words(),
            tick_label(k)
        ),
        None => format!("{} ≤ {value}", m.words()),
    }
}
