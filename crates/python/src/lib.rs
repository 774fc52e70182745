//! `hvrs._hvrs`: the compiled half of the `hvrs` Python package (the
//! Python half, `python/hvrs/`, re-exports it and adds `hvrs.pymoo`).
//!
//! Everything numerical is the `optimize` library's: [`optimize::batch`]
//! evaluates arrays of designs as the `evaluate` kind does, and runs studies
//! and search problems as the CLI does. This crate only moves values across:
//! numpy arrays are read in place (any strides, no copy) and results are
//! handed over as new arrays without a copy; dicts become the study file's
//! JSON; the GIL is released while Rust works, on the rayon pool (or one of
//! `threads` workers), and the calling thread watches for Ctrl-C, which
//! stops the work between chunks and raises `KeyboardInterrupt`.

use numpy::ndarray::{Array2, ArrayView1, ArrayView2};
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use optimize::batch::{self, Batch, VARIABLES};
use optimize::error::StudyError as Invalid;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

pyo3::create_exception!(
    hvrs,
    StudyError,
    PyValueError,
    "A study, its keys or an argument the study format refuses: the CLI's message, one line per \
     error, each naming the field by its path (`road.speed_kmh`, `designs[3].xi`); `fields` lists \
     those paths."
);

/// A study error as Python's [`StudyError`], with the CLI's lines: each
/// error's `file: field: message (got value)` (`with_file`), or without the
/// file's name (a dict or keyword arguments have none).
fn study_error(py: Python<'_>, e: &Invalid, with_file: bool) -> PyErr {
    let lines: Vec<String> = match e {
        Invalid::Many(v) => v.iter().map(|e| line(e, with_file)).collect(),
        e => vec![line(e, with_file)],
    };
    let err = StudyError::new_err(lines.join("\n"));
    let _ = err.value(py).setattr("fields", batch::fields(e));
    err
}

fn line(e: &Invalid, with_file: bool) -> String {
    if with_file {
        e.to_string()
    } else {
        batch::without_path(e)
    }
}

fn invalid(py: Python<'_>, field: &str, message: &str, got: String) -> PyErr {
    let e = Invalid::Value {
        path: PathBuf::new(),
        field: field.into(),
        message: message.into(),
        got,
    };
    study_error(py, &e, false)
}

/// Runs `work` with the GIL released, on a thread of its own, while this
/// thread checks for Python's signals every 50 ms: on Ctrl-C (or any signal
/// handler that raises) `work`'s stop flag is set, `work` is awaited, and
/// the handler's exception (`KeyboardInterrupt`) is returned with what
/// `work` returned.
fn watched<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> T + Send,
) -> (T, Option<PyErr>) {
    let stop = AtomicBool::new(false);
    py.detach(|| {
        std::thread::scope(|s| {
            let (done, finished) = std::sync::mpsc::channel::<()>();
            let stop = &stop;
            let worker = s.spawn(move || {
                let out = work(stop);
                let _ = done.send(());
                out
            });
            let mut raised = None;
            while let Err(std::sync::mpsc::RecvTimeoutError::Timeout) =
                finished.recv_timeout(Duration::from_millis(50))
            {
                if raised.is_none()
                    && let Err(e) = Python::attach(|py| py.check_signals())
                {
                    stop.store(true, Ordering::SeqCst);
                    raised = Some(e);
                }
            }
            match worker.join() {
                Ok(out) => (out, raised),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        })
    })
}

/// `threads` as given: at least one worker, or none given (every core).
fn check_threads(py: Python<'_>, threads: Option<usize>) -> PyResult<()> {
    match threads {
        Some(0) => Err(invalid(py, "threads", "must be at least 1", "0".into())),
        _ => Ok(()),
    }
}

/// `work` on `threads` workers (a pool of its own), or on rayon's global
/// pool (every core); the pool's error if it cannot start.
fn on_threads<T: Send>(
    threads: Option<usize>,
    work: impl FnOnce() -> T + Send,
) -> Result<T, String> {
    match threads {
        None => Ok(work()),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(|pool| pool.install(work))
            .map_err(|e| format!("starting {n} worker threads: {e}")),
    }
}

/// A Python value as the JSON a study file would hold (dicts, lists and
/// tuples, str, bool, int, finite float, None; numpy arrays and scalars by
/// their `tolist()`; paths as strings); errors name the value's field.
fn to_json(
    v: &Bound<'_, PyAny>,
    field: &str,
) -> Result<serde_json::Value, (String, String, String)> {
    use serde_json::Value;
    let bad = |message: &str| (field.to_string(), message.to_string(), describe(v));
    if v.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if v.is_instance_of::<PyInt>() {
        if let Ok(i) = v.extract::<i64>() {
            return Ok(i.into());
        }
        return v
            .extract::<u64>()
            .map(Value::from)
            .map_err(|_| bad("is too large a whole number"));
    }
    if let Ok(x) = v.cast::<PyFloat>() {
        let x = x.value();
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| bad("must be a finite number"));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Value::String(s.to_string()));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut object = serde_json::Map::new();
        for (k, item) in d.iter() {
            let Ok(key) = k.cast::<PyString>() else {
                return Err(bad("has a key that is not a string"));
            };
            let key = key.to_string();
            let at = if field.is_empty() {
                key.clone()
            } else {
                format!("{field}.{key}")
            };
            object.insert(key, to_json(&item, &at)?);
        }
        return Ok(Value::Object(object));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in v.try_iter().map_err(|_| bad("cannot be read"))?.enumerate() {
            let item = item.map_err(|_| bad("cannot be read"))?;
            items.push(to_json(&item, &format!("{field}[{i}]"))?);
        }
        return Ok(Value::Array(items));
    }
    if let Ok(plain) = v.call_method0("tolist") {
        return to_json(&plain, field);
    }
    if let Ok(path) = v.call_method0("__fspath__") {
        return to_json(&path, field);
    }
    if let Ok(items) = v.call_method0("items") {
        let d = PyDict::new(v.py());
        for pair in items.try_iter().map_err(|_| bad("cannot be read"))? {
            let (k, item): (Bound<'_, PyAny>, Bound<'_, PyAny>) = pair
                .and_then(|p| p.extract())
                .map_err(|_| bad("cannot be read"))?;
            d.set_item(k, item).map_err(|_| bad("cannot be read"))?;
        }
        return to_json(d.as_any(), field);
    }
    Err(bad(
        "cannot be written in a study file (a dict, list, str, number, bool or None)",
    ))
}

fn describe(v: &Bound<'_, PyAny>) -> String {
    let repr = v.repr().map(|r| r.to_string()).unwrap_or_default();
    let first = repr.lines().next().unwrap_or_default().trim();
    let mut short: String = first.chars().take(60).collect();
    if short.len() < repr.len() {
        short.push('…');
    }
    let kind = v
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_default();
    format!("{short} of type {kind}")
}

fn json_of(py: Python<'_>, v: &Bound<'_, PyAny>, field: &str) -> PyResult<serde_json::Value> {
    to_json(v, field)
        .map_err(|(f, m, got)| invalid(py, if f.is_empty() { "(top level)" } else { &f }, &m, got))
}

/// A JSON value as Python objects (dicts keep the document's order).
fn to_python<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(a) => {
            let list = PyList::empty(py);
            for item in a {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, item) in o {
                d.set_item(k, to_python(py, item)?)?;
            }
            d.into_any()
        }
    })
}

fn serialised<'py, T: serde::Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(v).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    to_python(py, &value)
}

/// A study given as a dict (its JSON text; no file) or a path (the file's
/// text and path, named in messages as the CLI names it).
struct StudyText {
    text: String,
    path: PathBuf,
    from_file: bool,
}

impl StudyText {
    fn of(py: Python<'_>, study: &Bound<'_, PyAny>) -> PyResult<Self> {
        let is_path = study.is_instance_of::<PyString>() || study.hasattr("__fspath__")?;
        if is_path {
            let path: PathBuf = study.extract()?;
            let text = std::fs::read_to_string(&path).map_err(|e| {
                study_error(
                    py,
                    &Invalid::Read {
                        path: path.clone(),
                        source: e,
                    },
                    true,
                )
            })?;
            return Ok(Self {
                text,
                path,
                from_file: true,
            });
        }
        let value = json_of(py, study, "")?;
        if !value.is_object() {
            return Err(invalid(
                py,
                "(top level)",
                "a study must be a dict (or the path of a study file)",
                describe(study),
            ));
        }
        Ok(Self {
            text: value.to_string(),
            path: PathBuf::from("study"),
            from_file: false,
        })
    }

    fn error(&self, py: Python<'_>, e: &Invalid) -> PyErr {
        study_error(py, e, self.from_file)
    }
}

/// The five design variables of n designs, read in place.
enum Designs<'a> {
    /// An (n, 5) array, any strides.
    Matrix(ArrayView2<'a, f64>),
    /// Five columns, each n values or one for every design.
    Columns([Column<'a>; 5]),
}

#[derive(Clone, Copy)]
enum Column<'a> {
    Values(ArrayView1<'a, f64>),
    Every(f64),
}

impl Designs<'_> {
    fn get(&self, i: usize) -> [f64; 5] {
        match self {
            Designs::Matrix(a) => [a[[i, 0]], a[[i, 1]], a[[i, 2]], a[[i, 3]], a[[i, 4]]],
            Designs::Columns(c) => c.map(|c| match c {
                Column::Values(v) => v[i],
                Column::Every(x) => x,
            }),
        }
    }
}

/// The arrays `designs` holds: itself when it is a float64 array (or each
/// column when it is a mapping of the five names), else `numpy.asarray(x,
/// dtype=float64)` of it (a copy only when the input is not float64).
enum Held<'py> {
    Matrix(PyReadonlyArray2<'py, f64>),
    Columns(Vec<(PyReadonlyArray1<'py, f64>, bool)>),
}

fn float_array<'py>(py: Python<'py>, v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", np.getattr("float64")?)?;
    np.call_method("asarray", (v,), Some(&kwargs))
}

fn shape_words(a: &Bound<'_, PyAny>) -> String {
    a.getattr("shape")
        .and_then(|s| s.repr())
        .map(|s| format!("an array of shape {s}"))
        .unwrap_or_else(|_| describe(a))
}

fn hold<'py>(py: Python<'py>, designs: &Bound<'py, PyAny>) -> PyResult<Held<'py>> {
    const WANT: &str = "must be a float64 array of shape (n, 5) (delta, chi, varsigma, u_h, xi) or a dict of the five variables' arrays";
    let is_mapping = designs.is_instance_of::<PyDict>()
        || (designs.hasattr("keys")? && designs.cast::<numpy::PyUntypedArray>().is_err());
    if is_mapping {
        let mut columns = Vec::with_capacity(5);
        for name in VARIABLES {
            let column = designs.get_item(name).map_err(|_| {
                invalid(
                    py,
                    &format!("designs.{name}"),
                    "is missing (a dict of designs needs delta, chi, varsigma, u_h and xi)",
                    "nothing".into(),
                )
            })?;
            let array = match column.extract::<PyReadonlyArray1<'py, f64>>() {
                Ok(a) => a,
                Err(_) => {
                    let a = float_array(py, &column).map_err(|_| {
                        invalid(
                            py,
                            &format!("designs.{name}"),
                            "must be numbers",
                            describe(&column),
                        )
                    })?;
                    match a.getattr("ndim")?.extract::<usize>()? {
                        0 => {
                            let one = a.call_method1("reshape", (1,))?;
                            columns.push((one.extract::<PyReadonlyArray1<'py, f64>>()?, true));
                            continue;
                        }
                        1 => a.extract::<PyReadonlyArray1<'py, f64>>()?,
                        _ => {
                            return Err(invalid(
                                py,
                                &format!("designs.{name}"),
                                "must be one value or a 1-D array of values",
                                shape_words(&a),
                            ));
                        }
                    }
                }
            };
            columns.push((array, false));
        }
        return Ok(Held::Columns(columns));
    }
    if let Ok(a) = designs.extract::<PyReadonlyArray2<'py, f64>>() {
        return check_matrix(py, a, designs);
    }
    let a =
        float_array(py, designs).map_err(|_| invalid(py, "designs", WANT, describe(designs)))?;
    match a.extract::<PyReadonlyArray2<'py, f64>>() {
        Ok(m) => check_matrix(py, m, &a),
        Err(_) => Err(invalid(py, "designs", WANT, shape_words(&a))),
    }
}

fn check_matrix<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    original: &Bound<'py, PyAny>,
) -> PyResult<Held<'py>> {
    if a.shape()[1] != 5 {
        return Err(invalid(
            py,
            "designs",
            "must have five columns (delta, chi, varsigma, u_h, xi)",
            shape_words(original),
        ));
    }
    Ok(Held::Matrix(a))
}

impl<'py> Held<'py> {
    /// The designs as views, and how many there are.
    fn designs(&self, py: Python<'py>) -> PyResult<(usize, Designs<'_>)> {
        match self {
            Held::Matrix(a) => Ok((a.shape()[0], Designs::Matrix(a.as_array()))),
            Held::Columns(c) => {
                let mut n = None;
                for ((a, every), name) in c.iter().zip(VARIABLES) {
                    let len = a.len();
                    match n {
                        _ if *every => {}
                        None => n = Some((len, name)),
                        Some((m, first)) if m != len => {
                            return Err(invalid(
                                py,
                                &format!("designs.{name}"),
                                &format!("must have as many values as designs.{first} ({m})"),
                                format!("{len} values"),
                            ));
                        }
                        Some(_) => {}
                    }
                }
                let columns = [0, 1, 2, 3, 4].map(|j| {
                    let (a, every) = &c[j];
                    let v = a.as_array();
                    if *every {
                        Column::Every(v[0])
                    } else {
                        Column::Values(v)
                    }
                });
                Ok((n.map_or(1, |(n, _)| n), Designs::Columns(columns)))
            }
        }
    }
}

/// Evaluates designs: every reported metric of the traditional suspension,
/// the HVRS under the blend and the unblended HVRS, as the CLI's
/// `evaluate` kind does (see `hvrs/_hvrs.pyi` for the full description).
#[pyfunction]
// `blend` defaults to "velocity" (the study file's default; None says the
// same), as the text signature shows.
#[pyo3(
    signature = (designs, *, metrics=None, blend=None, road=None, vehicle=None, spectrum=None, scenarios=None, threads=None),
    text_signature = "(designs, *, metrics=None, blend='velocity', road=None, vehicle=None, spectrum=None, scenarios=None, threads=None)"
)]
#[allow(clippy::too_many_arguments)]
fn evaluate<'py>(
    py: Python<'py>,
    designs: &Bound<'py, PyAny>,
    metrics: Option<&Bound<'py, PyAny>>,
    blend: Option<&Bound<'py, PyAny>>,
    road: Option<&Bound<'py, PyAny>>,
    vehicle: Option<&Bound<'py, PyAny>>,
    spectrum: Option<&Bound<'py, PyAny>>,
    scenarios: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut keys = serde_json::Map::new();
    for (name, v) in [
        ("metrics", metrics),
        ("blend", blend),
        ("road", road),
        ("vehicle", vehicle),
        ("spectrum", spectrum),
        ("scenarios", scenarios),
    ] {
        if let Some(v) = v.filter(|v| !v.is_none()) {
            keys.insert(name.into(), json_of(py, v, name)?);
        }
    }
    let text = serde_json::Value::Object(keys).to_string();
    let batch = Batch::from_text(&text, Path::new("hvrs.evaluate"))
        .map_err(|e| study_error(py, &e, false))?;
    check_threads(py, threads)?;
    let held = hold(py, designs)?;
    let (n, designs) = held.designs(py)?;
    let (out, raised) = watched(py, |stop| {
        on_threads(threads, || batch.evaluate(n, |i| designs.get(i), stop))
    });
    if let Some(e) = raised {
        return Err(e);
    }
    let out = out
        .map_err(PyRuntimeError::new_err)?
        .map_err(|e| PyKeyboardInterrupt::new_err(e.to_string()))?;
    evaluated(py, &batch, out)
}

/// Values of one row per design (or, with scenarios, one column per
/// scenario) as a new array, without a copy.
fn rows_array<'py, T: numpy::Element>(
    py: Python<'py>,
    values: Vec<T>,
    n: usize,
    k: usize,
) -> PyResult<Bound<'py, PyAny>> {
    if k == 1 {
        return Ok(values.into_pyarray(py).into_any());
    }
    Array2::from_shape_vec((n, k), values)
        .map(|a| a.into_pyarray(py).into_any())
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// An evaluation as the dict `hvrs.evaluate` returns.
fn evaluated<'py>(
    py: Python<'py>,
    batch: &Batch,
    out: batch::Evaluated,
) -> PyResult<Bound<'py, PyDict>> {
    let (n, k) = (out.designs, out.per_design);
    let d = PyDict::new(py);
    let reported = batch.metrics().reported();
    d.set_item("kind", "evaluate")?;
    d.set_item("metrics", reported.metrics.clone())?;
    d.set_item("units", serialised(py, &reported.units)?)?;
    let meaning = PyDict::new(py);
    for (name, words) in batch::SECTIONS {
        meaning.set_item(name, words)?;
    }
    d.set_item("sections", meaning)?;
    if k > 1 || !batch.scenarios().is_empty() {
        d.set_item("scenarios", serialised(py, &batch.scenarios())?)?;
    }
    for section in out.sections {
        let s = PyDict::new(py);
        for (metric, values) in section.values {
            s.set_item(metric.name(), rows_array(py, values, n, k)?)?;
        }
        d.set_item(section.name, s)?;
    }
    d.set_item("failed", rows_array(py, out.failed, n, k)?)?;
    let infeasible = PyDict::new(py);
    for (row, reason) in out.reasons {
        if k == 1 {
            infeasible.set_item(row, reason)?;
        } else {
            infeasible.set_item((row / k, row % k), reason)?;
        }
    }
    d.set_item("infeasible", infeasible)?;
    d.set_item("evaluations", n * k)?;
    d.set_item("conventions", serialised(py, &batch.conventions())?)?;
    Ok(d)
}

/// Issues a Python `UserWarning` (the CLI's `warning:` and `note:` lines).
fn warn(py: Python<'_>, message: &str) -> PyResult<()> {
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    PyErr::warn(py, &py.get_type::<PyUserWarning>(), &text, 2)
}

/// Runs a study as the CLI does and returns its result document (see
/// `hvrs/_hvrs.pyi`).
#[pyfunction]
#[pyo3(signature = (study, *, seed=None, threads=None, progress=false))]
fn run<'py>(
    py: Python<'py>,
    study: &Bound<'py, PyAny>,
    seed: Option<u64>,
    threads: Option<usize>,
    progress: bool,
) -> PyResult<Bound<'py, PyAny>> {
    check_threads(py, threads)?;
    let given = StudyText::of(py, study)?;
    let parsed =
        optimize::kinds::parse(&given.text, &given.path).map_err(|e| given.error(py, &e))?;
    for w in parsed.warnings() {
        warn(py, &format!("{}: {w}", given.path.display()))?;
    }
    if seed.is_some() && !parsed.seeded() {
        warn(
            py,
            &format!(
                "seed has no effect: {} studies draw no random numbers",
                parsed.kind()
            ),
        )?;
    }
    let opts = optimize::RunOptions {
        quiet: !progress,
        seed,
        csv: false,
        shard: None,
    };
    let (text, raised) = watched(py, |stop| {
        on_threads(threads, || {
            batch::run_stoppable(parsed.as_ref(), &given.text, &given.path, opts, stop)
                .map(|o| o.text().map(str::to_owned))
        })
    });
    let text = match text.map_err(PyRuntimeError::new_err)? {
        Ok(Some(text)) => text,
        Ok(None) => return Err(PyRuntimeError::new_err("the run wrote no document")),
        Err(e) => {
            if let Some(raised) = raised {
                return Err(raised);
            }
            return Err(match e.downcast_ref::<Invalid>() {
                Some(s) => given.error(py, s),
                None => PyRuntimeError::new_err(format!("{e:#}")),
            });
        }
    };
    let doc = py.import("json")?.call_method1("loads", (text,))?;
    if let Some(raised) = raised {
        // Ctrl-C: the run stopped and wrote what it had ("complete":
        // false), which the exception carries.
        let _ = raised.value(py).setattr("result", &doc);
        return Err(raised);
    }
    Ok(doc)
}

/// The JSON Schema of study files (every kind), as `optimize schema` prints it.
#[pyfunction]
fn schema(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    to_python(py, &optimize::kinds::schema())
}

/// A pareto or optimise study's problem for a peer optimiser: its free
/// variables and bounds, objectives (minimised) and constraint rows g ≤ 0
/// (see `hvrs/_hvrs.pyi`).
#[pyclass(module = "hvrs._hvrs", frozen)]
struct SearchProblem {
    inner: batch::SearchProblem,
    text: String,
    path: PathBuf,
    from_file: bool,
}

impl SearchProblem {
    fn from_study(py: Python<'_>, given: StudyText) -> PyResult<Self> {
        let inner =
            batch::search_problem(&given.text, &given.path).map_err(|e| given.error(py, &e))?;
        Ok(Self {
            inner,
            text: given.text,
            path: given.path,
            from_file: given.from_file,
        })
    }

    fn rows(&self) -> usize {
        self.inner.problem().constraint_rows().count()
    }
}

#[pymethods]
impl SearchProblem {
    #[new]
    fn new(py: Python<'_>, study: &Bound<'_, PyAny>) -> PyResult<Self> {
        Self::from_study(py, StudyText::of(py, study)?)
    }

    /// Rebuilds a problem from its study's text (what pickling stores).
    #[staticmethod]
    fn _from_text(py: Python<'_>, text: String, path: PathBuf, from_file: bool) -> PyResult<Self> {
        Self::from_study(
            py,
            StudyText {
                text,
                path,
                from_file,
            },
        )
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let rebuild = py.get_type::<SearchProblem>().getattr("_from_text")?;
        PyTuple::new(
            py,
            [
                rebuild,
                PyTuple::new(
                    py,
                    [
                        self.text.clone().into_pyobject(py)?.into_any(),
                        self.path.clone().into_pyobject(py)?.into_any(),
                        PyBool::new(py, self.from_file).to_owned().into_any(),
                    ],
                )?
                .into_any(),
            ],
        )
    }

    /// The study's kind: "pareto" or "optimise".
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind
    }

    /// Number of free variables.
    #[getter]
    fn n_var(&self) -> usize {
        self.inner.problem().dim()
    }

    /// Number of objectives.
    #[getter]
    fn n_obj(&self) -> usize {
        self.inner.problem().objectives.len()
    }

    /// Number of constraint rows (g ≤ 0 where a row holds).
    #[getter]
    fn n_ieq_constr(&self) -> usize {
        self.rows()
    }

    /// The free variables' names, in order.
    #[getter]
    fn variables(&self) -> Vec<&'static str> {
        self.inner.variables()
    }

    /// Lower bounds of the free variables.
    #[getter]
    fn xl(&self) -> Vec<f64> {
        pareto_bounds(&self.inner).0
    }

    /// Upper bounds of the free variables.
    #[getter]
    fn xu(&self) -> Vec<f64> {
        pareto_bounds(&self.inner).1
    }

    /// The objectives' metric names, in order.
    #[getter]
    fn objectives(&self) -> Vec<&'static str> {
        self.inner.space.objective_names()
    }

    /// Each constraint row in words (metric, limit, unit, model, scenario).
    #[getter]
    fn constraints(&self) -> Vec<String> {
        self.inner.constraint_rows()
    }

    /// The constraint rows, in order: each a dict of `metric`, `max` (its
    /// SI limit), `model` ("model": the study's, with its blend; "linear":
    /// the unblended linear model) and `scenario` (None without scenarios).
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        serialised(py, &self.inner.limits())
    }

    /// The variables no objective or constraint depends on, fixed at their
    /// range's midpoint (the study's warning says so).
    #[getter]
    fn inert(&self) -> Vec<&'static str> {
        self.inner.space.inert.clone()
    }

    /// The conventions the numbers depend on (grid, road, blend and its M,
    /// vehicle, spectrum, configuration), as in the study's result.
    #[getter]
    fn conventions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        serialised(py, &self.inner.space.conventions())
    }

    /// The traditional reference the relative limits are taken on.
    #[getter]
    fn reference<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        serialised(py, &self.inner.space.reference)
    }

    /// Objectives F (n, n_obj) and constraint values G (n, n_ieq_constr) of
    /// the points `x` (n, n_var), in parallel with the GIL released.
    #[pyo3(signature = (x, *, threads=None))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        check_threads(py, threads)?;
        let held = points(py, x, self.n_var())?;
        let view = held.as_array();
        let n = view.shape()[0];
        let (no, ng) = (self.n_obj(), self.rows());
        let (mut f, mut g) = (vec![0.0; n * no], vec![0.0; n * ng]);
        let (out, raised) = watched(py, |stop| {
            on_threads(threads, || {
                self.inner
                    .evaluate(n, |i| view.row(i).to_vec(), &mut f, &mut g, stop)
            })
        });
        if let Some(e) = raised {
            return Err(e);
        }
        out.map_err(PyRuntimeError::new_err)?
            .map_err(|e| PyKeyboardInterrupt::new_err(e.to_string()))?;
        let shaped = |v: Vec<f64>, cols: usize| {
            Array2::from_shape_vec((n, cols), v)
                .map(|a| a.into_pyarray(py).into_any())
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))
        };
        Ok((shaped(f, no)?, shaped(g, ng)?))
    }

    /// The five design variables (n, 5) of the points `x` (n, n_var): the
    /// fixed ones filled in, in the order delta, chi, varsigma, u_h, xi.
    fn designs<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let held = points(py, x, self.n_var())?;
        let view = held.as_array();
        let n = view.shape()[0];
        let mut out = Vec::with_capacity(n * 5);
        for row in view.rows() {
            out.extend(self.inner.design(&row.to_vec()));
        }
        Array2::from_shape_vec((n, 5), out)
            .map(|a| a.into_pyarray(py).into_any())
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        format!(
            "SearchProblem({} study {}: variables {:?}, objectives {:?}, {} constraint rows)",
            self.inner.kind,
            self.path.display(),
            self.inner.variables(),
            self.inner.space.objective_names(),
            self.rows()
        )
    }
}

fn pareto_bounds(p: &batch::SearchProblem) -> (Vec<f64>, Vec<f64>) {
    pareto_search::Problem::bounds(p.problem())
        .into_iter()
        .unzip()
}

/// Points of a problem with `n_var` free variables: an (n, n_var) float64
/// array read in place, or converted (one point may be a 1-D array).
fn points<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    n_var: usize,
) -> PyResult<PyReadonlyArray2<'py, f64>> {
    let a = match x.extract::<PyReadonlyArray2<'py, f64>>() {
        Ok(a) => a,
        Err(_) => {
            let a =
                float_array(py, x).map_err(|_| invalid(py, "x", "must be numbers", describe(x)))?;
            let a = if a.getattr("ndim")?.extract::<usize>()? == 1 {
                a.call_method1("reshape", (1, -1))?
            } else {
                a
            };
            a.extract::<PyReadonlyArray2<'py, f64>>().map_err(|_| {
                invalid(
                    py,
                    "x",
                    &format!("must be an array of shape (n, {n_var})"),
                    shape_words(&a),
                )
            })?
        }
    };
    if a.shape()[1] != n_var {
        return Err(invalid(
            py,
            "x",
            &format!("must have {n_var} columns, one per free variable"),
            shape_words(x),
        ));
    }
    Ok(a)
}

/// The compiled module: `hvrs._hvrs`.
#[pymodule]
fn _hvrs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(schema, m)?)?;
    m.add_class::<SearchProblem>()?;
    m.add("StudyError", m.py().get_type::<StudyError>())?;
    m.add("VARIABLES", VARIABLES.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
