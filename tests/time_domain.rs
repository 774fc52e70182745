//! Time domain against independent evidence: the frequency domain on the
//! same periodic road, the energy balance, the integrators' order, the
//! reference figures of NOTES section 7, and the road generator's spectrum.

use std::f64::consts::PI;
use std::sync::OnceLock;
use suspension::time::road::periodic_mean_square;
use suspension::time::welch::{Window, welch, welch_with};
use suspension::time::{
    EndStop, GasSpring, Generator, HvrsElement, Integrator, ProfileSpec, RoadSamples,
    SimulationConfig, TimeModel, simulate,
};
use suspension::{Design, FrequencyModel, Network, OutputKind, Road, TimeMetric, TimeMetrics};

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

fn run(model: &TimeModel, road: &RoadSamples, cfg: &SimulationConfig) -> TimeMetrics {
    simulate(model, road, cfg).unwrap().metrics
}

/// Σₖ |H(fₖ)|² |Vₖ|²/2 over the road's harmonics: the exact steady-state mean
/// square of an output (per unit road velocity H) on a periodic road.
fn harmonic_mean_square(net: &Network, kind: OutputKind, road: &RoadSamples) -> f64 {
    periodic_mean_square(net, &net.output(kind).unwrap(), road).unwrap()
}

#[test]
fn linear_models_equal_the_frequency_domain_on_a_periodic_road() {
    let road = paper_road();
    let (trad, hvrs) = networks();
    let e = Design::paper().physical(&suspension::Vehicle::paper());
    let cfg = SimulationConfig::default();
    let element = TimeModel::with_element(&hvrs, HvrsElement::linear(e.kh, e.ch).unwrap()).unwrap();
    for (name, net, model) in [
        ("traditional", &trad, TimeModel::linear(&trad)),
        ("hvrs", &hvrs, TimeModel::linear(&hvrs)),
        ("hvrs as element", &hvrs, element),
    ] {
        let m = run(&model, road, &cfg);
        let c = suspension::frequency::spectral::DamperCoefficients::of(net);
        let ms = |k| harmonic_mean_square(net, k, road);
        let mut pairs = vec![
            (
                "accel_rms",
                m.accel_rms,
                ms(OutputKind::SprungAcceleration).sqrt(),
            ),
            (
                "dyn_load_rms",
                m.dyn_load_rms,
                ms(OutputKind::RelativeDynamicLoad).sqrt(),
            ),
            (
                "deflection_rms",
                m.deflection_rms,
                ms(OutputKind::Deflection).sqrt(),
            ),
            (
                "power_damper",
                m.power_damper,
                c.cs * ms(OutputKind::ShockAbsorberVelocity),
            ),
            (
                "power_tyre",
                m.power_tyre,
                c.cu * ms(OutputKind::WheelDeformationVelocity),
            ),
        ];
        if c.ch > 0.0 {
            pairs.push((
                "power_hvrs",
                m.power_hvrs,
                c.ch * ms(OutputKind::HvrsVelocity),
            ));
            pairs.push((
                "hvrs_stroke_rms",
                m.hvrs_stroke_rms,
                ms(OutputKind::HvrsDeformation).sqrt(),
            ));
        }
        for (metric, time, freq) in pairs {
            // RK4 at 1e-4 s on modes up to ~70 Hz: (ω dt)⁴ ≈ 4e-6 per period.
            assert!(
                (time - freq).abs() <= 1e-5 * freq,
                "{name} {metric}: time {time} vs frequency {freq}"
            );
        }
    }
}

#[test]
fn energy_balance_linear_gas_spring_end_stop() {
    let road = paper_road();
    let (_, hvrs) = networks();
    let e = Design::paper().physical(&suspension::Vehicle::paper());
    let cfg = SimulationConfig::default();
    let gas = HvrsElement::gas(GasSpring::paper(), e.ch, 0.1).unwrap();
    let models = [
        ("linear", TimeModel::linear(&hvrs)),
        ("gas spring", TimeModel::with_element(&hvrs, gas).unwrap()),
        (
            "linear with end-stop",
            TimeModel::with_element(
                &hvrs,
                HvrsElement::linear(e.kh, e.ch)
                    .unwrap()
                    .with_endstop(EndStop::new(0.00629, 10.0 * e.kh).unwrap()),
            )
            .unwrap(),
        ),
    ];
    // From rest, without warm-up, over a short road, with a symmetric valve
    // (smooth, so RK4 keeps its accuracy): the balance holds to about 1e-6,
    // and only with the change of stored energy counted (leaving out the
    // gas's own energy alone moves the residual to 6e-5).
    let short = RoadSamples::generate(
        &ProfileSpec {
            duration_s: 10.0,
            ..ProfileSpec::paper()
        },
        5e-5,
    )
    .unwrap();
    let cold = SimulationConfig {
        warmup_s: 0.0,
        ..SimulationConfig::default()
    };
    let smooth = TimeModel::with_element(
        &hvrs,
        HvrsElement::gas(GasSpring::paper(), e.ch, 1.0).unwrap(),
    )
    .unwrap();
    let m = run(&smooth, &short, &cold);
    assert!(
        m.energy_residual.abs() < 1e-5,
        "gas spring from rest: residual {}",
        m.energy_residual
    );
    for (name, model) in models {
        let m = run(&model, road, &cfg);
        assert!(
            m.energy_residual.abs() < 1e-4,
            "{name}: residual {}",
            m.energy_residual
        );
        if name.contains("end-stop") {
            assert!(
                m.endstop_fraction > 0.01,
                "{name}: the stop must engage ({})",
                m.endstop_fraction
            );
            assert!(m.hvrs_stroke_peak > 0.00629);
        }
    }
}

/// The paper's road over 20 s and the paper's design with the gas spring
/// and a valve of return ratio `r`.
fn twenty_seconds_of_gas_spring(r: f64) -> (ProfileSpec, TimeModel) {
    let spec = ProfileSpec {
        duration_s: 20.0,
        ..ProfileSpec::paper()
    };
    let (_, hvrs) = networks();
    let e = Design::paper().physical(&suspension::Vehicle::paper());
    let gas = HvrsElement::gas(GasSpring::paper(), e.ch, r).unwrap();
    (spec, TimeModel::with_element(&hvrs, gas).unwrap())
}

/// `model` on the road of `spec` by RK4 at `dt` (the road sampled at dt/2),
/// after 2 s of warm-up.
fn rk4_at(spec: &ProfileSpec, model: &TimeModel, dt: f64) -> suspension::time::Simulation {
    let road = RoadSamples::generate(spec, dt / 2.0).unwrap();
    let cfg = SimulationConfig {
        integrator: Integrator::Rk4 { dt },
        warmup_s: 2.0,
        ..SimulationConfig::default()
    };
    simulate(model, &road, &cfg).unwrap()
}

#[test]
fn rk4_converges_at_fourth_order_and_matches_the_adaptive_integrator() {
    let (spec, model) = twenty_seconds_of_gas_spring(1.0);
    let at = |dt: f64| rk4_at(&spec, &model, dt).metrics.power_damper;
    // Successive differences of a C·h⁴ error halve by 2⁴: the observed order
    // log2((p(h) − p(h/2))/(p(h/2) − p(h/4))) is 4 up to higher-order terms
    // (the HVRS mass's fast mode, |λ|·dt ≈ 1.1 at 1e-4 s, adds some).
    let (p1, p2, p4) = (at(1e-4), at(5e-5), at(2.5e-5));
    let order = ((p1 - p2) / (p2 - p4)).abs().log2();
    assert!(
        (3.7..4.7).contains(&order),
        "observed order {order} ({p1}, {p2}, {p4})"
    );
    let road = RoadSamples::generate(&spec, 5e-5).unwrap();
    let cfg = SimulationConfig {
        integrator: Integrator::Adaptive {
            rtol: 1e-9,
            atol: 1e-12,
            dt_max: 1e-3,
        },
        warmup_s: 2.0,
        ..SimulationConfig::default()
    };
    let adaptive = simulate(&model, &road, &cfg).unwrap();
    let rel = (adaptive.metrics.power_damper - p4).abs() / p4;
    assert!(
        rel < 1e-5,
        "adaptive {} vs RK4 {p4}",
        adaptive.metrics.power_damper
    );
    assert!(adaptive.metrics.energy_residual.abs() < 1e-4);
}

#[test]
fn paper_point_matches_the_reference_time_domain_line() {
    // NOTES section 7: traditional 2.624 m/s², 0.4067, 0.02098 m, 3039 / 705 W;
    // gas-spring HVRS (r = 0.1): 2.622 m/s², 0.4559, 0.02156 m, 2322 / 903 / 519 W,
    // road input 3744 W, peak stroke 11.7 mm. Other road realisations: within 1 %.
    let road = paper_road();
    let (trad, hvrs) = networks();
    let e = Design::paper().physical(&suspension::Vehicle::paper());
    let cfg = SimulationConfig::default();
    let t = run(&TimeModel::linear(&trad), road, &cfg);
    let gas = TimeModel::with_element(
        &hvrs,
        HvrsElement::gas(GasSpring::paper(), e.ch, 0.1).unwrap(),
    )
    .unwrap();
    let h = run(&gas, road, &cfg);
    let within = |what: &str, ours: f64, reference: f64, tol: f64| {
        assert!(
            (ours / reference - 1.0).abs() < tol,
            "{what}: ours {ours} vs reference {reference}"
        );
    };
    for (what, ours, reference) in [
        ("traditional accel", t.accel_rms, 2.624),
        ("traditional load", t.dyn_load_rms, 0.4067),
        ("traditional deflection", t.deflection_rms, 0.02098),
        ("traditional damper", t.power_damper, 3039.0),
        ("traditional tyre", t.power_tyre, 705.0),
        ("gas accel", h.accel_rms, 2.622),
        ("gas load", h.dyn_load_rms, 0.4559),
        ("gas deflection", h.deflection_rms, 0.02156),
        ("gas damper", h.power_damper, 2322.0),
        ("gas tyre", h.power_tyre, 903.0),
        ("gas hvrs", h.power_hvrs, 519.0),
        ("gas road input", h.power_road, 3744.0),
    ] {
        within(what, ours, reference, 0.01);
    }
    // A peak is an extreme of one realisation: it moves by a few per cent between roads.
    within("gas peak stroke", h.hvrs_stroke_peak, 0.0117, 0.05);
}

#[test]
fn seeds_move_results_by_well_under_one_percent() {
    let (_, hvrs) = networks();
    let e = Design::paper().physical(&suspension::Vehicle::paper());
    let gas = TimeModel::with_element(
        &hvrs,
        HvrsElement::gas(GasSpring::paper(), e.ch, 0.1).unwrap(),
    )
    .unwrap();
    let cfg = SimulationConfig::default();
    let runs: Vec<TimeMetrics> = (1..=3)
        .map(|seed| {
            let road = RoadSamples::generate(
                &ProfileSpec {
                    seed,
                    ..ProfileSpec::paper()
                },
                5e-5,
            )
            .unwrap();
            run(&gas, &road, &cfg)
        })
        .collect();
    for m in suspension::TimeMetric::ALL {
        if matches!(
            m.name(),
            "energy_residual" | "hvrs_stroke_peak" | "endstop_fraction"
        ) {
            continue;
        }
        let v: Vec<f64> = runs.iter().map(|r| m.get(r)).collect();
        let (lo, hi) = v
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
        // The valve's HVRS power moves most (0.64 % over seeds 1–3).
        assert!(hi / lo - 1.0 < 0.01, "{}: {v:?}", m.name());
    }
}

#[test]
fn road_velocity_psd_matches_the_class_psd_per_octave() {
    let road = paper_road();
    let gv = Road::paper().velocity_psd();
    // Decimate to 1 kHz (the profile holds nothing above 100 Hz).
    let fs = 1000.0;
    let step = (1.0 / fs / road.spacing()).round() as usize;
    let v: Vec<f64> = road.velocities().iter().step_by(step).copied().collect();
    let octaves = |f: &[f64], p: &[f64], from: f64| {
        let mut lo = from;
        let mut worst: f64 = 0.0;
        while lo < 100.0 {
            let hi = (2.0 * lo).min(100.0);
            let band: Vec<f64> = f
                .iter()
                .zip(p)
                .filter(|(f, _)| **f >= lo && **f < hi)
                .map(|(_, p)| *p)
                .collect();
            let mean = band.iter().sum::<f64>() / band.len() as f64;
            worst = worst.max((mean / gv - 1.0).abs());
            lo *= 2.0;
        }
        worst
    };
    // One rectangular segment over the whole period: the periodogram of a
    // periodic record is exact, so every octave of the band is Gv to rounding.
    let (f, p) = welch_with(&v, fs, v.len(), Window::Rectangular);
    let exact = octaves(&f, &p, 0.1);
    assert!(
        exact < 1e-9,
        "rectangular, one period: worst octave off by {exact}"
    );
    // Welch as a user would run it (Hann, 10 s segments, 50 % overlap): its own
    // scatter is about 1/√(bins·segments) per octave, 8 % for the 0.8–1.6 Hz
    // octave (8 bins, 19 segments) and under 4 % from 3.2 Hz up.
    let (f, p) = welch(&v, fs, 10_000);
    let welch_worst = octaves(&f, &p, 3.2);
    assert!(
        welch_worst < 0.05,
        "Welch, Hann: worst octave off by {welch_worst}"
    );
    // The filtered-noise generator: same white level on average over 1–100 Hz.
    let noise = RoadSamples::generate(
        &ProfileSpec {
            generator: Generator::FilteredNoise,
            ..ProfileSpec::paper()
        },
        5e-5,
    )
    .unwrap();
    let ms: f64 = noise
        .harmonics()
        .iter()
        .filter(|(f, _)| *f >= 1.0)
        .map(|(f, z)| (z.norm() * 2.0 * PI * f).powi(2) / 2.0)
        .sum();
    assert!(
        (ms / (gv * 99.0) - 1.0).abs() < 0.03,
        "filtered noise: {ms} vs {}",
        gv * 99.0
    );
}

#[test]
fn gas_spring_stiffness_at_rest() {
    let g = GasSpring::paper();
    let expected = PI * g.d * g.d * g.m * g.p0 / (4.0 * g.l0);
    let s = 1e-10;
    let k = g.force_energy(s).0 / s;
    assert!((k / expected - 1.0).abs() < 1e-6, "{k} vs {expected}");
    // NOTES: 2.76 ks.
    assert!((expected / 154_000.0 - 2.76).abs() < 0.005);
}

#[test]
fn a_stiff_linear_design_steps_by_its_substepped_map_as_rk4_at_the_fine_step() {
    // ς = 0.002 with χ = 20: an HVRS mass of 0.002·mu behind a damper of
    // 20·cu, a mode far beyond RK4's limit at 1e-4 s.
    let design = Design::new(4.0, 20.0, 0.002, 0.1, 0.3).unwrap();
    let (_, hvrs) = FrequencyModel::paper().unwrap().networks(&design).unwrap();
    let model = TimeModel::linear(&hvrs);
    let spec = ProfileSpec {
        duration_s: 10.0,
        ..ProfileSpec::paper()
    };
    let dt = 1e-4;
    let m = suspension::time::simulate::rk4_substeps(model.fastest_mode(), dt);
    assert!(m >= 3, "the design is stiff at 1e-4 s ({m} substeps)");
    let coarse = RoadSamples::generate(&spec, dt / 2.0).unwrap();
    let plain = SimulationConfig {
        integrator: Integrator::Rk4 { dt },
        warmup_s: 2.0,
        ..SimulationConfig::default()
    };
    // Without substeps the step is refused; with them it runs.
    assert!(simulate(&model, &coarse, &plain).is_err());
    let sub = run(
        &model,
        &coarse,
        &SimulationConfig {
            linear_substeps: true,
            ..plain
        },
    );
    // RK4 at dt/m on the road sampled at dt/(2m): the same method at the
    // same step, the road exact instead of interpolated quadratically between
    // samples 5e-5 s apart. Measured: 1.2e-10 at most (power_damper; the
    // interpolation error is ~(2π·100 Hz·5e-5 s)³ at the band's top, where
    // the road has little power); 1e-8 keeps a hundredfold margin.
    let fine = RoadSamples::generate(&spec, dt / (2.0 * m as f64)).unwrap();
    let reference = run(
        &model,
        &fine,
        &SimulationConfig {
            integrator: Integrator::Rk4 { dt: dt / m as f64 },
            ..plain
        },
    );
    for (name, a, b) in [
        ("power_damper", sub.power_damper, reference.power_damper),
        ("power_hvrs", sub.power_hvrs, reference.power_hvrs),
        ("accel_rms", sub.accel_rms, reference.accel_rms),
        ("dyn_load_rms", sub.dyn_load_rms, reference.dyn_load_rms),
        (
            "hvrs_stroke_rms",
            sub.hvrs_stroke_rms,
            reference.hvrs_stroke_rms,
        ),
    ] {
        assert!((a / b - 1.0).abs() < 1e-8, "{name}: {a} vs {b}");
    }
    assert!(sub.energy_residual.abs() < 1e-8, "{}", sub.energy_residual);
    // A design RK4 handles at dt takes one substep: the plain map, bitwise.
    let (_, paper) = networks();
    let easy = TimeModel::linear(&paper);
    assert_eq!(
        suspension::time::simulate::rk4_substeps(easy.fastest_mode(), dt),
        1
    );
    let road = paper_road();
    // With the comfort metrics: all sixteen compared (without, four are
    // NaN, and NaN is not equal to itself).
    let warm = SimulationConfig {
        warmup_s: 2.0,
        comfort: true,
        ..SimulationConfig::default()
    };
    assert_eq!(
        run(&easy, road, &warm),
        run(
            &easy,
            road,
            &SimulationConfig {
                linear_substeps: true,
                ..warm
            }
        )
    );
}

/// The gas spring exactly as Eq. 32 writes it, called through the trait
/// object (not the crate's shipped law, which the inner loop tabulates).
#[derive(Debug)]
struct ExactGas(GasSpring);

impl suspension::time::ForceElement for ExactGas {
    fn name(&self) -> &'static str {
        "gas spring (exact law)"
    }
    fn state(&self, s: f64, _sd: f64) -> suspension::time::ElementState {
        let (force, energy) = self.0.force_energy(s);
        suspension::time::ElementState {
            force,
            power: 0.0,
            energy,
            engaged: false,
        }
    }
    fn linearised(&self) -> suspension::time::Linearised {
        suspension::time::Linearised {
            stiffness: self.0.stiffness_at_rest(),
            damping: 0.0,
        }
    }
    fn stiffest(&self, stroke: f64) -> suspension::time::Linearised {
        self.0.stiffest(stroke)
    }
}

/// The tabulated gas spring of the inner loop against the exact law on the
/// paper's run: every metric within 1e-12 relative (the table is within
/// 2e-12 of the law; measured: 8e-15 at most, on the stroke peak), the
/// energy residual within 1e-12 absolute.
#[test]
fn tabulated_gas_spring_simulates_as_the_exact_law() {
    let road = paper_road();
    let (_, hvrs) = networks();
    let e = Design::paper().physical(&suspension::Vehicle::paper());
    // Every metric, the comfort ones included.
    let cfg = SimulationConfig {
        comfort: true,
        ..SimulationConfig::default()
    };
    let shipped = HvrsElement::gas(GasSpring::paper(), e.ch, 0.1).unwrap();
    let exact = HvrsElement::new()
        .with(ExactGas(GasSpring::paper()))
        .with(suspension::time::OneWayDamper::new(e.ch, 0.1).unwrap());
    let a = run(
        &TimeModel::with_element(&hvrs, shipped).unwrap(),
        road,
        &cfg,
    );
    let b = run(&TimeModel::with_element(&hvrs, exact).unwrap(), road, &cfg);
    for m in suspension::TimeMetric::ALL {
        let (x, y) = (m.get(&a), m.get(&b));
        if *m == suspension::TimeMetric::EnergyResidual {
            assert!((x - y).abs() < 1e-12, "{}: {x} vs {y}", m.name());
        } else if y != 0.0 {
            let rel = (x - y).abs() / y.abs();
            assert!(rel < 1e-12, "{}: {x} vs {y} ({rel:e})", m.name());
        }
    }
}

/// A road that is not white (waviness 2.5, and one bent at n0: 3 below, 1.5
/// above) has the spectrum it asks for: the periodogram of its own generated
/// velocity, bin by bin, and the time-domain run of the linear models on it
/// against the frequency domain on the same harmonics.
#[test]
fn non_white_road_profiles_follow_their_spectrum() {
    for road in [
        Road::paper().with_waviness(2.5).unwrap(),
        Road::paper().with_two_slopes(3.0, 1.5).unwrap(),
    ] {
        let spec = ProfileSpec {
            road,
            duration_s: 20.0,
            ..ProfileSpec::paper()
        };
        let samples = RoadSamples::generate(&spec, 5e-5).unwrap();
        let fs = 1000.0;
        let step = (1.0 / fs / samples.spacing()).round() as usize;
        let v: Vec<f64> = samples.velocities().iter().step_by(step).copied().collect();
        // One rectangular segment over one period: exact at each harmonic.
        let (f, p) = welch_with(&v, fs, v.len(), Window::Rectangular);
        let mut checked = 0;
        for (f, p) in f.iter().zip(&p) {
            if *f >= 0.1 - 1e-9 && *f <= 100.0 + 1e-9 {
                let want = road.velocity_psd_at(*f);
                assert!(
                    (p / want - 1.0).abs() < 1e-8,
                    "{road:?} at {f} Hz: {p} vs {want}"
                );
                checked += 1;
            }
        }
        assert_eq!(checked, 1999, "{road:?}");
        // Filtered noise: octave means of |V|² against Gv(f)·ω²/(ω² + ω_lo²),
        // within 5/√(bins) (each bin an exponential variable).
        let noise = RoadSamples::generate(
            &ProfileSpec {
                generator: Generator::FilteredNoise,
                ..spec
            },
            5e-5,
        )
        .unwrap();
        let mut lo: f64 = 1.6;
        while lo < 100.0 {
            let hi = (2.0 * lo).min(100.0);
            let (mut got, mut want, mut bins) = (0.0, 0.0, 0.0);
            for &(f, z) in noise
                .harmonics()
                .iter()
                .filter(|(f, _)| *f >= lo && *f < hi)
            {
                let (w, wl) = (2.0 * PI * f, 2.0 * PI * 0.1);
                got += (z.norm() * w).powi(2) / 2.0 * spec.duration_s;
                want += road.velocity_psd_at(f) * w * w / (w * w + wl * wl);
                bins += 1.0;
            }
            let off = (got / want - 1.0).abs();
            assert!(
                off < 5.0 / f64::sqrt(bins),
                "{road:?} {lo}–{hi} Hz: off by {off}"
            );
            lo *= 2.0;
        }
        // The linear HVRS on this road against the harmonic sums.
        let (_, hvrs) = networks();
        let m = run(
            &TimeModel::linear(&hvrs),
            &samples,
            &SimulationConfig {
                comfort: true,
                ..SimulationConfig::default()
            },
        );
        for (name, time, kind) in [
            ("accel_rms", m.accel_rms, OutputKind::SprungAcceleration),
            ("deflection_rms", m.deflection_rms, OutputKind::Deflection),
            (
                "hvrs_stroke_rms",
                m.hvrs_stroke_rms,
                OutputKind::HvrsDeformation,
            ),
        ] {
            let freq = harmonic_mean_square(&hvrs, kind, &samples).sqrt();
            assert!(
                (time - freq).abs() <= 1e-5 * freq,
                "{road:?} {name}: time {time} vs frequency {freq}"
            );
        }
        // And the band model of the same road: the grid's trapezoid (0.1 Hz)
        // against the profile's harmonics (0.05 Hz) integrate the same spectrum.
        let model = FrequencyModel::paper().unwrap().with_road(road);
        let band = model.evaluate(&Design::paper()).unwrap().hvrs_linear;
        for (name, a, b) in [
            ("accel_rms", band.accel_rms, m.accel_rms),
            ("accel_wk_rms", band.accel_wk_rms, m.accel_wk_rms),
            ("deflection_rms", band.deflection_rms, m.deflection_rms),
        ] {
            // Measured 4e-5 to 1.6e-4: the two quadratures' difference
            // (a_w, ISO 2631-1's weighted acceleration: 1.5e-7 and 1.2e-5).
            assert!(
                (a / b - 1.0).abs() < 5e-4,
                "{road:?} {name}: band {a} vs time {b}"
            );
        }
    }
}

#[test]
fn rk4_keeps_its_order_through_the_one_way_valve() {
    // The shipped valve (r = 0.1) switches about 80 times a second: each
    // switch located and stepped to, RK4 stays fourth order and the energy
    // residual falls with dt.
    let (spec, model) = twenty_seconds_of_gas_spring(0.1);
    let runs: Vec<_> = [1e-4, 5e-5, 2.5e-5, 1.25e-5]
        .map(|dt| rk4_at(&spec, &model, dt))
        .into();
    for r in &runs {
        eprintln!(
            "switches {} residual {:.3e} hvrs {:.12} damper {:.12} accel {:.12}",
            r.switches,
            r.metrics.energy_residual,
            r.metrics.power_hvrs,
            r.metrics.power_damper,
            r.metrics.accel_rms
        );
        // About 80 switches a second (22 s with the warm-up), every one located.
        assert!((1500..2100).contains(&r.switches), "{}", r.switches);
    }
    // Successive differences fall by 2⁴ (measured 4.0–4.6; first order
    // without locating the switches).
    for m in [
        TimeMetric::PowerHvrs,
        TimeMetric::PowerDamper,
        TimeMetric::AccelRms,
        TimeMetric::DynLoadRms,
    ] {
        let p: Vec<f64> = runs.iter().map(|r| m.get(&r.metrics)).collect();
        for w in p.windows(3) {
            let order = ((w[0] - w[1]) / (w[1] - w[2])).abs().log2();
            assert!(
                order >= 3.5,
                "{}: observed order {order:.2} ({p:?})",
                m.name()
            );
        }
    }
    // The residual falls with dt (by 3.6, 8.6, 12 here) and is 3.3e-7 at 1e-4 s.
    let residuals: Vec<f64> = runs
        .iter()
        .map(|r| r.metrics.energy_residual.abs())
        .collect();
    assert!(residuals[0] < 1e-6, "{residuals:?}");
    assert!(
        residuals.windows(2).all(|w| w[1] < w[0] / 3.0),
        "{residuals:?}"
    );
    // Dormand–Prince locates them too: at rtol 1e-10 it agrees with the
    // finest RK4 (itself 1.2e-7 from the limit its differences point to).
    let road = RoadSamples::generate(&spec, 5e-5).unwrap();
    let cfg = SimulationConfig {
        integrator: Integrator::Adaptive {
            rtol: 1e-10,
            atol: 1e-13,
            dt_max: 1e-3,
        },
        warmup_s: 2.0,
        ..SimulationConfig::default()
    };
    let adaptive = simulate(&model, &road, &cfg).unwrap();
    let fine = &runs[3].metrics;
    eprintln!(
        "adaptive: switches {} residual {:.3e} hvrs {:.12} ({} steps, {} rejected)",
        adaptive.switches,
        adaptive.metrics.energy_residual,
        adaptive.metrics.power_hvrs,
        adaptive.steps,
        adaptive.rejected
    );
    for m in [
        TimeMetric::PowerHvrs,
        TimeMetric::PowerDamper,
        TimeMetric::AccelRms,
    ] {
        let rel = (m.get(&adaptive.metrics) / m.get(fine) - 1.0).abs();
        assert!(rel < 1e-6, "{}: adaptive vs RK4 {rel:.2e}", m.name());
    }
    assert!(adaptive.metrics.energy_residual.abs() < 1e-7);
}

#[test]
fn means_divide_by_the_time_integrated() {
    // 1e6 steps (the paper's 100 s road at 1e-4 s), every step recorded:
    // the trapezoid mean square of the recorded acceleration, summed
    // compensated and divided by steps·dt, is the reported one. Dividing by
    // the weights summed step by step drifted by 2.4e-11 here (1.5e-11 over
    // a 62 s window), growing with the steps.
    let road = paper_road();
    let (trad, _) = networks();
    let dt = 1e-4;
    let cfg = SimulationConfig {
        record_dt: Some(dt),
        ..SimulationConfig::default()
    };
    let sim = simulate(&TimeModel::linear(&trad), road, &cfg).unwrap();
    let steps = (road.period() / dt).round();
    assert_eq!(sim.measured_s, steps * dt);
    let a = &sim.series.as_ref().unwrap().accel;
    assert_eq!(a.len(), steps as usize);
    // The last point (t = T) is not recorded: on a periodic road in steady
    // state it is the first one again (to e^(−2·10 s) of the transient).
    let (mut sum, mut comp) = (0.0f64, 0.0f64);
    for x in a.iter().map(|x| x * x * dt) {
        let t = sum + x;
        comp += if sum.abs() >= x.abs() {
            (sum - t) + x
        } else {
            (x - t) + sum
        };
        sum = t;
    }
    let exact = ((sum + comp) / (steps * dt)).sqrt();
    let rel = (sim.metrics.accel_rms / exact - 1.0).abs();
    eprintln!(
        "accel_rms {} against {exact}: {rel:.2e}",
        sim.metrics.accel_rms
    );
    // Within the naive running sums' own rounding (observed 4e-15; their
    // random walk over 1e6 terms is ~1e-13 at worst), a thousandth of the
    // old divisor's drift.
    assert!(rel < 2e-14, "{rel:.2e}");
}

/// The paper's road (class D, 60 km/h) generated over `duration_s` as a
/// measured record would give it: elevation every `spacing_m` m.
fn record(duration_s: f64, spacing_m: f64) -> suspension::time::MeasuredProfile {
    let spec = ProfileSpec {
        duration_s,
        ..ProfileSpec::paper()
    };
    let road = RoadSamples::generate(&spec, 5e-5).unwrap();
    let v = spec.road.speed();
    let n = (v * duration_s / spacing_m).floor() as usize;
    let x: Vec<f64> = (0..=n).map(|k| k as f64 * spacing_m).collect();
    let z = x.iter().map(|x| road.at_time(x / v).0).collect();
    suspension::time::MeasuredProfile::new(x, z).unwrap()
}

#[test]
fn a_measured_window_is_whole_steps_at_every_speed() {
    // 1200 m of record: at 59.9999375 km/h the 62.000075 s after a 10 s
    // warm-up hold 1240001.5 half steps of 5e-5 s. The last step used to
    // read its end sample from the record's start (the road jumping back:
    // an energy residual of −8.6e-3); now the window is the whole steps it
    // holds, 62 s, and the balance closes as on any record.
    let profile = record(72.0, 0.02);
    assert!((profile.length() - 1200.0).abs() < 1e-9);
    let (_, hvrs) = networks();
    let model = TimeModel::linear(&hvrs);
    let cfg = SimulationConfig::default();
    let speeds = [59.9999375]
        .into_iter()
        .chain((0..20).map(|i| 40.0 + 2.0 * i as f64 + 0.37 * ((i * 7) % 5) as f64));
    let mut odd = 0;
    for kmh in speeds {
        let v = kmh / 3.6;
        let h = 5e-5;
        let whole = (1200.0 / v - 10.0) / h;
        odd += usize::from(whole.floor() as usize % 2 == 1);
        let sim = simulate(&model, &profile.samples(v, h, 10.0).unwrap(), &cfg).unwrap();
        let steps = ((1200.0 / v - 10.0) / 1e-4).floor();
        assert_eq!(sim.measured_s, steps * 1e-4, "{kmh} km/h");
        assert_eq!(
            profile.measured_s(v, h, 10.0).unwrap(),
            steps * 1e-4,
            "{kmh} km/h"
        );
        // The linear model's balance on a record (not periodic): 1e-9 where
        // the record's knots fall on steps' ends (60 km/h on this 2 cm
        // record), up to 8.3e-8 where they fall inside steps (the spline's
        // third derivative jumps at a knot: RK4 third order there, the
        // residual falling as dt³: 8.2e-9 at 5e-5 s).
        assert!(
            sim.metrics.energy_residual.abs() < 2e-7,
            "{kmh} km/h: residual {:.2e}",
            sim.metrics.energy_residual
        );
    }
    assert!(
        odd >= 5,
        "the speeds must include windows of odd half steps ({odd})"
    );
}
