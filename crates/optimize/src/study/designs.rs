//! Designs: the five dimensionless variables, and lists of them.

use super::Ctx;
use crate::error::StudyError;
use serde::Deserialize;
use suspension::Design;

/// One design: the five dimensionless variables, all required.
#[derive(Debug, Clone, Copy, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    /// δ = kh/ks (> 0).
    delta: f64,
    /// χ = ch/cu (> 0).
    chi: f64,
    /// ς = mh/mu (> 0).
    varsigma: f64,
    /// HVRS stroke / suspension stroke (> 0).
    u_h: f64,
    /// ξ = cs/(2√(ks·ms)) (> 0).
    xi: f64,
}

impl DesignFile {
    /// The validated design (errors name `<field>.<variable>`).
    pub fn resolve(&self, field: &str, ctx: &Ctx) -> Result<Design, StudyError> {
        self.resolve_at(|| field.to_owned(), ctx)
    }

    /// [`DesignFile::resolve`] with the field's name made only if a check
    /// fails (a list of 10⁵ designs names none of them when all are good).
    fn resolve_at(&self, field: impl Fn() -> String, ctx: &Ctx) -> Result<Design, StudyError> {
        let good = self
            .variables()
            .iter()
            .all(|&(name, v)| v.is_finite() && v > 0.0 && super::plausible::within(name, v));
        if good && let Ok(d) = self.design() {
            return Ok(d);
        }
        self.check(&field(), ctx)
    }

    fn variables(&self) -> [(&'static str, f64); 5] {
        [
            ("delta", self.delta),
            ("chi", self.chi),
            ("varsigma", self.varsigma),
            ("u_h", self.u_h),
            ("xi", self.xi),
        ]
    }

    fn design(&self) -> Result<Design, suspension::ModelError> {
        Design::new(self.delta, self.chi, self.varsigma, self.u_h, self.xi)
    }

    fn check(&self, field: &str, ctx: &Ctx) -> Result<Design, StudyError> {
        // Each variable on its own, so that every bad one is reported.
        super::each(self.variables().map(|(name, v)| {
            let at = format!("{field}.{name}");
            ctx.positive(&at, v)?;
            super::plausible::check(ctx, &at, name, v)
        }))?;
        self.design().map_err(|e| ctx.model(field, e))
    }
}

/// A non-empty list of designs, validated in file order (errors name
/// `designs[i].<variable>`).
pub fn resolve_list(list: &[DesignFile], ctx: &Ctx) -> Result<Vec<Design>, StudyError> {
    if list.is_empty() {
        return Err(ctx.value(
            "designs",
            "needs at least one design",
            &serde_json::json!([]),
        ));
    }
    super::each(
        list.iter()
            .enumerate()
            .map(|(i, d)| d.resolve_at(|| format!("designs[{i}]"), ctx)),
    )
}
