//! Why the engine stopped a piece of work: one typed reason for an SQP run,
//! a front's refinement and a whole run, each with its words (after argmin's
//! `TerminationReason`).
//!
//! A run's [`Reason`] ([`crate::pareto::Run::termination`]) says whether every
//! stage ran; a refinement's ([`crate::pareto::Spacing::stopped`]) why it
//! stopped adding points; an SQP run's ([`crate::sqp::Outcome::status`]) how
//! its iterations ended. [`Reason::code`] is the stable snake-case name a
//! result spells (and, with the `serde` feature, serialises as);
//! [`Reason::text`] the words for a person.

use crate::qp::QpError;

/// Why the engine stopped a piece of work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reason {
    /// Every stage ran to its end.
    Completed,
    /// The observer asked to stop; the result holds what was found so far.
    Interrupted,
    /// The evaluation budget (`max_evaluations`) was spent; the result
    /// holds what was found so far.
    EvaluationBudget,
    /// The wall-time limit (`max_seconds`) passed; the result holds what was
    /// found so far.
    TimeLimit,
    /// A front: every gap within the spacing and at least the points asked
    /// for.
    SpacingMet,
    /// A front: the remaining gaps are discontinuities (their subproblems
    /// return nothing between their ends).
    OnlyDiscontinuities,
    /// A front: the subproblem budget (`budget` × `points`) ran out first.
    SubproblemBudget,
    /// A front: no sampled point could be evaluated.
    NothingEvaluated,
    /// A front: no feasible point was found (samples and SQP from the
    /// least-violating samples).
    NoFeasiblePoint,
    /// An SQP run: the step length fell below its tolerance, or the QP
    /// predicted no further reduction at a feasible point.
    Converged,
    /// An SQP run: feasible, and its last accepted steps together lowered
    /// the objective by less than `reduction_tolerance`·10³ (relative): a
    /// kink or a flat valley the quasi-Newton model crawls along.
    Stalled,
    /// An SQP run: the iteration limit was reached.
    IterationLimit,
    /// An SQP run: rejected steps shrank the trust region below its minimum
    /// (a kink).
    TrustRegionCollapsed,
    /// An SQP run: a QP subproblem could not be solved.
    QpFailed(QpError),
    /// An SQP run: the gradient could not be evaluated at an accepted point.
    GradientFailed,
}

impl Reason {
    /// The stable snake-case name results use.
    pub fn code(&self) -> &'static str {
        match self {
            Reason::Completed => "completed",
            Reason::Interrupted => "interrupted",
            Reason::EvaluationBudget => "evaluation_budget",
            Reason::TimeLimit => "time_limit",
            Reason::SpacingMet => "spacing_met",
            Reason::OnlyDiscontinuities => "only_discontinuities",
            // "budget": the name results have always used.
            Reason::SubproblemBudget => "budget",
            Reason::NothingEvaluated => "nothing_evaluated",
            Reason::NoFeasiblePoint => "no_feasible_point",
            Reason::Converged => "converged",
            Reason::Stalled => "stalled",
            Reason::IterationLimit => "iteration_limit",
            Reason::TrustRegionCollapsed => "trust_region_collapsed",
            Reason::QpFailed(_) => "qp_failed",
            Reason::GradientFailed => "gradient_failed",
        }
    }

    /// What it means, in words.
    pub fn text(&self) -> &'static str {
        match self {
            Reason::Completed => "every stage ran to its end",
            Reason::Interrupted => "interrupted: the result holds what was found so far",
            Reason::EvaluationBudget => {
                "the evaluation budget was spent: the result holds what was found so far"
            }
            Reason::TimeLimit => "the time limit passed: the result holds what was found so far",
            Reason::SpacingMet => "every gap within the spacing, with the points asked for",
            Reason::OnlyDiscontinuities => {
                "the gaps left are discontinuities of the front (nothing between their ends)"
            }
            Reason::SubproblemBudget => "the subproblem budget ran out first",
            Reason::NothingEvaluated => "no sampled design could be evaluated",
            Reason::NoFeasiblePoint => {
                "no feasible design found (samples and SQP from the least-violating samples)"
            }
            Reason::Converged => "converged",
            Reason::Stalled => {
                "stalled: feasible, and the last steps lowered the objective by almost nothing"
            }
            Reason::IterationLimit => "the iteration limit was reached",
            Reason::TrustRegionCollapsed => {
                "rejected steps shrank the trust region below its minimum (a kink)"
            }
            Reason::QpFailed(_) => "a QP subproblem could not be solved",
            Reason::GradientFailed => "the gradient could not be evaluated at an accepted point",
        }
    }

    /// The work stopped on a limit or an interruption before its own end
    /// (the result holds what was found so far).
    pub fn cut_short(&self) -> bool {
        matches!(
            self,
            Reason::Interrupted
                | Reason::EvaluationBudget
                | Reason::TimeLimit
                | Reason::SubproblemBudget
        )
    }

    /// An SQP run ended at a point it accepts as a local solution.
    pub fn converged(&self) -> bool {
        matches!(self, Reason::Converged | Reason::Stalled)
    }

    /// The QP error, when a QP failed.
    pub fn qp_error(&self) -> Option<&QpError> {
        match self {
            Reason::QpFailed(e) => Some(e),
            _ => None,
        }
    }
}

impl std::fmt::Display for Reason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Reason::QpFailed(e) => write!(f, "{}: {e}", self.text()),
            _ => f.write_str(self.text()),
        }
    }
}

/// Serialised as its [`Reason::code`].
#[cfg(feature = "serde")]
impl serde::Serialize for Reason {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.code())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_distinct_and_snake_case() {
        let all = [
            Reason::Completed,
            Reason::Interrupted,
            Reason::EvaluationBudget,
            Reason::TimeLimit,
            Reason::SpacingMet,
            Reason::OnlyDiscontinuities,
            Reason::SubproblemBudget,
            Reason::NothingEvaluated,
            Reason::NoFeasiblePoint,
            Reason::Converged,
            Reason::Stalled,
            Reason::IterationLimit,
            Reason::TrustRegionCollapsed,
            Reason::QpFailed(QpError::NotSolved(crate::qp::SolverOutcome::MaxIterations)),
            Reason::GradientFailed,
        ];
        let codes: std::collections::BTreeSet<&str> = all.iter().map(Reason::code).collect();
        assert_eq!(codes.len(), all.len());
        for c in codes {
            assert!(
                c.chars().all(|ch| ch.is_ascii_lowercase() || ch == '_'),
                "{c}"
            );
        }
        for r in &all {
            assert!(!r.text().is_empty());
        }
    }

    #[cfg(feature = "serde")]
    #[test]
    fn serialised_as_the_code() {
        let r = Reason::QpFailed(QpError::NotSolved(crate::qp::SolverOutcome::NumericalError));
        assert_eq!(serde_json::to_string(&r).unwrap(), "\"qp_failed\"");
        assert_eq!(
            serde_json::to_string(&Reason::SubproblemBudget).unwrap(),
            "\"budget\""
        );
    }
}
