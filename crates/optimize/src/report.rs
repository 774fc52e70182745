//! JSON shapes of results: metrics by name, designs, conventions, provenance.

use serde_json::{Map, Value, json};
use suspension::{Design, FrequencyModel, Metric, Metrics};

/// Every metric by its name, in [`Metric::ALL`] order.
pub fn metrics_json(m: &Metrics) -> Value {
    let map: Map<String, Value> = Metric::ALL
        .iter()
        .map(|k| (k.name().to_string(), json!(k.get(m))))
        .collect();
    Value::Object(map)
}

/// A design as `{"delta": …, "chi": …, "varsigma": …, "u_h": …, "xi": …}`.
pub fn design_json(d: &Design) -> Value {
    json!({"delta": d.delta(), "chi": d.chi(), "varsigma": d.varsigma(), "u_h": d.u_h(), "xi": d.xi()})
}

/// The conventions a frequency-domain result depends on.
pub fn conventions_json(model: &FrequencyModel) -> Value {
    let (lo, hi) = model.grid().band();
    let road = model.road();
    json!({
        "grid": {"points": model.grid().len(), "f_min_hz": lo, "f_max_hz": hi, "quadrature": "trapezoid"},
        "road": {
            "class": road.class().letter(),
            "speed_ms": road.speed(),
            "gq_n0_m3": road.gq_n0(),
            "class_value": match road.class_value() {
                suspension::ClassValue::GeometricMean => "geometric_mean",
                suspension::ClassValue::UpperLimit => "upper_limit",
            },
            "velocity_psd": road.velocity_psd(),
            "velocity_psd_convention": "one-sided, white: Gv = 4 pi^2 Gq(n0) n0^2 v, (m/s)^2/Hz",
        },
        "blend": model.blend().name(),
        "blend_reference_peak": model.peak().map(|p| json!({"amplitude": p.amplitude, "frequency_hz": p.frequency_hz})),
        "vehicle": {
            "ms": model.vehicle().ms(), "mu": model.vehicle().mu(), "ks": model.vehicle().ks(),
            "ku": model.vehicle().ku(), "cu": model.vehicle().cu(), "g": model.vehicle().g(),
        },
    })
}

/// Provenance of a result: tool version and what was run.
pub fn provenance_json(kind: &str, study_hash: &str) -> Value {
    json!({
        "tool": "optimize",
        "version": env!("CARGO_PKG_VERSION"),
        "kind": kind,
        "study_fnv1a64": study_hash,
    })
}

/// A stable content hash of the study text (FNV-1a, 64 bit, hex).
pub fn content_hash(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The conventions of a simulate study.
pub fn simulate_conventions_json(s: &crate::study::SimulateStudy) -> Value {
    let mut c = conventions_json(&s.model);
    let p = &s.profile;
    c["grid"] = Value::Null;
    c["blend"] = Value::Null;
    c["blend_reference_peak"] = Value::Null;
    c["profile"] = json!({
        "generator": match p.generator {
            suspension::time::Generator::Harmonic => "harmonic",
            suspension::time::Generator::FilteredNoise => "filtered_noise",
        },
        "band_hz": [p.band_hz.0, p.band_hz.1],
        "duration_s": p.duration_s,
        "periodic": true,
        "seed": p.seed,
    });
    c["integrator"] = match s.config.integrator {
        suspension::time::Integrator::Rk4 { dt } => {
            json!({"method": "rk4", "dt_s": dt, "road_sampling": "samples at dt/2"})
        }
        suspension::time::Integrator::Adaptive { rtol, atol, dt_max } => json!({
            "method": "adaptive", "scheme": "Dormand-Prince 5(4)", "rtol": rtol, "atol": atol, "dt_max_s": dt_max,
            "road_sampling": "cubic Hermite between samples 5e-5 s apart"}),
    };
    c["warmup_s"] = json!(s.config.warmup_s);
    c["hvrs_element"] = match s.element {
        crate::study::ElementChoice::Linear => json!({"type": "linear"}),
        crate::study::ElementChoice::GasSpring { gas, return_ratio } => json!({
            "type": "gas_spring", "m": gas.m, "p0_pa": gas.p0, "l0_m": gas.l0, "d_m": gas.d,
            "return_ratio": return_ratio, "stiffness_at_rest_n_m": gas.stiffness_at_rest()}),
    };
    c["endstop"] = match s.endstop {
        None => Value::Null,
        Some(e) => {
            json!({"suspension_stroke_m": e.suspension_stroke_m, "stiffness_n_m": e.stiffness_n_m})
        }
    };
    c
}
