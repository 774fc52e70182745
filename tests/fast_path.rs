//! The fast polynomial path against the readable complex-solve reference.

use suspension::samples::random_designs;
use suspension::{Blend, Design, FrequencyGrid, FrequencyModel, Metric, Metrics, Road, Vehicle};

/// Relative agreement of every metric; zero metrics must be exactly zero in both.
fn close(a: &Metrics, b: &Metrics, tol: f64) -> Result<(), String> {
    for m in Metric::ALL {
        let (x, y) = (m.get(a), m.get(b));
        let scale = x.abs().max(y.abs());
        if (x - y).abs() > tol * scale {
            return Err(format!("{}: fast {x} vs reference {y}", m.name()));
        }
    }
    Ok(())
}

#[test]
fn fast_path_equals_reference_to_1e_12() {
    let mut designs = random_designs(40, 7);
    designs.push(Design::paper());
    for blend in [Blend::None, Blend::Velocity, Blend::Displacement] {
        let model = FrequencyModel::new(
            Vehicle::paper(),
            Road::paper(),
            FrequencyGrid::paper(),
            blend,
        )
        .unwrap();
        let mut blended = 0;
        for d in &designs {
            let fast = model.evaluate(d).unwrap();
            let slow = model.evaluate_reference(d).unwrap();
            for (name, a, b) in [
                ("traditional", &fast.traditional, &slow.traditional),
                ("hvrs", &fast.hvrs, &slow.hvrs),
                ("hvrs_linear", &fast.hvrs_linear, &slow.hvrs_linear),
            ] {
                close(a, b, 1e-12).unwrap_or_else(|e| panic!("{blend:?} {d:?} {name}: {e}"));
            }
            if fast.hvrs != fast.hvrs_linear {
                blended += 1;
            }
        }
        // The comparison must exercise the blend, not only the P = 1 branch.
        if blend != Blend::None {
            assert!(
                blended > 20,
                "{blend:?}: only {blended} designs touched by the blend"
            );
        }
    }
}

#[test]
fn fast_path_on_other_grids_and_vehicles() {
    let vehicle = Vehicle::new(400.0, 45.0, 25_000.0, 250_000.0, 120.0, 9.81).unwrap();
    let road = Road::from_kmh(suspension::RoadClass::B, 90.0).unwrap();
    for grid in [
        FrequencyGrid::logarithmic(0.05, 200.0, 777).unwrap(),
        FrequencyGrid::linear(0.5, 30.0, 13).unwrap(),
    ] {
        let model = FrequencyModel::new(vehicle, road, grid, Blend::Velocity).unwrap();
        for d in random_designs(10, 3) {
            let fast = model.evaluate(&d).unwrap();
            let slow = model.evaluate_reference(&d).unwrap();
            close(&fast.hvrs, &slow.hvrs, 1e-12).unwrap();
            close(&fast.traditional, &slow.traditional, 1e-12).unwrap();
        }
    }
}

#[test]
fn dispatched_kernel_is_bitwise_the_portable_one() {
    // The AVX2 build of the kernel must compute exactly what the baseline
    // build computes (no FMA, no reassociation): results do not depend on the
    // machine's vector width.
    use suspension::frequency::TransferSet;
    use suspension::frequency::fast::{Needs, pair_sums, pair_sums_portable};
    let model = FrequencyModel::paper().unwrap();
    for d in random_designs(20, 9) {
        let (t, h) = model.networks(&d).unwrap();
        let (st, sh) = (TransferSet::new(&t), TransferSet::new(&h));
        let a = pair_sums(
            &st,
            &sh,
            model.grid(),
            model.blend(),
            model.mh(&d),
            Needs::ALL,
        );
        let b = pair_sums_portable(
            &st,
            &sh,
            model.grid(),
            model.blend(),
            model.mh(&d),
            Needs::ALL,
        );
        assert_eq!(a, b, "{d:?}");
    }
}

#[test]
fn every_plan_equals_the_reference_to_1e_12() {
    // Each combination of what a call computes (the averages, the blend,
    // the traditional car's own sums) against the complex-solve reference:
    // the metrics it computes agree to 1e-12, the ones it leaves out are NaN
    // (averages, the traditional car) or unblended (blend).
    use suspension::frequency::fast::Needs;
    let mut designs = random_designs(15, 11);
    designs.push(Design::paper());
    for blend in [Blend::Velocity, Blend::Displacement] {
        let model = FrequencyModel::new(
            Vehicle::paper(),
            Road::paper(),
            FrequencyGrid::paper(),
            blend,
        )
        .unwrap();
        for d in &designs {
            let slow = model.evaluate_reference(d).unwrap();
            for (means, with_blend, traditional, comfort) in
                (0..16).map(|i| (i & 1 > 0, i & 2 > 0, i & 4 > 0, i & 8 > 0))
            {
                {
                    let fast = model
                        .evaluate_with(
                            d,
                            Needs {
                                means,
                                blend: with_blend,
                                traditional,
                                comfort,
                            },
                        )
                        .unwrap();
                    let blended_ref = if with_blend {
                        &slow.hvrs
                    } else {
                        &slow.hvrs_linear
                    };
                    for (a, b, computed) in [
                        (&fast.traditional, &slow.traditional, traditional),
                        (&fast.hvrs_linear, &slow.hvrs_linear, true),
                        (&fast.hvrs, blended_ref, true),
                    ] {
                        for m in Metric::ALL {
                            let (x, y) = (m.get(a), m.get(b));
                            if !computed
                                || (m.name().ends_with("_avg") && !means)
                                || (m.name() == "accel_wk_rms" && !comfort)
                            {
                                assert!(x.is_nan(), "{}", m.name());
                                continue;
                            }
                            assert!(
                                (x - y).abs() <= 1e-12 * x.abs().max(y.abs()),
                                "{blend:?} means {means} blend {with_blend} {}: {x} vs {y}",
                                m.name()
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn the_moments_kernel_equals_the_previous_kernel() {
    use suspension::frequency::TransferSet;
    use suspension::frequency::baseline;
    use suspension::frequency::fast::{Needs, pair_sums};
    let model = FrequencyModel::paper().unwrap();
    for d in random_designs(20, 13) {
        let (t, h) = model.networks(&d).unwrap();
        let (st, sh) = (TransferSet::new(&t), TransferSet::new(&h));
        let a = pair_sums(
            &st,
            &sh,
            model.grid(),
            model.blend(),
            model.mh(&d),
            Needs::ALL,
        );
        let b = baseline::pair_sums(&st, &sh, model.grid(), model.blend(), model.mh(&d));
        assert_eq!(a.blended_points, b.blended_points, "{d:?}");
        for (x, y) in [
            (&a.traditional, &b.traditional),
            (&a.hvrs, &b.hvrs),
            (&a.blended, &b.blended),
        ] {
            for (k, v) in x.squares.iter() {
                let w = y.squares[k];
                assert!(
                    (v - w).abs() <= 1e-12 * v.abs().max(w.abs()),
                    "{k:?}: {v} vs {w}"
                );
            }
        }
    }
}

#[test]
fn compiled_path_equals_the_generic_path_on_random_designs() {
    // The compiled closed forms (FrequencyModel::evaluate_with) against the
    // generic TransferSet path (evaluate_with_sets), every plan, on designs
    // drawn over the study bounds (half of them with P < 1 points).
    use suspension::frequency::fast::Needs;
    for blend in [Blend::Velocity, Blend::Displacement] {
        let model = FrequencyModel::new(
            Vehicle::paper(),
            Road::paper(),
            FrequencyGrid::paper(),
            blend,
        )
        .unwrap();
        let mut blended = 0;
        for d in random_designs(150, 31) {
            for i in 0..16 {
                let needs = Needs {
                    means: i & 1 > 0,
                    blend: i & 2 > 0,
                    traditional: i & 4 > 0,
                    comfort: i & 8 > 0,
                };
                let a = model.evaluate_with(&d, needs).unwrap();
                let b = model.evaluate_with_sets(&d, needs).unwrap();
                for (x, y) in [
                    (&a.traditional, &b.traditional),
                    (&a.hvrs, &b.hvrs),
                    (&a.hvrs_linear, &b.hvrs_linear),
                ] {
                    for m in Metric::ALL {
                        let (u, v) = (m.get(x), m.get(y));
                        if u.is_nan() || v.is_nan() {
                            assert!(u.is_nan() && v.is_nan(), "{d:?} {}", m.name());
                            continue;
                        }
                        assert!(
                            (u - v).abs() <= 1e-12 * u.abs().max(v.abs()),
                            "{blend:?} {needs:?} {d:?} {}: {u} vs {v}",
                            m.name()
                        );
                    }
                }
                blended += usize::from(i == 15 && a.hvrs != a.hvrs_linear);
            }
        }
        assert!(blended > 50, "{blend:?}: {blended}");
    }
}
