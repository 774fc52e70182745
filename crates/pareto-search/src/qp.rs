//! The QP step of the SQP, solved with Clarabel:
//!
//! ```text
//! minimise ½ pᵀ H p + gᵀ p   subject to   A p ≤ b,   lo ≤ p ≤ hi
//! ```
//!
//! Settings, problem data and results are kept apart, after clarabel.rs:
//! the problem is validated (dimensions, finiteness, lo ≤ hi) before any work.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverError, SolverStatus,
};
use thiserror::Error;

/// A QP in the form above; `h` dense symmetric n×n (row-major), `a` dense m×n.
#[derive(Debug, Clone, PartialEq)]
pub struct Qp {
    /// Hessian (row-major n×n, symmetric positive semidefinite).
    pub h: Vec<f64>,
    /// Linear term.
    pub g: Vec<f64>,
    /// Inequality rows (row-major m×n).
    pub a: Vec<f64>,
    /// Right-hand sides (m).
    pub b: Vec<f64>,
    /// Lower bounds (n).
    pub lo: Vec<f64>,
    /// Upper bounds (n).
    pub hi: Vec<f64>,
}

/// The solution of a [`Qp`].
#[derive(Debug, Clone, PartialEq)]
pub struct QpSolution {
    /// The minimiser.
    pub p: Vec<f64>,
    /// Multipliers of the rows of A (≥ 0).
    pub row_multipliers: Vec<f64>,
    /// Multipliers of the lower and upper bounds (≥ 0).
    pub bound_multipliers: (Vec<f64>, Vec<f64>),
    /// The objective value at p.
    pub objective: f64,
}

/// Why a QP could not be solved.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum QpError {
    /// The data's dimensions disagree: n variables and m rows want h n×n,
    /// a m×n, lo and hi n.
    #[error("QP dimensions: n = {n}, m = {m}: h has {h}, a {a}, lo {lo}, hi {hi}")]
    Dimensions {
        /// Variables (the length of g).
        n: usize,
        /// Rows (the length of b).
        m: usize,
        /// Entries of h.
        h: usize,
        /// Entries of a.
        a: usize,
        /// Entries of lo.
        lo: usize,
        /// Entries of hi.
        hi: usize,
    },
    /// A value is NaN or infinite.
    #[error("QP data: non-finite value {0}")]
    NotFinite(f64),
    /// A lower bound exceeds its upper bound.
    #[error("QP data: bound {index}: lower {lower} above upper {upper}")]
    Bounds {
        /// The variable.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// Clarabel refused the problem before solving (its words).
    #[error("QP solver set-up: {0}")]
    Setup(&'static str),
    /// Clarabel ended without a solution.
    #[error("QP solver: {0}")]
    NotSolved(SolverOutcome),
}

/// How Clarabel ended without a solution (its status, by its name).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverOutcome {
    /// A certificate that the QP has no feasible point.
    PrimalInfeasible,
    /// A certificate that the QP is unbounded below.
    DualInfeasible,
    /// Either certificate at reduced accuracy.
    AlmostInfeasible,
    /// The iteration limit (200) was reached.
    MaxIterations,
    /// Clarabel's time limit (none is set) passed.
    MaxTime,
    /// A numerical error.
    NumericalError,
    /// No progress.
    InsufficientProgress,
    /// Any other status (not run, stopped by a callback).
    Other,
}

impl std::fmt::Display for SolverOutcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self, f)
    }
}

impl From<SolverStatus> for SolverOutcome {
    fn from(s: SolverStatus) -> Self {
        match s {
            SolverStatus::PrimalInfeasible => Self::PrimalInfeasible,
            SolverStatus::DualInfeasible => Self::DualInfeasible,
            SolverStatus::AlmostPrimalInfeasible | SolverStatus::AlmostDualInfeasible => {
                Self::AlmostInfeasible
            }
            SolverStatus::MaxIterations => Self::MaxIterations,
            SolverStatus::MaxTime => Self::MaxTime,
            SolverStatus::NumericalError => Self::NumericalError,
            SolverStatus::InsufficientProgress => Self::InsufficientProgress,
            _ => Self::Other,
        }
    }
}

impl Qp {
    /// Number of variables.
    pub fn n(&self) -> usize {
        self.g.len()
    }

    /// Checks dimensions and values before any work.
    pub fn validate(&self) -> Result<(), QpError> {
        let n = self.n();
        let m = self.b.len();
        if self.h.len() != n * n
            || self.a.len() != m * n
            || self.lo.len() != n
            || self.hi.len() != n
        {
            return Err(QpError::Dimensions {
                n,
                m,
                h: self.h.len(),
                a: self.a.len(),
                lo: self.lo.len(),
                hi: self.hi.len(),
            });
        }
        let all = self
            .h
            .iter()
            .chain(&self.g)
            .chain(&self.a)
            .chain(&self.b)
            .chain(&self.lo)
            .chain(&self.hi);
        if let Some(v) = all.into_iter().find(|v| !v.is_finite()) {
            return Err(QpError::NotFinite(*v));
        }
        if let Some(i) = (0..n).find(|&i| self.lo[i] > self.hi[i]) {
            return Err(QpError::Bounds {
                index: i,
                lower: self.lo[i],
                upper: self.hi[i],
            });
        }
        Ok(())
    }

    /// Solves with Clarabel (interior point; quiet).
    pub fn solve(&self) -> Result<QpSolution, QpError> {
        self.validate()?;
        let n = self.n();
        let m = self.b.len();
        // P: upper triangle, column by column.
        let mut colptr = vec![0];
        let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
        for j in 0..n {
            for i in 0..=j {
                let v = 0.5 * (self.h[i * n + j] + self.h[j * n + i]);
                if v != 0.0 {
                    rowval.push(i);
                    nzval.push(v);
                }
            }
            colptr.push(rowval.len());
        }
        let p = CscMatrix::new(n, n, colptr, rowval, nzval);
        // A stacked: [A; I; −I] p ≤ [b; hi; −lo].
        let rows = m + 2 * n;
        let mut colptr = vec![0];
        let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
        for j in 0..n {
            for i in 0..m {
                let v = self.a[i * n + j];
                if v != 0.0 {
                    rowval.push(i);
                    nzval.push(v);
                }
            }
            rowval.push(m + j);
            nzval.push(1.0);
            rowval.push(m + n + j);
            nzval.push(-1.0);
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(rows, n, colptr, rowval, nzval);
        let mut rhs = self.b.clone();
        rhs.extend(&self.hi);
        rhs.extend(self.lo.iter().map(|v| -v));
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(200)
            .build()
            .map_err(|_| QpError::Setup("settings"))?;
        let cones = [NonnegativeConeT(rows)];
        let mut solver =
            DefaultSolver::new(&p, &self.g, &a, &rhs, &cones, settings).map_err(|e| match e {
                SolverError::BadInputData(why) => QpError::Setup(why),
                _ => QpError::Setup("settings"),
            })?;
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            other => return Err(QpError::NotSolved(other.into())),
        }
        let x = sol.x.clone();
        let objective = 0.5 * quad(&self.h, &x) + dot(&self.g, &x);
        Ok(QpSolution {
            p: x,
            row_multipliers: sol.z[..m].to_vec(),
            bound_multipliers: (sol.z[m + n..].to_vec(), sol.z[m..m + n].to_vec()),
            objective,
        })
    }
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(crate) fn quad(h: &[f64], x: &[f64]) -> f64 {
    let n = x.len();
    (0..n)
        .map(|i| x[i] * (0..n).map(|j| h[i * n + j] * x[j]).sum::<f64>())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unconstrained_minimum_inside_the_box() {
        // ½(2p0² + 4p1²) − 2p0 − 4p1: minimum at (1, 1).
        let qp = Qp {
            h: vec![2.0, 0.0, 0.0, 4.0],
            g: vec![-2.0, -4.0],
            a: vec![],
            b: vec![],
            lo: vec![-10.0, -10.0],
            hi: vec![10.0, 10.0],
        };
        let s = qp.solve().unwrap();
        assert!(
            (s.p[0] - 1.0).abs() < 1e-7 && (s.p[1] - 1.0).abs() < 1e-7,
            "{:?}",
            s.p
        );
    }

    #[test]
    fn active_bound() {
        // Same objective with p0 ≤ 0.5: p = (0.5, 1), bound multiplier 2 − 2·0.5 = 1.
        let qp = Qp {
            h: vec![2.0, 0.0, 0.0, 4.0],
            g: vec![-2.0, -4.0],
            a: vec![],
            b: vec![],
            lo: vec![-10.0, -10.0],
            hi: vec![0.5, 10.0],
        };
        let s = qp.solve().unwrap();
        assert!(
            (s.p[0] - 0.5).abs() < 1e-7 && (s.p[1] - 1.0).abs() < 1e-7,
            "{:?}",
            s.p
        );
        assert!(
            (s.bound_multipliers.1[0] - 1.0).abs() < 1e-6,
            "{:?}",
            s.bound_multipliers
        );
        assert!(s.bound_multipliers.0.iter().all(|z| z.abs() < 1e-6));
    }

    #[test]
    fn active_linear_constraint() {
        // min ½|p|² − p0 − p1 s.t. p0 + p1 ≤ 1: p = (½, ½), multiplier ½.
        let qp = Qp {
            h: vec![1.0, 0.0, 0.0, 1.0],
            g: vec![-1.0, -1.0],
            a: vec![1.0, 1.0],
            b: vec![1.0],
            lo: vec![-10.0, -10.0],
            hi: vec![10.0, 10.0],
        };
        let s = qp.solve().unwrap();
        assert!(
            (s.p[0] - 0.5).abs() < 1e-7 && (s.p[1] - 0.5).abs() < 1e-7,
            "{:?}",
            s.p
        );
        assert!(
            (s.row_multipliers[0] - 0.5).abs() < 1e-6,
            "{:?}",
            s.row_multipliers
        );
        assert!((s.objective - (0.25 - 1.0)).abs() < 1e-7);
    }

    #[test]
    fn rejects_bad_data_before_solving() {
        let mut qp = Qp {
            h: vec![1.0],
            g: vec![0.0],
            a: vec![],
            b: vec![],
            lo: vec![1.0],
            hi: vec![0.0],
        };
        assert_eq!(
            qp.solve(),
            Err(QpError::Bounds {
                index: 0,
                lower: 1.0,
                upper: 0.0
            })
        );
        qp.hi = vec![2.0];
        qp.g = vec![f64::NAN];
        assert!(matches!(qp.solve(), Err(QpError::NotFinite(v)) if v.is_nan()));
        qp.g = vec![0.0, 1.0];
        assert!(matches!(
            qp.solve(),
            Err(QpError::Dimensions { n: 2, m: 0, .. })
        ));
    }

    #[test]
    fn an_infeasible_qp_is_a_typed_failure() {
        // p ≤ −1 and p ≥ 1 (as rows of A): no feasible point.
        let qp = Qp {
            h: vec![1.0],
            g: vec![0.0],
            a: vec![1.0, -1.0],
            b: vec![-1.0, -1.0],
            lo: vec![-10.0],
            hi: vec![10.0],
        };
        assert!(matches!(
            qp.solve(),
            Err(QpError::NotSolved(
                SolverOutcome::PrimalInfeasible | SolverOutcome::AlmostInfeasible
            ))
        ));
    }
}
