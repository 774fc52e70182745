//! SVG figures (plotters, SVG backend only: no fonts or system libraries).
//! A kind builds its [`Chart`]s from its typed result (the front, a
//! design's responses, the PSDs: `kinds/*/charts.rs`); this module only
//! draws them, and holds the words every figure shares.
//!
//! One idea a file: `chart` (what a kind fills in), `look` (colours and
//! marks), `ticks` (ranges, round ticks, their labels), `layout` (sizes,
//! text, where everything goes), `legend` and `colour_bar` (the right-hand
//! panel), `pane` (one plot drawn), `parallel` (parallel coordinates, drawn
//! in place of a plot), `render` (the SVG document), `words` (metric axes,
//! limits, notes, the variables' symbols), `band` (spectra thinned for
//! drawing).
//!
//! Every figure has the same layout, at report scale (800 px wide, 15 px
//! text: 8.5 pt when shown 16 cm wide): the title on top, the plot (and an
//! optional lower plot on the same x axis) on the left, the legend in a
//! panel on the right as wide as its longest entry (so no legend ever
//! covers data), the notes under both; axes labelled in words with units
//! ([`metric_axis`]), ticks at round values (1, 2, 5 × 10ⁿ, or decades on
//! log axes) in one format per axis ([`axis_labels`]), and one Okabe–Ito
//! colour per configuration in every figure ([`Look`]; a value on a colour
//! bar takes the bar's sequential scale, [`colour_map`], and designs that
//! break a limit light grey, [`INFEASIBLE`]).

mod band;
mod chart;
mod colour_bar;
mod layout;
mod legend;
mod look;
mod pane;
mod parallel;
mod render;
mod ticks;
mod words;

pub use band::band_average;
pub use chart::{Chart, Lower, Series};
pub use colour_bar::colour_map;
pub use layout::{MIN_LINE, TEXT_PX, WIDTH, text_width};
pub use look::{INFEASIBLE, Look, Mark, OKABE_ITO};
pub use parallel::{Parallel, ParallelAxis, ParallelLine};
pub use render::svg;
pub use ticks::{axis_labels, tick_label, ticks};
pub use words::{
    Over, VARIABLE_SYMBOLS, design_note, limit_words, metric_axis, road_note, short_axis,
    unit_words,
};

use crate::output::write_atomic;
use anyhow::Context;
use std::path::{Path, PathBuf};

/// A figure: its file name in the plot directory and the chart.
pub struct Figure {
    /// File name, e.g. `front.svg`.
    pub file: String,
    /// The chart.
    pub chart: Chart,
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
