//! The element contracts' checks on a grid (see the module above for what
//! each means and why its tolerance is what it is).

use super::super::{ElementState, ForceElement, GasSpring, GasTable, Linearised, MAX_PIECE};
use std::sync::Arc;

const EPS: f64 = f64::EPSILON;

/// The difference steps, as fractions of the working stroke and rate.
const STEP: f64 = 1e-5;

/// The contracts, one test each.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Contract {
    Conservative,
    Passive,
    AtRest,
    Stiffest,
    Pieces,
    AsLinear,
    EnergyBalance,
}

/// An element over its working range.
pub(super) struct Case {
    pub(super) element: Arc<dyn ForceElement>,
    /// Working stroke: |s| ≤ this, m.
    pub(super) stroke: f64,
    /// Working rate: |ṡ| ≤ this, m/s.
    pub(super) rate: f64,
    /// Strokes where the law switches piece, m (checked at and about them;
    /// the energy-balance run must cross them).
    pub(super) edges: Vec<f64>,
    /// Contracts the element is known to break.
    pub(super) known: Vec<Contract>,
}

impl Case {
    pub(super) fn new(element: impl ForceElement + 'static, stroke: f64, rate: f64) -> Self {
        Self {
            element: Arc::new(element),
            stroke,
            rate,
            edges: Vec::new(),
            known: Vec::new(),
        }
    }

    pub(super) fn edges(mut self, edges: &[f64]) -> Self {
        self.edges = edges.to_vec();
        self
    }

    // No shipped element breaks a contract today; kept for the next that does.
    #[allow(dead_code)]
    pub(super) fn known(mut self, known: &[Contract]) -> Self {
        self.known = known.to_vec();
        self
    }

    /// The element's name with its numbers.
    pub(super) fn name(&self) -> String {
        format!("{} {:?}", self.element.name(), self.element)
    }

    /// Strokes: 41 across ±stroke (0 among them), and each edge with points
    /// a millionth of the stroke and a thousandth either side.
    fn strokes(&self) -> Vec<f64> {
        let n = 40;
        let mut s: Vec<f64> = (0..=n)
            .map(|k| self.stroke * (2 * k - n) as f64 / n as f64)
            .collect();
        for &e in &self.edges {
            for d in [0.0, 1e-6, -1e-6, 1e-3, -1e-3] {
                s.push(e + d * self.stroke);
            }
        }
        s
    }

    /// Rates: 11 across ±rate (0 among them) and ±1e-9 m/s.
    fn rates(&self) -> Vec<f64> {
        let n = 10;
        let mut v: Vec<f64> = (0..=n)
            .map(|k| self.rate * (2 * k - n) as f64 / n as f64)
            .collect();
        v.extend([1e-9, -1e-9]);
        v
    }

    /// Every (s, ṡ) of the grid.
    fn grid(&self) -> Vec<(f64, f64)> {
        let rates = self.rates();
        self.strokes()
            .into_iter()
            .flat_map(|s| rates.iter().map(move |&v| (s, v)))
            .collect()
    }

    /// The largest |force| and energy on the grid (at least the smallest
    /// positive float, so that a scale is never zero).
    fn scales(&self) -> (f64, f64) {
        self.grid()
            .into_iter()
            .map(|(s, v)| self.element.state(s, v))
            .fold((f64::MIN_POSITIVE, f64::MIN_POSITIVE), |(f, e), st| {
                (f.max(st.force.abs()), e.max(st.energy.abs()))
            })
    }
}

/// Checks one contract for one case: the first violation found, if any.
pub(super) fn check(contract: Contract, case: &Case) -> Result<(), String> {
    match contract {
        Contract::Conservative => conservative(case),
        Contract::Passive => passive(case),
        Contract::AtRest => at_rest(case),
        Contract::Stiffest => stiffest(case),
        Contract::Pieces => pieces(case),
        Contract::AsLinear => as_linear(case),
        Contract::EnergyBalance => super::balance::closes(case),
    }
}

fn conservative(case: &Case) -> Result<(), String> {
    let e = &*case.element;
    let (f_scale, _) = case.scales();
    let h = STEP * case.stroke;
    for (s, sd) in case.grid() {
        let st = e.state(s, sd);
        let at_rest = e.state(s, 0.0).energy;
        if (st.energy - at_rest).abs() > 4.0 * EPS * st.energy.abs().max(at_rest.abs()) {
            return Err(format!(
                "energy depends on the rate at s = {s}: {} J at {sd} m/s, {at_rest} J at rest",
                st.energy
            ));
        }
        // The piece held through the differences.
        let p = e.piece(s, sd);
        let on = |x: f64| e.state_on(p, x, sd);
        let (plus, mid, minus) = (on(s + h), on(s), on(s - h));
        let slope = (plus.energy - minus.energy) / (2.0 * h);
        let curvature = plus.force - 2.0 * mid.force + minus.force;
        let tol = curvature.abs() / 4.0 + 1e-9 * f_scale;
        let dissipative = mid.force - slope;
        if sd == 0.0 && dissipative.abs() > tol {
            return Err(format!(
                "at s = {s}, rest: force {} N but dE/ds {slope} N (tolerance {tol:.2e} N)",
                mid.force
            ));
        }
        let power_tol = tol * sd.abs() + 4.0 * EPS * mid.power.abs();
        if (dissipative * sd - mid.power).abs() > power_tol {
            return Err(format!(
                "at s = {s}, ṡ = {sd}: dissipative force {dissipative} N times ṡ is {} W, \
                 but the power is {} W (tolerance {power_tol:.2e} W)",
                dissipative * sd,
                mid.power
            ));
        }
    }
    Ok(())
}

fn passive(case: &Case) -> Result<(), String> {
    let (_, e_scale) = case.scales();
    for (s, sd) in case.grid() {
        let st = case.element.state(s, sd);
        if st.power < 0.0 || st.power.is_nan() {
            return Err(format!(
                "at s = {s}, ṡ = {sd}: dissipated power {} W",
                st.power
            ));
        }
        if st.energy < -4.0 * EPS * e_scale || st.energy.is_nan() {
            return Err(format!("at s = {s}: stored energy {} J", st.energy));
        }
    }
    Ok(())
}

/// The central differences ∂F/∂s and ∂F/∂ṡ at (s, ṡ) with piece `p` held.
fn slopes(case: &Case, p: u8, s: f64, sd: f64) -> (f64, f64) {
    slopes_by(case, 1.0, p, s, sd)
}

/// [`slopes`] with the steps times `scale`.
fn slopes_by(case: &Case, scale: f64, p: u8, s: f64, sd: f64) -> (f64, f64) {
    let e = &*case.element;
    let (hs, hv) = (scale * STEP * case.stroke, scale * STEP * case.rate);
    let f = |x: f64, v: f64| e.state_on(p, x, v).force;
    (
        (f(s + hs, sd) - f(s - hs, sd)) / (2.0 * hs),
        (f(s, sd + hv) - f(s, sd - hv)) / (2.0 * hv),
    )
}

/// Tolerances on slopes near `l`: a millionth of it plus the difference's
/// rounding, 4 ε·F_max/h.
fn slope_tolerance(case: &Case, l: Linearised) -> (f64, f64) {
    let (f_scale, _) = case.scales();
    let (hs, hv) = (STEP * case.stroke, STEP * case.rate);
    (
        1e-6 * l.stiffness + 4.0 * EPS * f_scale / hs,
        1e-6 * l.damping + 4.0 * EPS * f_scale / hv,
    )
}

fn at_rest(case: &Case) -> Result<(), String> {
    let e = &*case.element;
    let l = e.linearised();
    let bound = e.stiffest(case.stroke);
    if l.stiffness > bound.stiffness || l.damping > bound.damping {
        return Err(format!("linearised {l:?} beyond stiffest {bound:?}"));
    }
    let (tk, tc) = slope_tolerance(case, l);
    let (hs, hv) = (STEP * case.stroke, STEP * case.rate);
    // The pieces that hold about rest (a valve: open and closed).
    let mut near: Vec<u8> = [-hs, 0.0, hs]
        .iter()
        .flat_map(|&s| [-hv, 0.0, hv].map(|v| e.piece(s, v)))
        .collect();
    near.sort_unstable();
    near.dedup();
    // Each slope at the step halved, its truncation error estimated by the
    // change from the full step (exact for an error of first order, as an
    // odd law's s·|s| term gives at rest: the gas spring's), plus twice the
    // rounding allowance.
    let found: Vec<(u8, f64, f64, f64, f64)> = near
        .iter()
        .map(|&p| {
            let (k1, c1) = slopes(case, p, 0.0, 0.0);
            let (k, c) = slopes_by(case, 0.5, p, 0.0, 0.0);
            (
                p,
                k,
                c,
                (k - k1).abs() + 2.0 * tk,
                (c - c1).abs() + 2.0 * tc,
            )
        })
        .collect();
    if found
        .iter()
        .any(|&(_, k, c, tk, tc)| (k - l.stiffness).abs() <= tk && (c - l.damping).abs() <= tc)
    {
        Ok(())
    } else {
        Err(format!(
            "linearised {l:?}, but the slopes at rest (piece, ∂F/∂s, ∂F/∂ṡ and their tolerances) are {found:?}"
        ))
    }
}

fn stiffest(case: &Case) -> Result<(), String> {
    let e = &*case.element;
    let bound = e.stiffest(case.stroke);
    let Linearised { stiffness, damping } = bound;
    let (tk, tc) = slope_tolerance(case, bound);
    let mut worst = (0.0f64, 0.0f64);
    let mut first = None;
    for (s, sd) in case.grid() {
        let (dfs, dfv) = slopes(case, e.piece(s, sd), s, sd);
        worst = (worst.0.max(dfs.abs()), worst.1.max(dfv.abs()));
        if first.is_none() && (dfs.abs() > stiffness + tk || dfv.abs() > damping + tc) {
            first = Some(format!(
                "at s = {s}, ṡ = {sd}: ∂F/∂s {dfs:.6e} N/m, ∂F/∂ṡ {dfv:.6e} N·s/m"
            ));
        }
    }
    match first {
        None => Ok(()),
        Some(at) => Err(format!(
            "stiffest over ±{} m: {stiffness:.6e} N/m and {damping:.6e} N·s/m, but {at} \
             (steepest on the grid: {:.6e} N/m, {:.6e} N·s/m)",
            case.stroke, worst.0, worst.1
        )),
    }
}

fn pieces(case: &Case) -> Result<(), String> {
    let e = &*case.element;
    for (s, sd) in case.grid() {
        let p = e.piece(s, sd);
        if p > MAX_PIECE {
            return Err(format!("piece {p} at s = {s}, ṡ = {sd}"));
        }
        let (st, on) = (e.state(s, sd), e.state_on(p, s, sd));
        if st != on {
            return Err(format!(
                "at s = {s}, ṡ = {sd}: state {st:?}, its piece {p}'s {on:?}"
            ));
        }
    }
    Ok(())
}

fn as_linear(case: &Case) -> Result<(), String> {
    let e = &*case.element;
    let Some(l) = e.as_linear() else {
        return Ok(());
    };
    if l != e.linearised() {
        return Err(format!(
            "as_linear {l:?} but linearised {:?}",
            e.linearised()
        ));
    }
    for (s, sd) in case.grid() {
        let st = e.state(s, sd);
        let stamped = ElementState {
            force: l.stiffness * s + l.damping * sd,
            power: l.damping * sd * sd,
            energy: 0.5 * l.stiffness * s * s,
            engaged: false,
        };
        if st != stamped {
            return Err(format!(
                "at s = {s}, ṡ = {sd}: state {st:?}, as stamped {stamped:?}"
            ));
        }
    }
    Ok(())
}

/// The gas spring as the inner loop evaluates it ([`GasTable`]), as an
/// element of its own (called through the trait object).
pub(super) struct TabulatedGas {
    gas: GasSpring,
    table: GasTable,
}

impl TabulatedGas {
    pub(super) fn of(gas: GasSpring) -> Self {
        Self {
            gas,
            table: GasTable::new(&gas),
        }
    }
}

impl std::fmt::Debug for TabulatedGas {
    // The law, not its 768 cells.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "TabulatedGas({:?})", self.gas)
    }
}

impl ForceElement for TabulatedGas {
    fn name(&self) -> &'static str {
        "gas spring, tabulated"
    }
    fn state(&self, s: f64, _sd: f64) -> ElementState {
        let (force, energy) = self.table.force_energy(s);
        ElementState {
            force,
            power: 0.0,
            energy,
            engaged: false,
        }
    }
    fn linearised(&self) -> Linearised {
        self.gas.linearised()
    }
    fn stiffest(&self, stroke: f64) -> Linearised {
        self.gas.stiffest(stroke)
    }
}
