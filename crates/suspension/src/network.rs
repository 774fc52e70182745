//! Mechanical networks: masses joined by springs and dampers, or tied to the
//! road. Assembled into M, C, K and the road input vectors; the traditional
//! and the HVRS quarter car are two constructors of the same type.

use crate::design::HvrsElements;
use crate::error::{ModelError, Result, non_negative, positive};
use crate::poly::{MAX_DOF, Poly, PolyMatrix};
use crate::vehicle::Vehicle;
use nalgebra::{DMatrix, DVector};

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

/// A linear output Σᵢ Pᵢ(s)·Zᵢ + P_r(s)·Z_r of the node displacements Zᵢ
/// and the road displacement Z_r (Laplace domain).
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Name, used in errors and reports.
    pub name: &'static str,
    /// One polynomial per mass.
    pub nodes: Vec<Poly>,
    /// The polynomial applied to the road displacement.
    pub road: Poly,
    /// The same output as multiplier(s) × (Z_a − Z_b) (or × Z_a), when it has
    /// that form: outputs sharing a base share its transfer function in the
    /// fast path.
    pub factor: Option<Factor>,
}

/// An output written as `multiplier(s) · (Z_a − Z_b)`, or `multiplier(s) · Z_a`
/// when `b` is `None` (an absolute motion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factor {
    /// First node.
    pub a: Node,
    /// Second node, if the base is relative.
    pub b: Option<Node>,
    /// The multiplier polynomial.
    pub multiplier: Poly,
}

/// The outputs of the paper, each per unit road velocity in the frequency domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OutputKind {
    /// Sprung-mass acceleration zs'', m/s².
    SprungAcceleration,
    /// Relative dynamic tyre load Fd/G, with Fd = ku(zr − zu) + cu(zr' − zu'), –.
    RelativeDynamicLoad,
    /// Suspension dynamic deflection sd = zs − zu, m.
    Deflection,
    /// Shock-absorber velocity across cs, m/s.
    ShockAbsorberVelocity,
    /// HVRS damper velocity zh' − zu', m/s.
    HvrsVelocity,
    /// HVRS deformation zh − zu, m.
    HvrsDeformation,
    /// Wheel (tyre) deformation velocity zu' − zr', m/s.
    WheelDeformationVelocity,
}

impl OutputKind {
    /// Number of output kinds.
    pub const COUNT: usize = 7;

    /// Every output kind, in a fixed order.
    pub const ALL: [OutputKind; OutputKind::COUNT] = [
        OutputKind::SprungAcceleration,
        OutputKind::RelativeDynamicLoad,
        OutputKind::Deflection,
        OutputKind::ShockAbsorberVelocity,
        OutputKind::HvrsVelocity,
        OutputKind::HvrsDeformation,
        OutputKind::WheelDeformationVelocity,
    ];

    /// Position in [`OutputKind::ALL`] (the index of a [`PerOutput`]).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// A short name.
    pub fn name(self) -> &'static str {
        match self {
            OutputKind::SprungAcceleration => "sprung_acceleration",
            OutputKind::RelativeDynamicLoad => "relative_dynamic_load",
            OutputKind::Deflection => "deflection",
            OutputKind::ShockAbsorberVelocity => "shock_absorber_velocity",
            OutputKind::HvrsVelocity => "hvrs_velocity",
            OutputKind::HvrsDeformation => "hvrs_deformation",
            OutputKind::WheelDeformationVelocity => "wheel_deformation_velocity",
        }
    }
}

/// One value per output kind, indexed by [`OutputKind`] (the seam where
/// other configurations' outputs would plug in).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PerOutput<T>([T; OutputKind::COUNT]);

impl<T> PerOutput<T> {
    /// A value per kind from `f`.
    pub fn from_fn(mut f: impl FnMut(OutputKind) -> T) -> Self {
        Self(OutputKind::ALL.map(&mut f))
    }

    /// (kind, value) in [`OutputKind::ALL`] order.
    pub fn iter(&self) -> impl Iterator<Item = (OutputKind, &T)> {
        OutputKind::ALL.into_iter().zip(self.0.iter())
    }
}

impl<T> std::ops::Index<OutputKind> for PerOutput<T> {
    type Output = T;
    fn index(&self, k: OutputKind) -> &T {
        &self.0[k.index()]
    }
}

impl<T> std::ops::IndexMut<OutputKind> for PerOutput<T> {
    fn index_mut(&mut self, k: OutputKind) -> &mut T {
        &mut self.0[k.index()]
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

    /// The traditional 2-DOF quarter car: ks ∥ cs between body and wheel,
    /// ku ∥ cu between wheel and road. `cs` in N·s/m (> 0).
    pub fn traditional(vehicle: &Vehicle, cs: f64) -> Result<Self> {
        positive("cs", cs)?;
        let (body, wheel) = (Node::Mass(0), Node::Mass(1));
        Self::new(
            vec![
                Mass {
                    value: vehicle.ms(),
                    role: MassRole::Sprung,
                },
                Mass {
                    value: vehicle.mu(),
                    role: MassRole::Wheel,
                },
            ],
            vec![
                Link {
                    a: body,
                    b: wheel,
                    value: vehicle.ks(),
                    role: Role::Suspension,
                },
                Link {
                    a: wheel,
                    b: Node::Road,
                    value: vehicle.ku(),
                    role: Role::Tyre,
                },
            ],
            vec![
                Link {
                    a: body,
                    b: wheel,
                    value: cs,
                    role: Role::Suspension,
                },
                Link {
                    a: wheel,
                    b: Node::Road,
                    value: vehicle.cu(),
                    role: Role::Tyre,
                },
            ],
            vehicle.weight(),
        )
    }

    /// The HVRS 3-DOF quarter car (the paper's Eq. 10): ks between body and
    /// wheel, cs between body and the HVRS mass mh, kh ∥ ch between mh and the
    /// wheel, ku ∥ cu between wheel and road.
    pub fn hvrs(vehicle: &Vehicle, e: &HvrsElements) -> Result<Self> {
        positive("cs", e.cs)?;
        positive("kh", e.kh)?;
        non_negative("ch", e.ch)?;
        positive("mh", e.mh)?;
        let (body, hvrs, wheel) = (Node::Mass(0), Node::Mass(1), Node::Mass(2));
        Self::new(
            vec![
                Mass {
                    value: vehicle.ms(),
                    role: MassRole::Sprung,
                },
                Mass {
                    value: e.mh,
                    role: MassRole::Hvrs,
                },
                Mass {
                    value: vehicle.mu(),
                    role: MassRole::Wheel,
                },
            ],
            vec![
                Link {
                    a: body,
                    b: wheel,
                    value: vehicle.ks(),
                    role: Role::Suspension,
                },
                Link {
                    a: hvrs,
                    b: wheel,
                    value: e.kh,
                    role: Role::Hvrs,
                },
                Link {
                    a: wheel,
                    b: Node::Road,
                    value: vehicle.ku(),
                    role: Role::Tyre,
                },
            ],
            vec![
                Link {
                    a: body,
                    b: hvrs,
                    value: e.cs,
                    role: Role::Suspension,
                },
                Link {
                    a: hvrs,
                    b: wheel,
                    value: e.ch,
                    role: Role::Hvrs,
                },
                Link {
                    a: wheel,
                    b: Node::Road,
                    value: vehicle.cu(),
                    role: Role::Tyre,
                },
            ],
            vehicle.weight(),
        )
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

    fn mass_with(&self, role: MassRole) -> Option<usize> {
        self.masses.iter().position(|m| m.role == role)
    }

    fn link_with(links: &[Link], role: Role) -> impl Iterator<Item = &Link> {
        links.iter().filter(move |l| l.role == role)
    }

    /// The relative displacement Z_a − Z_b of a link, times `p(s)`.
    fn across(&self, name: &'static str, a: Node, b: Node, p: &Poly) -> Output {
        let mut out = Output::zeros(name, self.dof());
        out.add(a, p);
        out.add(b, &-p);
        out.factor = Some(Factor {
            a,
            b: Some(b),
            multiplier: *p,
        });
        out
    }

    /// One of the paper's outputs as a linear combination of node and road
    /// displacements.
    pub fn output(&self, kind: OutputKind) -> Result<Output> {
        let name = kind.name();
        let s = Poly::linear(0.0, 1.0);
        let one = Poly::constant(1.0);
        let missing = |role| ModelError::MissingElement { output: name, role };
        match kind {
            OutputKind::SprungAcceleration => {
                let i = self
                    .mass_with(MassRole::Sprung)
                    .ok_or(missing("sprung mass"))?;
                let mut out = Output::zeros(name, self.dof());
                out.nodes[i] = Poly::monomial(1.0, 2);
                out.factor = Some(Factor {
                    a: Node::Mass(i),
                    b: None,
                    multiplier: out.nodes[i],
                });
                Ok(out)
            }
            OutputKind::Deflection => {
                let i = self
                    .mass_with(MassRole::Sprung)
                    .ok_or(missing("sprung mass"))?;
                let j = self
                    .mass_with(MassRole::Wheel)
                    .ok_or(missing("wheel mass"))?;
                Ok(self.across(name, Node::Mass(i), Node::Mass(j), &one))
            }
            OutputKind::RelativeDynamicLoad => {
                // Force on the wheel from every tyre link: Σ (k or c·s)(Z_b − Z_a)/G
                // with a the wheel side, b the road side.
                let mut out = Output::zeros(name, self.dof());
                let g = self.weight;
                let tyre: Vec<(&Link, Poly)> = Self::link_with(&self.springs, Role::Tyre)
                    .map(|l| (l, Poly::constant(l.value / g)))
                    .chain(
                        Self::link_with(&self.dampers, Role::Tyre)
                            .map(|l| (l, Poly::linear(0.0, l.value / g))),
                    )
                    .collect();
                let Some(&(first, _)) = tyre.first() else {
                    return Err(missing("tyre spring"));
                };
                let mut multiplier = Poly::zero();
                let mut shared_ends = true;
                for (l, p) in &tyre {
                    out.add(l.b, p);
                    out.add(l.a, &-p);
                    multiplier = &multiplier + p;
                    shared_ends &= (l.a, l.b) == (first.a, first.b);
                }
                if shared_ends {
                    out.factor = Some(Factor {
                        a: first.b,
                        b: Some(first.a),
                        multiplier,
                    });
                }
                Ok(out)
            }
            OutputKind::ShockAbsorberVelocity => {
                let l = Self::link_with(&self.dampers, Role::Suspension)
                    .next()
                    .ok_or(missing("shock absorber"))?;
                Ok(self.across(name, l.a, l.b, &s))
            }
            OutputKind::HvrsVelocity => {
                let l = Self::link_with(&self.dampers, Role::Hvrs)
                    .next()
                    .ok_or(missing("HVRS damper"))?;
                Ok(self.across(name, l.a, l.b, &s))
            }
            OutputKind::HvrsDeformation => {
                let l = Self::link_with(&self.springs, Role::Hvrs)
                    .next()
                    .ok_or(missing("HVRS spring"))?;
                Ok(self.across(name, l.a, l.b, &one))
            }
            OutputKind::WheelDeformationVelocity => {
                let l = Self::link_with(&self.dampers, Role::Tyre)
                    .next()
                    .ok_or(missing("tyre damper"))?;
                Ok(self.across(name, l.a, l.b, &s))
            }
        }
    }

    /// The base motion Z_a − Z_b (or Z_a alone when `b` is `None`), unscaled.
    pub fn base_output(&self, a: Node, b: Option<Node>) -> Output {
        let mut out = Output::zeros("base", self.dof());
        out.add(a, &Poly::constant(1.0));
        if let Some(b) = b {
            out.add(b, &Poly::constant(-1.0));
        }
        out
    }

    /// The relative velocity across damper `index` (in [`Network::dampers`]).
    pub fn damper_velocity(&self, index: usize) -> Option<Output> {
        let l = self.dampers.get(index)?;
        Some(self.across("damper_velocity", l.a, l.b, &Poly::linear(0.0, 1.0)))
    }

    /// True when the network has a link with this role among its dampers.
    pub fn has_damper(&self, role: Role) -> bool {
        self.dampers.iter().any(|l| l.role == role)
    }
}

impl Output {
    /// The zero output over `n` masses.
    pub fn zeros(name: &'static str, n: usize) -> Self {
        Self {
            name,
            nodes: vec![Poly::zero(); n],
            road: Poly::zero(),
            factor: None,
        }
    }

    fn add(&mut self, node: Node, p: &Poly) {
        match node {
            Node::Mass(i) => self.nodes[i] = &self.nodes[i] + p,
            Node::Road => self.road = &self.road + p,
        }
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
