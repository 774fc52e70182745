//! The time-domain model: masses and force elements between nodes, and the
//! fixed-size ODE system assembled from them.

// Index loops over the masses of fixed-size state arrays read as the
// equations they implement (f[i] = Σⱼ …); iterator chains would hide that.
#![allow(clippy::needless_range_loop)]

use super::element::{
    ElementState, ForceElement, HvrsElement, Law, Laws, LinearDamper, LinearSpring, Linearised,
    MAX_OTHER_LAWS,
};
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

/// Nonlinear elements between one pair of nodes, summed before they act.
#[derive(Debug, Clone)]
struct Group {
    a: usize,
    b: Option<usize>,
    role: Role,
    elements: Laws,
}

/// The ODE of a model with N masses, in fixed-size arrays.
#[derive(Debug, Clone)]
pub(crate) struct System<const N: usize> {
    pub(crate) minv: [f64; N],
    mass: [f64; N],
    pub(crate) k: [[f64; N]; N],
    pub(crate) c: [[f64; N]; N],
    pub(crate) kr: [f64; N],
    pub(crate) cr: [f64; N],
    /// Nonlinear elements, grouped by their pair of nodes.
    groups: Vec<Group>,
    /// Linear springs (a, b or road, k), for the stored energy.
    springs: Vec<(usize, Option<usize>, f64)>,
    /// Linear dampers between masses (a, b, c, role), for the powers.
    pub(crate) dampers: Vec<(usize, usize, f64, Role)>,
    /// Linear tyre links to the road: (mass, k, c), for the load and tyre power.
    pub(crate) tyre: Vec<(usize, f64, f64)>,
    pub(crate) sprung: usize,
    pub(crate) wheel: usize,
    /// HVRS stroke ends (HVRS mass, wheel): stroke = z_h − z_u.
    pub(crate) stroke: Option<(usize, usize)>,
    pub(crate) weight: f64,
}

/// The pieces every nonlinear group's laws are in ([`Laws::pieces`]), 16
/// bits a group, so at most [`MAX_GROUPS`] groups.
pub(crate) type Pieces = u64;

/// Pairs of nodes with nonlinear elements a system may hold.
pub(crate) const MAX_GROUPS: usize = 4;

/// What the nonlinear elements did at one instant, summed by role.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct NonlinearState {
    /// Dissipation of nonlinear shock-absorber, HVRS and tyre elements, W.
    pub(crate) power: [f64; 3],
    /// Energy they store, J.
    pub(crate) energy: f64,
    /// Force of nonlinear tyre elements on the wheel, N.
    pub(crate) tyre_force: f64,
    /// Some element (an end-stop) is engaged.
    pub(crate) engaged: bool,
}

/// Index of a role in [`NonlinearState::power`].
pub(crate) fn role_index(role: Role) -> usize {
    match role {
        Role::Suspension => 0,
        Role::Hvrs => 1,
        Role::Tyre => 2,
    }
}

/// The accelerations and the nonlinear elements' state at one instant.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rates<const N: usize> {
    pub(crate) a: [f64; N],
    pub(crate) nonlinear: NonlinearState,
}

impl<const N: usize> System<N> {
    pub(crate) fn new(model: &TimeModel) -> Result<Self> {
        if model.dof() != N {
            return Err(ModelError::InvalidNetwork {
                reason: format!("expected {N} masses, got {}", model.dof()),
            });
        }
        let m = model.linear_matrices();
        let mut s = Self {
            minv: [0.0; N],
            mass: [0.0; N],
            k: [[0.0; N]; N],
            c: [[0.0; N]; N],
            kr: [0.0; N],
            cr: [0.0; N],
            groups: Vec::new(),
            springs: Vec::new(),
            dampers: Vec::new(),
            tyre: Vec::new(),
            sprung: 0,
            wheel: 0,
            stroke: None,
            weight: model.weight(),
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
        let role = |r| model.masses().iter().position(|x| x.role == r);
        let missing = |role| ModelError::MissingElement {
            output: "simulation",
            role,
        };
        s.sprung = role(MassRole::Sprung).ok_or(missing("sprung mass"))?;
        s.wheel = role(MassRole::Wheel).ok_or(missing("wheel mass"))?;
        let mut tyre_dampers = Vec::new();
        for c in model.connections() {
            if c.role == Role::Hvrs && s.stroke.is_none() {
                s.stroke = c.b.map(|b| (c.a, b));
            }
            let Some(l) = c.element.as_linear() else {
                match s
                    .groups
                    .iter_mut()
                    .find(|g| (g.a, g.b, g.role) == (c.a, c.b, c.role))
                {
                    Some(g) => g.elements.push(Law::of(&c.element)),
                    None => {
                        let mut elements = Laws::default();
                        elements.push(Law::of(&c.element));
                        s.groups.push(Group {
                            a: c.a,
                            b: c.b,
                            role: c.role,
                            elements,
                        })
                    }
                }
                continue;
            };
            if l.stiffness != 0.0 {
                s.springs.push((c.a, c.b, l.stiffness));
                if c.b.is_none() {
                    s.tyre.push((c.a, l.stiffness, 0.0));
                }
            }
            if l.damping != 0.0 {
                match c.b {
                    Some(b) => s.dampers.push((c.a, b, l.damping, c.role)),
                    None => tyre_dampers.push((c.a, l.damping)),
                }
            }
        }
        for (i, c) in tyre_dampers {
            match s.tyre.iter_mut().find(|t| t.0 == i) {
                Some(t) => t.2 += c,
                None => s.tyre.push((i, 0.0, c)),
            }
        }
        if s.groups.len() > MAX_GROUPS {
            return Err(ModelError::InvalidNetwork {
                reason: format!(
                    "nonlinear elements between at most {MAX_GROUPS} pairs of nodes (got {})",
                    s.groups.len()
                ),
            });
        }
        if let Some(g) = s
            .groups
            .iter()
            .find(|g| g.elements.others() > MAX_OTHER_LAWS)
        {
            return Err(ModelError::InvalidNetwork {
                reason: format!(
                    "at most {MAX_OTHER_LAWS} elements of your own between one pair of nodes (got {})",
                    g.elements.others()
                ),
            });
        }
        Ok(s)
    }

    /// True when every element is stamped into the matrices (the ODE is
    /// linear in the state and the road).
    pub(crate) fn is_linear(&self) -> bool {
        self.groups.is_empty()
    }

    /// The pieces the nonlinear laws are in at state (q, v) under road
    /// (zr, vr) (0 for a linear system).
    #[inline(always)]
    pub(crate) fn pieces(&self, q: &[f64; N], v: &[f64; N], zr: f64, vr: f64) -> Pieces {
        let mut code = 0;
        for (k, g) in self.groups.iter().enumerate() {
            let (zb, vb) = g.b.map_or((zr, vr), |b| (q[b], v[b]));
            code |= (g.elements.pieces(zb - q[g.a], vb - v[g.a]) as Pieces) << (16 * k);
        }
        code
    }

    /// Accelerations and the nonlinear elements' state at state (q, v)
    /// under road (zr, vr), each law in the piece the state puts it in.
    #[inline(always)]
    pub(crate) fn rates(&self, q: &[f64; N], v: &[f64; N], zr: f64, vr: f64) -> Rates<N> {
        self.rates_on(self.pieces(q, v, zr, vr), q, v, zr, vr)
    }

    /// [`System::rates`] with the laws' pieces `held`.
    #[inline(always)]
    pub(crate) fn rates_on(
        &self,
        held: Pieces,
        q: &[f64; N],
        v: &[f64; N],
        zr: f64,
        vr: f64,
    ) -> Rates<N> {
        let (a, nonlinear) = self.evaluate::<true>(held, q, v, zr, vr);
        Rates { a, nonlinear }
    }

    /// The accelerations alone (an integrator's inner stages), each law in
    /// the piece the state puts it in.
    #[inline(always)]
    pub(crate) fn accelerations(&self, q: &[f64; N], v: &[f64; N], zr: f64, vr: f64) -> [f64; N] {
        self.accelerations_on(self.pieces(q, v, zr, vr), q, v, zr, vr)
    }

    /// [`System::accelerations`] with the laws' pieces `held`.
    #[inline(always)]
    pub(crate) fn accelerations_on(
        &self,
        held: Pieces,
        q: &[f64; N],
        v: &[f64; N],
        zr: f64,
        vr: f64,
    ) -> [f64; N] {
        self.evaluate::<false>(held, q, v, zr, vr).0
    }

    #[inline(always)]
    fn evaluate<const TRACK: bool>(
        &self,
        held: Pieces,
        q: &[f64; N],
        v: &[f64; N],
        zr: f64,
        vr: f64,
    ) -> ([f64; N], NonlinearState) {
        let mut f = [0.0; N];
        for i in 0..N {
            let mut acc = self.kr[i] * zr + self.cr[i] * vr;
            for j in 0..N {
                acc -= self.k[i][j] * q[j] + self.c[i][j] * v[j];
            }
            f[i] = acc;
        }
        let mut nonlinear = NonlinearState::default();
        for (k, g) in self.groups.iter().enumerate() {
            let (zb, vb) = g.b.map_or((zr, vr), |b| (q[b], v[b]));
            let code = (held >> (16 * k)) as u16;
            let st: ElementState = g.elements.state_on(code, zb - q[g.a], vb - v[g.a]);
            f[g.a] += st.force;
            if let Some(b) = g.b {
                f[b] -= st.force;
            } else if TRACK && g.role == Role::Tyre {
                nonlinear.tyre_force += st.force;
            }
            if TRACK {
                nonlinear.power[role_index(g.role)] += st.power;
                nonlinear.energy += st.energy;
                nonlinear.engaged |= st.engaged;
            }
        }
        let mut a = [0.0; N];
        for i in 0..N {
            a[i] = f[i] * self.minv[i];
        }
        (a, nonlinear)
    }

    /// Dissipation of the linear dampers between masses, by role (W).
    #[inline(always)]
    pub(crate) fn linear_damper_power(&self, v: &[f64; N]) -> [f64; 3] {
        let mut p = [0.0; 3];
        for &(a, b, c, role) in &self.dampers {
            p[role_index(role)] += c * (v[a] - v[b]) * (v[a] - v[b]);
        }
        p
    }

    /// Kinetic plus potential energy, J (relative to rest; springs to the
    /// road measured against it).
    pub(crate) fn energy(&self, q: &[f64; N], v: &[f64; N], zr: f64, rates: &Rates<N>) -> f64 {
        let kinetic: f64 = (0..N).map(|i| 0.5 * self.mass[i] * v[i] * v[i]).sum();
        let springs: f64 = self
            .springs
            .iter()
            .map(|&(i, j, k)| {
                let d = q[i] - j.map_or(zr, |j| q[j]);
                0.5 * k * d * d
            })
            .sum();
        kinetic + springs + rates.nonlinear.energy
    }
}
