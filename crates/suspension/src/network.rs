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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use crate::frequency::TransferSet;
    use crate::frequency::reference::node_response;
    use nalgebra::dmatrix;
    use num_complex::Complex64;
    use std::f64::consts::PI;

    fn paper() -> (Vehicle, HvrsElements) {
        let v = Vehicle::paper();
        let e = Design::new(1.2, 3.0, 0.05, 0.1, 0.3)
            .expect("a design")
            .physical(&v);
        (v, e)
    }

    #[test]
    fn the_traditional_car_is_the_two_mass_equations() {
        let (v, _) = paper();
        let cs = 5000.0;
        let m = Network::traditional(&v, cs).expect("a network").matrices();
        let (ks, ku, cu) = (v.ks(), v.ku(), v.cu());
        assert_eq!(m.m, dmatrix![v.ms(), 0.0; 0.0, v.mu()]);
        assert_eq!(m.k, dmatrix![ks, -ks; -ks, ks + ku]);
        assert_eq!(m.c, dmatrix![cs, -cs; -cs, cs + cu]);
        assert_eq!(m.kr.as_slice(), &[0.0, ku]);
        assert_eq!(m.cr.as_slice(), &[0.0, cu]);
    }

    #[test]
    fn the_hvrs_car_is_the_papers_eq_10() {
        // q = (zs, zh, zu): ks body–wheel, cs body–mh, kh ∥ ch mh–wheel,
        // ku ∥ cu wheel–road.
        let (v, e) = paper();
        let net = Network::hvrs(&v, &e).expect("a network");
        let m = net.matrices();
        let (ks, ku, cu) = (v.ks(), v.ku(), v.cu());
        let (cs, kh, ch, mh) = (e.cs, e.kh, e.ch, e.mh);
        assert_eq!(
            m.m,
            DMatrix::from_diagonal(&DVector::from_vec(vec![v.ms(), mh, v.mu()]))
        );
        assert_eq!(
            m.k,
            dmatrix![ks, 0.0, -ks; 0.0, kh, -kh; -ks, -kh, ks + kh + ku]
        );
        assert_eq!(
            m.c,
            dmatrix![cs, -cs, 0.0; -cs, cs + ch, -ch; 0.0, -ch, ch + cu]
        );
        assert_eq!(m.kr.as_slice(), &[0.0, 0.0, ku]);
        assert_eq!(m.cr.as_slice(), &[0.0, 0.0, cu]);
        assert_eq!(net.dof(), 3);
        assert_eq!(net.weight(), v.weight());
    }

    #[test]
    fn the_dynamic_stiffness_is_m_s2_plus_c_s_plus_k() {
        let (v, e) = paper();
        for net in [
            Network::traditional(&v, 4000.0).expect("a network"),
            Network::hvrs(&v, &e).expect("a network"),
        ] {
            let m = net.matrices();
            let (d, r) = net.dynamic_stiffness();
            let n = net.dof();
            assert_eq!(d.size(), n);
            for i in 0..n {
                for j in 0..n {
                    let p = d.get(i, j);
                    let want = [m.k[(i, j)], m.c[(i, j)], m.m[(i, j)]];
                    assert_eq!([p.coeff(0), p.coeff(1), p.coeff(2)], want, "({i}, {j})");
                }
                assert_eq!([r[i].coeff(0), r[i].coeff(1)], [m.kr[i], m.cr[i]]);
            }
        }
    }

    #[test]
    fn the_state_matrix_gives_the_accelerations_of_the_equations() {
        let (v, e) = paper();
        let m = Network::hvrs(&v, &e).expect("a network").matrices();
        let x = DVector::from_vec(vec![0.01, -0.02, 0.005, 0.3, -0.1, 0.7]);
        let (q, dq) = (x.rows(0, 3).into_owned(), x.rows(3, 3).into_owned());
        let dx = m.state_matrix() * &x;
        let accel = m.m.clone().try_inverse().expect("invertible") * (-&m.k * &q - &m.c * &dq);
        for i in 0..3 {
            assert_eq!(dx[i], dq[i]);
            assert!((dx[3 + i] - accel[i]).abs() < 1e-9 * accel[i].abs().max(1.0));
        }
    }

    /// Each output of the paper written out from its definition over the
    /// node displacements z (by role) and the road zr at s.
    fn by_definition(
        kind: OutputKind,
        z: &DVector<Complex64>,
        hvrs: bool,
        v: &Vehicle,
        s: Complex64,
    ) -> Complex64 {
        let zr = 1.0 / s;
        let (zs, zu) = (z[0], z[z.len() - 1]);
        let zh = if hvrs {
            z[1]
        } else {
            Complex64::new(f64::NAN, 0.0)
        };
        match kind {
            OutputKind::SprungAcceleration => s * s * zs,
            OutputKind::RelativeDynamicLoad => (v.ku() + v.cu() * s) * (zr - zu) / v.weight(),
            OutputKind::Deflection => zs - zu,
            OutputKind::ShockAbsorberVelocity => s * (zs - if hvrs { zh } else { zu }),
            OutputKind::HvrsVelocity => s * (zh - zu),
            OutputKind::HvrsDeformation => zh - zu,
            OutputKind::WheelDeformationVelocity => s * (zu - zr),
        }
    }

    #[test]
    fn each_outputs_transfer_is_its_definition_on_a_complex_solve() {
        let (v, e) = paper();
        let cars = [
            (Network::traditional(&v, e.cs).expect("a network"), false),
            (Network::hvrs(&v, &e).expect("a network"), true),
        ];
        for (net, hvrs) in &cars {
            let set = TransferSet::new(net);
            for hz in [0.7, 1.3, 9.0, 31.0] {
                let z = node_response(net, hz).expect("solves");
                let s = Complex64::new(0.0, 2.0 * PI * hz);
                for kind in OutputKind::ALL {
                    let hvrs_only =
                        matches!(kind, OutputKind::HvrsVelocity | OutputKind::HvrsDeformation);
                    let out = match net.output(kind) {
                        Ok(out) => out,
                        Err(ModelError::MissingElement { output, .. }) if hvrs_only && !hvrs => {
                            assert_eq!(output, kind.name());
                            continue;
                        }
                        Err(other) => panic!("{}: {other}", kind.name()),
                    };
                    let want = by_definition(kind, &z, *hvrs, &v, s);
                    let got = set.value(&set.transfer(&out), 2.0 * PI * hz);
                    assert!(
                        (got - want).norm() <= 1e-9 * want.norm(),
                        "{} at {hz} Hz: {got} vs {want}",
                        kind.name()
                    );
                    // Its factored form is the same output.
                    let f = out.factor.expect("every paper output factors");
                    let base = net.base_output(f.a, f.b);
                    let mut scaled = Output::zeros("scaled", net.dof());
                    for (i, p) in base.nodes.iter().enumerate() {
                        scaled.nodes[i] = p * &f.multiplier;
                    }
                    scaled.road = &base.road * &f.multiplier;
                    assert_eq!((scaled.nodes, scaled.road), (out.nodes.clone(), out.road));
                }
            }
        }
    }

    #[test]
    fn a_network_refuses_what_is_not_a_quarter_car() {
        let mass = |value| Mass {
            value,
            role: MassRole::Sprung,
        };
        let link = |b, value| Link {
            a: Node::Mass(0),
            b,
            value,
            role: Role::Tyre,
        };
        let ok = Network::new(vec![mass(1.0)], vec![link(Node::Road, 1.0)], vec![], 10.0);
        assert!(ok.is_ok());
        assert!(Network::new(vec![mass(0.0)], vec![], vec![], 10.0).is_err());
        assert!(Network::new(vec![], vec![], vec![], 10.0).is_err());
        assert!(Network::new(vec![mass(1.0); MAX_DOF + 1], vec![], vec![], 10.0).is_err());
        let beyond = Network::new(
            vec![mass(1.0)],
            vec![link(Node::Mass(1), 1.0)],
            vec![],
            10.0,
        );
        assert!(matches!(beyond, Err(ModelError::InvalidNetwork { .. })));
        let negative = Network::new(vec![mass(1.0)], vec![], vec![link(Node::Road, -1.0)], 10.0);
        assert!(matches!(negative, Err(ModelError::Negative { .. })));
        assert!(Network::new(vec![mass(1.0)], vec![], vec![], 0.0).is_err());
        // Without a tyre there is no dynamic load, without cs no cs velocity.
        let bare = ok.expect("a network");
        assert!(bare.output(OutputKind::RelativeDynamicLoad).is_ok());
        assert!(matches!(
            bare.output(OutputKind::ShockAbsorberVelocity),
            Err(ModelError::MissingElement { .. })
        ));
        assert!(matches!(
            bare.output(OutputKind::Deflection),
            Err(ModelError::MissingElement { .. })
        ));
    }

    #[test]
    fn damper_velocities_and_roles() {
        let (v, e) = paper();
        let net = Network::hvrs(&v, &e).expect("a network");
        assert!(net.has_damper(Role::Hvrs) && net.has_damper(Role::Tyre));
        assert!(
            !Network::traditional(&v, 1.0)
                .expect("a network")
                .has_damper(Role::Hvrs)
        );
        // Damper 1 is ch between mh and the wheel: s·(zh − zu).
        let d = net.damper_velocity(1).expect("three dampers");
        let s = Poly::linear(0.0, 1.0);
        assert_eq!(d.nodes, vec![Poly::zero(), s, -&s]);
        assert!(net.damper_velocity(3).is_none());
        let per = PerOutput::from_fn(|k| k.index() * 10);
        assert_eq!(per[OutputKind::HvrsDeformation], 50);
        let names: Vec<&str> = per.iter().map(|(k, _)| k.name()).collect();
        assert_eq!(names.len(), OutputKind::COUNT);
        assert!(
            OutputKind::ALL
                .iter()
                .enumerate()
                .all(|(i, k)| k.index() == i)
        );
    }
}
