//! Pieces of the search kinds' results: named values, constraint states,
//! the CSV of a set of points.

use super::*;

impl Named {
    /// The objectives of a point by name.
    pub fn objectives(space: &DesignSpace, values: &[f64]) -> Self {
        Self(
            space
                .problem
                .objectives
                .iter()
                .zip(values)
                .map(|(m, v)| (m.name(), *v))
                .collect(),
        )
    }
}

/// The warning of a search whose model refused designs: how many, and the
/// first few with their free variables and the model's words (none when
/// every design was evaluated).
pub fn refused_warning(space: &DesignSpace, refused: &pareto_search::Refused) -> Option<String> {
    if refused.count == 0 {
        return None;
    }
    let names: Vec<&'static str> = space
        .problem
        .free()
        .into_iter()
        .map(|i| crate::problem::VARIABLES[i])
        .collect();
    let first: Vec<String> = refused
        .first
        .iter()
        .map(|f| {
            let at: Vec<String> = names
                .iter()
                .zip(&f.x)
                .map(|(k, v)| format!("{k} {v}"))
                .collect();
            format!("({}): {}", at.join(", "), f.error)
        })
        .collect();
    Some(format!(
        "the model refused {} design(s), left out of the search; the first {}: {}",
        refused.count,
        first.len(),
        first.join("; ")
    ))
}

/// A constraint's state at a point.
#[derive(Debug, Clone, Serialize)]
pub struct ConstraintState {
    /// Metric name.
    pub metric: &'static str,
    /// The scenario it is evaluated in (studies with scenarios).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scenario: Option<String>,
    /// The model it is evaluated in.
    pub model: ModelKind,
    /// Its value, SI.
    pub value: f64,
    /// Its limit, SI.
    pub max: f64,
    /// value ≤ max (to the feasibility tolerance).
    pub satisfied: bool,
}

impl ConstraintState {
    /// Every constraint of `space` at a point `e` with constraint values `g`
    /// (every scenario's, with scenarios).
    pub fn all(space: &DesignSpace, e: &crate::problem::Evaluated, g: &[f64]) -> Vec<Self> {
        space
            .problem
            .constraint_rows()
            .zip(g)
            .map(|(r, g)| Self {
                metric: r.constraint.metric.name(),
                scenario: r.case.map(|i| space.problem.scenarios[i].name.clone()),
                model: r.model,
                value: row_value(e, &r),
                max: r.constraint.max,
                satisfied: *g <= pareto_search::FEASIBILITY_TOL,
            })
            .collect()
    }
}

/// The value of a constraint row's metric at a point, SI.
pub fn row_value(e: &crate::problem::Evaluated, r: &crate::problem::Row) -> f64 {
    let (metrics, linear) = match r.case.and_then(|i| e.scenarios.get(i)) {
        Some(c) => (&c.metrics, c.linear.as_ref()),
        None => (&e.metrics, e.linear.as_ref()),
    };
    r.constraint.metric.get(match r.model {
        ModelKind::Linear => linear.unwrap_or(metrics),
        _ => metrics,
    })
}

/// A column name with its unit: `power_total_W`, `accel_rms_m_s2`,
/// `accel_avg_per_s`, `vdv_wk_m_s1_75`; ratios (unit 1) have none.
pub fn csv_column(name: &str, unit: &str) -> String {
    let suffix = match unit {
        "1" => "",
        "m/s^2" => "m_s2",
        "m/s^1.75" => "m_s1_75",
        "1/s" => "per_s",
        "s/m" => "s_per_m",
        u => u,
    };
    if suffix.is_empty() {
        name.to_string()
    } else {
        format!("{name}_{suffix}")
    }
}

/// What the columns of a search's CSV hold.
#[derive(Debug, Clone, Copy)]
pub struct CsvColumns<'a> {
    /// The metrics reported.
    pub set: &'a crate::study::metrics::MetricSet,
    /// The objectives written as `objective_<name>_<unit>` columns (a
    /// front's; a sweep has none): the result's objectives, aggregated over
    /// the scenarios as the study says.
    pub objectives: &'a [suspension::Metric],
    /// With scenarios: the metric columns hold each metric's largest value
    /// over them, and are named so (`worst_power_damper_W`).
    pub worst: bool,
}

impl CsvColumns<'_> {
    /// A metric column's name, `prefix` first (`linear_worst_accel_rms_m_s2`).
    fn metric(&self, prefix: &str, m: &suspension::Metric) -> String {
        format!(
            "{prefix}{}{}",
            if self.worst { "worst_" } else { "" },
            csv_column(m.name(), m.unit())
        )
    }
}

/// The CSV of evaluated points: the five variables, whether every
/// constraint holds in the study's model, the linear model and the time
/// domain (empty when not simulated), the objectives (a front's), the chosen
/// metrics, the same of the unblended model prefixed `linear_`, and with
/// `time` the time-domain metrics prefixed `time_domain_` (empty where a
/// point was not simulated); every metric column carries its unit
/// (`power_total_W`).
pub fn csv_of(
    rows: &[CsvPoint],
    verdicts: &[&crate::verdict::Verdict],
    cols: CsvColumns,
    time: Option<&[Option<&suspension::TimeMetrics>]>,
) -> String {
    let mut out = csv_header(cols, time.is_some());
    for (i, (p, v)) in rows.iter().zip(verdicts).enumerate() {
        let t = time.map(|t| t.get(i).copied().flatten());
        out.push_str(&csv_row(p, v, cols, t));
    }
    out
}

/// What a line of [`csv_of`] reads of a point: a sweep's evaluated point
/// or a front's reported one.
#[derive(Debug, Clone)]
pub struct CsvPoint<'a> {
    /// The design.
    pub design: &'a suspension::Design,
    /// Its objectives, SI (a front's; empty for a sweep's point).
    pub objectives: Vec<f64>,
    /// Every metric in the study's model.
    pub metrics: &'a Metrics,
    /// The unblended linear model's metrics.
    pub linear: Option<&'a Metrics>,
}

impl<'a> CsvPoint<'a> {
    /// An evaluated point's.
    pub fn of(p: &'a crate::problem::Point) -> Self {
        CsvPoint {
            design: &p.payload.design,
            objectives: p.objectives.clone(),
            metrics: &p.payload.metrics,
            linear: p.payload.linear.as_ref(),
        }
    }
}

/// A CSV cell: quoted when it holds a comma, a quote or a line break.
pub fn csv_cell(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The header line (with its newline) of `evaluate`'s and `simulate`'s
/// CSV: the scenario (when `scenario`), the five variables, why the model
/// refused the design (empty when it did not), then each of `metrics`
/// (name, unit) for each of `models`, named `<model>_<metric>_<unit>`.
pub fn design_csv_header(scenario: bool, models: &[&str], metrics: &[(&str, &str)]) -> String {
    let mut out = String::new();
    if scenario {
        out.push_str("scenario,");
    }
    out.push_str("delta,chi,varsigma,u_h,xi,infeasible");
    for model in models {
        for (name, unit) in metrics {
            out.push_str(&format!(",{model}_{}", csv_column(name, unit)));
        }
    }
    out.push('\n');
    out
}

/// One design's line (with its newline) as [`design_csv_header`] names the
/// columns: its scenario (when the study has scenarios: `scenario` is
/// `Some`), its variables, then the `width` values, or why it could not be
/// evaluated and `width` empty cells.
pub fn design_csv_row(
    scenario: Option<Option<&str>>,
    d: &suspension::Design,
    values: Result<Vec<f64>, &str>,
    width: usize,
) -> String {
    let mut out = String::new();
    if let Some(name) = scenario {
        out.push_str(&csv_cell(name.unwrap_or("")));
        out.push(',');
    }
    out.push_str(&format!(
        "{},{},{},{},{},",
        d.delta(),
        d.chi(),
        d.varsigma(),
        d.u_h(),
        d.xi()
    ));
    match values {
        Ok(v) => {
            for x in v {
                out.push_str(&format!(",{x}"));
            }
        }
        Err(why) => {
            out.push_str(&csv_cell(why));
            out.push_str(&",".repeat(width));
        }
    }
    out.push('\n');
    out
}

/// The columns a study with scenarios adds to its CSV (after the others),
/// per scenario in order: `<name>: feasible_model`, `<name>: feasible_linear`,
/// `<name>: feasible_time_domain` (with `time`) and each objective there.
pub fn scenario_csv_header(space: &DesignSpace, time: bool) -> String {
    let mut out = String::new();
    for (r, _) in &space.scenarios {
        let mut cols = vec!["feasible_model".to_string(), "feasible_linear".to_string()];
        if time {
            cols.push("feasible_time_domain".into());
        }
        cols.extend(
            space
                .problem
                .objectives
                .iter()
                .map(|m| csv_column(m.name(), m.unit())),
        );
        for c in cols {
            out.push(',');
            out.push_str(&csv_cell(&format!("{}: {c}", r.name)));
        }
    }
    out
}

/// One point's cells of [`scenario_csv_header`] (each with its leading comma).
pub fn scenario_csv_cells<'m>(
    space: &DesignSpace,
    metrics: impl Iterator<Item = &'m Metrics>,
    verdicts: &[crate::verdict::Verdict],
    time: bool,
) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    for (m, v) in metrics.zip(verdicts) {
        let _ = write!(out, ",{},{}", v.model.feasible, v.linear.feasible);
        if time {
            match &v.time_domain {
                Some(t) => {
                    let _ = write!(out, ",{}", t.feasible);
                }
                None => out.push(','),
            }
        }
        for o in &space.problem.objectives {
            let _ = write!(out, ",{}", o.get(m));
        }
    }
    out
}

/// `csv` with `header` appended to its first line and `rows[i]` to line i + 1.
pub fn csv_append(csv: &str, header: &str, rows: &[String]) -> String {
    let mut out = String::with_capacity(
        csv.len() + header.len() + rows.iter().map(String::len).sum::<usize>(),
    );
    for (i, line) in csv.lines().enumerate() {
        out.push_str(line);
        out.push_str(if i == 0 {
            header
        } else {
            rows.get(i - 1).map_or("", String::as_str)
        });
        out.push('\n');
    }
    out
}

/// The header line of [`csv_of`] (with its newline).
pub fn csv_header(cols: CsvColumns, time: bool) -> String {
    let mut out = String::from(
        "delta,chi,varsigma,u_h,xi,feasible_model,feasible_linear,feasible_time_domain",
    );
    for m in cols.objectives {
        out.push_str(",objective_");
        out.push_str(&csv_column(m.name(), m.unit()));
    }
    for m in cols.set.metrics() {
        out.push(',');
        out.push_str(&cols.metric("", m));
    }
    for m in cols.set.metrics() {
        out.push(',');
        out.push_str(&cols.metric("linear_", m));
    }
    if time {
        for m in suspension::TimeMetric::ALL {
            out.push_str(",time_domain_");
            out.push_str(&csv_column(m.name(), m.unit()));
        }
    }
    out.push('\n');
    out
}

/// One point's line of [`csv_of`] (with its newline); `time` is
/// `Some(None)` for a point of a verified table that was not simulated.
pub fn csv_row(
    p: &CsvPoint,
    v: &crate::verdict::Verdict,
    cols: CsvColumns,
    time: Option<Option<&suspension::TimeMetrics>>,
) -> String {
    use std::fmt::Write;
    let d = p.design;
    let mut out = format!(
        "{},{},{},{},{},{},{},{}",
        d.delta(),
        d.chi(),
        d.varsigma(),
        d.u_h(),
        d.xi(),
        v.model.feasible,
        v.linear.feasible,
        v.time_domain
            .as_ref()
            .map_or(String::new(), |t| t.feasible.to_string())
    );
    for j in 0..cols.objectives.len() {
        match p.objectives.get(j) {
            Some(o) => {
                let _ = write!(out, ",{o}");
            }
            None => out.push(','),
        }
    }
    for m in cols.set.metrics() {
        let _ = write!(out, ",{}", m.get(p.metrics));
    }
    for m in cols.set.metrics() {
        match p.linear {
            Some(l) => {
                let _ = write!(out, ",{}", m.get(l));
            }
            None => out.push(','),
        }
    }
    if let Some(time) = time {
        for m in suspension::TimeMetric::ALL {
            match time {
                Some(t) => {
                    let _ = write!(out, ",{}", m.get(t));
                }
                None => out.push(','),
            }
        }
    }
    out.push('\n');
    out
}
