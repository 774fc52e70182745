//! The shipped HVRS car's forces compiled for its shape: three masses
//! (sprung, HVRS, wheel, in that order), the suspension spring from the
//! body to the wheel, the shock absorber from the body to the HVRS mass,
//! the tyre from the wheel to the road, and one nonlinear element (the
//! paper's gas spring and one-way valve, or any [`HvrsElement`](super::HvrsElement))
//! between the HVRS mass and the wheel.
//!
//! [`System`] evaluates any model's forces with dense N × N sums and a loop
//! over its groups of nonlinear elements; this is the same evaluation
//! with the terms the shape makes exactly zero left out and the one group
//! called directly, every remaining operation in the general order. So its
//! numbers are bitwise [`System`]'s: a term left out is `0·x`, and
//! `y − (0·x + c·v)` is `y − c·v` for finite values (the sign of an exact
//! zero aside, which no metric reads). RK4 steps it through [`Forces`]
//! (`stepper::Rk4With`) and the measuring loop reads each point's outputs
//! and powers through [`Reading`] (`measure_reading`: the tyre's and the
//! dampers' sums of one term each, without their loops); the general
//! evaluation stays the reference (tested bitwise over whole runs) and the
//! path of every other model.

use super::element::Laws;
use super::measure::{Instant, Outputs, Powers, Reading};
use super::road::RoadSamples;
use super::stepper::Point;
use super::system::{Forces, NonlinearState, Pieces, Rates, System, role_index};
use crate::network::Role;

/// Masses of the shape, in order.
const SPRUNG: usize = 0;
const HVRS: usize = 1;
const WHEEL: usize = 2;

/// The HVRS car's forces, compiled (see the module). `LINKED` for any HVRS
/// element: linear elements (kh, ch) may join the HVRS mass and the wheel
/// beside the nonlinear ones (a progressive spring beside the design's kh
/// and ch), and laws beyond the gas spring, valve and end-stop are summed
/// (`Laws::others`). Without, the element is those three laws alone (the
/// paper's gas spring and valve): the linear terms are exactly zero and
/// left out, and the others' loop with them (its call through a trait
/// object would keep the state out of registers across the stages).
#[derive(Debug, Clone, Copy)]
pub(crate) struct HvrsCar<'a, const LINKED: bool> {
    /// The stiffness (N/m) and damping (N·s/m) matrices' entries the shape
    /// may hold: row sprung (k00, c00, c01, k02), row HVRS (c10, k11, c11,
    /// k12, c12), row wheel (k20, k21, c21, k22, c22).
    k00: f64,
    c00: f64,
    c01: f64,
    k02: f64,
    c10: f64,
    k11: f64,
    c11: f64,
    k12: f64,
    c12: f64,
    k20: f64,
    k21: f64,
    c21: f64,
    k22: f64,
    c22: f64,
    /// The road's stiffness (N/m) and damping (N·s/m) on the wheel.
    kr: f64,
    cr: f64,
    /// 1/mass of each mass, 1/kg.
    minv: [f64; 3],
    /// The laws between the HVRS mass and the wheel.
    laws: &'a Laws,
    /// The shock absorber's damping (body to HVRS mass) and a linear HVRS
    /// damper's (HVRS mass to wheel, `LINKED` only), N·s/m, for the powers.
    shock_damper: f64,
    hvrs_damper: Option<f64>,
    /// The tyre's stiffness (N/m) and damping (N·s/m), for the load.
    tyre: (f64, f64),
    /// The car's weight, N.
    weight: f64,
}

impl<'a, const LINKED: bool> HvrsCar<'a, LINKED> {
    /// The compiled forces of `sys` when it has the shape (see the module),
    /// otherwise None (the general evaluation then runs).
    pub(crate) fn of<const N: usize>(sys: &'a System<N>) -> Option<Self> {
        if N != 3 || (sys.sprung, sys.wheel, sys.stroke) != (SPRUNG, WHEEL, Some((HVRS, WHEEL))) {
            return None;
        }
        let (a, b, role, laws) = sys.single_group()?;
        if (a, b, role) != (HVRS, Some(WHEEL), Role::Hvrs) || (!LINKED && laws.others() > 0) {
            return None;
        }
        // The entries the evaluation leaves out must be exactly zero.
        let (k, c) = (&sys.k, &sys.c);
        let mut zero = vec![
            k[0][1], k[1][0], c[0][2], c[2][0], sys.kr[0], sys.kr[1], sys.cr[0], sys.cr[1],
        ];
        if !LINKED {
            zero.extend([k[1][1], k[1][2], k[2][1], c[1][2], c[2][1]]);
        }
        if zero.iter().any(|&x| x != 0.0) {
            return None;
        }
        // The powers' and the load's links: the shock absorber, a linear
        // HVRS damper when linked, the tyre on the wheel.
        let (shock_damper, hvrs_damper) = match sys.dampers.as_slice() {
            [(SPRUNG, HVRS, c, Role::Suspension)] => (*c, None),
            [
                (SPRUNG, HVRS, c, Role::Suspension),
                (HVRS, WHEEL, h, Role::Hvrs),
            ] if LINKED => (*c, Some(*h)),
            _ => return None,
        };
        let tyre = match sys.tyre.as_slice() {
            [(WHEEL, k, c)] => (*k, *c),
            _ => return None,
        };
        Some(Self {
            k00: k[0][0],
            c00: c[0][0],
            c01: c[0][1],
            k02: k[0][2],
            c10: c[1][0],
            k11: k[1][1],
            c11: c[1][1],
            k12: k[1][2],
            c12: c[1][2],
            k20: k[2][0],
            k21: k[2][1],
            c21: c[2][1],
            k22: k[2][2],
            c22: c[2][2],
            kr: sys.kr[2],
            cr: sys.cr[2],
            minv: [sys.minv[0], sys.minv[1], sys.minv[2]],
            laws,
            shock_damper,
            hvrs_damper,
            tyre,
            weight: sys.weight,
        })
    }

    /// [`System`]'s evaluation on this shape: each row's sum in the order
    /// of its row (road, then the masses in turn), the zero terms left out.
    #[inline(always)]
    fn evaluate<const N: usize, const TRACK: bool>(
        &self,
        held: Pieces,
        q: &[f64; N],
        v: &[f64; N],
        zr: f64,
        vr: f64,
    ) -> ([f64; N], NonlinearState) {
        let (q0, q1, q2) = (q[SPRUNG], q[HVRS], q[WHEEL]);
        let (v0, v1, v2) = (v[SPRUNG], v[HVRS], v[WHEEL]);
        // 0·zr + 0·vr − (…): the sums start from the first nonzero term.
        let mut f0 = -(self.k00 * q0 + self.c00 * v0);
        f0 -= self.c01 * v1;
        f0 -= self.k02 * q2;
        let mut f1 = -(self.c10 * v0);
        let mut f2 = self.kr * zr + self.cr * vr;
        f2 -= self.k20 * q0;
        if LINKED {
            f1 -= self.k11 * q1 + self.c11 * v1;
            f1 -= self.k12 * q2 + self.c12 * v2;
            f2 -= self.k21 * q1 + self.c21 * v1;
        } else {
            f1 -= self.c11 * v1;
        }
        f2 -= self.k22 * q2 + self.c22 * v2;
        let st = self.laws.state_of::<LINKED>(held as u16, q2 - q1, v2 - v1);
        f1 += st.force;
        f2 -= st.force;
        let mut nonlinear = NonlinearState::default();
        if TRACK {
            nonlinear.power[role_index(Role::Hvrs)] += st.power;
            nonlinear.engaged |= st.engaged;
        }
        let mut a = [0.0; N];
        a[SPRUNG] = f0 * self.minv[0];
        a[HVRS] = f1 * self.minv[1];
        a[WHEEL] = f2 * self.minv[2];
        (a, nonlinear)
    }
}

impl<const N: usize, const LINKED: bool> Forces<N> for HvrsCar<'_, LINKED> {
    #[inline(always)]
    fn pieces(&self, q: &[f64; N], v: &[f64; N], _zr: f64, _vr: f64) -> Pieces {
        self.laws
            .pieces_of::<false>(q[WHEEL] - q[HVRS], v[WHEEL] - v[HVRS]) as Pieces
    }

    /// The laws sit between two masses: no road.
    #[inline(always)]
    fn pieces_at_time(&self, _: &RoadSamples, _t: f64, q: &[f64; N], v: &[f64; N]) -> Pieces {
        Forces::<N>::pieces(self, q, v, 0.0, 0.0)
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
        self.evaluate::<N, false>(held, q, v, zr, vr).0
    }

    #[inline(always)]
    fn rates_on(&self, held: Pieces, q: &[f64; N], v: &[f64; N], zr: f64, vr: f64) -> Rates<N> {
        let (a, nonlinear) = self.evaluate::<N, true>(held, q, v, zr, vr);
        Rates { a, nonlinear }
    }
}

impl<const N: usize, const LINKED: bool> Reading<N> for HvrsCar<'_, LINKED> {
    /// The general reading (`measure`'s `instant`) on this shape: each sum
    /// over the tyre's links and over a role's dampers has its one term.
    #[inline(always)]
    fn instant(&self, _sys: &System<N>, p: &Point<N>) -> Instant {
        let (q, v) = (&p.x.q, &p.x.v);
        let nl = &p.rates.nonlinear;
        let (k, c) = self.tyre;
        let mut load = 0.0;
        load += k * (p.zr - q[WHEEL]) + c * (p.vr - v[WHEEL]);
        let mut tyre = 0.0;
        tyre += c * (v[WHEEL] - p.vr) * (v[WHEEL] - p.vr);
        load += nl.tyre_force;
        let mut linear = [0.0; 3];
        let d = v[SPRUNG] - v[HVRS];
        linear[role_index(Role::Suspension)] += self.shock_damper * d * d;
        if let Some(h) = self.hvrs_damper {
            let d = v[HVRS] - v[WHEEL];
            linear[role_index(Role::Hvrs)] += h * d * d;
        }
        let power = |r: Role| linear[role_index(r)] + nl.power[role_index(r)];
        Instant {
            t: p.t,
            outputs: Outputs {
                accel: p.rates.a[SPRUNG],
                dyn_load: load / self.weight,
                deflection: q[SPRUNG] - q[WHEEL],
                hvrs_stroke: q[HVRS] - q[WHEEL],
            },
            powers: Powers {
                shock_absorber: power(Role::Suspension),
                tyre: tyre + nl.power[role_index(Role::Tyre)],
                hvrs: power(Role::Hvrs),
                road: load * p.vr,
            },
            engaged: nl.engaged,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::TimeMetric;
    use crate::time::measure::{Measured, measure, measure_reading};
    use crate::time::stepper::{Rk4, Rk4With};
    use crate::time::{
        ElementState, EndStop, ForceElement, GasSpring, HvrsElement, Linearised, ProfileSpec,
        ProgressiveSpring, RoadSamples, TimeModel,
    };
    use crate::{Design, FrequencyModel, Vehicle};

    fn road() -> RoadSamples {
        let spec = ProfileSpec {
            duration_s: 10.0,
            ..ProfileSpec::paper()
        };
        RoadSamples::generate(&spec, 5e-5).unwrap()
    }

    /// Every number a run gives, as bits: the metrics, the counts, the records.
    fn bits(m: &Measured) -> Vec<u64> {
        let mut out: Vec<u64> = TimeMetric::ALL
            .iter()
            .map(|t| t.get(&m.metrics).to_bits())
            .collect();
        out.extend([m.steps as u64, m.switches as u64, m.duration.to_bits()]);
        if let Some(s) = &m.series {
            for x in [&s.accel, &s.dyn_load, &s.deflection, &s.hvrs_stroke] {
                out.extend(x.iter().map(|v| v.to_bits()));
            }
        }
        out
    }

    /// The HVRS car with the paper's gas spring and valve, with an end-stop
    /// that engages, with a progressive spring beside kh and ch, and with a
    /// law the inner loop does not list beside the gas spring: the
    /// compiled forces give the general evaluation's run bitwise, with and
    /// without the comfort metrics, records (the method's own points and
    /// interpolated ones) and a warm-up.
    #[test]
    fn compiled_forces_give_the_general_run_bitwise() {
        let road = road();
        for design in [
            Design::paper(),
            Design::new(2.0, 8.0, 0.01, 0.15, 0.3).unwrap(),
        ] {
            let (_, h) = FrequencyModel::paper().unwrap().networks(&design).unwrap();
            let e = design.physical(&Vehicle::paper());
            let gas = HvrsElement::gas(GasSpring::paper(), e.ch, 0.1).unwrap();
            let elements = [
                gas.clone(),
                gas.with_endstop(EndStop::new(0.004, 20.0 * e.kh).unwrap()),
                HvrsElement::linear(e.kh, e.ch)
                    .unwrap()
                    .with(ProgressiveSpring::new(0.3 * e.kh, 0.005).unwrap()),
                HvrsElement::gas(GasSpring::paper(), e.ch, 0.1)
                    .unwrap()
                    .with(Unlisted(ProgressiveSpring::new(0.3 * e.kh, 0.005).unwrap())),
            ];
            for (i, element) in elements.into_iter().enumerate() {
                let model = TimeModel::with_element(&h, element).unwrap();
                let sys = System::<3>::new(&model).unwrap();
                // The linked shape is the separate one's superset.
                let separate = HvrsCar::<false>::of(&sys);
                assert_eq!(separate.is_some(), i < 2);
                let linked = HvrsCar::<true>::of(&sys).expect("the shipped HVRS car compiles");
                for (warmup, record, comfort) in [
                    (0.0, None, false),
                    (1.0, Some(1e-3), true),
                    (0.5, Some(3.3e-4), false),
                ] {
                    let want = measure(&sys, &road, &mut Rk4::new(1e-4), warmup, record, comfort);
                    let want = want.unwrap();
                    // The compiled forces and reading, each shape that compiles.
                    let run = |car: &dyn Fn() -> Result<Measured, crate::ModelError>| {
                        let got = car().unwrap();
                        assert_eq!(bits(&got), bits(&want), "element {i}, {warmup} {record:?}");
                    };
                    let (w, r, c) = (warmup, record, comfort);
                    run(&|| {
                        let mut stepper = Rk4With::new(1e-4, linked);
                        measure_reading(&sys, &linked, &road, &mut stepper, w, r, c)
                    });
                    if let Some(car) = separate {
                        run(&|| {
                            let mut stepper = Rk4With::new(1e-4, car);
                            measure_reading(&sys, &car, &road, &mut stepper, w, r, c)
                        });
                    }
                    assert!(want.metrics.power_total.is_finite());
                    // The valve switched: the general path located the switches.
                    assert!(i == 2 || want.switches > 100, "{}", want.switches);
                }
            }
        }
    }

    /// A law the inner loop does not list, summed through its trait object
    /// (`Laws::others`): only the linked shape takes it.
    #[derive(Debug)]
    struct Unlisted(ProgressiveSpring);

    impl ForceElement for Unlisted {
        fn name(&self) -> &'static str {
            "unlisted"
        }
        fn state(&self, s: f64, sd: f64) -> ElementState {
            self.0.state(s, sd)
        }
        fn linearised(&self) -> Linearised {
            self.0.linearised()
        }
        fn stiffest(&self, stroke: f64) -> Linearised {
            self.0.stiffest(stroke)
        }
    }

    /// Models of another shape do not compile: the general evaluation runs.
    #[test]
    fn other_shapes_run_the_general_evaluation() {
        let (t, h) = FrequencyModel::paper()
            .unwrap()
            .networks(&Design::paper())
            .unwrap();
        // Linear: no nonlinear group.
        let linear = System::<3>::new(&TimeModel::linear(&h)).unwrap();
        assert!(HvrsCar::<true>::of(&linear).is_none());
        let traditional = System::<2>::new(&TimeModel::linear(&t)).unwrap();
        assert!(HvrsCar::<true>::of(&traditional).is_none());
        // The gas spring's model compiles.
        let e = Design::paper().physical(&Vehicle::paper());
        let gas = HvrsElement::gas(GasSpring::paper(), e.ch, 0.1).unwrap();
        let model = TimeModel::with_element(&h, gas).unwrap();
        let mut sys = System::<3>::new(&model).unwrap();
        assert!(HvrsCar::<false>::of(&sys).is_some());
        // A term the compiled sums leave out that is not zero: a link
        // between the HVRS mass and the wheel needs the linked shape, one
        // from the body to the road neither.
        sys.k[1][2] = 1.0;
        assert!(HvrsCar::<false>::of(&sys).is_none());
        assert!(HvrsCar::<true>::of(&sys).is_some());
        sys.cr[0] = 1.0;
        assert!(HvrsCar::<true>::of(&sys).is_none());
    }
}
