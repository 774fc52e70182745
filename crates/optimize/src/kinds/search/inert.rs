//! Inert variables: the design variables no metric of a problem depends on,
//! by the model's structure, and the words that say why. A range given to
//! one is fixed at its midpoint (the search would wander along a flat
//! direction) and listed in the result's `inert_variables`.

use crate::problem::{Configuration, SuspensionProblem, VARIABLES, Variable};
use suspension::Blend;

/// The variables no metric depends on: everything but ξ for the
/// traditional car, u_h without the P(H) blend (or with the exact spectrum,
/// which has none), χ with an undamped tyre (ch = χ·cu = 0).
fn inert_variables(
    configuration: Configuration,
    blend: Blend,
    exact: bool,
    cu: f64,
) -> Vec<&'static str> {
    if configuration == Configuration::Traditional {
        return vec!["delta", "chi", "varsigma", "u_h"];
    }
    let mut out = Vec::new();
    if cu == 0.0 {
        out.push("chi");
    }
    if exact || blend == Blend::None {
        out.push("u_h");
    }
    out
}

/// Fixes each inert variable given as a range at the range's midpoint (or,
/// `Inert::Keep`, leaves it free) and returns their names, in
/// [`VARIABLES`]' order (`cu` the tyre damping of the study's vehicle,
/// N·s/m).
pub(super) fn fix_inert(
    variables: &mut [Variable],
    keep: Inert,
    configuration: Configuration,
    blend: Blend,
    exact: bool,
    cu: f64,
) -> Vec<&'static str> {
    let mut inert = Vec::new();
    for name in inert_variables(configuration, blend, exact, cu) {
        let i = VARIABLES.iter().position(|v| *v == name).unwrap_or(0);
        if let Variable::Range(lo, hi) = variables[i] {
            if keep == Inert::Fix {
                variables[i] = Variable::Fixed(0.5 * (lo + hi));
            }
            inert.push(VARIABLES[i]);
        }
    }
    inert
}

/// What a design space does with an inert variable given as a range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inert {
    /// Fixes it at its range's midpoint (a search would wander along a
    /// flat direction).
    Fix,
    /// Leaves it free (a sensitivity study shows its indices are zero).
    Keep,
}

/// Why a variable is inert (the conditions of [`inert_variables`]).
#[derive(Clone, Copy)]
enum Cause {
    /// The traditional configuration has no HVRS.
    Traditional,
    /// χ with an undamped tyre.
    UndampedTyre,
    /// u_h without the blend.
    NoBlend,
}

/// Why variable `v` is inert in problem `p`.
fn cause(v: &str, p: &SuspensionProblem) -> Cause {
    if p.configuration == Configuration::Traditional {
        Cause::Traditional
    } else if v == "chi" {
        Cause::UndampedTyre
    } else {
        Cause::NoBlend
    }
}

/// Why variable `v` is inert in problem `p` (the terminal's warning).
pub fn inert_reason(v: &str, p: &SuspensionProblem) -> &'static str {
    match cause(v, p) {
        Cause::Traditional => "the traditional configuration has no HVRS",
        Cause::UndampedTyre => "the tyre has no damping, so ch = chi·cu = 0",
        Cause::NoBlend => "u_h enters only the paper's P(H) blend, and the blend is off",
    }
}

/// The same in a figure's words (symbols, not identifiers).
pub(super) fn inert_words(v: &str, p: &SuspensionProblem) -> &'static str {
    match cause(v, p) {
        Cause::Traditional => "the traditional configuration has no HVRS",
        Cause::UndampedTyre => "the tyre has no damping, so the HVRS damping c_h = χ·c_u is zero",
        Cause::NoBlend => "u_h enters only the paper's P(H) blend, which this model does not apply",
    }
}
