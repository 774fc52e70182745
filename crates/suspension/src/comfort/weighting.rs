//! The ISO 2631-1 frequency weightings Wk (vertical) and Wd (horizontal) as
//! analog transfer functions, after the definition of ISO 2631-1:1997 Annex A
//! and ISO 8041 (Table 3.1 of the Larson Davis HVM200 reference manual
//! reprints the ISO 8041 parameter table: "Parameters and transfer functions
//! of the frequency weightings (source: ISO 8041)", row Wk: f1 = 0,4 Hz,
//! Q1 = 1/√2, f2 = 100 Hz, Q2 = 1/√2, f3 = f4 = 12,5 Hz, Q4 = 0,63,
//! f5 = 2,37 Hz, Q5 = 0,91, f6 = 3,35 Hz, Q6 = 0,91, K = 1; row Wd: the same
//! band limits, f3 = f4 = 2 Hz, Q4 = 0,63, no upward step (f5 = f6 = ∞), K = 1).
//!
//! W(s) = K · H_h(s) · H_l(s) · H_t(s) · H_s(s), s in rad/s, ωᵢ = 2π fᵢ:
//!
//! | factor | transfer function | relative degree |
//! |---|---|---|
//! | band-limiting high-pass H_h | s² / (s² + s ω₁/Q₁ + ω₁²) | 0 (biproper) |
//! | band-limiting low-pass H_l | ω₂² / (s² + s ω₂/Q₂ + ω₂²) | 2 |
//! | a–v transition H_t | (1 + s/ω₃) / (1 + s/(Q₄ω₄) + (s/ω₄)²) | 1 |
//! | upward step H_s (Wk only) | (ω₅/ω₆)² (1 + s/(Q₅ω₅) + (s/ω₅)²) / (1 + s/(Q₆ω₆) + (s/ω₆)²) | 0 (biproper) |
//!
//! The product has relative degree 0 + 2 + 1 + 0 = 3 (Wk: numerator degree
//! 5, denominator 8; Wd: 3 and 6): W is strictly proper, D = 0, and its first
//! two Markov parameters cᵀb and cᵀAb vanish as well. A weighted output
//! W·G is strictly proper whenever G's relative degree is above −3, so any
//! acceleration of the quarter car (relative degree ≥ 0 in road velocity)
//! stays strictly proper, with a finite white-noise variance, once weighted.
//!
//! Every section is stored as (n₀ + n₁ s + n₂ s²)/(ω² + (ω/Q) s + s²) with
//! a monic denominator, so the products below are monic too.

use super::state_space::StateSpace;
use crate::error::{Result, positive};
use crate::poly::Poly;
use num_complex::Complex64;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// The upward step of a weighting (ISO 8041's f₅, Q₅, f₆, Q₆).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpwardStep {
    /// Zero frequency f₅, Hz.
    pub f5_hz: f64,
    /// Zero quality factor Q₅, –.
    pub q5: f64,
    /// Pole frequency f₆, Hz.
    pub f6_hz: f64,
    /// Pole quality factor Q₆, –.
    pub q6: f64,
}

/// The parameters of an ISO 8041 weighting with finite f₁ … f₄ (Wk, Wd and
/// the others of that form; an infinite f₃ or f₄, as Wf and Wj have, is not
/// representable here).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightingParams {
    /// High-pass corner f₁, Hz.
    pub f1_hz: f64,
    /// High-pass quality factor Q₁, –.
    pub q1: f64,
    /// Low-pass corner f₂, Hz.
    pub f2_hz: f64,
    /// Low-pass quality factor Q₂, –.
    pub q2: f64,
    /// Transition zero f₃, Hz.
    pub f3_hz: f64,
    /// Transition pole f₄, Hz.
    pub f4_hz: f64,
    /// Transition quality factor Q₄, –.
    pub q4: f64,
    /// The upward step, if the weighting has one (Wk does, Wd does not).
    pub step: Option<UpwardStep>,
    /// Gain K, –.
    pub k: f64,
}

impl WeightingParams {
    /// Wk, vertical whole-body vibration (ISO 2631-1 Table 3; ISO 8041).
    pub const WK: Self = Self {
        f1_hz: 0.4,
        q1: FRAC_1_SQRT_2,
        f2_hz: 100.0,
        q2: FRAC_1_SQRT_2,
        f3_hz: 12.5,
        f4_hz: 12.5,
        q4: 0.63,
        step: Some(UpwardStep {
            f5_hz: 2.37,
            q5: 0.91,
            f6_hz: 3.35,
            q6: 0.91,
        }),
        k: 1.0,
    };

    /// Wd, horizontal whole-body vibration (ISO 2631-1 Table 3; ISO 8041).
    pub const WD: Self = Self {
        f1_hz: 0.4,
        q1: FRAC_1_SQRT_2,
        f2_hz: 100.0,
        q2: FRAC_1_SQRT_2,
        f3_hz: 2.0,
        f4_hz: 2.0,
        q4: 0.63,
        step: None,
        k: 1.0,
    };

    fn validate(&self) -> Result<()> {
        positive("f1_hz", self.f1_hz)?;
        positive("q1", self.q1)?;
        positive("f2_hz", self.f2_hz)?;
        positive("q2", self.q2)?;
        positive("f3_hz", self.f3_hz)?;
        positive("f4_hz", self.f4_hz)?;
        positive("q4", self.q4)?;
        positive("k", self.k)?;
        if let Some(st) = &self.step {
            positive("f5_hz", st.f5_hz)?;
            positive("q5", st.q5)?;
            positive("f6_hz", st.f6_hz)?;
            positive("q6", st.q6)?;
        }
        Ok(())
    }
}

/// Which factor of the weighting a section is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SectionKind {
    /// The band-limiting high-pass (f₁, Q₁).
    HighPass,
    /// The band-limiting low-pass (f₂, Q₂).
    LowPass,
    /// The acceleration–velocity transition (f₃, f₄, Q₄).
    Transition,
    /// The upward step (f₅, Q₅, f₆, Q₆).
    UpwardStep,
}

/// One second-order factor (n₀ + n₁ s + n₂ s²)/(ω² + (ω/Q) s + s²), s in rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Which factor it is.
    pub kind: SectionKind,
    /// Pole frequency ω, rad/s.
    pub omega: f64,
    /// Pole quality factor Q, –.
    pub q: f64,
    /// Numerator coefficients n₀, n₁, n₂, ascending in s.
    pub num: [f64; 3],
}

impl Section {
    fn new(kind: SectionKind, f_hz: f64, q: f64, num: [f64; 3]) -> Self {
        Self {
            kind,
            omega: 2.0 * PI * f_hz,
            q,
            num,
        }
    }

    /// Denominator coefficients ω², ω/Q, 1, ascending in s.
    pub fn den(&self) -> [f64; 3] {
        [self.omega * self.omega, self.omega / self.q, 1.0]
    }

    /// The numerator as a polynomial in s.
    pub fn numerator(&self) -> Poly {
        trimmed(&self.num)
    }

    /// The denominator as a polynomial in s.
    pub fn denominator(&self) -> Poly {
        Poly::from_coeffs(&self.den())
    }

    /// The value at the complex frequency `s`, rad/s.
    pub fn response(&self, s: Complex64) -> Complex64 {
        let [n0, n1, n2] = self.num;
        let [a0, a1, _] = self.den();
        (n0 + s * (n1 + s * n2)) / (a0 + s * (a1 + s))
    }

    /// Denominator degree minus numerator degree: 0 for the high-pass and the
    /// step, 1 for the transition, 2 for the low-pass.
    pub fn relative_degree(&self) -> usize {
        2 - self.numerator().degree()
    }

    /// A state-space realisation with states scaled by ω:
    /// A = [[0, ω], [−ω, −ω/Q]], b = [0, ω], so that x₁ = ω²/den·u and
    /// x₂ = ω s/den·u; d = n₂, c = [(n₀ − n₂ω²)/ω², (n₁ − n₂ω/Q)/ω].
    pub fn state_space(&self) -> StateSpace {
        let w = self.omega;
        let [n0, n1, n2] = self.num;
        let [a0, a1, _] = self.den();
        StateSpace {
            a: nalgebra::DMatrix::from_row_slice(2, 2, &[0.0, w, -w, -a1]),
            b: nalgebra::DVector::from_column_slice(&[0.0, w]),
            c: nalgebra::DVector::from_column_slice(&[(n0 - n2 * a0) / a0, (n1 - n2 * a1) / w]),
            d: n2,
        }
    }
}

/// The polynomial of `c` with trailing zeros dropped (so `degree` and
/// multiplication see the true degree).
fn trimmed(c: &[f64]) -> Poly {
    let len = c.iter().rposition(|&a| a != 0.0).map_or(0, |i| i + 1);
    Poly::from_coeffs(&c[..len])
}

/// A rational function N/D of one variable, coefficients ascending.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RationalFunction {
    /// The numerator N.
    pub num: Poly,
    /// The denominator D.
    pub den: Poly,
}

impl RationalFunction {
    /// N(z)/D(z) at a complex point.
    pub fn eval(&self, z: Complex64) -> Complex64 {
        self.num.eval(z) / self.den.eval(z)
    }

    /// N(x)/D(x) at a real point.
    pub fn eval_real(&self, x: f64) -> f64 {
        self.eval(Complex64::new(x, 0.0)).re
    }

    /// deg D − deg N.
    pub fn relative_degree(&self) -> isize {
        self.den.degree() as isize - self.num.degree() as isize
    }
}

/// An ISO 8041 frequency weighting: its parameters and second-order factors.
#[derive(Debug, Clone, PartialEq)]
pub struct Weighting {
    params: WeightingParams,
    sections: Vec<Section>,
}

impl Weighting {
    /// The weighting of `params`; every frequency, quality factor and the gain
    /// must be finite and positive.
    pub fn new(params: WeightingParams) -> Result<Self> {
        params.validate()?;
        Ok(Self::build(params))
    }

    /// Wk, vertical (z-axis) whole-body vibration, seated or standing.
    pub fn wk() -> Self {
        Self::build(WeightingParams::WK)
    }

    /// Wd, horizontal (x, y) whole-body vibration.
    pub fn wd() -> Self {
        Self::build(WeightingParams::WD)
    }

    fn build(p: WeightingParams) -> Self {
        let w = |f: f64| 2.0 * PI * f;
        let (w2, w3, w4) = (w(p.f2_hz), w(p.f3_hz), w(p.f4_hz));
        let mut sections = vec![
            Section::new(SectionKind::HighPass, p.f1_hz, p.q1, [0.0, 0.0, 1.0]),
            Section::new(SectionKind::LowPass, p.f2_hz, p.q2, [w2 * w2, 0.0, 0.0]),
            // (1 + s/ω₃)/(1 + s/(Q₄ω₄) + s²/ω₄²) = ω₄²(1 + s/ω₃)/(ω₄² + sω₄/Q₄ + s²)
            Section::new(
                SectionKind::Transition,
                p.f4_hz,
                p.q4,
                [w4 * w4, w4 * w4 / w3, 0.0],
            ),
        ];
        if let Some(st) = p.step {
            // (ω₅/ω₆)²·(…)/(…) = (ω₅² + sω₅/Q₅ + s²)/(ω₆² + sω₆/Q₆ + s²)
            let w5 = w(st.f5_hz);
            sections.push(Section::new(
                SectionKind::UpwardStep,
                st.f6_hz,
                st.q6,
                [w5 * w5, w5 / st.q5, 1.0],
            ));
        }
        Self {
            params: p,
            sections,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &WeightingParams {
        &self.params
    }

    /// The second-order factors, in the order high-pass, low-pass,
    /// transition, step (the gain K is not in them).
    pub fn sections(&self) -> &[Section] {
        &self.sections
    }

    /// W(s) at the complex frequency `s`, rad/s (the product of the factors).
    pub fn response_s(&self, s: Complex64) -> Complex64 {
        self.sections
            .iter()
            .fold(Complex64::new(self.params.k, 0.0), |acc, sec| {
                acc * sec.response(s)
            })
    }

    /// W(j2πf) at the frequency `f_hz`, Hz.
    pub fn response(&self, f_hz: f64) -> Complex64 {
        self.response_s(Complex64::new(0.0, 2.0 * PI * f_hz))
    }

    /// |W(j2πf)|, –; `f_hz` in Hz.
    pub fn magnitude(&self, f_hz: f64) -> f64 {
        self.response(f_hz).norm()
    }

    /// |W(j2πf)|², –; `f_hz` in Hz: the band model's grid weight.
    pub fn magnitude_squared(&self, f_hz: f64) -> f64 {
        self.response(f_hz).norm_sqr()
    }

    /// W as N(s)/D(s), coefficients ascending in s (rad/s); D is monic.
    pub fn transfer_function(&self) -> RationalFunction {
        let one = Poly::constant(1.0);
        let (num, den) = self.sections.iter().fold((one, one), |(n, d), sec| {
            (&n * &sec.numerator(), &d * &sec.denominator())
        });
        RationalFunction {
            num: num.scale(self.params.k),
            den,
        }
    }

    /// |W(jω)|² as a rational function of x = ω², (rad/s)²: the form the
    /// band model's squared magnitudes take.
    pub fn magnitude_squared_in_omega2(&self) -> RationalFunction {
        let tf = self.transfer_function();
        RationalFunction {
            num: tf.num.abs2_in_omega2(),
            den: tf.den.abs2_in_omega2(),
        }
    }

    /// Denominator degree minus numerator degree of W: 3 for Wk and Wd.
    pub fn relative_degree(&self) -> usize {
        self.sections.iter().map(Section::relative_degree).sum()
    }

    /// A state-space realisation (A, b, c, d) of W, the sections in series
    /// in the order of [`Weighting::sections`]; d = 0 (relative degree 3).
    pub fn state_space(&self) -> StateSpace {
        let mut it = self.sections.iter().map(Section::state_space);
        let first = it.next().unwrap_or_else(StateSpace::identity);
        it.fold(first, |acc, next| acc.series(&next))
            .scaled(self.params.k)
    }
}

#[cfg(test)]
mod tests {
    use super::super::table3::{TABLE_3, exact_centre_hz};
    use super::*;

    /// Largest relative error of `w` against a Table 3 column, with the
    /// band it occurs at, evaluated at the nominal (`exact = false`) or the
    /// exact 10^(n/10) Hz centre frequencies; `skip` lists band numbers left
    /// out.
    fn table_error(
        w: &Weighting,
        column: impl Fn(&(i32, f64, f64, f64)) -> f64,
        exact: bool,
        skip: &[i32],
    ) -> (f64, i32) {
        TABLE_3
            .iter()
            .filter(|row| !skip.contains(&row.0))
            .map(|row| {
                let f = if exact { exact_centre_hz(row.0) } else { row.1 };
                let want = column(row) / 1000.0;
                ((w.magnitude(f) / want - 1.0).abs(), row.0)
            })
            .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
    }

    #[test]
    fn wk_matches_table_3_within_half_a_percent() {
        let (err, band) = table_error(&Weighting::wk(), |r| r.2, false, &[]);
        assert!(err < 0.005, "Wk: {:.3} % at band {band}", err * 100.0);
        // The measured worst band (documented in docs/comfort.md).
        assert_eq!(band, 19);
        assert!((err - 0.00282).abs() < 5e-5, "{err}");
    }

    #[test]
    fn wd_matches_table_3_within_half_a_percent() {
        // Band 10 (10 Hz) prints 212 where the definition gives 201.7 (see
        // `wd_table_3_at_10_hz_is_not_the_definition`); band 26 (400 Hz)
        // prints 0.31, two significant figures, against 0.3119.
        let w = Weighting::wd();
        let (err, band) = table_error(&w, |r| r.3, false, &[10, 26]);
        assert!(err < 0.005, "Wd: {:.3} % at band {band}", err * 100.0);
        assert_eq!(band, 12, "worst band moved: {band}");
        assert!((w.magnitude(400.0) * 1000.0 - 0.31).abs() <= 0.005);
    }

    #[test]
    fn wd_table_3_at_10_hz_is_not_the_definition() {
        // The definition's value at 10 Hz, nominal = exact, sits on the
        // neighbours' line (253 at 8 Hz, 161 at 12.5 Hz, both to 0.1 %);
        // the printed 212 is 5 % off it.
        let w = Weighting::wd();
        assert!((w.magnitude(10.0) * 1000.0 - 201.7).abs() < 0.05);
        let printed = TABLE_3.iter().find(|r| r.0 == 10).map_or(0.0, |r| r.3);
        assert!((printed / (w.magnitude(10.0) * 1000.0) - 1.0) > 0.04);
    }

    #[test]
    fn table_3_is_computed_at_the_nominal_frequencies() {
        // At the exact centres 10^(n/10) Hz the bands whose nominal value is
        // rounded by 1 % or more (0.125, 0.16, 125, 160 Hz, …) miss by up to
        // 2.5 %: the table was computed at the nominal frequencies.
        let (err, band) = table_error(&Weighting::wk(), |r| r.2, true, &[]);
        assert!(err > 0.02, "{err}");
        assert_eq!(band, 22);
    }

    #[test]
    fn the_issues_quoted_values() {
        let w = Weighting::wk();
        for (f, v) in [
            (0.5, 418.0),
            (1.0, 482.0),
            (2.0, 531.0),
            (4.0, 967.0),
            (6.3, 1054.0),
            (8.0, 1036.0),
            (16.0, 768.0),
            (80.0, 132.0),
        ] {
            let got = w.magnitude(f) * 1000.0;
            assert!((got / v - 1.0).abs() < 0.005, "{f} Hz: {got} vs {v}");
        }
    }

    #[test]
    fn a_wrong_parameter_fails_table_3() {
        let mutate = |edit: fn(&mut WeightingParams)| {
            let mut p = WeightingParams::WK;
            edit(&mut p);
            let w = Weighting::new(p).expect("valid parameters");
            table_error(&w, |r| r.2, false, &[]).0
        };
        type Edit = fn(&mut WeightingParams);
        let cases: [(&str, Edit); 5] = [
            ("q4 = 0.68", |p| p.q4 = 0.68),
            ("f4 = 13 Hz", |p| p.f4_hz = 13.0),
            ("f5 = 2.5 Hz", |p| {
                if let Some(s) = p.step.as_mut() {
                    s.f5_hz = 2.5;
                }
            }),
            ("q6 = 0.95", |p| {
                if let Some(s) = p.step.as_mut() {
                    s.q6 = 0.95;
                }
            }),
            ("f1 = 0.42 Hz", |p| p.f1_hz = 0.42),
        ];
        for (name, edit) in cases {
            let err = mutate(edit);
            assert!(err > 0.005, "{name}: still within 0.5 % ({err})");
        }
    }

    #[test]
    fn relative_degrees() {
        let wk = Weighting::wk();
        let degrees: Vec<_> = wk.sections().iter().map(Section::relative_degree).collect();
        assert_eq!(degrees, [0, 2, 1, 0]);
        assert_eq!(wk.relative_degree(), 3);
        assert_eq!(Weighting::wd().relative_degree(), 3);
        let tf = wk.transfer_function();
        assert_eq!((tf.num.degree(), tf.den.degree()), (5, 8));
        assert_eq!(tf.relative_degree(), 3);
        let tf = Weighting::wd().transfer_function();
        assert_eq!((tf.num.degree(), tf.den.degree()), (3, 6));
    }

    #[test]
    fn the_polynomials_equal_the_product_of_factors() {
        for w in [Weighting::wk(), Weighting::wd()] {
            let tf = w.transfer_function();
            let sq = w.magnitude_squared_in_omega2();
            for f in [
                0.01, 0.1, 0.4, 1.0, 3.0, 6.3, 12.5, 50.0, 100.0, 400.0, 2000.0,
            ] {
                let s = Complex64::new(0.0, 2.0 * PI * f);
                let want = w.response(f);
                assert!((tf.eval(s) / want - 1.0).norm() < 1e-12, "{f} Hz");
                let x = (2.0 * PI * f).powi(2);
                let got = sq.eval_real(x);
                assert!((got / w.magnitude_squared(f) - 1.0).abs() < 1e-10, "{f} Hz");
            }
        }
    }

    #[test]
    fn the_state_space_equals_the_rational_function() {
        for w in [Weighting::wk(), Weighting::wd()] {
            let ss = w.state_space();
            assert_eq!(ss.order(), 2 * w.sections().len());
            assert_eq!(ss.d, 0.0);
            for f in [
                0.01, 0.1, 0.5, 1.0, 2.37, 4.0, 8.0, 12.5, 31.5, 80.0, 100.0, 400.0, 5e3,
            ] {
                let got = ss.response(f).expect("regular");
                let want = w.response(f);
                assert!((got / want - 1.0).norm() < 1e-12, "{f} Hz: {got} vs {want}");
            }
        }
    }

    #[test]
    fn the_first_markov_parameters_vanish() {
        // d = 0, cᵀb = cᵀAb = 0, cᵀA²b = the numerator's leading coefficient.
        for w in [Weighting::wk(), Weighting::wd()] {
            let ss = w.state_space();
            let num = w.transfer_function().num;
            let lead = num.coeffs()[num.degree()];
            assert_eq!(ss.markov(0), 0.0);
            for k in 1..3 {
                let m = ss.markov(k);
                // cᵀAᵏ⁻¹b against the scale |A|ᵏ⁻¹·|c||b| of its terms.
                let size = ss.a.norm().powi(k as i32 - 1) * ss.c.norm() * ss.b.norm();
                assert!(m.abs() < 1e-13 * size, "markov {k}: {m} of {size}");
            }
            assert!((ss.markov(3) / lead - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn invalid_parameters_are_refused() {
        let mut p = WeightingParams::WK;
        p.q4 = 0.0;
        assert!(Weighting::new(p).is_err());
        let mut p = WeightingParams::WD;
        p.f2_hz = f64::NAN;
        assert!(Weighting::new(p).is_err());
        assert_eq!(Weighting::new(WeightingParams::WK), Ok(Weighting::wk()));
    }

    #[test]
    fn wk_peaks_near_6_hz_and_unit_gain_of_the_step_at_high_frequency() {
        let wk = Weighting::wk();
        let step = wk.sections()[3];
        let s = Complex64::new(0.0, 1e7);
        assert!((step.response(s) - 1.0).norm() < 1e-5);
        // |Wk| is above 1 only around 5–8 Hz.
        assert!(wk.magnitude(6.3) > 1.05 && wk.magnitude(3.0) < 1.0 && wk.magnitude(12.0) < 1.0);
    }
}
