//! Rows computed a chunk at a time in parallel and written in order, the
//! writing of one chunk overlapping the computing of the next.

use std::ops::Range;

/// Computes `range` chunk by chunk (`compute` gets each chunk's indices and
/// runs them in parallel itself) and hands each chunk's result, in order,
/// to `write`, which writes chunk k while chunk k + 1 is computed (the two
/// run side by side in rayon's pool, so a run on n threads keeps n busy).
///
/// `compute` returns `Ok(None)` to stop (an interruption): the chunks
/// before it are written, nothing after. The first error of either stops
/// the run and is returned (a compute error before a write error of the
/// same step).
pub fn in_order<C: Send, E: Send>(
    range: Range<usize>,
    chunk: usize,
    compute: impl Fn(Range<usize>) -> Result<Option<C>, E> + Sync,
    mut write: impl FnMut(C) -> Result<(), E> + Send,
) -> Result<(), E> {
    let chunk = chunk.max(1);
    let mut starts = range.clone().step_by(chunk);
    let mut pending: Option<C> = None;
    loop {
        let next = starts.next().map(|s| s..(s + chunk).min(range.end));
        let ready = pending.take();
        let (written, computed) = rayon::join(
            || ready.map_or(Ok(()), &mut write),
            || next.map_or(Ok(None), &compute),
        );
        match (computed, written) {
            (Err(e), _) | (_, Err(e)) => return Err(e),
            (Ok(Some(c)), Ok(())) => pending = Some(c),
            (Ok(None), Ok(())) => return Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;

    fn squares(r: Range<usize>) -> Result<Option<Vec<usize>>, String> {
        Ok(Some(r.into_par_iter().map(|i| i * i).collect()))
    }

    /// Every index once, in order, whatever the chunk and the range.
    #[test]
    fn writes_every_chunk_in_order() {
        for (range, chunk) in [(0..0, 3), (0..1, 3), (5..17, 4), (0..100, 7), (3..9, 100)] {
            let mut got = Vec::new();
            in_order(range.clone(), chunk, squares, |c| {
                got.extend(c);
                Ok(())
            })
            .unwrap();
            let want: Vec<usize> = range.map(|i| i * i).collect();
            assert_eq!(got, want);
        }
    }

    /// A stop writes the chunks before it and nothing after.
    #[test]
    fn a_stop_ends_after_the_chunks_before_it() {
        let mut got = Vec::new();
        in_order(
            0..100,
            10,
            |r| if r.start >= 30 { Ok(None) } else { squares(r) },
            |c| {
                got.extend(c);
                Ok(())
            },
        )
        .unwrap();
        assert_eq!(got, (0..30).map(|i| i * i).collect::<Vec<_>>());
    }

    /// An error of either side stops the run.
    #[test]
    fn errors_stop_the_run() {
        let failing = |r: Range<usize>| {
            if r.start >= 20 {
                Err(format!("at {}", r.start))
            } else {
                squares(r)
            }
        };
        let mut n = 0;
        let e = in_order(0..100, 10, failing, |c| {
            n += c.len();
            Ok(())
        });
        assert_eq!(e, Err("at 20".to_string()));
        assert!(n <= 20);
        let mut writes = 0;
        let e = in_order(0..100, 10, squares, |_| {
            writes += 1;
            if writes == 2 {
                Err("full".to_string())
            } else {
                Ok(())
            }
        });
        assert_eq!(e, Err("full".to_string()));
        assert_eq!(writes, 2);
    }
}
