//! The SVG renderer: a [`Chart`] drawn as one document, laid out by
//! [`Page`]: the title on top, the plot (and the lower plot) on the left,
//! the legend in a panel right of them, the notes under both.

use super::chart::{Chart, Series};
use super::colour_bar::colour_range;
use super::layout::{Area, LINE, Page, TEXT_PX, TITLE_PX, WIDTH, fits, font, lines, wrap};
use super::legend::legend;
use super::pane::pane;
use super::parallel::draw_parallel;
use super::ticks::{Axes, range};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// A plot to draw: its axes, series, y axis title and area.
type PaneSpec<'c, 'a> = (&'c Axes, &'c [Series], &'c str, Area<'a>);

/// Renders a chart as an SVG document: the title on top, the plot (and the
/// lower plot) on the left, the legend in a panel right of it as wide as its
/// longest line, the notes under both across the whole width.
pub fn svg(chart: &Chart) -> anyhow::Result<String> {
    let (axes, lower_axes) = chart_axes(chart);
    let mut coloured: Vec<&Series> = chart.series.iter().collect();
    if let Some(l) = &chart.lower {
        coloured.extend(l.series.iter());
    }
    let colours = chart.colour_bar.as_ref().and(match &chart.parallel {
        Some(p) => p.colour_range(),
        None => colour_range(&coloured),
    });
    let page = Page::of(chart, colours);
    let mut buf = String::new();
    {
        // The backend borrows `buf` for this block only.
        let root =
            SVGBackend::with_string(&mut buf, (WIDTH, page.height as u32)).into_drawing_area();
        let err = |e| anyhow::anyhow!("{e:?}");
        root.fill(&WHITE).map_err(err)?;
        draw_title(&root, &page)?;
        let body = root.margin(
            page.title_h as u32,
            (page.height - page.title_h - page.plot_h) as u32,
            0,
            0,
        );
        let (plots, legend_area) = body.split_horizontally((WIDTH as i32 - page.panel) as u32);
        // Plots: the upper one, and the lower one under it.
        let (upper_area, lower_area) = match &chart.lower {
            Some(_) => {
                let (u, l) = plots.split_vertically(page.plot_h * 3 / 5);
                (u, Some(l))
            }
            None => (plots, None),
        };
        if let Some(p) = &chart.parallel {
            draw_parallel(&upper_area, p, colours)?;
        } else {
            let mut panes: Vec<PaneSpec<'_, '_>> =
                vec![(&axes, &chart.series, &chart.y_label, upper_area)];
            if let (Some(l), Some(a), Some(area)) = (&chart.lower, &lower_axes, lower_area) {
                panes.push((a, &l.series, &l.y_label, area));
            }
            draw_panes(&root, chart, page.panel, panes, colours)?;
        }
        legend(chart, &legend_area, 0, colours)?;
        let grey = TextStyle::from(font(TEXT_PX)).color(&RGBColor(50, 50, 50));
        lines(
            &root,
            &page.notes,
            (8, page.title_h + page.plot_h + 8),
            &grey,
        )?;
        root.present().map_err(err)?;
    }
    Ok(buf)
}

/// The axes of the upper plot and of the lower one (if any), on one x
/// range over both plots' points.
fn chart_axes(chart: &Chart) -> (Axes, Option<Axes>) {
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
    let x = match chart.x_ticks.as_deref() {
        Some(named) if !chart.x_log => categorical_range(xs, named),
        Some(named) => range(xs.chain(named.iter().map(|t| t.0)), true),
        None => range(xs, chart.x_log),
    };
    let ticked = |a: Axes| match &chart.x_ticks {
        Some(t) => a.with_x_ticks(t),
        None => a,
    };
    let axes = ticked(Axes::new(
        x,
        range(upper.iter().map(|p| p.1), chart.y_log),
        chart.x_log,
        chart.y_log,
    ));
    let lower_axes = lower_points.as_ref().map(|pts| {
        // The lower plot always shows its zero line.
        ticked(Axes::new(
            x,
            range(pts.iter().map(|p| p.1).chain([0.0]), false),
            chart.x_log,
            false,
        ))
    });
    (axes, lower_axes)
}

/// The x range of a plot with categorical ticks: every tick with half the
/// smallest gap between two of them on either side (each category the
/// same room, a bar at the first or last one whole), and the points
/// (padded as [`range`] pads them) if they reach further.
fn categorical_range(xs: impl Iterator<Item = f64>, named: &[(f64, String)]) -> (f64, f64) {
    let mut at: Vec<f64> = named
        .iter()
        .map(|t| t.0)
        .filter(|v| v.is_finite())
        .collect();
    if at.is_empty() {
        return range(xs, false);
    }
    at.sort_by(f64::total_cmp);
    let half = 0.5
        * at.windows(2)
            .map(|w| w[1] - w[0])
            .filter(|g| *g > 0.0)
            .fold(f64::INFINITY, f64::min);
    let half = if half.is_finite() { half } else { 0.5 };
    let (lo, hi) = (at[0] - half, at[at.len() - 1] + half);
    let points: Vec<f64> = xs.filter(|v| v.is_finite()).collect();
    if points.iter().all(|v| (lo..=hi).contains(v)) {
        return (lo, hi);
    }
    let (plo, phi) = range(points.into_iter(), false);
    (lo.min(plo), hi.max(phi))
}

/// Draws the title's lines, centred on top.
fn draw_title(root: &Area<'_>, page: &Page) -> anyhow::Result<()> {
    let title_style = TextStyle::from(font(TITLE_PX))
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Top));
    for (k, l) in page.title.iter().enumerate() {
        root.draw(&Text::new(
            l.clone(),
            (WIDTH as i32 / 2, 8 + k as i32 * (TITLE_PX as i32 + 5)),
            title_style.clone(),
        ))
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    }
    Ok(())
}

/// Draws the plots one under the other with their axis titles: each y
/// title wrapped to its plot's height, one y-label area for all (so the
/// plots' x axes line up), the x title under the last; `panel` is the
/// legend panel's width (px).
fn draw_panes(
    root: &Area<'_>,
    chart: &Chart,
    panel: i32,
    panes: Vec<PaneSpec<'_, '_>>,
    colours: Option<(f64, f64)>,
) -> anyhow::Result<()> {
    let err = |e| anyhow::anyhow!("{e:?}");
    let w = WIDTH as i32;
    let style = TextStyle::from(font(TEXT_PX)).color(&BLACK);
    let n = panes.len();
    // Axis titles, wrapped to their axis (two lines at most in practice).
    let y_titles: Vec<Vec<String>> = panes
        .iter()
        .map(|(_, _, label, area)| {
            let yr = area.get_pixel_range().1;
            wrap(label, fits(yr.end - yr.start - 20, TEXT_PX))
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
        let (px, py) = pane(&area, a, series, colours, (y_area, x_area))?;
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
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::{Look, Lower, Series};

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

    /// The texts of an SVG document, trimmed.
    fn texts(doc: &str) -> Vec<String> {
        roxmltree::Document::parse(doc)
            .unwrap()
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .filter_map(|n| n.text())
            .map(|t| t.trim().to_string())
            .collect()
    }

    #[test]
    fn categorical_x_ticks_replace_the_round_ones() {
        let names = ["δ", "χ", "ς", "u_h", "ξ"];
        let named: Vec<(f64, String)> = names
            .iter()
            .enumerate()
            .map(|(i, n)| (i as f64, n.to_string()))
            .collect();
        // Points at 1..3 only: the ticks at 0 and 4 widen the range; a
        // lower plot under it shares them.
        let chart = |x_ticks: Option<Vec<(f64, String)>>, lower: bool| Chart {
            title: "t".into(),
            x_label: "design variable (–)".into(),
            y_label: "index (–)".into(),
            series: vec![Series::line(
                Look::Scenario(0),
                "s",
                vec![(1.0, 0.2), (2.0, 0.5), (3.0, 0.1)],
            )],
            lower: lower.then(|| Lower {
                y_label: "interval (–)".into(),
                series: vec![Series::line(
                    Look::Scenario(1),
                    "w",
                    vec![(1.0, 0.01), (3.0, 0.03)],
                )],
            }),
            x_ticks,
            ..Chart::default()
        };
        let (axes, lower) = chart_axes(&chart(Some(named.clone()), true));
        let lower = lower.expect("a lower plot");
        for a in [&axes, &lower] {
            assert_eq!(a.xt, [0.0, 1.0, 2.0, 3.0, 4.0]);
            assert_eq!(a.xl, names);
            // Half a category's room either side of the first and last.
            assert_eq!(a.x, (-0.5, 4.5));
        }
        // Drawn: each name under the upper plot and under the lower one,
        // and no round number on x.
        let doc = svg(&chart(Some(named.clone()), true)).unwrap();
        let drawn = texts(&doc);
        for n in names {
            assert_eq!(
                drawn.iter().filter(|t| *t == n).count(),
                2,
                "{n} in {drawn:?}"
            );
        }
        assert!(!drawn.iter().any(|t| t == "1.5"), "{drawn:?}");
        // Points beyond the ticks still show, padded as usual.
        let mut wide = chart(Some(named.clone()), false);
        wide.series[0].points.push((6.0, 0.3));
        let (axes, _) = chart_axes(&wide);
        assert_eq!(axes.x.0, -0.5);
        assert!(axes.x.1 > 6.0, "{:?}", axes.x);
        // Uneven ticks: half the smallest gap either side.
        let uneven = vec![(0.0, "a".to_string()), (0.5, "b".into()), (2.0, "c".into())];
        let mut c = chart(Some(uneven), false);
        c.series[0].points = vec![(0.0, 0.1), (2.0, 0.2)];
        let (axes, _) = chart_axes(&c);
        assert_eq!(axes.x, (-0.25, 2.25));
        assert_eq!(axes.xl, ["a", "b", "c"]);
        // Without them: the round ticks (1.0, 1.5, …).
        let (auto, _) = chart_axes(&chart(None, false));
        assert!(auto.xt.contains(&1.5), "{:?}", auto.xt);
        assert!(texts(&svg(&chart(None, false)).unwrap()).contains(&"1.5".to_string()));
    }
}
