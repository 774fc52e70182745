//! The time-domain model: a network's linear links plus an optional nonlinear
//! HVRS element, as a fixed-size ODE system.

// Index loops over the masses of fixed-size state arrays read as the
// equations they implement (f[i] = Σⱼ …); iterator chains would hide that.
#![allow(clippy::needless_range_loop)]

use super::element::{ElementState, HvrsElement};
use crate::error::{ModelError, Result};
use crate::network::{MassRole, Network, Node, Role};

/// A network ready to simulate: its linear links, and optionally an HVRS
/// element that replaces the network's HVRS spring and damper.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeModel {
    network: Network,
    element: Option<(usize, usize, HvrsElement)>,
}

impl TimeModel {
    /// Simulates the network as it is (every link linear).
    pub fn linear(network: &Network) -> Self {
        Self {
            network: network.clone(),
            element: None,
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
        // s = zu − zh: orient so that `hvrs` is the HVRS mass.
        let (hvrs, wheel) = if network.masses()[a].role == MassRole::Hvrs {
            (a, b)
        } else {
            (b, a)
        };
        let keep = |l: &&crate::network::Link| l.role != Role::Hvrs;
        let linear = Network::new(
            network.masses().to_vec(),
            network.springs().iter().filter(keep).copied().collect(),
            network.dampers().iter().filter(keep).copied().collect(),
            network.weight(),
        )?;
        Ok(Self {
            network: linear,
            element: Some((hvrs, wheel, element)),
        })
    }

    /// The linear part.
    pub fn network(&self) -> &Network {
        &self.network
    }

    /// The HVRS element, if any: (HVRS mass, wheel, element).
    pub fn element(&self) -> Option<&(usize, usize, HvrsElement)> {
        self.element.as_ref()
    }

    /// Eigenvalue magnitudes of the model linearised at rest (gas spring at
    /// its stiffness at rest, valve open), 1/s: the integrators' step limits.
    pub fn fastest_mode(&self) -> f64 {
        let mut m = self.network.matrices();
        if let Some((h, w, e)) = &self.element {
            let kh = match e.spring {
                super::element::SpringLaw::Linear(k) => k,
                super::element::SpringLaw::Gas(g) => g.stiffness_at_rest(),
            };
            let kstop = e.endstop.map_or(0.0, |s| s.stiffness);
            for (mat, v) in [(&mut m.k, kh + kstop), (&mut m.c, e.damping)] {
                mat[(*h, *h)] += v;
                mat[(*w, *w)] += v;
                mat[(*h, *w)] -= v;
                mat[(*w, *h)] -= v;
            }
        }
        m.state_matrix()
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    }
}

/// The ODE of a model with N masses, in fixed-size arrays.
#[derive(Debug, Clone)]
pub(crate) struct System<const N: usize> {
    minv: [f64; N],
    mass: [f64; N],
    k: [[f64; N]; N],
    c: [[f64; N]; N],
    kr: [f64; N],
    cr: [f64; N],
    pub(crate) element: Option<(usize, usize, HvrsElement)>,
    /// Linear springs as (a, b, k) with b = None for the road.
    springs: Vec<(usize, Option<usize>, f64)>,
    pub(crate) sprung: usize,
    pub(crate) wheel: usize,
    /// Shock absorber (a, b, c).
    pub(crate) shock: Option<(usize, usize, f64)>,
    /// Linear HVRS damper (a, b, c), when no element replaces it.
    pub(crate) hvrs_damper: Option<(usize, usize, f64)>,
    /// HVRS stroke ends (hvrs mass, wheel).
    pub(crate) stroke: Option<(usize, usize)>,
    /// Tyre springs and dampers to the road: (mass, k, c).
    pub(crate) tyre: Vec<(usize, f64, f64)>,
    pub(crate) weight: f64,
}

/// The accelerations and the element's state at one instant.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rates<const N: usize> {
    pub(crate) a: [f64; N],
    pub(crate) element: Option<ElementState>,
}

impl<const N: usize> System<N> {
    pub(crate) fn new(model: &TimeModel) -> Result<Self> {
        let net = &model.network;
        if net.dof() != N {
            return Err(ModelError::InvalidNetwork {
                reason: format!("expected {N} masses, got {}", net.dof()),
            });
        }
        let m = net.matrices();
        let mut s = Self {
            minv: [0.0; N],
            mass: [0.0; N],
            k: [[0.0; N]; N],
            c: [[0.0; N]; N],
            kr: [0.0; N],
            cr: [0.0; N],
            element: model.element,
            springs: Vec::new(),
            sprung: 0,
            wheel: 0,
            shock: None,
            hvrs_damper: None,
            stroke: None,
            tyre: Vec::new(),
            weight: net.weight(),
        };
        for i in 0..N {
            s.mass[i] = m.m[(i, i)];
            s.minv[i] = 1.0 / m.m[(i, i)];
            s.kr[i] = m.kr[i];
            s.cr[i] = m.cr[i];
            for j in 0..N {
                s.k[i][j] = m.k[(i, j)];
                s.c[i][j] = m.c[(i, j)];
            }
        }
        let role = |r| net.masses().iter().position(|x| x.role == r);
        s.sprung = role(MassRole::Sprung).ok_or(ModelError::MissingElement {
            output: "simulation",
            role: "sprung mass",
        })?;
        s.wheel = role(MassRole::Wheel).ok_or(ModelError::MissingElement {
            output: "simulation",
            role: "wheel mass",
        })?;
        let pair = |l: &crate::network::Link| match (l.a, l.b) {
            (Node::Mass(i), Node::Mass(j)) => Some((i, Some(j))),
            (Node::Mass(i), Node::Road) | (Node::Road, Node::Mass(i)) => Some((i, None)),
            _ => None,
        };
        for l in net.springs() {
            if let Some((i, j)) = pair(l) {
                s.springs.push((i, j, l.value));
                if l.role == Role::Hvrs {
                    s.stroke = j.map(|j| (i, j));
                }
            }
        }
        for l in net.dampers() {
            match (pair(l), l.role) {
                (Some((i, Some(j))), Role::Suspension) if s.shock.is_none() => {
                    s.shock = Some((i, j, l.value))
                }
                (Some((i, Some(j))), Role::Hvrs) if s.hvrs_damper.is_none() => {
                    s.hvrs_damper = Some((i, j, l.value))
                }
                _ => {}
            }
        }
        for (i, j, k) in &s.springs {
            if j.is_none() {
                s.tyre.push((*i, *k, 0.0));
            }
        }
        for l in net.dampers() {
            if let Some((i, None)) = pair(l) {
                match s.tyre.iter_mut().find(|t| t.0 == i) {
                    Some(t) => t.2 += l.value,
                    None => s.tyre.push((i, 0.0, l.value)),
                }
            }
        }
        if let Some((h, w, _)) = s.element {
            s.stroke = Some((h, w));
        }
        Ok(s)
    }

    /// Accelerations at state (q, v) under road (zr, vr).
    #[inline(always)]
    pub(crate) fn rates(&self, q: &[f64; N], v: &[f64; N], zr: f64, vr: f64) -> Rates<N> {
        let mut f = [0.0; N];
        for i in 0..N {
            let mut acc = self.kr[i] * zr + self.cr[i] * vr;
            for j in 0..N {
                acc -= self.k[i][j] * q[j] + self.c[i][j] * v[j];
            }
            f[i] = acc;
        }
        let element = match &self.element {
            Some((h, w, e)) => {
                let st = e.state(q[*w] - q[*h], v[*w] - v[*h]);
                f[*h] += st.force;
                f[*w] -= st.force;
                Some(st)
            }
            None => None,
        };
        let mut a = [0.0; N];
        for i in 0..N {
            a[i] = f[i] * self.minv[i];
        }
        Rates { a, element }
    }

    /// Kinetic plus potential energy, J (relative to rest; the tyre spring
    /// measured against the road).
    pub(crate) fn energy(
        &self,
        q: &[f64; N],
        v: &[f64; N],
        zr: f64,
        element: Option<ElementState>,
    ) -> f64 {
        let kinetic: f64 = (0..N).map(|i| 0.5 * self.mass[i] * v[i] * v[i]).sum();
        let springs: f64 = self
            .springs
            .iter()
            .map(|&(i, j, k)| {
                let d = q[i] - j.map_or(zr, |j| q[j]);
                0.5 * k * d * d
            })
            .sum();
        kinetic + springs + element.map_or(0.0, |e| e.energy)
    }
}
