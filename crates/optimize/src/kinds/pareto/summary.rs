//! The terminal summary of a front: its size and the work, the spacing
//! reached, the hypervolume, then a table of its points (the traditional
//! reference first) and the verdicts' counts.

use super::Pareto;
use super::report::{Hypervolume, ParetoOutput, Stopped};

/// Width of an objective's column in the table.
const COLUMN: usize = 16;

impl Pareto {
    /// The summary: the front's size, work and spacing, the warnings, the
    /// hypervolume, the table of points, the objectives' ranges, the
    /// verdicts and the binding scenarios.
    pub(super) fn summary_text(&self, out: &ParetoOutput) -> String {
        let Some(hv) = &out.hypervolume else {
            return format!(
                "no feasible design among {} samples; front empty\n",
                self.settings.samples
            );
        };
        let mut s = work_lines(out);
        push_spacing(&mut s, out);
        for w in &out.warnings {
            s.push_str(&format!("warning: {w}\n"));
        }
        self.push_hypervolume(&mut s, hv);
        self.push_heading(&mut s);
        push_rows(&mut s, out);
        s.push_str(&crate::verdict::objective_ranges(
            &self.space.problem,
            out.front.iter().map(|p| (&p.objectives, &p.verdict)),
        ));
        s.push_str(
            &out.verdicts
                .summary("points", self.space.problem.has_separate_linear_model()),
        );
        s.push_str(&crate::kinds::search::binding_summary(
            &self.space,
            out.front.iter().filter_map(|p| p.binding_scenario.as_ref()),
        ));
        s.push_str(&format!("{} evaluations\n", out.evaluations));
        s
    }

    /// The hypervolume's line: its value, the reference point and where
    /// the reference comes from.
    fn push_hypervolume(&self, s: &mut String, hv: &Hypervolume) {
        let metrics: Vec<suspension::Metric> = self.space.problem.objectives.clone();
        let sig = crate::report::sig5;
        s.push_str(&format!(
            "hypervolume {} {} against the reference point ({}){}\n",
            sig(hv.value),
            crate::report::unit_product(metrics.iter().map(|m| m.unit())),
            metrics
                .iter()
                .zip(&hv.reference_point)
                .map(|(m, v)| {
                    let u = crate::report::unit_words(m.unit());
                    format!("{} {} {u}", m.name(), sig(*v))
                })
                .collect::<Vec<_>>()
                .join(", "),
            if hv.reference_given {
                ", as the study gives it"
            } else {
                ", the front's worst values + 10 % of its range"
            }
        ));
    }

    /// The table's heading: objectives in the study's model, the design,
    /// the physical verdicts; then the traditional reference's row.
    fn push_heading(&self, s: &mut String) {
        let metrics: Vec<suspension::Metric> = self.space.problem.objectives.clone();
        let sig = crate::report::sig5;
        let var = |v: f64| crate::report::sig(v, 4);
        // Objectives in the study's model, the design, and the verdict of the
        // physical models; the traditional reference first.
        let width = COLUMN;
        s.push_str(&format!(
            "objectives in the study's model ({}); constraints judged in the physical models:\n",
            crate::report::blend_words(self.space.model.blend())
        ));
        s.push_str(&format!("{:>5} ", "#"));
        for m in &metrics {
            s.push_str(&format!(
                "{:>width$} ",
                format!("{} ({})", m.name(), crate::report::unit_words(m.unit()))
            ));
        }
        s.push_str(&format!(
            "{:>8} {:>8} {:>8} {:>8} {:>8}  {:<22} {}\n",
            "delta", "chi", "varsigma", "u_h", "xi", "linear model", "time domain"
        ));
        // The traditional car's objectives, aggregated over the scenarios
        // as the front's are.
        let r = &self.space.reference;
        s.push_str(&format!("{:>5} ", "ref"));
        for v in self.space.reference_objectives() {
            s.push_str(&format!("{:>width$} ", sig(v)));
        }
        s.push_str(&format!(
            "{:>8} {:>8} {:>8} {:>8} {:>8}  traditional car at ξ = {}{}\n",
            "–",
            "–",
            "–",
            "–",
            var(r.xi),
            var(r.xi),
            self.space
                .aggregate_words()
                .map_or(String::new(), |a| format!(", {a} over the scenarios"))
        ));
    }
}

/// The front's size with the refinement's runs, and the work in total
/// and per front point.
fn work_lines(out: &ParetoOutput) -> String {
    let r = &out.refinement;
    let mut s = format!(
        "front: {} points ({} subproblems, {} SQP runs: {} converged, {} polished by Nelder-Mead, {} ended without a feasible point)\n",
        out.front.len(),
        r.subproblems,
        r.runs,
        r.converged,
        r.polished,
        r.failed
    );
    let pp = &out.per_point;
    s.push_str(&format!(
        "work: {} evaluations ({} for finite-difference gradients), {} SQP iterations, {} QPs; per front point {:.1}, {:.1}, {:.1}, {:.1}\n",
        out.evaluations,
        r.gradient_evaluations,
        r.iterations,
        r.qps,
        pp.evaluations,
        pp.gradient_evaluations,
        pp.iterations,
        pp.qps
    ));
    s
}

/// The spacing reached (or not refined) and why the refinement stopped.
fn push_spacing(s: &mut String, out: &ParetoOutput) {
    let names = &out.objectives;
    let sp = &out.spacing;
    let stopped = sp.stopped.code();
    if sp.stopped == Stopped::ExplorationOnly {
        s.push_str("spacing: not refined (exploration only)\n");
    } else if names.len() == 2 {
        s.push_str(&format!(
            "spacing: widest gap {:.2} % of the range (target {:.2} %, {} points asked){}; stopped: {stopped}\n",
            100.0 * sp.achieved,
            100.0 * sp.target,
            sp.points_target,
            if sp.discontinuities.is_empty() {
                String::new()
            } else {
                format!(
                    ", {}",
                    crate::report::count(
                        sp.discontinuities.len(),
                        "discontinuity",
                        "discontinuities"
                    )
                )
            },
        ));
    } else {
        s.push_str(&format!(
            "spacing: widest distance to a nearest neighbour {:.2} % of the range ({} grid points asked); stopped: {stopped}\n",
            100.0 * sp.achieved,
            sp.points_target,
        ));
    }
}

/// The table's rows: at most 40, evenly spread over the front with both
/// ends.
fn push_rows(s: &mut String, out: &ParetoOutput) {
    let width = COLUMN;
    let sig = crate::report::sig5;
    let var = |v: f64| crate::report::sig(v, 4);
    // At most 40 rows, evenly spread over the front with both ends.
    let n = out.front.len();
    let rows: Vec<usize> = if n <= 40 {
        (0..n).collect()
    } else {
        let mut v: Vec<usize> = (0..40).map(|k| k * (n - 1) / 39).collect();
        v.dedup();
        v
    };
    for &i in &rows {
        let f = &out.front[i];
        let d = &f.design;
        s.push_str(&format!("{i:>5} "));
        for v in f.objective_values() {
            s.push_str(&format!("{:>width$} ", sig(v)));
        }
        let td = f
            .verdict
            .time_domain
            .as_ref()
            .map_or_else(|| "not simulated".to_string(), |t| t.cell());
        s.push_str(&format!(
            "{:>8} {:>8} {:>8} {:>8} {:>8}  {:<22} {}\n",
            var(d.delta()),
            var(d.chi()),
            var(d.varsigma()),
            var(d.u_h()),
            var(d.xi()),
            f.verdict.linear.cell(),
            td
        ));
    }
    if rows.len() < n {
        s.push_str(&format!(
            "  ({} of {n} points shown, evenly spread; the result file has every one)\n",
            rows.len()
        ));
    }
}
