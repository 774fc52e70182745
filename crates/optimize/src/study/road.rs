//! The `road` block: an ISO 8608 class driven at a speed; for simulations
//! also the profile to generate.

use super::Ctx;
use crate::error::StudyError;
use serde::Deserialize;
use std::path::Path;
use suspension::time::{Generator, MeasuredProfile, ProfileSpec};
use suspension::{ClassValue, Road, RoadClass};

/// The road block: ISO 8608 class and speed.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RoadFile {
    /// ISO 8608 class "A" … "H".
    class: String,
    /// Speed, km/h (> 0).
    speed_kmh: f64,
    /// Which value of the class range: the geometric mean (default) or the upper limit.
    class_value: ClassValueFile,
    /// ISO 8608 waviness w of Gq(n) = Gq(n0)(n/n0)^(−w): a number (default 2,
    /// a white road-velocity spectrum), or [below n0, above n0] for a road
    /// whose spectrum bends at n0 = 0.1 cycles/m; each from 1 to 4.
    waviness: WavinessFile,
}

impl Default for RoadFile {
    fn default() -> Self {
        Self {
            class: "D".into(),
            speed_kmh: 60.0,
            class_value: ClassValueFile::GeometricMean,
            waviness: WavinessFile::default(),
        }
    }
}

/// A scenario's changes to the road: any of its keys; the rest is the study's road.
#[derive(Debug, Clone, Default, PartialEq, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadChanges {
    /// ISO 8608 class "A" … "H".
    class: Option<String>,
    /// Speed, km/h (> 0).
    speed_kmh: Option<f64>,
    /// Which value of the class range.
    class_value: Option<ClassValueFile>,
    /// ISO 8608 waviness: a number or [below n0, above n0].
    waviness: Option<WavinessFile>,
}

impl RoadFile {
    /// This road with a scenario's changes.
    pub fn changed(&self, c: &RoadChanges) -> Self {
        Self {
            class: c.class.clone().unwrap_or_else(|| self.class.clone()),
            speed_kmh: c.speed_kmh.unwrap_or(self.speed_kmh),
            class_value: c.class_value.unwrap_or(self.class_value),
            waviness: c.waviness.unwrap_or(self.waviness),
        }
    }
}

/// The waviness as written: one slope or two.
#[derive(Debug, Clone, Copy, PartialEq, schemars::JsonSchema)]
#[serde(untagged)]
pub enum WavinessFile {
    /// One waviness at every spatial frequency.
    One(f64),
    /// Below and above n0.
    Two([f64; 2]),
}

impl<'de> Deserialize<'de> for WavinessFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use super::ctx::{form, one_of};
        one_of(d, "WavinessFile", |v| {
            form(v, WavinessFile::One).or_else(|| form(v, WavinessFile::Two))
        })
    }
}

impl Default for WavinessFile {
    fn default() -> Self {
        WavinessFile::One(suspension::road::STANDARD_WAVINESS)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, schemars::JsonSchema, Deserialize)]
#[serde(rename_all = "snake_case")]
enum ClassValueFile {
    GeometricMean,
    UpperLimit,
}

impl RoadFile {
    /// The validated road (errors name `road.<key>`).
    pub fn resolve(&self, ctx: &Ctx) -> Result<Road, StudyError> {
        road(
            &self.class,
            self.speed_kmh,
            self.class_value,
            self.waviness,
            ctx,
        )
    }
}

fn road(
    class: &str,
    speed_kmh: f64,
    value: ClassValueFile,
    waviness: WavinessFile,
    ctx: &Ctx,
) -> Result<Road, StudyError> {
    use super::All;
    let (class, ()) = (
        RoadClass::from_letter(class).map_err(|_| {
            ctx.value(
                "road.class",
                "must be an ISO 8608 class A, B, C, D, E, F, G or H",
                &serde_json::Value::String(class.into()),
            )
        }),
        ctx.positive("road.speed_kmh", speed_kmh)
            .and_then(|v| super::plausible::check(ctx, "road.speed_kmh", "speed_kmh", v)),
    )
        .all()?;
    let road = Road::from_kmh(class, speed_kmh).map_err(|e| ctx.model("road", e))?;
    let road = road.with_class_value(match value {
        ClassValueFile::GeometricMean => ClassValue::GeometricMean,
        ClassValueFile::UpperLimit => ClassValue::UpperLimit,
    });
    let (below, above, fields) = match waviness {
        WavinessFile::One(w) => (w, w, ["road.waviness", "road.waviness"]),
        WavinessFile::Two([a, b]) => (a, b, ["road.waviness[0]", "road.waviness[1]"]),
    };
    for (field, w) in fields.into_iter().zip([below, above]) {
        road.with_waviness(w).map_err(|_| {
            ctx.value(
                field,
                "must be from 1 to 4 (ISO 8608 roads measure about 1.5 to 3.5; 2, the default, is a white road-velocity spectrum)",
                &serde_json::json!(w),
            )
        })?;
    }
    road.with_two_slopes(below, above)
        .map_err(|e| ctx.model("road.waviness", e))
}

/// The road block of a simulation: the frequency-domain keys plus the profile's.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ProfileFile {
    /// ISO 8608 class "A" … "H" (default "D"; not with `profile`).
    class: Option<String>,
    /// Speed, km/h (> 0).
    speed_kmh: f64,
    /// Which value of the class range.
    class_value: ClassValueFile,
    /// ISO 8608 waviness: a number (default 2) or [below n0, above n0].
    waviness: WavinessFile,
    /// How the random harmonics are drawn.
    generator: GeneratorFile,
    /// Band of the profile's harmonics, Hz.
    band_hz: [f64; 2],
    /// Period and measured length, s (default 100; not with `profile`).
    duration_s: Option<f64>,
    /// Simulated before measuring, s (≥ 0).
    warmup_s: f64,
    /// Seed of the phases or amplitudes (ChaCha8; default 1; not with `profile`).
    seed: Option<u64>,
    /// A measured profile instead of a generated one: a CSV file of
    /// distance (m) and elevation (m), relative to the study file.
    profile: Option<String>,
}

impl Default for ProfileFile {
    fn default() -> Self {
        let r = RoadFile::default();
        Self {
            class: None,
            speed_kmh: r.speed_kmh,
            class_value: r.class_value,
            waviness: r.waviness,
            generator: GeneratorFile::Harmonic,
            band_hz: [0.1, 100.0],
            duration_s: None,
            warmup_s: 10.0,
            seed: None,
            profile: None,
        }
    }
}

#[derive(Debug, Clone, Copy, schemars::JsonSchema, Deserialize)]
#[serde(rename_all = "snake_case")]
enum GeneratorFile {
    Harmonic,
    FilteredNoise,
}

/// A validated simulation road: the profile and the warm-up.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// What to generate (its road also drives a measured profile).
    pub spec: ProfileSpec,
    /// Warm-up before measuring, s.
    pub warmup_s: f64,
    /// A measured profile, if the study gives one: the file as written and its points.
    pub measured: Option<(String, MeasuredProfile)>,
}

/// Where a measured profile `file` (as written in the study at `study`) is:
/// relative to the study file's directory.
pub fn profile_path(study: &Path, file: &str) -> std::path::PathBuf {
    study
        .parent()
        .map_or_else(|| Path::new(file).to_path_buf(), |d| d.join(file))
}

/// Reads a measured profile: one point per line, distance (m) and
/// elevation (m) separated by a comma, semicolon, tab or spaces; a first
/// line that is not two numbers is a header; `#` starts a comment.
pub fn read_profile(file: &str, field: &str, ctx: &Ctx) -> Result<MeasuredProfile, StudyError> {
    let path = profile_path(&ctx.file(), file);
    let bad = |msg: String| ctx.value(field, &msg, &serde_json::Value::String(file.into()));
    let text = std::fs::read_to_string(&path)
        .map_err(|e| bad(format!("cannot read {}: {e}", path.display())))?;
    let (mut x, mut z, mut lines) = (Vec::new(), Vec::new(), Vec::new());
    let mut first = true;
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let header_allowed = std::mem::replace(&mut first, false);
        let cells: Vec<&str> = line
            .split([',', ';', '\t', ' '])
            .filter(|c| !c.is_empty())
            .collect();
        let numbers: Option<Vec<f64>> = cells.iter().map(|c| c.parse::<f64>().ok()).collect();
        match numbers {
            Some(v) if v.len() == 2 => {
                x.push(v[0]);
                z.push(v[1]);
                lines.push(i + 1);
            }
            // A first line that is not two numbers is a header.
            _ if header_allowed => {}
            _ => {
                return Err(bad(format!(
                    "line {}: expected two numbers, distance (m) and elevation (m), got {line:?}",
                    i + 1
                )));
            }
        }
    }
    MeasuredProfile::new(x, z).map_err(|p| match p.point {
        Some(k) => bad(format!("line {}: {}", lines[k], p.reason)),
        None => bad(format!("{}: {}", path.display(), p.reason)),
    })
}

/// A generated profile's period when the study gives none, s.
const DURATION_S: f64 = 100.0;

impl ProfileFile {
    /// The road class (default "D").
    fn class(&self) -> &str {
        self.class.as_deref().unwrap_or("D")
    }

    /// Keys of a generated profile given beside a measured one (which they
    /// would not change) are errors naming both keys.
    fn contradictions(&self, ctx: &Ctx) -> Result<(), StudyError> {
        let Some(file) = &self.profile else {
            return Ok(());
        };
        let given = [
            (
                "class",
                self.class.as_ref().map(|c| serde_json::json!(c)),
                "the class of a generated road",
            ),
            (
                "duration_s",
                self.duration_s.map(|d| serde_json::json!(d)),
                "a generated road's period (a measured record's length sets the measured time)",
            ),
            (
                "seed",
                self.seed.map(|s| serde_json::json!(s)),
                "the seed of a generated road's random phases",
            ),
        ];
        super::ctx::each(given.into_iter().filter_map(|(key, v, what)| {
            v.map(|v| {
                Err(ctx.value(
                    &format!("road.{key}"),
                    &format!(
                        "contradicts road.profile ({file:?}): a measured profile is driven as recorded, and {key} is {what}; remove one of the two"
                    ),
                    &v,
                ))
            })
        }))
        .map(|_: Vec<()>| ())
    }

    /// The frequency-domain keys of this road block (for scenarios' changes).
    pub fn road_file(&self) -> RoadFile {
        RoadFile {
            class: self.class().into(),
            speed_kmh: self.speed_kmh,
            class_value: self.class_value,
            waviness: self.waviness,
        }
    }

    /// The validated profile (errors name `road.<key>`).
    pub fn resolve(&self, ctx: &Ctx) -> Result<Profile, StudyError> {
        let road = road(
            self.class(),
            self.speed_kmh,
            self.class_value,
            self.waviness,
            ctx,
        )?;
        self.contradictions(ctx)?;
        let duration_s = self.duration_s.unwrap_or(DURATION_S);
        let num = |field: &str, v: f64, msg: &str| ctx.value(field, msg, &serde_json::json!(v));
        let [lo, hi] = self.band_hz;
        ctx.positive("road.band_hz[0]", lo)?;
        if !(hi.is_finite() && hi > lo) {
            return Err(num(
                "road.band_hz[1]",
                hi,
                &format!("must be finite and above band_hz[0] = {lo}"),
            ));
        }
        ctx.positive("road.duration_s", duration_s)?;
        if !(self.warmup_s.is_finite() && self.warmup_s >= 0.0) {
            return Err(num(
                "road.warmup_s",
                self.warmup_s,
                "must be finite and non-negative",
            ));
        }
        let measured = match &self.profile {
            None => None,
            // Whether it covers the warm-up at the road's speed is checked
            // with the integrator's sampling (`simulate`).
            Some(file) => Some((file.clone(), read_profile(file, "road.profile", ctx)?)),
        };
        if duration_s * lo < 1.0 {
            return Err(num(
                "road.duration_s",
                duration_s,
                &format!(
                    "must hold at least one period of the lowest band frequency ({} s)",
                    1.0 / lo
                ),
            ));
        }
        Ok(Profile {
            spec: ProfileSpec {
                road,
                generator: match self.generator {
                    GeneratorFile::Harmonic => Generator::Harmonic,
                    GeneratorFile::FilteredNoise => Generator::FilteredNoise,
                },
                band_hz: (lo, hi),
                duration_s,
                seed: self.seed.unwrap_or(1),
            },
            warmup_s: self.warmup_s,
            measured,
        })
    }
}
