//! The terminal summary of a simulation: the first rows' powers and
//! accelerations, their ride beside them, their comfort as ISO 2631-1
//! reads it, what the file holds besides, and the energy warnings.

use super::Simulate;
use super::report::{DesignRun, SimulateOutput};
use crate::plot::tick_label;
use suspension::TimeMetrics;
use suspension::comfort::{CREST_FACTOR_LIMIT, comfort_reading};

/// Rows of the summary table at most (the result file has every design).
pub(super) const SUMMARY_ROWS: usize = 20;

impl Simulate {
    /// The summary: the powers and the ride of the first rows, then what
    /// the result file holds besides and the energy warnings.
    pub(super) fn summary_text(&self, out: &SimulateOutput) -> String {
        let mut s = self.powers_heading();
        // The ride beside it: road holding, rattle space, the HVRS's travel.
        let mut ride = ride_heading();
        // And the comfort: a_w, its Annex C band, VDV, MTVV, crest factor.
        let mut comfort = comfort_heading();
        for (k, r) in out.first.iter().enumerate() {
            push_row(&mut s, &mut ride, out.start + k, r);
            push_comfort_row(&mut comfort, out.start + k, r);
        }
        if !out.first.is_empty() {
            s.push_str(&ride);
            s.push_str(&comfort);
        }
        s.push_str(&self.summary_tail(out));
        s
    }

    /// The powers table's heading: what is measured, then its two lines.
    fn powers_heading(&self) -> String {
        let hvrs = format!("HVRS, {}", self.element.label());
        let mut s = format!(
            "time domain, {}; the traditional car beside the {hvrs}\n{:>5} | {:>21} | {:>21} | {:>32} | {:>10}\n",
            self.measured_words(),
            "#",
            "total power (W)",
            "accel_rms (m/s^2)",
            "HVRS powers (W)",
            "energy"
        );
        s.push_str(&format!(
            "{:>5} | {:>10} {:>10} | {:>10} {:>10} | {:>10} {:>10} {:>10} | {:>10}\n",
            "", "trad", "hvrs", "trad", "hvrs", "shock abs.", "tyre", "HVRS damp.", "residual"
        ));
        s
    }

    /// What follows the tables: the rows left to the result file, the
    /// scenarios, the energy warnings.
    fn summary_tail(&self, out: &SimulateOutput) -> String {
        let mut s = String::new();
        let rows = if self.scenarios.is_empty() {
            "designs"
        } else {
            "scenario-design rows"
        };
        if out.written.0 > out.first.len() {
            s.push_str(&format!(
                "  ... {} more {rows} in the result file\n",
                out.written.0 - out.first.len()
            ));
        }
        if !self.scenarios.is_empty() {
            s.push_str(&format!(
                "  {} scenarios, rows scenario by scenario; one hardware per design (designed on the study's vehicle)\n",
                self.scenarios.len()
            ));
        }
        let (warned, shown) = &out.energy_warnings;
        for (row, w) in shown {
            s.push_str(&format!("warning: row {row}: {w}\n"));
        }
        if *warned > 0 {
            let which = if *warned == out.written.0 {
                format!("all {warned}")
            } else {
                format!("{warned} of {}", out.written.0)
            };
            s.push_str(&format!(
                "warning: the energy balance does not close in {which} rows written (each row's `warnings` says so)\n"
            ));
        }
        s
    }

    /// What the summary says is measured: one road period after the
    /// warm-up, or a measured record's window after it.
    fn measured_words(&self) -> String {
        let warmup = tick_label(self.config.warmup_s);
        let windows: Vec<f64> = self
            .cases
            .iter()
            .filter_map(|c| {
                let (_, m) = c.measured.as_ref()?;
                Some(self.window_s(c.profile.road.speed(), m))
            })
            .collect();
        match windows.first() {
            None => format!(
                "one road period ({} s) after the {warmup} s warm-up",
                tick_label(self.profile.duration_s)
            ),
            Some(w) if windows.iter().all(|x| (x - w).abs() <= 1e-9 * w.abs()) => format!(
                "the measured profile driven once: {} s measured after the {warmup} s warm-up",
                crate::report::sig(*w, 4)
            ),
            Some(_) => format!(
                "each scenario's measured profile driven once: the time after the {warmup} s \
                 warm-up measured (its profile.duration_s)"
            ),
        }
    }
}

/// The ride table's heading: dynamic load, deflection, the HVRS's stroke.
fn ride_heading() -> String {
    format!(
        "{:>5} | {:>21} | {:>21} | {:>20}\n{:>5} | {:>10} {:>10} | {:>10} {:>10} | {:>20}\n",
        "#",
        "dyn_load_rms (–)",
        "deflection_rms (m)",
        "HVRS stroke peak (m)",
        "",
        "trad",
        "hvrs",
        "trad",
        "hvrs",
        "hvrs"
    )
}

/// The comfort table's heading: what it reads and the crest factor's rule.
fn comfort_heading() -> String {
    format!(
        "comfort, ISO 2631-1: the sprung acceleration weighted by Wk (a_w, its Annex C band), \
         VDV, MTVV (1 s running RMS); a crest factor above {CREST_FACTOR_LIMIT} says the basic \
         RMS method is not enough and VDV is the measure to read\n\
         {:>5} | {:>21} | {:>21} | {:>21} | {:>21} | comfort (Annex C)\n\
         {:>5} | {:>10} {:>10} | {:>10} {:>10} | {:>10} {:>10} | {:>10} {:>10} |\n",
        "#",
        "a_w (m/s^2)",
        "VDV (m/s^1.75)",
        "MTVV (m/s^2)",
        "crest factor (–)",
        "",
        "trad",
        "hvrs",
        "trad",
        "hvrs",
        "trad",
        "hvrs",
        "trad",
        "hvrs"
    )
}

/// The Annex C band of a_w (m/s²) in words.
fn band(a_w: f64) -> String {
    comfort_reading(a_w).map_or_else(|_| format!("no band for {a_w}"), |r| r.words())
}

/// Row `i`'s line in the comfort table: both cars' a_w, VDV, MTVV and
/// crest factor, a_w's bands, and, where a crest factor exceeds
/// [`CREST_FACTOR_LIMIT`], the standard's rule in the line.
fn push_comfort_row(comfort: &mut String, i: usize, r: &DesignRun) {
    let sig = crate::report::sig5;
    match r {
        DesignRun::Simulated {
            scenario,
            traditional: t,
            hvrs: h,
            ..
        } => {
            let tail = scenario
                .as_ref()
                .map_or(String::new(), |name| format!(" | {name}"));
            let peaky: Vec<&str> = [("traditional", t), ("HVRS", h)]
                .into_iter()
                .filter(|(_, m): &(&str, &TimeMetrics)| m.crest_factor_wk > CREST_FACTOR_LIMIT)
                .map(|(name, _)| name)
                .collect();
            let rule = if peaky.is_empty() {
                String::new()
            } else {
                format!(
                    "; crest factor above {CREST_FACTOR_LIMIT} ({}): the basic RMS method is not \
                     enough, VDV is the measure to read",
                    peaky.join(" and ")
                )
            };
            comfort.push_str(&format!(
                "{:>5} | {:>10} {:>10} | {:>10} {:>10} | {:>10} {:>10} | {:>10} {:>10} | \
                 trad {}, hvrs {}{rule}{tail}\n",
                i,
                sig(t.accel_wk_rms),
                sig(h.accel_wk_rms),
                sig(t.vdv_wk),
                sig(h.vdv_wk),
                sig(t.mtvv_wk),
                sig(h.mtvv_wk),
                crate::report::sig(t.crest_factor_wk, 3),
                crate::report::sig(h.crest_factor_wk, 3),
                band(t.accel_wk_rms),
                band(h.accel_wk_rms),
            ));
        }
        DesignRun::Infeasible { scenario, .. } => {
            let tail = scenario
                .as_ref()
                .map_or(String::new(), |name| format!(" | {name}"));
            comfort.push_str(&format!("{i:>5} | infeasible{tail}\n"));
        }
    }
}

/// Row `i`'s line in the powers table `s` and in the ride table `ride`.
fn push_row(s: &mut String, ride: &mut String, i: usize, r: &DesignRun) {
    let sig = crate::report::sig5;
    let (DesignRun::Simulated { scenario, .. } | DesignRun::Infeasible { scenario, .. }) = r;
    let tail = scenario
        .as_ref()
        .map_or(String::new(), |name| format!(" | {name}"));
    match r {
        DesignRun::Simulated {
            traditional: t,
            hvrs: h,
            ..
        } => {
            s.push_str(&format!(
                "{:>5} | {:>10} {:>10} | {:>10} {:>10} | {:>10} {:>10} {:>10} | {:>10}{tail}\n",
                i,
                sig(t.power_total),
                sig(h.power_total),
                sig(t.accel_rms),
                sig(h.accel_rms),
                sig(h.power_damper),
                sig(h.power_tyre),
                sig(h.power_hvrs),
                crate::report::sig(h.energy_residual, 2)
            ));
            ride.push_str(&format!(
                "{:>5} | {:>10} {:>10} | {:>10} {:>10} | {:>20}{tail}\n",
                i,
                sig(t.dyn_load_rms),
                sig(h.dyn_load_rms),
                sig(t.deflection_rms),
                sig(h.deflection_rms),
                sig(h.hvrs_stroke_peak)
            ));
        }
        DesignRun::Infeasible { infeasible, .. } => {
            s.push_str(&format!("{i:>5} | infeasible: {infeasible}{tail}\n"));
            ride.push_str(&format!("{i:>5} | infeasible{tail}\n"));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use suspension::Design;

    fn run(crest_t: f64, crest_h: f64) -> DesignRun {
        let m = |a_w: f64, crest: f64| TimeMetrics {
            accel_wk_rms: a_w,
            vdv_wk: 3.0,
            mtvv_wk: 0.9,
            crest_factor_wk: crest,
            ..TimeMetrics::default()
        };
        DesignRun::Simulated {
            scenario: None,
            design: Design::paper(),
            traditional: m(0.55, crest_t),
            hvrs: m(0.2, crest_h),
            spectra: None,
            warnings: Vec::new(),
        }
    }

    /// The comfort line names a_w's bands, both where they overlap, and the
    /// crest-factor rule only where a crest factor exceeds 9 (at 9 the basic
    /// method still suffices), naming which car.
    #[test]
    fn the_comfort_line_gives_the_bands_and_the_crest_factor_rule() {
        let mut s = String::new();
        push_comfort_row(&mut s, 3, &run(4.0, 9.0));
        assert!(
            s.contains(
                "trad a little uncomfortable to fairly uncomfortable, hvrs not uncomfortable\n"
            ),
            "{s}"
        );
        assert!(!s.contains("VDV is the measure"), "{s}");
        let mut s = String::new();
        push_comfort_row(&mut s, 3, &run(4.0, 9.5));
        assert!(
            s.contains(
                "; crest factor above 9 (HVRS): the basic RMS method is not enough, \
                 VDV is the measure to read"
            ),
            "{s}"
        );
        let mut s = String::new();
        push_comfort_row(&mut s, 3, &run(12.0, 9.5));
        assert!(s.contains("(traditional and HVRS)"), "{s}");
        assert!(s.contains("12.0"), "{s}");
    }
}
