//! Bad physical input: each invalid field gives its own typed error naming the
//! field and the value; nothing panics.

use suspension::{Design, ModelError, Road, RoadClass, Vehicle};

#[test]
fn vehicle_fields() {
    let ok = [2400.0, 125.0, 154e3, 1.94e6, 786.0, 9.8];
    let names = ["ms", "mu", "ks", "ku", "cu", "g"];
    for (i, name) in names.iter().enumerate() {
        for bad in [-1.0, f64::NAN, f64::INFINITY, 0.0] {
            if *name == "cu" && bad == 0.0 {
                continue; // a tyre without damping is valid
            }
            let mut v = ok;
            v[i] = bad;
            let err = Vehicle::new(v[0], v[1], v[2], v[3], v[4], v[5]).unwrap_err();
            let msg = err.to_string();
            assert!(msg.starts_with(&format!("{name}:")), "{msg}");
            assert!(msg.contains(&format!("(got {bad})")), "{msg}");
        }
    }
    assert!(Vehicle::new(ok[0], ok[1], ok[2], ok[3], 0.0, ok[5]).is_ok());
}

#[test]
fn design_fields() {
    let names = ["delta", "chi", "varsigma", "u_h", "xi"];
    for (i, name) in names.iter().enumerate() {
        for bad in [-0.5, 0.0, f64::NAN] {
            let mut v = [1.5, 5.0, 0.01, 0.1, 0.25];
            v[i] = bad;
            let err = Design::new(v[0], v[1], v[2], v[3], v[4]).unwrap_err();
            assert!(
                matches!(err, ModelError::NotPositive { field, .. } if field == *name),
                "{err}"
            );
            assert_eq!(
                err.to_string(),
                format!("{name}: must be finite and positive (got {bad})")
            );
        }
    }
}

#[test]
fn road_fields() {
    assert!(
        Road::from_kmh(RoadClass::D, 0.0)
            .unwrap_err()
            .to_string()
            .starts_with("speed_kmh:")
    );
    assert!(Road::from_kmh(RoadClass::D, -60.0).is_err());
    let err = RoadClass::from_letter("J").unwrap_err().to_string();
    assert!(err.contains("\"J\""), "{err}");
}
