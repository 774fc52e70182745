//! Standard test problems with known Pareto fronts, for checking the engine
//! on problems it was not written for.
//!
//! Two objectives, constrained: BNH (Binh & Korn 1997), TNK (Tanaka 1995, a
//! disconnected front), OSY (Osyczka & Kundu 1995, six variables, six
//! constraints, a front of five pieces on different constraint boundaries),
//! SRN (Srinivas & Deb 1994, a front of three pieces) and CONSTR (Deb 2001,
//! two pieces); unconstrained: ZDT1 (Zitzler, Deb & Thiele 2000, 30
//! variables) and Kursawe (1991, a disconnected front without a closed
//! form). Three and four objectives: DTLZ2 (Deb, Thiele, Laumanns & Zitzler,
//! "Scalable test problems for evolutionary multiobjective optimization",
//! 2005) and C2-DTLZ2 (Jain & Deb, IEEE TEVC 18(4), 2014, a front of four
//! patches). Definitions as in Deb, *Multi-Objective Optimization using
//! Evolutionary Algorithms* (2001), and as pymoo 0.6.2 codes them
//! (`pymoo/problems/multi/`, `pymoo/problems/many/`); constraints are
//! rescaled to g ≤ 0 of order one (value/limit − 1), which moves no front.
//!
//! Each problem gives its analytic front sampled densely, so the hypervolume
//! of a found front can be compared with the front's own (same reference
//! point), and where it can, points of its Pareto set.

use super::{Evaluation, Problem, front};
use rayon::prelude::*;
use std::convert::Infallible;
use std::f64::consts::PI;
use std::sync::OnceLock;

mod constrained;
mod dtlz;
mod kursawe;
mod zdt;
pub use constrained::{Bnh, Constr, Osy, Srn, Tnk};
pub use dtlz::{C2Dtlz2, Dtlz2, c2_constraint};
pub use kursawe::{Kursawe, kursawe_front_with};
pub use zdt::Zdt1;

/// A test problem with an analytic front.
pub trait Benchmark: Problem<Payload = (), Error = Infallible> {
    /// Its name.
    fn name(&self) -> &'static str;
    /// The hypervolume reference point (one value per objective).
    fn reference(&self) -> Vec<f64>;
    /// Points of the analytic front, non-dominated, sorted by f1 for two
    /// objectives; `n` sets the density, as each problem says (two
    /// objectives: about `n` points along the front).
    fn analytic_front(&self, n: usize) -> Vec<Vec<f64>>;
    /// The density at which [`Benchmark::analytic_hypervolume`] samples the
    /// front by default.
    fn density(&self) -> usize {
        200_000
    }
    /// The hypervolume of the analytic front: by default that of
    /// [`Benchmark::analytic_front`] at [`Benchmark::density`] (for two
    /// objectives 200 000 points, whose staircase error is below 1e-5
    /// relative); a closed form where there is one.
    fn analytic_hypervolume(&self) -> f64 {
        front::hypervolume(&self.analytic_front(self.density()), &self.reference())
    }
    /// Decision vectors of the Pareto set whose images lie on the analytic
    /// front (density `n` as for the front), where the problem can construct
    /// them; empty otherwise.
    fn pareto_set(&self, _n: usize) -> Vec<Vec<f64>> {
        Vec::new()
    }
}

fn eval(objectives: Vec<f64>, constraints: Vec<f64>) -> Result<Evaluation<()>, Infallible> {
    Ok(Evaluation {
        objectives,
        constraints,
        payload: (),
    })
}

/// The non-dominated subset of `pts`, sorted by f1.
fn non_dominated(pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    non_dominated_with(pts.into_iter().map(|p| (p, ())).collect())
        .into_iter()
        .map(|(p, ())| p)
        .collect()
}

/// The non-dominated subset of two-objective images, each carried with
/// what made it (its decision vector), sorted by f1.
fn non_dominated_with<T>(mut pts: Vec<([f64; 2], T)>) -> Vec<([f64; 2], T)> {
    pts.sort_by(|a, b| a.0[0].total_cmp(&b.0[0]).then(a.0[1].total_cmp(&b.0[1])));
    let mut out: Vec<([f64; 2], T)> = Vec::new();
    for p in pts {
        if out.last().is_none_or(|q| p.0[1] < q.0[1]) {
            out.push(p);
        }
    }
    out
}

fn vecs(pts: Vec<[f64; 2]>) -> Vec<Vec<f64>> {
    pts.into_iter().map(|p| p.to_vec()).collect()
}
