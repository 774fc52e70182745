//! The colour bar of a third objective: its colour map, the range it spans
//! over the values of a chart's series, and its drawing in the legend.

use super::chart::Series;
use super::layout::{Area, LEGEND_CHARS, LINE, MIN_LINE, lines, widest, wrap};
use super::ticks::{axis_labels, ticks};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The bar's height (px).
const BAR_HEIGHT: i32 = 150;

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

/// A colour bar's range over the values of `series`.
pub(super) fn colour_range(series: &[&Series]) -> Option<(f64, f64)> {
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

/// Ticks and labels of a colour bar over [lo, hi].
fn bar_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<String>) {
    let t = ticks(lo, hi, false);
    let l = axis_labels(&t, false);
    (t, l)
}

/// The colour bar's height (px) under the legend's entries: a gap, its
/// wrapped label, the bar and a margin.
pub(super) fn bar_height(label: &str) -> i32 {
    10 + LINE * wrap(label, LEGEND_CHARS).len() as i32 + 8 + BAR_HEIGHT + 10
}

/// The colour bar's width (px) over [lo, hi]: its label or the bar with
/// its tick labels, whichever is wider.
pub(super) fn bar_width(label: &str, (lo, hi): (f64, f64)) -> i32 {
    let ticks = widest(bar_ticks(lo, hi).1);
    widest(wrap(label, LEGEND_CHARS)).max(35 + ticks)
}

/// Draws the colour bar from `y` down: its label, then a vertical bar, the
/// largest value on top, with ticks on its right.
pub(super) fn draw_bar(
    panel: &Area<'_>,
    label: &str,
    (lo, hi): (f64, f64),
    mut y: i32,
    style: &TextStyle,
) -> anyhow::Result<()> {
    let err = |e| anyhow::anyhow!("{e:?}");
    let label = wrap(label, LEGEND_CHARS);
    lines(panel, &label, (6, y), style)?;
    y += LINE * label.len() as i32 + 8;
    let (h, x0, x1) = (BAR_HEIGHT, 8, 26);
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
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_map_runs_dark_to_light() {
        let lum = |c: RGBColor| 0.3 * c.0 as f64 + 0.59 * c.1 as f64 + 0.11 * c.2 as f64;
        let v: Vec<f64> = (0..=10).map(|i| lum(colour_map(i as f64 / 10.0))).collect();
        assert!(v.windows(2).all(|w| w[1] > w[0]), "{v:?}");
    }
}
