//! Closed-form limits: linear scaling with speed and the static limit.

use std::f64::consts::PI;
use suspension::frequency::reference::output_response;
use suspension::{
    Blend, Design, FrequencyGrid, FrequencyModel, Metric, Network, OutputKind, Road, RoadClass,
    Vehicle,
};

#[test]
fn powers_scale_linearly_with_speed_and_rms_with_its_root() {
    for blend in [Blend::None, Blend::Velocity, Blend::Displacement] {
        let base = FrequencyModel::new(
            Vehicle::paper(),
            Road::paper(),
            FrequencyGrid::paper(),
            blend,
        )
        .unwrap();
        let at = |kmh: f64| {
            base.with_road(Road::from_kmh(RoadClass::D, kmh).unwrap())
                .evaluate(&Design::paper())
                .unwrap()
        };
        let m20 = at(20.0);
        for kmh in [40.0, 60.0, 80.0] {
            let m = at(kmh);
            let r = kmh / 20.0;
            for (a, b) in [(&m.traditional, &m20.traditional), (&m.hvrs, &m20.hvrs)] {
                for metric in Metric::ALL {
                    let (x, y) = (metric.get(a), metric.get(b));
                    let expected = match metric.name() {
                        n if n.starts_with("power") => y * r,
                        n if n.ends_with("_rms") => y * r.sqrt(),
                        _ => y, // averages of |H| do not depend on the road
                    };
                    assert!(
                        (x - expected).abs() <= 1e-12 * x.abs().max(1e-300),
                        "{blend:?} {kmh} {}",
                        metric.name()
                    );
                }
            }
        }
    }
}

#[test]
fn static_limit() {
    // As ω → 0 the car follows the road: |zs/zr| → 1 and |sd/zr| → 0, with
    // |sd/zr| ≈ ms ω²/ks (the suspension spring carries the body's inertia).
    let v = Vehicle::paper();
    let e = Design::paper().physical(&v);
    for net in [
        Network::traditional(&v, e.cs).unwrap(),
        Network::hvrs(&v, &e).unwrap(),
    ] {
        let acc = net.output(OutputKind::SprungAcceleration).unwrap();
        let defl = net.output(OutputKind::Deflection).unwrap();
        for f in [1e-3, 1e-4] {
            let w = 2.0 * PI * f;
            // per unit road displacement = per unit road velocity × jω
            let zs_zr = output_response(&net, &acc, f).unwrap().norm() / w;
            let sd_zr = output_response(&net, &defl, f).unwrap().norm() * w;
            assert!((zs_zr - 1.0).abs() < 1e-5, "{f} Hz: |zs/zr| = {zs_zr}");
            let quasi_static = v.ms() * w * w / v.ks();
            assert!(
                (sd_zr / quasi_static - 1.0).abs() < 1e-3,
                "{f} Hz: |sd/zr| = {sd_zr} vs {quasi_static}"
            );
        }
    }
}
