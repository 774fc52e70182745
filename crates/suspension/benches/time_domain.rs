//! 100 s of class D road at dt = 1e-4 s (1e6 RK4 steps, no warm-up): the
//! traditional car, the linear HVRS and the gas-spring HVRS; beside them, as
//! the baseline measured in the same run, a straightforward RK4 on nalgebra's
//! dynamic vectors and matrices for the gas-spring model.
//!
//! The `*_lanes` benches simulate `batch_lanes()` designs (8 where AVX2 runs the loop, else 4) of that kind in one batch
//! (`simulate_many`, one design per SIMD lane on the shared road): their time
//! divided by that number is the cost per design in a batch, beside the single
//! design's bench.
//!
//! `progressive_listed` and `progressive_unlisted` run the HVRS car with the
//! design's linear kh, ch and a progressive spring beside them: the spring
//! as a law of `builtin_laws!` (called directly) and the same law behind a
//! wrapper the list does not name (called through its trait object), the
//! cost of not listing an element.
//!
//! The `*_comfort` benches run the same with `SimulationConfig::comfort`:
//! the sprung acceleration weighted by ISO 2631-1's Wk every step and
//! measured (a_w, VDV, MTVV, crest factor), the cost of asking for them.
//!
//! `cargo bench -p suspension --bench time_domain` (or `just bench`).

use divan::{Bencher, black_box};
use nalgebra::DVector;
use suspension::time::{
    ElementState, ForceElement, GasSpring, HvrsElement, Linearised, ProfileSpec, ProgressiveSpring,
    RoadSamples, SimulationConfig, TimeModel, batch_lanes, simulate, simulate_many,
};
use suspension::{Design, FrequencyModel, Network};

fn main() {
    divan::main();
}

fn setup() -> (Network, Network, RoadSamples, HvrsElement) {
    let model = FrequencyModel::paper().unwrap();
    let d = Design::paper();
    let (t, h) = model.networks(&d).unwrap();
    let road = RoadSamples::generate(&ProfileSpec::paper(), 5e-5).unwrap();
    let e = d.physical(model.vehicle());
    let gas = HvrsElement::gas(GasSpring::paper(), e.ch, 0.1).unwrap();
    (t, h, road, gas)
}

fn cfg() -> SimulationConfig {
    SimulationConfig {
        warmup_s: 0.0,
        ..SimulationConfig::default()
    }
}

/// [`cfg`] with the comfort metrics.
fn comfort() -> SimulationConfig {
    SimulationConfig {
        comfort: true,
        ..cfg()
    }
}

#[divan::bench(sample_count = 10)]
fn traditional(b: Bencher) {
    let (t, _, road, _) = setup();
    let m = TimeModel::linear(&t);
    b.bench(|| simulate(black_box(&m), &road, &cfg()).unwrap().metrics);
}

#[divan::bench(sample_count = 10)]
fn hvrs_linear(b: Bencher) {
    let (_, h, road, _) = setup();
    let m = TimeModel::linear(&h);
    b.bench(|| simulate(black_box(&m), &road, &cfg()).unwrap().metrics);
}

/// `batch_lanes()` traditional cars in one batch.
#[divan::bench(sample_count = 10)]
fn traditional_lanes(b: Bencher) {
    let (t, _, road, _) = setup();
    let m = TimeModel::linear(&t);
    let batch = vec![&m; batch_lanes()];
    b.bench(|| simulate_many(black_box(&batch), &road, &cfg()).len());
}

/// `batch_lanes()` linear HVRS cars in one batch.
#[divan::bench(sample_count = 10)]
fn hvrs_linear_lanes(b: Bencher) {
    let (_, h, road, _) = setup();
    let m = TimeModel::linear(&h);
    let batch = vec![&m; batch_lanes()];
    b.bench(|| simulate_many(black_box(&batch), &road, &cfg()).len());
}

#[divan::bench(sample_count = 10)]
fn hvrs_gas_spring(b: Bencher) {
    let (_, h, road, gas) = setup();
    let m = TimeModel::with_element(&h, gas).unwrap();
    b.bench(|| simulate(black_box(&m), &road, &cfg()).unwrap().metrics);
}

/// The design's kh, ch and a progressive spring (0.3·kh, s0 = 5 mm).
fn progressive(wrap: bool) -> (TimeModel, RoadSamples) {
    let (_, h, road, _) = setup();
    let e = Design::paper().physical(FrequencyModel::paper().unwrap().vehicle());
    let spring = ProgressiveSpring::new(0.3 * e.kh, 0.005).unwrap();
    let base = HvrsElement::linear(e.kh, e.ch).unwrap();
    let element = if wrap {
        base.with(Unlisted(spring))
    } else {
        base.with(spring)
    };
    (TimeModel::with_element(&h, element).unwrap(), road)
}

/// A law the inner loop does not know: every call forwarded.
#[derive(Debug)]
struct Unlisted(ProgressiveSpring);

impl ForceElement for Unlisted {
    fn name(&self) -> &'static str {
        "unlisted"
    }
    fn state(&self, s: f64, sd: f64) -> ElementState {
        self.0.state(s, sd)
    }
    fn linearised(&self) -> Linearised {
        self.0.linearised()
    }
    fn stiffest(&self, stroke: f64) -> Linearised {
        self.0.stiffest(stroke)
    }
}

#[divan::bench(sample_count = 10)]
fn progressive_listed(b: Bencher) {
    let (m, road) = progressive(false);
    b.bench(|| simulate(black_box(&m), &road, &cfg()).unwrap().metrics);
}

#[divan::bench(sample_count = 10)]
fn progressive_unlisted(b: Bencher) {
    let (m, road) = progressive(true);
    b.bench(|| simulate(black_box(&m), &road, &cfg()).unwrap().metrics);
}

/// Baseline: the same gas-spring model and RK4, written plainly with
/// nalgebra's heap-allocated vectors (what a first implementation looks
/// like); returns the mean shock-absorber power.
#[divan::bench(sample_count = 5)]
fn baseline_nalgebra_gas_spring(b: Bencher) {
    let (_, h, road, gas) = setup();
    let lin = TimeModel::with_element(&h, gas.clone()).unwrap();
    let m = lin.linear_matrices();
    let minv = DVector::from_iterator(3, (0..3).map(|i| 1.0 / m.m[(i, i)]));
    let (k, c, kr, cr) = (m.k.clone(), m.c.clone(), m.kr.clone(), m.cr.clone());
    let cs = h.dampers()[0].value;
    let rhs = |x: &DVector<f64>, z: f64, zv: f64| -> DVector<f64> {
        let q = x.rows(0, 3).into_owned();
        let v = x.rows(3, 3).into_owned();
        let mut f: DVector<f64> = -(&k * &q) - (&c * &v) + &kr * z + &cr * zv;
        let st = gas.state(q[2] - q[1], v[2] - v[1]);
        f[1] += st.force;
        f[2] -= st.force;
        let a = f.component_mul(&minv);
        let mut out = DVector::zeros(6);
        out.rows_mut(0, 3).copy_from(&v);
        out.rows_mut(3, 3).copy_from(&a);
        out
    };
    let dt = 1e-4;
    let steps = (road.period() / dt).round() as usize;
    b.bench(|| {
        let mut x = DVector::zeros(6);
        let mut power = 0.0;
        for n in 0..steps {
            let (z0, v0) = road.at(2 * n);
            let (zh, vh) = road.at(2 * n + 1);
            let (z1, v1) = road.at(2 * n + 2);
            let k1 = rhs(&x, z0, v0);
            let k2 = rhs(&(&x + &k1 * (dt / 2.0)), zh, vh);
            let k3 = rhs(&(&x + &k2 * (dt / 2.0)), zh, vh);
            let k4 = rhs(&(&x + &k3 * dt), z1, v1);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
            power += cs * (x[3] - x[4]).powi(2);
        }
        black_box(power / steps as f64)
    });
}

#[divan::bench(sample_count = 10)]
fn traditional_comfort(b: Bencher) {
    let (t, _, road, _) = setup();
    let m = TimeModel::linear(&t);
    b.bench(|| simulate(black_box(&m), &road, &comfort()).unwrap().metrics);
}

#[divan::bench(sample_count = 10)]
fn hvrs_linear_comfort(b: Bencher) {
    let (_, h, road, _) = setup();
    let m = TimeModel::linear(&h);
    b.bench(|| simulate(black_box(&m), &road, &comfort()).unwrap().metrics);
}

/// `batch_lanes()` linear HVRS cars in one batch, with the comfort metrics.
#[divan::bench(sample_count = 10)]
fn hvrs_linear_lanes_comfort(b: Bencher) {
    let (_, h, road, _) = setup();
    let m = TimeModel::linear(&h);
    let batch = vec![&m; batch_lanes()];
    b.bench(|| simulate_many(black_box(&batch), &road, &comfort()).len());
}

#[divan::bench(sample_count = 10)]
fn hvrs_gas_spring_comfort(b: Bencher) {
    let (_, h, road, gas) = setup();
    let m = TimeModel::with_element(&h, gas).unwrap();
    b.bench(|| simulate(black_box(&m), &road, &comfort()).unwrap().metrics);
}
