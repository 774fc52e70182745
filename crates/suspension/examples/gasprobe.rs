use suspension::time::{
    EndStop, GasSpring, HvrsElement, Integrator, ProfileSpec, ProgressiveSpring, RoadSamples,
    SimulationConfig, TimeModel, simulate,
};
use suspension::{Design, FrequencyModel};
fn main() {
    let model = FrequencyModel::paper().unwrap();
    let d = Design::paper();
    let (_t, h) = model.networks(&d).unwrap();
    let road = RoadSamples::generate(&ProfileSpec::paper(), 5e-5).unwrap();
    let e = d.physical(model.vehicle());
    let gas = HvrsElement::gas(GasSpring::paper(), e.ch, 0.1).unwrap();
    let m = TimeModel::with_element(&h, gas.clone()).unwrap();
    let cfg = SimulationConfig {
        warmup_s: 0.0,
        ..SimulationConfig::default()
    };
    let mode = std::env::args().nth(1).unwrap_or_default();
    if mode == "dump" {
        let mm = m.linear_matrices();
        println!("{:?}", m.masses());
        println!("K {}\nC {}\nkr {:?}\ncr {:?}", mm.k, mm.c, mm.kr, mm.cr);
        for c in m.connections() {
            println!("{} {:?} {:?} {}", c.a, c.b, c.role, c.element.name());
        }
        return;
    }
    if mode == "all" {
        let stop = TimeModel::with_element(
            &h,
            gas.clone().with_endstop(EndStop::new(0.006, 2e6).unwrap()),
        )
        .unwrap();
        let prog = TimeModel::with_element(
            &h,
            HvrsElement::linear(e.kh, e.ch)
                .unwrap()
                .with(ProgressiveSpring::new(0.3 * e.kh, 0.005).unwrap()),
        )
        .unwrap();
        let runs: Vec<(&str, &TimeModel, SimulationConfig)> = vec![
            ("gas", &m, cfg),
            ("gas warm", &m, SimulationConfig::default()),
            ("stop", &stop, cfg),
            ("prog", &prog, cfg),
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
                    integrator: Integrator::Adaptive {
                        rtol: 1e-6,
                        atol: 1e-9,
                        dt_max: 1e-3,
                    },
                    ..cfg
                },
            ),
        ];
        for (name, mm, c) in runs {
            let s = simulate(mm, &road, &c).unwrap();
            let series = s.series.as_ref().map(|x| {
                let sum = |v: &Vec<f64>| {
                    v.iter()
                        .fold(0u64, |a, y| a.wrapping_mul(31).wrapping_add(y.to_bits()))
                };
                (
                    x.accel.len(),
                    sum(&x.accel),
                    sum(&x.dyn_load),
                    sum(&x.deflection),
                    sum(&x.hvrs_stroke),
                )
            });
            println!(
                "{name}: switches {} steps {} rejected {} {:?} {:?}",
                s.switches, s.steps, s.rejected, s.metrics, series
            );
        }
        return;
    }
    let n: usize = mode.parse().unwrap_or(1);
    let t0 = std::time::Instant::now();
    let mut last = None;
    for _ in 0..n {
        last = Some(simulate(&m, &road, &cfg).unwrap());
    }
    let s = last.unwrap();
    eprintln!(
        "{:?} per run; switches {} steps {}",
        t0.elapsed() / n as u32,
        s.switches,
        s.steps
    );
    println!("{:?}", s.metrics);
}
#[allow(dead_code)]
fn dump() {}
