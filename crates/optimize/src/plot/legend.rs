//! The legend panel right of the plots: each series' sample and wrapped
//! name, then the colour bar (if any); the panel's size, so that it is as
//! wide as its longest line and no legend ever covers data.

use super::chart::Chart;
use super::colour_bar::{bar_height, bar_width, colour_map, draw_bar};
use super::layout::{
    Area, LEGEND_CHARS, LINE, MIN_LINE, SAMPLE, TEXT_PX, font, lines, widest, wrap,
};
use super::look::Mark;
use plotters::prelude::*;

/// The legend's lines, series by series.
fn legend_lines(chart: &Chart) -> Vec<Vec<String>> {
    chart
        .series
        .iter()
        .map(|s| wrap(&s.name, LEGEND_CHARS))
        .collect()
}

/// Draws the legend (and the colour bar) in the right-hand panel, from
/// `top`.
pub(super) fn legend(
    chart: &Chart,
    panel: &Area<'_>,
    top: i32,
    colours: Option<(f64, f64)>,
) -> anyhow::Result<()> {
    let style = TextStyle::from(font(TEXT_PX)).color(&BLACK);
    let mut y = top + 6;
    for (s, names) in chart.series.iter().zip(legend_lines(chart)) {
        let colour = match (&s.values, colours) {
            (Some(_), Some(_)) => colour_map(0.5),
            _ => s.look.colour(),
        };
        // The sample sits on the first line's middle.
        sample(panel, s.mark, colour, y + LINE / 2 - 2)?;
        if s.dots {
            panel
                .draw(&Circle::new(
                    (SAMPLE / 2, y + LINE / 2 - 2),
                    3,
                    colour.filled(),
                ))
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        }
        lines(panel, &names, (SAMPLE, y), &style)?;
        y += LINE * names.len() as i32 + 7;
    }
    if let (Some(label), Some(range)) = (&chart.colour_bar, colours) {
        draw_bar(panel, label, range, y + 10, &style)?;
    }
    Ok(())
}

/// Draws a series' sample, its line or marker, in the legend's strip at
/// height `c` (px).
fn sample(panel: &Area<'_>, mark: Mark, colour: RGBColor, c: i32) -> anyhow::Result<()> {
    let err = |e| anyhow::anyhow!("{e:?}");
    let (x0, x1) = (6, SAMPLE - 6);
    let mid = (x0 + x1) / 2;
    let fill = colour.filled();
    let w = mark.width().unwrap_or(MIN_LINE);
    match mark {
        Mark::Solid(_) => panel
            .draw(&PathElement::new(
                vec![(x0, c), (x1, c)],
                colour.stroke_width(w),
            ))
            .map_err(err)?,
        Mark::Dashed | Mark::Dotted => {
            let (dash, step) = if mark == Mark::Dashed {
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
    Ok(())
}

/// The legend panel's height (px): a line per line of each entry, 7 px
/// between entries, and the colour bar.
pub(super) fn legend_height(chart: &Chart) -> i32 {
    let entries: i32 = legend_lines(chart)
        .iter()
        .map(|l| LINE * l.len() as i32 + 7)
        .sum();
    let bar = chart.colour_bar.as_deref().map_or(0, bar_height);
    6 + entries + bar
}

/// The legend panel's width (px): its widest line, the sample strip and a
/// margin.
pub(super) fn legend_width(chart: &Chart, colours: Option<(f64, f64)>) -> i32 {
    let names = widest(legend_lines(chart).iter().flatten());
    let bar = match (&chart.colour_bar, colours) {
        (Some(label), Some(range)) => bar_width(label, range),
        _ => 0,
    };
    (SAMPLE + names).max(6 + bar) + 12
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::{Look, Series};

    fn chart(names: &[&str], bar: Option<&str>) -> Chart {
        Chart {
            series: names
                .iter()
                .map(|n| Series::line(Look::Traditional, n, vec![(0.0, 1.0), (1.0, 2.0)]))
                .collect(),
            colour_bar: bar.map(String::from),
            ..Chart::default()
        }
    }

    #[test]
    fn the_panel_is_as_wide_as_its_longest_line() {
        // "traditional": 11 characters at 9 px, after the 40 px sample, and
        // a 12 px margin.
        assert_eq!(
            legend_width(&chart(&["traditional"], None), None),
            40 + 99 + 12
        );
        // A long name wraps at 26 characters: its longer line counts.
        let long = chart(&["HVRS, P(H) blend (velocity): total"], None);
        assert_eq!(
            legend_lines(&long),
            vec![vec!["HVRS, P(H) blend", "(velocity): total"]]
        );
        assert_eq!(legend_width(&long, None), 40 + 153 + 12);
        // A colour bar's label wider than the names widens the panel.
        let bar = chart(&["s"], Some("third objective (W)"));
        assert_eq!(legend_width(&bar, Some((0.0, 1.0))), 6 + 171 + 12);
        // Without values to colour there is no bar to make room for.
        assert_eq!(legend_width(&bar, None), 40 + 9 + 12);
    }

    #[test]
    fn the_panel_is_as_tall_as_its_entries() {
        // 6 px on top, then per entry a 19 px line per line and 7 px after.
        assert_eq!(legend_height(&chart(&["a", "b"], None)), 6 + 2 * (19 + 7));
        let long = chart(&["HVRS, P(H) blend (velocity): total"], None);
        assert_eq!(legend_height(&long), 6 + 2 * 19 + 7);
        // The colour bar: a gap, its label's line, the 150 px bar, margins.
        let bar = chart(&["s"], Some("third objective (W)"));
        assert_eq!(legend_height(&bar), 6 + 26 + 10 + 19 + 8 + 150 + 10);
    }
}
