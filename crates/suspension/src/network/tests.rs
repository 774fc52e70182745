//! Unit tests of the networks: the paper's equations, the outputs against
//! complex solves.

// Matrix entries indexed as in the equations.
#![allow(clippy::needless_range_loop)]

use super::*;
use crate::design::{Design, HvrsElements};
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
