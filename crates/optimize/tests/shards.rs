//! Shards and merge: a study run in pieces and merged gives, byte for byte,
//! the document and CSV of the unsharded run apart from the provenance;
//! every way a set of shards can be wrong is a one-line error naming the
//! file, exit 2, and nothing written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn optimize(args: &[&str], cwd: &Path, env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_optimize"));
    c.args(args).current_dir(cwd);
    for k in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_MAX",
    ] {
        c.env_remove(k);
    }
    c.env_remove("SLURM_ARRAY_TASK_COUNT");
    c.env_remove("SLURM_ARRAY_TASK_STEP");
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("the binary runs")
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The document up to its provenance (the last field).
fn before_provenance(text: &str) -> &str {
    &text[..text.find("\n  \"provenance\"").expect("a provenance")]
}

const SWEEP: &str = r#"{
  "kind": "sweep",
  "variables": {"delta": [0.3, 5], "chi": [0.5, 20], "varsigma": [0.002, 0.05],
                "u_h": [0.02, 0.5], "xi": [0.1, 0.6]},
  "constraints": [{"metric": "dyn_load_rms", "max": 1.05, "relative_to": "traditional_reference"}],
  "sweep": {"method": "sobol", "samples": 1000},
  "seed": 3
}"#;

const EVALUATE: &str = r#"{
  "kind": "evaluate",
  "designs": [
    {"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25},
    {"delta": 0.5, "chi": 2, "varsigma": 0.02, "u_h": 0.2, "xi": 0.3},
    {"delta": 3, "chi": 12, "varsigma": 0.005, "u_h": 0.05, "xi": 0.4},
    {"delta": 1, "chi": 1, "varsigma": 0.04, "u_h": 0.4, "xi": 0.15},
    {"delta": 2, "chi": 8, "varsigma": 0.01, "u_h": 0.3, "xi": 0.5}
  ],
  "metrics": ["power_total", "accel_rms", "accel_avg"]
}"#;

const SIMULATE: &str = r#"{
  "kind": "simulate",
  "road": {"class": "D", "speed_kmh": 60, "duration_s": 10, "warmup_s": 1, "seed": 4},
  "hvrs_element": {"type": "gas_spring", "return_ratio": 0.1},
  "record": {"dt_s": 0.001, "welch_segment_s": 5},
  "designs": [
    {"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25},
    {"delta": 0.5, "chi": 2, "varsigma": 0.02, "u_h": 0.2, "xi": 0.3},
    {"delta": 1, "chi": 3, "varsigma": 0.02, "u_h": 0.15, "xi": 0.35}
  ]
}"#;

/// Runs `study` whole and in `n` shards (merged in reverse order), and
/// compares the documents and CSV tables (`csv`: the runs ask for one with
/// `--format csv`, and the kind writes it).
fn shards_merge_to_the_whole_run(name: &str, study: &str, n: usize, csv: bool) {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join(format!("{name}.json")), study).unwrap();
    let file = format!("{name}.json");
    let format: &[&str] = if csv { &["--format", "csv"] } else { &[] };
    ok(&optimize(
        &[&[file.as_str(), "--out", "whole.json", "--quiet"], format].concat(),
        d,
        &[],
    ));
    let mut shards = Vec::new();
    for i in 0..n {
        let out = format!("part{i}.json");
        let shard = format!("{i}/{n}");
        ok(&optimize(
            &[
                &[file.as_str(), "--out", &out, "--quiet", "--shard", &shard],
                format,
            ]
            .concat(),
            d,
            &[],
        ));
        let v: serde_json::Value = serde_json::from_str(&read(&d.join(&out))).unwrap();
        assert_eq!(v["provenance"]["shard"]["index"], i);
        assert_eq!(v["provenance"]["shard"]["count"], n);
        shards.push(out);
    }
    shards.reverse();
    let mut args: Vec<&str> = vec!["merge"];
    args.extend(shards.iter().map(String::as_str));
    args.extend(["--out", "merged.json"]);
    let o = optimize(&args, d, &[]);
    ok(&o);
    let whole = read(&d.join("whole.json"));
    let merged = read(&d.join("merged.json"));
    assert_eq!(
        before_provenance(&whole),
        before_provenance(&merged),
        "{name}"
    );
    assert!(merged.len() > 1000);
    let m: serde_json::Value = serde_json::from_str(&merged).unwrap();
    let w: serde_json::Value = serde_json::from_str(&whole).unwrap();
    assert_eq!(m["provenance"]["merged_shards"], n);
    assert_eq!(
        m["provenance"]["evaluations"],
        w["provenance"]["evaluations"]
    );
    assert_eq!(
        m["provenance"]["study_fnv1a64"],
        w["provenance"]["study_fnv1a64"]
    );
    assert_eq!(
        d.join("merged.csv").exists(),
        csv,
        "{name}: a CSV exactly when the kind writes one"
    );
    if csv {
        assert_eq!(read(&d.join("whole.csv")), read(&d.join("merged.csv")));
    }
}

#[test]
fn a_sweep_in_shards_merges_to_the_whole_sweep() {
    // 1000 points in 3 uneven pieces (333, 333, 334) and in 1.
    shards_merge_to_the_whole_run("sweep", SWEEP, 3, true);
    shards_merge_to_the_whole_run("sweep", SWEEP, 1, true);
}

/// `study` with two scenarios (one named with a comma, quoted in a CSV).
fn with_scenarios(study: &str) -> String {
    let mut v: serde_json::Value = serde_json::from_str(study).unwrap();
    v["scenarios"] = serde_json::json!([
        {"name": "nominal"},
        {"name": "laden, soft tyres", "vehicle": {"ms": 3000, "ku": 1650000}}
    ]);
    v.to_string()
}

#[test]
fn evaluations_in_shards_merge_to_the_whole_evaluation() {
    // More pieces than some shards have designs: a shard may be empty.
    shards_merge_to_the_whole_run("evaluate", EVALUATE, 4, false);
    shards_merge_to_the_whole_run("evaluate", EVALUATE, 7, false);
    // With --format csv, the CSV too; an empty shard's table is its header.
    shards_merge_to_the_whole_run("evaluate", EVALUATE, 7, true);
    shards_merge_to_the_whole_run("evaluate", &with_scenarios(EVALUATE), 3, true);
}

#[test]
fn simulations_in_shards_merge_to_the_whole_simulation() {
    shards_merge_to_the_whole_run("simulate", SIMULATE, 2, false);
    shards_merge_to_the_whole_run("simulate", SIMULATE, 2, true);
    shards_merge_to_the_whole_run("simulate", &with_scenarios(SIMULATE), 4, true);
}

#[test]
fn a_slurm_array_task_runs_its_piece_and_the_flag_wins() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("e.json"), EVALUATE).unwrap();
    // An array 1-5 (not from 0): task 3 is piece 2 of 5.
    let slurm = [
        ("SLURM_ARRAY_TASK_ID", "3"),
        ("SLURM_ARRAY_TASK_MIN", "1"),
        ("SLURM_ARRAY_TASK_MAX", "5"),
        ("SLURM_ARRAY_TASK_COUNT", "5"),
    ];
    ok(&optimize(&["e.json", "--quiet"], d, &slurm));
    let v: serde_json::Value =
        serde_json::from_str(&read(&d.join("results/e.2-of-5.json"))).unwrap();
    assert_eq!(v["provenance"]["shard"]["range"], serde_json::json!([2, 3]));
    assert_eq!(v["results"].as_array().unwrap().len(), 1);
    ok(&optimize(
        &["e.json", "--quiet", "--shard", "0/2", "--out", "f.json"],
        d,
        &slurm,
    ));
    let v: serde_json::Value = serde_json::from_str(&read(&d.join("f.json"))).unwrap();
    assert_eq!(v["provenance"]["shard"]["index"], 0);
    assert_eq!(v["provenance"]["shard"]["count"], 2);
    // A task id that is not MIN + k·STEP is an error naming the variable.
    let o = optimize(
        &["e.json", "--quiet"],
        d,
        &[
            ("SLURM_ARRAY_TASK_ID", "9"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("SLURM_ARRAY_TASK_ID"), "{}", stderr(&o));
    // A kind that runs whole says so and runs all of it.
    let o = optimize(
        &[
            repo_study("paper-point.json").to_str().unwrap(),
            "--out",
            "p.json",
        ],
        d,
        &slurm,
    );
    ok(&o);
    assert!(stderr(&o).contains("run whole"), "{}", stderr(&o));
}

fn repo_study(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../studies")
        .join(name)
}

#[test]
fn bad_shards_and_bad_sets_are_one_line_errors_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("s.json"), SWEEP).unwrap();
    std::fs::write(d.join("other.json"), SWEEP.replace("1000", "999")).unwrap();
    for i in 0..3 {
        let out = format!("p{i}.json");
        ok(&optimize(
            &[
                "s.json",
                "--quiet",
                "--shard",
                &format!("{i}/3"),
                "--out",
                &out,
            ],
            d,
            &[],
        ));
    }
    ok(&optimize(
        &[
            "s.json",
            "--quiet",
            "--shard",
            "1/3",
            "--out",
            "seed.json",
            "--seed",
            "9",
        ],
        d,
        &[],
    ));
    ok(&optimize(
        &[
            "other.json",
            "--quiet",
            "--shard",
            "2/3",
            "--out",
            "foreign.json",
        ],
        d,
        &[],
    ));
    ok(&optimize(
        &["s.json", "--quiet", "--out", "whole.json"],
        d,
        &[],
    ));
    ok(&optimize(
        &["s.json", "--quiet", "--shard", "2/4", "--out", "four.json"],
        d,
        &[],
    ));
    // A shard marked partial, as Ctrl-C leaves it.
    let partial = read(&d.join("p2.json")).replace(
        "\"complete\": true",
        "\"complete\": false,\n  \"reason\": \"interrupted by Ctrl-C (SIGINT)\"",
    );
    std::fs::write(d.join("partial.json"), partial).unwrap();
    std::fs::write(d.join("cut.json"), &read(&d.join("p2.json"))[..5000]).unwrap();
    std::fs::copy(d.join("p0.json"), d.join("nocsv.json")).unwrap();

    let cases: &[(&[&str], &str, &str)] = &[
        (&["p0.json", "p2.json"], "shard 1/3", "missing"),
        (
            &["p0.json", "p1.json", "p2.json", "p1.json"],
            "p1.json",
            "again",
        ),
        (
            &["p0.json", "p1.json", "foreign.json"],
            "foreign.json",
            "another run",
        ),
        (
            &["p0.json", "seed.json", "p2.json"],
            "seed.json",
            "\"seed\" differs",
        ),
        (
            &["p0.json", "p1.json", "partial.json"],
            "partial.json",
            "partial",
        ),
        (
            &["p0.json", "p1.json", "cut.json"],
            "cut.json",
            "not a result document",
        ),
        (
            &["p0.json", "p1.json", "whole.json"],
            "whole.json",
            "not a shard's result",
        ),
        (
            &["p0.json", "p1.json", "four.json"],
            "four.json",
            "into 4 shards",
        ),
        (
            &["p0.json", "p1.json", "gone.json"],
            "gone.json",
            "cannot read",
        ),
        (
            &["nocsv.json", "p1.json", "p2.json"],
            "nocsv.csv",
            "missing",
        ),
    ];
    for (files, names, says) in cases {
        let mut args = vec!["merge"];
        args.extend_from_slice(files);
        args.extend(["--out", "m.json"]);
        let o = optimize(&args, d, &[]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{files:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{files:?}: {err}");
        assert!(
            err.contains(names) && err.contains(says),
            "{files:?}: {err}"
        );
        assert!(
            !d.join("m.json").exists() && !d.join("m.csv").exists(),
            "{files:?}"
        );
        let leftovers: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty(), "{files:?}: {leftovers:?}");
    }
    // The merge must not replace a shard.
    let o = optimize(
        &["merge", "p0.json", "p1.json", "p2.json", "--out", "p1.json"],
        d,
        &[],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("p1.json") && stderr(&o).contains("would replace it"));
    // Rerunning the missing piece completes the set.
    ok(&optimize(
        &["merge", "p0.json", "p1.json", "p2.json", "--out", "m.json"],
        d,
        &[],
    ));
    assert_eq!(
        before_provenance(&read(&d.join("m.json"))),
        before_provenance(&read(&d.join("whole.json")))
    );
    // --shard on a kind that runs whole, and a bad --shard.
    let o = optimize(
        &[
            repo_study("paper.json").to_str().unwrap(),
            "--shard",
            "0/2",
            "--out",
            "x.json",
        ],
        d,
        &[],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--shard") && stderr(&o).contains("run whole"));
    assert!(!d.join("x.json").exists());
    let o = optimize(&["s.json", "--shard", "3/3"], d, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--shard"), "{}", stderr(&o));
}

#[test]
fn an_interrupted_sweep_is_a_valid_partial_document() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("big.json"), SWEEP.replace("1000", "2000000")).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_optimize"))
        .args(["big.json", "--out", "big-out.json", "--quiet"])
        .current_dir(d)
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    assert_eq!(child.wait().unwrap().code(), Some(130));
    let text = read(&d.join("big-out.json"));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["complete"], false);
    let rows = v["designs"].as_array().unwrap().len();
    let reason = v["reason"].as_str().unwrap();
    assert!(
        reason.contains("interrupted") && reason.contains(&format!("{rows} designs written")),
        "{reason}"
    );
    assert!(reason.contains("of 2000000 sample points run"), "{reason}");
    assert!(rows < 2_000_000);
    // The CSV holds the same rows.
    assert_eq!(read(&d.join("big-out.csv")).lines().count(), rows + 1);
}

#[test]
fn exploration_shards_of_a_pareto_study_merge_to_the_whole_sample_front() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut study: serde_json::Value =
        serde_json::from_str(&read(&repo_study("pareto.json"))).unwrap();
    study["exploration"] = serde_json::json!({"samples": 6000});
    std::fs::write(d.join("p.json"), study.to_string()).unwrap();
    // The whole sample explored in one piece, and in four.
    ok(&optimize(
        &["p.json", "--quiet", "--shard", "0/1", "--out", "one.json"],
        d,
        &[],
    ));
    let mut args = vec!["merge".to_string()];
    for i in 0..4 {
        let out = format!("q{i}.json");
        ok(&optimize(
            &[
                "p.json",
                "--quiet",
                "--shard",
                &format!("{i}/4"),
                "--out",
                &out,
            ],
            d,
            &[],
        ));
        args.push(out);
    }
    args.extend(["--out".into(), "merged.json".into()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    ok(&optimize(&args, d, &[]));
    let one: serde_json::Value = serde_json::from_str(&read(&d.join("one.json"))).unwrap();
    let m: serde_json::Value = serde_json::from_str(&read(&d.join("merged.json"))).unwrap();
    for key in [
        "front",
        "hypervolume",
        "verdicts",
        "sampled_front",
        "evaluations",
        "failed_evaluations",
        "objectives",
        "spacing",
        "refinement",
        "per_point",
        "conventions",
    ] {
        assert_eq!(one[key], m[key], "{key}");
    }
    assert!(one["front"].as_array().unwrap().len() >= 3);
    assert_eq!(m["complete"], true);
    assert!(
        m["warnings"][0]
            .as_str()
            .unwrap()
            .starts_with("exploration only")
    );
    assert_eq!(m["spacing"]["stopped"], "exploration_only");
    // Each piece's front is its own: some of its points are dominated by
    // another piece's and left out of the merge.
    let pieces: usize = (0..4)
        .map(|i| {
            let v: serde_json::Value =
                serde_json::from_str(&read(&d.join(format!("q{i}.json")))).unwrap();
            v["front"].as_array().unwrap().len()
        })
        .sum();
    assert!(pieces > m["front"].as_array().unwrap().len());
}

#[test]
fn a_shard_of_a_simulation_with_scenarios_draws_its_figures() {
    // Rows run design by design within each scenario: a shard that starts
    // in the second scenario draws its first row's design (it panicked,
    // indexing the designs by the row).
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("s.json"), with_scenarios(SIMULATE)).unwrap();
    let v: serde_json::Value = serde_json::from_str(SIMULATE).unwrap();
    let n = v["designs"].as_array().unwrap().len();
    let last = format!("{}/{}", 2 * n - 1, 2 * n);
    let o = optimize(
        &[
            "s.json", "--quiet", "--shard", &last, "--out", "p.json", "--plots", "figs",
        ],
        d,
        &[],
    );
    ok(&o);
    let svgs = std::fs::read_dir(d.join("figs")).unwrap().count();
    assert!(svgs > 0, "no figure drawn");
    // Its one row is the last design, {"delta": 1, "chi": 3, ...}, in the
    // second scenario.
    assert_eq!(v["designs"][n - 1]["chi"], 3);
    let figures = std::fs::read_dir(d.join("figs"))
        .unwrap()
        .map(|e| read(&e.unwrap().path()))
        .collect::<String>();
    assert!(
        figures.contains("first design: δ\u{a0}1, χ\u{a0}3,"),
        "the figures do not name the shard's design"
    );
}
