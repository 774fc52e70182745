//! SVG figures (plotters, SVG backend only: no fonts or system libraries):
//! the Pareto front with the paper's design and the traditional reference
//! marked; frequency responses of both configurations (the paper's Figs. 2,
//! 4, 5); power per damper against speed (Fig. 6); time-domain PSDs (Fig. 9).

use crate::output::write_atomic;
use crate::study::Figure;
use anyhow::Context;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use suspension::{Design, FrequencyModel, OutputKind, Road};

/// One series of a chart.
pub struct Series {
    /// Legend name.
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Draw markers instead of a line.
    pub markers: bool,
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
    /// The series.
    pub series: Vec<Series>,
    /// Put the legend in the upper left corner (for rising curves).
    pub legend_left: bool,
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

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
        let pad = 0.05 * (hi - lo).max(1e-12 * hi.abs().max(1.0));
        (lo - pad, hi + pad)
    }
}

macro_rules! draw {
    ($chart:expr, $xr:expr, $yr:expr, $root:expr) => {{
        let c = $chart;
        let mut ctx = ChartBuilder::on($root)
            .caption(&c.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(72)
            .build_cartesian_2d($xr, $yr)
            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        ctx.configure_mesh()
            .x_desc(c.x_label.as_str())
            .y_desc(c.y_label.as_str())
            .draw()
            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        for (i, s) in c.series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            let drawn = if s.markers {
                ctx.draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled())))
            } else {
                ctx.draw_series(LineSeries::new(pts, colour.stroke_width(2)))
            }
            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
            drawn.label(s.name.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
            });
        }
        ctx.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(if c.legend_left {
                SeriesLabelPosition::UpperLeft
            } else {
                SeriesLabelPosition::UpperRight
            })
            .draw()
            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    }};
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
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (760, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e:?}"))?;
        match (chart.x_log, chart.y_log) {
            (true, true) => draw!(chart, (x0..x1).log_scale(), (y0..y1).log_scale(), &root),
            (true, false) => draw!(chart, (x0..x1).log_scale(), y0..y1, &root),
            (false, true) => draw!(chart, x0..x1, (y0..y1).log_scale(), &root),
            (false, false) => draw!(chart, x0..x1, y0..y1, &root),
        }
        root.present().map_err(|e| anyhow::anyhow!("{e:?}"))?;
    }
    Ok(buf)
}

/// A line series.
pub fn line(name: &str, points: Vec<(f64, f64)>) -> Series {
    Series {
        name: name.into(),
        points,
        markers: false,
    }
}

/// Frequency responses (Figs. 2, 4, 5) and power per damper against speed
/// (Fig. 6) of one design under a model.
pub fn design_charts(model: &FrequencyModel, design: &Design) -> anyhow::Result<Vec<Figure>> {
    let (trad, hvrs) = model.networks(design)?;
    let (mt, (mh, mb)) = model.magnitudes(&trad, &hvrs, design)?;
    let f = model.grid().hz();
    let curve = |m: &suspension::frequency::Magnitudes, k: OutputKind| -> Vec<(f64, f64)> {
        m.get(k)
            .map(|v| f.iter().copied().zip(v.iter().copied()).collect())
            .unwrap_or_default()
    };
    let blend = model.blend().name();
    let mut charts = Vec::new();
    for (file, kind, title, unit) in [
        (
            "response_accel.svg",
            OutputKind::SprungAcceleration,
            "Sprung acceleration |zs''/zr'|",
            "|zs''/zr'| (1/s)",
        ),
        (
            "response_dyn_load.svg",
            OutputKind::RelativeDynamicLoad,
            "Relative dynamic load |(Fd/G)/zr'|",
            "|(Fd/G)/zr'| (s/m)",
        ),
        (
            "response_deflection.svg",
            OutputKind::Deflection,
            "Dynamic deflection |sd/zr'|",
            "|sd/zr'| (s)",
        ),
    ] {
        charts.push(Figure {
            file: file.into(),
            chart: Chart {
                legend_left: false,
                title: title.into(),
                x_label: "frequency (Hz)".into(),
                y_label: unit.into(),
                x_log: true,
                y_log: true,
                series: vec![
                    line("traditional", curve(&mt, kind)),
                    line("HVRS (linear)", curve(&mh, kind)),
                    line(&format!("HVRS, P(H) blend ({blend})"), curve(&mb, kind)),
                ],
            },
        });
    }
    charts.push(Figure {
        file: "response_velocities.svg".into(),
        chart: Chart {
            legend_left: false,
            title: "Damper velocities per unit road velocity".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "|v/zr'| (–)".into(),
            x_log: true,
            y_log: true,
            series: vec![
                line(
                    "shock absorber, traditional",
                    curve(&mt, OutputKind::ShockAbsorberVelocity),
                ),
                line(
                    "shock absorber, HVRS",
                    curve(&mh, OutputKind::ShockAbsorberVelocity),
                ),
                line("HVRS damper", curve(&mh, OutputKind::HvrsVelocity)),
                line(
                    "tyre, traditional",
                    curve(&mt, OutputKind::WheelDeformationVelocity),
                ),
                line(
                    "tyre, HVRS",
                    curve(&mh, OutputKind::WheelDeformationVelocity),
                ),
            ],
        },
    });
    // Fig. 6: power per damper against speed on the model's road class.
    let speeds: Vec<f64> = (1..=12).map(|i| 10.0 * i as f64).collect();
    let mut rows = Vec::new();
    for &kmh in &speeds {
        let road =
            Road::from_kmh(model.road().class(), kmh)?.with_class_value(model.road().class_value());
        rows.push((kmh, model.with_road(road).evaluate(design)?));
    }
    let pick = |g: &dyn Fn(&suspension::PairMetrics) -> f64| {
        rows.iter().map(|(v, m)| (*v, g(m))).collect::<Vec<_>>()
    };
    charts.push(Figure {
        file: "power_vs_speed.svg".into(),
        chart: Chart {
            legend_left: true,
            title: format!(
                "Mean power per damper, class {} road",
                model.road().class().letter()
            ),
            x_label: "speed (km/h)".into(),
            y_label: "power (W)".into(),
            x_log: false,
            y_log: false,
            series: vec![
                line("traditional: total", pick(&|m| m.traditional.power_total)),
                line(
                    "traditional: shock absorber",
                    pick(&|m| m.traditional.power_damper),
                ),
                line(
                    &format!("HVRS ({blend}): total"),
                    pick(&|m| m.hvrs.power_total),
                ),
                line("HVRS (linear): total", pick(&|m| m.hvrs_linear.power_total)),
                line(
                    "HVRS (linear): shock absorber",
                    pick(&|m| m.hvrs_linear.power_damper),
                ),
                line(
                    "HVRS (linear): HVRS damper",
                    pick(&|m| m.hvrs_linear.power_hvrs),
                ),
            ],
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
