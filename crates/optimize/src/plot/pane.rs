//! One plot (a pane) drawn in its area: the axes with our ticks as their key
//! points, the grid, and each series as its line or markers.

use super::chart::Series;
use super::colour_bar::colour_map;
use super::layout::{Area, MIN_LINE, TEXT_PX, font, widest};
use super::look::Mark;
use super::ticks::{Axes, label_of};
use plotters::coord::combinators::LogCoord;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::ops::Range;

/// An axis with our ticks as its key points (and no minor ones).
struct Keyed<R> {
    inner: R,
    ticks: Vec<f64>,
}

impl<R: Ranged<ValueType = f64>> Ranged for Keyed<R> {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;
    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }
    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }
    fn range(&self) -> Range<f64> {
        self.inner.range()
    }
}

fn keyed<R: Ranged<ValueType = f64>>(inner: R, ticks: &[f64]) -> Keyed<R> {
    Keyed {
        inner,
        ticks: ticks.to_vec(),
    }
}

/// The pixel ranges (x, y) of a pane's plotting area.
pub(super) type Pixels = (Range<i32>, Range<i32>);

/// The chart context of a pane whose axes are `X` and `Y`.
type Ctx<'a, 'b, X, Y> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<Keyed<X>, Keyed<Y>>>;

/// Draws one plot in `area` with the given y-label area and x-label area
/// (px), `colours` the colour bar's range; returns the plotting area's pixel
/// range.
pub(super) fn pane(
    area: &Area<'_>,
    a: &Axes,
    series: &[Series],
    colours: Option<(f64, f64)>,
    labels: (i32, i32),
) -> anyhow::Result<Pixels> {
    let (x0, x1, y0, y1) = (a.x.0, a.x.1, a.y.0, a.y.1);
    let lin = |lo: f64, hi: f64| RangedCoordf64::from(lo..hi);
    let log = |lo: f64, hi: f64| -> LogCoord<f64> { (lo..hi).log_scale().into() };
    let (xt, yt) = (&a.xt, &a.yt);
    match (a.x_log, a.y_log) {
        (true, true) => draw(
            area,
            a,
            series,
            colours,
            labels,
            keyed(log(x0, x1), xt),
            keyed(log(y0, y1), yt),
        ),
        (true, false) => draw(
            area,
            a,
            series,
            colours,
            labels,
            keyed(log(x0, x1), xt),
            keyed(lin(y0, y1), yt),
        ),
        (false, true) => draw(
            area,
            a,
            series,
            colours,
            labels,
            keyed(lin(x0, x1), xt),
            keyed(log(y0, y1), yt),
        ),
        (false, false) => draw(
            area,
            a,
            series,
            colours,
            labels,
            keyed(lin(x0, x1), xt),
            keyed(lin(y0, y1), yt),
        ),
    }
}

/// [`pane`] on axes of a given kind (linear or log, each).
fn draw<X, Y>(
    area: &Area<'_>,
    a: &Axes,
    series: &[Series],
    colours: Option<(f64, f64)>,
    (y_label, x_label): (i32, i32),
    x: Keyed<X>,
    y: Keyed<Y>,
) -> anyhow::Result<Pixels>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let err = |e| anyhow::anyhow!("{e:?}");
    // The last x tick's label, centred on it, stays inside the area (the
    // legend panel starts at its right edge).
    let right = a.xl.last().map_or(0, |l| widest([l]) / 2 + 6).max(8);
    let mut ctx = ChartBuilder::on(area)
        .margin(8)
        .margin_right(right)
        .x_label_area_size(x_label)
        .y_label_area_size(y_label)
        .build_cartesian_2d(x, y)
        .map_err(err)?;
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
    for s in drawing_order(series) {
        draw_series(&mut ctx, a, s, colours)?;
    }
    Ok(ctx.plotting_area().get_pixel_range())
}

/// Clouds of circles first, then lines widest first (a thick curve under
/// the thin ones, a line over the points it runs along), then the single
/// marks (squares, triangles) on top.
fn drawing_order(series: &[Series]) -> Vec<&Series> {
    let mut order: Vec<&Series> = series.iter().collect();
    order.sort_by_key(|s| match s.mark {
        Mark::Circle | Mark::Ring => (0, 0),
        Mark::Square | Mark::Triangle => (2, 0),
        m => (1, u32::MAX - m.width().unwrap_or(0)),
    });
    order
}

/// Draws one series: a line in runs between the points it cannot draw
/// (not finite, or not positive on a log axis), or a marker at each point
/// it can, coloured by its value on the colour bar if it has values.
fn draw_series<X, Y>(
    ctx: &mut Ctx<'_, '_, X, Y>,
    a: &Axes,
    s: &Series,
    colours: Option<(f64, f64)>,
) -> anyhow::Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let err = |e| anyhow::anyhow!("{e:?}");
    let colour = s.look.colour();
    let keep = |(x, y): (f64, f64)| {
        x.is_finite() && y.is_finite() && (!a.x_log || x > 0.0) && (!a.y_log || y > 0.0)
    };
    // A line's runs between the points it cannot draw.
    let runs = || {
        s.points
            .split(|p| !keep(*p))
            .filter(|r| !r.is_empty())
            .map(|r| r.to_vec())
    };
    let w = s.mark.width().unwrap_or(MIN_LINE);
    if s.dots && s.mark.width().is_some() {
        draw_dots(ctx, s, &keep, colour)?;
    }
    match s.mark {
        Mark::Solid(_) => {
            for r in runs() {
                ctx.draw_series(LineSeries::new(r, colour.stroke_width(w)))
                    .map_err(err)?;
            }
        }
        Mark::Dashed | Mark::Dotted => {
            let (dash, gap) = if s.mark == Mark::Dashed {
                (10, 6)
            } else {
                (2, 5)
            };
            for r in runs() {
                ctx.draw_series(DashedLineSeries::new(r, dash, gap, colour.stroke_width(w)))
                    .map_err(err)?;
            }
        }
        _ => {
            let marked: Vec<(usize, (f64, f64))> = s
                .points
                .iter()
                .copied()
                .enumerate()
                .filter(|(_, p)| keep(*p))
                .collect();
            let point_colour = |i: usize| match (&s.values, colours) {
                (Some(v), Some((lo, hi))) => {
                    colour_map((v.get(i).copied().unwrap_or(f64::NAN) - lo) / (hi - lo))
                }
                _ => colour,
            };
            draw_marks(ctx, s.mark, &marked, point_colour)?;
        }
    }
    Ok(())
}

/// The dot (radius, px) at each point of a line with dots.
const DOT: u32 = 3;

/// A line's dots, one at each point it can draw.
fn draw_dots<X, Y>(
    ctx: &mut Ctx<'_, '_, X, Y>,
    s: &Series,
    keep: &dyn Fn((f64, f64)) -> bool,
    colour: RGBColor,
) -> anyhow::Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    ctx.draw_series(
        s.points
            .iter()
            .copied()
            .filter(|p| keep(*p))
            .map(|p| Circle::new(p, DOT, colour.filled())),
    )
    .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    Ok(())
}

/// Draws a marker of kind `mark` at each of the `marked` points (with
/// their indices), each in its `colour`.
fn draw_marks<X, Y>(
    ctx: &mut Ctx<'_, '_, X, Y>,
    mark: Mark,
    marked: &[(usize, (f64, f64))],
    colour: impl Fn(usize) -> RGBColor,
) -> anyhow::Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let err = |e| anyhow::anyhow!("{e:?}");
    match mark {
        Mark::Circle => {
            ctx.draw_series(
                marked
                    .iter()
                    .map(|&(i, p)| Circle::new(p, 5, colour(i).filled())),
            )
            .map_err(err)?;
        }
        Mark::Ring => {
            ctx.draw_series(
                marked
                    .iter()
                    .map(|&(i, p)| Circle::new(p, 5, colour(i).stroke_width(MIN_LINE))),
            )
            .map_err(err)?;
        }
        Mark::Square => {
            ctx.draw_series(marked.iter().map(|&(i, p)| {
                EmptyElement::at(p) + Rectangle::new([(-6, -6), (6, 6)], colour(i).filled())
            }))
            .map_err(err)?;
        }
        Mark::Triangle => {
            ctx.draw_series(
                marked
                    .iter()
                    .map(|&(i, p)| TriangleMarker::new(p, 9, colour(i).filled())),
            )
            .map_err(err)?;
        }
        Mark::Solid(_) | Mark::Dashed | Mark::Dotted => {}
    }
    Ok(())
}
