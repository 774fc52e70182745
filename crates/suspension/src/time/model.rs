//! The time-domain model: masses and force elements between nodes (the
//! fixed-size ODE system assembled from them is `time/system.rs`).

use super::element::{ForceElement, HvrsElement, LinearDamper, LinearSpring, Linearised};
use crate::error::{ModelError, Result};
use crate::network::{Mass, MassRole, Network, Node, Role};
use nalgebra::DMatrix;
use std::sync::Arc;

/// A force element between mass `a` and node `b` (another mass, or the road
/// when `b` is `None`), acting on the stroke s = z_b − z_a.
#[derive(Debug, Clone)]
pub struct Connection {
    /// Mass index of the first end (pushed by +F).
    pub a: usize,
    /// Mass index of the second end (pushed by −F), `None` for the road.
    pub b: Option<usize>,
    /// What the element is in the quarter car; dissipation is grouped by it.
    pub role: Role,
    /// The force law.
    pub element: Arc<dyn ForceElement>,
}

/// A quarter car ready to simulate: masses and the force elements between
/// them. Exactly linear elements are stamped into constant matrices; the
/// others are evaluated at every stage.
#[derive(Debug, Clone)]
pub struct TimeModel {
    masses: Vec<Mass>,
    connections: Vec<Connection>,
    weight: f64,
}

fn ends(a: Node, b: Node) -> Option<(usize, Option<usize>)> {
    match (a, b) {
        (Node::Mass(i), Node::Mass(j)) => Some((i, Some(j))),
        (Node::Mass(i), Node::Road) | (Node::Road, Node::Mass(i)) => Some((i, None)),
        (Node::Road, Node::Road) => None,
    }
}

impl TimeModel {
    /// The network as it is: every spring and damper a linear element.
    pub fn linear(network: &Network) -> Self {
        Self::from_links(network, |_| true)
    }

    fn from_links(network: &Network, keep: impl Fn(Role) -> bool) -> Self {
        let mut connections = Vec::new();
        for (links, spring) in [(network.springs(), true), (network.dampers(), false)] {
            for l in links.iter().filter(|l| keep(l.role)) {
                let Some((a, b)) = ends(l.a, l.b) else {
                    continue;
                };
                let element: Arc<dyn ForceElement> = if spring {
                    Arc::new(LinearSpring { stiffness: l.value })
                } else {
                    Arc::new(LinearDamper { damping: l.value })
                };
                connections.push(Connection {
                    a,
                    b,
                    role: l.role,
                    element,
                });
            }
        }
        Self {
            masses: network.masses().to_vec(),
            connections,
            weight: network.weight(),
        }
    }

    /// Replaces the network's HVRS spring and damper with `element`, acting
    /// on the stroke s = zu − zh between the HVRS mass and the wheel.
    pub fn with_element(network: &Network, element: HvrsElement) -> Result<Self> {
        let missing = ModelError::MissingElement {
            output: "hvrs element",
            role: "HVRS spring between two masses",
        };
        let link = network
            .springs()
            .iter()
            .find(|l| l.role == Role::Hvrs)
            .ok_or(missing.clone())?;
        let (Node::Mass(a), Node::Mass(b)) = (link.a, link.b) else {
            return Err(missing);
        };
        // s = zu − zh: the HVRS mass is the first end.
        let (hvrs, wheel) = if network.masses()[a].role == MassRole::Hvrs {
            (a, b)
        } else {
            (b, a)
        };
        let mut model = Self::from_links(network, |r| r != Role::Hvrs);
        model
            .connections
            .extend(element.elements().iter().map(|e| Connection {
                a: hvrs,
                b: Some(wheel),
                role: Role::Hvrs,
                element: Arc::clone(e),
            }));
        Ok(model)
    }

    /// The masses.
    pub fn masses(&self) -> &[Mass] {
        &self.masses
    }

    /// The force elements between nodes.
    pub fn connections(&self) -> &[Connection] {
        &self.connections
    }

    /// Static weight G, N (the reference of the relative dynamic load).
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// Number of masses.
    pub fn dof(&self) -> usize {
        self.masses.len()
    }

    /// Stiffness and damping matrices of the exactly linear elements, and the
    /// road input vectors kr, cr (springs and dampers to the road).
    pub fn linear_matrices(&self) -> crate::network::Matrices {
        self.stamped(|c| c.element.as_linear())
    }

    fn stamped(
        &self,
        part: impl Fn(&Connection) -> Option<Linearised>,
    ) -> crate::network::Matrices {
        let n = self.dof();
        let mut m = crate::network::Matrices {
            m: DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
                n,
                self.masses.iter().map(|m| m.value),
            )),
            c: DMatrix::zeros(n, n),
            k: DMatrix::zeros(n, n),
            kr: nalgebra::DVector::zeros(n),
            cr: nalgebra::DVector::zeros(n),
        };
        // Springs first, then dampers, each in connection order (the order
        // the network's own assembly sums them in).
        for stiffness in [true, false] {
            for c in &self.connections {
                let Some(l) = part(c) else { continue };
                let v = if stiffness { l.stiffness } else { l.damping };
                if v == 0.0 {
                    continue;
                }
                let (mat, road) = if stiffness {
                    (&mut m.k, &mut m.kr)
                } else {
                    (&mut m.c, &mut m.cr)
                };
                let i = c.a;
                mat[(i, i)] += v;
                match c.b {
                    Some(j) => {
                        mat[(j, j)] += v;
                        mat[(i, j)] -= v;
                        mat[(j, i)] -= v;
                    }
                    None => road[i] += v,
                }
            }
        }
        m
    }

    /// True when every element is linear (the model's ODE is linear in the
    /// state and the road).
    pub fn is_linear(&self) -> bool {
        self.connections
            .iter()
            .all(|c| c.element.as_linear().is_some())
    }

    /// The largest eigenvalue magnitude of the model linearised at rest
    /// (every element at its [`ForceElement::linearised`] stiffness and
    /// damping), 1/s: a linear model's step limit.
    pub fn fastest_mode(&self) -> f64 {
        self.fastest_of(|c| c.element.linearised())
    }

    /// The step limit of a nonlinear model whose elements stay within the
    /// strokes `stroke` gives each connection (m): the larger of the
    /// fastest mode at rest and with every element at its
    /// [`ForceElement::stiffest`] over that stroke, 1/s. (A damped mode's
    /// magnitude is not monotone in the stiffness, √(k/m) once under-damped
    /// but c/m falling towards it before, so both ends are taken; for one
    /// mass on a spring and a damper the largest over the range is at one of
    /// them.)
    pub fn fastest_mode_within(&self, stroke: impl Fn(&Connection) -> f64) -> f64 {
        self.fastest_mode()
            .max(self.fastest_of(|c| c.element.stiffest(stroke(c))))
    }

    fn fastest_of(&self, part: impl Fn(&Connection) -> Linearised) -> f64 {
        self.stamped(|c| Some(part(c)))
            .state_matrix()
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    }
}
