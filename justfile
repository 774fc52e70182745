# Conveniences on top of cargo (`pip install rust-just` installs `just`).

default: test

# The README's test command.
test:
    cargo test --workspace --release

# The main job: the Pareto front of the paper's problem.
run:
    cargo run --release -p optimize -- studies/pareto.json

# The paper's Section 4 run in the time domain.
simulate:
    cargo run --release -p optimize -- studies/time-domain.json

# Regenerate docs/reproduction.md from the reproduce study (a test checks it is current).
repro:
    cargo run --release -p optimize -- studies/paper.json --markdown docs/reproduction.md

# Benchmarks, each beside its baseline in this one run, logs in results/bench/: the standalone
# yardsticks (scripts/bench/yardsticks.sh: when $YARDSTICKS names a folder that holds
# them), a 20 000-design evaluate as a whole process beside the batched numpy evaluator
# (peers/numpy), hvrs.evaluate beside the CLI's evaluate and numpy (crates/python/bench.py, in a
# virtual environment in target/), the pareto study beside pymoo's NSGA-II on that evaluator (peers/pymoo), divan's
# frequency-domain and time-domain benches (each with its previous or plain baseline) and the
# front bench; then the targets table (scripts/bench/table.py).
bench:
    cargo build --release -p optimize
    python3 -c "import numpy, pymoo" 2>/dev/null || pip install numpy pymoo
    mkdir -p results/bench
    bash scripts/bench/yardsticks.sh results/bench
    python3 peers/numpy/bench.py | tee results/bench/evaluate.txt
    python3 -m venv --system-site-packages target/bench-venv
    target/bench-venv/bin/pip install --quiet ./crates/python
    target/bench-venv/bin/python crates/python/bench.py | tee results/bench/python.txt
    python3 peers/pymoo/bench.py | tee results/bench/search.txt
    cargo bench -p suspension --bench frequency | tee results/bench/frequency.txt
    cargo bench -p suspension --bench time_domain | tee results/bench/time_domain.txt
    cargo bench -p optimize --bench front | tee results/bench/front.txt
    python3 scripts/bench/table.py results/bench | tee results/bench/table.md

# A real single-node Slurm on this machine: a sweep and a simulate study as array jobs with a
# dependent merge, compared with unsharded runs (needs root; installs Debian's Slurm and munge).
slurm:
    cargo build --release -p optimize
    command -v slurmctld >/dev/null || (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends slurmd slurmctld slurm-client munge)
    bash scripts/slurm/test.sh

# Formatting and lints, as CI runs them.
lint:
    cargo fmt --all --check
    cargo clippy --workspace --all-targets -- -D warnings

# Points, evaluations, wall time and hypervolume against the best front known (the union of
# every run) of our search (verification included) and moors' NSGA-II (100 x 200 generations) on
# the same evaluator; peers/moors is its own crate so that CI does not build moors.
# Seeds 1-5 of the shipped fronts and the same at 1.10 x the traditional car, beside moors' NSGA-II;
# then the standard benchmarks (2-4 objectives) beside pymoo's NSGA-II (peers/pymoo/benchmarks.py).
compare:
    cargo build --release --manifest-path peers/moors/Cargo.toml --target-dir target
    mkdir -p results
    python3 -c "import json; [json.dump(dict(v, description=v.get('description', '') + ' (constraints at 1.10 x the traditional car)', constraints=[dict(c, max=1.10) if c.get('relative_to') else c for c in v['constraints']]), open('results/' + s + '-c110.json', 'w'), indent=1) for s in ('pareto', 'shock-absorber') for v in [json.load(open('studies/' + s + '.json'))]]"
    for s in studies/pareto.json studies/shock-absorber.json results/pareto-c110.json results/shock-absorber-c110.json; do ./target/release/peer-moors $s; done
    cargo build --release -p pareto-search --example benchmarks && python3 peers/pymoo/benchmarks.py

# Every figure of every shipped study, as SVG and PNG (rsvg-convert, Debian's librsvg2-bin),
# in results/figures/<study>/: the figures readers see, to be looked at before they are shown.
figures:
    cargo build --release -p optimize
    command -v rsvg-convert >/dev/null || apt-get install -y librsvg2-bin
    mkdir -p results/figures
    for s in studies/*.json; do n=$(basename $s .json); ./target/release/optimize $s --quiet --out results/figures/$n.json --plots results/figures/$n; done
    for f in results/figures/*/*.svg; do rsvg-convert "$f" -o "${f%.svg}.png"; done
    ls results/figures/*/*.png | wc -l
