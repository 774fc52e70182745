//! The terminal summary of a simulation: the first rows' powers and
//! accelerations, their ride beside them, what the file holds besides,
//! and the energy warnings.

use super::Simulate;
use super::report::{DesignRun, SimulateOutput};
use crate::plot::tick_label;

/// Rows of the summary table at most (the result file has every design).
pub(super) const SUMMARY_ROWS: usize = 20;

impl Simulate {
    /// The summary: the powers and the ride of the first rows, then what
    /// the result file holds besides and the energy warnings.
    pub(super) fn summary_text(&self, out: &SimulateOutput) -> String {
        let mut s = self.powers_heading();
        // The ride beside it: road holding, rattle space, the HVRS's travel.
        let mut ride = ride_heading();
        for (k, r) in out.first.iter().enumerate() {
            push_row(&mut s, &mut ride, out.start + k, r);
        }
        if !out.first.is_empty() {
            s.push_str(&ride);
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
