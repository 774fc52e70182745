//! SVG figures (plotters, SVG backend only: no fonts or system libraries):
//! the Pareto front with the paper's design and the traditional reference
//! marked; frequency responses of both configurations (the paper's Figs. 2,
//! 4, 5); power per damper against speed (Fig. 6); time-domain PSDs (Fig. 9).
//!
//! Every figure has the same layout: the plot on the left, its legend and
//! notes in a panel of their own on the right (so no legend ever covers
//! data), ticks at round values (1, 2, 5 × 10ⁿ, or decades on log axes)
//! labelled with the fewest digits that tell them apart, and one colour per
//! configuration in every figure ([`Look`]).

use crate::output::write_atomic;
use crate::study::Figure;
use anyhow::Context;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use suspension::{Blend, Design, FrequencyModel, OutputKind, Road};

/// What a series shows, which sets its colour in every figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Look {
    /// The traditional car (black).
    Traditional,
    /// The HVRS, linear and unblended: the physical model (blue).
    HvrsLinear,
    /// The HVRS under the paper's P(H) blend (red).
    HvrsBlend,
    /// The HVRS with the gas spring and valve in the time domain (green).
    GasSpring,
    /// Front points that hold in every physical model (blue).
    Front,
    /// Front points that fail in a physical model (red).
    FrontFails,
    /// The paper's design (orange).
    Paper,
    /// One scenario of a robust study: the i-th of a palette of muted colours.
    Scenario(usize),
}

impl Look {
    fn colour(self) -> RGBColor {
        match self {
            Look::Traditional => RGBColor(20, 20, 20),
            Look::HvrsLinear | Look::Front => RGBColor(31, 100, 200),
            Look::HvrsBlend | Look::FrontFails => RGBColor(214, 39, 40),
            Look::GasSpring => RGBColor(30, 150, 60),
            Look::Paper => RGBColor(240, 130, 0),
            Look::Scenario(i) => [
                RGBColor(148, 103, 189),
                RGBColor(140, 86, 75),
                RGBColor(23, 190, 207),
                RGBColor(188, 189, 34),
                RGBColor(227, 119, 194),
                RGBColor(127, 127, 127),
            ][i % 6],
        }
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// A solid line of this width (px).
    Solid(u32),
    /// A dashed line.
    Dashed,
    /// A dotted line.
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

/// One series of a chart.
pub struct Series {
    /// Legend name.
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Its colour (by what it shows).
    pub look: Look,
    /// Its line or marker.
    pub mark: Mark,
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
        }
    }
}

/// A 2-D chart.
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
    /// The series, drawn in order (later ones on top).
    pub series: Vec<Series>,
    /// Lines of text under the legend (the study's road, model, limits).
    pub notes: Vec<String>,
}

/// The canvas and its split: plot on the left, legend panel on the right.
const WIDTH: u32 = 980;
const HEIGHT: u32 = 500;
const PANEL: u32 = 270;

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
    let raw = (hi - lo) / 6.0;
    let e = raw.log10().floor();
    let base = 10f64.powf(e);
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * base)
        .find(|s| (hi - lo) / s <= 10.0)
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
    let s = format!("{v:.3e}");
    let Some((mantissa, exp)) = s.split_once('e') else {
        return s;
    };
    let exp: i32 = exp.parse().unwrap_or(0);
    let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
    if (-3..5).contains(&exp) {
        let digits = mantissa.replace(['-', '.'], "");
        let sign = if v < 0.0 { "-" } else { "" };
        let decimals = (digits.len() as i32 - 1 - exp).max(0) as usize;
        format!("{sign}{:.*}", decimals, v.abs())
    } else {
        format!("{mantissa}e{exp}")
    }
}

macro_rules! draw {
    ($chart:expr, $xr:expr, $yr:expr, $area:expr, $ylabel:expr) => {{
        let c = $chart;
        let mut ctx = ChartBuilder::on($area)
            .caption(&c.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size($ylabel)
            .build_cartesian_2d($xr, $yr)
            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        ctx.configure_mesh()
            .x_desc(c.x_label.as_str())
            .y_desc(c.y_label.as_str())
            .x_labels(8)
            .y_labels(8)
            .x_label_formatter(&|v| tick_label(*v))
            .y_label_formatter(&|v| tick_label(*v))
            .label_style(("sans-serif", 13))
            .light_line_style(RGBColor(242, 242, 242))
            .draw()
            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        for s in &c.series {
            let colour = s.look.colour();
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .filter(|(x, y)| (!c.x_log || *x > 0.0) && (!c.y_log || *y > 0.0))
                .collect();
            let fill = colour.filled();
            match s.mark {
                Mark::Solid(w) => ctx
                    .draw_series(LineSeries::new(pts, colour.stroke_width(w)))
                    .map(|_| ()),
                Mark::Dashed => ctx
                    .draw_series(DashedLineSeries::new(pts, 9, 5, colour.stroke_width(2)))
                    .map(|_| ()),
                Mark::Dotted => ctx
                    .draw_series(DashedLineSeries::new(pts, 2, 4, colour.stroke_width(2)))
                    .map(|_| ()),
                Mark::Circle => ctx
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 4, fill)))
                    .map(|_| ()),
                Mark::Ring => ctx
                    .draw_series(
                        pts.iter()
                            .map(|&p| Circle::new(p, 4, colour.stroke_width(2))),
                    )
                    .map(|_| ()),
                Mark::Square => ctx
                    .draw_series(
                        pts.iter().map(|&p| {
                            EmptyElement::at(p) + Rectangle::new([(-6, -6), (6, 6)], fill)
                        }),
                    )
                    .map(|_| ()),
                Mark::Triangle => ctx
                    .draw_series(pts.iter().map(|&p| TriangleMarker::new(p, 8, fill)))
                    .map(|_| ()),
            }
            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        }
    }};
}

/// Draws the legend and the notes in the right-hand panel.
fn legend(
    chart: &Chart,
    panel: &DrawingArea<SVGBackend, plotters::coord::Shift>,
) -> anyhow::Result<()> {
    let err = |e| anyhow::anyhow!("{e:?}");
    let font = ("sans-serif", 13).into_font();
    let mut y = 44;
    for s in &chart.series {
        let colour = s.look.colour();
        let (x0, x1) = (6, 36);
        let mid = (x0 + x1) / 2;
        let fill = colour.filled();
        match s.mark {
            Mark::Solid(w) => panel
                .draw(&PathElement::new(
                    vec![(x0, y), (x1, y)],
                    colour.stroke_width(w),
                ))
                .map_err(err)?,
            Mark::Dashed => {
                for k in [0, 14] {
                    panel
                        .draw(&PathElement::new(
                            vec![(x0 + k, y), (x0 + k + 9, y)],
                            colour.stroke_width(2),
                        ))
                        .map_err(err)?;
                }
            }
            Mark::Dotted => {
                for k in (0..30).step_by(6) {
                    panel
                        .draw(&PathElement::new(
                            vec![(x0 + k, y), (x0 + k + 2, y)],
                            colour.stroke_width(2),
                        ))
                        .map_err(err)?;
                }
            }
            Mark::Circle => panel.draw(&Circle::new((mid, y), 4, fill)).map_err(err)?,
            Mark::Ring => panel
                .draw(&Circle::new((mid, y), 4, colour.stroke_width(2)))
                .map_err(err)?,
            Mark::Square => panel
                .draw(&Rectangle::new([(mid - 6, y - 6), (mid + 6, y + 6)], fill))
                .map_err(err)?,
            Mark::Triangle => panel
                .draw(&TriangleMarker::new((mid, y), 8, fill))
                .map_err(err)?,
        }
        for (k, part) in wrap(&s.name, 30).iter().enumerate() {
            panel
                .draw(&Text::new(
                    part.clone(),
                    (44, y - 7 + 16 * k as i32),
                    font.clone(),
                ))
                .map_err(err)?;
            if k > 0 {
                y += 16;
            }
        }
        y += 24;
    }
    y += 8;
    let small = ("sans-serif", 12).into_font().color(&RGBColor(70, 70, 70));
    for note in &chart.notes {
        for part in wrap(note, 40) {
            panel
                .draw(&Text::new(part, (6, y), small.clone()))
                .map_err(err)?;
            y += 15;
        }
        y += 4;
    }
    Ok(())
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

/// Renders a chart as an SVG document.
pub fn svg(chart: &Chart) -> anyhow::Result<String> {
    let xs = || {
        chart
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
    };
    let ys = || {
        chart
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
    };
    let (x0, x1) = range(xs(), chart.x_log);
    let (y0, y1) = range(ys(), chart.y_log);
    // Log axes take our round ticks; linear axes plotters' own (1, 2, 5 ×
    // 10ⁿ already), both labelled by `tick_label`.
    let (xt, yt) = (ticks(x0, x1, chart.x_log), ticks(y0, y1, chart.y_log));
    // Room for the longest y tick label (about 7 px a character) and the title.
    let widest = yt.iter().map(|v| tick_label(*v).len()).max().unwrap_or(4) as u32;
    let ylabel = 34 + 8 * widest;
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e:?}"))?;
        let (plot, panel) = root.split_horizontally(WIDTH - PANEL);
        match (chart.x_log, chart.y_log) {
            (true, true) => draw!(
                chart,
                (x0..x1).log_scale().with_key_points(xt),
                (y0..y1).log_scale().with_key_points(yt),
                &plot,
                ylabel
            ),
            (true, false) => draw!(
                chart,
                (x0..x1).log_scale().with_key_points(xt),
                y0..y1,
                &plot,
                ylabel
            ),
            (false, true) => draw!(
                chart,
                x0..x1,
                (y0..y1).log_scale().with_key_points(yt),
                &plot,
                ylabel
            ),
            (false, false) => draw!(chart, x0..x1, y0..y1, &plot, ylabel),
        }
        legend(chart, &panel)?;
        root.present().map_err(|e| anyhow::anyhow!("{e:?}"))?;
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

/// Designs of an `evaluate` study drawn at most (each its own set of files).
pub const MAX_DESIGN_FIGURES: usize = 10;

/// Frequency responses (Figs. 2, 4, 5) and power per damper against speed
/// (Fig. 6) of one design under a model; `suffix` is added to each file name
/// (`response_accel{suffix}.svg`).
pub fn design_charts(
    model: &FrequencyModel,
    design: &Design,
    suffix: &str,
) -> anyhow::Result<Vec<Figure>> {
    let (trad, hvrs) = model.networks(design)?;
    let (mt, (mh, mb)) = model.magnitudes(&trad, &hvrs, design)?;
    let f = model.grid().hz();
    let curve = |m: &suspension::frequency::Magnitudes, k: OutputKind| -> Vec<(f64, f64)> {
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
                "The P(H) blend ({blend} reading) mixes two systems' magnitudes: the paper's heuristic, not a physical model."
            )
        } else {
            "blend: none (the linear model only)".into()
        },
    ];
    let file = |name: &str| format!("{name}{suffix}.svg");
    let mut charts = Vec::new();
    for (name, kind, title, unit) in [
        (
            "response_accel",
            OutputKind::SprungAcceleration,
            "Sprung acceleration |zs''/zr'|",
            "|zs''/zr'| (1/s)",
        ),
        (
            "response_dyn_load",
            OutputKind::RelativeDynamicLoad,
            "Relative dynamic load |(Fd/G)/zr'|",
            "|(Fd/G)/zr'| (s/m)",
        ),
        (
            "response_deflection",
            OutputKind::Deflection,
            "Dynamic deflection |sd/zr'|",
            "|sd/zr'| (s)",
        ),
    ] {
        let mut series = vec![
            Series::new(
                Look::Traditional,
                Mark::Solid(3),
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
            },
        });
    }
    charts.push(Figure {
        file: file("response_velocities"),
        chart: Chart {
            title: "Damper velocities per unit road velocity".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "|v/zr'| (–)".into(),
            x_log: true,
            y_log: true,
            series: vec![
                Series::new(
                    Look::Traditional,
                    Mark::Solid(2),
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
    // The three totals nearly coincide (the road's input is fixed by the
    // tyre): widths and dashes keep each visible on top of the others.
    let mut series = vec![
        Series::new(
            Look::Traditional,
            Mark::Solid(6),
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
    if blended {
        series.push(Series::new(
            Look::HvrsBlend,
            Mark::Solid(1),
            &format!("HVRS, P(H) blend ({blend}): total"),
            pick(&|m| m.hvrs.power_total),
        ));
    }
    let mut power_notes = notes;
    power_notes[1] = format!(
        "road: ISO 8608 class {}, white velocity spectrum: powers grow in proportion to speed",
        road.class().letter()
    );
    charts.push(Figure {
        file: file("power_vs_speed"),
        chart: Chart {
            title: format!(
                "Mean power per damper, class {} road",
                model.road().class().letter()
            ),
            x_label: "speed (km/h)".into(),
            y_label: "power (W)".into(),
            x_log: false,
            y_log: false,
            series,
            notes: power_notes,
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
        let lin = ticks(-0.03, 0.93, false);
        assert_eq!(lin, vec![0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]);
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
    fn wrap_breaks_at_spaces() {
        assert_eq!(wrap("a bb ccc dddd", 6), vec!["a bb", "ccc", "dddd"]);
    }
}
