//! The one set of named metrics used everywhere (JSON, CSV, studies, docs).

macro_rules! define_metrics {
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
    power_total => PowerTotal, "W";
    /// Mean power dissipated by the shock absorber cs.
    power_damper => PowerDamper, "W";
    /// Mean power dissipated by the tyre damping cu.
    power_tyre => PowerTyre, "W";
    /// Mean power dissipated by the HVRS damper ch (zero without HVRS).
    power_hvrs => PowerHvrs, "W";
    /// RMS sprung-mass acceleration.
    accel_rms => AccelRms, "m/s^2";
    /// RMS relative dynamic tyre load Fd/G.
    dyn_load_rms => DynLoadRms, "1";
    /// RMS suspension dynamic deflection zs - zu.
    deflection_rms => DeflectionRms, "m";
    /// Arithmetic mean of |zs''/zr'| on the grid (the paper's Table 3 "average amplitude").
    accel_avg => AccelAvg, "1/s";
    /// Arithmetic mean of |(Fd/G)/zr'| on the grid.
    dyn_load_avg => DynLoadAvg, "s/m";
    /// Arithmetic mean of |sd/zr'| on the grid.
    deflection_avg => DeflectionAvg, "s";
    /// RMS HVRS stroke zh - zu (zero without HVRS).
    hvrs_stroke_rms => HvrsStrokeRms, "m";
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
}

impl Metric {
    /// Whether this is one of the paper's average amplitudes (`*_avg`): a
    /// mean of |H| on the grid, which costs a square root per frequency and
    /// has no meaning over an infinite band or in the time domain.
    pub fn is_average(self) -> bool {
        matches!(
            self,
            Metric::AccelAvg | Metric::DynLoadAvg | Metric::DeflectionAvg
        )
    }
}

impl Metrics {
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
}
