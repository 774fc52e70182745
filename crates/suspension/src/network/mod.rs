//! Mechanical networks: masses joined by springs and dampers, or tied to the
//! road. Assembled into M, C, K and the road input vectors; the traditional
//! and the HVRS quarter car are two constructors of the same type.

use crate::error::{ModelError, Result, non_negative, positive};
use crate::poly::{MAX_DOF, Poly, PolyMatrix};
use crate::vehicle::Vehicle;
use nalgebra::{DMatrix, DVector};

mod configurations;
mod output;
pub use output::{Factor, Output, OutputKind, PerOutput};

#[cfg(test)]
mod tests;

/// One end of a spring or damper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Node {
    /// The mass with this index in [`Network::masses`].
    Mass(usize),
    /// The road surface, whose displacement zr is the input.
    Road,
}

/// What a mass is in the quarter car.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MassRole {
    /// The body (sprung mass) ms.
    Sprung,
    /// The HVRS mass mh.
    Hvrs,
    /// The wheel (unsprung mass) mu.
    Wheel,
}

/// What a spring or damper is in the quarter car; damper powers are grouped by it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The suspension spring ks, or the shock absorber cs.
    Suspension,
    /// The HVRS spring kh or damper ch.
    Hvrs,
    /// The tyre spring ku or damper cu.
    Tyre,
}

/// A mass of the network.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mass {
    /// Mass, kg.
    pub value: f64,
    /// Its role.
    pub role: MassRole,
}

/// A spring (value N/m) or a damper (value N·s/m) between two nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// First end.
    pub a: Node,
    /// Second end.
    pub b: Node,
    /// Stiffness N/m or damping N·s/m.
    pub value: f64,
    /// Its role.
    pub role: Role,
}

/// M q'' + C q' + K q = kr·zr + cr·zr', the assembled equations of motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrices {
    /// Mass matrix, kg.
    pub m: DMatrix<f64>,
    /// Damping matrix, N·s/m.
    pub c: DMatrix<f64>,
    /// Stiffness matrix, N/m.
    pub k: DMatrix<f64>,
    /// Road displacement input vector, N/m.
    pub kr: DVector<f64>,
    /// Road velocity input vector, N·s/m.
    pub cr: DVector<f64>,
}

impl Matrices {
    /// The state matrix A = [[0, I], [−M⁻¹K, −M⁻¹C]] of x = [q; q'] (M diagonal).
    pub fn state_matrix(&self) -> DMatrix<f64> {
        let n = self.m.nrows();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -self.k[(i, j)] / self.m[(i, i)];
                a[(n + i, n + j)] = -self.c[(i, j)] / self.m[(i, i)];
            }
        }
        a
    }
}

/// A quarter-car network.
#[derive(Debug, Clone, PartialEq)]
pub struct Network {
    masses: Vec<Mass>,
    springs: Vec<Link>,
    dampers: Vec<Link>,
    weight: f64,
}

impl Network {
    /// Builds a network, checking masses (> 0), springs and dampers (≥ 0), that
    /// every node index exists, and the static weight G (> 0, N).
    pub fn new(
        masses: Vec<Mass>,
        springs: Vec<Link>,
        dampers: Vec<Link>,
        weight: f64,
    ) -> Result<Self> {
        for m in &masses {
            positive("mass", m.value)?;
        }
        let n = masses.len();
        if n == 0 || n > MAX_DOF {
            return Err(ModelError::InvalidNetwork {
                reason: format!("needs 1 to {MAX_DOF} masses (got {n})"),
            });
        }
        for l in springs.iter().chain(&dampers) {
            non_negative("link", l.value)?;
            for node in [l.a, l.b] {
                if let Node::Mass(i) = node
                    && i >= n
                {
                    return Err(ModelError::InvalidNetwork {
                        reason: format!("a link names mass {i}, but there are {n}"),
                    });
                }
            }
        }
        positive("weight", weight)?;
        Ok(Self {
            masses,
            springs,
            dampers,
            weight,
        })
    }

    /// The masses.
    pub fn masses(&self) -> &[Mass] {
        &self.masses
    }
    /// The springs.
    pub fn springs(&self) -> &[Link] {
        &self.springs
    }
    /// The dampers.
    pub fn dampers(&self) -> &[Link] {
        &self.dampers
    }
    /// Number of degrees of freedom (masses).
    pub fn dof(&self) -> usize {
        self.masses.len()
    }
    /// Static weight G, N, the reference of the relative dynamic load.
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// Assembles M, C, K and the road vectors.
    pub fn matrices(&self) -> Matrices {
        let n = self.dof();
        let m = DMatrix::from_diagonal(&DVector::from_iterator(
            n,
            self.masses.iter().map(|m| m.value),
        ));
        let (k, kr) = stamp(n, &self.springs);
        let (c, cr) = stamp(n, &self.dampers);
        Matrices { m, c, k, kr, cr }
    }

    /// The dynamic stiffness D(s) = M s² + C s + K as a matrix of polynomials,
    /// and the road input vector r(s) = kr + cr s, stamped straight from the
    /// links (no dense matrices: this runs once per design in the fast path).
    pub fn dynamic_stiffness(&self) -> (PolyMatrix, Vec<Poly>) {
        let n = self.dof();
        // coefficients [k, c, m] per entry, and [kr, cr] per row
        let mut e = vec![[0.0f64; 3]; n * n];
        let mut r = vec![[0.0f64; 2]; n];
        for (i, m) in self.masses.iter().enumerate() {
            e[i * n + i][2] = m.value;
        }
        for (order, links) in [(0, &self.springs), (1, &self.dampers)] {
            for l in links {
                match (l.a, l.b) {
                    (Node::Mass(i), Node::Mass(j)) => {
                        e[i * n + i][order] += l.value;
                        e[j * n + j][order] += l.value;
                        e[i * n + j][order] -= l.value;
                        e[j * n + i][order] -= l.value;
                    }
                    (Node::Mass(i), Node::Road) | (Node::Road, Node::Mass(i)) => {
                        e[i * n + i][order] += l.value;
                        r[i][order] += l.value;
                    }
                    (Node::Road, Node::Road) => {}
                }
            }
        }
        let d = PolyMatrix::from_fn(n, |i, j| Poly::from_coeffs(&e[i * n + j]));
        let r = r.iter().map(|&[k, c]| Poly::linear(k, c)).collect();
        (d, r)
    }

    /// True when the network has a link with this role among its dampers.
    pub fn has_damper(&self, role: Role) -> bool {
        self.dampers.iter().any(|l| l.role == role)
    }
}

/// Stamps links into a symmetric matrix and a road vector (for springs: K
/// and kr; for dampers: C and cr).
fn stamp(n: usize, links: &[Link]) -> (DMatrix<f64>, DVector<f64>) {
    let mut mat = DMatrix::zeros(n, n);
    let mut road = DVector::zeros(n);
    for l in links {
        let v = l.value;
        match (l.a, l.b) {
            (Node::Mass(i), Node::Mass(j)) => {
                mat[(i, i)] += v;
                mat[(j, j)] += v;
                mat[(i, j)] -= v;
                mat[(j, i)] -= v;
            }
            (Node::Mass(i), Node::Road) | (Node::Road, Node::Mass(i)) => {
                mat[(i, i)] += v;
                road[i] += v;
            }
            (Node::Road, Node::Road) => {}
        }
    }
    (mat, road)
}
