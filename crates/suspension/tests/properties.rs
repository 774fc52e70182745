//! Property tests over random valid vehicles and designs: no panic, every
//! metric finite or a typed error, and the energy invariant of a pure-spring
//! tyre (Karnopp) for whatever sits above the wheel.

use proptest::prelude::*;
use suspension::{
    Blend, Design, FrequencyGrid, FrequencyModel, Metric, ModelError, Network, Road, RoadClass,
    Vehicle, WhiteNoiseResponse,
};

fn vehicle() -> impl Strategy<Value = (f64, f64, f64, f64, f64)> {
    (
        100.0..5000.0f64,
        10.0..500.0f64,
        1e3..1e6f64,
        1e4..1e7f64,
        0.0..5000.0f64,
    )
}

fn design() -> impl Strategy<Value = (f64, f64, f64, f64, f64)> {
    (
        0.3..5.0f64,
        0.5..20.0f64,
        0.002..0.05f64,
        0.02..0.5f64,
        0.1..0.6f64,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn every_metric_is_finite_or_a_typed_error((ms, mu, ks, ku, cu) in vehicle(), (d, c, s, u, x) in design(), blend in 0usize..3) {
        let v = Vehicle::new(ms, mu, ks, ku, cu, 9.81).unwrap();
        let blend = [Blend::None, Blend::Velocity, Blend::Displacement][blend];
        let model = FrequencyModel::new(v, Road::from_kmh(RoadClass::C, 80.0).unwrap(), FrequencyGrid::paper(), blend);
        match model {
            Err(e) => prop_assert!(matches!(e, ModelError::Search { .. }), "{e}"),
            Ok(model) => match model.evaluate(&Design::new(d, c, s, u, x).unwrap()) {
                Ok(m) => {
                    for config in [&m.traditional, &m.hvrs, &m.hvrs_linear] {
                        for metric in Metric::ALL {
                            prop_assert!(metric.get(config).is_finite(), "{} not finite", metric.name());
                        }
                    }
                }
                Err(e) => prop_assert!(matches!(e, ModelError::NotFinite { .. }), "{e}"),
            },
        }
    }

    #[test]
    fn pure_spring_tyre_input_is_ku_gv_over_4((ms, mu, ks, ku, _) in vehicle(), (d, c, s, u, x) in design()) {
        let v = Vehicle::new(ms, mu, ks, ku, 0.0, 9.81).unwrap();
        let gv = Road::paper().velocity_psd();
        let mut e = Design::new(d, c, s, u, x).unwrap().physical(&v);
        e.ch = c * 100.0;
        for net in [Network::traditional(&v, e.cs).unwrap(), Network::hvrs(&v, &e).unwrap()] {
            let total = WhiteNoiseResponse::new(&net, gv).unwrap().total_power().unwrap();
            let expected = ku * gv / 4.0;
            prop_assert!((total / expected - 1.0).abs() < 1e-8, "{total} vs {expected}");
        }
    }

    #[test]
    fn invalid_values_are_errors_not_panics(a in any::<f64>(), b in any::<f64>()) {
        let _ = Vehicle::new(a, b, a, b, a, b);
        let _ = Design::new(a, b, a, b, a);
        let _ = Road::from_kmh(RoadClass::A, a);
        let _ = FrequencyGrid::linear(a, b, 10);
    }
}
