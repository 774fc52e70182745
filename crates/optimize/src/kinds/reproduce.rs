//! `"kind": "reproduce"`: every number of the paper beside ours (the table
//! itself is [`crate::paper`]).

use super::evaluate::charts::design_figures;
use super::evaluate::responses::Responses;
use crate::error::StudyError;
use crate::paper::{Reproduction, Row, reproduce};
use crate::study::{Ctx, Env, Extras, Figure, StudyKind};
use serde::{Deserialize, Serialize};
use suspension::{Design, FrequencyModel};

/// The file: no keys besides the common ones.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReproduceFile {}

/// The study.
#[derive(Debug)]
pub struct Reproduce {}

/// The result.
#[derive(Debug, Serialize)]
pub struct ReproduceOutput {
    /// Every number, in paper order.
    pub rows: Vec<Row>,
    /// Rows whose status is reproduced.
    pub reproduced: usize,
    /// Rows in all.
    pub total: usize,
    #[serde(skip)]
    table: Reproduction,
}

impl StudyKind for Reproduce {
    const NAME: &'static str = "reproduce";
    const MARKDOWN: bool = true;
    type File = ReproduceFile;
    type Output = ReproduceOutput;

    fn validate(_file: ReproduceFile, _ctx: &Ctx) -> Result<Self, StudyError> {
        Ok(Self {})
    }

    fn run(&self, _env: &Env) -> anyhow::Result<ReproduceOutput> {
        let table = reproduce()?;
        Ok(ReproduceOutput {
            rows: table.rows.clone(),
            reproduced: table.reproduced(),
            total: table.rows.len(),
            table,
        })
    }

    fn evaluations(&self, _out: &ReproduceOutput) -> usize {
        0
    }

    fn summary(&self, out: &ReproduceOutput) -> String {
        out.table.text()
    }

    fn charts(&self, _out: &ReproduceOutput) -> anyhow::Result<Vec<Figure>> {
        let responses = Responses::of(&FrequencyModel::paper()?, &Design::paper())?;
        Ok(design_figures(&responses, ""))
    }

    fn extras(&self, out: &ReproduceOutput, _env: &Env) -> Extras {
        Extras {
            markdown: Some(out.table.markdown()),
            csv: None,
        }
    }
}
