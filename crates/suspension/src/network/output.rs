//! The paper's outputs: linear combinations of the node and road
//! displacements, their kinds, and a value per kind.

use super::*;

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

impl<T: Copy> PerOutput<T> {
    /// The same value for every kind.
    pub const fn splat(value: T) -> Self {
        Self([value; OutputKind::COUNT])
    }
}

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

impl Network {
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
                Ok(self.acceleration(name, i))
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
            OutputKind::RelativeDynamicLoad => self.tyre_load(name).ok_or(missing("tyre spring")),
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

    /// The acceleration s²·Z of mass `i`.
    fn acceleration(&self, name: &'static str, i: usize) -> Output {
        let mut out = Output::zeros(name, self.dof());
        out.nodes[i] = Poly::monomial(1.0, 2);
        out.factor = Some(Factor {
            a: Node::Mass(i),
            b: None,
            multiplier: out.nodes[i],
        });
        out
    }

    /// The relative dynamic tyre load: the force on the wheel from every
    /// tyre link over G (`None` without a tyre link).
    fn tyre_load(&self, name: &'static str) -> Option<Output> {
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
        let &(first, _) = tyre.first()?;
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
        Some(out)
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
