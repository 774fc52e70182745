//! Prints every metric of the paper's design: the traditional suspension, the
//! HVRS under the paper's P(H) blend, and the unblended HVRS.
//!
//! `cargo run --release -p suspension --example paper_point`

use suspension::{Design, FrequencyModel, Metric};

fn main() -> Result<(), suspension::ModelError> {
    let model = FrequencyModel::paper()?;
    let m = model.evaluate(&Design::paper())?;
    if let Some(p) = model.peak() {
        println!("M = {:.6} at {:.4} Hz", p.amplitude, p.frequency_hz);
    }
    println!(
        "{:<16} {:>14} {:>14} {:>14}",
        "metric", "traditional", "hvrs", "hvrs_linear"
    );
    for metric in Metric::ALL {
        println!(
            "{:<16} {:>14.8} {:>14.8} {:>14.8}",
            metric.name(),
            metric.get(&m.traditional),
            metric.get(&m.hvrs),
            metric.get(&m.hvrs_linear)
        );
    }
    Ok(())
}
