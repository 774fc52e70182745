//! The run: the search (a whole front, or a shard's piece of the sample),
//! the time-domain verification of its points, and the result built from
//! both.

use super::Pareto;
use super::report::{
    FrontPoint, Hypervolume, ParetoOutput, PerPoint, SpacingReport, Stopped, Verification,
};
use crate::kinds::search::{Named, judge, refused_warning};
use crate::problem::Point;
use crate::study::Env;
use crate::verdict::{Verdict, Verdicts};
use crate::verify::{TimeDomainCheck, VerifySpec};
use pareto_search::pareto::{self, RefinementCounts};
use pareto_search::{Observer, Reason};
use rayon::prelude::*;
use suspension::FrequencyModel;
use suspension::time::RoadSamples;

/// Each front point's time-domain checks, one per model (none: not
/// simulated).
type Checks = Vec<Vec<Option<TimeDomainCheck>>>;

/// What a search hands to its report: a whole run's front, or a shard's
/// piece of the sample.
struct Searched {
    front: Vec<Point>,
    sampled_front: usize,
    refinement: RefinementCounts,
    spacing: SpacingReport,
    evaluations: usize,
    refused: pareto_search::Refused,
    warnings: Vec<String>,
    termination: Reason,
    /// Why the front is empty, when it is.
    reason: Option<String>,
}

impl Searched {
    fn of_run(run: pareto::Run<crate::problem::Evaluated>) -> Self {
        let stopped = run.spacing.stopped;
        Self {
            reason: (run.front.is_empty()
                && matches!(stopped, Reason::NothingEvaluated | Reason::NoFeasiblePoint))
            .then(|| stopped.text().to_string()),
            front: run.front,
            sampled_front: run.sampled_front,
            refinement: run.refinement,
            spacing: SpacingReport {
                target: run.spacing.target,
                achieved: run.spacing.achieved,
                points_target: run.spacing.points_target,
                discontinuities: run.spacing.discontinuities,
                stopped: Stopped::Refinement(stopped),
            },
            evaluations: run.evaluations,
            refused: run.refused,
            warnings: run.warnings,
            termination: run.termination,
        }
    }
}

/// The words every explored piece and every merged front carries.
pub const EXPLORATION_ONLY: &str = "exploration only: the feasible samples no other sample dominates, \
     not refined by subproblems and not verified in the time domain";

impl Pareto {
    /// A shard's run: its piece of the exploration sample, as a front.
    fn explore_piece(
        &self,
        settings: &pareto::Settings,
        shard: crate::shard::Shard,
        obs: &dyn Observer,
    ) -> Result<Searched, pareto::Error> {
        let range = shard.range(settings.samples);
        let e = pareto::explore(&self.space.problem, settings, range.clone(), obs)?;
        Ok(Searched {
            sampled_front: e.front.len(),
            reason: e
                .front
                .is_empty()
                .then(|| "no feasible design in this piece of the sample".to_string()),
            front: e.front,
            refinement: Default::default(),
            spacing: SpacingReport {
                target: settings.spacing_target(self.space.problem.objectives.len()),
                achieved: f64::NAN,
                points_target: settings.points,
                discontinuities: Vec::new(),
                stopped: Stopped::ExplorationOnly,
            },
            evaluations: e.evaluations,
            refused: e.refused,
            warnings: vec![format!(
                "{EXPLORATION_ONLY}; samples {}..{} of {} (shard {shard}): `optimize merge` joins \
                 the shards' fronts into the whole sample's",
                range.start, range.end, settings.samples
            )],
            termination: e.termination,
        })
    }
}

/// The warning of an interrupted run: a front cut short (when the search
/// was), and how many of its points were not simulated (`checks`: each
/// point's simulations, one per model; `verify`: verification was asked).
fn interrupted_warning(
    searched: bool,
    verify: bool,
    checks: &[Vec<Option<TimeDomainCheck>>],
) -> String {
    let mut s = String::from("interrupted: ");
    if searched {
        s.push_str("the search stopped before the front's spacing target");
    } else {
        s.push_str("the search had finished");
    }
    let n = checks.len();
    let unverified = checks
        .iter()
        .filter(|c| {
            c.iter().any(
                |t| matches!(t, Some(TimeDomainCheck::Failed { error }) if error == "interrupted"),
            )
        })
        .count();
    if !verify {
        s.push_str("; its points were not verified in the time domain (this run verifies none)");
    } else if unverified == n {
        s.push_str(
            "; its points were not verified: none was simulated in the time domain \
             (each time-domain verdict says \"interrupted\")",
        );
    } else if unverified > 0 {
        s.push_str(&format!(
            "; {unverified} of its {n} points were not verified: not simulated in the time \
             domain (their time-domain verdicts say \"interrupted\")"
        ));
    } else {
        s.push_str("; every point was verified in the time domain");
    }
    s
}

impl Pareto {
    /// The run: the search (or a shard's piece of the sample), its front
    /// evaluated fully, verified, judged and reported.
    pub(super) fn run_front(&self, env: &Env) -> anyhow::Result<ParetoOutput> {
        let seed = env.seed.unwrap_or(self.settings.seed);
        let settings = pareto::Settings {
            seed,
            ..self.settings
        };
        let obs = env.observer;
        let (mut run, verify) = match env.shard {
            None => (
                Searched::of_run(pareto::run(&self.space.problem, &settings, obs)?),
                &self.verify,
            ),
            // A shard explores its piece of the sample only; the merge of
            // every piece's front is the whole sample's (not refined, so
            // not verified either).
            Some(shard) => (self.explore_piece(&settings, shard, obs)?, &None),
        };
        let partial = self
            .space
            .problem
            .evaluate_fully(run.front.iter_mut().map(|q| &mut q.payload));
        run.warnings.extend(partial);
        let objectives: Vec<Vec<f64>> = run.front.iter().map(|q| q.objectives.clone()).collect();
        let hypervolume = Hypervolume::of(&objectives, self.reference_point.as_deref());
        let checks = self.verify_front(&run.front, verify.as_ref(), seed, obs);
        let mut warnings = run.warnings.clone();
        warnings.extend(refused_warning(&self.space, &run.refused));
        if obs.interrupted() {
            warnings.push(interrupted_warning(
                run.termination == Reason::Interrupted,
                verify.is_some(),
                &checks,
            ));
        }
        let front = self.front_points(&run.front, checks);
        Ok(self.output(run, front, hypervolume, warnings, seed))
    }

    /// Each front point's time-domain checks in the models a point is
    /// simulated in (the study's, or each scenario's); none when `verify`
    /// is off.
    fn verify_front(
        &self,
        front: &[Point],
        verify: Option<&VerifySpec>,
        seed: u64,
        obs: &dyn Observer,
    ) -> Checks {
        // The models a point is simulated in: the study's, or each scenario's.
        let models = self.space.verification_models();
        let Some(spec) = verify else {
            return vec![vec![None; models.len()]; front.len()];
        };
        let roads: Vec<_> = models
            .iter()
            .map(|m| crate::verify::road(m, spec, seed))
            .collect();
        obs.stage("verification", front.len() * models.len());
        // Batches of front points per model: a batch's linear
        // designs run one per SIMD lane (bitwise each one's own run,
        // so the checks do not depend on the batching or threads).
        let batch = suspension::time::batch_lanes();
        let jobs: Vec<(usize, usize)> = (0..front.len())
            .step_by(batch)
            .flat_map(|q| (0..models.len()).map(move |i| (q, i)))
            .collect();
        let done: Vec<Vec<TimeDomainCheck>> = jobs
            .par_iter()
            .map(|&(q, i)| {
                let points = &front[q..(q + batch).min(front.len())];
                let checks = check_batch(points, models[i], &roads[i], spec, seed, obs);
                obs.advance(points.len());
                checks
            })
            .collect();
        let checks = per_point(&done, models.len(), jobs.len() * batch);
        obs.finish();
        checks
    }

    /// The front's points as reported: each judged in its models (and
    /// scenarios) with its time-domain checks.
    fn front_points(&self, front: &[Point], checks: Checks) -> Vec<FrontPoint> {
        front
            .iter()
            .zip(checks)
            .map(|(q, times)| {
                let j = judge(&self.space, &q.payload, times);
                FrontPoint {
                    design: q.payload.design,
                    objectives: Named::objectives(&self.space, &q.objectives),
                    metrics: q.payload.metrics,
                    verdict: j.verdict,
                    verification: Verification {
                        linear: q.payload.linear,
                        time_domain: j.time_domain,
                    },
                    scenarios: j.scenarios,
                    binding_scenario: j.binding_scenario,
                }
            })
            .collect()
    }

    /// The result of a search and its judged front.
    fn output(
        &self,
        run: Searched,
        front: Vec<FrontPoint>,
        hypervolume: Option<Hypervolume>,
        warnings: Vec<String>,
        seed: u64,
    ) -> ParetoOutput {
        let verdicts: Vec<Verdict> = front.iter().map(|p| p.verdict.clone()).collect();
        ParetoOutput {
            units: crate::study::metrics::MetricSet::all().units(),
            verdicts: Verdicts::of(&verdicts),
            front,
            hypervolume,
            objectives: self.space.objective_names(),
            constraints: self.space.constraints.clone(),
            feasible_in: self.space.feasible_in.clone(),
            reference: self.space.reference.clone(),
            scenarios: self.space.scenario_reports(),
            aggregate: self.space.aggregate_report(),
            inert_variables: self.space.inert.clone(),
            evaluations: run.evaluations,
            failed_evaluations: run.refused.count,
            refinement: run.refinement,
            per_point: PerPoint::of(run.evaluations, &run.refinement, run.front.len()),
            spacing: run.spacing,
            warnings,
            seed,
            conventions: self.space.conventions(),
            sampled_front: run.sampled_front,
            reason: run.reason,
        }
    }
}

/// One batch of front points simulated in one model on its road (each
/// check "interrupted" once the run is, or the road's error when it could
/// not be generated).
fn check_batch(
    points: &[Point],
    model: &FrequencyModel,
    road: &Result<RoadSamples, suspension::ModelError>,
    spec: &VerifySpec,
    seed: u64,
    obs: &dyn Observer,
) -> Vec<TimeDomainCheck> {
    if obs.interrupted() {
        return points
            .iter()
            .map(|_| TimeDomainCheck::Failed {
                error: "interrupted".into(),
            })
            .collect();
    }
    match road {
        Ok(r) => {
            let designs: Vec<_> = points.iter().map(|p| p.payload.design).collect();
            crate::verify::time_domain_many(model, spec, r, seed, &designs)
        }
        Err(e) => points
            .iter()
            .map(|_| TimeDomainCheck::Failed {
                error: e.to_string(),
            })
            .collect(),
    }
}

/// The batches' checks (batch by batch, one entry per model in each) back
/// to one row per point, one check per model (`capacity`: the checks at
/// most).
fn per_point(done: &[Vec<TimeDomainCheck>], models: usize, capacity: usize) -> Checks {
    let mut flat: Vec<TimeDomainCheck> = Vec::with_capacity(capacity);
    for start in (0..done.len()).step_by(models.max(1)) {
        let rows = &done[start..start + models];
        for k in 0..rows.first().map_or(0, |r| r.len()) {
            flat.extend(rows.iter().map(|r| r[k].clone()));
        }
    }
    flat.chunks(models.max(1))
        .map(|c| c.iter().cloned().map(Some).collect())
        .collect()
}
