//! A design's responses as its figures draw them, computed by the kind
//! (the figures only draw them): the magnitudes of the traditional car, the
//! linear HVRS and the blended HVRS on a log-spaced drawing grid across the
//! study's band (the paper's Figs. 2, 4, 5), and the power per damper of
//! each model at every speed on the study's road class (Fig. 6).

use suspension::frequency::Magnitudes;
use suspension::frequency::blend::blend_magnitudes;
use suspension::{Blend, Design, FrequencyGrid, FrequencyModel, PairMetrics, Road};

/// Frequencies the response curves are drawn at: log-spaced across the
/// study's band, so a log axis shows a smooth curve (the metrics keep the
/// study's own grid).
pub const DRAWING_POINTS: usize = 600;

/// The speeds (km/h) the power per damper is drawn at: 10 to 120.
pub fn speeds_kmh() -> Vec<f64> {
    (1..=12).map(|i| 10.0 * i as f64).collect()
}

/// One design's responses under a model.
#[derive(Debug, Clone)]
pub struct Responses {
    /// The design.
    pub design: Design,
    /// The model's blend.
    pub blend: Blend,
    /// The model's road.
    pub road: Road,
    /// The study's band (Hz) and the number of points of its grid.
    pub band: (f64, f64),
    /// Points of the study's grid (which the metrics use).
    pub grid_points: usize,
    /// The drawing grid's frequencies (Hz): [`DRAWING_POINTS`] log-spaced
    /// across the band.
    pub hz: Vec<f64>,
    /// |H| per unit road velocity of the traditional car on the drawing grid.
    pub traditional: Magnitudes,
    /// The same of the HVRS, linear and unblended.
    pub hvrs_linear: Magnitudes,
    /// The same of the HVRS under the model's blend (with the study's own
    /// M), if the model blends.
    pub hvrs_blend: Option<Magnitudes>,
    /// The three models' metrics at each of [`speeds_kmh`] (km/h) on the
    /// model's road class and class value.
    pub by_speed: Vec<(f64, PairMetrics)>,
}

impl Responses {
    /// The responses of `design` under `model`.
    pub fn of(model: &FrequencyModel, design: &Design) -> suspension::Result<Self> {
        let (trad, hvrs) = model.networks(design)?;
        let band = model.grid().band();
        let drawing = FrequencyGrid::logarithmic(band.0, band.1, DRAWING_POINTS)?;
        let traditional = Magnitudes::reference(&trad, &drawing)?;
        let hvrs_linear = Magnitudes::reference(&hvrs, &drawing)?;
        let hvrs_blend = (model.blend() != Blend::None).then(|| {
            blend_magnitudes(
                &hvrs_linear,
                &traditional,
                &drawing,
                model.blend(),
                model.mh(design),
            )
        });
        let road = *model.road();
        let by_speed = speeds_kmh()
            .into_iter()
            .map(|kmh| {
                let at = Road::from_kmh(road.class(), kmh)?.with_class_value(road.class_value());
                Ok((kmh, model.with_road(at).evaluate(design)?))
            })
            .collect::<suspension::Result<_>>()?;
        Ok(Self {
            design: *design,
            blend: model.blend(),
            road,
            band,
            grid_points: model.grid().len(),
            hz: drawing.hz().to_vec(),
            traditional,
            hvrs_linear,
            hvrs_blend,
            by_speed,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use suspension::OutputKind;

    #[test]
    fn the_drawing_grid_is_log_spaced_across_the_studys_band() {
        let model = FrequencyModel::paper().unwrap();
        let r = Responses::of(&model, &Design::paper()).unwrap();
        assert_eq!(r.hz.len(), DRAWING_POINTS);
        let (lo, hi) = model.grid().band();
        assert!(
            (r.hz[0] / lo - 1.0).abs() < 1e-12
                && (r.hz[DRAWING_POINTS - 1] / hi - 1.0).abs() < 1e-12
        );
        // A constant ratio from one frequency to the next.
        let ratio = r.hz[1] / r.hz[0];
        assert!(
            r.hz.windows(2)
                .all(|w| (w[1] / w[0] / ratio - 1.0).abs() < 1e-9)
        );
        // Every curve on that grid; the blend only where the model blends.
        let k = OutputKind::SprungAcceleration;
        for m in [&r.traditional, &r.hvrs_linear] {
            assert_eq!(m.get(k).map(<[f64]>::len), Some(DRAWING_POINTS));
        }
        assert!(r.hvrs_blend.is_some());
        assert_eq!(r.grid_points, model.grid().len());
        let linear = FrequencyModel::new(
            *model.vehicle(),
            *model.road(),
            model.grid().clone(),
            Blend::None,
        )
        .unwrap();
        assert!(
            Responses::of(&linear, &Design::paper())
                .unwrap()
                .hvrs_blend
                .is_none()
        );
    }

    #[test]
    fn power_is_taken_at_every_speed_on_the_studys_road_class() {
        let model = FrequencyModel::paper().unwrap();
        let r = Responses::of(&model, &Design::paper()).unwrap();
        let speeds: Vec<f64> = r.by_speed.iter().map(|(v, _)| *v).collect();
        assert_eq!(speeds, speeds_kmh());
        assert_eq!((speeds[0], speeds[11]), (10.0, 120.0));
        // The paper's road is white in velocity: power grows in proportion
        // to speed, and at 60 km/h it is the study's own.
        let p = |i: usize| r.by_speed[i].1.traditional.power_total;
        assert!((p(11) / p(0) / 12.0 - 1.0).abs() < 1e-9);
        let at60 = model.evaluate(&Design::paper()).unwrap();
        assert_eq!(r.by_speed[5].1, at60);
    }
}
