//! The sweep's run: the sample drawn a chunk at a time, each chunk
//! evaluated in parallel and its designs written in sample order (JSON
//! rows and CSV lines) while the next is computed.

use super::figure::Drawn;
use super::report::{SweepOutput, SweepPoint, SweepScenario};
use super::tally::Tally;
use super::{CHUNK, Sweep, SweepMethod};
use crate::kinds::search::{
    CsvColumns, CsvPoint, csv_append, csv_header, csv_row, scenario_csv_cells, scenario_csv_header,
};
use crate::output::row_text;
use crate::study::Env;
use crate::verdict::Verdict;
use anyhow::Context;
use pareto_search::{Space, sample};
use rayon::prelude::*;

/// One design as written: its JSON row, its CSV line, and whether it is
/// feasible.
type Written = (String, String, bool);

/// Runs the sweep's piece `env.range` of the sample.
pub(super) fn run(study: &Sweep, env: &Env) -> anyhow::Result<SweepOutput> {
    let seed = env.seed.unwrap_or(study.seed);
    // What the reported metrics and the constraints need, nothing more.
    let mut problem = study.space.problem.clone();
    let asked = study.metrics.needs();
    problem.needs.means |= asked.means;
    problem.needs.comfort |= asked.comfort;
    let space = Space::new(&problem);
    // The sample is drawn a chunk at a time: memory does not grow with it.
    let points = |r: std::ops::Range<usize>| match study.method {
        SweepMethod::Sobol(_) => sample::sobol_range(r, space.dim(), seed),
        SweepMethod::Grid(k) => sample::grid_range(r, k, space.dim()),
    };
    let range = env.range(study.len());
    env.doc.fields(&study.metrics.reported())?;
    env.doc.begin_rows("designs")?;
    // With scenarios the metric columns hold the worst over them.
    let cols = columns(study);
    let header = csv_header(cols, false);
    env.doc.csv(&csv_append(
        &header,
        &scenario_csv_header(&study.space, false),
        &[],
    ))?;
    env.observer.stage("sweep", range.len());
    let (mut written, mut feasible, mut failed, mut run) = (0, 0, 0, 0);
    let mut tally = Tally::new(&study.metrics);
    let grid = match study.method {
        SweepMethod::Grid(k) => Some(k),
        SweepMethod::Sobol(_) => None,
    };
    let mut drawn = Drawn::new(&study.metrics, range.len(), grid);
    crate::output::pipeline::in_order(
        range.clone(),
        CHUNK,
        |r| {
            if env.observer.interrupted() {
                return Ok(None);
            }
            let chunk = points(r);
            let (points, refused) = space.evaluate_many(&chunk, env.observer);
            if env.observer.interrupted() {
                // A chunk cut short is not written: the result ends at
                // a chunk's end, in sample order.
                return Ok(None);
            }
            let rows = points
                .par_iter()
                .map(|q| design_row(study, q))
                .collect::<std::io::Result<Vec<_>>>()
                .context("writing a design of the sweep")?;
            anyhow::Ok(Some((rows, points, refused, chunk.len())))
        },
        |(rows, points, refused, len)| {
            for ((json, csv, ok), q) in rows.iter().zip(&points) {
                env.doc.row_raw(json)?;
                env.doc.csv(csv)?;
                feasible += usize::from(*ok);
                tally.add(&study.metrics, q);
                drawn.add(q);
            }
            written += rows.len();
            failed += refused.count;
            run += len;
            Ok(())
        },
    )?;
    env.doc.end_rows()?;
    env.observer.finish();
    Ok(SweepOutput {
        evaluations: written + failed,
        failed_evaluations: failed,
        constraints: study.space.constraints.clone(),
        scenarios: study.space.scenario_reports(),
        seed,
        conventions: study.space.conventions(),
        written,
        feasible,
        run: (run, range.len()),
        tally,
        drawn,
    })
}

/// The CSV's metric columns: the reported metrics (with scenarios, the
/// worst over them).
fn columns(study: &Sweep) -> CsvColumns<'_> {
    CsvColumns {
        set: &study.metrics,
        objectives: &[],
        worst: !study.space.scenarios.is_empty(),
    }
}

/// One evaluated design as written: its verdict in each model (and in
/// each scenario), its JSON row and its CSV line.
fn design_row(study: &Sweep, q: &crate::problem::Point) -> std::io::Result<Written> {
    let (v, each) = if study.space.scenarios.is_empty() {
        (
            Verdict::of(&study.space.problem, &q.payload, None),
            Vec::new(),
        )
    } else {
        Verdict::over_scenarios(&study.space.problem, &q.payload, &[])
    };
    let scenarios = study
        .space
        .problem
        .scenarios
        .iter()
        .zip(&q.payload.scenarios)
        .zip(&each)
        .map(|((c, m), v)| SweepScenario {
            name: &c.name,
            feasible_model: v.model.feasible,
            feasible_linear: v.linear.feasible,
            metrics: study.metrics.of(&m.metrics),
            linear: m.linear.as_ref().map(|l| study.metrics.of(l)),
        })
        .collect();
    let row = SweepPoint {
        design: &q.payload.design,
        feasible: q.feasible(),
        feasible_model: v.model.feasible,
        feasible_linear: v.linear.feasible,
        metrics: study.metrics.of(&q.payload.metrics),
        linear: q.payload.linear.as_ref().map(|l| study.metrics.of(l)),
        scenarios,
    };
    let mut line = csv_row(&CsvPoint::of(q), &v, columns(study), None);
    if !each.is_empty() {
        line.pop();
        line.push_str(&scenario_csv_cells(
            &study.space,
            q.payload.scenarios.iter().map(|m| &m.metrics),
            &each,
            false,
        ));
        line.push('\n');
    }
    Ok((row_text(&row)?, line, q.feasible()))
}
