//! `"kind": "evaluate"`: every metric of each design, for the traditional
//! suspension at the same ξ, the HVRS under the study's blend, and the
//! unblended HVRS.

use crate::error::StudyError;
use crate::plot::design_charts;
use crate::report::Conventions;
use crate::study::designs::{DesignFile, resolve_list};
use crate::study::model::{ModelFile, frequency_model};
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{Ctx, Env, Figure, Header, StudyKind};
use serde::{Deserialize, Serialize};
use suspension::{Design, FrequencyModel, Metrics};

/// The file.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluateFile {
    #[allow(dead_code)]
    kind: String,
    /// Free text, copied to the result.
    description: Option<String>,
    /// Directory for SVG figures (as `--plots`, which wins).
    plots: Option<String>,
    /// The quarter car (default: the paper's Table 1).
    #[serde(default)]
    vehicle: VehicleFile,
    /// The road (default: class D at 60 km/h).
    #[serde(default)]
    road: RoadFile,
    /// Blend and grid (default: velocity blend, the paper's grid).
    #[serde(default)]
    model: ModelFile,
    /// The designs to evaluate, in file order (at least one).
    designs: Vec<DesignFile>,
}

/// The study.
#[derive(Debug)]
pub struct Evaluate {
    header: Header,
    /// The frequency-domain model (vehicle, road, grid, blend).
    pub model: FrequencyModel,
    /// The designs to evaluate, in file order.
    pub designs: Vec<Design>,
}

/// One design's metrics, or why the model could not evaluate it.
// Almost every entry is the large variant: boxing it would only add an
// allocation per design.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum DesignResult {
    /// Every metric of the three models.
    Evaluated {
        /// The design.
        design: Design,
        /// The traditional suspension at the same ξ.
        traditional: Metrics,
        /// The HVRS under the study's blend.
        hvrs: Metrics,
        /// The unblended HVRS.
        hvrs_linear: Metrics,
    },
    /// The model refused the design (never NaN).
    Infeasible {
        /// The design.
        design: Design,
        /// The model's reason.
        infeasible: String,
    },
}

/// The result.
#[derive(Debug, Serialize)]
pub struct EvaluateOutput {
    /// One entry per design, in study order.
    pub results: Vec<DesignResult>,
    /// The conventions the numbers depend on.
    pub conventions: Conventions,
    /// Designs evaluated.
    pub evaluations: usize,
}

impl StudyKind for Evaluate {
    const NAME: &'static str = "evaluate";
    type File = EvaluateFile;
    type Output = EvaluateOutput;

    fn validate(f: EvaluateFile, ctx: &Ctx) -> Result<Self, StudyError> {
        let vehicle = f.vehicle.resolve(ctx)?;
        let road = f.road.resolve(ctx)?;
        let grid = f.model.grid.resolve(ctx)?;
        let model = frequency_model(vehicle, road, grid, f.model.blend.blend(), ctx)?;
        Ok(Self {
            designs: resolve_list(&f.designs, ctx)?,
            model,
            header: Header::new(f.description, f.plots),
        })
    }

    fn header(&self) -> &Header {
        &self.header
    }

    fn run(&self, _env: &Env) -> anyhow::Result<EvaluateOutput> {
        let results = self
            .designs
            .iter()
            .map(|&design| match self.model.evaluate(&design) {
                Ok(m) => DesignResult::Evaluated {
                    design,
                    traditional: m.traditional,
                    hvrs: m.hvrs,
                    hvrs_linear: m.hvrs_linear,
                },
                Err(e) => DesignResult::Infeasible {
                    design,
                    infeasible: e.to_string(),
                },
            })
            .collect();
        Ok(EvaluateOutput {
            results,
            conventions: Conventions::of(&self.model),
            evaluations: self.designs.len(),
        })
    }

    fn evaluations(&self, out: &EvaluateOutput) -> usize {
        out.evaluations
    }

    fn summary(&self, out: &EvaluateOutput) -> String {
        let mut s = format!(
            "{:>4} {:>6} {:>6} {:>7} {:>6} {:>6} | {:>9} {:>9} {:>9} | {:>8} {:>8}\n",
            "#",
            "delta",
            "chi",
            "vsigma",
            "u_h",
            "xi",
            "P_trad W",
            "P_hvrs W",
            "P_lin W",
            "a_trad",
            "a_hvrs"
        );
        for (i, r) in out.results.iter().enumerate() {
            let (DesignResult::Evaluated { design: d, .. }
            | DesignResult::Infeasible { design: d, .. }) = r;
            let head = format!(
                "{:>4} {:>6.3} {:>6.3} {:>7.4} {:>6.3} {:>6.3}",
                i,
                d.delta(),
                d.chi(),
                d.varsigma(),
                d.u_h(),
                d.xi()
            );
            match r {
                DesignResult::Evaluated {
                    traditional,
                    hvrs,
                    hvrs_linear,
                    ..
                } => s.push_str(&format!(
                    "{head} | {:>9.1} {:>9.1} {:>9.1} | {:>8.4} {:>8.4}\n",
                    traditional.power_total,
                    hvrs.power_total,
                    hvrs_linear.power_total,
                    traditional.accel_rms,
                    hvrs.accel_rms
                )),
                DesignResult::Infeasible { infeasible, .. } => {
                    s.push_str(&format!("{head} | infeasible: {infeasible}\n"))
                }
            }
        }
        s
    }

    /// The first design's frequency responses and powers against speed.
    fn charts(&self, _out: &EvaluateOutput) -> anyhow::Result<Vec<Figure>> {
        match self.designs.first() {
            Some(d) => design_charts(&self.model, d),
            None => Ok(Vec::new()),
        }
    }
}
