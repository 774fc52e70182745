//! A shard's piece of the exploration sample, explored alone.

use super::*;

/// Sample points evaluated at a time by [`explore`] (memory holds one
/// chunk and the front so far).
const EXPLORE_CHUNK: usize = 4096;

/// Explores points `range` of the study's Sobol sample (the sample of
/// [`run`] with `settings.samples ≥ range.end`) and keeps their
/// non-dominated feasible points: the front of the union of pieces is the
/// front of the whole sample, so shards explored on many machines merge to
/// what one exploration of the whole sample finds.
pub fn explore<P: Problem>(
    problem: &P,
    settings: &Settings,
    range: std::ops::Range<usize>,
    observer: &dyn Observer,
) -> Result<Explored<P::Payload>, Error> {
    settings.validate()?;
    let k = problem.objectives();
    if k < 2 {
        return Err(Error::TooFewObjectives { objectives: k });
    }
    if range.start >= range.end || range.end > settings.samples {
        return Err(Error::Range {
            start: range.start,
            end: range.end,
            samples: settings.samples,
        });
    }
    let space = Space::new(problem);
    observer.stage("exploration", range.len());
    let mut front: Vec<Point<P::Payload>> = Vec::new();
    let mut refused = Refused::default();
    for start in range.clone().step_by(EXPLORE_CHUNK) {
        if observer.interrupted() {
            break;
        }
        let end = (start + EXPLORE_CHUNK).min(range.end);
        let xs = sobol_range(start..end, space.dim(), settings.seed);
        let (points, more) = space.evaluate_many(&xs, observer);
        refused.add(more);
        front.extend(points.into_iter().filter(|p| p.feasible()));
        let objectives: Vec<&[f64]> = front.iter().map(|p| p.objectives.as_slice()).collect();
        let keep = crate::front::nondominated_exact(&objectives);
        let mut slots: Vec<Option<Point<P::Payload>>> = front.into_iter().map(Some).collect();
        front = keep.into_iter().filter_map(|i| slots[i].take()).collect();
        if let Some(e) = shape_error(&space) {
            observer.finish();
            return Err(e);
        }
    }
    observer.finish();
    Ok(Explored {
        front,
        evaluations: space.evaluations(),
        refused,
        termination: termination(observer),
    })
}
