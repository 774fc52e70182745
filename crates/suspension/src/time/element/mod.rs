//! Force elements of the time-domain model: a force law between two nodes
//! with the energy it stores, the power it dissipates and its linearisation.
//!
//! An element sits between nodes `a` and `b` of a [`TimeModel`](super::TimeModel)
//! and acts on the stroke s = z_b − z_a (m) and its rate ṡ (m/s); its force
//! F(s, ṡ) pushes `a` by +F and `b` by −F (for the HVRS, a is the HVRS mass,
//! b the wheel, and s > 0 in compression). The linear springs and dampers of
//! a network, the paper's gas spring, the one-way valve and the end-stop are
//! implementations; a new element (a second HVRS type, a nonlinear shock
//! absorber) is one file implementing [`ForceElement`], tested by one line in
//! the contract suite (`contract/mod.rs`), and called directly by the inner
//! loop after one line in the `builtin_laws!` list below.

#[cfg(test)]
mod contract;
mod endstop;
mod gas;
mod gas_table;
mod linear;
mod progressive;
mod valve;

pub use endstop::EndStop;
pub use gas::{GAS_GUARD, GasSpring};
pub use gas_table::GasTable;
pub use linear::{LinearDamper, LinearSpring};
pub use progressive::ProgressiveSpring;
pub use valve::OneWayDamper;

use crate::error::Result;
use std::any::Any;
use std::fmt::Debug;
use std::sync::Arc;

/// An element's force, what it dissipates and stores, at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementState {
    /// Force F pushing node a (and −F on node b), N.
    pub force: f64,
    /// Power dissipated, W (≥ 0 for a passive element).
    pub power: f64,
    /// Energy stored, J (zero at rest).
    pub energy: f64,
    /// True while a limit (an end-stop) is engaged.
    pub engaged: bool,
}

/// Stiffness and damping of an element: its slopes at rest
/// ([`ForceElement::linearised`]) or their bounds over a stroke
/// ([`ForceElement::stiffest`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Linearised {
    /// ∂F/∂s, N/m.
    pub stiffness: f64,
    /// ∂F/∂ṡ, N·s/m.
    pub damping: f64,
}

/// A force law between two nodes.
pub trait ForceElement: Debug + Send + Sync + Any {
    /// A short name for reports ("gas spring", "one-way valve").
    fn name(&self) -> &'static str;

    /// Force, dissipated power and stored energy at stroke `s` (m) and stroke
    /// rate `sd` (m/s). The force must be the derivative of the stored energy
    /// plus a dissipative part (F_d·ṡ = power), or the energy balance breaks.
    fn state(&self, s: f64, sd: f64) -> ElementState;

    /// The element linearised at rest (s = 0, ṡ → 0): ∂F/∂s and ∂F/∂ṡ
    /// there, what a linear (frequency-domain) model of it takes. A law
    /// whose slope jumps at rest (a one-way valve) gives one of its pieces'
    /// slopes there.
    fn linearised(&self) -> Linearised;

    /// The stiffest and most damped the element is over strokes
    /// |s| ≤ `stroke` (m) at any rate: bounds on |∂F/∂s| (N/m) and
    /// |∂F/∂ṡ| (N·s/m). The integrators' step limit
    /// ([`TimeModel::fastest_mode_within`](crate::time::TimeModel::fastest_mode_within))
    /// and the default end-stop stiffness of a study use it. No default: a
    /// law that stiffens (a gas spring, a bump rubber) is far stiffer than
    /// at rest, and the contract suite checks the bound.
    fn stiffest(&self, stroke: f64) -> Linearised;

    /// Which smooth piece of the law holds at stroke `s` (m) and rate `sd`
    /// (m/s), numbered 0 to [`MAX_PIECE`]; 0 everywhere (the default) for a
    /// law whose force is smooth. A law whose force or its slope jumps
    /// between regions (a valve that switches, a stop that engages) numbers
    /// them, so that the integrators hold one piece through each step and
    /// locate where it changes: RK4 and Dormand–Prince keep their order only
    /// on a smooth right-hand side.
    fn piece(&self, _s: f64, _sd: f64) -> u8 {
        0
    }

    /// The state with piece `piece` held: that piece's formula, continued
    /// smoothly beyond its region (an integrator's stage may step slightly
    /// past a switch before it is located). [`ForceElement::state`] must
    /// equal `state_on(piece(s, sd), s, sd)`; the default, for a smooth
    /// law, ignores the piece.
    fn state_on(&self, _piece: u8, s: f64, sd: f64) -> ElementState {
        self.state(s, sd)
    }

    /// `Some` when the element is exactly linear: the model then stamps it
    /// into the constant stiffness and damping matrices instead of evaluating
    /// it at every stage.
    fn as_linear(&self) -> Option<Linearised> {
        None
    }
}

/// The highest piece number a law may use ([`ForceElement::piece`]): each
/// law's piece is held in two bits.
pub const MAX_PIECE: u8 = 3;

/// The laws of a custom kind that one pair of nodes may hold beside the
/// shipped ones (their pieces fill the rest of a 16-bit code).
pub(crate) const MAX_OTHER_LAWS: usize = 5;

/// The force laws the inner loop calls directly, from one list: each entry
/// names a variant of [`Builtin`] and a `Copy` element type. [`Law::of`]
/// recognises an element of a listed type behind its trait object (by
/// [`Any`]) and the inner loop then calls its `piece` and `state_on`
/// without the indirection; an element not listed runs through its trait
/// object, with the same results.
macro_rules! builtin_laws {
    ($($(#[$doc:meta])* $variant:ident($ty:ty),)+) => {
        /// The force laws this crate ships, called directly in the inner loop.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum Builtin {
            $($(#[$doc])* $variant($ty),)+
        }

        impl Builtin {
            /// The element as a listed law, if it is one.
            fn of(e: &dyn ForceElement) -> Option<Self> {
                let any: &dyn Any = e;
                $(if let Some(x) = any.downcast_ref::<$ty>() {
                    return Some(Builtin::$variant(*x));
                })+
                None
            }

            #[inline(always)]
            fn piece(&self, s: f64, sd: f64) -> u8 {
                match self {
                    $(Builtin::$variant(x) => x.piece(s, sd),)+
                }
            }

            #[inline(always)]
            fn state_on(&self, piece: u8, s: f64, sd: f64) -> ElementState {
                match self {
                    $(Builtin::$variant(x) => x.state_on(piece, s, sd),)+
                }
            }
        }
    };
}

builtin_laws! {
    /// The gas spring.
    Gas(GasSpring),
    /// The one-way valve.
    Valve(OneWayDamper),
    /// The end-stop.
    EndStop(EndStop),
    /// The progressive spring.
    Progressive(ProgressiveSpring),
}

/// An element as the inner loop holds it.
#[derive(Debug, Clone)]
pub(crate) enum Law {
    /// A shipped law, inlined.
    Builtin(Builtin),
    /// Any other element, through its trait object.
    Other(Arc<dyn ForceElement>),
}

impl Law {
    pub(crate) fn of(e: &Arc<dyn ForceElement>) -> Self {
        match Builtin::of(e.as_ref()) {
            Some(b) => Law::Builtin(b),
            None => Law::Other(Arc::clone(e)),
        }
    }

    #[inline(always)]
    pub(crate) fn piece(&self, s: f64, sd: f64) -> u8 {
        match self {
            Law::Builtin(b) => b.piece(s, sd),
            Law::Other(e) => e.piece(s, sd).min(MAX_PIECE),
        }
    }

    #[inline(always)]
    pub(crate) fn state_on(&self, piece: u8, s: f64, sd: f64) -> ElementState {
        match self {
            Law::Builtin(b) => b.state_on(piece, s, sd),
            Law::Other(e) => e.state_on(piece, s, sd),
        }
    }
}

/// Laws acting in parallel between one pair of nodes, as the inner loop
/// holds them: the first gas spring (tabulated, [`GasTable`]), valve and
/// end-stop each in a slot of its own (called without a loop or a match), any
/// further law in `rest`. The states are summed in that order: gas, valve,
/// end-stop, the rest.
#[derive(Debug, Clone, Default)]
pub(crate) struct Laws {
    gas: Option<GasTable>,
    /// The valve and its pieces' dampings ([`OneWayDamper::dampings`]).
    valve: Option<(OneWayDamper, [f64; 2])>,
    endstop: Option<EndStop>,
    rest: Vec<Law>,
}

impl Laws {
    /// Adds a law.
    pub(crate) fn push(&mut self, law: Law) {
        match law {
            Law::Builtin(Builtin::Gas(g)) if self.gas.is_none() => {
                self.gas = Some(GasTable::new(&g))
            }
            Law::Builtin(Builtin::Valve(v)) if self.valve.is_none() => {
                self.valve = Some((v, v.dampings()))
            }
            Law::Builtin(Builtin::EndStop(e)) if self.endstop.is_none() => self.endstop = Some(e),
            other => self.rest.push(other),
        }
    }

    /// Laws of a custom kind beyond the shipped slots.
    pub(crate) fn others(&self) -> usize {
        self.rest.len()
    }

    /// The pieces the laws are in at stroke `s` (m) and rate `sd` (m/s), as
    /// one code: two bits a law, valve in bits 0–1, end-stop 2–3, the other
    /// laws from bit 4 on (the gas spring is smooth).
    #[inline(always)]
    pub(crate) fn pieces(&self, s: f64, sd: f64) -> u16 {
        self.pieces_of::<true>(s, sd)
    }

    /// [`Laws::pieces`], the other laws read only with `OTHERS` (without,
    /// the same code when there are none: [`Laws::others`] is 0).
    #[inline(always)]
    pub(crate) fn pieces_of<const OTHERS: bool>(&self, s: f64, sd: f64) -> u16 {
        let mut code = 0u16;
        if let Some((v, _)) = &self.valve {
            code |= v.piece(s, sd) as u16;
        }
        if let Some(e) = &self.endstop {
            code |= (e.piece(s, sd) as u16) << 2;
        }
        // At most MAX_OTHER_LAWS of them (System::new refuses more).
        if OTHERS {
            for (k, l) in self.rest.iter().enumerate() {
                code |= (l.piece(s, sd) as u16) << (4 + 2 * k);
            }
        }
        code
    }

    /// The summed state with the pieces of `code` ([`Laws::pieces`]) held.
    #[inline(always)]
    pub(crate) fn state_on(&self, code: u16, s: f64, sd: f64) -> ElementState {
        self.state_of::<true>(code, s, sd)
    }

    /// [`Laws::state_on`], the other laws summed only with `OTHERS`
    /// (without, the same state when there are none).
    #[inline(always)]
    pub(crate) fn state_of<const OTHERS: bool>(&self, code: u16, s: f64, sd: f64) -> ElementState {
        let mut out = ElementState::default();
        let mut add = |st: ElementState| {
            out.force += st.force;
            out.power += st.power;
            out.energy += st.energy;
            out.engaged |= st.engaged;
        };
        if let Some(g) = &self.gas {
            let (force, energy) = g.force_energy(s);
            add(ElementState {
                force,
                power: 0.0,
                energy,
                engaged: false,
            });
        }
        if let Some((_, c)) = &self.valve {
            // Its pieces are 0 and 1 (`OneWayDamper::state_on`).
            add(OneWayDamper::state_damped(c[(code & 1) as usize], sd));
        }
        if let Some(e) = &self.endstop {
            add(e.state_on(((code >> 2) & 3) as u8, s, sd));
        }
        if OTHERS {
            for (k, l) in self.rest.iter().enumerate() {
                add(l.state_on(((code >> (4 + 2 * k)) & 3) as u8, s, sd));
            }
        }
        out
    }
}

/// The HVRS between its mass and the wheel as a set of force elements acting
/// in parallel: a spring law, a damper (symmetric or a one-way valve) and
/// optionally an end-stop, or any other [`ForceElement`].
#[derive(Debug, Clone, Default)]
pub struct HvrsElement {
    elements: Vec<Arc<dyn ForceElement>>,
}

impl HvrsElement {
    /// No element yet (add them with [`HvrsElement::with`]).
    pub fn new() -> Self {
        Self::default()
    }

    /// A linear, symmetric element: kh (N/m) in parallel with ch (N·s/m).
    pub fn linear(kh: f64, ch: f64) -> Result<Self> {
        Ok(Self::new()
            .with(LinearSpring::new(kh)?)
            .with(LinearDamper::new(ch)?))
    }

    /// The gas spring with a one-way valve: damping ch (N·s/m) while the
    /// stroke grows, r·ch while it shrinks (r ≥ 0; 1 is symmetric).
    pub fn gas(gas: GasSpring, ch: f64, return_ratio: f64) -> Result<Self> {
        Ok(Self::new()
            .with(gas)
            .with(OneWayDamper::new(ch, return_ratio)?))
    }

    /// The same element with an end-stop beyond its stroke limit.
    pub fn with_endstop(self, stop: EndStop) -> Self {
        self.with(stop)
    }

    /// Adds any force element in parallel.
    pub fn with(mut self, element: impl ForceElement + 'static) -> Self {
        self.elements.push(Arc::new(element));
        self
    }

    /// Adds an element already shared (the inner loop still calls a
    /// listed law directly: it looks behind the pointer).
    pub fn with_shared(mut self, element: Arc<dyn ForceElement>) -> Self {
        self.elements.push(element);
        self
    }

    /// The elements, in the order they were added.
    pub fn elements(&self) -> &[Arc<dyn ForceElement>] {
        &self.elements
    }

    /// The elements' combined state (their forces, powers and energies summed
    /// in order) at stroke `s` (m) and rate `sd` (m/s).
    pub fn state(&self, s: f64, sd: f64) -> ElementState {
        combine(&self.elements, s, sd)
    }

    /// The elements' combined linearisation at rest (their
    /// [`ForceElement::linearised`] summed).
    pub fn linearised(&self) -> Linearised {
        sum(self.elements.iter().map(|e| e.linearised()))
    }

    /// The elements' combined bound over strokes |s| ≤ `stroke` (m): their
    /// [`ForceElement::stiffest`] summed (a bound on the sum's slopes).
    pub fn stiffest(&self, stroke: f64) -> Linearised {
        sum(self.elements.iter().map(|e| e.stiffest(stroke)))
    }
}

fn sum(parts: impl Iterator<Item = Linearised>) -> Linearised {
    parts.fold(Linearised::default(), |acc, l| Linearised {
        stiffness: acc.stiffness + l.stiffness,
        damping: acc.damping + l.damping,
    })
}

/// Sums the states of elements acting in parallel.
#[inline(always)]
pub(crate) fn combine(elements: &[Arc<dyn ForceElement>], s: f64, sd: f64) -> ElementState {
    let mut out = ElementState::default();
    for e in elements {
        let st = e.state(s, sd);
        out.force += st.force;
        out.power += st.power;
        out.energy += st.energy;
        out.engaged |= st.engaged;
    }
    out
}

#[cfg(test)]
mod piece_tests {
    use super::*;

    /// Every shipped law: its state is its piece's state, and each piece's
    /// formula is smooth across the switch (continued, not clipped).
    #[test]
    fn state_is_the_state_of_its_piece() {
        let laws: [&dyn ForceElement; 5] = [
            &OneWayDamper::new(900.0, 0.1).unwrap(),
            &OneWayDamper::new(900.0, 1.0).unwrap(),
            &EndStop::new(0.006, 2e6).unwrap(),
            &GasSpring::paper(),
            &ProgressiveSpring::new(1.5e5, 0.01).unwrap(),
        ];
        let grid = [-0.01, -0.006, -0.003, 0.0, 0.002, 0.006, 0.0061, 0.012];
        for law in laws {
            for s in grid {
                for sd in [-0.4, -1e-9, 0.0, 1e-9, 0.3] {
                    let p = law.piece(s, sd);
                    assert!(p <= MAX_PIECE);
                    assert_eq!(
                        law.state(s, sd),
                        law.state_on(p, s, sd),
                        "{} {s} {sd}",
                        law.name()
                    );
                }
            }
        }
        // The valve: full damping while |s| grows, r·c otherwise (also at
        // s·ṡ = 0); symmetric, one piece.
        let v = OneWayDamper::new(900.0, 0.1).unwrap();
        assert_eq!(
            (v.piece(0.01, 0.2), v.piece(0.01, -0.2), v.piece(0.0, 0.2)),
            (1, 0, 0)
        );
        assert_eq!(v.state_on(0, 0.01, 0.2).force, 0.1 * 900.0 * 0.2);
        assert_eq!(OneWayDamper::new(900.0, 1.0).unwrap().piece(0.01, 0.2), 0);
        // The stop: free at the limit, its pieces continued linearly past it.
        let e = EndStop::new(0.006, 2e6).unwrap();
        assert_eq!(
            (
                e.piece(0.006, 0.0),
                e.piece(0.0061, 0.0),
                e.piece(-0.0061, 0.0)
            ),
            (0, 1, 2)
        );
        assert!((e.state_on(1, 0.005, 0.0).force + 2e6 * 0.001).abs() < 1e-9);
        assert!((e.state_on(2, -0.005, 0.0).force - 2e6 * 0.001).abs() < 1e-9);
    }
}
