//! The road a simulation drives: its sampling for the integrator, the
//! window a measured profile gives, and the samples of a scenario's road.

use super::{ScenarioSetup, Simulate};
use crate::study::Env;
use suspension::time::{Integrator, ProfileSpec, RoadSamples};

/// Sample spacing of the road for the adaptive integrator, s.
pub const ADAPTIVE_ROAD_SPACING: f64 = 5e-5;

/// Sampling of the road for an integrator, s: dt/2 for RK4 (every stage
/// reads a sample), [`ADAPTIVE_ROAD_SPACING`] for the adaptive one.
pub(super) fn road_spacing(integrator: Integrator) -> f64 {
    match integrator {
        Integrator::Rk4 { dt } => dt / 2.0,
        Integrator::Adaptive { .. } => ADAPTIVE_ROAD_SPACING,
    }
}

impl Simulate {
    /// The time a measured profile's window integrates at `speed_ms`
    /// (m/s): whole steps of the record after the warm-up (validated to be
    /// at least 1 s), s.
    pub(super) fn window_s(&self, speed_ms: f64, m: &suspension::time::MeasuredProfile) -> f64 {
        m.measured_s(speed_ms, self.road_spacing(), self.config.warmup_s)
            .unwrap_or(0.0)
    }

    /// Sampling of the road for the study's integrator, s.
    pub fn road_spacing(&self) -> f64 {
        road_spacing(self.config.integrator)
    }

    /// The road a run drives in a scenario: its measured profile at its
    /// road's speed, or its generated one (`--seed` over the seed).
    pub(super) fn road_of(
        &self,
        case: &ScenarioSetup,
        env: &Env,
    ) -> Result<RoadSamples, crate::error::RunError> {
        let profile = ProfileSpec {
            seed: env.seed.unwrap_or(case.profile.seed),
            ..case.profile
        };
        match &case.measured {
            Some((_, m)) => m.samples(
                profile.road.speed(),
                self.road_spacing(),
                self.config.warmup_s,
            ),
            None => RoadSamples::generate(&profile, self.road_spacing()),
        }
        .map_err(|source| crate::error::RunError::Model {
            context: "sampling the road profile".into(),
            source,
        })
    }

    /// The road profile a run uses: the study's, with `--seed` over its seed.
    pub(super) fn profile_for(&self, env: &Env) -> ProfileSpec {
        ProfileSpec {
            seed: env.seed.unwrap_or(self.profile.seed),
            ..self.profile
        }
    }
}
