//! Running the search studies (pareto, optimise, sweep) into result JSON,
//! CSV and a terminal summary.

use crate::report::{design_json, metrics_json};
use crate::search::problem::Point;
use crate::search::{derived_reference, evaluate_all, front, refine, sample, sqp, verify};
use crate::simulate::time_metrics_json;
use crate::study::{SearchKind, SearchStudy, SweepMethod};
use indicatif::ProgressBar;
use rayon::prelude::*;
use serde_json::{Map, Value, json};
use suspension::Metric;

/// A search's results.
pub struct SearchOutcome {
    /// The result document (without provenance).
    pub json: Value,
    /// Terminal summary.
    pub summary: String,
    /// CSV of the front or the sweep, when asked for.
    pub csv: Option<String>,
}

fn objectives_json(s: &SearchStudy, p: &Point) -> Value {
    let map: Map<String, Value> = s
        .problem
        .objectives
        .iter()
        .zip(&p.objectives)
        .map(|(m, v)| (m.name().to_string(), json!(v)))
        .collect();
    Value::Object(map)
}

fn constraints_json(s: &SearchStudy, p: &Point) -> Value {
    Value::Array(
        s.problem
            .constraints
            .iter()
            .zip(&p.constraints)
            .map(|(c, g)| json!({"metric": c.metric.name(), "value": c.metric.get(&p.metrics), "max": c.max, "satisfied": *g <= crate::search::problem::FEASIBILITY_TOL}))
            .collect(),
    )
}

fn csv_of(points: &[Point]) -> String {
    let mut out = String::from("delta,chi,varsigma,u_h,xi,feasible");
    for m in Metric::ALL {
        out.push(',');
        out.push_str(m.name());
    }
    for m in Metric::ALL {
        out.push_str(",linear_");
        out.push_str(m.name());
    }
    out.push('\n');
    for p in points {
        let d = &p.design;
        out.push_str(&format!(
            "{},{},{},{},{},{}",
            d.delta(),
            d.chi(),
            d.varsigma(),
            d.u_h(),
            d.xi(),
            p.feasible()
        ));
        for m in Metric::ALL {
            out.push_str(&format!(",{}", m.get(&p.metrics)));
        }
        for m in Metric::ALL {
            match &p.linear {
                Some(l) => out.push_str(&format!(",{}", m.get(l))),
                None => out.push(','),
            }
        }
        out.push('\n');
    }
    out
}

/// Runs a search study.
pub fn run(s: &SearchStudy, bar: &ProgressBar) -> SearchOutcome {
    match s.kind {
        SearchKind::Pareto => pareto(s, bar),
        SearchKind::Optimise => optimise(s, bar),
        SearchKind::Sweep => sweep(s, bar),
    }
}

fn settings(s: &SearchStudy) -> sqp::Settings {
    sqp::Settings {
        max_iterations: s.max_iterations,
        ..sqp::Settings::default()
    }
}

fn pareto(s: &SearchStudy, bar: &ProgressBar) -> SearchOutcome {
    let p = &s.problem;
    let xs = sample::sobol(s.samples, p.dim(), s.seed);
    let (sampled, failed) = evaluate_all(p, &xs, bar, "exploration");
    let sampled_front = front::front(&sampled);
    let k = p.objectives.len();
    let names: Vec<&str> = p.objectives.iter().map(|m| m.name()).collect();
    if sampled_front.is_empty() {
        bar.finish_and_clear();
        return SearchOutcome {
            json: json!({"front": [], "hypervolume": null, "evaluations": p.evaluations(), "seed": s.seed,
                         "complete": true, "reason": "no sampled design satisfies the constraints",
                         "failed_evaluations": failed}),
            summary: format!(
                "no feasible design among {} samples; front empty\n",
                s.samples
            ),
            csv: None,
        };
    }
    let refined = refine(
        p,
        &sampled,
        &sampled_front,
        s.levels,
        s.starts,
        &settings(s),
        bar,
    );
    let mut all = sampled_front.clone();
    all.extend(refined.points.iter().cloned());
    let result = front::front(&all);
    let reference = s
        .reference_point
        .clone()
        .unwrap_or_else(|| derived_reference(&result, k));
    let objs: Vec<Vec<f64>> = result.iter().map(|q| q.objectives.clone()).collect();
    let hv = front::hypervolume(&objs, &reference);
    // Verification.
    let verification: Vec<Value> = match &s.verify {
        None => result
            .iter()
            .map(|q| json!({"linear": q.linear.as_ref().map(metrics_json)}))
            .collect(),
        Some(spec) => {
            let road = verify::road(&s.model, spec, s.seed);
            bar.set_length(result.len() as u64);
            bar.set_position(0);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "verification {bar:30} {pos}/{len} {elapsed}",
            ) {
                bar.set_style(style);
            }
            result
                .par_iter()
                .map(|q| {
                    bar.inc(1);
                    if crate::interrupt::interrupted() {
                        return json!({"linear": q.linear.as_ref().map(metrics_json), "time_domain": {"error": "interrupted"}});
                    }
                    let td = match &road {
                        Ok(r) => match verify::time_domain(&s.model, spec, r, s.seed, &q.design) {
                            Ok((t, h, dt)) => json!({"traditional": time_metrics_json(&t), "hvrs": time_metrics_json(&h),
                                                     "dt_s": dt, "duration_s": spec.duration_s}),
                            Err(e) => json!({"error": e}),
                        },
                        Err(e) => json!({"error": e}),
                    };
                    json!({"linear": q.linear.as_ref().map(metrics_json), "time_domain": td})
                })
                .collect()
        }
    };
    bar.finish_and_clear();
    let entries: Vec<Value> = result
        .iter()
        .zip(verification)
        .map(|(q, v)| {
            json!({"design": design_json(&q.design), "objectives": objectives_json(s, q),
                   "metrics": metrics_json(&q.metrics), "verification": v})
        })
        .collect();
    let mut summary = format!(
        "front: {} points ({} sampled feasible-front points, {} SQP runs, {} converged without polish)\n",
        result.len(),
        sampled_front.len(),
        refined.runs,
        refined.converged
    );
    summary.push_str(&format!("hypervolume {hv:.6e} against {reference:?}\n"));
    summary.push_str(&format!(
        "{:>4}  {:>14} {:>14}  delta    chi      vsigma   u_h      xi\n",
        "#", names[0], names[1]
    ));
    for (i, q) in result.iter().enumerate() {
        let d = &q.design;
        summary.push_str(&format!(
            "{i:>4}  {:>14.6} {:>14.6}  {:<8.4} {:<8.4} {:<8.5} {:<8.4} {:<8.4}\n",
            q.objectives[0],
            q.objectives[1],
            d.delta(),
            d.chi(),
            d.varsigma(),
            d.u_h(),
            d.xi()
        ));
    }
    summary.push_str(&format!("{} evaluations\n", p.evaluations()));
    SearchOutcome {
        json: json!({
            "front": entries,
            "hypervolume": {"value": hv, "reference_point": reference, "reference_given": s.reference_point.is_some()},
            "objectives": names,
            "constraints": constraint_specs_json(s),
            "evaluations": p.evaluations(),
            "failed_evaluations": failed,
            "refinement": {"levels": s.levels, "runs": refined.runs, "converged": refined.converged},
            "seed": s.seed,
            "complete": true,
        }),
        summary,
        csv: s.csv.then(|| csv_of(&result)),
    }
}

fn constraint_specs_json(s: &SearchStudy) -> Value {
    Value::Array(
        s.constraint_specs
            .iter()
            .zip(&s.problem.constraints)
            .map(|(c, a)| json!({"metric": c.metric, "max": c.max, "relative_to": if c.relative { Some("traditional_reference") } else { None }, "max_si": a.max}))
            .collect(),
    )
}

fn optimise(s: &SearchStudy, bar: &ProgressBar) -> SearchOutcome {
    let p = &s.problem;
    let xs = sample::sobol(s.samples, p.dim(), s.seed);
    let (sampled, failed) = evaluate_all(p, &xs, bar, "exploration");
    let mut ranked: Vec<&Point> = sampled.iter().collect();
    ranked.sort_by(|a, b| {
        (a.violation(), a.objectives[0])
            .partial_cmp(&(b.violation(), b.objectives[0]))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut starts: Vec<Vec<f64>> = Vec::new();
    let start_point = s.start.as_ref().map(|d| p.evaluate(&p.scaled(d)));
    if let Some(d) = &s.start {
        starts.push(p.scaled(d));
    }
    starts.extend(ranked.iter().take(s.starts.max(4)).map(|q| q.x.clone()));
    let scale = ranked
        .first()
        .map_or(1.0, |q| q.objectives[0].abs().max(1e-12));
    let target = sqp::Target {
        problem: p,
        objective: 0,
        epsilon: Vec::new(),
        scale,
    };
    let runs: Vec<Option<sqp::Outcome>> = starts
        .par_iter()
        .map(|x0| target.solve(x0, &settings(s)))
        .collect();
    bar.finish_and_clear();
    let best = runs.iter().flatten().min_by(|a, b| {
        (a.point.violation(), a.point.objectives[0])
            .partial_cmp(&(b.point.violation(), b.point.objectives[0]))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let Some(best) = best else {
        return SearchOutcome {
            json: json!({"optimum": null, "complete": true, "reason": "no SQP run could evaluate its start",
                         "evaluations": p.evaluations(), "seed": s.seed}),
            summary: "no optimum: every start failed\n".into(),
            csv: None,
        };
    };
    let q = &best.point;
    let free = p.free();
    let sensitivities: Map<String, Value> = free
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            (
                crate::search::problem::VARIABLES[i].to_string(),
                json!(best.gradient.get(k).copied().unwrap_or(f64::NAN) * scale / p.width(k)),
            )
        })
        .collect();
    let active: Vec<Value> = p
        .constraints
        .iter()
        .zip(&q.constraints)
        .zip(best.multipliers.iter().chain(std::iter::repeat(&0.0)))
        .filter(|((_, g), _)| g.abs() < 1e-4)
        .map(|((c, g), l)| {
            json!({"metric": c.metric.name(), "value": c.metric.get(&q.metrics), "max": c.max, "slack": -g,
                   "multiplier": l * scale})
        })
        .collect();
    let start_json = start_point.map(|r| match r {
        Ok(sp) => json!({"design": design_json(&sp.design), "objective": sp.objectives[0], "feasible": sp.feasible(),
                         "constraints": constraints_json(s, &sp), "metrics": metrics_json(&sp.metrics)}),
        Err(e) => json!({"error": e}),
    });
    let name = p.objectives[0].name();
    let mut summary = format!(
        "optimum {name} = {:.6} ({}) at delta {:.4}, chi {:.4}, varsigma {:.5}, u_h {:.4}, xi {:.4}\n",
        q.objectives[0],
        if q.feasible() {
            "feasible"
        } else {
            "infeasible"
        },
        q.design.delta(),
        q.design.chi(),
        q.design.varsigma(),
        q.design.u_h(),
        q.design.xi()
    );
    for a in &active {
        summary.push_str(&format!("  active: {a}\n"));
    }
    if let Some(sj) = &start_json {
        summary.push_str(&format!(
            "  start: {name} = {}, feasible {}\n",
            sj["objective"], sj["feasible"]
        ));
    }
    summary.push_str(&format!("{} evaluations\n", p.evaluations()));
    SearchOutcome {
        json: json!({
            "optimum": {"design": design_json(&q.design), "objective": {name: q.objectives[0]}, "feasible": q.feasible(),
                        "constraints": constraints_json(s, q), "metrics": metrics_json(&q.metrics),
                        "linear": q.linear.as_ref().map(metrics_json),
                        "active_constraints": active, "sensitivities": sensitivities,
                        "sqp": {"iterations": best.iterations, "converged": best.converged}},
            "start": start_json,
            "constraints": constraint_specs_json(s),
            "evaluations": p.evaluations(),
            "failed_evaluations": failed,
            "seed": s.seed,
            "complete": true,
        }),
        summary,
        csv: None,
    }
}

fn sweep(s: &SearchStudy, bar: &ProgressBar) -> SearchOutcome {
    let p = &s.problem;
    let xs = match s.sweep {
        SweepMethod::Sobol(n) => sample::sobol(n, p.dim(), s.seed),
        SweepMethod::Grid(k) => sample::grid(k, p.dim()),
    };
    let (points, failed) = evaluate_all(p, &xs, bar, "sweep");
    bar.finish_and_clear();
    let entries: Vec<Value> = points
        .iter()
        .map(|q| {
            json!({"design": design_json(&q.design), "feasible": q.feasible(), "metrics": metrics_json(&q.metrics),
                   "linear": q.linear.as_ref().map(metrics_json)})
        })
        .collect();
    let feasible = points.iter().filter(|q| q.feasible()).count();
    SearchOutcome {
        json: json!({"designs": entries, "evaluations": p.evaluations(), "failed_evaluations": failed,
                     "constraints": constraint_specs_json(s), "seed": s.seed, "complete": true}),
        summary: format!(
            "{} designs evaluated, {feasible} feasible, {failed} failed\n",
            points.len()
        ),
        csv: Some(csv_of(&points)),
    }
}
