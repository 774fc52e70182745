//! Values named by metric, as results write them and read them back: a
//! JSON object in the values' order (`{"power_total": 3057.2, "accel_rms":
//! 2.86}`), each name one of the registry's (`suspension::Metric`,
//! `suspension::TimeMetric`). Below both the kinds and the verdicts, which
//! share it.

use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize};

/// Named values serialised as a JSON object in their order
/// (`{"power_total": 3057.2, "accel_rms": 2.86}`).
#[derive(Debug, Clone, PartialEq)]
pub struct Named<T = f64>(pub Vec<(&'static str, T)>);

impl<T: Serialize> Serialize for Named<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// A metric's name read back from a result: the name of the metric (or
/// time-domain metric) it spells, as the registry holds it, or the words of
/// an unknown name.
pub fn known_metric(name: &str) -> Result<&'static str, String> {
    suspension::Metric::from_name(name)
        .map(suspension::Metric::name)
        .or_else(|| suspension::TimeMetric::from_name(name).map(suspension::TimeMetric::name))
        .ok_or_else(|| format!("unknown metric {name:?}"))
}

/// Named values read back in their order, each name a metric's.
impl<'de, T: Deserialize<'de>> Deserialize<'de> for Named<T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> serde::de::Visitor<'de> for Visit<T> {
            type Value = Named<T>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object of values by metric name")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut a: A,
            ) -> Result<Named<T>, A::Error> {
                let mut v = Vec::new();
                while let Some((k, x)) = a.next_entry::<String, T>()? {
                    let name = known_metric(&k).map_err(serde::de::Error::custom)?;
                    v.push((name, x));
                }
                Ok(Named(v))
            }
        }
        d.deserialize_map(Visit(std::marker::PhantomData))
    }
}
