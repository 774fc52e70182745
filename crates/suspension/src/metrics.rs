//! The one set of named metrics used everywhere (JSON, CSV, studies, docs).
//!
//! A frequency-domain metric is defined by one line of `define_metrics!`:
//! its name, unit, description, the [`Measure`] that reads it off a response
//! (which every frequency path evaluates: the band model's two kernels and the
//! exact white-noise spectrum) and the time-domain metric that measures the
//! same quantity, if any (what the verdicts compare it with).

use crate::network::{OutputKind, Role};

/// How a frequency-domain metric is read off a response: the one definition
/// the band model (`frequency::spectral::assemble`, both its paths) and the
/// exact spectrum ([`crate::lyapunov::exact_metrics`]) evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// Mean power dissipated by the dampers of these roles, W: per damper
    /// c·Gv∫|H_v|² df, summed in the order given.
    Power(&'static [Role]),
    /// RMS of an output: √(Gv∫|H|² df).
    Rms(OutputKind),
    /// Arithmetic mean of |H| per unit road velocity on the grid (the paper's
    /// Table 3 "average amplitude"; no meaning over an infinite band).
    MeanAmplitude(OutputKind),
    /// ISO 2631-1's frequency-weighted RMS acceleration a_w of the sprung
    /// mass: √(Gv∫|Wk|²·|H_a|² df), Wk the vertical comfort weighting
    /// ([`crate::comfort::Weighting::wk`]); blended, the blended
    /// acceleration magnitude weighted.
    ComfortRms,
}

macro_rules! define_metrics {
    // A frequency-domain set: every line also names its measure, its
    // time-domain counterpart and its words on a figure.
    ($(#[doc = $sdoc:literal])+ $Metrics:ident, $(#[doc = $edoc:literal])+ $Metric:ident;
     $( $(#[doc = $doc:literal])+ $field:ident => $variant:ident, $unit:literal {
        measure: $measure:expr, time: $time:expr, words: $words:literal, short: $short:literal $(,)?
     } )+) => {
        define_metrics! {
            $(#[doc = $sdoc])+ $Metrics, $(#[doc = $edoc])+ $Metric;
            $( $(#[doc = $doc])+ $field => $variant, $unit; )+
        }

        impl $Metric {
            /// How this metric is read off a frequency response.
            pub const fn measure(self) -> Measure {
                use Measure::*;
                use OutputKind::*;
                match self { $( $Metric::$variant => $measure, )+ }
            }

            /// The time-domain metric measuring the same quantity, if any:
            /// what a result's time-domain verdict compares this one with.
            pub const fn in_time_domain(self) -> Option<TimeMetric> {
                match self { $( $Metric::$variant => $time, )+ }
            }

            /// What the metric is, in words (no identifier), for an axis:
            /// `sprung-mass acceleration, RMS`.
            pub const fn words(self) -> &'static str {
                match self { $( $Metric::$variant => $words, )+ }
            }

            /// The metric in a few words, for titles and notes: `RMS acceleration`.
            pub const fn short(self) -> &'static str {
                match self { $( $Metric::$variant => $short, )+ }
            }
        }

        impl $Metrics {
            /// Every metric from its measure's value (`value` is called once
            /// per metric, in the order of the metrics' list): one line a
            /// metric, so that each measure is a constant where it is read.
            #[inline]
            pub fn from_measures(mut value: impl FnMut(Measure) -> f64) -> Self {
                use Measure::*;
                use OutputKind::*;
                $( let $field = value($measure); )+
                Self { $( $field, )+ }
            }
        }
    };
    ($(#[doc = $sdoc:literal])+ $Metrics:ident, $(#[doc = $edoc:literal])+ $Metric:ident;
     $( $(#[doc = $doc:literal])+ $field:ident => $variant:ident, $unit:literal; )+) => {
        $(#[doc = $sdoc])+
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize))]
        pub struct $Metrics {
            $( $(#[doc = $doc])+ #[doc = concat!("Unit: ", $unit, ".")] pub $field: f64, )+
        }

        $(#[doc = $edoc])+
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum $Metric {
            $( $(#[doc = $doc])+ $variant, )+
        }

        impl $Metric {
            /// Every metric, in the order of the struct's fields.
            pub const ALL: &'static [$Metric] = &[ $( $Metric::$variant, )+ ];

            /// The metric's name, as written in study files and results.
            pub fn name(self) -> &'static str {
                match self { $( $Metric::$variant => stringify!($field), )+ }
            }

            /// The metric's SI unit.
            pub fn unit(self) -> &'static str {
                match self { $( $Metric::$variant => $unit, )+ }
            }

            /// A one-line description.
            pub fn description(self) -> &'static str {
                match self { $( $Metric::$variant => concat!($($doc),+).trim_ascii(), )+ }
            }

            /// The metric with this name, if any.
            pub fn from_name(name: &str) -> Option<$Metric> {
                match name { $( stringify!($field) => Some($Metric::$variant), )+ _ => None }
            }

            /// Reads this metric.
            pub fn get(self, m: &$Metrics) -> f64 {
                match self { $( $Metric::$variant => m.$field, )+ }
            }

            /// Writes this metric.
            pub fn set(self, m: &mut $Metrics, value: f64) {
                match self { $( $Metric::$variant => m.$field = value, )+ }
            }
        }
    };
}

define_metrics! {
    /// The frequency-domain metrics of one suspension under one road, SI units.
    Metrics,
    /// The name of one field of [`Metrics`].
    Metric;
    /// Total mean power dissipated by every damper (shock absorber + tyre + HVRS).
    power_total => PowerTotal, "W" {
        measure: Power(&[Role::Suspension, Role::Tyre, Role::Hvrs]),
        time: Some(TimeMetric::PowerTotal),
        words: "suspension power",
        short: "suspension power",
    }
    /// Mean power dissipated by the shock absorber cs.
    power_damper => PowerDamper, "W" {
        measure: Power(&[Role::Suspension]),
        time: Some(TimeMetric::PowerDamper),
        words: "shock-absorber power",
        short: "shock-absorber power",
    }
    /// Mean power dissipated by the tyre damping cu.
    power_tyre => PowerTyre, "W" {
        measure: Power(&[Role::Tyre]),
        time: Some(TimeMetric::PowerTyre),
        words: "tyre damping power",
        short: "tyre damping power",
    }
    /// Mean power dissipated by the HVRS damper ch (zero without HVRS).
    power_hvrs => PowerHvrs, "W" {
        measure: Power(&[Role::Hvrs]),
        time: Some(TimeMetric::PowerHvrs),
        words: "HVRS damper power",
        short: "HVRS damper power",
    }
    /// RMS sprung-mass acceleration.
    accel_rms => AccelRms, "m/s^2" {
        measure: Rms(SprungAcceleration),
        time: Some(TimeMetric::AccelRms),
        words: "sprung-mass acceleration, RMS",
        short: "RMS acceleration",
    }
    /// ISO 2631-1 frequency-weighted RMS sprung-mass acceleration a_w (vertical weighting Wk).
    accel_wk_rms => AccelWkRms, "m/s^2" {
        measure: ComfortRms,
        time: Some(TimeMetric::AccelWkRms),
        words: "sprung-mass acceleration, ISO 2631-1 Wk-weighted RMS a_w",
        short: "weighted RMS acceleration a_w",
    }
    /// RMS relative dynamic tyre load Fd/G.
    dyn_load_rms => DynLoadRms, "1" {
        measure: Rms(RelativeDynamicLoad),
        time: Some(TimeMetric::DynLoadRms),
        words: "relative dynamic tyre load Fd/G, RMS",
        short: "RMS dynamic load",
    }
    /// RMS suspension dynamic deflection zs - zu.
    deflection_rms => DeflectionRms, "m" {
        measure: Rms(Deflection),
        time: Some(TimeMetric::DeflectionRms),
        words: "suspension deflection, RMS",
        short: "RMS deflection",
    }
    /// Arithmetic mean of |zs''/zr'| on the grid (the paper's Table 3 "average amplitude").
    accel_avg => AccelAvg, "1/s" {
        measure: MeanAmplitude(SprungAcceleration),
        time: None,
        words: "sprung-mass acceleration, paper's average amplitude",
        short: "average acceleration amplitude",
    }
    /// Arithmetic mean of |(Fd/G)/zr'| on the grid.
    dyn_load_avg => DynLoadAvg, "s/m" {
        measure: MeanAmplitude(RelativeDynamicLoad),
        time: None,
        words: "relative dynamic load, paper's average amplitude",
        short: "average dynamic-load amplitude",
    }
    /// Arithmetic mean of |sd/zr'| on the grid.
    deflection_avg => DeflectionAvg, "s" {
        measure: MeanAmplitude(Deflection),
        time: None,
        words: "suspension deflection, paper's average amplitude",
        short: "average deflection amplitude",
    }
    /// RMS HVRS stroke zh - zu (zero without HVRS).
    hvrs_stroke_rms => HvrsStrokeRms, "m" {
        measure: Rms(HvrsDeformation),
        time: Some(TimeMetric::HvrsStrokeRms),
        words: "HVRS stroke, RMS",
        short: "RMS HVRS stroke",
    }
}

define_metrics! {
    /// The time-domain metrics of one simulation, SI units. Names shared with
    /// [`Metrics`] mean the same quantities.
    TimeMetrics,
    /// The name of one field of [`TimeMetrics`].
    TimeMetric;
    /// Total mean power dissipated by every damper (shock absorber + tyre + HVRS).
    power_total => PowerTotal, "W";
    /// Mean power dissipated by the shock absorber cs.
    power_damper => PowerDamper, "W";
    /// Mean power dissipated by the tyre damping cu.
    power_tyre => PowerTyre, "W";
    /// Mean power dissipated by the HVRS damper (zero without HVRS).
    power_hvrs => PowerHvrs, "W";
    /// RMS sprung-mass acceleration.
    accel_rms => AccelRms, "m/s^2";
    /// ISO 2631-1 Wk-weighted RMS of the sprung-mass acceleration, a_w (the
    /// filter run from the start of the warm-up, the RMS over the measured period).
    accel_wk_rms => AccelWkRms, "m/s^2";
    /// RMS relative dynamic tyre load Fd/G.
    dyn_load_rms => DynLoadRms, "1";
    /// RMS suspension dynamic deflection zs - zu.
    deflection_rms => DeflectionRms, "m";
    /// Mean power delivered by the road through the tyre.
    power_road => PowerRoad, "W";
    /// Energy balance residual (road input - dissipation - change of stored energy) / road input.
    energy_residual => EnergyResidual, "1";
    /// Peak HVRS stroke |zh - zu| (zero without HVRS).
    hvrs_stroke_peak => HvrsStrokePeak, "m";
    /// RMS HVRS stroke zh - zu (zero without HVRS).
    hvrs_stroke_rms => HvrsStrokeRms, "m";
    /// Fraction of the time the HVRS end-stop is engaged.
    endstop_fraction => EndstopFraction, "1";
    /// Vibration dose value of the Wk-weighted sprung acceleration over the measured
    /// time, (∫a_w⁴ dt)^¼ (ISO 2631-1 §6.3.2).
    vdv_wk => VdvWk, "m/s^1.75";
    /// Maximum transient vibration value: the largest 1 s running RMS of the
    /// Wk-weighted sprung acceleration (linear integration, ISO 2631-1 §6.3.1; a measured
    /// period shorter than 1 s gives its RMS).
    mtvv_wk => MtvvWk, "m/s^2";
    /// Crest factor of the Wk-weighted sprung acceleration, peak |a_w| over a_w (above
    /// 9 the basic RMS method is not enough and VDV is the measure to read, ISO 2631-1 §6.2.1).
    crest_factor_wk => CrestFactorWk, "1";
}

impl TimeMetric {
    /// The measures of the Wk-weighted sprung acceleration, which a
    /// simulation computes only when asked
    /// (`SimulationConfig::comfort`; NaN otherwise).
    pub const COMFORT: [TimeMetric; 4] = [
        TimeMetric::AccelWkRms,
        TimeMetric::VdvWk,
        TimeMetric::MtvvWk,
        TimeMetric::CrestFactorWk,
    ];

    /// Whether this is one of [`TimeMetric::COMFORT`].
    pub fn is_comfort(self) -> bool {
        TimeMetric::COMFORT.contains(&self)
    }
}

impl Metric {
    /// Whether this is one of the paper's average amplitudes (`*_avg`): a
    /// mean of |H| on the grid, which costs a square root per frequency and
    /// has no meaning over an infinite band or in the time domain.
    pub const fn is_average(self) -> bool {
        matches!(self.measure(), Measure::MeanAmplitude(_))
    }
}

impl Metrics {
    /// Every metric from its parts, each [`Measure`] evaluated the one way
    /// every model does: `power(role)` the mean power of that role's
    /// dampers, W, summed over a metric's roles in their order (from 0.0);
    /// `mean_square(output)` an output's mean square, whose root is its RMS;
    /// `mean(output)` its average amplitude; `comfort_mean_square` the
    /// Wk-weighted mean square of the sprung acceleration, (m/s²)².
    #[inline]
    pub fn from_parts(
        power: impl Fn(Role) -> f64,
        mean_square: impl Fn(OutputKind) -> f64,
        mean: impl Fn(OutputKind) -> f64,
        comfort_mean_square: f64,
    ) -> Self {
        Self::from_measures(|measure| match measure {
            Measure::Power(roles) => roles.iter().fold(0.0, |sum, &r| sum + power(r)),
            Measure::Rms(k) => mean_square(k).sqrt(),
            Measure::MeanAmplitude(k) => mean(k),
            Measure::ComfortRms => comfort_mean_square.sqrt(),
        })
    }

    /// The first metric that is not finite, if any.
    pub fn first_non_finite(&self) -> Option<Metric> {
        Metric::ALL
            .iter()
            .copied()
            .find(|m| !m.get(self).is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_unique() {
        let mut names: Vec<_> = Metric::ALL.iter().map(|m| m.name()).collect();
        for m in Metric::ALL {
            assert_eq!(Metric::from_name(m.name()), Some(*m));
            assert!(!m.description().is_empty());
        }
        names.sort();
        names.dedup();
        assert_eq!(names.len(), Metric::ALL.len());
        assert_eq!(Metric::from_name("power_totl"), None);
        for m in Metric::ALL {
            assert_eq!(m.is_average(), m.name().ends_with("_avg"), "{}", m.name());
        }
    }

    #[test]
    fn a_metric_and_its_time_domain_counterpart_are_the_same_quantity() {
        // Paired metrics share name and unit, and a time metric that shares a
        // frequency metric's name is that metric's declared counterpart.
        for m in Metric::ALL {
            if let Some(t) = m.in_time_domain() {
                assert_eq!((t.name(), t.unit()), (m.name(), m.unit()));
            }
        }
        for t in TimeMetric::ALL {
            if let Some(m) = Metric::from_name(t.name()) {
                assert_eq!(m.in_time_domain(), Some(*t), "{}", t.name());
            }
        }
        // The averages of |H| have no time-domain meaning.
        assert_eq!(Metric::AccelAvg.in_time_domain(), None);
    }

    #[test]
    fn a_metric_is_built_from_its_measure() {
        let m = Metrics::from_measures(|measure| match measure {
            Measure::Power(roles) => roles.len() as f64,
            Measure::Rms(k) => 10.0 + k.index() as f64,
            Measure::MeanAmplitude(k) => 100.0 + k.index() as f64,
            Measure::ComfortRms => 1000.0,
        });
        assert_eq!(m.accel_wk_rms, 1000.0);
        assert_eq!(m.power_total, 3.0);
        assert_eq!(m.power_damper, 1.0);
        assert_eq!(
            m.accel_rms,
            10.0 + OutputKind::SprungAcceleration.index() as f64
        );
        assert_eq!(
            m.deflection_avg,
            100.0 + OutputKind::Deflection.index() as f64
        );
        assert_eq!(
            m.hvrs_stroke_rms,
            10.0 + OutputKind::HvrsDeformation.index() as f64
        );
    }
}
