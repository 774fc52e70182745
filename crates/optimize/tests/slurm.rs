//! A real single-node Slurm: `scripts/slurm/test.sh` starts munged,
//! slurmctld and slurmd on this machine with their own state, runs a sweep
//! and a simulate study as array jobs with a dependent merge
//! (`scripts/slurm/submit.sh`), compares the merged results with unsharded
//! runs byte for byte, cancels one array task and checks that the merge
//! names the missing shard and that rerunning only that task completes the
//! study; every daemon is stopped and its state removed on exit.
//!
//! Needs root and Debian's `slurmd slurmctld slurm-client munge`; `.ci/run`
//! installs them and sets `HVRS_REQUIRE_SLURM=1`, so CI cannot skip it
//! (`just slurm` runs the script alone). Elsewhere, without Slurm, it says
//! so on stderr and passes.

use std::path::Path;
use std::process::Command;

#[test]
fn a_study_runs_as_a_slurm_array_job_and_merges_to_the_whole_run() {
    let has = |tool: &str| {
        Command::new("sh")
            .args(["-c", &format!("command -v {tool}")])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    let root = Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| o.stdout.trim_ascii() == b"0");
    let ready = ["munged", "slurmctld", "slurmd", "sbatch"]
        .iter()
        .all(|t| has(t))
        && root;
    if !ready {
        assert!(
            std::env::var_os("HVRS_REQUIRE_SLURM").is_none(),
            "HVRS_REQUIRE_SLURM is set but Slurm and munge are not installed, or this is not root"
        );
        eprintln!("skipped: Slurm (slurmd slurmctld slurm-client munge) and root are needed");
        return;
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/slurm/test.sh");
    let o = Command::new("bash")
        .arg(&script)
        .env("OPTIMIZE", env!("CARGO_BIN_EXE_optimize"))
        .env_remove("SLURM_CONF")
        .output()
        .expect("bash runs");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && out.contains("slurm test: passed"),
        "{out}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
