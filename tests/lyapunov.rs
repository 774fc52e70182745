//! Exact white-noise responses (Lyapunov) against quadrature, and the
//! closed-form energy input of a pure-spring tyre.

use suspension::frequency::reference::output_response;
use suspension::lyapunov::exact_metrics;
use suspension::samples::random_designs;
use suspension::{Design, ModelError, Network, OutputKind, Road, Vehicle, WhiteNoiseResponse};

/// ∫₀^∞ Gv |H(f)|² df by Simpson's rule in u = ln f over 1e-6…1e9 Hz
/// (60 000 intervals), with |H| from complex solves: independent of both the
/// polynomial path and the Lyapunov solution. The slowest-decaying outputs
/// (velocities across a damper next to the tyre) fall as 1/f² above the wheel
/// mode, so the cut above 1e9 Hz loses about f_wheel/1e9 ≈ 2e-8 of them; the
/// test's 1e-7 is that bound with margin (the issue asks for 1e-6; the
/// accelerations agree to 1e-11).
fn quadrature(net: &Network, kind: OutputKind, gv: f64) -> f64 {
    let out = net.output(kind).unwrap();
    let (a, b) = ((1e-6f64).ln(), (1e9f64).ln());
    let n = 60_000;
    let h = (b - a) / n as f64;
    let g = |u: f64| {
        let f = u.exp();
        output_response(net, &out, f).unwrap().norm_sqr() * f
    };
    let mut s = g(a) + g(b);
    for i in 1..n {
        s += g(a + h * i as f64) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    gv * s * h / 3.0
}

/// ∫₀^∞ Gv |Wk(f)|²|H_a(f)|² df, the sprung acceleration weighted by ISO
/// 2631-1's Wk, by the same Simpson rule in ln f (1e-6…1e9 Hz; the weighted
/// integrand falls as f⁻⁶ above 100 Hz, so the cut costs nothing).
fn weighted_quadrature(net: &Network, gv: f64) -> f64 {
    let out = net.output(OutputKind::SprungAcceleration).unwrap();
    let wk = suspension::comfort::Weighting::wk();
    let (a, b) = ((1e-6f64).ln(), (1e9f64).ln());
    let n = 60_000;
    let h = (b - a) / n as f64;
    let g = |u: f64| {
        let f = u.exp();
        output_response(net, &out, f).unwrap().norm_sqr() * wk.magnitude_squared(f) * f
    };
    let mut s = g(a) + g(b);
    for i in 1..n {
        s += g(a + h * i as f64) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    gv * s * h / 3.0
}

fn networks(vehicle: &Vehicle, d: &Design) -> [Network; 2] {
    let e = d.physical(vehicle);
    [
        Network::traditional(vehicle, e.cs).unwrap(),
        Network::hvrs(vehicle, &e).unwrap(),
    ]
}

#[test]
fn mean_squares_equal_wide_band_quadrature() {
    let gv = Road::paper().velocity_psd();
    let vehicle = Vehicle::paper();
    let mut designs = random_designs(3, 11);
    designs.push(Design::paper());
    for d in &designs {
        for net in networks(&vehicle, d) {
            let exact = WhiteNoiseResponse::new(&net, gv).unwrap();
            for kind in [
                OutputKind::SprungAcceleration,
                OutputKind::Deflection,
                OutputKind::ShockAbsorberVelocity,
                OutputKind::HvrsVelocity,
                OutputKind::HvrsDeformation,
            ] {
                let Ok(out) = net.output(kind) else { continue };
                let e = exact.mean_square(&out).unwrap();
                let q = quadrature(&net, kind, gv);
                assert!(
                    (e - q).abs() <= 1e-7 * e,
                    "{kind:?} {d:?}: Lyapunov {e} vs quadrature {q}"
                );
            }
        }
    }
}

#[test]
fn exact_metrics_read_each_metric_off_the_exact_spectrum() {
    // `exact_metrics` evaluates each metric's `Measure`: checked here against
    // the formulas written out by hand on the quadrature above (1e-7, its
    // bound; a square root halves it).
    let gv = Road::paper().velocity_psd();
    let vehicle = Vehicle::paper();
    let d = &random_designs(1, 5)[0];
    let e = d.physical(&vehicle);
    let [trad, hvrs] = networks(&vehicle, d);
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-7 * b.abs(),
            "{what}: exact {a} vs quadrature {b}"
        );
    };
    let m = exact_metrics(&hvrs, gv).unwrap();
    let q = |k| quadrature(&hvrs, k, gv);
    close(
        m.accel_rms,
        q(OutputKind::SprungAcceleration).sqrt(),
        "accel_rms",
    );
    close(
        m.deflection_rms,
        q(OutputKind::Deflection).sqrt(),
        "deflection_rms",
    );
    close(
        m.hvrs_stroke_rms,
        q(OutputKind::HvrsDeformation).sqrt(),
        "hvrs_stroke_rms",
    );
    close(
        m.power_damper,
        e.cs * q(OutputKind::ShockAbsorberVelocity),
        "power_damper",
    );
    close(
        m.power_hvrs,
        e.ch * q(OutputKind::HvrsVelocity),
        "power_hvrs",
    );
    // The tyre's damping feeds road velocity through: infinite over an
    // infinite band, and so is the total.
    assert!(vehicle.cu() > 0.0);
    assert_eq!(m.power_tyre, f64::INFINITY);
    assert_eq!(m.dyn_load_rms, f64::INFINITY);
    assert_eq!(m.power_total, f64::INFINITY);
    assert!(m.accel_avg.is_nan() && m.dyn_load_avg.is_nan() && m.deflection_avg.is_nan());
    // The traditional car has no HVRS: its stroke and HVRS power are zero.
    let t = exact_metrics(&trad, gv).unwrap();
    assert_eq!((t.hvrs_stroke_rms, t.power_hvrs), (0.0, 0.0));
    close(
        t.power_damper,
        e.cs * quadrature(&trad, OutputKind::ShockAbsorberVelocity, gv),
        "traditional power_damper",
    );
}

#[test]
fn the_weighted_acceleration_by_lyapunov_equals_quadrature_and_the_band_model() {
    // a_w over an infinite band: Wk's eight states appended to the car's and
    // one Lyapunov equation solved, against (1) the weighted quadrature above
    // (independent: complex solves and Wk's factors), to 1e-12 of the mean
    // square (measured 7.8e-15 to 2.4e-14 on these eight networks: the
    // Simpson rule in ln f converges fast on this smooth integrand), and (2)
    // the band model, `accel_wk_rms` on a fine wide grid (1e-3 … 1e4 Hz,
    // 400 000 log-spaced points, white road velocity, no blend), to 1e-8 of
    // a_w (the issue asks 1e-6; measured 1.35e-10 for every network: the
    // trapezoid's error on that grid and the band's cut tails, Wk's
    // high-pass below 1e-3 Hz and its f⁻⁶ fall above 1e4 Hz).
    use suspension::frequency::{Blend, FrequencyGrid, FrequencyModel};
    let road = Road::paper();
    let gv = road.velocity_psd();
    let vehicle = Vehicle::paper();
    let grid = FrequencyGrid::logarithmic(1e-3, 1e4, 400_000).unwrap();
    let model = FrequencyModel::new(vehicle, road, grid, Blend::None).unwrap();
    let mut designs = random_designs(3, 17);
    designs.push(Design::paper());
    for d in &designs {
        let band = model.evaluate(d).unwrap();
        for (net, band) in networks(&vehicle, d)
            .into_iter()
            .zip([band.traditional.accel_wk_rms, band.hvrs_linear.accel_wk_rms])
        {
            let exact = exact_metrics(&net, gv).unwrap().accel_wk_rms;
            let q = weighted_quadrature(&net, gv);
            assert!(
                (exact * exact - q).abs() <= 1e-12 * q,
                "{d:?}: Lyapunov {} vs quadrature {q}",
                exact * exact
            );
            assert!(
                (band / exact - 1.0).abs() <= 1e-8,
                "{d:?}: band {band} vs exact {exact}"
            );
            // Wk discounts what the body barely feels: a_w is below the
            // plain RMS (Wk exceeds 1 only between 4.3 and 9.6 Hz, at most
            // 1.0545 at 6.2 Hz).
            let plain = exact_metrics(&net, gv).unwrap().accel_rms;
            assert!(exact < plain, "{d:?}: a_w {exact} vs RMS {plain}");
        }
    }
}

#[test]
fn feed_through_outputs_are_refused() {
    let net = Network::traditional(&Vehicle::paper(), 9613.0).unwrap();
    let exact = WhiteNoiseResponse::new(&net, 1e-3).unwrap();
    for kind in [
        OutputKind::RelativeDynamicLoad,
        OutputKind::WheelDeformationVelocity,
    ] {
        let err = exact.mean_square(&net.output(kind).unwrap()).unwrap_err();
        assert!(
            matches!(err, ModelError::NotStrictlyProper { .. }),
            "{kind:?}: {err}"
        );
    }
}

#[test]
fn pure_spring_tyre_takes_in_ku_gv_over_4() {
    // Karnopp: with cu = 0 and an infinite band, the road's mean power input
    // is ku·Gv/4 whatever sits above the wheel.
    let gv = Road::paper().velocity_psd();
    let vehicle = Vehicle::paper().with_cu(0.0).unwrap();
    let expected = vehicle.ku() * gv / 4.0;
    for d in random_designs(20, 5) {
        let mut e = d.physical(&vehicle);
        // ch = χ·cu would vanish with cu = 0: give the HVRS damper a real value.
        e.ch = d.chi() * 786.0;
        for net in [
            Network::traditional(&vehicle, e.cs).unwrap(),
            Network::hvrs(&vehicle, &e).unwrap(),
        ] {
            let total = WhiteNoiseResponse::new(&net, gv)
                .unwrap()
                .total_power()
                .unwrap();
            assert!(
                (total - expected).abs() <= 1e-9 * expected,
                "{d:?}: {total} W vs ku·Gv/4 = {expected} W"
            );
        }
    }
    // With cu = 0 the dynamic load is strictly proper and has a finite variance.
    let net = Network::traditional(&vehicle, 9613.0).unwrap();
    let ms = WhiteNoiseResponse::new(&net, gv)
        .unwrap()
        .mean_square(&net.output(OutputKind::RelativeDynamicLoad).unwrap())
        .unwrap();
    assert!(ms.is_finite() && ms > 0.0);
}

#[test]
fn undamped_network_has_no_stationary_response() {
    let vehicle = Vehicle::paper().with_cu(0.0).unwrap();
    let mut e = Design::paper().physical(&vehicle);
    e.ch = 0.0;
    // cs > 0 is required by the constructor; an undamped HVRS mass and wheel
    // remain damped through cs, so build a fully undamped network by hand.
    let net = Network::hvrs(&vehicle, &e).unwrap();
    assert!(WhiteNoiseResponse::new(&net, 1e-3).is_ok());
    let free = Network::new(
        net.masses().to_vec(),
        net.springs().to_vec(),
        net.dampers()
            .iter()
            .map(|l| suspension::network::Link { value: 0.0, ..*l })
            .collect(),
        net.weight(),
    )
    .unwrap();
    assert!(matches!(
        WhiteNoiseResponse::new(&free, 1e-3),
        Err(ModelError::NotStationary { .. })
    ));
}
