//! What the search kinds' figures of design variables share (a front's
//! variables along it, the parallel coordinates of a front or a sweep): the
//! free variables with their symbols and study ranges, the words naming
//! the variables those figures leave out (fixed by the study, or inert and
//! fixed at their range's midpoint), and a model's words on a figure.

use super::DesignSpace;
use crate::plot::{ParallelAxis, VARIABLE_SYMBOLS, limit_words, road_note, tick_label};
use crate::problem::{ModelKind, VARIABLES, Variable};
use suspension::{Blend, Design};

/// A variable the search moves, with its study range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeVariable {
    /// Its index in [`VARIABLES`].
    pub index: usize,
    /// Its symbol on figures (`δ`).
    pub symbol: &'static str,
    /// Its lower bound.
    pub lo: f64,
    /// Its upper bound.
    pub hi: f64,
}

/// The five variables of a design, in [`VARIABLES`]' order.
fn values(d: &Design) -> [f64; 5] {
    [d.delta(), d.chi(), d.varsigma(), d.u_h(), d.xi()]
}

impl FreeVariable {
    /// Its value in `d`.
    pub fn of(&self, d: &Design) -> f64 {
        values(d)[self.index]
    }

    /// Its value in `d` normalised to its range: 0 at the lower bound, 1
    /// at the upper.
    pub fn normalised(&self, d: &Design) -> f64 {
        ParallelAxis::new(self.symbol, self.lo, self.hi).at(self.of(d))
    }

    /// Its axis in parallel coordinates: its symbol, its bounds at the ends.
    pub fn axis(&self) -> ParallelAxis {
        ParallelAxis::new(self.symbol, self.lo, self.hi)
    }

    /// Its legend entry with its range: `δ (0.3 to 5)`.
    pub fn name(&self) -> String {
        format!(
            "{} ({} to {})",
            self.symbol,
            tick_label(self.lo),
            tick_label(self.hi)
        )
    }
}

impl DesignSpace {
    /// Which problem a figure shows, in its title's words: the paper's
    /// method, the paper's problem held physically, the physical problem.
    pub fn problem_words(&self) -> &'static str {
        let blended = self.model.blend() != Blend::None;
        match (
            blended,
            self.problem.feasible_in.contains(&ModelKind::Linear),
        ) {
            (true, false) => "the paper's method (P(H)-blended model, limits held in it only)",
            (true, true) => {
                "the paper's problem held physically (P(H)-blended objectives, limits also in the linear model)"
            }
            (false, _) => "the physical problem (linear model)",
        }
    }

    /// The first notes under a figure of the space: the road, and the
    /// model with the models its constraints are held in.
    pub fn road_and_model_notes(&self) -> [String; 2] {
        let blend = self.model.blend();
        let blended = blend != Blend::None;
        [
            road_note(self.model.road()),
            format!(
                "model: {}; constraints held in {}",
                crate::report::blend_words(blend),
                self.problem
                    .feasible_in
                    .iter()
                    .map(|m| model_words(*m, blended))
                    .collect::<Vec<_>>()
                    .join(" and ")
            ),
        ]
    }

    /// A note per constraint: `limit: …` in words with its unit (relative
    /// limits: each scenario's own when the space has scenarios).
    pub fn limit_notes(&self) -> Vec<String> {
        self.constraints
            .iter()
            .zip(&self.problem.constraints)
            .map(|(c, limit)| {
                format!(
                    "limit: {}",
                    limit_words(
                        limit.metric,
                        c.relative_to.map(|_| c.max),
                        c.max_si,
                        !self.scenarios.is_empty()
                    )
                )
            })
            .collect()
    }

    /// The variables the search moves, in [`VARIABLES`]' order.
    pub fn free_variables(&self) -> Vec<FreeVariable> {
        self.problem
            .variables
            .iter()
            .enumerate()
            .filter_map(|(index, v)| match *v {
                Variable::Range(lo, hi) => Some(FreeVariable {
                    index,
                    symbol: VARIABLE_SYMBOLS[index],
                    lo,
                    hi,
                }),
                Variable::Fixed(_) => None,
            })
            .collect()
    }

    /// The notes of a figure of the free variables naming those it leaves
    /// out: the ones the study fixes, and the inert ones (given a range no
    /// objective or constraint depends on, fixed at its midpoint), with why.
    pub fn left_out_notes(&self) -> Vec<String> {
        let mut fixed = Vec::new();
        let mut inert: Vec<(&str, Vec<String>)> = Vec::new();
        for (i, v) in self.problem.variables.iter().enumerate() {
            let Variable::Fixed(value) = *v else {
                continue;
            };
            let named = format!("{}\u{a0}{}", VARIABLE_SYMBOLS[i], tick_label(value));
            if !self.inert.contains(&VARIABLES[i]) {
                fixed.push(named);
                continue;
            }
            let why = super::inert::inert_words(VARIABLES[i], &self.problem);
            match inert.iter_mut().find(|(w, _)| *w == why) {
                Some((_, names)) => names.push(named),
                None => inert.push((why, vec![named])),
            }
        }
        let mut notes = Vec::new();
        if !fixed.is_empty() {
            notes.push(format!(
                "fixed by the study, not drawn: {}",
                fixed.join(", ")
            ));
        }
        for (why, names) in inert {
            notes.push(format!(
                "inert, not drawn: {} ({why}), {} at its range's midpoint",
                names.join(", "),
                if names.len() == 1 {
                    "fixed"
                } else {
                    "each fixed"
                }
            ));
        }
        notes
    }
}

/// A model's words on a figure: the P(H)-blended model (the study's, with
/// `blended`), the linear model, the time domain.
pub fn model_words(m: ModelKind, blended: bool) -> &'static str {
    match m {
        ModelKind::Model if blended => "the P(H)-blended model",
        ModelKind::Model | ModelKind::Linear => "the linear model",
        ModelKind::TimeDomain => "the time domain",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_free_variable_reads_a_design_and_names_its_range() {
        let v = FreeVariable {
            index: 4,
            symbol: "ξ",
            lo: 0.1,
            hi: 0.6,
        };
        let d = Design::paper();
        assert_eq!(v.of(&d), d.xi());
        assert!((v.normalised(&d) - (d.xi() - 0.1) / 0.5).abs() < 1e-15);
        assert_eq!(v.name(), "ξ (0.1 to 0.6)");
        assert_eq!(v.axis().range, (0.1, 0.6));
    }
}
