//! Parallel coordinates (as pymoo's PCP and Dakota's studies draw them):
//! one vertical axis per quantity (a design variable over its study range,
//! a metric over the designs drawn), one polyline per design across them,
//! coloured by its value on the colour bar, or light grey (a design that
//! breaks a limit) beneath the coloured ones. Each axis has its two ends
//! labelled in its own units and its name under it; a label or name that
//! would touch a neighbour's goes a row further out (as many rows as the
//! words need, up to [`MAX_ROWS`]).

use super::colour_bar::colour_map;
use super::layout::{Area, LINE, MIN_LINE, PLOT_HEIGHT, TEXT_PX, font, widest, wrap};
use super::look::INFEASIBLE;
use super::ticks::axis_labels;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// An axis name is wrapped at this many characters.
const NAME_CHARS: usize = 14;
/// The shortest an axis is drawn (px).
const MIN_AXIS: i32 = 240;
/// The lines' opacity: grey ones, coloured ones (many lines overlap).
const OPACITY: (f64, f64) = (0.5, 0.75);

/// One vertical axis.
#[derive(Debug, Clone, PartialEq)]
pub struct ParallelAxis {
    /// Its name, under it (`δ`, `suspension power (W)`).
    pub name: String,
    /// The values at its lower and upper ends, in the quantity's units.
    pub range: (f64, f64),
}

impl ParallelAxis {
    /// An axis from `lo` up to `hi` (a variable's bounds).
    pub fn new(name: &str, lo: f64, hi: f64) -> Self {
        Self {
            name: name.into(),
            range: (lo, hi),
        }
    }

    /// An axis over the finite ones of `values` (a metric over the
    /// designs drawn); over [0, 1] when none is.
    pub fn over(name: &str, values: impl IntoIterator<Item = f64>) -> Self {
        let (lo, hi) = values
            .into_iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        if lo <= hi {
            Self::new(name, lo, hi)
        } else {
            Self::new(name, 0.0, 1.0)
        }
    }

    /// Where `v` sits on the axis, 0 at its lower end and 1 at its upper
    /// (the middle when the axis spans one value; NaN for a value that is
    /// not finite, which breaks a line there).
    pub fn at(&self, v: f64) -> f64 {
        let (lo, hi) = self.range;
        if !v.is_finite() {
            f64::NAN
        } else if hi > lo {
            (v - lo) / (hi - lo)
        } else {
            0.5
        }
    }

    /// Its ends' labels (lower, upper), in one format.
    fn labels(&self) -> [String; 2] {
        let l = axis_labels(&[self.range.0, self.range.1], true);
        [l[0].clone(), l[1].clone()]
    }
}

/// One design's polyline.
#[derive(Debug, Clone, PartialEq)]
pub struct ParallelLine {
    /// Its value on each axis, in the axes' order and units.
    pub values: Vec<f64>,
    /// Its value on the colour bar; `None`: light grey, beneath the
    /// coloured lines (a design that breaks a limit).
    pub colour: Option<f64>,
}

/// Parallel coordinates: the axes and a line per design.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Parallel {
    /// The axes, left to right.
    pub axes: Vec<ParallelAxis>,
    /// The designs.
    pub lines: Vec<ParallelLine>,
}

impl Parallel {
    /// The colour bar's range over the coloured lines' values.
    pub(super) fn colour_range(&self) -> Option<(f64, f64)> {
        let v = self
            .lines
            .iter()
            .filter_map(|l| l.colour)
            .filter(|v| v.is_finite());
        let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        (lo <= hi).then_some((lo, if hi > lo { hi } else { lo + 1.0 }))
    }
}

/// Where the parts of a parallel-coordinates plot go in its area.
struct Geometry {
    /// Each axis's x (px).
    xs: Vec<i32>,
    /// Each axis's end labels (lower, upper).
    labels: Vec<[String; 2]>,
    /// Each axis's row of end labels (0 next to the axis, 1 a line
    /// further out, where it would touch a neighbour's, and so on).
    label_row: Vec<i32>,
    /// Each axis's name, wrapped.
    names: Vec<Vec<String>>,
    /// Each axis's row of names (as the labels').
    name_row: Vec<i32>,
    /// Where each row of names starts under the first (px).
    name_row_y: Vec<i32>,
    /// The axes' upper end (y, px).
    top: i32,
    /// What goes under the axes' lower end: labels and names (px).
    under: i32,
}

/// The gap kept between neighbouring words (px).
const GAP: i32 = 10;

/// The most rows of end labels or names (more would crowd the axes into
/// too little height).
const MAX_ROWS: usize = 4;

/// Each word's row, words `widths` px wide centred at `xs`: the first row
/// where it keeps clear of the last word placed in it (a new row when none
/// is, up to [`MAX_ROWS`]), else the row with the most room.
fn rows(widths: &[i32], xs: &[i32]) -> Vec<i32> {
    // The right end of the last word in each row.
    let mut ends: Vec<i32> = Vec::new();
    widths
        .iter()
        .zip(xs)
        .map(|(&w, &x)| {
            let left = x - w / 2;
            let row = match ends.iter().position(|&e| e + GAP <= left) {
                Some(r) => r,
                None if ends.len() < MAX_ROWS => {
                    ends.push(i32::MIN);
                    ends.len() - 1
                }
                None => (0..ends.len()).min_by_key(|&r| ends[r]).unwrap_or(0),
            };
            ends[row] = x + w - w / 2;
            row as i32
        })
        .collect()
}

/// The layout of `p` in an area `width` px wide.
fn geometry(p: &Parallel, width: i32) -> Geometry {
    let n = p.axes.len().max(1);
    let labels: Vec<[String; 2]> = p.axes.iter().map(ParallelAxis::labels).collect();
    let names: Vec<Vec<String>> = p.axes.iter().map(|a| wrap(&a.name, NAME_CHARS)).collect();
    let lw: Vec<i32> = labels.iter().map(|l| widest(l.iter())).collect();
    let nw: Vec<i32> = names.iter().map(|l| widest(l.iter())).collect();
    let at = |v: &[i32], k: usize| v.get(k).copied().unwrap_or(0);
    let half = |k: usize| at(&lw, k).max(at(&nw, k)) / 2;
    // The first and last axes keep their labels and names on the canvas.
    let (left, right) = (12 + half(0).max(12), 12 + half(n - 1).max(12));
    let xs: Vec<i32> = if n == 1 {
        vec![width / 2]
    } else {
        let spacing = (width - left - right) as f64 / (n - 1) as f64;
        (0..n)
            .map(|k| left + (k as f64 * spacing).round() as i32)
            .collect()
    };
    let (label_row, name_row) = (rows(&lw, &xs), rows(&nw, &xs));
    let lines_in = |row: i32| {
        names
            .iter()
            .zip(&name_row)
            .filter(|(_, r)| **r == row)
            .map(|(l, _)| l.len() as i32)
            .max()
            .unwrap_or(0)
    };
    let name_rows = 1 + name_row.iter().copied().max().unwrap_or(0);
    // Each row of names starts under the one before it, 6 px apart.
    let mut name_row_y = Vec::new();
    let mut names_h = 0;
    for r in 0..name_rows {
        name_row_y.push(names_h);
        names_h += LINE * lines_in(r) + 6;
    }
    names_h -= 6;
    let label_rows = 1 + label_row.iter().copied().max().unwrap_or(0);
    Geometry {
        xs,
        labels,
        label_row,
        names,
        name_row,
        name_row_y,
        top: 12 + LINE * label_rows,
        under: 6 + LINE * label_rows + 8 + names_h + 8,
    }
}

/// The plot height (px) parallel coordinates need in an area `width` px
/// wide: the usual plot's, or more for axes at least [`MIN_AXIS`] long
/// under their labels and names.
pub(super) fn height(p: &Parallel, width: i32) -> i32 {
    let g = geometry(p, width);
    PLOT_HEIGHT.max(g.top + MIN_AXIS + g.under)
}

/// Draws `p` in `area`: the grey lines, the coloured ones (the largest
/// value first, the smallest on top), the axes, their end labels and
/// names; `colours` is the colour bar's range.
pub(super) fn draw_parallel(
    area: &Area<'_>,
    p: &Parallel,
    colours: Option<(f64, f64)>,
) -> anyhow::Result<()> {
    let err = |e| anyhow::anyhow!("{e:?}");
    let (w, h) = area.dim_in_pixel();
    let g = geometry(p, w as i32);
    let bottom = h as i32 - g.under;
    draw_lines(area, p, &g, bottom, colours)?;
    let frame = RGBColor(60, 60, 60);
    for &x in &g.xs {
        for path in [
            vec![(x, g.top), (x, bottom)],
            vec![(x - 4, g.top), (x + 4, g.top)],
            vec![(x - 4, bottom), (x + 4, bottom)],
        ] {
            area.draw(&PathElement::new(path, frame.stroke_width(1)))
                .map_err(err)?;
        }
    }
    draw_words(area, &g, bottom)
}

/// The designs' lines: grey ones first, then the coloured ones, the
/// largest value first.
fn draw_lines(
    area: &Area<'_>,
    p: &Parallel,
    g: &Geometry,
    bottom: i32,
    colours: Option<(f64, f64)>,
) -> anyhow::Result<()> {
    let err = |e| anyhow::anyhow!("{e:?}");
    let mut order: Vec<&ParallelLine> = p.lines.iter().collect();
    // Grey (None) first, then by value, largest first.
    order.sort_by(|a, b| match (a.colour, b.colour) {
        (None, None) => std::cmp::Ordering::Equal,
        (None, Some(_)) => std::cmp::Ordering::Less,
        (Some(_), None) => std::cmp::Ordering::Greater,
        (Some(x), Some(y)) => y.total_cmp(&x),
    });
    let grey = RGBColor(INFEASIBLE.0, INFEASIBLE.1, INFEASIBLE.2).mix(OPACITY.0);
    let length = (bottom - g.top) as f64;
    for line in order {
        let colour = match (line.colour, colours) {
            (Some(v), Some((lo, hi))) => colour_map((v - lo) / (hi - lo)).mix(OPACITY.1),
            (Some(_), None) => colour_map(0.5).mix(OPACITY.1),
            (None, _) => grey,
        };
        let points: Vec<Option<(i32, i32)>> = p
            .axes
            .iter()
            .zip(&g.xs)
            .zip(&line.values)
            .map(|((a, &x), &v)| {
                let t = a.at(v);
                t.is_finite()
                    .then(|| (x, bottom - (t.clamp(0.0, 1.0) * length).round() as i32))
            })
            .collect();
        for run in points.split(Option::is_none) {
            let run: Vec<(i32, i32)> = run.iter().flatten().copied().collect();
            if run.len() >= 2 {
                area.draw(&PathElement::new(run, colour.stroke_width(MIN_LINE)))
                    .map_err(err)?;
            }
        }
    }
    Ok(())
}

/// Each axis's end labels (the upper above it, the lower under it) and its
/// name under the lower labels, each in its row.
fn draw_words(area: &Area<'_>, g: &Geometry, bottom: i32) -> anyhow::Result<()> {
    let err = |e| anyhow::anyhow!("{e:?}");
    let style = TextStyle::from(font(TEXT_PX))
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Top));
    let label_rows = 1 + g.label_row.iter().copied().max().unwrap_or(0);
    for (k, &x) in g.xs.iter().enumerate() {
        let lr = g.label_row[k];
        let [lo, hi] = &g.labels[k];
        let upper = g.top - 6 - LINE * (lr + 1);
        let lower = bottom + 6 + LINE * lr;
        for (text, y) in [(hi, upper), (lo, lower)] {
            area.draw(&Text::new(text.clone(), (x, y), style.clone()))
                .map_err(err)?;
        }
        let y0 = bottom + 6 + LINE * label_rows + 8 + g.name_row_y[g.name_row[k] as usize];
        for (j, l) in g.names[k].iter().enumerate() {
            area.draw(&Text::new(
                l.clone(),
                (x, y0 + LINE * j as i32),
                style.clone(),
            ))
            .map_err(err)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart(axes: usize, name: &str, label: f64) -> Parallel {
        Parallel {
            axes: (0..axes)
                .map(|_| ParallelAxis::new(name, label, 2.0 * label))
                .collect(),
            lines: Vec::new(),
        }
    }

    #[test]
    fn a_value_sits_on_its_axis_from_0_to_1() {
        let a = ParallelAxis::new("δ", 0.3, 5.0);
        assert_eq!(a.at(0.3), 0.0);
        assert_eq!(a.at(5.0), 1.0);
        assert!(a.at(f64::NAN).is_nan());
        // One value: the middle.
        assert_eq!(ParallelAxis::over("x", [2.0, 2.0, f64::NAN]).at(2.0), 0.5);
        assert_eq!(
            ParallelAxis::over("x", [3.0, f64::INFINITY, 1.0]).range,
            (1.0, 3.0)
        );
        // The ends in one format.
        assert_eq!(
            ParallelAxis::new("ς", 0.002, 0.05).labels(),
            ["0.002", "0.05"]
        );
        assert_eq!(
            ParallelAxis::new("s", 1e-4, 0.01).labels(),
            ["10⁻⁴", "10⁻²"]
        );
    }

    #[test]
    fn crowded_labels_and_names_move_a_row_out() {
        // Words 60 px wide 100 px apart: one row; 80 px apart, every
        // second one a row out; a wide one between narrow ones alone.
        assert_eq!(rows(&[60, 60, 60], &[0, 100, 200]), [0, 0, 0]);
        assert_eq!(rows(&[60, 60, 60, 60], &[0, 65, 130, 195]), [0, 1, 0, 1]);
        assert_eq!(rows(&[9, 9, 120, 9], &[0, 70, 140, 210]), [0, 0, 1, 0]);
        // Three short axes across 600 px: one row each.
        let g = geometry(&chart(3, "δ", 0.3), 600);
        assert_eq!(
            (g.label_row.clone(), g.name_row.clone()),
            (vec![0; 3], vec![0; 3])
        );
        // Ten axes with long labels: alternating rows; their longer
        // names: three rows, and no two names in one row touch.
        let g = geometry(&chart(10, "shock-absorber power (W)", 0.02203), 560);
        assert_eq!(g.label_row, [0, 1, 0, 1, 0, 1, 0, 1, 0, 1]);
        assert_eq!(g.name_row, [0, 1, 2, 0, 1, 2, 0, 1, 2, 0]);
        let nw: Vec<i32> = g.names.iter().map(|l| widest(l.iter())).collect();
        for a in 0..10 {
            for b in a + 1..10 {
                if g.name_row[a] == g.name_row[b] {
                    let gap = (g.xs[b] - nw[b] / 2) - (g.xs[a] + nw[a] - nw[a] / 2);
                    assert!(gap >= GAP, "names {a} and {b}: {gap} px apart");
                }
            }
        }
        // Each row of names under the one before it.
        assert_eq!(g.name_row_y, [0, 2 * LINE + 6, 4 * LINE + 12]);
        // More words than rows can hold: the row with the most room.
        assert_eq!(
            rows(&[100; 6], &[0, 10, 20, 30, 40, 50]),
            [0, 1, 2, 3, 0, 1]
        );
        // The first and last axes leave room for their words.
        assert!(g.xs[0] >= 12 + 63 && *g.xs.last().unwrap() <= 560 - 12 - 63);
        // The plot grows to keep the axes long under two rows of names.
        let p = chart(10, "shock-absorber power (W)", 0.02203);
        assert!(height(&p, 560) >= PLOT_HEIGHT);
        assert!(height(&p, 560) - g.top - g.under >= MIN_AXIS);
    }

    #[test]
    fn the_colour_range_spans_the_coloured_lines() {
        let line = |colour| ParallelLine {
            values: vec![1.0],
            colour,
        };
        let p = Parallel {
            axes: vec![ParallelAxis::new("x", 0.0, 1.0)],
            lines: vec![line(Some(3.0)), line(None), line(Some(1.0))],
        };
        assert_eq!(p.colour_range(), Some((1.0, 3.0)));
        let grey = Parallel {
            lines: vec![line(None)],
            ..p
        };
        assert_eq!(grey.colour_range(), None);
    }
}
