#!/usr/bin/env bash
# `just bench`'s yardsticks: the standalone probes of our two hot computations (the frequency
# kernel, the time-domain RK4), run on this machine in this session so that our benchmarks read
# against the floor. They are not part of the project (a clone has no copy): point $YARDSTICKS at
# a folder holding `frequency/` and `time-domain/`; without it this says so and the table shows
# no yardstick column. Nothing outside the clone is read unless $YARDSTICKS names it.
#   scripts/bench/yardsticks.sh OUT_DIR [FREQUENCY_REPS=11] [TIME_DOMAIN_REPS=3]
set -euo pipefail
out=${1:?usage: yardsticks.sh OUT_DIR [FREQUENCY_REPS] [TIME_DOMAIN_REPS]}
reps_frequency=${2:-11}
reps_time=${3:-3}
dir=${YARDSTICKS:-}
mkdir -p "$out"
if [ -z "$dir" ] || [ ! -x "$dir/frequency/run.sh" ] || [ ! -x "$dir/time-domain/run.sh" ]; then
  echo "no yardsticks${dir:+ at $dir} (set YARDSTICKS to a folder with frequency/ and time-domain/): skipped" | tee "$out/yardsticks-missing.txt"
  exit 0
fi
rm -f "$out/yardsticks-missing.txt"
for y in frequency:$reps_frequency time-domain:$reps_time; do
  name=${y%%:*}
  echo "yardstick $name ($dir/$name/run.sh ${y#*:})"
  scratch="${TMPDIR:-/tmp}/hvrs-yardstick-$name"
  YARDSTICK_OUT="$scratch" "$dir/$name/run.sh" "${y#*:}" | tee "$out/yardstick-$name.txt"
  # Its per-build logs (CSV lines) for the table.
  cat "$scratch"/results/portable.txt "$scratch"/results/native.txt | grep '^CSV,' >"$out/yardstick-$name.csv"
done
