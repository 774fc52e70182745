//! The merge of a pareto study's exploration shards (`optimize merge`): the
//! non-dominated union of their fronts, with its hypervolume and verdict
//! counts recomputed as one exploration of the whole sample computes them.

use super::{EXPLORATION_ONLY, Hypervolume};
use crate::output::field_text;
use crate::study::sharding::{FrontMerge, Joined, PieceError, Pieces};
use crate::verdict::{Verdict, Verdicts};
use serde_json::{Value, json};

/// How a pareto study's shards merge ([`crate::study::Sharding::Front`]).
pub(super) const FRONT: FrontMerge = FrontMerge {
    field: "front",
    own: &[
        "front",
        "hypervolume",
        "verdicts",
        "sampled_front",
        "per_point",
        "warnings",
    ],
    merge,
};

/// The front points of every shard, as written, with their objectives.
struct Points<'a> {
    points: Vec<Value>,
    objectives: Vec<Vec<f64>>,
    /// The shard each point comes from (for messages).
    sources: Vec<usize>,
    /// The reference point the study gave, if it gave one.
    given: Option<Vec<f64>>,
    pieces: &'a Pieces<'a>,
}

impl<'a> Points<'a> {
    fn read(pieces: &'a Pieces<'a>) -> Result<Self, PieceError> {
        let first = pieces.shards.first().ok_or_else(|| PieceError {
            path: Default::default(),
            message: "no shard results given".into(),
        })?;
        let names: Vec<String> = first.read::<Value>("objectives").and_then(|v| {
            serde_json::from_value(v)
                .map_err(|_| first.error("\"objectives\" is not a list of names"))
        })?;
        let mut all = Points {
            points: Vec::new(),
            objectives: Vec::new(),
            sources: Vec::new(),
            given: None,
            pieces,
        };
        for (s, d) in pieces.shards.iter().enumerate() {
            let Value::Array(front) = d.read("front")? else {
                return Err(d.error("\"front\" is not a list"));
            };
            for p in front {
                let o: Option<Vec<f64>> =
                    names.iter().map(|n| p["objectives"][n].as_f64()).collect();
                all.objectives
                    .push(o.ok_or_else(|| d.error("a front point without its objectives"))?);
                all.points.push(p);
                all.sources.push(s);
            }
            let hv: Value = d.read("hypervolume")?;
            if hv["reference_given"] == true {
                all.given = serde_json::from_value(hv["reference_point"].clone()).ok();
            }
        }
        Ok(all)
    }

    /// The verdict of point `i`, read back typed.
    fn verdict(&self, i: usize) -> Result<Verdict, PieceError> {
        serde_json::from_value(self.points[i]["verdict"].clone()).map_err(|e| {
            self.pieces.shards[self.sources[i]]
                .error(format!("a front point's verdict cannot be read: {e}"))
        })
    }
}

/// The merged front of exploration shards: the non-dominated union of the
/// shards' fronts (exact dominance, lexicographic order, as one exploration
/// of the whole sample keeps it), its hypervolume (the study's reference
/// point, or one derived from the merged front as a single run derives
/// it), verdict counts, `sampled_front`, `per_point`, `warnings` and, for
/// an empty front, the `reason`.
fn merge(pieces: &Pieces) -> Result<Joined, PieceError> {
    let all = Points::read(pieces)?;
    let refs: Vec<&[f64]> = all.objectives.iter().map(Vec::as_slice).collect();
    let keep = pareto_search::front::nondominated_exact(&refs);
    let front: Vec<&Value> = keep.iter().map(|&i| &all.points[i]).collect();
    let front_objectives: Vec<Vec<f64>> = keep.iter().map(|&i| all.objectives[i].clone()).collect();
    // The hypervolume and the verdict counts as a run computes them: the
    // front points' verdicts read back typed, counted by `Verdicts::of`.
    let hypervolume = Hypervolume::of(&front_objectives, all.given.as_deref());
    let judged: Vec<Verdict> = keep
        .iter()
        .map(|&i| all.verdict(i))
        .collect::<Result<_, _>>()?;
    let of = pieces.of;
    let warnings = json!([format!(
        "{EXPLORATION_ONLY}; the fronts of {} shards merged: samples 0..{of} of {of}",
        pieces.shards.len()
    )]);
    // Exploration only: evaluations, and no SQP work.
    let per = if front.is_empty() {
        0.0
    } else {
        pieces.evaluations as f64 / front.len() as f64
    };
    let per_point = json!({
        "evaluations": per,
        "gradient_evaluations": 0.0,
        "iterations": 0.0,
        "qps": 0.0
    });
    let reason = front
        .is_empty()
        .then(|| field_text(&"no feasible design in the whole sample"));
    Ok(Joined {
        fields: vec![
            ("front", Some(field_text(&front))),
            ("hypervolume", Some(field_text(&hypervolume))),
            ("verdicts", Some(field_text(&Verdicts::of(&judged)))),
            ("sampled_front", Some(front.len().to_string())),
            ("per_point", Some(field_text(&per_point))),
            ("warnings", Some(field_text(&warnings))),
            ("reason", reason),
        ],
        rows: front.len(),
        csv: None,
    })
}
