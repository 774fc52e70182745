//! The paper's Section 4 run: class D at 60 km/h, 100 s periodic road,
//! RK4 at 1e-4 s; the traditional suspension and the gas-spring HVRS.
//!
//! `cargo run --release -p suspension --example time_paper`
use suspension::time::{
    GasSpring, HvrsElement, ProfileSpec, RoadSamples, SimulationConfig, TimeModel, simulate,
};
use suspension::{Design, FrequencyModel, TimeMetric};

fn main() -> Result<(), suspension::ModelError> {
    let model = FrequencyModel::paper()?;
    let d = Design::paper();
    let (trad, hvrs) = model.networks(&d)?;
    let cfg = SimulationConfig::default();
    let road = RoadSamples::generate(&ProfileSpec::paper(), 5e-5)?;
    let e = d.physical(model.vehicle());
    let gas = TimeModel::with_element(&hvrs, HvrsElement::gas(GasSpring::paper(), e.ch, 0.1)?)?;
    let lin = TimeModel::with_element(&hvrs, HvrsElement::linear(e.kh, e.ch)?)?;
    for (name, m) in [
        ("traditional", TimeModel::linear(&trad)),
        ("hvrs linear", TimeModel::linear(&hvrs)),
        ("hvrs linear element", lin),
        ("hvrs gas r=0.1", gas),
    ] {
        let t = std::time::Instant::now();
        let s = simulate(&m, &road, &cfg)?;
        println!(
            "{name}: {} steps in {:.1} ms",
            s.steps,
            t.elapsed().as_secs_f64() * 1e3
        );
        for metric in TimeMetric::ALL {
            println!("  {:<18} {:.6e}", metric.name(), metric.get(&s.metrics));
        }
    }
    Ok(())
}
