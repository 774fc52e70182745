//! Plausibility limits: finite, positive values that no suspension or road
//! has (ξ = 1e6, 1e6 km/h) are errors naming the value, so that a typo
//! does not run for minutes and print numbers that mean nothing.

use super::Ctx;
use crate::error::StudyError;

/// The largest plausible value of each quantity a study gives by name,
/// with what it means and the paper's value (for the message).
const LIMITS: &[(&str, f64, &str, f64)] = &[
    ("delta", 1e3, "δ = kh/ks", 1.5),
    ("chi", 1e3, "χ = ch/cu", 5.0),
    ("varsigma", 10.0, "ς = mh/mu", 0.01),
    (
        "u_h",
        10.0,
        "u_h, the HVRS stroke over the suspension stroke",
        0.1,
    ),
    ("xi", 10.0, "the damping ratio ξ", 0.25),
    ("speed_kmh", 500.0, "a road vehicle's speed in km/h", 60.0),
];

/// Whether `value` of the quantity `name` (a key of `LIMITS`) is
/// plausible: what [`check`] accepts.
pub fn within(name: &str, value: f64) -> bool {
    LIMITS
        .iter()
        .find(|l| l.0 == name)
        .is_none_or(|&(_, max, _, _)| value <= max)
}

/// Checks `value` of the quantity `name` (a key of `LIMITS`) at `field`.
pub fn check(ctx: &Ctx, field: &str, name: &str, value: f64) -> Result<(), StudyError> {
    match LIMITS.iter().find(|l| l.0 == name) {
        Some(&(_, max, meaning, paper)) if value > max => Err(ctx.value(
            field,
            &format!("is not plausible for {meaning}: at most {max} (the paper's is {paper})"),
            &serde_json::json!(value),
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn limits_name_the_value_and_the_paper() {
        let ctx = Ctx::new(Path::new("s.json"));
        assert!(check(&ctx, "designs[0].xi", "xi", 10.0).is_ok());
        let e = check(&ctx, "designs[0].xi", "xi", 1e6)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("designs[0].xi") && e.contains("1000000") && e.contains("0.25"),
            "{e}"
        );
        assert!(check(&ctx, "road.speed_kmh", "speed_kmh", 1e6).is_err());
        assert!(check(&ctx, "x", "unknown", 1e300).is_ok());
    }
}
