//! The paper's gas-spring HVRS car on 100 s of class D road (1e6 RK4 steps,
//! no warm-up), for profilers and before/after checks:
//!
//! - `cargo run --release -p suspension --example time_hot_loop -- 5` runs it
//!   5 times and prints the time per run, the switches and the steps
//!   (`-- 5 linear` and `-- 5 traditional` the linear HVRS and the
//!   traditional car instead, `-- 5 adaptive` the gas spring by the adaptive
//!   method, `-- 5 linear-lanes` and `-- 5 traditional-lanes` a batch of
//!   such cars, `simulate_many`, as many as it batches on this processor,
//!   `-- 5 linear-lanes-comfort` and `-- 5 traditional-lanes-comfort` the
//!   same with the comfort weighting, as a search's verification runs them);
//! - `… -- all` prints every metric of eight runs (the gas spring with and
//!   without a warm-up, an end-stop, a progressive spring beside kh and ch,
//!   comfort, records at the method's points and between them, the adaptive
//!   method) with checksums of their records: the same text before and after
//!   a change means the same numbers, bitwise (`{:?}` prints each f64 so
//!   that it reads back exactly).
//!
//! Instruction counts: `valgrind --tool=callgrind
//! --toggle-collect='suspension::time::simulate::simulate' <binary> 1`.
use suspension::time::{
    EndStop, GasSpring, HvrsElement, Integrator, ProfileSpec, ProgressiveSpring, RoadSamples,
    SimulationConfig, TimeModel, batch_lanes, simulate, simulate_many,
};
use suspension::{Design, FrequencyModel, ModelError};

fn main() -> Result<(), ModelError> {
    let model = FrequencyModel::paper()?;
    let d = Design::paper();
    let (t, h) = model.networks(&d)?;
    let road = RoadSamples::generate(&ProfileSpec::paper(), 5e-5)?;
    let e = d.physical(model.vehicle());
    let gas = HvrsElement::gas(GasSpring::paper(), e.ch, 0.1)?;
    let m = TimeModel::with_element(&h, gas.clone())?;
    let cfg = SimulationConfig {
        warmup_s: 0.0,
        ..SimulationConfig::default()
    };
    let mode = std::env::args().nth(1).unwrap_or_default();
    if mode == "all" {
        let stop = TimeModel::with_element(&h, gas.with_endstop(EndStop::new(0.006, 2e6)?))?;
        let progressive =
            HvrsElement::linear(e.kh, e.ch)?.with(ProgressiveSpring::new(0.3 * e.kh, 0.005)?);
        let progressive = TimeModel::with_element(&h, progressive)?;
        let adaptive = Integrator::Adaptive {
            rtol: 1e-6,
            atol: 1e-9,
            dt_max: 1e-3,
        };
        let runs: [(&str, &TimeModel, SimulationConfig); 8] = [
            ("gas", &m, cfg),
            ("gas warm", &m, SimulationConfig::default()),
            ("stop", &stop, cfg),
            ("prog", &progressive, cfg),
            (
                "gas comfort",
                &m,
                SimulationConfig {
                    comfort: true,
                    ..cfg
                },
            ),
            (
                "gas record",
                &m,
                SimulationConfig {
                    record_dt: Some(1e-3),
                    ..cfg
                },
            ),
            (
                "gas record odd",
                &m,
                SimulationConfig {
                    record_dt: Some(3.3e-4),
                    ..cfg
                },
            ),
            (
                "gas adaptive",
                &m,
                SimulationConfig {
                    integrator: adaptive,
                    ..cfg
                },
            ),
        ];
        for (name, model, c) in runs {
            let s = simulate(model, &road, &c)?;
            let sum = |v: &[f64]| {
                v.iter()
                    .fold(0u64, |a, y| a.wrapping_mul(31).wrapping_add(y.to_bits()))
            };
            let series = s.series.as_ref().map(|x| {
                let parts = [&x.accel, &x.dyn_load, &x.deflection, &x.hvrs_stroke];
                (x.accel.len(), parts.map(|p| sum(p)))
            });
            println!(
                "{name}: switches {} steps {} rejected {} {:?} {:?}",
                s.switches, s.steps, s.rejected, s.metrics, series
            );
        }
        return Ok(());
    }
    let n: u32 = mode.parse().unwrap_or(1).max(1);
    let which = std::env::args().nth(2);
    let batch = match which.as_deref() {
        Some("linear-lanes" | "linear-lanes-comfort") => Some(TimeModel::linear(&h)),
        Some("traditional-lanes" | "traditional-lanes-comfort") => Some(TimeModel::linear(&t)),
        _ => None,
    };
    if let Some(model) = batch {
        // The verification's weighting: Wk at every step.
        let comfort = which.as_deref().is_some_and(|m| m.ends_with("-comfort"));
        let cfg = SimulationConfig { comfort, ..cfg };
        let models = vec![&model; batch_lanes()];
        let t0 = std::time::Instant::now();
        for _ in 0..n {
            for s in simulate_many(&models, &road, &cfg) {
                s?;
            }
        }
        eprintln!("{:?} per batch of {}", t0.elapsed() / n, batch_lanes());
        return Ok(());
    }
    let m = match which.as_deref() {
        Some("linear") => TimeModel::linear(&h),
        Some("traditional") => TimeModel::linear(&t),
        _ => m,
    };
    let cfg = match which.as_deref() {
        Some("adaptive") => SimulationConfig {
            integrator: Integrator::Adaptive {
                rtol: 1e-6,
                atol: 1e-9,
                dt_max: 1e-3,
            },
            ..cfg
        },
        _ => cfg,
    };
    let t0 = std::time::Instant::now();
    let mut last = simulate(&m, &road, &cfg)?;
    for _ in 1..n {
        last = simulate(&m, &road, &cfg)?;
    }
    eprintln!(
        "{:?} per run; switches {} steps {}",
        t0.elapsed() / n,
        last.switches,
        last.steps
    );
    println!("{:?}", last.metrics);
    Ok(())
}
