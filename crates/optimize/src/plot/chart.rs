//! The chart a kind fills in: its [`Series`], an optional [`Lower`] plot,
//! axis labels (and categorical x ticks, [`Chart::x_ticks`]), notes and
//! colour bar, or parallel coordinates in place of the plot
//! ([`Parallel`]) (what is drawn, not how).

use super::look::{Look, Mark};
use super::parallel::Parallel;

/// One series of a chart.
pub struct Series {
    /// Legend name.
    pub name: String,
    /// Points (x, y); a non-finite point breaks a line there.
    pub points: Vec<(f64, f64)>,
    /// Its colour (by what it shows).
    pub look: Look,
    /// Its line or marker.
    pub mark: Mark,
    /// A value per point that colours it on the chart's colour bar
    /// ([`Chart::colour_bar`]) instead of `look`.
    pub values: Option<Vec<f64>>,
    /// A line with a dot at each of its points.
    pub dots: bool,
}

impl Series {
    /// A solid line 2 px wide.
    pub fn line(look: Look, name: &str, points: Vec<(f64, f64)>) -> Self {
        Self::new(look, Mark::Solid(2), name, points)
    }

    /// A series drawn with `mark`.
    pub fn new(look: Look, mark: Mark, name: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            look,
            mark,
            values: None,
            dots: false,
        }
    }

    /// The same line with a dot at each point.
    pub fn with_dots(mut self) -> Self {
        self.dots = true;
        self
    }

    /// The same series, each point coloured by its value on the colour bar.
    pub fn coloured(mut self, values: Vec<f64>) -> Self {
        self.values = Some(values);
        self
    }
}

/// A second plot under the first, sharing its x axis (a linear y axis).
pub struct Lower {
    /// Its y axis label with unit.
    pub y_label: String,
    /// Its series, drawn as the upper plot's are.
    pub series: Vec<Series>,
}

/// A 2-D chart.
#[derive(Default)]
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
    /// The series: circles and rings drawn first, then lines widest first
    /// (a thick curve under the thin ones), then squares and triangles.
    pub series: Vec<Series>,
    /// Lines of text under the plot (the study's road, model, limits).
    pub notes: Vec<String>,
    /// A second plot under this one, on the same x axis.
    pub lower: Option<Lower>,
    /// The label (with unit) of the colour bar of series with `values`
    /// (or of the parallel coordinates' coloured lines).
    pub colour_bar: Option<String>,
    /// Parallel coordinates drawn in place of the plot (its series then
    /// only name the legend's entries; the axis labels are unused).
    pub parallel: Option<Parallel>,
    /// Categorical x ticks: each (x, label) drawn as a tick at x with its
    /// label (`(0.0, "δ")`, `(1.0, "χ")`, …: bars at 0..d-1 named by
    /// variable) in place of the automatic round ticks, on the upper and
    /// the lower plot. On a linear x axis the range is the ticks with half
    /// the smallest gap between two on either side (each category the same
    /// room: a bar at x ± 0.4 stays inside), widened only for points
    /// further out; on a log axis the range holds every tick. `None`: the
    /// automatic ticks.
    pub x_ticks: Option<Vec<(f64, String)>>,
}
