//! The paper's reference point: Table 3 "without HVRS" and every figure of the
//! independent reference implementation (NOTES section 7), to the printed digits.

use hvrs_explorer::assert_printed;
use suspension::{Blend, Design, FrequencyGrid, FrequencyModel, Metrics, Road, Vehicle};

fn paper(blend: Blend) -> suspension::PairMetrics {
    FrequencyModel::new(
        Vehicle::paper(),
        Road::paper(),
        FrequencyGrid::paper(),
        blend,
    )
    .unwrap()
    .evaluate(&Design::paper())
    .unwrap()
}

/// Checks one column: total, damper/tyre/HVRS powers, three RMS, three averages.
fn check(name: &str, m: &Metrics, printed: [&str; 10]) {
    let ours = [
        m.power_total,
        m.power_damper,
        m.power_tyre,
        m.power_hvrs,
        m.accel_rms,
        m.dyn_load_rms,
        m.deflection_rms,
        m.accel_avg,
        m.dyn_load_avg,
        m.deflection_avg,
    ];
    let labels = [
        "power_total",
        "power_damper",
        "power_tyre",
        "power_hvrs",
        "accel_rms",
        "dyn_load_rms",
        "deflection_rms",
        "accel_avg",
        "dyn_load_avg",
        "deflection_avg",
    ];
    for ((o, p), l) in ours.iter().zip(printed).zip(labels) {
        if !p.is_empty() {
            assert_printed(&format!("{name} {l}"), *o, p);
        }
    }
}

#[test]
fn table_3_without_hvrs() {
    let m = paper(Blend::Velocity).traditional;
    assert_printed("Table 3 |zs''/zr'|", m.accel_avg, "2.0204");
    assert_printed("Table 3 |Fd/G/zr'|", m.dyn_load_avg, "0.4050");
    assert_printed("Table 3 |sd/zr'|", m.deflection_avg, "0.0081");
}

#[test]
fn reference_point_all_three_columns() {
    let m = paper(Blend::Velocity);
    check(
        "traditional",
        &m.traditional,
        [
            "3744.0", "3038.9", "705.1", "0", "2.6237", "0.40667", "0.020978", "2.0204", "0.4050",
            "0.0081",
        ],
    );
    assert_eq!(m.traditional.power_hvrs, 0.0);
    check(
        "hvrs blended",
        &m.hvrs,
        [
            "3717.5", "1142.3", "1079.2", "1496.0", "2.1772", "0.54776", "0.022330", "1.3271",
            "0.4601", "0.0096",
        ],
    );
    check(
        "hvrs unblended",
        &m.hvrs_linear,
        [
            "3745.7", "1150.8", "1079.3", "1515.6", "2.3401", "0.55396", "0.023944", "1.3592",
            "0.4631", "0.0098",
        ],
    );
}

#[test]
fn second_reading_of_p_h() {
    let m = paper(Blend::Displacement).hvrs;
    check(
        "hvrs displacement reading",
        &m,
        [
            "3258.7", "2442.2", "753.2", "63.3", "", "", "", "1.6959", "0.4117", "0.0084",
        ],
    );
}

#[test]
fn blend_reference_peaks() {
    let v = FrequencyModel::paper().unwrap().peak().unwrap();
    assert_printed("M (velocity reading)", v.amplitude, "0.270653");
    assert_printed("M frequency", v.frequency_hz, "1.237");
    let d = suspension::frequency::reference_peak(&Vehicle::paper(), Blend::Displacement).unwrap();
    assert_printed("M (displacement reading)", d.amplitude, "2.159");
}

#[test]
fn without_blend_hvrs_equals_linear() {
    let m = paper(Blend::None);
    assert_eq!(m.hvrs, m.hvrs_linear);
    assert_eq!(m.hvrs_linear, paper(Blend::Velocity).hvrs_linear);
}
