//! The page: its sizes at report scale, text measured and wrapped at its
//! size, and where the title, plots, legend panel and notes go ([`Page`]).

use super::chart::Chart;
use super::legend::{legend_height, legend_width};
use plotters::prelude::*;

/// The drawing area of a figure.
pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// The canvas width (px): a figure is meant to be shown about 16 cm wide.
pub const WIDTH: u32 = 800;
/// Every text's size (px): 1.875 % of the width, 8.5 pt at 16 cm wide.
pub const TEXT_PX: f64 = 15.0;
/// The title's size (px).
pub(super) const TITLE_PX: f64 = 18.0;
/// A line of text (px).
pub(super) const LINE: i32 = 19;
/// The thinnest line drawn (px).
pub const MIN_LINE: u32 = 2;
/// The plot's height (px) without a lower plot.
pub(super) const PLOT_HEIGHT: i32 = 400;
/// The plot's height (px) with a lower plot.
pub(super) const PLOT_HEIGHT_LOWER: i32 = 520;
/// Legend names are wrapped at this many characters.
pub(super) const LEGEND_CHARS: usize = 26;
/// The legend's sample strip (px).
pub(super) const SAMPLE: i32 = 40;

/// A conservative width (px) of `text` at `px`: 0.6 em a character, wider
/// than sans-serif's average.
pub fn text_width(text: &str, px: f64) -> f64 {
    0.6 * px * text.chars().count() as f64
}

/// plotters writes a font's size divided by 1.24 into the SVG: the size to
/// ask for to get `px`.
pub(super) fn font(px: f64) -> FontDesc<'static> {
    ("sans-serif", px * 1.24).into_font()
}

/// The widest line (px) among `lines` at the text size.
pub(super) fn widest(lines: impl IntoIterator<Item = impl AsRef<str>>) -> i32 {
    lines
        .into_iter()
        .map(|l| text_width(l.as_ref(), TEXT_PX))
        .fold(0.0, f64::max)
        .ceil() as i32
}

/// `text` in lines of at most `width` characters, broken at spaces.
pub(super) fn wrap(text: &str, width: usize) -> Vec<String> {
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
pub(super) fn fits(width: i32, px: f64) -> usize {
    ((width as f64 / (0.6 * px)).floor() as usize).max(10)
}

/// Draws `lines` of text from (x, y) down, `LINE` apart, at `px`.
pub(super) fn lines(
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

/// Where everything of a figure goes: the legend panel's width, the
/// title's lines and height, the plots' height, the notes' lines and the
/// whole page's height (px).
pub(super) struct Page {
    /// The legend panel's width.
    pub(super) panel: i32,
    /// The title, wrapped to the page.
    pub(super) title: Vec<String>,
    /// The title's height.
    pub(super) title_h: i32,
    /// The plots' height (at least the legend's).
    pub(super) plot_h: i32,
    /// The notes, wrapped to the page.
    pub(super) notes: Vec<String>,
    /// The page's height.
    pub(super) height: i32,
}

impl Page {
    /// The layout of `chart`, whose colour bar (if any) spans `colours`.
    pub(super) fn of(chart: &Chart, colours: Option<(f64, f64)>) -> Self {
        let w = WIDTH as i32;
        let panel = legend_width(chart, colours);
        let title = wrap(&chart.title, fits(w - 20, TITLE_PX));
        let title_h = 10 + title.len() as i32 * (TITLE_PX as i32 + 5);
        let plot_h = match (&chart.parallel, &chart.lower) {
            (Some(p), _) => super::parallel::height(p, w - panel),
            (None, Some(_)) => PLOT_HEIGHT_LOWER,
            (None, None) => PLOT_HEIGHT,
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
        Self {
            panel,
            title,
            title_h,
            plot_h,
            notes,
            height: title_h + plot_h + notes_h + 8,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_breaks_at_spaces() {
        assert_eq!(wrap("a bb ccc dddd", 6), vec!["a bb", "ccc", "dddd"]);
    }

    #[test]
    fn the_page_grows_with_its_title_legend_and_notes() {
        let chart = |series: usize, notes: &[&str]| Chart {
            title: "t".into(),
            series: (0..series)
                .map(|i| {
                    crate::plot::Series::line(
                        crate::plot::Look::Traditional,
                        &format!("s{i}"),
                        Vec::new(),
                    )
                })
                .collect(),
            notes: notes.iter().map(|n| n.to_string()).collect(),
            ..Chart::default()
        };
        // One title line (10 px and 23 a line), the 400 px plot, a margin.
        let page = Page::of(&chart(1, &[]), None);
        assert_eq!(
            (page.title_h, page.plot_h, page.height),
            (33, 400, 33 + 400 + 8)
        );
        // A legend taller than the plot makes the plot as tall.
        let page = Page::of(&chart(30, &[]), None);
        assert_eq!(page.plot_h, 6 + 30 * (19 + 7));
        // Notes: 8 px, then a 19 px line each, wrapped to the page.
        let long = "word ".repeat(40);
        let page = Page::of(&chart(1, &["a note", long.trim()]), None);
        // 87 characters a line: 17 four-letter words, so 40 take three lines.
        assert_eq!(page.notes.len(), 4);
        assert_eq!(page.height, 33 + 400 + 8 + 4 * 19 + 8);
    }
}
