//! `"kind": "hello"`: the HVRS car's total power of each design (the
//! "add a study kind" recipe done once).

use crate::error::StudyError;
use crate::study::designs::{DesignFile, resolve_list};
use crate::study::{Ctx, Env, Sharding, StudyKind};
use serde::{Deserialize, Serialize};
use suspension::{Design, FrequencyModel};

/// The file: its own keys only.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HelloFile {
    /// The designs.
    designs: Vec<DesignFile>,
}

/// The study.
#[derive(Debug)]
pub struct Hello {
    designs: Vec<Design>,
}

/// The result's fields after its rows.
#[derive(Debug, Serialize)]
pub struct HelloOutput {
    /// Designs evaluated.
    evaluations: usize,
}

impl StudyKind for Hello {
    const NAME: &'static str = "hello";
    const SHARDING: Sharding = Sharding::Rows("power_total");
    type File = HelloFile;
    type Output = HelloOutput;

    fn validate(f: HelloFile, ctx: &Ctx) -> Result<Self, StudyError> {
        Ok(Self {
            designs: resolve_list(&f.designs, ctx)?,
        })
    }

    fn work_len(&self) -> usize {
        self.designs.len()
    }

    fn run(&self, env: &Env) -> anyhow::Result<HelloOutput> {
        let model = FrequencyModel::paper()?;
        let range = env.range(self.designs.len());
        env.doc.begin_rows("power_total")?;
        for d in &self.designs[range.clone()] {
            env.doc.row(&model.evaluate(d)?.hvrs.power_total)?;
        }
        env.doc.end_rows()?;
        Ok(HelloOutput {
            evaluations: range.len(),
        })
    }

    fn evaluations(&self, out: &HelloOutput) -> usize {
        out.evaluations
    }

    fn summary(&self, out: &HelloOutput) -> String {
        format!("{} designs evaluated", out.evaluations)
    }
}
