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

# Benchmarks (divan): the frequency-domain hot path beside its complex-solve baseline,
# and 1e6 RK4 steps beside a plain nalgebra RK4.
bench:
    cargo bench -p suspension --bench frequency
    cargo bench -p suspension --bench time_domain
    cargo bench -p optimize --bench front

# Formatting and lints, as CI runs them.
lint:
    cargo fmt --all --check
    cargo clippy --workspace --all-targets -- -D warnings

# Seeds 1–5 of the Pareto study: evaluations, wall time and hypervolume per seed.
compare:
    cargo build --release -p optimize
    for seed in 1 2 3 4 5; do \
      ./target/release/optimize studies/pareto.json --seed $seed --quiet --out results/compare-$seed.json && \
      python3 -c "import json,sys; d=json.load(open('results/compare-$seed.json')); print('seed', $seed, 'evaluations', d['evaluations'], 'wall', round(d['provenance']['wall_time_s'],2), 's', 'hypervolume', d['hypervolume']['value'], 'points', len(d['front']))"; \
    done
