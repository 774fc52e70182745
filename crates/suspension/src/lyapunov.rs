//! Exact white-noise responses over an infinite band, by the Lyapunov equation.
//!
//! State x = [q − zr·1; q'] with input w = zr' (the road displacement drops out
//! because K·1 = kr): x' = A x + B w, A = [[0, I], [−M⁻¹K, −M⁻¹C]],
//! B = [−1; M⁻¹ cr]. For a one-sided road-velocity PSD Gv (white), the state
//! covariance X solves A X + X Aᵀ + (Gv/2) B Bᵀ = 0, and an output y = c x has
//! E\[y²\] = c X cᵀ.

use crate::comfort::{StateSpace, Weighting};
use crate::error::{ModelError, Result};
use crate::metrics::Metrics;
use crate::network::{Network, Output};
use nalgebra::{DMatrix, DVector};

/// The stationary covariance of a network under white road velocity.
#[derive(Debug, Clone, PartialEq)]
pub struct WhiteNoiseResponse {
    network: Network,
    m_inv: DVector<f64>,
    k: DMatrix<f64>,
    c: DMatrix<f64>,
    cr: DVector<f64>,
    /// The state matrix A and input column B of x' = A x + B w.
    a: DMatrix<f64>,
    b: DVector<f64>,
    /// The road-velocity PSD, (m/s)²/Hz.
    gv: f64,
    x: DMatrix<f64>,
}

impl WhiteNoiseResponse {
    /// Solves the Lyapunov equation for `network` under a one-sided white
    /// road-velocity PSD `gv`, (m/s)²/Hz.
    pub fn new(network: &Network, gv: f64) -> Result<Self> {
        crate::error::positive("gv", gv)?;
        let mats = network.matrices();
        let n = network.dof();
        let m_inv = DVector::from_iterator(n, (0..n).map(|i| 1.0 / mats.m[(i, i)]));
        let dim = 2 * n;
        let a = mats.state_matrix();
        let mut b = DVector::zeros(dim);
        for i in 0..n {
            b[i] = -1.0;
            b[n + i] = m_inv[i] * mats.cr[i];
        }
        let q = (&b * b.transpose()) * (gv / 2.0);
        let x = solve_symmetric_lyapunov(&a, &q)?;
        if let Some(i) = (0..dim).find(|&i| !(x[(i, i)].is_finite() && x[(i, i)] >= 0.0)) {
            return Err(ModelError::NotStationary {
                reason: format!("state variance {i} is {} (unstable network)", x[(i, i)]),
            });
        }
        Ok(Self {
            network: network.clone(),
            m_inv,
            k: mats.k,
            c: mats.c,
            cr: mats.cr,
            a,
            b,
            gv,
            x,
        })
    }

    /// Mean square of a linear output passed through a weighting filter
    /// (a strictly proper or proper [`StateSpace`], such as ISO 2631-1's
    /// Wk), over an infinite band: the filter's states appended to the
    /// car's, and the Lyapunov equation of the whole solved. Fails as
    /// [`WhiteNoiseResponse::mean_square`] does for the output itself.
    pub fn weighted_mean_square(&self, output: &Output, weighting: &StateSpace) -> Result<f64> {
        let car = StateSpace {
            a: self.a.clone(),
            b: self.b.clone(),
            c: self.output_row(output)?,
            d: 0.0,
        };
        let whole = car.series(weighting);
        if whole.d != 0.0 {
            return Err(ModelError::NotStrictlyProper {
                output: output.name,
            });
        }
        let q = (&whole.b * whole.b.transpose()) * (self.gv / 2.0);
        let x = solve_symmetric_lyapunov(&whole.a, &q)?;
        Ok((whole.c.transpose() * &x * &whole.c)[(0, 0)])
    }

    /// The state covariance X (displacements relative to the road, then velocities).
    pub fn covariance(&self) -> &DMatrix<f64> {
        &self.x
    }

    /// Mean square of a linear output over an infinite band.
    ///
    /// Fails with [`ModelError::NotStrictlyProper`] for outputs with a direct
    /// road-velocity feed-through (tyre load and tyre deformation velocity when
    /// cu > 0), whose white-noise variance is infinite, and with
    /// [`ModelError::NotStationary`] for absolute displacements (a random walk).
    pub fn mean_square(&self, output: &Output) -> Result<f64> {
        let c = self.output_row(output)?;
        Ok((c.transpose() * &self.x * &c)[(0, 0)])
    }

    /// Mean power of damper `index`, W; zero for a damper of value 0.
    pub fn damper_power(&self, index: usize) -> Result<f64> {
        let link = self
            .network
            .dampers()
            .get(index)
            .ok_or(ModelError::MissingElement {
                output: "damper_power",
                role: "damper with that index",
            })?;
        if link.value == 0.0 {
            return Ok(0.0);
        }
        let v = self
            .network
            .damper_velocity(index)
            .ok_or(ModelError::MissingElement {
                output: "damper_power",
                role: "damper with that index",
            })?;
        Ok(link.value * self.mean_square(&v)?)
    }

    /// Total mean power of every damper, W.
    pub fn total_power(&self) -> Result<f64> {
        (0..self.network.dampers().len())
            .map(|i| self.damper_power(i))
            .sum()
    }

    /// The row c with y = c·x; errors where y is not a stationary strictly
    /// proper output.
    fn output_row(&self, o: &Output) -> Result<DVector<f64>> {
        let n = self.network.dof();
        if o.nodes
            .iter()
            .chain(std::iter::once(&o.road))
            .any(|p| p.degree() > 2)
            || o.road.coeff(2) != 0.0
        {
            return Err(ModelError::NotStrictlyProper { output: o.name });
        }
        let sum_disp: f64 = o.nodes.iter().map(|p| p.coeff(0)).sum::<f64>() + o.road.coeff(0);
        let scale: f64 =
            o.nodes.iter().map(|p| p.coeff(0).abs()).sum::<f64>() + o.road.coeff(0).abs();
        if sum_disp.abs() > 1e-12 * scale.max(f64::MIN_POSITIVE) {
            return Err(ModelError::NotStationary {
                reason: format!("output `{}` holds an absolute displacement", o.name),
            });
        }
        let acc: DVector<f64> = DVector::from_iterator(n, o.nodes.iter().map(|p| p.coeff(2)));
        let vel: DVector<f64> = DVector::from_iterator(n, o.nodes.iter().map(|p| p.coeff(1)));
        let disp: DVector<f64> = DVector::from_iterator(n, o.nodes.iter().map(|p| p.coeff(0)));
        // q'' = M⁻¹(−K y − C q' + cr w)
        let acc_scaled = acc.component_mul(&self.m_inv);
        let feedthrough = o.road.coeff(1) + acc_scaled.dot(&self.cr);
        if feedthrough != 0.0 {
            return Err(ModelError::NotStrictlyProper { output: o.name });
        }
        let cy = disp - self.k.transpose() * &acc_scaled;
        let cv = vel - self.c.transpose() * &acc_scaled;
        let mut row = DVector::zeros(2 * n);
        row.rows_mut(0, n).copy_from(&cy);
        row.rows_mut(n, n).copy_from(&cv);
        Ok(row)
    }
}

/// Every frequency-domain metric of a network over an infinite band under a
/// white road-velocity PSD `gv`, (m/s)²/Hz: each metric's [`Measure`](crate::metrics::Measure)
/// evaluated on the exact covariance. Outputs with a road-velocity
/// feed-through (tyre load and tyre power when cu > 0) are infinite; an output
/// the network does not have (the HVRS stroke of the traditional car) is 0;
/// the averages of |H| have no infinite-band meaning and are NaN. The
/// comfort metric (the Wk-weighted acceleration) solves a second, larger
/// Lyapunov equation: [`exact_metrics_with`] leaves it out.
pub fn exact_metrics(net: &Network, gv: f64) -> Result<Metrics> {
    exact_metrics_with(net, gv, true)
}

/// [`exact_metrics`], with the Wk-weighted acceleration `accel_wk_rms`
/// computed only when `comfort` (else NaN).
pub fn exact_metrics_with(net: &Network, gv: f64, comfort: bool) -> Result<Metrics> {
    let w = WhiteNoiseResponse::new(net, gv)?;
    let mean_square = |k| match net.output(k) {
        Ok(o) => w.mean_square(&o).unwrap_or(f64::INFINITY),
        Err(_) => 0.0,
    };
    let power = |role| -> f64 {
        net.dampers()
            .iter()
            .enumerate()
            .filter(|(_, l)| l.role == role)
            .map(|(i, _)| w.damper_power(i).unwrap_or(f64::INFINITY))
            .sum()
    };
    let comfort_mean_square = if comfort {
        let accel = net.output(crate::network::OutputKind::SprungAcceleration)?;
        w.weighted_mean_square(&accel, &Weighting::wk().state_space())
            .unwrap_or(f64::INFINITY)
    } else {
        f64::NAN
    };
    Ok(Metrics::from_parts(
        power,
        mean_square,
        |_| f64::NAN,
        comfort_mean_square,
    ))
}

/// Solves A X + X Aᵀ + Q = 0 for symmetric X by the reduced Kronecker system
/// over the n(n+1)/2 upper-triangle unknowns (LU).
pub fn solve_symmetric_lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    let idx = |i: usize, j: usize| {
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        i * n - i * (i + 1) / 2 + j
    };
    let m = n * (n + 1) / 2;
    let mut l = DMatrix::zeros(m, m);
    let mut rhs = DVector::zeros(m);
    for i in 0..n {
        for j in i..n {
            let r = idx(i, j);
            for k in 0..n {
                l[(r, idx(k, j))] += a[(i, k)];
                l[(r, idx(i, k))] += a[(j, k)];
            }
            rhs[r] = -q[(i, j)];
        }
    }
    let sol = l
        .lu()
        .solve(&rhs)
        .ok_or_else(|| ModelError::NotStationary {
            reason: "the Lyapunov operator is singular (an undamped mode)".into(),
        })?;
    Ok(DMatrix::from_fn(n, n, |i, j| sol[idx(i, j)]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_lyapunov() {
        // x' = −a x + w: X = q/(2a).
        let a = DMatrix::from_element(1, 1, -3.0);
        let q = DMatrix::from_element(1, 1, 6.0);
        let x = solve_symmetric_lyapunov(&a, &q).unwrap();
        assert!((x[(0, 0)] - 1.0).abs() < 1e-15);
    }
}
