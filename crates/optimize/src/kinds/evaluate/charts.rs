//! A design's figures, drawn from its typed [`Responses`]: the frequency
//! responses of both configurations (the paper's Figs. 2, 4, 5), the damper
//! velocities, and the power per damper against speed (Fig. 6).

use super::responses::{DRAWING_POINTS, Responses};
use crate::plot::{Chart, Look, Lower, Mark, Series, design_note, road_note, tick_label};
use crate::study::Figure;
use suspension::frequency::Magnitudes;
use suspension::{Blend, OutputKind, PairMetrics};

/// Designs of an `evaluate` study drawn at most (each its own set of files).
pub const MAX_DESIGN_FIGURES: usize = 10;

/// The figures of one design's responses; `suffix` is added to each file
/// name (`response_accel{suffix}.svg`).
pub fn design_figures(r: &Responses, suffix: &str) -> Vec<Figure> {
    let notes = notes(r);
    let file = |name: &str| format!("{name}{suffix}.svg");
    let mut figures = response_figures(r, &notes, &file);
    figures.push(velocity_figure(r, &notes, &file));
    figures.push(power_figure(r, notes, &file));
    figures
}

/// The notes under every response figure: the design, the road, the model
/// and the drawing grid.
fn notes(r: &Responses) -> Vec<String> {
    let (lo, hi) = r.band;
    vec![
        design_note("design", &r.design),
        road_note(&r.road),
        if r.blend != Blend::None {
            format!(
                "The P(H) blend ({} reading) mixes two systems' magnitudes: the paper's heuristic, not a physical model. \"HVRS, linear\" is the physical model.",
                r.blend.name()
            )
        } else {
            "blend: none (the linear model only)".into()
        },
        format!(
            "Curves drawn at {DRAWING_POINTS} log-spaced frequencies, {}–{} Hz; the metrics use the study's grid ({} points).",
            tick_label(lo),
            tick_label(hi),
            r.grid_points
        ),
    ]
}

/// Output `k` of `m` against the drawing grid's frequencies (none if the
/// network has no such output).
fn curve(r: &Responses, m: &Magnitudes, k: OutputKind) -> Vec<(f64, f64)> {
    m.get(k)
        .map(|v| r.hz.iter().copied().zip(v.iter().copied()).collect())
        .unwrap_or_default()
}

/// A response chart on log axes against frequency.
fn response_chart(title: &str, y_label: &str, series: Vec<Series>, notes: &[String]) -> Chart {
    Chart {
        title: title.into(),
        x_label: "frequency (Hz)".into(),
        y_label: y_label.into(),
        x_log: true,
        y_log: true,
        series,
        notes: notes.to_vec(),
        ..Chart::default()
    }
}

/// The three responses the paper draws: acceleration, dynamic load and
/// deflection per unit road velocity, in each model.
fn response_figures(r: &Responses, notes: &[String], file: &dyn Fn(&str) -> String) -> Vec<Figure> {
    let blend = r.blend.name();
    [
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
    ]
    .into_iter()
    .map(|(name, kind, title, unit)| {
        let mut series = vec![
            Series::new(
                Look::Traditional,
                Mark::Solid(4),
                "traditional",
                curve(r, &r.traditional, kind),
            ),
            Series::line(
                Look::HvrsLinear,
                "HVRS, linear",
                curve(r, &r.hvrs_linear, kind),
            ),
        ];
        if let Some(mb) = &r.hvrs_blend {
            series.push(Series::new(
                Look::HvrsBlend,
                Mark::Dashed,
                &format!("HVRS, P(H) blend ({blend})"),
                curve(r, mb, kind),
            ));
        }
        Figure {
            file: file(name),
            chart: response_chart(title, unit, series, notes),
        }
    })
    .collect()
}

/// The damper velocities per unit road velocity of the linear models.
fn velocity_figure(r: &Responses, notes: &[String], file: &dyn Fn(&str) -> String) -> Figure {
    let (mt, mh) = (&r.traditional, &r.hvrs_linear);
    let series = vec![
        Series::new(
            Look::Traditional,
            Mark::Solid(3),
            "shock absorber, traditional",
            curve(r, mt, OutputKind::ShockAbsorberVelocity),
        ),
        Series::new(
            Look::Traditional,
            Mark::Dotted,
            "tyre, traditional",
            curve(r, mt, OutputKind::WheelDeformationVelocity),
        ),
        Series::new(
            Look::HvrsLinear,
            Mark::Solid(2),
            "shock absorber, HVRS (linear)",
            curve(r, mh, OutputKind::ShockAbsorberVelocity),
        ),
        Series::new(
            Look::HvrsLinear,
            Mark::Dotted,
            "tyre, HVRS (linear)",
            curve(r, mh, OutputKind::WheelDeformationVelocity),
        ),
        Series::new(
            Look::HvrsLinear,
            Mark::Dashed,
            "HVRS damper, HVRS (linear)",
            curve(r, mh, OutputKind::HvrsVelocity),
        ),
    ];
    Figure {
        file: file("response_velocities"),
        chart: response_chart(
            "Damper velocities per unit road velocity (linear models)",
            "damper velocity / road velocity (–)",
            series,
            notes,
        ),
    }
}

/// A metric picked from each speed's metrics, against the speed (km/h).
type Pick<'a> = &'a dyn Fn(&PairMetrics) -> f64;

/// Fig. 6: power per damper against speed on the model's road class, and
/// under it each total's difference from the traditional car's.
fn power_figure(r: &Responses, mut notes: Vec<String>, file: &dyn Fn(&str) -> String) -> Figure {
    let pick =
        |g: Pick<'_>| -> Vec<(f64, f64)> { r.by_speed.iter().map(|(v, m)| (*v, g(m))).collect() };
    let difference = |g: Pick<'_>| -> Vec<(f64, f64)> {
        r.by_speed
            .iter()
            .map(|(v, m)| (*v, g(m) - m.traditional.power_total))
            .collect()
    };
    let mut series = power_series(&pick);
    // The three totals lie within a percent of each other (the road's input
    // is fixed by the tyre): the lower plot shows each one's difference
    // from the traditional car's, where the blend's can be seen.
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
    if r.blend != Blend::None {
        let name = format!("HVRS, P(H) blend ({}): total", r.blend.name());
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
    let class = r.road.class().letter();
    notes.pop();
    notes[1] = format!(
        "road: ISO 8608 class {class}, white velocity spectrum: powers grow in proportion to speed"
    );
    notes
        .push("Lower plot: each total minus the traditional car's total at the same speed.".into());
    Figure {
        file: file("power_vs_speed"),
        chart: Chart {
            title: format!("Mean power per damper against speed, class {class} road"),
            x_label: "speed (km/h)".into(),
            y_label: "mean power (W)".into(),
            x_log: false,
            y_log: false,
            series,
            notes,
            lower: Some(Lower {
                y_label: "total − traditional total (W)".into(),
                series: lower,
            }),
            ..Chart::default()
        },
    }
}

/// Each linear model's power per damper against speed (`pick` draws one
/// metric against the speeds).
fn power_series(pick: &dyn Fn(Pick<'_>) -> Vec<(f64, f64)>) -> Vec<Series> {
    vec![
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
    ]
}
