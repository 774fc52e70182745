//! The readable reference path: one complex linear solve per frequency,
//! (K + jωC − ω²M) Z = (kr + jω cr)·Z_r with Z_r = 1/(jω) (unit road velocity).
//! Slow, but it shares no algebra with the polynomial fast path, so each
//! checks the other.

use crate::error::{ModelError, Result};
use crate::network::{Network, Output};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Node displacements per unit road velocity at `frequency_hz` (Hz), m/(m/s).
pub fn node_response(network: &Network, frequency_hz: f64) -> Result<DVector<Complex64>> {
    let m = network.matrices();
    let w = 2.0 * PI * frequency_hz;
    let jw = Complex64::new(0.0, w);
    let n = network.dof();
    let d = DMatrix::from_fn(n, n, |i, j| {
        Complex64::new(m.k[(i, j)] - w * w * m.m[(i, j)], w * m.c[(i, j)])
    });
    let zr = Complex64::new(1.0, 0.0) / jw;
    let rhs = DVector::from_fn(n, |i, _| (Complex64::new(m.kr[i], 0.0) + jw * m.cr[i]) * zr);
    d.lu()
        .solve(&rhs)
        .ok_or(ModelError::Singular { frequency_hz })
}

/// H(jω) of `output` per unit road velocity at `frequency_hz` (Hz).
pub fn output_response(network: &Network, output: &Output, frequency_hz: f64) -> Result<Complex64> {
    let z = node_response(network, frequency_hz)?;
    Ok(apply(output, &z, frequency_hz))
}

/// Applies an output's polynomials to a node response at `frequency_hz`.
pub fn apply(output: &Output, z: &DVector<Complex64>, frequency_hz: f64) -> Complex64 {
    let s = Complex64::new(0.0, 2.0 * PI * frequency_hz);
    let zr = Complex64::new(1.0, 0.0) / s;
    output
        .nodes
        .iter()
        .zip(z.iter())
        .fold(output.road.eval(s) * zr, |acc, (p, zi)| {
            acc + p.eval(s) * zi
        })
}
