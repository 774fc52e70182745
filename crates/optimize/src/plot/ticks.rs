//! Axes: the data range a plot shows, round ticks inside it and their
//! labels, one format per axis.

use super::layout::widest;

/// The data range of `values`, padded by 5 % (linear) or a twentieth of the
/// decades shown (log).
pub(super) fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        return (1.0, 10.0);
    }
    if log {
        let (lo, hi) = (lo.log10(), hi.log10());
        let pad = 0.05 * (hi - lo).max(0.1);
        (10f64.powf(lo - pad), 10f64.powf(hi + pad))
    } else {
        let pad = 0.05 * (hi - lo).max(1e-9 * hi.abs().max(1e-300));
        (lo - pad, hi + pad)
    }
}

/// Round tick values inside [lo, hi]: on a log axis every decade, with 2
/// and 5 between when fewer than three decades show (and every integer
/// multiple when less than one does); on a linear axis 1, 2 or 5 × 10ⁿ
/// apart, 4 to 10 of them.
pub fn ticks(lo: f64, hi: f64, log: bool) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    let inside = |v: &f64| *v >= lo * (1.0 - 1e-12) && *v <= hi * (1.0 + 1e-12);
    if log {
        let (d0, d1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        let decades = hi.log10() - lo.log10();
        let steps: &[f64] = if decades >= 3.0 {
            &[1.0]
        } else if decades >= 1.0 {
            &[1.0, 2.0, 5.0]
        } else {
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
        };
        let mut v: Vec<f64> = (d0..=d1)
            // m/10⁻ᵈ rather than m·10ᵈ for d < 0: 6/10 is 0.6, 6·0.1 is not.
            .flat_map(|d| {
                steps.iter().map(move |m| {
                    if d < 0 {
                        m / 10f64.powi(-d)
                    } else {
                        m * 10f64.powi(d)
                    }
                })
            })
            .filter(inside)
            .collect();
        // A decade axis spanning many decades: every second or third decade.
        while v.len() > 10 {
            v = v.into_iter().step_by(2).collect();
        }
        return v;
    }
    let inside = |v: &f64| {
        let eps = 1e-12 * (hi - lo);
        *v >= lo - eps && *v <= hi + eps
    };
    let raw = (hi - lo) / 6.0;
    let e = raw.log10().floor();
    let base = 10f64.powf(e);
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * base)
        .find(|s| (hi - lo) / s <= 8.0)
        .unwrap_or(10.0 * base);
    let at = |step: f64| -> Vec<f64> {
        let first = (lo / step).ceil() as i64;
        let last = (hi / step).floor() as i64;
        (first..=last)
            .map(|k| {
                // k·step, rounded to the step's own digits (no 0.30000000000000004).
                let v = k as f64 * step;
                let digits = (-(step.log10().floor()) as i32).max(0);
                let scale = 10f64.powi(digits);
                (v * scale).round() / scale
            })
            .filter(inside)
            .collect()
    };
    // Ticks of at most 4 significant digits, as their labels are: a step
    // no finer than the largest value's fourth digit, unless that leaves
    // fewer than two ticks (then the labels carry the step's digits).
    let fourth = 10f64.powf(lo.abs().max(hi.abs()).log10().floor() - 3.0);
    if step < fourth {
        let coarse = at(fourth);
        if coarse.len() >= 2 {
            return coarse;
        }
    }
    at(step)
}

/// A tick label: the shortest decimal that gives the value back to 4
/// significant digits (`0.6`, `1e-4`, `2500`), in scientific notation below
/// 1e-3 and from 1e5 up.
pub fn tick_label(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let (mantissa, exp) = scientific(v);
    if (-3..5).contains(&exp) {
        let digits = mantissa.replace(['-', '.'], "");
        let sign = if v < 0.0 { "-" } else { "" };
        let decimals = (digits.len() as i32 - 1 - exp).max(0) as usize;
        format!("{sign}{:.*}", decimals, v.abs())
    } else {
        format!("{mantissa}e{exp}")
    }
}

/// `v` as a mantissa of at most 4 significant digits (trailing zeros
/// dropped) and a decimal exponent.
fn scientific(v: f64) -> (String, i32) {
    let s = format!("{v:.3e}");
    let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
    let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
    (mantissa.to_string(), exp.parse().unwrap_or(0))
}

/// `e` in superscript digits (`⁻⁴`).
fn superscript(e: i32) -> String {
    e.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹']
                [d.to_digit(10).unwrap_or(0) as usize],
        })
        .collect()
}

/// The labels of one axis's ticks, all in one format: powers of ten
/// (`5×10⁻⁵`, `10⁻⁴`) when any tick needs them, else decimals, with the same
/// number of decimals on a linear axis (`0.5`, `1.0`, `1.5`). Zero is `0`.
pub fn axis_labels(ticks: &[f64], log: bool) -> Vec<String> {
    let sci = ticks
        .iter()
        .any(|v| *v != 0.0 && !(-3..5).contains(&scientific(*v).1));
    if sci {
        return ticks
            .iter()
            .map(|&v| {
                if v == 0.0 {
                    return "0".into();
                }
                let (m, e) = scientific(v);
                let power = format!("10{}", superscript(e));
                match m.as_str() {
                    "1" => power,
                    "-1" => format!("-{power}"),
                    m => format!("{m}×{power}"),
                }
            })
            .collect();
    }
    if log {
        return ticks.iter().map(|&v| tick_label(v)).collect();
    }
    // Enough decimals for every tick's value and for their step (so that no
    // two ticks share a label).
    let step_decimals = match ticks {
        [a, b, ..] if b > a => (-((b - a).log10() + 1e-9).floor()).max(0.0) as usize,
        _ => 0,
    };
    let decimals = ticks
        .iter()
        .map(|&v| tick_label(v).split_once('.').map_or(0, |(_, d)| d.len()))
        .max()
        .unwrap_or(0)
        .max(step_decimals);
    ticks
        .iter()
        .map(|&v| {
            let s = format!("{v:.decimals$}");
            // No "-0.0".
            if s.trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                s.trim_start_matches('-').to_string()
            } else {
                s
            }
        })
        .collect()
}

/// The label of `v`, one of `ticks` (labelled as [`axis_labels`] does).
pub(super) fn label_of(v: f64, ticks: &[f64], labels: &[String]) -> String {
    ticks
        .iter()
        .position(|t| (t - v).abs() <= 1e-9 * t.abs().max(v.abs()).max(1e-300))
        .map_or_else(|| tick_label(v), |i| labels[i].clone())
}

/// One plot's axes: ranges, ticks and labels.
pub(super) struct Axes {
    /// The x range shown.
    pub(super) x: (f64, f64),
    /// The y range shown.
    pub(super) y: (f64, f64),
    /// The x ticks.
    pub(super) xt: Vec<f64>,
    /// The y ticks.
    pub(super) yt: Vec<f64>,
    /// The x ticks' labels.
    pub(super) xl: Vec<String>,
    /// The y ticks' labels.
    pub(super) yl: Vec<String>,
    /// Logarithmic x axis.
    pub(super) x_log: bool,
    /// Logarithmic y axis.
    pub(super) y_log: bool,
}

impl Axes {
    /// The axes over these ranges, with their ticks and labels.
    pub(super) fn new(x: (f64, f64), y: (f64, f64), x_log: bool, y_log: bool) -> Self {
        let (xt, yt) = (ticks(x.0, x.1, x_log), ticks(y.0, y.1, y_log));
        let (xl, yl) = (axis_labels(&xt, x_log), axis_labels(&yt, y_log));
        Self {
            x,
            y,
            xt,
            yt,
            xl,
            yl,
            x_log,
            y_log,
        }
    }

    /// The same axes with `ticks` (x, label) as the x axis's ticks and
    /// labels in place of the round ones ([`super::Chart::x_ticks`]); those
    /// outside the x range (or not positive on a log axis) are dropped.
    pub(super) fn with_x_ticks(mut self, ticks: &[(f64, String)]) -> Self {
        let (lo, hi) = self.x;
        let kept: Vec<&(f64, String)> = ticks
            .iter()
            .filter(|(v, _)| v.is_finite() && *v >= lo && *v <= hi && (!self.x_log || *v > 0.0))
            .collect();
        self.xt = kept.iter().map(|(v, _)| *v).collect();
        self.xl = kept.iter().map(|(_, l)| l.clone()).collect();
        self
    }

    /// The y tick labels' width (px).
    pub(super) fn y_label_width(&self) -> i32 {
        widest(&self.yl)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_labels_short() {
        assert_eq!(ticks(0.07, 130.0, true), vec![0.1, 1.0, 10.0, 100.0]);
        assert_eq!(
            ticks(0.35, 2.2, true),
            vec![0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 2.0]
        );
        assert_eq!(
            ticks(0.35, 22.0, true),
            vec![0.5, 1.0, 2.0, 5.0, 10.0, 20.0]
        );
        assert_eq!(ticks(3e-5, 2e4, true).len(), 9);
        let wide = ticks(1e-10, 1e10, true);
        assert!(wide.len() <= 10 && wide.len() >= 5, "{wide:?}");
        // At most 8 linear ticks (room for report-scale labels).
        let lin = ticks(-0.03, 0.93, false);
        assert_eq!(lin, vec![0.0, 0.2, 0.4, 0.6, 0.8]);
        assert_eq!(
            ticks(3440.0, 3700.0, false),
            vec![3450.0, 3500.0, 3550.0, 3600.0, 3650.0, 3700.0]
        );
        for (v, s) in [
            (0.6000000000000001, "0.6"),
            (0.30000000000000004, "0.3"),
            (9.999999999998e-5, "1e-4"),
            (1.0, "1"),
            (2500.0, "2500"),
            (2e5, "2e5"),
            (0.002, "0.002"),
            (-0.25, "-0.25"),
            (0.0, "0"),
        ] {
            assert_eq!(tick_label(v), s, "{v}");
        }
    }

    #[test]
    fn one_label_format_per_axis() {
        // Powers of ten for every tick when one needs them.
        assert_eq!(
            axis_labels(&[1e-4, 1e-3, 1e-2, 1.0, 10.0], true),
            vec!["10⁻⁴", "10⁻³", "10⁻²", "10⁰", "10¹"]
        );
        assert_eq!(
            axis_labels(&[0.0, 5e-5, 1e-4, 1.5e-4], false),
            vec!["0", "5×10⁻⁵", "10⁻⁴", "1.5×10⁻⁴"]
        );
        // A linear axis: the same decimals on every tick.
        assert_eq!(
            axis_labels(&[0.0, 0.5, 1.0, 1.5], false),
            vec!["0.0", "0.5", "1.0", "1.5"]
        );
        assert_eq!(
            axis_labels(&[-0.5, 0.0, 0.5], false),
            vec!["-0.5", "0.0", "0.5"]
        );
        // A log axis keeps its plain decimals.
        assert_eq!(axis_labels(&[0.1, 1.0, 10.0], true), vec!["0.1", "1", "10"]);
    }

    #[test]
    fn a_decade_axis_over_many_decades_keeps_every_fourth() {
        // 21 decades: every second, then every fourth, at most 10 ticks.
        assert_eq!(
            ticks(1e-10, 1e10, true),
            vec![1e-10, 1e-6, 1e-2, 1e2, 1e6, 1e10]
        );
        // A linear axis: 1, 2 or 5 × 10ⁿ apart, the step the first that
        // gives at most 8 intervals.
        assert_eq!(
            ticks(0.0, 7.9, false),
            vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
        );
        assert_eq!(ticks(0.0, 8.1, false), vec![0.0, 2.0, 4.0, 6.0, 8.0]);
    }

    #[test]
    fn a_narrow_range_keeps_ticks_of_four_digits_and_labels_apart() {
        // 3741.8 to 3744.2: a step of 1, not 0.5 (3742.5 has 5 digits).
        assert_eq!(ticks(3741.8, 3744.2, false), vec![3742.0, 3743.0, 3744.0]);
        // Narrower still: the fine step, its digits on every label.
        let t = ticks(3742.05, 3742.95, false);
        assert_eq!(t, vec![3742.2, 3742.4, 3742.6, 3742.8]);
        assert_eq!(
            axis_labels(&t, false),
            vec!["3742.2", "3742.4", "3742.6", "3742.8"]
        );
    }
}
