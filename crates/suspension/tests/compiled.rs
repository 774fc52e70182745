//! The compiled closed-form path against its oracles: the generic
//! `TransferSet` path (coefficient by coefficient) and the complex-solve
//! reference (every metric, every plan, to 1e-12), and the dispatched build
//! against the portable one (bitwise).

use suspension::frequency::compiled::{self, QuarterCar};
use suspension::frequency::fast::Needs;
use suspension::frequency::{TransferSet, compiled::Coefficients};
use suspension::samples::random_designs;
use suspension::{
    Blend, Design, FrequencyGrid, FrequencyModel, Metric, Network, OutputKind, Road, RoadClass,
    Vehicle,
};

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// |det|² and every |N|²/(x^q) of the compiled coefficients against the
/// TransferSet of the same network, over 0.01–1000 Hz.
fn check_network<const R: usize, const I: usize, const M: usize>(
    c: &Coefficients<R, I, M>,
    net: &Network,
) {
    let set = TransferSet::new(net);
    for k in 0..=50 {
        let hz = 0.01 * 10f64.powf(k as f64 / 10.0);
        let w = 2.0 * std::f64::consts::PI * hz;
        let x = w * w;
        let d = c.determinant_abs2(x);
        let dref = set
            .determinant
            .eval(num_complex::Complex64::new(0.0, w))
            .norm_sqr();
        assert!(rel(d, dref) < 1e-12, "det at {hz} Hz: {d} vs {dref}");
        for kind in OutputKind::ALL {
            let present = net.output(kind).is_ok();
            assert_eq!(c.present[kind.index()], present, "{kind:?}");
            if !present {
                continue;
            }
            let t = set.output(net, kind).unwrap();
            let h2 = c.numerator_abs2(kind, x) / d;
            let h2ref = set.abs2(&t, w);
            assert!(
                rel(h2, h2ref) < 1e-10,
                "{kind:?} at {hz} Hz: {h2} vs {h2ref}"
            );
        }
    }
}

#[test]
fn coefficients_equal_the_transfer_sets() {
    let vehicles = [
        Vehicle::paper(),
        Vehicle::new(400.0, 45.0, 25_000.0, 250_000.0, 120.0, 9.81).unwrap(),
        Vehicle::paper().with_cu(0.0).unwrap(),
    ];
    for v in vehicles {
        let car = QuarterCar::new(&v);
        let mut designs = random_designs(20, 5);
        designs.push(Design::paper());
        for d in designs {
            let e = d.physical(&v);
            let (t, h) = car.setup(&e);
            check_network(&t, &Network::traditional(&v, e.cs).unwrap());
            check_network(&h, &Network::hvrs(&v, &e).unwrap());
        }
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

#[test]
fn every_plan_of_the_compiled_path_equals_the_reference() {
    let mut designs = random_designs(25, 17);
    designs.push(Design::paper());
    for blend in [Blend::None, Blend::Velocity, Blend::Displacement] {
        let model = FrequencyModel::new(
            Vehicle::paper(),
            Road::paper(),
            FrequencyGrid::paper(),
            blend,
        )
        .unwrap();
        let mut touched = 0;
        for d in &designs {
            let slow = model.evaluate_reference(d).unwrap();
            if slow.hvrs != slow.hvrs_linear {
                touched += 1;
            }
            for i in 0..16 {
                let needs = Needs {
                    means: i & 1 > 0,
                    blend: i & 2 > 0,
                    traditional: i & 4 > 0,
                    comfort: i & 8 > 0,
                };
                let fast = model.evaluate_with(d, needs).unwrap();
                let blended = if needs.blend || blend == Blend::None {
                    &slow.hvrs
                } else {
                    &slow.hvrs_linear
                };
                for (name, a, b, computed) in [
                    (
                        "traditional",
                        &fast.traditional,
                        &slow.traditional,
                        needs.traditional,
                    ),
                    ("hvrs_linear", &fast.hvrs_linear, &slow.hvrs_linear, true),
                    ("hvrs", &fast.hvrs, blended, true),
                ] {
                    for m in Metric::ALL {
                        let (x, y) = (m.get(a), m.get(b));
                        let comfort = *m == Metric::AccelWkRms;
                        if !computed
                            || (m.is_average() && !needs.means)
                            || (comfort && !needs.comfort)
                        {
                            assert!(x.is_nan(), "{name} {}", m.name());
                        } else {
                            assert!(
                                close(x, y),
                                "{blend:?} {needs:?} {d:?} {name} {}: {x} vs {y}",
                                m.name()
                            );
                        }
                    }
                }
            }
        }
        if blend != Blend::None {
            assert!(touched > 10, "{blend:?}: {touched} designs blended");
        }
    }
}

#[test]
fn compiled_path_on_other_grids_vehicles_and_roads() {
    let vehicle = Vehicle::new(400.0, 45.0, 25_000.0, 250_000.0, 120.0, 9.81).unwrap();
    let road = Road::from_kmh(RoadClass::B, 90.0).unwrap();
    for grid in [
        FrequencyGrid::logarithmic(0.05, 200.0, 777).unwrap(),
        FrequencyGrid::linear(0.5, 30.0, 13).unwrap(),
        FrequencyGrid::linear(0.1, 60.0, 600).unwrap(),
        FrequencyGrid::linear(1.0, 2.0, 2).unwrap(),
    ] {
        for blend in [Blend::Velocity, Blend::Displacement] {
            let model = FrequencyModel::new(vehicle, road, grid.clone(), blend).unwrap();
            let scenario = model.scenario(Vehicle::paper(), Road::paper());
            for m in [&model, &scenario] {
                for d in random_designs(8, 3) {
                    let fast = m.evaluate(&d).unwrap();
                    let slow = m.evaluate_reference(&d).unwrap();
                    for (a, b) in [
                        (&fast.hvrs, &slow.hvrs),
                        (&fast.hvrs_linear, &slow.hvrs_linear),
                        (&fast.traditional, &slow.traditional),
                    ] {
                        for k in Metric::ALL {
                            assert!(close(k.get(a), k.get(b)), "{}", k.name());
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn dispatched_compiled_kernel_is_bitwise_the_portable_one() {
    for blend in [Blend::Velocity, Blend::Displacement] {
        let model = FrequencyModel::new(
            Vehicle::paper(),
            Road::paper(),
            FrequencyGrid::paper(),
            blend,
        )
        .unwrap();
        let car = QuarterCar::new(model.vehicle());
        let mut blended = 0;
        for d in random_designs(30, 9) {
            let (t, h) = car.setup(&d.physical(model.design_vehicle()));
            let mh = model.mh(&d);
            let a = compiled::pair_sums(&t, &h, model.grid(), blend, mh, Needs::ALL);
            let b = compiled::pair_sums_portable(&t, &h, model.grid(), blend, mh, Needs::ALL);
            assert_eq!(a, b, "{d:?}");
            blended += usize::from(a.blended_points > 0);
        }
        assert!(blended > 5);
    }
}

#[test]
fn compiled_and_generic_paths_agree_and_count_the_same_points() {
    let model = FrequencyModel::paper().unwrap();
    let mut designs = random_designs(40, 21);
    designs.push(Design::paper());
    for d in &designs {
        let a = model.evaluate(d).unwrap();
        let b = model.evaluate_with_sets(d, Needs::ALL).unwrap();
        for (x, y) in [
            (&a.traditional, &b.traditional),
            (&a.hvrs, &b.hvrs),
            (&a.hvrs_linear, &b.hvrs_linear),
        ] {
            for m in Metric::ALL {
                assert!(close(m.get(x), m.get(y)), "{d:?} {}", m.name());
            }
        }
    }
}

#[test]
fn numerators_have_their_structural_lengths() {
    // The closed forms' structure: what lies above these lengths is zero
    // (the blend test evaluates the deformation's first four only).
    let v = Vehicle::paper();
    let car = QuarterCar::new(&v);
    for d in random_designs(10, 2) {
        let (t, h) = car.setup(&d.physical(&v));
        use OutputKind::*;
        for (kind, len) in [
            (SprungAcceleration, 4),
            (RelativeDynamicLoad, 6),
            (Deflection, 4),
            (HvrsDeformation, 4),
        ] {
            let c = &h.out[kind.index()];
            assert!(c[len..].iter().all(|&v| v == 0.0), "{kind:?} {c:?}");
            assert!(c[len - 1] != 0.0, "{kind:?} {c:?}");
        }
        for (kind, len) in [
            (SprungAcceleration, 3),
            (RelativeDynamicLoad, 4),
            (Deflection, 2),
        ] {
            let c = &t.out[kind.index()];
            assert!(c[len..].iter().all(|&v| v == 0.0), "{kind:?} {c:?}");
            assert!(c[len - 1] != 0.0, "{kind:?} {c:?}");
        }
    }
}
