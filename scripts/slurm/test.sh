#!/usr/bin/env bash
# A real single-node Slurm on this machine: munged, slurmctld and slurmd
# started with their own state in a temporary directory, then a sweep and a
# simulate study submitted with submit.sh (array job + dependent merge),
# the merged results compared with unsharded runs, and one array task
# cancelled to check that the merge names the missing shard and that
# rerunning only that task completes the study. Every daemon is stopped by
# its pid file and the state removed on exit, failed or not.
#
#   bash scripts/slurm/test.sh        (just slurm; .ci/run runs it)
#
# Needs Debian's slurmd slurmctld slurm-client munge (.ci/run installs
# them) and root (slurmd runs jobs as their users).
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
here=$repo/scripts/slurm
for tool in munged slurmctld slurmd sbatch squeue sinfo scancel; do
  command -v "$tool" >/dev/null || {
    echo "slurm test: $tool is missing (apt-get install --no-install-recommends slurmd slurmctld slurm-client munge)" >&2
    exit 1
  }
done
[[ $(id -u) == 0 ]] || { echo "slurm test: needs root (slurmd runs the jobs)" >&2; exit 1; }
export OPTIMIZE=${OPTIMIZE:-$repo/target/release/optimize}
[[ -x $OPTIMIZE ]] || (cd "$repo" && cargo build --release -p optimize)

state=$(mktemp -d /tmp/hvrs-slurm.XXXXXX)
chmod 755 "$state"
stop() {
  local rc=$?
  for d in slurmd slurmctld munged; do
    if [[ -f $state/$d.pid ]]; then
      local pid
      pid=$(cat "$state/$d.pid")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
  done
  if [[ $rc != 0 ]]; then
    for log in "$state"/*.log; do echo "== $log" >&2; tail -n 20 "$log" >&2 || true; done
  fi
  rm -rf "$state"
  exit "$rc"
}
trap stop EXIT
say() { echo "slurm test: $*"; }

# munge: its own key, socket (in a folder of mode 755), pid, seed and log.
mkdir -m 755 "$state/munge"
dd if=/dev/urandom of="$state/munge.key" bs=1024 count=1 status=none
chmod 400 "$state/munge.key"
munged --force --socket="$state/munge/munge.socket" --key-file="$state/munge.key" \
  --pid-file="$state/munged.pid" --seed-file="$state/munged.seed" --log-file="$state/munged.log"

# Slurm: one node (this machine, as slurmd -C describes it), root daemons,
# no cgroups, state and logs under $state, ports nobody else is likely on.
node=$(slurmd -C | head -n 1)
name=$(sed -n 's/^NodeName=\([^ ]*\).*/\1/p' <<<"$node")
port=$((20000 + RANDOM % 20000))
mkdir -p "$state/ctld" "$state/d"
cat >"$state/slurm.conf" <<CONF
ClusterName=hvrs-test
SlurmctldHost=$name(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$state/munge/munge.socket
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
SlurmctldTimeout=30
SlurmdTimeout=30
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=$name Default=YES MaxTime=INFINITE State=UP
CONF
sed -i 's/ UpTime=[^ ]*//' "$state/slurm.conf"
export SLURM_CONF=$state/slurm.conf
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 100); do
  [[ $(sinfo -h -o %T 2>/dev/null) == idle ]] && break
  sleep 0.2
done
[[ $(sinfo -h -o %T) == idle ]] || { say "the node did not come up"; sinfo >&2 || true; exit 1; }
say "single-node cluster up ($name, $(sinfo -h -o %c) CPUs)"

work=$state/work
mkdir -p "$work/whole"
cat >"$work/sweep.json" <<'JSON'
{
  "kind": "sweep",
  "description": "Slurm test: 6000 Sobol points of the paper's box",
  "variables": {"delta": [0.3, 5], "chi": [0.5, 20], "varsigma": [0.002, 0.05],
                "u_h": [0.02, 0.5], "xi": [0.1, 0.6]},
  "constraints": [{"metric": "dyn_load_rms", "max": 1.05, "relative_to": "traditional_reference"}],
  "sweep": {"method": "sobol", "samples": 6000},
  "seed": 5
}
JSON
cat >"$work/simulate.json" <<'JSON'
{
  "kind": "simulate",
  "description": "Slurm test: three designs, gas-spring HVRS, a 10 s road",
  "road": {"class": "D", "speed_kmh": 60, "duration_s": 10, "warmup_s": 1, "seed": 2},
  "hvrs_element": {"type": "gas_spring", "return_ratio": 0.1},
  "record": {"dt_s": 0.001, "welch_segment_s": 5},
  "designs": [
    {"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25},
    {"delta": 0.5, "chi": 2, "varsigma": 0.02, "u_h": 0.2, "xi": 0.3},
    {"delta": 1, "chi": 3, "varsigma": 0.02, "u_h": 0.15, "xi": 0.35}
  ]
}
JSON

# The documents up to their provenance, and the CSV tables, must be equal.
same() {
  python3 - "$1" "$2" <<'PY'
import pathlib, sys
a, b = (pathlib.Path(p) for p in sys.argv[1:])
cut = lambda t: t[: t.index('\n  "provenance"')]
ta, tb = a.read_text(), b.read_text()
assert cut(ta) == cut(tb), f"{a} and {b} differ before their provenance"
ca, cb = a.with_suffix(".csv"), b.with_suffix(".csv")
assert ca.exists() == cb.exists(), f"{ca} / {cb}: a CSV on one side only"
if ca.exists():
    assert ca.read_bytes() == cb.read_bytes(), f"{ca} and {cb} differ"
print(f"slurm test: {b.name} equals the unsharded run ({len(tb)} bytes)")
PY
}

wait_for() {
  for _ in $(seq 600); do
    [[ -z $(squeue -h -j "$1" 2>/dev/null) ]] && return 0
    sleep 0.5
  done
  say "job $1 did not end in 300 s"; squeue >&2; return 1
}

job_ids() { sed -n 's/^array job \([0-9]*\) .*merge job \([0-9]*\) .*/\1 \2/p' <<<"$1"; }

for study in sweep simulate; do
  n=$([[ $study == sweep ]] && echo 4 || echo 3)
  mkdir -p "$work/$study"
  "$OPTIMIZE" "$work/$study.json" --quiet --out "$work/whole/$study.json"
  out=$(bash "$here/submit.sh" "$work/$study.json" "$n" "$work/$study")
  say "$out"
  read -r array merge < <(job_ids "$out")
  wait_for "$array"
  wait_for "$merge"
  same "$work/whole/$study.json" "$work/$study/$study.json"
done

# One task cancelled: the merge job never runs, a merge by hand names the
# missing shard, and rerunning that task alone completes the study.
mkdir -p "$work/failed"
out=$(bash "$here/submit.sh" "$work/sweep.json" 4 "$work/failed" --hold)
read -r array merge < <(job_ids "$out")
scancel "${array}_2"
scontrol release "$array"
scontrol release "$merge"
wait_for "$array"
for _ in $(seq 120); do
  [[ $(squeue -h -j "$merge" -o %r) == DependencyNeverSatisfied ]] && break
  sleep 0.5
done
[[ $(squeue -h -j "$merge" -o %r) == DependencyNeverSatisfied ]] \
  || { say "the merge job should wait on a dependency never satisfied"; squeue >&2; exit 1; }
say "task 2 cancelled: the merge job waits on a dependency never satisfied"
scancel "$merge"
shards=("$work/failed"/sweep.{0,1,2,3}-of-4.json)
if err=$("$OPTIMIZE" merge "${shards[@]}" --out "$work/failed/sweep.json" 2>&1); then
  say "merge should fail without shard 2"; exit 1
fi
say "merge without shard 2: $err"
grep -q "sweep.2-of-4.json" <<<"$err" || grep -q "shard 2/4" <<<"$err" \
  || { say "the error does not name shard 2"; exit 1; }
[[ ! -e $work/failed/sweep.json ]] || { say "a failed merge wrote a result"; exit 1; }
rerun=$(sbatch --parsable --array=2 --chdir="$work/failed" "$here/array.sbatch" "$work/sweep.json" 4 "$work/failed")
wait_for "${rerun%%;*}"
"$OPTIMIZE" merge "${shards[@]}" --out "$work/failed/sweep.json" --quiet
same "$work/whole/sweep.json" "$work/failed/sweep.json"
say "passed"
