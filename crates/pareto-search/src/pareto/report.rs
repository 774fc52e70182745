//! What a search returns: the front and its spacing, the refinement's
//! work, a shard's explored piece, and why a front cannot be searched.

use super::*;

/// What the refinement did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RefinementCounts {
    /// Subproblems solved (the ends included).
    pub subproblems: usize,
    /// SQP runs (starts).
    pub runs: usize,
    /// Runs whose SQP converged on its own (to a feasible point or, from
    /// an infeasible start, to a least-violating one).
    pub converged: usize,
    /// Runs the Nelder–Mead polish improved (they may also count as
    /// converged or failed: the three counts overlap).
    pub polished: usize,
    /// Runs that could not start or ended without a feasible point.
    pub failed: usize,
    /// SQP iterations, over every run.
    pub iterations: usize,
    /// QPs solved (Clarabel), over every run.
    pub qps: usize,
    /// Jacobians computed, over every run.
    pub gradients: usize,
    /// Evaluations taken by finite differences for those Jacobians (part of
    /// the run's evaluations).
    pub gradient_evaluations: usize,
}

/// The spacing of a front.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Spacing {
    /// The spacing asked for (fraction of each objective's range).
    pub target: f64,
    /// The widest gap between neighbours, discontinuities aside (k ≥ 3:
    /// between the solutions of neighbouring reference points).
    pub achieved: f64,
    /// The points asked for.
    pub points_target: usize,
    /// Discontinuities of the front: (first objective at the gap's ends;
    /// k ≥ 3: at the ends of each lattice edge that is one).
    pub discontinuities: Vec<[f64; 2]>,
    /// Why the refinement stopped.
    pub stopped: Reason,
}

/// A searched front.
#[derive(Debug, Clone)]
pub struct Run<T> {
    /// The feasible non-dominated points, sorted by the first objective.
    pub front: Vec<Point<T>>,
    /// Points of the sampled front (feasible, non-dominated samples).
    pub sampled_front: usize,
    /// The refinement's work.
    pub refinement: RefinementCounts,
    /// The spacing reached.
    pub spacing: Spacing,
    /// Evaluations of the problem.
    pub evaluations: usize,
    /// Evaluations the problem refused (dropped): how many, the first few.
    pub refused: Refused,
    /// Things the user should know (a tiny front, coinciding ends).
    pub warnings: Vec<String>,
    /// Whether every stage ran.
    pub termination: Reason,
}

/// A piece of the exploration sample, explored alone (a shard).
#[derive(Debug, Clone)]
pub struct Explored<T> {
    /// The piece's feasible points no other of its points dominates
    /// ([`crate::front::nondominated_exact`]), in lexicographic order.
    pub front: Vec<Point<T>>,
    /// Evaluations of the problem.
    pub evaluations: usize,
    /// Evaluations the problem refused (dropped): how many, the first few.
    pub refused: Refused,
    /// Whether every point was evaluated.
    pub termination: Reason,
}

/// Why a front cannot be searched at all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A front needs at least two objectives ([`crate::minimise`] takes one).
    #[error("a Pareto front needs at least 2 objectives; the problem declares {objectives}")]
    TooFewObjectives {
        /// The objectives declared.
        objectives: usize,
    },
    /// The problem's evaluations do not have the shape it declares.
    #[error("the problem's evaluations returned {returned} {what} where {expected} were expected")]
    Shape {
        /// "objectives" or "constraints".
        what: &'static str,
        /// Declared ([`Problem::objectives`]) or the first evaluation's count.
        expected: usize,
        /// Returned.
        returned: usize,
    },
    /// A setting is outside what the search accepts.
    #[error("settings: {0}")]
    Settings(#[from] SettingsError),
    /// [`explore`]'s range is empty or reaches beyond the sample.
    #[error("sample points {start}..{end} are not a piece of a sample of {samples}")]
    Range {
        /// The range's start.
        start: usize,
        /// Its end.
        end: usize,
        /// The sample's size (`samples`).
        samples: usize,
    },
}

/// [`Error::Shape`] when the space has seen an evaluation of the wrong shape.
pub(super) fn shape_error<P: Problem>(space: &Space<P>) -> Option<Error> {
    space
        .mismatch()
        .map(|(what, expected, returned)| Error::Shape {
            what,
            expected,
            returned,
        })
}
