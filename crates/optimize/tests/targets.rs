//! Where results go: never onto an input (the study, a measured profile, a
//! shard), through a symbolic link, directly onto a device or FIFO (never
//! replacing it), to standard output for `-`; and Ctrl-C, once, twice at
//! once, and again later, leaving no temporary file behind.

use std::os::unix::fs::FileTypeExt;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

fn optimize(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_optimize"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs")
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Files in `dir` whose names look like a temporary result (`.<name>.<pid>.tmp`).
fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.') && n.ends_with(".tmp"))
        .collect()
}

/// A directory holding a copy of the evaluate study as `s.json`.
fn with_study() -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("studies/evaluate.json")).unwrap();
    std::fs::write(dir.path().join("s.json"), &text).unwrap();
    (dir, text)
}

/// The run is refused with one line naming the field, exit 2, and the
/// study (and every other file) is left as it was.
fn refused(o: &Output, field: &str, what: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(&format!("{field}: ")), "{field} in {err}");
    assert!(err.contains(what), "{what:?} in {err}");
    assert!(o.stdout.is_empty());
}

#[test]
fn out_onto_the_study_is_refused_however_spelt() {
    let (dir, text) = with_study();
    let d = dir.path();
    std::os::unix::fs::symlink("s.json", d.join("link.json")).unwrap();
    std::fs::hard_link(d.join("s.json"), d.join("hard.json")).unwrap();
    let abs = d.join("s.json");
    let up = format!("../{}/s.json", d.file_name().unwrap().to_string_lossy());
    for out in [
        "s.json",
        "./s.json",
        up.as_str(),
        "link.json",
        "hard.json",
        abs.to_str().unwrap(),
    ] {
        let o = optimize(&["s.json", "--out", out], d);
        refused(&o, "--out", "is the study file");
        assert_eq!(
            std::fs::read_to_string(d.join("s.json")).unwrap(),
            text,
            "{out}"
        );
        assert!(
            std::fs::symlink_metadata(d.join("link.json"))
                .unwrap()
                .file_type()
                .is_symlink()
        );
    }
    // The CSV beside the result, the Markdown table and a figure count too.
    std::fs::copy(repo().join("studies/paper.json"), d.join("p.json")).unwrap();
    let p = std::fs::read_to_string(d.join("p.json")).unwrap();
    let o = optimize(&["p.json", "--markdown", "./p.json"], d);
    refused(&o, "--markdown", "is the study file");
    std::fs::create_dir(d.join("figs")).unwrap();
    std::fs::hard_link(d.join("s.json"), d.join("figs/response.svg")).unwrap();
    let o = optimize(&["s.json", "--plots", "figs", "--out", "r.json"], d);
    refused(&o, "--plots", "is the study file");
    assert!(!d.join("r.json").exists(), "nothing written");
    std::fs::write(d.join("t.csv"), "keep").unwrap();
    std::fs::write(d.join("t.json"), &text).unwrap();
    let o = optimize(&["t.json", "--out", "t.csv"], d);
    refused(&o, "--out", "name it .json");
    assert_eq!(std::fs::read_to_string(d.join("p.json")).unwrap(), p);
    assert_eq!(std::fs::read_to_string(d.join("t.csv")).unwrap(), "keep");
}

#[test]
fn out_onto_a_measured_profile_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut profile = String::from("distance_m,elevation_m\n");
    for i in 0..=6000 {
        let x = i as f64 * 0.5;
        profile += &format!("{x},{}\n", 0.01 * (x * 0.7).sin() + 0.004 * (x * 3.1).cos());
    }
    std::fs::write(d.join("road.csv"), &profile).unwrap();
    let design = r#"{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}"#;
    let study = format!(
        r#"{{"kind": "simulate", "road": {{"speed_kmh": 60, "profile": "road.csv", "warmup_s": 2, "band_hz": [0.5, 40]}},
            "designs": [{design}]}}"#
    );
    std::fs::write(d.join("road.json"), &study).unwrap();
    // The result itself, and the CSV beside it.
    for out in ["road.csv", "./road.csv", "road.json"] {
        let o = optimize(&["road.json", "--out", out], d);
        let what = if out == "road.json" {
            "the study file"
        } else {
            "name it .json"
        };
        refused(&o, "--out", what);
    }
    std::fs::create_dir(d.join("sub")).unwrap();
    std::os::unix::fs::symlink("../road.csv", d.join("sub/r.csv")).unwrap();
    let o = optimize(&["road.json", "--out", "sub/r.json"], d);
    refused(&o, "--out", "is the measured profile \"road.csv\"");
    // In a scenario.
    std::fs::write(d.join("other.csv"), &profile).unwrap();
    let study = format!(
        r#"{{"kind": "simulate", "road": {{"speed_kmh": 60, "profile": "road.csv", "warmup_s": 2, "band_hz": [0.5, 40]}},
            "scenarios": [{{"name": "a"}}, {{"name": "b", "profile": "other.csv"}}],
            "designs": [{design}]}}"#
    );
    std::fs::write(d.join("sc.json"), &study).unwrap();
    let o = optimize(&["sc.json", "--out", "other.json"], d);
    refused(&o, "--out", "the measured profile \"other.csv\"");
    assert_eq!(
        std::fs::read_to_string(d.join("road.csv")).unwrap(),
        profile
    );
    assert_eq!(
        std::fs::read_to_string(d.join("other.csv")).unwrap(),
        profile
    );
    assert!(!d.join("other.json").exists());
}

#[test]
fn merge_out_onto_a_shard_is_refused() {
    let (dir, _) = with_study();
    let d = dir.path();
    for i in 0..2 {
        let o = optimize(
            &[
                "s.json",
                "--shard",
                &format!("{i}/2"),
                "--quiet",
                "--out",
                &format!("p{i}.json"),
            ],
            d,
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let before = std::fs::read(d.join("p1.json")).unwrap();
    std::fs::hard_link(d.join("p1.json"), d.join("h.json")).unwrap();
    for out in ["p1.json", "./p0.json", "h.json"] {
        let o = optimize(&["merge", "p0.json", "p1.json", "--out", out], d);
        refused(&o, "--out", "the merged result is the shard");
    }
    assert_eq!(std::fs::read(d.join("p1.json")).unwrap(), before);
    let o = optimize(&["merge", "p0.json", "p1.json", "--out", "m.json"], d);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_symlink_out_is_written_through_and_kept() {
    let (dir, _) = with_study();
    let d = dir.path();
    std::fs::create_dir(d.join("real")).unwrap();
    std::fs::write(d.join("real/r.json"), "old").unwrap();
    std::os::unix::fs::symlink("real/r.json", d.join("r.json")).unwrap();
    // A dangling link names the file to create.
    std::os::unix::fs::symlink("real/new.json", d.join("new.json")).unwrap();
    for out in ["r.json", "new.json"] {
        let o = optimize(&["s.json", "--quiet", "--out", out], d);
        assert!(o.status.success(), "{}", stderr(&o));
        let meta = std::fs::symlink_metadata(d.join(out)).unwrap();
        assert!(meta.file_type().is_symlink(), "{out}: the link is kept");
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("real").join(out)).unwrap())
                .unwrap();
        assert_eq!(v["kind"], "evaluate", "{out}");
    }
    assert!(temporaries(d).is_empty() && temporaries(&d.join("real")).is_empty());
}

#[test]
fn dash_is_standard_output_and_the_summary_goes_to_stderr() {
    let (dir, _) = with_study();
    let d = dir.path();
    let o = optimize(&["s.json", "--out", "-"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is the JSON");
    assert_eq!(v["kind"], "evaluate");
    assert!(stderr(&o).contains("wrote the result to standard output"));
    assert!(!d.join("-").exists() && !d.join("-.csv").exists());
    // A CSV has no place beside standard output: asked for, an error; a
    // kind that always writes one says it did not.
    let o = optimize(&["s.json", "--out", "-", "--format", "csv"], d);
    refused(&o, "--format", "give --out a file path");
    std::fs::write(
        d.join("sw.json"),
        r#"{"kind": "sweep", "variables": {"xi": [0.1, 0.6]}, "sweep": {"samples": 8}}"#,
    )
    .unwrap();
    let o = optimize(&["sw.json", "--out", "-"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["designs"].as_array().unwrap().len(), 8);
    assert!(
        stderr(&o).contains("note: no CSV table written"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_fifo_is_written_directly() {
    let (dir, _) = with_study();
    let d = dir.path();
    let fifo = d.join("f");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    // The reader, with a time limit: were the FIFO replaced, it would wait
    // for a writer forever.
    let (tx, rx) = std::sync::mpsc::channel();
    {
        let fifo = fifo.clone();
        std::thread::spawn(move || tx.send(std::fs::read(fifo).unwrap()));
    }
    let o = optimize(&["s.json", "--quiet", "--out", "f"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    let meta = std::fs::symlink_metadata(&fifo).unwrap();
    assert!(meta.file_type().is_fifo(), "the FIFO is not replaced");
    let got = rx
        .recv_timeout(Duration::from_secs(30))
        .expect("the result came through the FIFO");
    let v: serde_json::Value = serde_json::from_slice(&got).unwrap();
    assert_eq!(v["kind"], "evaluate");
    assert!(temporaries(d).is_empty());
    assert!(!d.join("f.csv").exists(), "no file beside a FIFO");
}

#[test]
fn a_full_device_is_an_error_naming_it_and_is_not_replaced() {
    let (dir, _) = with_study();
    let d = dir.path();
    // /dev/full's numbers (1, 7), in a directory of our own: never a real /dev entry.
    let full = d.join("full");
    let made = Command::new("mknod")
        .arg(&full)
        .args(["c", "1", "7"])
        .stderr(Stdio::null())
        .status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("note: skipped: mknod needs root (a character device like /dev/full)");
        return;
    }
    let o = optimize(&["s.json", "--out", "full"], d);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("full: cannot write") && err.contains("No space left"),
        "{err}"
    );
    assert!(!String::from_utf8_lossy(&o.stdout).contains("wrote"));
    let meta = std::fs::symlink_metadata(&full).unwrap();
    assert!(meta.file_type().is_char_device(), "the device node is kept");
    assert!(temporaries(d).is_empty());
    // A device like /dev/null takes the result and stays a device.
    let null = d.join("null");
    assert!(
        Command::new("mknod")
            .arg(&null)
            .args(["c", "1", "3"])
            .status()
            .unwrap()
            .success()
    );
    let o = optimize(&["s.json", "--quiet", "--out", "null"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    let meta = std::fs::symlink_metadata(&null).unwrap();
    assert!(meta.file_type().is_char_device());
    assert!(!d.join("null.csv").exists());
}

/// Starts `study` in a process group of its own (as a shell job is), writing to `out`.
fn spawn(study: &Path, out: &Path, cwd: &Path, extra: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_optimize"))
        .arg(study)
        .args(["--out", out.to_str().unwrap(), "--quiet"])
        .args(extra)
        .current_dir(cwd)
        .process_group(0)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn sigint(target: &str) {
    let ok = Command::new("kill")
        .args(["-INT", "--", target])
        .status()
        .unwrap();
    assert!(ok.success(), "kill -INT {target}");
}

/// `timeout -s INT` and a terminal's Ctrl-C reach the process and its
/// group: two signals at once are one interruption, written as one.
#[test]
fn two_interrupts_at_once_write_the_partial_result() {
    let dir = tempfile::tempdir().unwrap();
    let study = repo().join("studies/shock-absorber.json");
    for run in 0..4 {
        let out = dir.path().join(format!("partial{run}.json"));
        let child = spawn(&study, &out, dir.path(), &[]);
        std::thread::sleep(Duration::from_millis(400 + 50 * run));
        let pid = child.id().to_string();
        sigint(&pid);
        sigint(&format!("-{pid}"));
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(130), "run {run}: {}", stderr(&o));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        assert_eq!(v["complete"], false, "run {run}");
        assert!(v["reason"].as_str().unwrap().contains("interrupted"));
        assert!(stderr(&o).contains("interrupted: wrote the partial result"));
        assert!(temporaries(dir.path()).is_empty(), "run {run}");
    }
}

/// A second interrupt more than 2 s after the first aborts at once and
/// removes the temporary file it was writing.
#[test]
fn a_later_interrupt_aborts_and_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    // One chunk of 2000 designs on 4·10^5 frequencies: seconds of work on
    // one thread (about 9 s with the compiled kernel on the 2-core EPYC
    // VM; 10^5 frequencies took 2 s, done before the second interrupt),
    // which an interruption does not cut short.
    let study = dir.path().join("slow.json");
    let design =
        serde_json::json!({"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25});
    let text = serde_json::json!({
        "kind": "evaluate",
        "model": {"grid": {"points": 400000}},
        "designs": vec![design; 2000],
    });
    std::fs::write(&study, text.to_string()).unwrap();
    let out = dir.path().join("r.json");
    let child = spawn(&study, &out, dir.path(), &["--threads", "1"]);
    std::thread::sleep(Duration::from_millis(800));
    let pid = child.id().to_string();
    sigint(&pid);
    std::thread::sleep(Duration::from_millis(2600));
    assert!(
        !temporaries(dir.path()).is_empty(),
        "the result is being written"
    );
    sigint(&pid);
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("interrupted again: aborted"),
        "{}",
        stderr(&o)
    );
    assert!(
        temporaries(dir.path()).is_empty(),
        "{:?}",
        temporaries(dir.path())
    );
    assert!(!out.exists() && !out.with_extension("csv").exists());
}

/// After the file parses, every validation error is reported, one a line.
#[test]
fn every_validation_error_is_reported_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let study = r#"{"kind": "evaluate", "vehicle": {"ms": -1, "ku": 0},
        "road": {"class": "J", "speed_kmh": 0},
        "designs": [{"delta": 0, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0},
                    {"delta": 1, "chi": -5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.2}]}"#;
    std::fs::write(d.join("m.json"), study).unwrap();
    let o = optimize(&["m.json", "--out", "r.json"], d);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let want = [
        "vehicle.ms: must be finite and positive (got -1.0)",
        "vehicle.ku: must be finite and positive (got 0.0)",
        "road.class: must be an ISO 8608 class",
        "road.speed_kmh: must be finite and positive (got 0.0)",
        "designs[0].delta: must be finite and positive (got 0.0)",
        "designs[0].xi: must be finite and positive (got 0.0)",
        "designs[1].chi: must be finite and positive (got -5.0)",
    ];
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), want.len(), "{err}");
    for (line, w) in lines.iter().zip(want) {
        assert!(
            line.starts_with("error: m.json: ") && line.contains(w),
            "{w:?} in {line}"
        );
    }
    assert!(!d.join("r.json").exists());
    // At most 20 shown, and a line saying how many more.
    let designs: Vec<_> = (0..30)
        .map(
            |_| serde_json::json!({"delta": 0, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}),
        )
        .collect();
    let many = serde_json::json!({"kind": "evaluate", "designs": designs});
    std::fs::write(d.join("many.json"), many.to_string()).unwrap();
    let o = optimize(&["many.json"], d);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(err.lines().count(), 21, "{err}");
    assert!(
        err.lines().last().unwrap().contains("and 10 more errors"),
        "{err}"
    );
    // Search kinds too: variables, objectives and the sweep's sample.
    std::fs::write(
        d.join("sw.json"),
        r#"{"kind": "sweep", "variables": {"xi": [0.6, 0.1], "delta": 0},
            "metrics": ["power_totl"], "sweep": {"samples": 0}}"#,
    )
    .unwrap();
    let o = optimize(&["sw.json"], d);
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 4, "{err}");
    for w in [
        "variables.delta",
        "variables.xi[1]",
        "sweep.samples",
        "metrics",
    ] {
        assert!(err.contains(&format!("sw.json: {w}")), "{w} in {err}");
    }
}

/// A value of none of a key's forms says what was given, at the value.
#[test]
fn a_value_of_no_allowed_form_says_what_was_given_and_where() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases = [
        (
            "{\"kind\": \"pareto\",\n \"variables\": {\"chi\": \"20\",\n   \"xi\": [0.1, 0.6]},\n \"objectives\": [\"power_total\", \"accel_rms\"]}",
            "variables.chi: is none of the allowed forms (a number to fix the variable, or [min, max] to search it), got the string \"20\" at line 2 column",
        ),
        (
            "{\"kind\": \"pareto\",\n \"variables\": {\"xi\": [0.1],\n   \"chi\": 5},\n \"objectives\": [\"power_total\", \"accel_rms\"]}",
            "variables.xi: is none of the allowed forms (a number to fix the variable, or [min, max] to search it), got [0.1], a list of 1 value at line 2 column 26",
        ),
        (
            "{\"kind\": \"evaluate\", \"road\": {\"waviness\": true},\n \"designs\": [{\"delta\": 1.5, \"chi\": 5, \"varsigma\": 0.01, \"u_h\": 0.1, \"xi\": 0.25}]}",
            "road.waviness: is none of the allowed forms (a number, or [below n0, above n0]), got true at line 1 column",
        ),
    ];
    for (text, want) in cases {
        std::fs::write(d.join("s.json"), text).unwrap();
        let o = optimize(&["s.json"], d);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(want), "{want:?} in {err}");
    }
}

/// Keys that contradict each other are an error naming both; keys a kind
/// ignores are a warning; --format csv on a kind without a table says so.
#[test]
fn contradictory_and_ignored_keys_are_said() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("r.csv"), "0,0\n1000,0.01\n").unwrap();
    let design = r#"{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}"#;
    for (key, value) in [("class", "\"C\""), ("duration_s", "50"), ("seed", "3")] {
        let study = format!(
            r#"{{"kind": "simulate", "road": {{"profile": "r.csv", "{key}": {value}}}, "designs": [{design}]}}"#
        );
        std::fs::write(d.join("sim.json"), study).unwrap();
        let o = optimize(&["sim.json", "--out", "o.json"], d);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains(&format!("road.{key}: contradicts road.profile (\"r.csv\")")),
            "{err}"
        );
        assert!(!d.join("o.json").exists());
    }
    std::fs::write(
        d.join("sw.json"),
        r#"{"kind": "sweep", "variables": {"xi": [0.1, 0.6]}, "objectives": ["power_total"], "sweep": {"samples": 4}}"#,
    )
    .unwrap();
    let o = optimize(&["sw.json"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "warning: sw.json: objectives: a sweep evaluates every metric and minimises none"
        ),
        "{}",
        stderr(&o)
    );
    let o = optimize(
        &[
            repo().join("studies/paper.json").to_str().unwrap(),
            "--format",
            "csv",
            "--out",
            "p.json",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "note: --format csv: reproduce studies have no CSV table; wrote the JSON only"
        ),
        "{}",
        stderr(&o)
    );
}

/// The help names shipped studies, every kind that shards and the exit codes.
#[test]
fn help_names_shipped_studies_and_exit_codes() {
    let o = optimize(&["--help"], &repo());
    let help = String::from_utf8_lossy(&o.stdout).into_owned();
    let words = help.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(o.status.success());
    for line in help.lines().filter(|l| l.contains("studies/")) {
        let study = line
            .split_whitespace()
            .find(|w| w.starts_with("studies/"))
            .unwrap();
        assert!(
            repo().join(study).is_file(),
            "{study} in --help is not shipped"
        );
    }
    // Every kind that shards, as the registry lists them.
    let sharding = optimize::kinds::kinds_where(|k| !k.sharding.is_none());
    assert!(words.contains(&format!("({sharding} studies)")), "{help}");
    for code in [
        "0 done",
        "1 a run that failed",
        "2 bad input",
        "130 interrupted",
    ] {
        assert!(words.contains(code), "{code:?} in --help");
    }
    assert!(words.contains("`-`: standard output"));
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    assert!(
        readme.contains("Optional: pandas"),
        "the pandas example's requirement"
    );
    assert!(readme.contains("Exit codes: 0 done, 1 a failed run"));
    let format = std::fs::read_to_string(repo().join("docs/study-format.md")).unwrap();
    assert!(!format.contains("ignored by `sweep`"));
    assert!(format.contains("objectives there are a warning"));
}
