//! SVG figures (plotters, SVG backend only: no fonts or system libraries):
//! the Pareto front with the paper's design and the traditional reference
//! marked; frequency responses of both configurations (the paper's Figs. 2,
//! 4, 5); power per damper against speed (Fig. 6); time-domain PSDs (Fig. 9).
//!
//! Every figure has the same layout, at report scale (800 px wide, 15 px
//! text: 8.5 pt when shown 16 cm wide): the title on top, the plot (and an
//! optional lower plot on the same x axis) on the left, the legend in a
//! panel on the right as wide as its longest entry (so no legend ever
//! covers data), the notes under both; axes labelled in words with units
//! ([`metric_axis`]), ticks at round values (1, 2, 5 × 10ⁿ, or decades on
//! log axes) in one format per axis ([`axis_labels`]), and one Okabe–Ito
//! colour per configuration in every figure ([`Look`]).

use crate::output::write_atomic;
use anyhow::Context;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};
use suspension::frequency::Magnitudes;
use suspension::frequency::blend::blend_magnitudes;
use suspension::{Blend, Design, FrequencyGrid, FrequencyModel, Metric, OutputKind, Road};

/// A figure: its file name in the plot directory and the chart.
pub struct Figure {
    /// File name, e.g. `front.svg`.
    pub file: String,
    /// The chart.
    pub chart: Chart,
}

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
}

impl Look {
    fn colour(self) -> RGBColor {
        match self {
            Look::Traditional => okabe_ito(0),
            Look::HvrsLinear | Look::Front => okabe_ito(5),
            Look::HvrsBlend | Look::FrontFails => okabe_ito(6),
            Look::HvrsElement => okabe_ito(3),
            Look::Paper => okabe_ito(1),
            Look::Scenario(i) => okabe_ito([2, 7, 3, 4, 1][i % 5]),
        }
    }
}

/// The colour of `t` in [0, 1] on the colour bar of a third objective:
/// viridis (dark purple → blue → green → yellow-green), perceptually
/// uniform and colour-blind safe, stopped short of its pale yellow end so
/// every marker shows on white.
pub fn colour_map(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (180.0, 222.0, 44.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.5
    };
    let s = t * (STOPS.len() - 1) as f64;
    let k = (s.floor() as usize).min(STOPS.len() - 2);
    let u = s - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * u).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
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
    fn width(self) -> Option<u32> {
        match self {
            Mark::Solid(w) => Some(w.max(MIN_LINE)),
            Mark::Dashed | Mark::Dotted => Some(MIN_LINE),
            _ => None,
        }
    }
}

/// One series of a chart.
pub struct Series {
    /// Legend name.
    pub name: String,
    /// Points (x, y); a non-finite point breaks a line there.
    pub points: Vec<(f64, f64)>,
    /// Its colour (by what it shows).
    pub look: Look,
    /// Its line or marker.
    pub mark: Mark,
    /// A value per point that colours it on the chart's colour bar
    /// ([`Chart::colour_bar`]) instead of `look`.
    pub values: Option<Vec<f64>>,
}

impl Series {
    /// A solid line 2 px wide.
    pub fn line(look: Look, name: &str, points: Vec<(f64, f64)>) -> Self {
        Self::new(look, Mark::Solid(2), name, points)
    }

    /// A series drawn with `mark`.
    pub fn new(look: Look, mark: Mark, name: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            look,
            mark,
            values: None,
        }
    }

    /// The same series, each point coloured by its value on the colour bar.
    pub fn coloured(mut self, values: Vec<f64>) -> Self {
        self.values = Some(values);
        self
    }
}

/// A second plot under the first, sharing its x axis (a linear y axis).
pub struct Lower {
    /// Its y axis label with unit.
    pub y_label: String,
    /// Its series, drawn as the upper plot's are.
    pub series: Vec<Series>,
}

/// A 2-D chart.
#[derive(Default)]
pub struct Chart {
    /// Title.
    pub title: String,
    /// X axis label with unit.
    pub x_label: String,
    /// Y axis label with unit.
    pub y_label: String,
    /// Logarithmic x axis.
    pub x_log: bool,
    /// Logarithmic y axis.
    pub y_log: bool,
    /// The series: circles and rings drawn first, then lines widest first
    /// (a thick curve under the thin ones), then squares and triangles.
    pub series: Vec<Series>,
    /// Lines of text under the plot (the study's road, model, limits).
    pub notes: Vec<String>,
    /// A second plot under this one, on the same x axis.
    pub lower: Option<Lower>,
    /// The label (with unit) of the colour bar of series with `values`.
    pub colour_bar: Option<String>,
}

/// The canvas width (px): a figure is meant to be shown about 16 cm wide.
pub const WIDTH: u32 = 800;
/// Every text's size (px): 1.875 % of the width, 8.5 pt at 16 cm wide.
pub const TEXT_PX: f64 = 15.0;
/// The title's size (px).
const TITLE_PX: f64 = 18.0;
/// A line of text (px).
const LINE: i32 = 19;
/// The thinnest line drawn (px).
pub const MIN_LINE: u32 = 2;
/// The plot's height (px), without and with a lower plot.
const PLOT_HEIGHT: i32 = 400;
const PLOT_HEIGHT_LOWER: i32 = 520;
/// Legend names are wrapped at this many characters.
const LEGEND_CHARS: usize = 26;
/// The legend's sample strip (px).
const SAMPLE: i32 = 40;

/// A conservative width (px) of `text` at `px`: 0.6 em a character, wider
/// than sans-serif's average.
pub fn text_width(text: &str, px: f64) -> f64 {
    0.6 * px * text.chars().count() as f64
}

/// plotters writes a font's size divided by 1.24 into the SVG: the size to
/// ask for to get `px`.
fn font(px: f64) -> FontDesc<'static> {
    ("sans-serif", px * 1.24).into_font()
}

/// The data range of `values`, padded by 5 % (linear) or a twentieth of the
/// decades shown (log).
fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        return (1.0, 10.0);
    }
    if log {
        let (lo, hi) = (lo.log10(), hi.log10());
        let pad = 0.05 * (hi - lo).max(0.1);
        (10f64.powf(lo - pad), 10f64.powf(hi + pad))
    } else {
        let pad = 0.05 * (hi - lo).max(1e-9 * hi.abs().max(1e-300));
        (lo - pad, hi + pad)
    }
}

/// Round tick values inside [lo, hi]: on a log axis every decade, with 2
/// and 5 between when fewer than three decades show (and every integer
/// multiple when less than one does); on a linear axis 1, 2 or 5 × 10ⁿ
/// apart, 4 to 10 of them.
pub fn ticks(lo: f64, hi: f64, log: bool) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    let inside = |v: &f64| *v >= lo * (1.0 - 1e-12) && *v <= hi * (1.0 + 1e-12);
    if log {
        let (d0, d1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        let decades = hi.log10() - lo.log10();
        let steps: &[f64] = if decades >= 3.0 {
            &[1.0]
        } else if decades >= 1.0 {
            &[1.0, 2.0, 5.0]
        } else {
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
        };
        let mut v: Vec<f64> = (d0..=d1)
            // m/10⁻ᵈ rather than m·10ᵈ for d < 0: 6/10 is 0.6, 6·0.1 is not.
            .flat_map(|d| {
                steps.iter().map(move |m| {
                    if d < 0 {
                        m / 10f64.powi(-d)
                    } else {
                        m * 10f64.powi(d)
                    }
                })
            })
            .filter(inside)
            .collect();
        // A decade axis spanning many decades: every second or third decade.
        while v.len() > 10 {
            v = v.into_iter().step_by(2).collect();
        }
        return v;
    }
    let inside = |v: &f64| {
        let eps = 1e-12 * (hi - lo);
        *v >= lo - eps && *v <= hi + eps
    };
    let raw = (hi - lo) / 6.0;
    let e = raw.log10().floor();
    let base = 10f64.powf(e);
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * base)
        .find(|s| (hi - lo) / s <= 8.0)
        .unwrap_or(10.0 * base);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last)
        .map(|k| {
            // k·step, rounded to the step's own digits (no 0.30000000000000004).
            let v = k as f64 * step;
            let digits = (-(step.log10().floor()) as i32).max(0);
            let scale = 10f64.powi(digits);
            (v * scale).round() / scale
        })
        .filter(inside)
        .collect()
}

/// A tick label: the shortest decimal that gives the value back to 4
/// significant digits (`0.6`, `1e-4`, `2500`), in scientific notation below
/// 1e-3 and from 1e5 up.
pub fn tick_label(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let (mantissa, exp) = scientific(v);
    if (-3..5).contains(&exp) {
        let digits = mantissa.replace(['-', '.'], "");
        let sign = if v < 0.0 { "-" } else { "" };
        let decimals = (digits.len() as i32 - 1 - exp).max(0) as usize;
        format!("{sign}{:.*}", decimals, v.abs())
    } else {
        format!("{mantissa}e{exp}")
    }
}

/// `v` as a mantissa of at most 4 significant digits (trailing zeros
/// dropped) and a decimal exponent.
fn scientific(v: f64) -> (String, i32) {
    let s = format!("{v:.3e}");
    let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
    let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
    (mantissa.to_string(), exp.parse().unwrap_or(0))
}

/// `e` in superscript digits (`⁻⁴`).
fn superscript(e: i32) -> String {
    e.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹']
                [d.to_digit(10).unwrap_or(0) as usize],
        })
        .collect()
}

/// The labels of one axis's ticks, all in one format: powers of ten
/// (`5×10⁻⁵`, `10⁻⁴`) when any tick needs them, else decimals, with the same
/// number of decimals on a linear axis (`0.5`, `1.0`, `1.5`). Zero is `0`.
pub fn axis_labels(ticks: &[f64], log: bool) -> Vec<String> {
    let sci = ticks
        .iter()
        .any(|v| *v != 0.0 && !(-3..5).contains(&scientific(*v).1));
    if sci {
        return ticks
            .iter()
            .map(|&v| {
                if v == 0.0 {
                    return "0".into();
                }
                let (m, e) = scientific(v);
                let power = format!("10{}", superscript(e));
                match m.as_str() {
                    "1" => power,
                    "-1" => format!("-{power}"),
                    m => format!("{m}×{power}"),
                }
            })
            .collect();
    }
    if log {
        return ticks.iter().map(|&v| tick_label(v)).collect();
    }
    let decimals = ticks
        .iter()
        .map(|&v| tick_label(v).split_once('.').map_or(0, |(_, d)| d.len()))
        .max()
        .unwrap_or(0);
    ticks
        .iter()
        .map(|&v| {
            let s = format!("{v:.decimals$}");
            // No "-0.0".
            if s.trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                s.trim_start_matches('-').to_string()
            } else {
                s
            }
        })
        .collect()
}

/// The label of `v`, one of `ticks` (labelled as [`axis_labels`] does).
fn label_of(v: f64, ticks: &[f64], labels: &[String]) -> String {
    ticks
        .iter()
        .position(|t| (t - v).abs() <= 1e-9 * t.abs().max(v.abs()).max(1e-300))
        .map_or_else(|| tick_label(v), |i| labels[i].clone())
}

/// An axis with our ticks as its key points (and no minor ones).
struct Keyed<R> {
    inner: R,
    ticks: Vec<f64>,
}

impl<R: Ranged<ValueType = f64>> Ranged for Keyed<R> {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;
    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }
    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }
    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

fn keyed<R: Ranged<ValueType = f64>>(inner: R, ticks: &[f64]) -> Keyed<R> {
    Keyed {
        inner,
        ticks: ticks.to_vec(),
    }
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// One plot's axes: ranges, ticks and labels.
struct Axes {
    x: (f64, f64),
    y: (f64, f64),
    xt: Vec<f64>,
    yt: Vec<f64>,
    xl: Vec<String>,
    yl: Vec<String>,
    x_log: bool,
    y_log: bool,
}

impl Axes {
    fn new(x: (f64, f64), y: (f64, f64), x_log: bool, y_log: bool) -> Self {
        let (xt, yt) = (ticks(x.0, x.1, x_log), ticks(y.0, y.1, y_log));
        let (xl, yl) = (axis_labels(&xt, x_log), axis_labels(&yt, y_log));
        Self {
            x,
            y,
            xt,
            yt,
            xl,
            yl,
            x_log,
            y_log,
        }
    }

    /// The y tick labels' width (px).
    fn y_label_width(&self) -> i32 {
        self.yl
            .iter()
            .map(|l| text_width(l, TEXT_PX))
            .fold(0.0, f64::max)
            .ceil() as i32
    }
}

/// A colour bar's range over the values of `series`.
fn colour_range(series: &[&Series]) -> Option<(f64, f64)> {
    let v: Vec<f64> = series
        .iter()
        .filter_map(|s| s.values.as_ref())
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo <= hi).then_some((lo, if hi > lo { hi } else { lo + 1.0 }))
}

/// Draws one plot in `area` with the given y-label area and x-label area
/// (px); returns the plotting area's pixel range.
macro_rules! plot {
    ($area:expr, $axes:expr, $series:expr, $colours:expr, $ylabel:expr, $xlabel:expr) => {{
        let a: &Axes = $axes;
        let series: &[Series] = $series;
        let colours: Option<(f64, f64)> = $colours;
        macro_rules! build {
            ($xr:expr, $yr:expr) => {{
                let mut ctx = ChartBuilder::on($area)
                    .margin(8)
                    .x_label_area_size($xlabel)
                    .y_label_area_size($ylabel)
                    .build_cartesian_2d($xr, $yr)
                    .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                ctx.configure_mesh()
                    .x_label_formatter(&|v| label_of(*v, &a.xt, &a.xl))
                    .y_label_formatter(&|v| label_of(*v, &a.yt, &a.yl))
                    .x_labels(a.xt.len().max(2))
                    .y_labels(a.yt.len().max(2))
                    .label_style(font(TEXT_PX))
                    .bold_line_style(RGBColor(225, 225, 225))
                    .light_line_style(RGBColor(245, 245, 245))
                    .axis_style(RGBColor(60, 60, 60))
                    .draw()
                    .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                // Clouds of circles first, then lines widest first (a thick
                // curve under the thin ones, a line over the points it runs
                // along), then the single marks (squares, triangles) on top.
                let mut order: Vec<&Series> = series.iter().collect();
                order.sort_by_key(|s| match s.mark {
                    Mark::Circle | Mark::Ring => (0, 0),
                    Mark::Square | Mark::Triangle => (2, 0),
                    m => (1, u32::MAX - m.width().unwrap_or(0)),
                });
                for s in order {
                    let colour = s.look.colour();
                    let keep = |(x, y): (f64, f64)| {
                        x.is_finite()
                            && y.is_finite()
                            && (!a.x_log || x > 0.0)
                            && (!a.y_log || y > 0.0)
                    };
                    // A line's runs between the points it cannot draw.
                    let runs: Vec<Vec<(f64, f64)>> = s
                        .points
                        .split(|p| !keep(*p))
                        .filter(|r| !r.is_empty())
                        .map(|r| r.to_vec())
                        .collect();
                    let point_colour = |i: usize| match (&s.values, colours) {
                        (Some(v), Some((lo, hi))) => {
                            colour_map((v.get(i).copied().unwrap_or(f64::NAN) - lo) / (hi - lo))
                        }
                        _ => colour,
                    };
                    let marked: Vec<(usize, (f64, f64))> = s
                        .points
                        .iter()
                        .copied()
                        .enumerate()
                        .filter(|(_, p)| keep(*p))
                        .collect();
                    let w = s.mark.width().unwrap_or(MIN_LINE);
                    match s.mark {
                        Mark::Solid(_) => {
                            for r in runs {
                                ctx.draw_series(LineSeries::new(r, colour.stroke_width(w)))
                                    .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                            }
                        }
                        Mark::Dashed | Mark::Dotted => {
                            let (dash, gap) = if s.mark == Mark::Dashed {
                                (10, 6)
                            } else {
                                (2, 5)
                            };
                            for r in runs {
                                ctx.draw_series(DashedLineSeries::new(
                                    r,
                                    dash,
                                    gap,
                                    colour.stroke_width(w),
                                ))
                                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                            }
                        }
                        Mark::Circle => {
                            ctx.draw_series(
                                marked
                                    .iter()
                                    .map(|&(i, p)| Circle::new(p, 5, point_colour(i).filled())),
                            )
                            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                        }
                        Mark::Ring => {
                            ctx.draw_series(marked.iter().map(|&(i, p)| {
                                Circle::new(p, 5, point_colour(i).stroke_width(MIN_LINE))
                            }))
                            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                        }
                        Mark::Square => {
                            ctx.draw_series(marked.iter().map(|&(i, p)| {
                                EmptyElement::at(p)
                                    + Rectangle::new([(-6, -6), (6, 6)], point_colour(i).filled())
                            }))
                            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                        }
                        Mark::Triangle => {
                            ctx.draw_series(marked.iter().map(|&(i, p)| {
                                TriangleMarker::new(p, 9, point_colour(i).filled())
                            }))
                            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                        }
                    }
                }
                ctx.plotting_area().get_pixel_range()
            }};
        }
        let (x0, x1, y0, y1) = (a.x.0, a.x.1, a.y.0, a.y.1);
        let lin = |lo: f64, hi: f64| plotters::coord::types::RangedCoordf64::from(lo..hi);
        let log = |lo: f64, hi: f64| (lo..hi).log_scale().into();
        match (a.x_log, a.y_log) {
            (true, true) => build!(
                keyed::<plotters::coord::combinators::LogCoord<f64>>(log(x0, x1), &a.xt),
                keyed::<plotters::coord::combinators::LogCoord<f64>>(log(y0, y1), &a.yt)
            ),
            (true, false) => build!(
                keyed::<plotters::coord::combinators::LogCoord<f64>>(log(x0, x1), &a.xt),
                keyed(lin(y0, y1), &a.yt)
            ),
            (false, true) => build!(
                keyed(lin(x0, x1), &a.xt),
                keyed::<plotters::coord::combinators::LogCoord<f64>>(log(y0, y1), &a.yt)
            ),
            (false, false) => build!(keyed(lin(x0, x1), &a.xt), keyed(lin(y0, y1), &a.yt)),
        }
    }};
}

/// Draws `lines` of text from (x, y) down, `LINE` apart, at `px`.
fn lines(
    area: &Area<'_>,
    lines: &[String],
    (x, y): (i32, i32),
    style: &TextStyle,
) -> anyhow::Result<()> {
    for (k, l) in lines.iter().enumerate() {
        area.draw(&Text::new(
            l.clone(),
            (x, y + LINE * k as i32),
            style.clone(),
        ))
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    }
    Ok(())
}

/// The legend's lines, series by series.
fn legend_lines(chart: &Chart) -> Vec<Vec<String>> {
    chart
        .series
        .iter()
        .map(|s| wrap(&s.name, LEGEND_CHARS))
        .collect()
}

/// The widest line (px) among `lines` at the text size.
fn widest(lines: impl IntoIterator<Item = impl AsRef<str>>) -> i32 {
    lines
        .into_iter()
        .map(|l| text_width(l.as_ref(), TEXT_PX))
        .fold(0.0, f64::max)
        .ceil() as i32
}

/// Ticks and labels of a colour bar over [lo, hi].
fn bar_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<String>) {
    let t = ticks(lo, hi, false);
    let l = axis_labels(&t, false);
    (t, l)
}

/// Draws the legend (and the colour bar) in the right-hand panel, from
/// `top`.
fn legend(
    chart: &Chart,
    panel: &Area<'_>,
    top: i32,
    colours: Option<(f64, f64)>,
) -> anyhow::Result<()> {
    let err = |e| anyhow::anyhow!("{e:?}");
    let style = TextStyle::from(font(TEXT_PX)).color(&BLACK);
    let mut y = top + 6;
    for (s, names) in chart.series.iter().zip(legend_lines(chart)) {
        let colour = match (&s.values, colours) {
            (Some(_), Some(_)) => colour_map(0.5),
            _ => s.look.colour(),
        };
        let (x0, x1) = (6, SAMPLE - 6);
        let mid = (x0 + x1) / 2;
        // The sample sits on the first line's middle.
        let c = y + LINE / 2 - 2;
        let fill = colour.filled();
        let w = s.mark.width().unwrap_or(MIN_LINE);
        match s.mark {
            Mark::Solid(_) => panel
                .draw(&PathElement::new(
                    vec![(x0, c), (x1, c)],
                    colour.stroke_width(w),
                ))
                .map_err(err)?,
            Mark::Dashed | Mark::Dotted => {
                let (dash, step) = if s.mark == Mark::Dashed {
                    (10, 16)
                } else {
                    (2, 7)
                };
                for k in (0..(x1 - x0)).step_by(step) {
                    panel
                        .draw(&PathElement::new(
                            vec![(x0 + k, c), ((x0 + k + dash).min(x1), c)],
                            colour.stroke_width(w),
                        ))
                        .map_err(err)?;
                }
            }
            Mark::Circle => panel.draw(&Circle::new((mid, c), 5, fill)).map_err(err)?,
            Mark::Ring => panel
                .draw(&Circle::new((mid, c), 5, colour.stroke_width(MIN_LINE)))
                .map_err(err)?,
            Mark::Square => panel
                .draw(&Rectangle::new([(mid - 6, c - 6), (mid + 6, c + 6)], fill))
                .map_err(err)?,
            Mark::Triangle => panel
                .draw(&TriangleMarker::new((mid, c), 9, fill))
                .map_err(err)?,
        }
        lines(panel, &names, (SAMPLE, y), &style)?;
        y += LINE * names.len() as i32 + 7;
    }
    if let (Some(label), Some((lo, hi))) = (&chart.colour_bar, colours) {
        y += 10;
        let label = wrap(label, LEGEND_CHARS);
        lines(panel, &label, (6, y), &style)?;
        y += LINE * label.len() as i32 + 8;
        // A vertical bar, the largest value on top, ticks on its right.
        let (h, x0, x1) = (150, 8, 26);
        let steps = 50;
        for k in 0..steps {
            let (a, b) = (y + h * k / steps, y + h * (k + 1) / steps);
            let t = 1.0 - (k as f64 + 0.5) / steps as f64;
            panel
                .draw(&Rectangle::new([(x0, a), (x1, b)], colour_map(t).filled()))
                .map_err(err)?;
        }
        let (t, l) = bar_ticks(lo, hi);
        for (v, s) in t.iter().zip(l) {
            let at = y + ((hi - v) / (hi - lo) * h as f64).round() as i32;
            panel
                .draw(&PathElement::new(
                    vec![(x1, at), (x1 + 5, at)],
                    BLACK.stroke_width(MIN_LINE),
                ))
                .map_err(err)?;
            panel
                .draw(&Text::new(
                    s,
                    (x1 + 9, at),
                    style.pos(Pos::new(HPos::Left, VPos::Center)),
                ))
                .map_err(err)?;
        }
    }
    Ok(())
}

/// The legend panel's height (px).
fn legend_height(chart: &Chart) -> i32 {
    let entries: i32 = legend_lines(chart)
        .iter()
        .map(|l| LINE * l.len() as i32 + 7)
        .sum();
    let bar = chart.colour_bar.as_ref().map_or(0, |l| {
        10 + LINE * wrap(l, LEGEND_CHARS).len() as i32 + 8 + 150 + 10
    });
    6 + entries + bar
}

/// The legend panel's width (px): its widest line, the sample strip and a
/// margin.
fn legend_width(chart: &Chart, colours: Option<(f64, f64)>) -> i32 {
    let names = widest(legend_lines(chart).iter().flatten());
    let bar = match (&chart.colour_bar, colours) {
        (Some(label), Some((lo, hi))) => {
            let ticks = widest(bar_ticks(lo, hi).1);
            widest(wrap(label, LEGEND_CHARS)).max(35 + ticks)
        }
        _ => 0,
    };
    (SAMPLE + names).max(6 + bar) + 12
}

/// `text` in lines of at most `width` characters, broken at spaces.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// How many characters of text at `px` fit in `width` px.
fn fits(width: i32, px: f64) -> usize {
    ((width as f64 / (0.6 * px)).floor() as usize).max(10)
}

/// Renders a chart as an SVG document: the title on top, the plot (and the
/// lower plot) on the left, the legend in a panel right of it as wide as its
/// longest line, the notes under both across the whole width.
pub fn svg(chart: &Chart) -> anyhow::Result<String> {
    let all = |series: &'_ [Series]| -> Vec<(f64, f64)> {
        series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .collect()
    };
    let upper = all(&chart.series);
    let lower_points = chart.lower.as_ref().map(|l| all(&l.series));
    let xs = upper
        .iter()
        .chain(lower_points.iter().flatten())
        .map(|p| p.0);
    let x = range(xs, chart.x_log);
    let axes = Axes::new(
        x,
        range(upper.iter().map(|p| p.1), chart.y_log),
        chart.x_log,
        chart.y_log,
    );
    let lower_axes = lower_points.as_ref().map(|pts| {
        // The lower plot always shows its zero line.
        Axes::new(
            x,
            range(pts.iter().map(|p| p.1).chain([0.0]), false),
            chart.x_log,
            false,
        )
    });
    let mut coloured: Vec<&Series> = chart.series.iter().collect();
    if let Some(l) = &chart.lower {
        coloured.extend(l.series.iter());
    }
    let colours = chart.colour_bar.as_ref().and(colour_range(&coloured));

    let w = WIDTH as i32;
    let panel = legend_width(chart, colours);
    let title = wrap(&chart.title, fits(w - 20, TITLE_PX));
    let title_h = 10 + title.len() as i32 * (TITLE_PX as i32 + 5);
    let plot_h = if chart.lower.is_some() {
        PLOT_HEIGHT_LOWER
    } else {
        PLOT_HEIGHT
    }
    .max(legend_height(chart));
    let notes: Vec<String> = chart
        .notes
        .iter()
        .flat_map(|n| wrap(n, fits(w - 16, TEXT_PX)))
        .collect();
    let notes_h = if notes.is_empty() {
        0
    } else {
        8 + LINE * notes.len() as i32
    };
    let height = title_h + plot_h + notes_h + 8;

    // Axis titles, wrapped to their axis (two lines at most in practice).
    let y_title_w = |plot: i32| fits(plot - 20, TEXT_PX);
    let mut buf = String::new();
    {
        // SAFETY of lifetimes: the backend borrows `buf` for this block only.
        let root = SVGBackend::with_string(&mut buf, (WIDTH, height as u32)).into_drawing_area();
        let err = |e| anyhow::anyhow!("{e:?}");
        root.fill(&WHITE).map_err(err)?;
        let title_style = TextStyle::from(font(TITLE_PX))
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Top));
        for (k, l) in title.iter().enumerate() {
            root.draw(&Text::new(
                l.clone(),
                (w / 2, 8 + k as i32 * (TITLE_PX as i32 + 5)),
                title_style.clone(),
            ))
            .map_err(err)?;
        }
        let body = root.margin(title_h as u32, (height - title_h - plot_h) as u32, 0, 0);
        let (plots, legend_area) = body.split_horizontally((w - panel) as u32);
        let style = TextStyle::from(font(TEXT_PX)).color(&BLACK);
        // Plots: the upper one, and the lower one under it.
        let mut panes: Vec<(&Axes, &[Series], &str, Area<'_>)> = Vec::new();
        let (upper_area, lower_area) = match &chart.lower {
            Some(_) => {
                let (u, l) = plots.split_vertically(plot_h * 3 / 5);
                (u, Some(l))
            }
            None => (plots, None),
        };
        panes.push((&axes, &chart.series, &chart.y_label, upper_area));
        if let (Some(l), Some(a), Some(area)) = (&chart.lower, &lower_axes, lower_area) {
            panes.push((a, &l.series, &l.y_label, area));
        }
        let n = panes.len();
        // Each plot's y title, wrapped to its height; one y-label area for
        // all, so the plots' x axes line up.
        let y_titles: Vec<Vec<String>> = panes
            .iter()
            .map(|(_, _, label, area)| {
                let yr = area.get_pixel_range().1;
                wrap(label, y_title_w(yr.end - yr.start))
            })
            .collect();
        let y_area = panes
            .iter()
            .zip(&y_titles)
            .map(|((a, ..), t)| 10 + LINE * t.len() as i32 + a.y_label_width() + 8)
            .max()
            .unwrap_or(60);
        for (k, ((a, series, _, area), y_title)) in panes.into_iter().zip(y_titles).enumerate() {
            let last = k + 1 == n;
            let x_title = if last {
                wrap(&chart.x_label, fits(w - panel - y_area - 20, TEXT_PX))
            } else {
                Vec::new()
            };
            let x_area = 30 + LINE * x_title.len() as i32;
            let (px, py) = plot!(&area, a, series, colours, y_area, x_area);
            // The y title, turned upright, centred on the plotting area.
            let mid = (py.start + py.end) / 2;
            for (j, l) in y_title.iter().enumerate() {
                root.draw(&Text::new(
                    l.clone(),
                    (6 + LINE * j as i32, mid),
                    style
                        .transform(FontTransform::Rotate270)
                        .pos(Pos::new(HPos::Center, VPos::Top)),
                ))
                .map_err(err)?;
            }
            for (j, l) in x_title.iter().enumerate() {
                root.draw(&Text::new(
                    l.clone(),
                    ((px.start + px.end) / 2, py.end + 28 + LINE * j as i32),
                    style.pos(Pos::new(HPos::Center, VPos::Top)),
                ))
                .map_err(err)?;
            }
        }
        legend(chart, &legend_area, 0, colours)?;
        let grey = TextStyle::from(font(TEXT_PX)).color(&RGBColor(50, 50, 50));
        lines(&root, &notes, (8, title_h + plot_h + 8), &grey)?;
        root.present().map_err(err)?;
    }
    Ok(buf)
}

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

/// What a metric is, in words (no identifier): the one place a figure takes
/// a metric's name from.
pub fn metric_words(m: Metric) -> &'static str {
    match m {
        Metric::PowerTotal => "suspension power",
        Metric::PowerDamper => "shock-absorber power",
        Metric::PowerTyre => "tyre damping power",
        Metric::PowerHvrs => "HVRS damper power",
        Metric::AccelRms => "sprung-mass acceleration, RMS",
        Metric::DynLoadRms => "relative dynamic tyre load Fd/G, RMS",
        Metric::DeflectionRms => "suspension deflection, RMS",
        Metric::AccelAvg => "sprung-mass acceleration, paper's average amplitude",
        Metric::DynLoadAvg => "relative dynamic load, paper's average amplitude",
        Metric::DeflectionAvg => "suspension deflection, paper's average amplitude",
        Metric::HvrsStrokeRms => "HVRS stroke, RMS",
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
        metric_words(m),
        unit_words(m.unit())
    )
}

/// A metric in a few words, for titles and notes: `shock-absorber power`,
/// `RMS acceleration`.
pub fn metric_short(m: Metric) -> &'static str {
    match m {
        Metric::PowerTotal => "suspension power",
        Metric::PowerDamper => "shock-absorber power",
        Metric::PowerTyre => "tyre damping power",
        Metric::PowerHvrs => "HVRS damper power",
        Metric::AccelRms => "RMS acceleration",
        Metric::DynLoadRms => "RMS dynamic load",
        Metric::DeflectionRms => "RMS deflection",
        Metric::AccelAvg => "average acceleration amplitude",
        Metric::DynLoadAvg => "average dynamic-load amplitude",
        Metric::DeflectionAvg => "average deflection amplitude",
        Metric::HvrsStrokeRms => "RMS HVRS stroke",
    }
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
            metric_words(m),
            tick_label(k)
        ),
        Some(k) => format!(
            "{} ≤ {} × the traditional reference ({value})",
            metric_words(m),
            tick_label(k)
        ),
        None => format!("{} ≤ {value}", metric_words(m)),
    }
}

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

/// Designs of an `evaluate` study drawn at most (each its own set of files).
pub const MAX_DESIGN_FIGURES: usize = 10;

/// Frequencies the response curves are drawn at: log-spaced across the
/// study's band, so a log axis shows a smooth curve (the metrics keep the
/// study's own grid).
pub const DRAWING_POINTS: usize = 600;

/// Frequency responses (Figs. 2, 4, 5) and power per damper against speed
/// (Fig. 6) of one design under a model; `suffix` is added to each file name
/// (`response_accel{suffix}.svg`).
pub fn design_charts(
    model: &FrequencyModel,
    design: &Design,
    suffix: &str,
) -> anyhow::Result<Vec<Figure>> {
    let (trad, hvrs) = model.networks(design)?;
    // The responses on a log-spaced drawing grid across the study's band,
    // blended with the study's own M.
    let (lo, hi) = model.grid().band();
    let drawing = FrequencyGrid::logarithmic(lo, hi, DRAWING_POINTS)?;
    let mt = Magnitudes::reference(&trad, &drawing)?;
    let mh = Magnitudes::reference(&hvrs, &drawing)?;
    let mb = blend_magnitudes(&mh, &mt, &drawing, model.blend(), model.mh(design));
    let f = drawing.hz();
    let curve = |m: &Magnitudes, k: OutputKind| -> Vec<(f64, f64)> {
        m.get(k)
            .map(|v| f.iter().copied().zip(v.iter().copied()).collect())
            .unwrap_or_default()
    };
    let blended = model.blend() != Blend::None;
    let blend = model.blend().name();
    let road = model.road();
    let notes = vec![
        design_note("design", design),
        road_note(road),
        if blended {
            format!(
                "The P(H) blend ({blend} reading) mixes two systems' magnitudes: the paper's heuristic, not a physical model. \"HVRS, linear\" is the physical model."
            )
        } else {
            "blend: none (the linear model only)".into()
        },
        format!(
            "Curves drawn at {DRAWING_POINTS} log-spaced frequencies, {}–{} Hz; the metrics use the study's grid ({} points).",
            tick_label(lo),
            tick_label(hi),
            model.grid().len()
        ),
    ];
    let file = |name: &str| format!("{name}{suffix}.svg");
    let mut charts = Vec::new();
    for (name, kind, title, unit) in [
        (
            "response_accel",
            OutputKind::SprungAcceleration,
            "Sprung-mass acceleration per unit road velocity, |zs''/zr'|",
            "sprung-mass acceleration / road velocity (1/s)",
        ),
        (
            "response_dyn_load",
            OutputKind::RelativeDynamicLoad,
            "Relative dynamic tyre load per unit road velocity, |(Fd/G)/zr'|",
            "relative dynamic load Fd/G / road velocity (s/m)",
        ),
        (
            "response_deflection",
            OutputKind::Deflection,
            "Suspension deflection per unit road velocity, |sd/zr'|",
            "suspension deflection / road velocity (s)",
        ),
    ] {
        let mut series = vec![
            Series::new(
                Look::Traditional,
                Mark::Solid(4),
                "traditional",
                curve(&mt, kind),
            ),
            Series::line(Look::HvrsLinear, "HVRS, linear", curve(&mh, kind)),
        ];
        if blended {
            series.push(Series::new(
                Look::HvrsBlend,
                Mark::Dashed,
                &format!("HVRS, P(H) blend ({blend})"),
                curve(&mb, kind),
            ));
        }
        charts.push(Figure {
            file: file(name),
            chart: Chart {
                title: title.into(),
                x_label: "frequency (Hz)".into(),
                y_label: unit.into(),
                x_log: true,
                y_log: true,
                series,
                notes: notes.clone(),
                ..Chart::default()
            },
        });
    }
    charts.push(Figure {
        file: file("response_velocities"),
        chart: Chart {
            title: "Damper velocities per unit road velocity (linear models)".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "damper velocity / road velocity (–)".into(),
            x_log: true,
            y_log: true,
            series: vec![
                Series::new(
                    Look::Traditional,
                    Mark::Solid(3),
                    "shock absorber, traditional",
                    curve(&mt, OutputKind::ShockAbsorberVelocity),
                ),
                Series::new(
                    Look::Traditional,
                    Mark::Dotted,
                    "tyre, traditional",
                    curve(&mt, OutputKind::WheelDeformationVelocity),
                ),
                Series::new(
                    Look::HvrsLinear,
                    Mark::Solid(2),
                    "shock absorber, HVRS (linear)",
                    curve(&mh, OutputKind::ShockAbsorberVelocity),
                ),
                Series::new(
                    Look::HvrsLinear,
                    Mark::Dotted,
                    "tyre, HVRS (linear)",
                    curve(&mh, OutputKind::WheelDeformationVelocity),
                ),
                Series::new(
                    Look::HvrsLinear,
                    Mark::Dashed,
                    "HVRS damper, HVRS (linear)",
                    curve(&mh, OutputKind::HvrsVelocity),
                ),
            ],
            notes: notes.clone(),
            ..Chart::default()
        },
    });
    // Fig. 6: power per damper against speed on the model's road class.
    let speeds: Vec<f64> = (1..=12).map(|i| 10.0 * i as f64).collect();
    let mut rows = Vec::new();
    for &kmh in &speeds {
        let road = Road::from_kmh(model.road().class(), kmh)?.with_class_value(road.class_value());
        rows.push((kmh, model.with_road(road).evaluate(design)?));
    }
    let pick = |g: &dyn Fn(&suspension::PairMetrics) -> f64| {
        rows.iter().map(|(v, m)| (*v, g(m))).collect::<Vec<_>>()
    };
    // The three totals lie within a percent of each other (the road's input
    // is fixed by the tyre): the lower plot shows each one's difference
    // from the traditional car's, where the blend's can be seen.
    let mut series = vec![
        Series::new(
            Look::Traditional,
            Mark::Solid(5),
            "traditional: total",
            pick(&|m| m.traditional.power_total),
        ),
        Series::new(
            Look::Traditional,
            Mark::Dashed,
            "traditional: shock absorber",
            pick(&|m| m.traditional.power_damper),
        ),
        Series::new(
            Look::Traditional,
            Mark::Dotted,
            "traditional: tyre",
            pick(&|m| m.traditional.power_tyre),
        ),
        Series::new(
            Look::HvrsLinear,
            Mark::Solid(3),
            "HVRS (linear): total",
            pick(&|m| m.hvrs_linear.power_total),
        ),
        Series::new(
            Look::HvrsLinear,
            Mark::Dashed,
            "HVRS (linear): shock absorber",
            pick(&|m| m.hvrs_linear.power_damper),
        ),
        Series::new(
            Look::HvrsLinear,
            Mark::Dotted,
            "HVRS (linear): tyre",
            pick(&|m| m.hvrs_linear.power_tyre),
        ),
        Series::new(
            Look::HvrsLinear,
            Mark::Circle,
            "HVRS (linear): HVRS damper",
            pick(&|m| m.hvrs_linear.power_hvrs),
        ),
    ];
    let difference = |g: &dyn Fn(&suspension::PairMetrics) -> f64| {
        rows.iter()
            .map(|(v, m)| (*v, g(m) - m.traditional.power_total))
            .collect::<Vec<_>>()
    };
    let mut lower = vec![
        Series::new(
            Look::Traditional,
            Mark::Solid(2),
            "traditional: total",
            difference(&|m| m.traditional.power_total),
        ),
        Series::new(
            Look::HvrsLinear,
            Mark::Solid(3),
            "HVRS (linear): total",
            difference(&|m| m.hvrs_linear.power_total),
        ),
    ];
    if blended {
        let name = format!("HVRS, P(H) blend ({blend}): total");
        series.push(Series::new(
            Look::HvrsBlend,
            Mark::Dashed,
            &name,
            pick(&|m| m.hvrs.power_total),
        ));
        lower.push(Series::new(
            Look::HvrsBlend,
            Mark::Dashed,
            &name,
            difference(&|m| m.hvrs.power_total),
        ));
    }
    let mut power_notes = notes;
    power_notes.pop();
    power_notes[1] = format!(
        "road: ISO 8608 class {}, white velocity spectrum: powers grow in proportion to speed",
        road.class().letter()
    );
    power_notes
        .push("Lower plot: each total minus the traditional car's total at the same speed.".into());
    charts.push(Figure {
        file: file("power_vs_speed"),
        chart: Chart {
            title: format!(
                "Mean power per damper against speed, class {} road",
                model.road().class().letter()
            ),
            x_label: "speed (km/h)".into(),
            y_label: "mean power (W)".into(),
            x_log: false,
            y_log: false,
            series,
            notes: power_notes,
            lower: Some(Lower {
                y_label: "total − traditional total (W)".into(),
                series: lower,
            }),
            colour_bar: None,
        },
    });
    Ok(charts)
}

/// Writes figures into `dir` (created as needed); returns the files written.
pub fn write_plots(figures: &[Figure], dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create the plot directory", dir.display()))?;
    let mut written = Vec::new();
    for f in figures {
        let path = dir.join(&f.file);
        write_atomic(&path, svg(&f.chart)?.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_labels_short() {
        assert_eq!(ticks(0.07, 130.0, true), vec![0.1, 1.0, 10.0, 100.0]);
        assert_eq!(
            ticks(0.35, 2.2, true),
            vec![0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 2.0]
        );
        assert_eq!(
            ticks(0.35, 22.0, true),
            vec![0.5, 1.0, 2.0, 5.0, 10.0, 20.0]
        );
        assert_eq!(ticks(3e-5, 2e4, true).len(), 9);
        let wide = ticks(1e-10, 1e10, true);
        assert!(wide.len() <= 10 && wide.len() >= 5, "{wide:?}");
        // At most 8 linear ticks (room for report-scale labels).
        let lin = ticks(-0.03, 0.93, false);
        assert_eq!(lin, vec![0.0, 0.2, 0.4, 0.6, 0.8]);
        assert_eq!(
            ticks(3440.0, 3700.0, false),
            vec![3450.0, 3500.0, 3550.0, 3600.0, 3650.0, 3700.0]
        );
        for (v, s) in [
            (0.6000000000000001, "0.6"),
            (0.30000000000000004, "0.3"),
            (9.999999999998e-5, "1e-4"),
            (1.0, "1"),
            (2500.0, "2500"),
            (2e5, "2e5"),
            (0.002, "0.002"),
            (-0.25, "-0.25"),
            (0.0, "0"),
        ] {
            assert_eq!(tick_label(v), s, "{v}");
        }
    }

    #[test]
    fn one_label_format_per_axis() {
        // Powers of ten for every tick when one needs them.
        assert_eq!(
            axis_labels(&[1e-4, 1e-3, 1e-2, 1.0, 10.0], true),
            vec!["10⁻⁴", "10⁻³", "10⁻²", "10⁰", "10¹"]
        );
        assert_eq!(
            axis_labels(&[0.0, 5e-5, 1e-4, 1.5e-4], false),
            vec!["0", "5×10⁻⁵", "10⁻⁴", "1.5×10⁻⁴"]
        );
        // A linear axis: the same decimals on every tick.
        assert_eq!(
            axis_labels(&[0.0, 0.5, 1.0, 1.5], false),
            vec!["0.0", "0.5", "1.0", "1.5"]
        );
        assert_eq!(
            axis_labels(&[-0.5, 0.0, 0.5], false),
            vec!["-0.5", "0.0", "0.5"]
        );
        // A log axis keeps its plain decimals.
        assert_eq!(axis_labels(&[0.1, 1.0, 10.0], true), vec!["0.1", "1", "10"]);
    }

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

    #[test]
    fn a_line_breaks_at_a_non_finite_point() {
        let chart = |points: Vec<(f64, f64)>| Chart {
            title: "t".into(),
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            series: vec![Series::line(Look::Scenario(0), "s", points)],
            ..Chart::default()
        };
        let lines = |svg: String| svg.matches("stroke=\"#56B4E9\"").count();
        let whole =
            lines(svg(&chart(vec![(0.0, 0.0), (1.0, 1.0), (2.0, 0.0), (3.0, 1.0)])).unwrap());
        let broken = lines(
            svg(&chart(vec![
                (0.0, 0.0),
                (1.0, 1.0),
                (f64::NAN, f64::NAN),
                (2.0, 0.0),
                (3.0, 1.0),
            ]))
            .unwrap(),
        );
        assert_eq!(broken, whole + 1);
    }

    #[test]
    fn colour_map_runs_dark_to_light() {
        let lum = |c: RGBColor| 0.3 * c.0 as f64 + 0.59 * c.1 as f64 + 0.11 * c.2 as f64;
        let v: Vec<f64> = (0..=10).map(|i| lum(colour_map(i as f64 / 10.0))).collect();
        assert!(v.windows(2).all(|w| w[1] > w[0]), "{v:?}");
    }

    #[test]
    fn wrap_breaks_at_spaces() {
        assert_eq!(wrap("a bb ccc dddd", 6), vec!["a bb", "ccc", "dddd"]);
    }
}
