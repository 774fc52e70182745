//! How a front is searched: [`Settings`], validated when built.

use super::*;

/// How a front is searched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Exploration sample size (scrambled Sobol points).
    pub samples: usize,
    /// Seed of the scrambling.
    pub seed: u64,
    /// Sampled starts per subproblem (besides the neighbours).
    pub starts: usize,
    /// Front points aimed at.
    pub points: usize,
    /// Largest gap allowed between neighbours, as a fraction of the front's
    /// range in each objective (Chebyshev). Two objectives: between
    /// neighbours along the front (`None`: 0.01). k ≥ 3: between the
    /// solutions of neighbouring reference points of the lattice (`None`:
    /// twice the lattice's own spacing, 2/H, so that only holes are filled).
    pub spacing: Option<f64>,
    /// Most subproblems solved, as a multiple of `points` (at least 8).
    pub budget: usize,
    /// Most evaluations of the problem (`None`: no limit). Checked between
    /// batches of subproblems: a run may overshoot by one batch.
    pub max_evaluations: Option<usize>,
    /// Most wall time, s (`None`: no limit). Checked before every
    /// evaluation; a run cut by it is not reproducible.
    pub max_seconds: Option<f64>,
    /// The SQP's settings.
    pub sqp: sqp::Settings,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            samples: 16384,
            seed: 1,
            starts: 2,
            points: 100,
            spacing: None,
            budget: 4,
            max_evaluations: None,
            max_seconds: None,
            sqp: sqp::Settings::default(),
        }
    }
}

impl Settings {
    /// The spacing a run of k objectives aims at: `spacing`, or by default
    /// 0.01 for two objectives and 2/H for k ≥ 3 (H the divisions of the
    /// smallest Das–Dennis lattice with `points` points).
    pub fn spacing_target(&self, k: usize) -> f64 {
        self.spacing.unwrap_or(if k == 2 {
            0.01
        } else {
            2.0 / simplex::divisions(self.points, k) as f64
        })
    }

    /// Checks every value ([`run`] and [`explore`] call it first): 1 ≤
    /// `samples` ≤ 2³² (the Sobol index's range), `starts`, `budget` ≥ 1,
    /// `points` ≥ 2, 0 < `spacing` < 1, `max_evaluations` ≥ 2, `max_seconds`
    /// > 0, and the SQP's ([`sqp::Settings::validate`], as `sqp.…`).
    pub fn validate(&self) -> Result<(), SettingsError> {
        sample_count(self.samples)?;
        for (field, v) in [("starts", self.starts), ("budget", self.budget)] {
            require(v >= 1, field, v, "must be at least 1")?;
        }
        require(
            self.points >= 2,
            "points",
            self.points,
            "must be at least 2 (the front's ends)",
        )?;
        if let Some(v) = self.spacing {
            require(
                v > 0.0 && v < 1.0,
                "spacing",
                v,
                "must be above 0 and below 1 (a fraction of each objective's range)",
            )?;
        }
        if let Some(v) = self.max_evaluations {
            require(
                v >= 2,
                "max_evaluations",
                v,
                "must be at least 2 (the exploration takes at most half)",
            )?;
        }
        if let Some(v) = self.max_seconds {
            require(
                v.is_finite() && v > 0.0,
                "max_seconds",
                v,
                "must be a number of seconds above 0",
            )?;
        }
        self.sqp.validate().map_err(|e| e.within("sqp"))
    }
}

builder!(
    /// Builds validated [`Settings`]:
    /// `pareto::Settings::builder().samples(4096).points(50).build()?`.
    Settings => SettingsBuilder {
        samples: usize,
        seed: u64,
        starts: usize,
        points: usize,
        spacing: Option<f64>,
        budget: usize,
        max_evaluations: Option<usize>,
        max_seconds: Option<f64>,
        sqp: sqp::Settings,
    }
);
