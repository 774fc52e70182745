//! One design in the frequency domain: both configurations, every metric,
//! the blend. The fast path and the readable reference give the same numbers.

use super::blend::{Blend, Peak, blend_magnitudes, reference_peak};
use super::compiled::{self, QuarterCar};
use super::fast::{BandSums, Needs, PairSums, Traditional, pair_sums_with};
use super::grid::FrequencyGrid;
use super::spectral::{DamperCoefficients, Magnitudes, assemble, metrics};
use super::transfer::TransferSet;
use crate::design::Design;
use crate::error::{ModelError, Result, non_negative, positive};
use crate::metrics::{Measure, Metric, Metrics};
use crate::network::{Network, OutputKind};
use crate::road::Road;
use crate::vehicle::Vehicle;

/// Metrics of one design: the traditional suspension at the same ξ, the HVRS
/// under the model's blend, and the unblended (physical, linear) HVRS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairMetrics {
    /// Traditional 2-DOF suspension with cs = 2ξ√(ks·ms).
    pub traditional: Metrics,
    /// HVRS under the model's blend (equal to `hvrs_linear` with [`Blend::None`]).
    pub hvrs: Metrics,
    /// The linear HVRS 3-DOF model, no blend.
    pub hvrs_linear: Metrics,
}

/// A frequency-domain model: vehicle, road, grid and blend, with the blend's
/// reference peak M computed once.
///
/// A design's ratios become hardware (cs, kh, ch, mh) on the model's
/// *design vehicle*, the vehicle itself unless the model is a scenario of
/// another ([`FrequencyModel::scenario`]): a laden car keeps the springs,
/// dampers and mass designed for the nominal one.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyModel {
    vehicle: Vehicle,
    design_vehicle: Vehicle,
    road: Road,
    grid: FrequencyGrid,
    /// The grid with the road spectrum's shape in its weights (the grid
    /// itself for a white spectrum).
    band: FrequencyGrid,
    blend: Blend,
    peak: Option<Peak>,
    /// The two configurations compiled for `vehicle`.
    car: QuarterCar,
}

impl FrequencyModel {
    /// Builds the model; with a blend, finds M (the first peak of the
    /// traditional deflection response at ξ = 0.25) once.
    pub fn new(vehicle: Vehicle, road: Road, grid: FrequencyGrid, blend: Blend) -> Result<Self> {
        let peak = match blend {
            Blend::None => None,
            reading => Some(reference_peak(&vehicle, reading)?),
        };
        let band = shaped(&grid, &road);
        Ok(Self {
            vehicle,
            design_vehicle: vehicle,
            road,
            grid,
            band,
            blend,
            peak,
            car: QuarterCar::new(&vehicle),
        })
    }

    /// The same designs in another scenario: `vehicle` driven on `road`, with
    /// the hardware still designed on this model's design vehicle and the
    /// blend's M of this model (the structure's threshold, hardware too).
    pub fn scenario(&self, vehicle: Vehicle, road: Road) -> Self {
        Self {
            vehicle,
            band: shaped(&self.grid, &road),
            road,
            car: QuarterCar::new(&vehicle),
            ..self.clone()
        }
    }

    /// The paper's model: Table 1 vehicle, class D at 60 km/h, 0.1–100 Hz grid,
    /// velocity reading of P(H).
    pub fn paper() -> Result<Self> {
        Self::new(
            Vehicle::paper(),
            Road::paper(),
            FrequencyGrid::paper(),
            Blend::Velocity,
        )
    }

    /// The same model with another road (the blend's M does not depend on it).
    pub fn with_road(&self, road: Road) -> Self {
        Self {
            band: shaped(&self.grid, &road),
            road,
            ..self.clone()
        }
    }

    /// The vehicle driven.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }
    /// The vehicle on which designs become hardware.
    pub fn design_vehicle(&self) -> &Vehicle {
        &self.design_vehicle
    }
    /// The road.
    pub fn road(&self) -> &Road {
        &self.road
    }
    /// The grid.
    pub fn grid(&self) -> &FrequencyGrid {
        &self.grid
    }
    /// The blend.
    pub fn blend(&self) -> Blend {
        self.blend
    }
    /// The blend's reference peak M (None without blend).
    pub fn peak(&self) -> Option<Peak> {
        self.peak
    }

    /// Mh = u_h·M, the blend's amplitude limit (0 without blend).
    pub fn mh(&self, design: &Design) -> f64 {
        self.peak.map_or(0.0, |p| design.u_h() * p.amplitude)
    }

    /// The traditional and the HVRS networks of a design: its hardware (on
    /// the design vehicle) on the vehicle driven.
    pub fn networks(&self, design: &Design) -> Result<(Network, Network)> {
        let e = design.physical(&self.design_vehicle);
        Ok((
            Network::traditional(&self.vehicle, e.cs)?,
            Network::hvrs(&self.vehicle, &e)?,
        ))
    }

    /// Every metric of a design by the compiled path ([`super::compiled`]).
    pub fn evaluate(&self, design: &Design) -> Result<PairMetrics> {
        self.evaluate_with(design, Needs::ALL)
    }

    /// The metrics of a design that `needs` asks for: without
    /// [`Needs::means`] the average amplitudes are NaN, without
    /// [`Needs::blend`] the blended metrics equal the unblended ones, without
    /// [`Needs::traditional`] the traditional car's metrics are NaN (the mean
    /// squares, RMS values and powers of the HVRS are always computed).
    ///
    /// By the compiled closed forms of the two configurations, set up on the
    /// stack: no heap allocation (`crates/suspension/tests/no_alloc.rs`),
    /// except where a design's values overflow the kernel's paired division
    /// and the generic path ([`FrequencyModel::evaluate_with_sets`]) decides.
    pub fn evaluate_with(&self, design: &Design, needs: Needs) -> Result<PairMetrics> {
        let e = design.physical(&self.design_vehicle);
        // The checks (and errors) of Network::traditional and Network::hvrs.
        positive("cs", e.cs)?;
        positive("kh", e.kh)?;
        non_negative("ch", e.ch)?;
        positive("mh", e.mh)?;
        let (ct, chv) = self.car.setup(&e);
        let sums = compiled::pair_sums(&ct, &chv, &self.band, self.blend, self.mh(design), needs);
        let c = DamperCoefficients {
            cs: e.cs,
            ch: e.ch,
            cu: self.vehicle.cu(),
        };
        let traditional = DamperCoefficients { ch: 0.0, ..c };
        match self.metrics_of(&sums, traditional, c, needs) {
            Ok(p) => Ok(p),
            // Extreme designs (D beyond the range where the paired division
            // 1/(Dₐ·D_b) is finite): the generic path decides.
            Err(_) => self.evaluate_with_sets(design, needs),
        }
    }

    /// [`FrequencyModel::evaluate_with`] by the generic path: the networks'
    /// [`TransferSet`]s and the moments kernel of [`super::fast`] (the
    /// compiled path's oracle, and the previous search path).
    pub fn evaluate_with_sets(&self, design: &Design, needs: Needs) -> Result<PairMetrics> {
        let (trad, hvrs) = self.networks(design)?;
        let th = TransferSet::new(&hvrs);
        let traditional = if needs.traditional {
            Traditional::Set(&TransferSet::new(&trad))
        } else {
            Traditional::Network(&trad)
        };
        let sums = pair_sums_with(
            traditional,
            &th,
            &self.band,
            self.blend,
            self.mh(design),
            needs,
        );
        let (ct, ch) = (DamperCoefficients::of(&trad), DamperCoefficients::of(&hvrs));
        self.metrics_of(&sums, ct, ch, needs)
    }

    /// The metrics of a pair's band sums, with what `needs` left out NaN.
    fn metrics_of(
        &self,
        sums: &PairSums,
        ct: DamperCoefficients,
        ch: DamperCoefficients,
        needs: Needs,
    ) -> Result<PairMetrics> {
        let gv = self.road.velocity_psd();
        let p = PairMetrics {
            traditional: from_sums(&sums.traditional, ct, gv),
            hvrs: from_sums(&sums.blended, ch, gv),
            hvrs_linear: from_sums(&sums.hvrs, ch, gv),
        };
        let no_means = |mut m: Metrics| {
            m.accel_avg = f64::NAN;
            m.dyn_load_avg = f64::NAN;
            m.deflection_avg = f64::NAN;
            m
        };
        let p = if needs.means {
            p
        } else {
            PairMetrics {
                traditional: no_means(p.traditional),
                hvrs: no_means(p.hvrs),
                hvrs_linear: no_means(p.hvrs_linear),
            }
        };
        finite_where(p, needs)
    }

    /// Every metric of a design by complex solves per frequency (readable, slow).
    pub fn evaluate_reference(&self, design: &Design) -> Result<PairMetrics> {
        let (trad, hvrs) = self.networks(design)?;
        let (mt, mh) = self.magnitudes(&trad, &hvrs, design)?;
        let gv = self.road.velocity_psd();
        let (ct, ch) = (DamperCoefficients::of(&trad), DamperCoefficients::of(&hvrs));
        finite(PairMetrics {
            traditional: metrics(&mt, ct, &self.band, gv),
            hvrs: metrics(&mh.1, ch, &self.band, gv),
            hvrs_linear: metrics(&mh.0, ch, &self.band, gv),
        })
    }

    /// |H| on the grid of the traditional suspension, and of the HVRS unblended
    /// and blended, by the reference path (for plots and checks).
    pub fn magnitudes(
        &self,
        trad: &Network,
        hvrs: &Network,
        design: &Design,
    ) -> Result<(Magnitudes, (Magnitudes, Magnitudes))> {
        let mt = Magnitudes::reference(trad, &self.grid)?;
        let mh = Magnitudes::reference(hvrs, &self.grid)?;
        let blended = blend_magnitudes(&mh, &mt, &self.grid, self.blend, self.mh(design));
        Ok((mt, (mh, blended)))
    }
}

/// The grid whose weights carry the road's spectrum shape: Gv(f) = Gv·shape(f).
fn shaped(grid: &FrequencyGrid, road: &Road) -> FrequencyGrid {
    if road.is_white() {
        grid.clone()
    } else {
        grid.shaped(|f| road.velocity_shape(f))
    }
}

fn from_sums(s: &BandSums, c: DamperCoefficients, gv: f64) -> Metrics {
    // The kernels accumulate averages for the first outputs only
    // (acceleration, load, deflection): a metric asking for another's is NaN,
    // refused as not finite, never a silent zero.
    let mean = |k: OutputKind| s.means.get(k.index()).copied().unwrap_or(f64::NAN);
    assemble(|k| gv * s.squares[k], mean, gv * s.comfort, c)
}

/// As [`finite`], for what `needs` computed only (the average amplitudes
/// and the traditional car may be left out, as NaN).
fn finite_where(p: PairMetrics, needs: Needs) -> Result<PairMetrics> {
    let models = [
        ("traditional", &p.traditional, needs.traditional),
        ("hvrs", &p.hvrs, true),
        ("hvrs_linear", &p.hvrs_linear, true),
    ];
    for (name, m, computed) in models {
        if !computed {
            continue;
        }
        if let Some(metric) = Metric::ALL
            .iter()
            .filter(|k| needs.means || !k.is_average())
            .filter(|k| needs.comfort || k.measure() != Measure::ComfortRms)
            .find(|k| !k.get(m).is_finite())
        {
            return Err(ModelError::NotFinite {
                configuration: name,
                metric: metric.name(),
            });
        }
    }
    Ok(p)
}

fn finite(p: PairMetrics) -> Result<PairMetrics> {
    for (name, m) in [
        ("traditional", &p.traditional),
        ("hvrs", &p.hvrs),
        ("hvrs_linear", &p.hvrs_linear),
    ] {
        if let Some(metric) = m.first_non_finite() {
            return Err(ModelError::NotFinite {
                configuration: name,
                metric: metric.name(),
            });
        }
    }
    Ok(p)
}
