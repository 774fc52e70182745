//! The time domain's ISO 2631-1 comfort metrics (`SimulationConfig::comfort`)
//! against independent evidence: the exact steady state on a periodic road
//! (the weighting's |Wk|² on each harmonic), the definitions of VDV, MTVV
//! and the crest factor on the recorded signal weighted offline by the
//! comfort module's own cascade filter, and the adaptive integrator
//! against RK4.

use std::sync::OnceLock;
use suspension::comfort::{MTVV_WINDOW_S, Weighting, measure};
use suspension::time::{
    GasSpring, HvrsElement, Integrator, ProfileSpec, RoadSamples, Simulation, SimulationConfig,
    TimeModel, simulate, simulate_many,
};
use suspension::{Design, FrequencyModel, Network, OutputKind, TimeMetric, TimeMetrics};

fn paper_road() -> &'static RoadSamples {
    static ROAD: OnceLock<RoadSamples> = OnceLock::new();
    ROAD.get_or_init(|| RoadSamples::generate(&ProfileSpec::paper(), 5e-5).unwrap())
}

fn networks() -> (Network, Network) {
    FrequencyModel::paper()
        .unwrap()
        .networks(&Design::paper())
        .unwrap()
}

fn comfort() -> SimulationConfig {
    SimulationConfig {
        comfort: true,
        ..SimulationConfig::default()
    }
}

fn run(model: &TimeModel, road: &RoadSamples, cfg: &SimulationConfig) -> Simulation {
    simulate(model, road, cfg).unwrap()
}

/// Σₖ |Wk(fₖ)|² |H_a(fₖ)|² |Vₖ|²/2 over the road's harmonics: the exact
/// steady-state mean square of the weighted sprung acceleration a_w (H_a
/// per unit road velocity) on a periodic road.
fn weighted_harmonic_mean_square(net: &Network, road: &RoadSamples) -> f64 {
    let wk = Weighting::wk();
    let out = net.output(OutputKind::SprungAcceleration).unwrap();
    road.harmonics()
        .iter()
        .map(|&(f, z)| {
            let v = z.norm() * 2.0 * std::f64::consts::PI * f;
            let h = suspension::frequency::reference::output_response(net, &out, f).unwrap();
            wk.magnitude_squared(f) * h.norm_sqr() * v * v / 2.0
        })
        .sum()
}

#[test]
fn linear_models_weighted_equal_the_exact_steady_state_on_a_periodic_road() {
    let road = paper_road();
    let (trad, hvrs) = networks();
    let e = Design::paper().physical(&suspension::Vehicle::paper());
    let element = TimeModel::with_element(&hvrs, HvrsElement::linear(e.kh, e.ch).unwrap()).unwrap();
    for (name, net, model) in [
        ("traditional", &trad, TimeModel::linear(&trad)),
        ("hvrs", &hvrs, TimeModel::linear(&hvrs)),
        ("hvrs as element", &hvrs, element),
    ] {
        let m = run(&model, road, &comfort()).metrics;
        let want = weighted_harmonic_mean_square(net, road).sqrt();
        // The filter at the RK4 step (1e-4 s) is within 1e-7 of |Wk| up to
        // 80 Hz; after the 10 s warm-up its slowest mode (the 0.4 Hz
        // high-pass, e^{−ζω₁t}) keeps 2e-8 of its start, and the car's
        // modes less. RK4's own error on the weighted acceleration is
        // smaller still: measured 1.9e-11 (traditional) and 3.4e-9 (HVRS).
        assert!(
            (m.accel_wk_rms - want).abs() <= 1e-7 * want,
            "{name}: time {} vs exact {want}",
            m.accel_wk_rms
        );
        // Asking for comfort changes no other metric; not asking leaves
        // the four NaN.
        let plain = run(&model, road, &SimulationConfig::default()).metrics;
        for t in TimeMetric::ALL {
            if t.is_comfort() {
                assert!(t.get(&plain).is_nan() && t.get(&m).is_finite());
            } else {
                assert_eq!(t.get(&plain).to_bits(), t.get(&m).to_bits(), "{}", t.name());
            }
        }
    }
}

#[test]
fn designs_in_lanes_weight_as_each_alone() {
    // Linear designs batched by `simulate_many` (four a batch, one per
    // SIMD lane) give the comfort metrics of each simulated alone, bitwise.
    let fm = FrequencyModel::paper().unwrap();
    let designs = suspension::samples::random_designs(6, 7);
    let models: Vec<TimeModel> = designs
        .iter()
        .flat_map(|d| {
            let (t, h) = fm.networks(d).unwrap();
            [TimeModel::linear(&t), TimeModel::linear(&h)]
        })
        .collect();
    let refs: Vec<&TimeModel> = models.iter().collect();
    let road = short_road(1e-4);
    let cfg = SimulationConfig {
        warmup_s: 2.0,
        linear_substeps: true,
        ..comfort()
    };
    let many = simulate_many(&refs, &road, &cfg);
    for (m, got) in models.iter().zip(many) {
        let got = got.unwrap().metrics;
        let alone = run(m, &road, &cfg).metrics;
        for t in TimeMetric::COMFORT {
            assert!(t.get(&got).is_finite());
            assert_eq!(
                t.get(&got).to_bits(),
                t.get(&alone).to_bits(),
                "{}",
                t.name()
            );
        }
    }
}

/// A short paper road (10 s), the road for the runs below.
fn short_road(dt: f64) -> RoadSamples {
    let spec = ProfileSpec {
        duration_s: 10.0,
        ..ProfileSpec::paper()
    };
    RoadSamples::generate(&spec, dt / 2.0).unwrap()
}

/// The paper's HVRS with the gas spring and the one-way valve of return
/// ratio `r` (nonlinear: the general loop, with switches for r ≠ 1).
fn gas_spring(r: f64) -> TimeModel {
    let (_, hvrs) = networks();
    let e = Design::paper().physical(&suspension::Vehicle::paper());
    let gas = HvrsElement::gas(GasSpring::paper(), e.ch, r).unwrap();
    TimeModel::with_element(&hvrs, gas).unwrap()
}

#[test]
fn vdv_mtvv_and_crest_factor_are_their_definitions_on_the_recorded_signal() {
    // From rest without warm-up, every step recorded: the record is the
    // sequence the loop weighted, so the comfort module's own cascade
    // filter and batch measures, run on it offline, must give the loop's
    // four numbers (the loop's filter is the parallel form of the same
    // discrete filter: 1e-13 of the signal's scale apart, tested in
    // `time::comfort`; 1e-11 relative leaves a hundredfold margin).
    let dt = 1e-4;
    let road = short_road(dt);
    let (trad, _) = networks();
    let cfg = SimulationConfig {
        warmup_s: 0.0,
        record_dt: Some(dt),
        ..comfort()
    };
    for (name, model) in [
        ("traditional (lanes loop)", TimeModel::linear(&trad)),
        ("gas spring and valve (general loop)", gas_spring(0.1)),
    ] {
        let sim = run(&model, &road, &cfg);
        let m = sim.metrics;
        let a = &sim.series.as_ref().unwrap().accel;
        assert_eq!(a.len(), 100_000, "{name}: one sample a step over 10 s");
        let aw = Weighting::wk().filter(a, dt).unwrap();
        let want = measure(&aw, dt).unwrap();
        let close = |what: &str, got: f64, want: f64| {
            assert!(
                (got / want - 1.0).abs() < 1e-11,
                "{name} {what}: loop {got} vs offline {want}"
            );
        };
        close("a_w", m.accel_wk_rms, want.rms_m_s2);
        close("VDV", m.vdv_wk, want.vdv_m_s1_75);
        close("MTVV", m.mtvv_wk, want.mtvv_m_s2.unwrap());
        close(
            "crest factor",
            m.crest_factor_wk,
            want.crest_factor.unwrap(),
        );
        // The definitions themselves, on the weighted record.
        let t = aw.len() as f64 * dt;
        let fourth: f64 = aw.iter().map(|a| a.powi(4)).sum::<f64>() * dt;
        close("VDV = (∫a_w⁴ dt)^¼", m.vdv_wk, fourth.powf(0.25));
        let peak = aw.iter().fold(0.0f64, |p, a| p.max(a.abs()));
        close("crest = peak/a_w", m.crest_factor_wk, peak / m.accel_wk_rms);
        let n = (MTVV_WINDOW_S / dt).round() as usize;
        let window_max = aw
            .windows(n)
            .map(|w| (w.iter().map(|a| a * a).sum::<f64>() / n as f64).sqrt())
            .fold(0.0f64, f64::max);
        close("MTVV = max 1 s running RMS", m.mtvv_wk, window_max);
        // Their bounds: a running RMS reaches the whole RMS somewhere
        // (the mean of the windows' mean squares is near the whole one),
        // the peak exceeds the RMS, and by the power-mean inequality
        // (mean a⁴)^¼ ≥ (mean a²)^½, so VDV ≥ a_w·T^¼.
        assert!(m.mtvv_wk >= m.accel_wk_rms, "{name}: MTVV {}", m.mtvv_wk);
        assert!(m.mtvv_wk <= peak);
        assert!(m.crest_factor_wk >= 1.0);
        assert!(m.vdv_wk >= m.accel_wk_rms * t.powf(0.25));
        eprintln!(
            "{name}: a_w {:.4} VDV {:.4} MTVV {:.4} crest {:.3}",
            m.accel_wk_rms, m.vdv_wk, m.mtvv_wk, m.crest_factor_wk
        );
    }
}

#[test]
fn the_adaptive_integrator_weights_as_rk4_does() {
    // The same road (sampled at 5e-5 s for both); the adaptive run's
    // acceleration sampled on its interpolant every 1e-4 s (the comfort
    // step), RK4's at its own 1e-4 s points: the same instants, the same
    // discrete filter, so what differs is the integration.
    let spec = ProfileSpec {
        duration_s: 20.0,
        ..ProfileSpec::paper()
    };
    let dt = suspension::time::COMFORT_STEP_S;
    let road = RoadSamples::generate(&spec, dt / 2.0).unwrap();
    let rk4_at = |model: &TimeModel, dt: f64, road: &RoadSamples| {
        let cfg = SimulationConfig {
            integrator: Integrator::Rk4 { dt },
            warmup_s: 10.0,
            ..comfort()
        };
        run(model, road, &cfg).metrics
    };
    let adaptive = |model: &TimeModel, rtol: f64, atol: f64| {
        let cfg = SimulationConfig {
            integrator: Integrator::Adaptive {
                rtol,
                atol,
                dt_max: 1e-3,
            },
            warmup_s: 10.0,
            ..comfort()
        };
        run(model, &road, &cfg).metrics
    };
    let within = |what: &str, a: &TimeMetrics, b: &TimeMetrics, tol: [f64; 4]| {
        for (t, tol) in TimeMetric::COMFORT.into_iter().zip(tol) {
            let (x, y) = (t.get(a), t.get(b));
            assert!((x / y - 1.0).abs() < tol, "{what} {}: {x} vs {y}", t.name());
        }
    };
    // The studies' defaults (rtol 1e-6, atol 1e-9, RK4 at 1e-4 s), the
    // smooth gas spring and the one with its valve. Measured: a_w 8.6e-7
    // and 4.2e-7, VDV 8.9e-7 and 6.2e-7, MTVV 2.7e-7 and 1.4e-6, the
    // crest factor 2.0e-7 and 3.1e-6 (one sample's peak); RK4's own error
    // at 1e-4 s is 1.1e-6 of a_w on the smooth spring (against RK4 at
    // 2.5e-5 s), the larger part.
    for (r, name) in [(1.0, "smooth"), (0.1, "valve")] {
        let model = gas_spring(r);
        within(
            name,
            &adaptive(&model, 1e-6, 1e-9),
            &rk4_at(&model, dt, &road),
            [3e-6, 3e-6, 5e-6, 1e-5],
        );
    }
    // Both converged (rtol 1e-9 against RK4 at 2.5e-5 s, whose samples
    // and filter step differ): a_w 3.1e-9 and VDV 1.0e-9 apart, MTVV
    // 1.4e-8; the crest factor's peak, read at other instants, 4.9e-7.
    let model = gas_spring(1.0);
    let fine_road = RoadSamples::generate(&spec, dt / 8.0).unwrap();
    within(
        "converged",
        &adaptive(&model, 1e-9, 1e-12),
        &rk4_at(&model, dt / 4.0, &fine_road),
        [1e-8, 1e-8, 5e-8, 2e-6],
    );
}
