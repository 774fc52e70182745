//! The paper's two configurations as networks: the traditional 2-DOF and
//! the HVRS 3-DOF quarter car (Eq. 10).

use super::*;
use crate::design::HvrsElements;

impl Network {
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
}
