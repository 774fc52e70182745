//! Arbitrary input into the study parser: an error or a study, never a panic.

use optimize::kinds::{KINDS, parse};
use proptest::prelude::*;
use std::path::Path;

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = parse(&text, Path::new("fuzz.json"));
    }

    #[test]
    fn json_shaped_text(kind in proptest::sample::select(kind_names()),
                        key in "[a-z_]{1,12}",
                        value in "(-?[0-9]{1,4}(\\.[0-9]{1,3})?(e[-+]?[0-9]{1,3})?|\"[A-Z]\"|null|true|\\[\\]|\\{\\})") {
        let text = format!(r#"{{"kind": "{kind}", "{key}": {value}, "designs": [{{"delta": 1, "chi": 1, "varsigma": 0.01, "u_h": 0.1, "xi": {value}}}]}}"#);
        let _ = parse(&text, Path::new("fuzz.json"));
    }
}

/// Every kind the registry knows, and one it does not.
fn kind_names() -> Vec<&'static str> {
    KINDS.iter().map(|k| k.name).chain(["x"]).collect()
}
