//! Measured road profiles: a generated ISO 8608 profile written as a CSV of
//! distance and elevation, read back by a `simulate` study, simulated, and
//! its spectrum placed in the ISO classes; bad files are one-line errors.

use optimize::{RunOptions, run};
use serde_json::Value;
use std::path::{Path, PathBuf};
use suspension::time::{
    MeasuredProfile, ProfileSpec, RoadSamples, SimulationConfig, TimeModel, simulate,
};
use suspension::{Design, FrequencyModel, TimeMetric};

const H: f64 = 5e-5;
const WARMUP: f64 = 2.0;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hvrs-measured-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The paper's road over 20 s and the record a profilometer would give of
/// it: the last `WARMUP` s of the period, then the whole period, at the
/// road's own sample spacing (distance v·t).
fn generated() -> (RoadSamples, Vec<(f64, f64)>) {
    let spec = ProfileSpec {
        duration_s: 20.0,
        ..ProfileSpec::paper()
    };
    let road = RoadSamples::generate(&spec, H).unwrap();
    let v = spec.road.speed();
    let n = road.len();
    let w = (WARMUP / H).round() as usize;
    let points = (0..=n + w)
        .map(|k| (v * H * k as f64, road.at((k + n - w) % n).0))
        .collect();
    (road, points)
}

fn write_csv(path: &Path, points: &[(f64, f64)]) {
    let mut text = String::from("distance_m,elevation_m\n");
    for (x, z) in points {
        text.push_str(&format!("{x},{z}\n"));
    }
    std::fs::write(path, text).unwrap();
}

fn run_study(dir: &Path, road: &str) -> Result<Value, String> {
    let text = format!(
        r#"{{"kind": "simulate", "road": {road}, "integrator": {{"method": "rk4", "dt_s": 1e-4}},
            "designs": [{{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}}]}}"#
    );
    let path = dir.join("study.json");
    let study = optimize::kinds::parse(&text, &path).map_err(|e| e.to_string())?;
    let out = run(
        study.as_ref(),
        &text,
        &path,
        RunOptions {
            quiet: true,
            ..RunOptions::default()
        },
    )
    .map_err(|e| e.to_string())?;
    Ok(out.json())
}

#[test]
fn a_generated_profile_round_trips_through_a_csv() {
    let d = dir("round-trip");
    let (road, points) = generated();
    write_csv(&d.join("road.csv"), &points);
    let out = run_study(&d, r#"{"profile": "road.csv", "warmup_s": 2}"#).unwrap();
    // The file's points come back bit for bit.
    let read = optimize::study::road::read_profile(
        "road.csv",
        "road.profile",
        &optimize::study::Ctx::new(&d.join("study.json")),
    )
    .unwrap();
    let (x, z) = read.points();
    assert_eq!(x.len(), points.len());
    assert!(
        x.iter()
            .zip(z)
            .zip(&points)
            .all(|((x, z), p)| *x == p.0 && *z == p.1)
    );
    // The study simulates exactly what the profile read in memory gives.
    let design = Design::new(1.5, 5.0, 0.01, 0.1, 0.25).unwrap();
    let (_, hvrs) = FrequencyModel::paper().unwrap().networks(&design).unwrap();
    // As the study builds it: the linear HVRS element is the network itself.
    let model = TimeModel::linear(&hvrs);
    // As the study runs it: with the comfort metrics.
    let cfg = SimulationConfig {
        warmup_s: WARMUP,
        comfort: true,
        ..SimulationConfig::default()
    };
    let speed = 60.0 / 3.6;
    let in_memory = MeasuredProfile::new(
        points.iter().map(|p| p.0).collect(),
        points.iter().map(|p| p.1).collect(),
    )
    .unwrap();
    let measured = simulate(&model, &in_memory.samples(speed, H, WARMUP).unwrap(), &cfg)
        .unwrap()
        .metrics;
    let row = &out["results"][0]["hvrs"];
    for m in TimeMetric::ALL {
        let (a, b) = (row[m.name()].as_f64().unwrap(), m.get(&measured));
        assert!(
            (a - b).abs() <= 1e-12 * b.abs().max(1e-300),
            "{}: {a} vs {b}",
            m.name()
        );
    }
    // Against the generated road itself: the elevations are the same
    // samples, the velocities the spline's slope at them instead of the
    // synthesised derivative (the only difference). At the knots of a
    // uniform grid a cubic spline's slope is fourth-order accurate; with
    // 200 points per wavelength at 100 Hz the metrics agree to 6.8e-13.
    let direct = simulate(&model, &road, &cfg).unwrap().metrics;
    let mut worst: f64 = 0.0;
    for m in [
        TimeMetric::AccelRms,
        TimeMetric::DeflectionRms,
        TimeMetric::PowerDamper,
        TimeMetric::PowerHvrs,
        TimeMetric::HvrsStrokeRms,
    ] {
        let rel = (m.get(&measured) / m.get(&direct) - 1.0).abs();
        worst = worst.max(rel);
        assert!(
            rel < 1e-11,
            "{}: measured {} vs generated {}",
            m.name(),
            m.get(&measured),
            m.get(&direct)
        );
    }
    eprintln!("round trip against the generated road: worst {worst:.2e}");
    // Its spectrum is class D in every octave the road holds, and the fit
    // finds the standard's waviness.
    let report = &out["conventions"]["profile"];
    assert_eq!(report["generator"], "measured");
    assert_eq!(report["periodic"], false);
    let octaves = report["measured"]["octaves"].as_array().unwrap();
    let held: Vec<&Value> = octaves
        .iter()
        .filter(|o| {
            let n = o["centre_cycles_per_m"].as_f64().unwrap();
            (0.05..=3.5).contains(&n)
        })
        .collect();
    assert!(held.len() >= 5, "{octaves:?}");
    for o in held {
        assert_eq!(o["class"], "D", "{o}");
        let g = o["gd_n0_m3"].as_f64().unwrap();
        assert!((g / 1024e-6 - 1.0).abs() < 0.25, "{o}");
    }
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_profiles_are_one_line_errors() {
    let d = dir("bad");
    let write = |name: &str, text: &str| std::fs::write(d.join(name), text).unwrap();
    let good: String = (0..2000)
        .map(|i| format!("{},{}\n", i as f64 * 0.1, 0.0))
        .collect();
    write("good.csv", &good);
    write(
        "back.csv",
        &format!("0,0\n0.1,0\n0.3,0\n0.2,0\n{}", &good[..200]),
    );
    write("nan.csv", &format!("x,z\n0,0\n0.1,NaN\n{good}"));
    write("words.csv", "0,0\n0.1,oops\n");
    let cases = [
        (r#"{"profile": "missing.csv"}"#, "road.profile: cannot read"),
        (
            r#"{"profile": "back.csv"}"#,
            "line 4: distance 0.2 m does not increase (the point before is at 0.3 m)",
        ),
        (
            r#"{"profile": "nan.csv"}"#,
            "line 3: distance 0.1 m, elevation NaN m: both must be finite",
        ),
        (
            r#"{"profile": "words.csv"}"#,
            "line 2: expected two numbers",
        ),
        // 199.9 m at 60 km/h is 12 s: not enough for 12 s of warm-up and 1 s.
        (
            r#"{"profile": "good.csv", "warmup_s": 12}"#,
            "must cover warmup_s = 12 s and at least 1 s measured",
        ),
    ];
    for (road, want) in cases {
        let err = run_study(&d, road).err().unwrap_or_default();
        assert!(err.contains(want), "{road}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    assert!(run_study(&d, r#"{"profile": "good.csv", "warmup_s": 2}"#).is_ok());
    // Too short is a study error, found when the study is read (exit 2),
    // with the integrator's own sampling.
    let text = r#"{"kind": "simulate", "road": {"profile": "good.csv", "warmup_s": 12},
        "designs": [{"delta": 1.5, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.25}]}"#;
    let err = optimize::kinds::parse(text, &d.join("study.json"))
        .err()
        .map(|e| e.to_string());
    assert!(
        err.as_deref()
            .is_some_and(|e| e.contains("road.profile: the measured profile is 199.9000 m long")),
        "{err:?}"
    );
    std::fs::remove_dir_all(&d).ok();
}
