//! The fixed-size ODE system a [`TimeModel`] is assembled into: the linear
//! elements stamped into constant arrays, the nonlinear ones grouped by
//! their pair of nodes, and what the integrators and the measuring loop
//! evaluate at each stage (accelerations, the laws' pieces, powers, energy).

// Index loops over the masses of fixed-size state arrays read as the
// equations they implement (f[i] = Σⱼ …); iterator chains would hide that.
#![allow(clippy::needless_range_loop)]

use super::element::{ElementState, Law, Laws, MAX_OTHER_LAWS};
use super::model::{Connection, TimeModel};
use super::road::RoadSamples;
use crate::error::{ModelError, Result};
use crate::network::{MassRole, Role};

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
    /// Some nonlinear group joins a mass to the road, so its pieces read it.
    road_pieces: bool,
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
    /// Force of nonlinear tyre elements on the wheel, N.
    pub(crate) tyre_force: f64,
    /// Some element (an end-stop) is engaged.
    pub(crate) engaged: bool,
}

/// What an integrator's step evaluates of a system: the laws' pieces at a
/// state, and with the pieces held the stages' accelerations and the
/// step end's rates. [`System`] evaluates them for any model;
/// [`HvrsCar`](super::compiled::HvrsCar) for the shipped HVRS car's shape,
/// bitwise the same numbers.
pub(crate) trait Forces<const N: usize> {
    /// [`System::pieces`].
    fn pieces(&self, q: &[f64; N], v: &[f64; N], zr: f64, vr: f64) -> Pieces;
    /// [`System::pieces_at_time`].
    fn pieces_at_time(&self, road: &RoadSamples, t: f64, q: &[f64; N], v: &[f64; N]) -> Pieces;
    /// [`System::accelerations_on`].
    fn accelerations_on(
        &self,
        held: Pieces,
        q: &[f64; N],
        v: &[f64; N],
        zr: f64,
        vr: f64,
    ) -> [f64; N];
    /// [`System::rates_on`].
    fn rates_on(&self, held: Pieces, q: &[f64; N], v: &[f64; N], zr: f64, vr: f64) -> Rates<N>;
}

impl<const N: usize> Forces<N> for System<N> {
    #[inline(always)]
    fn pieces(&self, q: &[f64; N], v: &[f64; N], zr: f64, vr: f64) -> Pieces {
        System::pieces(self, q, v, zr, vr)
    }
    #[inline(always)]
    fn pieces_at_time(&self, road: &RoadSamples, t: f64, q: &[f64; N], v: &[f64; N]) -> Pieces {
        System::pieces_at_time(self, road, t, q, v)
    }
    #[inline(always)]
    fn accelerations_on(
        &self,
        held: Pieces,
        q: &[f64; N],
        v: &[f64; N],
        zr: f64,
        vr: f64,
    ) -> [f64; N] {
        System::accelerations_on(self, held, q, v, zr, vr)
    }
    #[inline(always)]
    fn rates_on(&self, held: Pieces, q: &[f64; N], v: &[f64; N], zr: f64, vr: f64) -> Rates<N> {
        System::rates_on(self, held, q, v, zr, vr)
    }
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
        let mut s = Self::stamped(model);
        let role = |r| model.masses().iter().position(|x| x.role == r);
        let missing = |role| ModelError::MissingElement {
            output: "simulation",
            role,
        };
        s.sprung = role(MassRole::Sprung).ok_or(missing("sprung mass"))?;
        s.wheel = role(MassRole::Wheel).ok_or(missing("wheel mass"))?;
        s.connect(model.connections());
        s.within_limits()?;
        Ok(s)
    }

    /// The masses and the exactly linear elements' matrices, as arrays;
    /// nothing connected yet.
    fn stamped(model: &TimeModel) -> Self {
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
            road_pieces: false,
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
        s
    }

    /// Files each connection: a nonlinear element into its pair's group, a
    /// linear one into the springs, dampers and tyre links the energy,
    /// powers and load read; the HVRS stroke's ends.
    fn connect(&mut self, connections: &[Connection]) {
        let mut tyre_dampers = Vec::new();
        for c in connections {
            if c.role == Role::Hvrs && self.stroke.is_none() {
                self.stroke = c.b.map(|b| (c.a, b));
            }
            let Some(l) = c.element.as_linear() else {
                self.group(c);
                continue;
            };
            if l.stiffness != 0.0 {
                self.springs.push((c.a, c.b, l.stiffness));
                if c.b.is_none() {
                    self.tyre.push((c.a, l.stiffness, 0.0));
                }
            }
            if l.damping != 0.0 {
                match c.b {
                    Some(b) => self.dampers.push((c.a, b, l.damping, c.role)),
                    None => tyre_dampers.push((c.a, l.damping)),
                }
            }
        }
        for (i, c) in tyre_dampers {
            match self.tyre.iter_mut().find(|t| t.0 == i) {
                Some(t) => t.2 += c,
                None => self.tyre.push((i, 0.0, c)),
            }
        }
    }

    /// Adds a nonlinear element to the group of its pair of nodes and role.
    fn group(&mut self, c: &Connection) {
        match self
            .groups
            .iter_mut()
            .find(|g| (g.a, g.b, g.role) == (c.a, c.b, c.role))
        {
            Some(g) => g.elements.push(Law::of(&c.element)),
            None => {
                let mut elements = Laws::default();
                elements.push(Law::of(&c.element));
                self.road_pieces |= c.b.is_none();
                self.groups.push(Group {
                    a: c.a,
                    b: c.b,
                    role: c.role,
                    elements,
                })
            }
        }
    }

    /// Refuses more groups, or more laws of your own in a group, than the
    /// pieces' code holds.
    fn within_limits(&self) -> Result<()> {
        if self.groups.len() > MAX_GROUPS {
            return Err(ModelError::InvalidNetwork {
                reason: format!(
                    "nonlinear elements between at most {MAX_GROUPS} pairs of nodes (got {})",
                    self.groups.len()
                ),
            });
        }
        if let Some(g) = self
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
        Ok(())
    }

    /// The one pair of nodes with nonlinear elements, when there is
    /// exactly one: its nodes, role and laws.
    pub(crate) fn single_group(&self) -> Option<(usize, Option<usize>, Role, &Laws)> {
        match self.groups.as_slice() {
            [g] => Some((g.a, g.b, g.role, &g.elements)),
            _ => None,
        }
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

    /// [`System::pieces`] at time `t` (s), the road read there (its cubic
    /// Hermite interpolant) only when a law joins a mass to it: locating a
    /// switch between two masses (the HVRS valve) needs no road.
    #[inline(always)]
    pub(crate) fn pieces_at_time(
        &self,
        road: &RoadSamples,
        t: f64,
        q: &[f64; N],
        v: &[f64; N],
    ) -> Pieces {
        let (zr, vr) = if self.road_pieces {
            road.at_time(t)
        } else {
            (0.0, 0.0)
        };
        self.pieces(q, v, zr, vr)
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
    /// road measured against it), at state (q, v) under road (zr, vr), the
    /// laws in the pieces `held` (the stored energy is asked for at the
    /// measured window's ends only, so the steps' rates leave it out).
    pub(crate) fn energy(
        &self,
        q: &[f64; N],
        v: &[f64; N],
        (zr, vr): (f64, f64),
        held: Pieces,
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
        let mut stored = 0.0;
        for (k, g) in self.groups.iter().enumerate() {
            let (zb, vb) = g.b.map_or((zr, vr), |b| (q[b], v[b]));
            let code = (held >> (16 * k)) as u16;
            stored += g.elements.state_on(code, zb - q[g.a], vb - v[g.a]).energy;
        }
        kinetic + springs + stored
    }
}
