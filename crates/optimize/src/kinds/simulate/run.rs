//! A run: every design simulated in every scenario of the shard's range,
//! a chunk of designs at a time across the workers, rows written in study
//! order as they come.

use super::report::{DesignRun, SimulateHead, SimulateOutput, SpectraPair, recorded};
use super::summary::SUMMARY_ROWS;
use super::{ScenarioSetup, Simulate};
use crate::output::row_text;
use crate::study::element::time_models;
use crate::study::{Ctx, Env, StudyKind};
use anyhow::Context;
use rayon::prelude::*;
use suspension::time::{RoadSamples, Simulation, TimeModel, simulate_many};
use suspension::{Design, ModelError};

/// A row made by a worker: its JSON text, its CSV line (with `--format
/// csv`) and the run; `None` for a batch begun after an interrupt.
type Done = Option<(String, Option<String>, DesignRun)>;

/// What the rows written so far leave for the summary and the figures.
#[derive(Default)]
struct Written {
    /// The first rows (the first one with its spectra).
    first: Vec<DesignRun>,
    /// Rows written.
    written: usize,
    /// Rows whose energy balance does not close, and the first few of
    /// those warnings with their row.
    energy_warnings: (usize, Vec<(usize, String)>),
}

impl Written {
    /// Writes one row (and its CSV line); `start` is the study's index of
    /// the range's first row.
    fn write(
        &mut self,
        env: &Env,
        start: usize,
        (text, csv, r): (String, Option<String>, DesignRun),
    ) -> anyhow::Result<()> {
        env.doc.row_raw(&text)?;
        if let Some(line) = csv {
            env.doc.csv(&line)?;
        }
        if let DesignRun::Simulated { warnings, .. } = &r
            && !warnings.is_empty()
        {
            self.energy_warnings.0 += 1;
            if self.energy_warnings.1.len() < 5 {
                let row = start + self.written;
                self.energy_warnings
                    .1
                    .extend(warnings.iter().map(|w| (row, w.clone())));
            }
        }
        if self.first.len() < SUMMARY_ROWS {
            // The figures need the first design's spectra only.
            self.first.push(if self.first.is_empty() {
                r
            } else {
                r.without_spectra()
            });
        }
        self.written += 1;
        Ok(())
    }
}

impl Simulate {
    /// The run: the models checked against the integrator, the rows
    /// written under `"results"` (and the CSV beside them), the result's
    /// fields after them.
    pub(super) fn run_rows(&self, env: &Env) -> anyhow::Result<SimulateOutput> {
        let profile = self.profile_for(env);
        let n = self.designs.len();
        let range = env.range(self.work_len());
        // One scenario's road at a time (rows go scenario by scenario).
        let first_case = (range.start / n.max(1)).min(self.cases.len() - 1);
        let probe = self.road_of(&self.cases[first_case], env)?;
        // Validation errors here are the study's (exit 2), found before any
        // work: every scenario's models against the integrator.
        self.check(&probe, &Ctx::new(env.path))?;
        let obs = env.observer;
        obs.stage("simulate", range.len());
        env.doc.fields(&SimulateHead {
            units: crate::report::time_units(),
        })?;
        env.doc.begin_rows("results")?;
        // With --format csv, a table beside it, row for row (every shard
        // writes the header, so shards' tables merge).
        if env.csv {
            env.doc.csv(&self.csv_header())?;
        }
        let rows = self.write_rows(env, range.clone(), (first_case, probe))?;
        env.doc.end_rows()?;
        obs.finish();
        Ok(SimulateOutput {
            scenarios: self.scenario_reports(env),
            conventions: self.conventions(&profile),
            evaluations: 2 * rows.written,
            first: rows.first,
            start: range.start,
            written: (rows.written, range.len()),
            energy_warnings: rows.energy_warnings,
        })
    }

    /// Simulates and writes the rows of `range` until its end or an
    /// interrupt, starting on the road `road` of its first scenario.
    fn write_rows(
        &self,
        env: &Env,
        range: std::ops::Range<usize>,
        road: (usize, RoadSamples),
    ) -> anyhow::Result<Written> {
        let n = self.designs.len();
        let mut road = Some(road);
        // A few designs per worker at a time (each is a long simulation),
        // written in study order; memory holds one chunk's rows.
        let chunk_len = 4 * rayon::current_num_threads();
        let mut out = Written::default();
        let mut start = range.start;
        while start < range.end {
            // A chunk stays within one scenario.
            let c = start / n;
            let end = (start + chunk_len).min(range.end).min((c + 1) * n);
            if road.as_ref().is_none_or(|(k, _)| *k != c) {
                // The old road goes before the new one is sampled.
                drop(road.take());
                road = Some((c, self.road_of(&self.cases[c], env)?));
            }
            let (case, samples) = (&self.cases[c], &road.as_ref().map(|r| &r.1));
            let Some(samples) = samples else { break };
            let chunk: Vec<Design> = (start..end).map(|i| self.designs[i % n]).collect();
            start = end;
            let rows = self.simulate_chunk(env, case, &chunk, samples)?;
            // The rows before the first one skipped: the result ends there.
            for row in rows.into_iter().flatten() {
                let Some(row) = row else {
                    return Ok(out);
                };
                out.write(env, range.start, row)?;
            }
        }
        Ok(out)
    }

    /// The rows of `chunk` in one scenario: batches of designs per worker,
    /// each in SIMD lanes where linear, each row's text made there.
    fn simulate_chunk(
        &self,
        env: &Env,
        case: &ScenarioSetup,
        chunk: &[Design],
        samples: &RoadSamples,
    ) -> anyhow::Result<Vec<Vec<Done>>> {
        let (obs, csv) = (env.observer, env.csv);
        chunk
            .par_chunks(suspension::time::batch_lanes())
            .map(|batch| {
                if obs.interrupted() {
                    return Ok(vec![None]);
                }
                let runs = self.many(case, batch, samples);
                obs.advance(batch.len());
                runs.into_iter()
                    .map(|r| {
                        let csv = csv.then(|| self.csv_row(&r));
                        row_text(&r).map(|t| Some((t, csv, r)))
                    })
                    .collect::<std::io::Result<Vec<Done>>>()
            })
            .collect::<std::io::Result<_>>()
            .context("writing a design's simulation")
    }

    /// Both simulations of each of `designs` on the road of a scenario, with
    /// the numbers [`simulate`](suspension::time::simulate) gives one at a
    /// time, bitwise: linear models under RK4 run one design per SIMD lane
    /// ([`suspension::time::simulate_many`]).
    fn many(&self, case: &ScenarioSetup, designs: &[Design], road: &RoadSamples) -> Vec<DesignRun> {
        let models: Vec<Result<(TimeModel, TimeModel), ModelError>> = designs
            .iter()
            .map(|d| time_models(&case.model, case.element, self.endstop, d))
            .collect();
        let ok: Vec<&(TimeModel, TimeModel)> = models.iter().flatten().collect();
        let hvrs = simulate_many(
            &ok.iter().map(|p| &p.1).collect::<Vec<_>>(),
            road,
            &self.config,
        );
        let traditional = simulate_many(
            &ok.iter().map(|p| &p.0).collect::<Vec<_>>(),
            road,
            &self.config,
        );
        let mut done = traditional.into_iter().zip(hvrs);
        designs
            .iter()
            .zip(models)
            .map(|(&design, m)| {
                // The models' error, else the traditional car's, else the
                // HVRS's.
                let r = m.and_then(|_| {
                    let (t, h) = done.next().ok_or(ModelError::InvalidNetwork {
                        reason: "a simulation went missing".into(),
                    })?;
                    Ok((t?, h?))
                });
                self.design_run(case, design, r)
            })
            .collect()
    }

    /// A design's row from its two simulations, or from why they failed.
    fn design_run(
        &self,
        case: &ScenarioSetup,
        design: Design,
        run: Result<(Simulation, Simulation), ModelError>,
    ) -> DesignRun {
        let scenario = case.name.clone();
        match run {
            Ok((t, h)) => DesignRun::Simulated {
                warnings: crate::verify::energy_warnings(&t.metrics, &h.metrics),
                scenario,
                design,
                traditional: t.metrics,
                hvrs: h.metrics,
                spectra: t.spectra.is_some().then(|| SpectraPair {
                    traditional: recorded(t, self.export_series),
                    hvrs: recorded(h, self.export_series),
                }),
            },
            Err(e) => DesignRun::Infeasible {
                scenario,
                design,
                infeasible: e.to_string(),
            },
        }
    }
}
