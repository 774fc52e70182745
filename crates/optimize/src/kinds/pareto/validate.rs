//! The study file validated into the study: the design space with two or
//! three objectives, the front's settings, the hypervolume reference and
//! the verification.

use super::Pareto;
use super::file::ParetoFile;
use crate::error::StudyError;
use crate::kinds::search::{FormatFile, ObjectiveCount};
use crate::study::Ctx;
use pareto_search::pareto;

/// The study from its file (errors name the key at fault, in the order the
/// keys are checked).
pub(super) fn validate(f: ParetoFile, ctx: &Ctx) -> Result<Pareto, StudyError> {
    let space = crate::kinds::search::space_file!(f, f.aggregate.as_ref()).resolve(
        ObjectiveCount {
            min: 2,
            max: 3,
            words: "two or three objectives",
        },
        ctx,
    )?;
    if space.problem.dim() == 0 {
        return Err(ctx.value(
            "variables",
            "needs at least one range to search",
            &serde_json::Value::Null,
        ));
    }
    f.front.check(ctx)?;
    let settings = pareto::Settings::builder()
        .samples(f.exploration.samples)
        .seed(f.seed)
        .starts(f.refinement.starts)
        .points(f.front.points)
        .spacing(f.front.spacing)
        .budget(
            f.refinement
                .budget
                .unwrap_or(pareto::Settings::default().budget),
        )
        .max_evaluations(f.refinement.max_evaluations)
        .max_seconds(f.refinement.max_seconds)
        .sqp(f.refinement.sqp())
        .build()
        .map_err(|e| crate::kinds::search::settings_error(ctx, e))?;
    if let Some(r) = &f.hypervolume_reference
        && (r.len() != space.problem.objectives.len() || r.iter().any(|v| !v.is_finite()))
    {
        return Err(ctx.value(
            "hypervolume_reference",
            &format!(
                "needs {} finite values, one per objective",
                space.problem.objectives.len()
            ),
            &serde_json::json!(r),
        ));
    }
    Ok(Pareto {
        settings,
        verify: f.verify.resolve(ctx)?,
        reference_point: f.hypervolume_reference,
        csv: f.format == FormatFile::Csv,
        space,
    })
}
