//! SVG figures (plotters, SVG backend only: no fonts or system libraries):
//! the Pareto front with the paper's design and the traditional reference
//! marked; frequency responses of both configurations (the paper's Figs. 2,
//! 4, 5); power per damper against speed (Fig. 6); time-domain PSDs (Fig. 9).

use crate::Outcome;
use crate::output::write_atomic;
use crate::study::Study;
use anyhow::Context;
use plotters::prelude::*;
use serde_json::Value;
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

fn series(name: &str, points: Vec<(f64, f64)>) -> Series {
    Series {
        name: name.into(),
        points,
        markers: false,
    }
}

/// Frequency responses (Figs. 2, 4, 5) and power per damper against speed
/// (Fig. 6) of one design under a model.
pub fn design_charts(
    model: &FrequencyModel,
    design: &Design,
) -> anyhow::Result<Vec<(&'static str, Chart)>> {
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
        charts.push((
            file,
            Chart {
                legend_left: false,
                title: title.into(),
                x_label: "frequency (Hz)".into(),
                y_label: unit.into(),
                x_log: true,
                y_log: true,
                series: vec![
                    series("traditional", curve(&mt, kind)),
                    series("HVRS (linear)", curve(&mh, kind)),
                    series(&format!("HVRS, P(H) blend ({blend})"), curve(&mb, kind)),
                ],
            },
        ));
    }
    charts.push((
        "response_velocities.svg",
        Chart {
            legend_left: false,
            title: "Damper velocities per unit road velocity".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "|v/zr'| (–)".into(),
            x_log: true,
            y_log: true,
            series: vec![
                series(
                    "shock absorber, traditional",
                    curve(&mt, OutputKind::ShockAbsorberVelocity),
                ),
                series(
                    "shock absorber, HVRS",
                    curve(&mh, OutputKind::ShockAbsorberVelocity),
                ),
                series("HVRS damper", curve(&mh, OutputKind::HvrsVelocity)),
                series(
                    "tyre, traditional",
                    curve(&mt, OutputKind::WheelDeformationVelocity),
                ),
                series(
                    "tyre, HVRS",
                    curve(&mh, OutputKind::WheelDeformationVelocity),
                ),
            ],
        },
    ));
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
    charts.push((
        "power_vs_speed.svg",
        Chart {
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
                series("traditional: total", pick(&|m| m.traditional.power_total)),
                series(
                    "traditional: shock absorber",
                    pick(&|m| m.traditional.power_damper),
                ),
                series(
                    &format!("HVRS ({blend}): total"),
                    pick(&|m| m.hvrs.power_total),
                ),
                series("HVRS (linear): total", pick(&|m| m.hvrs_linear.power_total)),
                series(
                    "HVRS (linear): shock absorber",
                    pick(&|m| m.hvrs_linear.power_damper),
                ),
                series(
                    "HVRS (linear): HVRS damper",
                    pick(&|m| m.hvrs_linear.power_hvrs),
                ),
            ],
        },
    ));
    Ok(charts)
}

fn array(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default()
}

/// Writes the figures of a finished run into `dir`; returns the files written.
pub fn write_plots(study: &Study, outcome: &Outcome, dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut charts: Vec<(String, Chart)> = Vec::new();
    match study {
        Study::Reproduce(_) => {
            let model = FrequencyModel::paper()?;
            charts.extend(
                design_charts(&model, &Design::paper())?
                    .into_iter()
                    .map(|(f, c)| (f.to_string(), c)),
            );
        }
        Study::Evaluate(s) => {
            if let Some(d) = s.designs.first() {
                charts.extend(
                    design_charts(&s.model, d)?
                        .into_iter()
                        .map(|(f, c)| (f.to_string(), c)),
                );
            }
        }
        Study::Simulate(_) => {
            let r = &outcome.json["results"][0]["spectra"];
            for (key, title, unit) in [
                ("accel", "PSD of sprung acceleration", "PSD ((m/s²)²/Hz)"),
                ("dyn_load", "PSD of relative dynamic load", "PSD (1/Hz)"),
                ("deflection", "PSD of dynamic deflection", "PSD (m²/Hz)"),
            ] {
                let curve = |config: &str| -> Vec<(f64, f64)> {
                    let p = &r[config]["psd"];
                    array(&p["frequency_hz"])
                        .into_iter()
                        .zip(array(&p[key]))
                        .filter(|(f, _)| *f >= 0.1 && *f <= 100.0)
                        .collect()
                };
                let (t, h) = (curve("traditional"), curve("hvrs"));
                if t.is_empty() {
                    continue;
                }
                charts.push((
                    format!("psd_{key}.svg"),
                    Chart {
                        legend_left: false,
                        title: title.into(),
                        x_label: "frequency (Hz)".into(),
                        y_label: unit.into(),
                        x_log: true,
                        y_log: true,
                        series: vec![series("traditional", t), series("HVRS", h)],
                    },
                ));
            }
        }
        Study::Search(s) => {
            let names: Vec<&str> = s.problem.objectives.iter().map(|m| m.name()).collect();
            if names.len() >= 2 && outcome.json["front"].is_array() {
                let front: Vec<(f64, f64)> = outcome.json["front"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .filter_map(|p| {
                        Some((
                            p["objectives"][names[0]].as_f64()?,
                            p["objectives"][names[1]].as_f64()?,
                        ))
                    })
                    .collect();
                let mut list = vec![Series {
                    name: "front".into(),
                    points: front,
                    markers: true,
                }];
                if let Ok(p) = s.problem.evaluate(&s.problem.scaled(&Design::paper())) {
                    let name = if p.feasible() {
                        "paper's design"
                    } else {
                        "paper's design (infeasible)"
                    };
                    list.push(Series {
                        name: name.into(),
                        points: vec![(p.objectives[0], p.objectives[1])],
                        markers: true,
                    });
                }
                list.push(Series {
                    name: "traditional reference (ξ 0.25)".into(),
                    points: vec![(
                        s.problem.objectives[0].get(&s.reference),
                        s.problem.objectives[1].get(&s.reference),
                    )],
                    markers: true,
                });
                let unit = |m: &suspension::Metric| format!("{} ({})", m.name(), m.unit());
                charts.push((
                    "front.svg".into(),
                    Chart {
                        legend_left: false,
                        title: "Pareto front".into(),
                        x_label: unit(&s.problem.objectives[0]),
                        y_label: unit(&s.problem.objectives[1]),
                        x_log: false,
                        y_log: false,
                        series: list,
                    },
                ));
            }
        }
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create the plot directory", dir.display()))?;
    let mut written = Vec::new();
    for (file, chart) in charts {
        let path = dir.join(file);
        write_atomic(&path, svg(&chart)?.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}
