//! The `hvrs` Python package, as a user gets it: `pip install
//! ./crates/python` into a fresh virtual environment (maturin builds the
//! extension module), then its pytest suite (`crates/python/tests/*.py`:
//! `hvrs.evaluate` against the CLI's `evaluate` bit for bit, `hvrs.run`
//! against the CLI's JSON, a pymoo NSGA-II run the CLI confirms, study
//! errors, array layouts, Ctrl-C).
//!
//! The wheel is built in this test's own target directory and profile:
//! cargo releases its build lock before it runs tests, so maturin's cargo
//! reuses the workspace's compiled dependencies instead of building them
//! again (it compiles pyo3, rust-numpy and the module itself).
//!
//! Needs python3 with venv and pip (and PyPI for maturin, pytest and
//! numpy, unless the machine's Python has them: the environment sees the
//! system's packages; pip honours `PIP_CONSTRAINT`, which `.ci/run` sets to
//! its pins). `.ci/run` installs them and sets `HVRS_REQUIRE_PYTHON=1`, so
//! CI cannot skip it; elsewhere, without them, it says so on stderr and
//! passes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Instant;

fn required() -> bool {
    std::env::var_os("HVRS_REQUIRE_PYTHON").is_some()
}

/// Skips the test with a note, or fails it when Python is required.
fn skip(why: &str) {
    assert!(
        !required(),
        "HVRS_REQUIRE_PYTHON is set but {why}: the hvrs package cannot be tested"
    );
    eprintln!("skipped: {why}");
}

fn run(cmd: &mut Command) -> Option<Output> {
    cmd.output().ok()
}

fn ok(o: &Option<Output>) -> bool {
    o.as_ref().is_some_and(|o| o.status.success())
}

fn text(o: &Option<Output>) -> String {
    o.as_ref().map_or_else(String::new, |o| {
        format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        )
    })
}

/// This build's target directory and profile, from the test's own path
/// (`<target>/<profile dir>/deps/pytest-…`).
fn target_and_profile() -> (PathBuf, String) {
    let exe = std::env::current_exe().expect("the test knows its own path");
    let profile_dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("a test runs from <target>/<profile>/deps");
    let target = profile_dir
        .parent()
        .expect("a profile directory is inside the target directory")
        .to_path_buf();
    let name = profile_dir
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("release");
    let profile = if name == "debug" { "dev" } else { name };
    (target, profile.to_string())
}

#[test]
fn the_python_package_installs_and_passes_its_tests() {
    let python = std::env::var("HVRS_PYTHON").unwrap_or_else(|_| "python3".into());
    if !ok(&run(
        Command::new(&python).args(["-c", "import venv, ensurepip"])
    )) {
        return skip(&format!(
            "{python} with venv and ensurepip is not on this machine"
        ));
    }
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (target, profile) = target_and_profile();
    let profile_dir = target.join(if profile == "dev" { "debug" } else { &profile });
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| env!("CARGO").into());
    let timer = Instant::now();

    // The CLI the suite compares with: built by `cargo test --workspace`
    // already; built here when this package is tested alone.
    let optimize = profile_dir.join(format!("optimize{}", std::env::consts::EXE_SUFFIX));
    if !optimize.is_file() {
        let o = run(Command::new(&cargo)
            .args([
                "build",
                "--profile",
                &profile,
                "-p",
                "optimize",
                "--bin",
                "optimize",
            ])
            .env("CARGO_TARGET_DIR", &target)
            .current_dir(crate_dir));
        assert!(ok(&o), "building the optimize binary failed:\n{}", text(&o));
    }

    let dir = tempfile::tempdir().expect("a temporary directory");
    let venv = dir.path().join("venv");
    let o = run(Command::new(&python)
        .args(["-m", "venv", "--system-site-packages"])
        .arg(&venv));
    if !ok(&o) {
        return skip(&format!("{python} -m venv failed:\n{}", text(&o)));
    }
    let py = venv.join(if cfg!(windows) {
        "Scripts/python.exe"
    } else {
        "bin/python"
    });
    let pip = |args: &[&str]| {
        let mut c = Command::new(&py);
        c.args(["-m", "pip", "--disable-pip-version-check", "--no-input"])
            .args(args);
        c
    };
    let has = |module: &str| {
        ok(&run(
            Command::new(&py).args(["-c", &format!("import {module}")])
        ))
    };
    // maturin (the build backend, `[build-system]` in pyproject.toml) is
    // installed here rather than by pip's build isolation, so that a
    // machine without PyPI is told so (and skips) instead of failing in
    // the build, and the build uses the environment's pinned copy in CI.
    let missing: Vec<&str> = ["numpy", "pytest", "maturin"]
        .into_iter()
        .filter(|m| !has(m))
        .collect();
    if !missing.is_empty() {
        let o = run(pip(&["install", "--quiet"]).args(&missing));
        if !ok(&o) {
            return skip(&format!(
                "pip cannot install {} into a virtual environment:\n{}",
                missing.join(", "),
                text(&o)
            ));
        }
    }
    let ready = timer.elapsed().as_secs_f64();

    // The README's install line, into this build's target directory and
    // profile, with the environment's maturin: the backend runs the
    // `maturin` command, found in the environment's scripts or, when the
    // machine's Python provides it, in that Python's.
    let scripts = |python: &Path| {
        let o = run(Command::new(python).args([
            "-c",
            "import sysconfig; print(sysconfig.get_path('scripts'))",
        ]));
        o.filter(|o| o.status.success())
            .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()))
    };
    let path = std::env::join_paths(
        [scripts(&py), scripts(Path::new(&python))]
            .into_iter()
            .flatten()
            .chain(std::env::split_paths(
                &std::env::var_os("PATH").unwrap_or_default(),
            )),
    )
    .expect("PATH's folders can be joined again");
    let o = run(pip(&["install", "--quiet", "--no-build-isolation"])
        .arg(crate_dir)
        .env("PATH", path)
        .env("CARGO_TARGET_DIR", &target)
        .env("MATURIN_PEP517_ARGS", format!("--profile {profile}")));
    assert!(
        ok(&o),
        "pip install {} failed:\n{}",
        crate_dir.display(),
        text(&o)
    );
    let built = timer.elapsed().as_secs_f64();

    let o = run(Command::new(&py)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
        .arg(crate_dir.join("tests"))
        .env("HVRS_OPTIMIZE", &optimize)
        .env("PYTHONDONTWRITEBYTECODE", "1")
        .current_dir(dir.path()));
    let out = text(&o);
    eprintln!("{out}");
    eprintln!(
        "pytest.rs: environment {ready:.1} s, wheel built and installed {:.1} s, pytest {:.1} s",
        built - ready,
        timer.elapsed().as_secs_f64() - built
    );
    assert!(ok(&o), "the hvrs pytest suite failed:\n{out}");
    assert!(
        out.lines().any(|l| l.contains(" passed")),
        "pytest ran no test:\n{out}"
    );
}
