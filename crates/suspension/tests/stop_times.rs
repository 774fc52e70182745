//! The adaptive integrator ends the warm-up on its stop through the public
//! `simulate`, whatever its steps of `dt_max` left before it.

use suspension::time::{
    Integrator, ProfileSpec, RoadSamples, SimulationConfig, TimeModel, simulate,
};
use suspension::{Design, FrequencyModel};

/// Steps of 1e-4 s summed from −0.3 s (or −1 s) end 2e-14 s (8e-14 s) short
/// of the warm-up's end, 0 s: the step from there, under Dormand–Prince's
/// floor of 1e-12·(1 + |t|) s, failed with `StepTooSmall { time: 0.0 }`.
#[test]
fn dopri5_reaches_the_end_of_the_warm_up_at_dt_max() {
    let (_, hvrs) = FrequencyModel::paper()
        .unwrap()
        .networks(&Design::paper())
        .unwrap();
    let model = TimeModel::linear(&hvrs);
    let spec = ProfileSpec {
        duration_s: 2.0,
        ..ProfileSpec::paper()
    };
    let road = RoadSamples::generate(&spec, 5e-5).unwrap();
    let rk4 = |warmup_s| {
        let cfg = SimulationConfig {
            integrator: Integrator::Rk4 { dt: 1e-4 },
            warmup_s,
            ..SimulationConfig::default()
        };
        simulate(&model, &road, &cfg).unwrap().metrics
    };
    for warmup_s in [0.3, 1.0] {
        let reference = rk4(warmup_s);
        for rtol in [1e-3, 1e-6] {
            let cfg = SimulationConfig {
                integrator: Integrator::Adaptive {
                    rtol,
                    atol: 1e-3,
                    dt_max: 1e-4,
                },
                warmup_s,
                ..SimulationConfig::default()
            };
            let run = simulate(&model, &road, &cfg)
                .unwrap_or_else(|e| panic!("rtol {rtol}, warm-up {warmup_s} s: {e:?}"));
            let rel = (run.metrics.accel_rms / reference.accel_rms - 1.0).abs();
            assert!(
                rel < 1e-6,
                "rtol {rtol}, warm-up {warmup_s} s: accel_rms {rel:.2e} from RK4"
            );
        }
    }
}
