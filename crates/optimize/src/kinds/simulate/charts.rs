//! The figures of a simulation: the PSDs of the first design (the paper's
//! Fig. 9), traditional car beside HVRS, when spectra are recorded.

use super::Simulate;
use super::report::{DesignRun, Psd, SimulateOutput};
use crate::plot::{Chart, Look, Mark, Series, design_note, road_note, tick_label};
use crate::study::Figure;
use crate::study::element::ElementChoice;

/// The figure's spectra: Welch's estimate averaged again over
/// twelfth-octave bands (the result keeps the raw estimate; no metric
/// is taken from a spectrum).
const PER_OCTAVE: f64 = 12.0;

/// The spectrum a figure draws.
type Pick = fn(&Psd) -> &[f64];

/// The figures: file key, title, axis label and spectrum drawn.
fn picks() -> [(&'static str, &'static str, &'static str, Pick); 3] {
    [
        (
            "accel",
            "PSD of sprung-mass acceleration, time domain",
            "PSD of sprung-mass acceleration ((m/s²)²/Hz)",
            |p| &p.accel,
        ),
        (
            "dyn_load",
            "PSD of relative dynamic tyre load Fd/G, time domain",
            "PSD of relative dynamic load Fd/G (1/Hz)",
            |p| &p.dyn_load,
        ),
        (
            "deflection",
            "PSD of suspension deflection, time domain",
            "PSD of suspension deflection (m²/Hz)",
            |p| &p.deflection,
        ),
    ]
}

impl Simulate {
    /// Why there are no figures.
    pub(super) fn no_figures_reason(&self, out: &SimulateOutput) -> String {
        if self.config.record_dt.is_none() {
            "simulate draws its PSD figures only when it records spectra (\"record\")".into()
        } else if out.first.is_empty() {
            "this run simulated no design".into()
        } else {
            "the first design run has no recorded spectra (it could not be simulated)".into()
        }
    }

    /// PSDs of the first design (the paper's Fig. 9), when recorded.
    pub(super) fn psd_charts(&self, out: &SimulateOutput) -> anyhow::Result<Vec<Figure>> {
        let Some(DesignRun::Simulated {
            spectra: Some(pair),
            ..
        }) = out.first.first()
        else {
            return Ok(Vec::new());
        };
        let (Some(t), Some(h)) = (&pair.traditional.psd, &pair.hvrs.psd) else {
            return Ok(Vec::new());
        };
        let hvrs_name = format!("HVRS, {}", self.element.label());
        let hvrs_look = match self.element {
            ElementChoice::Linear => Look::HvrsLinear,
            _ => Look::HvrsElement,
        };
        let notes = self.psd_notes(out);
        Ok(picks()
            .into_iter()
            .map(|(key, title, unit, pick)| Figure {
                file: format!("psd_{key}.svg"),
                chart: Chart {
                    title: title.into(),
                    x_label: "frequency (Hz)".into(),
                    y_label: unit.into(),
                    x_log: true,
                    y_log: true,
                    series: vec![
                        Series::new(
                            Look::Traditional,
                            Mark::Solid(4),
                            "traditional",
                            curve(t, pick),
                        ),
                        Series::line(hvrs_look, &hvrs_name, curve(h, pick)),
                    ],
                    notes: notes.clone(),
                    ..Chart::default()
                },
            })
            .collect())
    }

    /// The figures' notes: the first design, the road, how the spectra are
    /// estimated and drawn.
    fn psd_notes(&self, out: &SimulateOutput) -> Vec<String> {
        vec![
            // Rows run design by design within each case: row i is design
            // i mod n of case i div n.
            design_note(
                "first design",
                &self.designs[out.start % self.designs.len().max(1)],
            ),
            match &self.measured {
                None => format!(
                    "{}, {} s periodic profile (Welch PSD)",
                    road_note(self.model.road()),
                    tick_label(self.profile.duration_s)
                ),
                Some((file, m)) => format!(
                    "measured profile {file} ({} m) at {} km/h (Welch PSD)",
                    tick_label(m.length()),
                    tick_label(self.model.road().speed() * 3.6)
                ),
            },
            format!(
                "Welch PSD: {} s Hann segments, 50 % overlap; drawn averaged over 1/{} octave bands \
                 (bins kept as they are where a band holds one); the result holds the raw estimate.",
                tick_label(self.config.welch_segment_s),
                PER_OCTAVE
            ),
            "Both curves are the time-domain simulation, not the frequency-domain model.".into(),
        ]
    }
}

/// A spectrum as drawn: 0.1–100 Hz, averaged over bands of 1/[`PER_OCTAVE`]
/// octave.
fn curve(p: &Psd, pick: Pick) -> Vec<(f64, f64)> {
    let (f, v): (Vec<f64>, Vec<f64>) = p
        .frequency_hz
        .iter()
        .copied()
        .zip(pick(p).iter().copied())
        .filter(|(f, _)| *f >= 0.1 && *f <= 100.0)
        .unzip();
    crate::plot::band_average(&f, &v, PER_OCTAVE)
}
