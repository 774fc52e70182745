//! Progress on the terminal (indicatif bars, hidden off a terminal and with
//! `--quiet`) and Ctrl-C, as the engine's [`Observer`](pareto_search::Observer).

/// Progress bars and the Ctrl-C flag.
pub struct Progress {
    bar: indicatif::ProgressBar,
}

impl Progress {
    /// A bar (hidden with `quiet`, and when stderr is not a terminal).
    pub fn new(quiet: bool) -> Self {
        Self {
            bar: if quiet {
                indicatif::ProgressBar::hidden()
            } else {
                indicatif::ProgressBar::new(0)
            },
        }
    }
}

impl pareto_search::Observer for Progress {
    fn stage(&self, name: &str, total: usize) {
        self.bar.set_length(total as u64);
        self.bar.set_position(0);
        if let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
            "{name:<12} {{bar:30}} {{pos}}/{{len}} {{elapsed}}"
        )) {
            self.bar.set_style(style);
        }
    }
    fn advance(&self, n: usize) {
        self.bar.inc(n as u64);
        // A stage whose work grows as it goes (a front's refinement) raises
        // its total: the count never runs past it.
        if self
            .bar
            .length()
            .is_some_and(|len| self.bar.position() > len)
        {
            self.bar.set_length(self.bar.position());
        }
    }
    fn interrupted(&self) -> bool {
        crate::interrupt::interrupted()
    }
    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
