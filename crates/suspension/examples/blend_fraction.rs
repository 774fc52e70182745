//! How often the paper's P(H) blend is active: the fraction of grid points
//! with P(H) < 1, over random designs within the study bounds.
//!
//! `cargo run --release -p suspension --example blend_fraction`
use suspension::FrequencyModel;
use suspension::frequency::{
    TransferSet,
    fast::{Needs, pair_sums},
};
use suspension::samples::random_designs;

fn main() -> Result<(), suspension::ModelError> {
    let model = FrequencyModel::paper()?;
    let designs = random_designs(10_000, 1);
    let mut points = 0usize;
    for d in &designs {
        let (t, h) = model.networks(d)?;
        let s = pair_sums(
            &TransferSet::new(&t),
            &TransferSet::new(&h),
            model.grid(),
            model.blend(),
            model.mh(d),
            Needs::ALL,
        );
        points += s.blended_points;
    }
    let total = designs.len() * model.grid().len();
    println!(
        "P(H) < 1 at {points} of {total} design-frequency pairs ({:.2} %)",
        100.0 * points as f64 / total as f64
    );
    Ok(())
}
