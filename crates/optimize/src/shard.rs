//! Shards: the I-th of N disjoint, contiguous pieces of a study's work list
//! (its designs or sample indices), chosen from the study alone so that any
//! machine computes the same piece; from `--shard I/N` or a Slurm array
//! job's environment.

use serde::{Deserialize, Serialize};
use std::ops::Range;

/// Piece `index` (0-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// Which piece, 0 ≤ index < count.
    pub index: usize,
    /// How many pieces.
    pub count: usize,
}

impl Shard {
    /// A shard, if `index < count`.
    pub fn new(index: usize, count: usize) -> Result<Self, String> {
        if count == 0 {
            return Err("N must be at least 1".into());
        }
        if index >= count {
            return Err(format!("I must be below N = {count} (I counts from 0)"));
        }
        Ok(Self { index, count })
    }

    /// The shard's piece of a work list of `len` items: pieces differ in
    /// length by one at most and those of shards 0, 1, …, N−1 concatenate
    /// to `0..len`.
    pub fn range(self, len: usize) -> Range<usize> {
        let at = |i: usize| (i as u128 * len as u128 / self.count as u128) as usize;
        at(self.index)..at(self.index + 1)
    }

    /// The shard of a Slurm array task, from the variables Slurm sets in
    /// each task (`SLURM_ARRAY_TASK_ID`, `_MIN`, `_STEP`, `_COUNT`, `_MAX`),
    /// read through `var`: index (ID − MIN)/STEP of COUNT. `None` outside an
    /// array job.
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Option<Result<Self, String>> {
        let id = var("SLURM_ARRAY_TASK_ID")?;
        let num = |name: &str| -> Result<Option<usize>, String> {
            var(name)
                .map(|v| {
                    v.trim()
                        .parse::<usize>()
                        .map_err(|_| format!("{name}={v:?} is not a whole number"))
                })
                .transpose()
        };
        Some((|| {
            let id: usize = id
                .trim()
                .parse()
                .map_err(|_| format!("SLURM_ARRAY_TASK_ID={id:?} is not a whole number"))?;
            let min = num("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let step = num("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
            let count = match (num("SLURM_ARRAY_TASK_COUNT")?, num("SLURM_ARRAY_TASK_MAX")?) {
                (Some(c), _) => c,
                (None, Some(max)) if max >= min => (max - min) / step + 1,
                _ => return Err("SLURM_ARRAY_TASK_COUNT is not set".into()),
            };
            if id < min || (id - min) % step != 0 {
                return Err(format!(
                    "SLURM_ARRAY_TASK_ID={id} is not MIN + k·STEP (MIN {min}, STEP {step}): \
                     give --shard I/N"
                ));
            }
            Self::new((id - min) / step, count)
                .map_err(|e| format!("array task {id} of {count}: {e}: give --shard I/N"))
        })())
    }
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("{s:?} is not I/N (e.g. 0/4: the first of four pieces)"))?;
        let whole = |t: &str| {
            t.trim()
                .parse::<usize>()
                .map_err(|_| format!("{s:?} is not I/N with whole numbers I and N"))
        };
        Self::new(whole(i)?, whole(n)?)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// What a shard's result records of its piece (in its provenance).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardRecord {
    /// Which piece, from 0.
    pub index: usize,
    /// How many pieces.
    pub count: usize,
    /// The result's field that holds the rows.
    pub rows: String,
    /// The piece's work items, `[start, end)` in the study's work list.
    pub range: [usize; 2],
    /// The length of the study's whole work list.
    pub of: usize,
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    #[test]
    fn pieces_cover_the_list_once_in_order() {
        for len in [0, 1, 2, 7, 100, 1001] {
            for count in 1..=9 {
                let mut next = 0;
                for index in 0..count {
                    let r = Shard { index, count }.range(len);
                    assert_eq!(r.start, next);
                    assert!(r.len() == len / count || r.len() == len / count + 1);
                    next = r.end;
                }
                assert_eq!(next, len);
            }
        }
    }

    #[test]
    fn parses_i_of_n() {
        assert_eq!("2/4".parse::<Shard>(), Ok(Shard { index: 2, count: 4 }));
        for bad in ["4/4", "1/0", "a/2", "3", "-1/2", "1/2/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    fn env(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let m: HashMap<String, String> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |k| m.get(k).cloned()
    }

    #[test]
    fn slurm_arrays_from_zero_one_and_with_a_step() {
        assert_eq!(Shard::from_slurm(env(&[])), None);
        let zero = env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(
            Shard::from_slurm(zero),
            Some(Ok(Shard { index: 3, count: 4 }))
        );
        let one = env(&[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "4"),
        ]);
        assert_eq!(
            Shard::from_slurm(one),
            Some(Ok(Shard { index: 0, count: 4 }))
        );
        let step = env(&[
            ("SLURM_ARRAY_TASK_ID", "20"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_STEP", "5"),
            ("SLURM_ARRAY_TASK_MAX", "25"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(
            Shard::from_slurm(step),
            Some(Ok(Shard { index: 2, count: 4 }))
        );
        let gap = env(&[
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]);
        assert!(matches!(Shard::from_slurm(gap), Some(Err(_))));
    }
}
