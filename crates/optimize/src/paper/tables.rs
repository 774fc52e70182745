//! The rows of each of the paper's tables (and of Eq. 8): the paper's
//! printed numbers beside ours, with the printed-digits verdict and its
//! reason.

use super::{Row, Status, matches_printed};
use crate::error::RunError;
use suspension::turning::{TyreDamping, turning_frequencies};
use suspension::{
    Blend, Design, FrequencyGrid, FrequencyModel, PairMetrics, Road, RoadClass, TimeMetrics,
    Vehicle,
};

/// A row: its status by the printed-digits rule, the reason `agree` when
/// reproduced and `differ` when not.
fn row(
    source: &'static str,
    quantity: impl Into<String>,
    unit: &'static str,
    paper: &str,
    ours: f64,
    agree: &str,
    differ: String,
) -> Row {
    let value: f64 = paper.parse().unwrap_or(f64::NAN);
    let status = if matches_printed(ours, paper) {
        Status::Reproduced
    } else {
        Status::NotReproduced
    };
    Row {
        source,
        quantity: quantity.into(),
        unit,
        paper: paper.into(),
        ours,
        relative_difference: (ours - value) / value,
        status,
        reason: if status == Status::Reproduced {
            agree.into()
        } else {
            differ
        },
    }
}

/// The change from `without` to `with`, %.
fn change(with: f64, without: f64) -> f64 {
    100.0 * (with - without) / without
}

/// The paper's model (Table 1 vehicle, class D at 60 km/h, the paper's
/// grid) with the `blend` reading.
pub(super) fn model(blend: Blend) -> Result<FrequencyModel, RunError> {
    FrequencyModel::new(
        Vehicle::paper(),
        Road::paper(),
        FrequencyGrid::paper(),
        blend,
    )
    .map_err(|source| RunError::Model {
        context: "paper model".into(),
        source,
    })
}

/// The paper's design on `m` at `kmh` on a class D road.
pub(super) fn evaluate(m: &FrequencyModel, kmh: f64) -> Result<PairMetrics, RunError> {
    let err = |source| RunError::Model {
        context: format!("paper design at {kmh} km/h"),
        source,
    };
    let road = Road::from_kmh(RoadClass::D, kmh).map_err(err)?;
    m.with_road(road).evaluate(&Design::paper()).map_err(err)
}

/// Table 1: the derived ratios μ, γ, ε and the frequencies fs0, fu0 of
/// the vehicle's masses and stiffnesses.
pub(super) fn table1_ratios() -> Vec<Row> {
    let v = Vehicle::paper();
    let mut rows = Vec::new();
    let tau = 2.0 * std::f64::consts::PI;
    let cs = Design::paper().physical(&v).cs;
    let same = "follows from Table 1's own masses and stiffnesses";
    rows.push(row(
        "Table 1",
        "μ = mu/ms",
        "–",
        "0.052",
        v.mu() / v.ms(),
        same,
        String::new(),
    ));
    rows.push(row(
        "Table 1",
        "γ = ku/ks",
        "–",
        "13.3",
        v.ku() / v.ks(),
        same,
        "Table 1's ku = 1940 N/mm and ks = 154 N/mm give 12.597; 13.3 contradicts them and fu0 = 20.60 Hz".into(),
    ));
    rows.push(row(
        "Table 1",
        "ε = cu/cs",
        "–",
        "0.081",
        v.cu() / cs,
        same,
        "786/9613 = 0.0818: the paper truncates instead of rounding (not used anywhere)".into(),
    ));
    rows.push(row(
        "Table 1",
        "fs0 = √(ks/ms)/2π",
        "Hz",
        "1.27",
        (v.ks() / v.ms()).sqrt() / tau,
        same,
        String::new(),
    ));
    rows.push(row(
        "Table 1",
        "fu0 = √((ks+ku)/mu)/2π",
        "Hz",
        "20.60",
        ((v.ks() + v.ku()) / v.mu()).sqrt() / tau,
        same,
        String::new(),
    ));
    rows
}

/// Table 2: M, the first peak of the deflection's response to the road
/// velocity, in both readings of the blend.
pub(super) fn table2_peak(velocity: &FrequencyModel, displacement: &FrequencyModel) -> Row {
    let peak = velocity.peak().map_or(f64::NAN, |p| p.amplitude);
    let peak_d = displacement.peak().map_or(f64::NAN, |p| p.amplitude);
    row(
        "Table 2",
        "M, first peak of |sd/zr'| at ξ = 0.25",
        "s",
        "0.35",
        peak,
        "",
        format!(
            "matches no reading: |sd/zr'| peaks at {peak:.6} s, |sd/zr| at {peak_d:.4}; ours is used"
        ),
    )
}

/// Table 3: the mean amplitudes without and with the HVRS at 60 km/h and
/// their change (`at60` the velocity reading, `disp60` the displacement
/// one).
pub(super) fn table3_amplitudes(at60: &PairMetrics, disp60: &PairMetrics) -> Vec<Row> {
    let mut rows = Vec::new();
    let t = &at60.traditional;
    let h = &at60.hvrs;
    let hd = &disp60.hvrs;
    let names = [
        (
            "mean |zs''/zr'|",
            "1/s",
            "2.0204",
            "1.6836",
            "-16.67",
            t.accel_avg,
            h.accel_avg,
            hd.accel_avg,
        ),
        (
            "mean |(Fd/G)/zr'|",
            "s/m",
            "0.4050",
            "0.4195",
            "+3.58",
            t.dyn_load_avg,
            h.dyn_load_avg,
            hd.dyn_load_avg,
        ),
        (
            "mean |sd/zr'|",
            "s",
            "0.0081",
            "0.0086",
            "+6.17",
            t.deflection_avg,
            h.deflection_avg,
            hd.deflection_avg,
        ),
    ];
    for (q, unit, p_without, p_with, p_change, ours_t, ours_h, ours_hd) in names {
        rows.push(row(
            "Table 3",
            format!("{q}, without HVRS"),
            unit,
            p_without,
            ours_t,
            "arithmetic mean of |H| on 1000 points 0.1–100 Hz, cs = 9613 N·s/m",
            "differs from the traditional model of Table 1".into(),
        ));
        rows.push(row(
            "Table 3",
            format!("{q}, with HVRS"),
            unit,
            p_with,
            ours_h,
            "the P(H) blend, velocity reading",
            format!("no reading of P(H) reproduces it: velocity reading {ours_h:.4}, displacement reading {ours_hd:.4}"),
        ));
        let c = change(ours_h, ours_t);
        rows.push(row(
            "Table 3",
            format!("{q}, change"),
            "%",
            p_change.trim_start_matches('+'),
            c,
            "",
            format!(
                "follows from the with-HVRS row; displacement reading {:+.2} %",
                change(ours_hd, ours_t)
            ),
        ));
    }
    rows
}

/// Table 4: the suspension power without and with the HVRS on a class D
/// road at 20 to 80 km/h, and its change.
pub(super) fn table4_power(velocity: &FrequencyModel) -> Result<Vec<Row>, RunError> {
    let mut rows = Vec::new();
    let speeds = [
        (20.0, "1504", "1344", "-10.64"),
        (40.0, "3007", "2688", "-10.61"),
        (60.0, "4511", "4032", "-10.62"),
        (80.0, "6014", "5376", "-10.61"),
    ];
    for (kmh, p_without, p_with, p_change) in speeds {
        let m = evaluate(velocity, kmh)?;
        let (ours_t, ours_h, ours_lin) = (
            m.traditional.power_total,
            m.hvrs.power_total,
            m.hvrs_linear.power_total,
        );
        let factor = p_without.parse::<f64>().unwrap_or(f64::NAN) / ours_t;
        rows.push(row(
            "Table 4",
            format!("suspension power without HVRS, {kmh} km/h"),
            "W",
            p_without,
            ours_t,
            "",
            format!("{factor:.3}× ours; no stated convention gives that factor (the class upper limit would give 2×)"),
        ));
        rows.push(row(
            "Table 4",
            format!("suspension power with HVRS, {kmh} km/h"),
            "W",
            p_with,
            ours_h,
            "",
            format!("ours is the P(H) blend; the physical (unblended) HVRS gives {ours_lin:.1} W"),
        ));
        rows.push(row(
            "Table 4",
            format!("change, {kmh} km/h"),
            "%",
            p_change,
            change(ours_h, ours_t),
            "",
            format!(
                "the blend moves the total by {:+.2} %, the physical model by {:+.3} %: the road's input is fixed by the tyre",
                change(ours_h, ours_t),
                change(ours_lin, ours_t)
            ),
        ));
    }
    Ok(rows)
}

/// Eq. 8: the turning frequencies between ξ 0.2 and 0.6 with ε fixed.
pub(super) fn eq8_turning() -> Result<Vec<Row>, RunError> {
    let v = Vehicle::paper();
    let cs = Design::paper().physical(&v).cs;
    let mut rows = Vec::new();
    let eps = v.cu() / cs;
    let err = |source| RunError::Model {
        context: "Eq. 8 turning frequencies".into(),
        source,
    };
    let roots = turning_frequencies(
        &v,
        0.2,
        0.6,
        TyreDamping::RatioFixed(eps),
        (0.1, 100.0),
        4000,
    )
    .map_err(err)?;
    let fixed =
        turning_frequencies(&v, 0.2, 0.6, TyreDamping::Fixed, (0.1, 100.0), 4000).map_err(err)?;
    for (i, paper) in ["2.09", "29.6", "30.95"].iter().enumerate() {
        let ours = roots.get(i).copied().unwrap_or(f64::NAN);
        rows.push(row(
            "Eq. 8",
            format!("turning frequency root {}, ξ 0.2 vs 0.6, ε fixed", i + 1),
            "Hz",
            paper,
            ours,
            "",
            format!(
                "the paper's roots need a ~30 Hz wheel mode; Table 1 has fu0 = 20.6 Hz (with cu fixed: {} root(s), {:.3} Hz)",
                fixed.len(),
                fixed.first().copied().unwrap_or(f64::NAN)
            ),
        ));
    }
    Ok(rows)
}

/// One quantity of Table 6: name, unit, the paper's without, with and
/// change (empty where it prints none), ours without and with.
type Table6Quantity = (
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    f64,
    f64,
);

/// Table 6's quantities beside ours (`t` without the HVRS, `h` with the
/// gas-spring one).
fn table6_quantities(t: &TimeMetrics, h: &TimeMetrics) -> [Table6Quantity; 7] {
    [
        (
            "RMS zs''",
            "m/s²",
            "3.3484",
            "3.1126",
            "-7.04",
            t.accel_rms,
            h.accel_rms,
        ),
        (
            "RMS Fd/G",
            "–",
            "0.4161",
            "0.4241",
            "+1.92",
            t.dyn_load_rms,
            h.dyn_load_rms,
        ),
        (
            "RMS sd",
            "m",
            "0.0314",
            "0.0319",
            "+1.59",
            t.deflection_rms,
            h.deflection_rms,
        ),
        (
            "suspension power Ps",
            "W",
            "4508",
            "4036",
            "-10.47",
            t.power_total,
            h.power_total,
        ),
        (
            "shock-absorber power Pc",
            "W",
            "4284",
            "3134",
            "-26.84",
            t.power_damper,
            h.power_damper,
        ),
        (
            "tyre power Pu",
            "W",
            "225",
            "304",
            "+35.11",
            t.power_tyre,
            h.power_tyre,
        ),
        (
            "HVRS power Ph",
            "W",
            "",
            "598",
            "",
            t.power_hvrs,
            h.power_hvrs,
        ),
    ]
}

/// Table 6: the time domain without and with the gas-spring HVRS, and the
/// changes (`t` and `h` the two simulations).
pub(super) fn table6_time_domain(t: &TimeMetrics, h: &TimeMetrics) -> Vec<Row> {
    let mut rows = Vec::new();
    let fit = format!(
        "the paper's without-HVRS row fits no white road on the Table 1 model (ours: {:.4} m/s², {:.1} W in the tyre, same model as Table 3)",
        t.accel_rms, t.power_tyre
    );
    for (q, unit, p_without, p_with, p_change, ours_t, ours_h) in table6_quantities(t, h) {
        if !p_without.is_empty() {
            rows.push(row(
                "Table 6",
                format!("{q}, without HVRS"),
                unit,
                p_without,
                ours_t,
                "",
                fit.clone(),
            ));
        }
        rows.push(row(
            "Table 6",
            format!("{q}, with gas-spring HVRS"),
            unit,
            p_with,
            ours_h,
            "",
            "follows the without-HVRS row; valve return ratio 0.1 is our assumption (the paper gives none)".into(),
        ));
        if !p_change.is_empty() {
            let reason = if q.starts_with("suspension power") {
                format!(
                    "breaks the energy balance: the road puts in {:.1} W with the HVRS against {:.1} W without, and dissipation equals it (residual {:.1e})",
                    h.power_road, t.power_road, h.energy_residual
                )
            } else {
                "follows the rows above".into()
            };
            rows.push(row(
                "Table 6",
                format!("{q}, change"),
                "%",
                p_change.trim_start_matches('+'),
                change(ours_h, ours_t),
                "",
                reason,
            ));
        }
    }
    rows
}
