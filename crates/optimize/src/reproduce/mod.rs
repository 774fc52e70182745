//! The reproduction table: every number of the paper's Tables 1 (derived
//! ratios), 2 (M), 3 and 4 and the Eq. 8 roots, beside ours, each with a
//! status and a one-line reason.
//!
//! A number is *reproduced* when ours, rounded to the digits the paper prints,
//! equals the paper's; nothing looser.

mod time_domain;

pub use time_domain::Agreement;

use crate::error::RunError;
use serde::Serialize;
use suspension::turning::{TyreDamping, turning_frequencies};
use suspension::{
    Blend, Design, FrequencyGrid, FrequencyModel, PairMetrics, Road, RoadClass, Vehicle,
};
use time_domain::time_domain;

/// Whether a paper number is reproduced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Ours rounds to the paper's printed digits.
    Reproduced,
    /// It does not.
    NotReproduced,
}

impl Status {
    /// As written in the table.
    pub fn label(self) -> &'static str {
        match self {
            Status::Reproduced => "reproduced",
            Status::NotReproduced => "not reproduced",
        }
    }
}

/// One number of the paper beside ours.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// Where in the paper: "Table 3", "Eq. 8", …
    pub source: &'static str,
    /// What the number is.
    pub quantity: String,
    /// SI unit (or "%", "–").
    pub unit: &'static str,
    /// The paper's value, as printed.
    pub paper: String,
    /// Our value.
    pub ours: f64,
    /// (ours − paper)/paper.
    pub relative_difference: f64,
    /// Reproduced or not, by the printed-digits rule.
    pub status: Status,
    /// Why it matches, or why it cannot.
    pub reason: String,
}

/// The whole table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reproduction {
    /// Rows in paper order.
    pub rows: Vec<Row>,
    /// Linear models: time domain against frequency domain.
    pub agreement: Vec<Agreement>,
}

/// True when `ours` rounds to the printed `paper` value (half a unit of its
/// last printed digit, with float slack for the decimal representation).
pub fn matches_printed(ours: f64, paper: &str) -> bool {
    let Ok(value) = paper.parse::<f64>() else {
        return false;
    };
    let decimals = paper.split_once('.').map_or(0, |(_, d)| d.len());
    (ours - value).abs() <= 0.5 * 10f64.powi(-(decimals as i32)) * (1.0 + 1e-9)
}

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

fn change(with: f64, without: f64) -> f64 {
    100.0 * (with - without) / without
}

fn model(blend: Blend) -> Result<FrequencyModel, RunError> {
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

fn evaluate(m: &FrequencyModel, kmh: f64) -> Result<PairMetrics, RunError> {
    let err = |source| RunError::Model {
        context: format!("paper design at {kmh} km/h"),
        source,
    };
    let road = Road::from_kmh(RoadClass::D, kmh).map_err(err)?;
    m.with_road(road).evaluate(&Design::paper()).map_err(err)
}

/// Computes every row.
pub fn reproduce() -> Result<Reproduction, RunError> {
    let v = Vehicle::paper();
    let velocity = model(Blend::Velocity)?;
    let displacement = model(Blend::Displacement)?;
    let at60 = evaluate(&velocity, 60.0)?;
    let disp60 = evaluate(&displacement, 60.0)?;
    let mut rows = Vec::new();

    // Table 1: derived ratios and frequencies.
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

    // Table 2: M.
    let peak = velocity.peak().map_or(f64::NAN, |p| p.amplitude);
    let peak_d = displacement.peak().map_or(f64::NAN, |p| p.amplitude);
    rows.push(row(
        "Table 2",
        "M, first peak of |sd/zr'| at ξ = 0.25",
        "s",
        "0.35",
        peak,
        "",
        format!("matches no reading: |sd/zr'| peaks at {peak:.6} s, |sd/zr| at {peak_d:.4}; ours is used"),
    ));

    // Table 3: average amplitudes on the 0.1–100 Hz grid.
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

    // Table 4: suspension power on a class D road.
    let speeds = [
        (20.0, "1504", "1344", "-10.64"),
        (40.0, "3007", "2688", "-10.61"),
        (60.0, "4511", "4032", "-10.62"),
        (80.0, "6014", "5376", "-10.61"),
    ];
    for (kmh, p_without, p_with, p_change) in speeds {
        let m = evaluate(&velocity, kmh)?;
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

    // Eq. 8: turning frequencies.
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
    // Table 6: the time domain, gas-spring HVRS.
    let time = time_domain(&velocity)?;
    let (t, h) = (&time.traditional, &time.gas);
    let t6 = [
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
    ];
    let fit = format!(
        "the paper's without-HVRS row fits no white road on the Table 1 model (ours: {:.4} m/s², {:.1} W in the tyre, same model as Table 3)",
        t.accel_rms, t.power_tyre
    );
    for (q, unit, p_without, p_with, p_change, ours_t, ours_h) in t6 {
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
    Ok(Reproduction {
        rows,
        agreement: time.agreement,
    })
}

impl Reproduction {
    /// Rows whose status is reproduced.
    pub fn reproduced(&self) -> usize {
        self.rows
            .iter()
            .filter(|r| r.status == Status::Reproduced)
            .count()
    }

    /// A plain-text table for the terminal.
    pub fn text(&self) -> String {
        let mut out = String::new();
        out.push_str(&format!(
            "{:<8} {:<58} {:>9} {:>12} {:>9}  {}\n",
            "source", "quantity", "paper", "ours", "diff", "status"
        ));
        for r in &self.rows {
            out.push_str(&format!(
                "{:<8} {:<58} {:>9} {:>12} {:>8.2}%  {}\n",
                r.source,
                format!("{} [{}]", r.quantity, r.unit),
                r.paper,
                format_ours(r),
                100.0 * r.relative_difference,
                r.status.label()
            ));
        }
        out.push_str(&format!(
            "{} of {} numbers reproduced\n",
            self.reproduced(),
            self.rows.len()
        ));
        out
    }

    /// The Markdown page `docs/reproduction.md` (generated; a test checks it is current).
    pub fn markdown(&self) -> String {
        let mut out = String::from(
            "# Reproduction of the paper's numbers\n\n\
             Generated by `just repro` (`cargo run --release -p optimize -- studies/paper.json --markdown docs/reproduction.md`);\n\
             a test fails when this file is stale. Paper: Song, Dong & Gu, *Sustainability* 2024, 16, 4208.\n\n\
             Conventions: Table 1 vehicle with cs = 9613 N·s/m and g = 9.8 m/s², ISO 8608 class D (geometric mean\n\
             Gq(n0) = 1024e-6 m³) at 60 km/h unless stated, one-sided white road-velocity PSD Gv = 4π² Gq(n0) n0² v,\n\
             1000 points from 0.1 to 100 Hz, trapezoid rule, P(H) blend with the velocity reading (see `docs/model.md`).\n\n\
             A number is **reproduced** when ours, rounded to the digits the paper prints, equals the paper's.\n\n\
             | source | quantity | unit | paper | ours | diff | status | reason |\n\
             |---|---|---|---:|---:|---:|---|---|\n",
        );
        let cell = |s: &str| s.replace('|', "\\|");
        for r in &self.rows {
            out.push_str(&format!(
                "| {} | {} | {} | {} | {} | {:+.2} % | {} | {} |\n",
                r.source,
                cell(&r.quantity),
                r.unit,
                r.paper,
                format_ours(r),
                100.0 * r.relative_difference,
                r.status.label(),
                cell(&r.reason)
            ));
        }
        out.push_str(&format!(
            "\n{} of {} numbers reproduced.\n",
            self.reproduced(),
            self.rows.len()
        ));
        out.push_str(
            "\n## Time domain against frequency domain\n\n\
             Linear models at the paper's design, class D at 60 km/h. Time domain: RK4 at 1e-4 s on a 100 s\n\
             periodic road (harmonic superposition, 0.1–100 Hz, seed 1) after a 10 s warm-up. Same harmonics:\n\
             Σ |H(fₖ)|²|Vₖ|²/2 over that road's harmonics, by complex solves. Paper grid: the trapezoid rule on\n\
             1000 points (what Tables 3 and 4 use). See `docs/time-domain.md`.\n\n\
             | configuration | metric | unit | time domain | same harmonics | diff | paper grid | diff |\n\
             |---|---|---|---:|---:|---:|---:|---:|\n",
        );
        for a in &self.agreement {
            out.push_str(&format!(
                "| {} | {} | {} | {:.6e} | {:.6e} | {:+.1e} | {:.6e} | {:+.1e} |\n",
                a.configuration,
                a.metric,
                a.unit,
                a.time_domain,
                a.same_harmonics,
                a.time_domain / a.same_harmonics - 1.0,
                a.paper_grid,
                a.time_domain / a.paper_grid - 1.0
            ));
        }
        out
    }
}

/// Ours with two more decimals than the paper prints.
fn format_ours(r: &Row) -> String {
    let decimals = r.paper.split_once('.').map_or(0, |(_, d)| d.len()) + 2;
    format!("{:.*}", decimals, r.ours)
}
