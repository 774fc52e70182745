//! The evaluation and time budgets beside the observer.

use super::*;

/// The run's limits beside the observer: the wall-time limit interrupts
/// like the observer does (and is remembered), the evaluation budget is
/// checked between batches ([`Limits::spent`]).
pub(super) struct Limits<'a> {
    inner: &'a dyn Observer,
    deadline: Option<std::time::Instant>,
    timed_out: std::sync::atomic::AtomicBool,
    max_evaluations: Option<usize>,
}

impl<'a> Limits<'a> {
    pub(super) fn new(settings: &Settings, inner: &'a dyn Observer) -> Self {
        Self {
            inner,
            deadline: settings
                .max_seconds
                .filter(|s| s.is_finite() && *s >= 0.0)
                .map(|s| std::time::Instant::now() + std::time::Duration::from_secs_f64(s)),
            timed_out: std::sync::atomic::AtomicBool::new(false),
            max_evaluations: settings.max_evaluations,
        }
    }

    /// True when the evaluation budget is spent.
    pub(super) fn spent<P: Problem>(&self, space: &Space<P>) -> bool {
        self.max_evaluations
            .is_some_and(|m| space.evaluations() >= m)
    }

    /// Why a stage stops taking work, if it must: a budget, a limit or
    /// the observer.
    pub(super) fn stop<P: Problem>(&self, space: &Space<P>) -> Option<Reason> {
        if self.interrupted() {
            Some(self.interrupted_stop())
        } else if self.spent(space) {
            Some(Reason::EvaluationBudget)
        } else {
            None
        }
    }

    /// The stop an interruption means: the time limit or the observer.
    pub(super) fn interrupted_stop(&self) -> Reason {
        if self.timed_out.load(std::sync::atomic::Ordering::Relaxed) {
            Reason::TimeLimit
        } else {
            Reason::Interrupted
        }
    }

    pub(super) fn termination<P: Problem>(&self, space: &Space<P>) -> Reason {
        if self.timed_out.load(std::sync::atomic::Ordering::Relaxed) {
            Reason::TimeLimit
        } else if self.inner.interrupted() {
            Reason::Interrupted
        } else if self.spent(space) {
            Reason::EvaluationBudget
        } else {
            Reason::Completed
        }
    }
}

impl Observer for Limits<'_> {
    fn stage(&self, name: &str, total: usize) {
        self.inner.stage(name, total)
    }
    fn advance(&self, n: usize) {
        self.inner.advance(n)
    }
    fn interrupted(&self) -> bool {
        if self.inner.interrupted() {
            return true;
        }
        match self.deadline {
            Some(d) if std::time::Instant::now() >= d => {
                self.timed_out
                    .store(true, std::sync::atomic::Ordering::Relaxed);
                true
            }
            _ => false,
        }
    }
    fn finish(&self) {
        self.inner.finish()
    }
}
