//! The files of one run: its result document, written as the run goes, and
//! its CSV table.

use super::{AtomicFile, JsonStream};
use crate::error::RunError;
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Where a run's files go.
#[derive(Debug, Clone)]
pub enum Target {
    /// The result document at `json` and, when the kind has a table, the
    /// CSV at `csv`; each appears only complete ([`AtomicFile`]), or is
    /// written directly to a device, FIFO or standard output (`-`).
    Files {
        /// The result document.
        json: PathBuf,
        /// The CSV table; `None`: none is written (the document goes to a
        /// stream, beside which there is no file), and [`Doc::csv_dropped`]
        /// says whether the run had one.
        csv: Option<PathBuf>,
    },
    /// In memory (tests and tools), returned by [`Doc::finish`].
    Memory,
}

enum Sink {
    File(AtomicFile),
    Memory(Vec<u8>),
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Sink::File(f) => f.write(buf),
            Sink::Memory(v) => v.write(buf),
        }
    }
    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        match self {
            Sink::File(f) => f.write_all(buf),
            Sink::Memory(v) => v.write_all(buf),
        }
    }
    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Sink::File(f) => f.flush(),
            Sink::Memory(_) => Ok(()),
        }
    }
}

impl Sink {
    /// The sink of the document or (`csv`) of its table; `None`: a table
    /// that has nowhere to go.
    fn open(target: &Target, csv: bool) -> Result<Option<Self>, RunError> {
        Ok(match target {
            Target::Files { json, .. } if !csv => Some(Sink::File(AtomicFile::create(json)?)),
            Target::Files { csv: Some(c), .. } => Some(Sink::File(AtomicFile::create(c)?)),
            Target::Files { csv: None, .. } => None,
            Target::Memory => Some(Sink::Memory(Vec::new())),
        })
    }
    /// Commits a file; gives back the bytes held in memory.
    fn close(self) -> Result<Option<Vec<u8>>, RunError> {
        match self {
            Sink::File(f) => f.commit().map(|()| None),
            Sink::Memory(v) => Ok(Some(v)),
        }
    }
}

struct Inner {
    json: JsonStream<Sink>,
    csv: Option<Sink>,
    /// The run wrote CSV text that had nowhere to go.
    csv_dropped: bool,
}

/// The result document and CSV table of one run, written as the run goes.
///
/// The run's envelope and kind write the document's fields in order
/// ([`Doc::fields`]), a kind with a long list writes it row by row
/// ([`Doc::begin_rows`], [`Doc::row`], [`Doc::end_rows`]) and its CSV line by
/// line ([`Doc::csv`]); nothing is visible at the target paths until
/// [`Doc::finish`], and a `Doc` dropped unfinished (an error) leaves nothing.
/// Shared between threads, it serialises the writes.
pub struct Doc {
    target: Target,
    inner: Mutex<Inner>,
}

/// What a finished [`Doc`] wrote, for a [`Target::Memory`] document.
#[derive(Debug, Default)]
pub struct Written {
    /// The result document.
    pub json: Option<Vec<u8>>,
    /// The CSV table, if the run wrote one.
    pub csv: Option<Vec<u8>>,
}

impl Doc {
    /// Opens the document at its target.
    pub fn new(target: Target) -> Result<Self, RunError> {
        let sink = Sink::open(&target, false)?
            .ok_or_else(|| Self::error(&target, false, std::io::Error::other("no sink")))?;
        let json = JsonStream::new(sink).map_err(|e| Self::error(&target, false, e))?;
        Ok(Self {
            target,
            inner: Mutex::new(Inner {
                json,
                csv: None,
                csv_dropped: false,
            }),
        })
    }

    fn error(target: &Target, csv: bool, source: std::io::Error) -> RunError {
        RunError::Write {
            path: match target {
                Target::Files { csv: Some(c), .. } if csv => c.clone(),
                Target::Files { json, .. } => json.clone(),
                Target::Memory => PathBuf::from("(memory)"),
            },
            source,
        }
    }

    fn with<R>(
        &self,
        f: impl FnOnce(&mut JsonStream<Sink>) -> std::io::Result<R>,
    ) -> Result<R, RunError> {
        let mut inner = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        f(&mut inner.json).map_err(|e| Self::error(&self.target, false, e))
    }

    /// Writes the fields of `value` (a struct or map) into the document.
    pub fn fields<T: Serialize + ?Sized>(&self, value: &T) -> Result<(), RunError> {
        self.with(|j| j.fields(value))
    }

    /// Opens the field `key` as a list written row by row.
    pub fn begin_rows(&self, key: &str) -> Result<(), RunError> {
        self.with(|j| j.begin_rows(key))
    }

    /// Writes one row of the open list.
    pub fn row<T: Serialize + ?Sized>(&self, value: &T) -> Result<(), RunError> {
        self.with(|j| j.row(value))
    }

    /// Writes one row of the open list from its text ([`super::row_text`]).
    pub fn row_raw(&self, text: &str) -> Result<(), RunError> {
        self.with(|j| j.row_raw(text))
    }

    /// Closes the open list.
    pub fn end_rows(&self) -> Result<(), RunError> {
        self.with(|j| j.end_rows())
    }

    /// Appends text to the CSV table (created on the first call).
    pub fn csv(&self, text: &str) -> Result<(), RunError> {
        let mut inner = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        if inner.csv.is_none() && !inner.csv_dropped {
            inner.csv = Sink::open(&self.target, true)?;
            inner.csv_dropped = inner.csv.is_none();
        }
        match inner.csv.as_mut() {
            Some(sink) => sink
                .write_all(text.as_bytes())
                .map_err(|e| Self::error(&self.target, true, e)),
            None => Ok(()),
        }
    }

    /// True when the run had a CSV table and the target has no place for
    /// one (a document written to a stream).
    pub fn csv_dropped(&self) -> bool {
        let inner = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        inner.csv_dropped
    }

    /// The CSV's path, if the run wrote one to a file.
    pub fn csv_path(&self) -> Option<&Path> {
        let inner = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        match (&self.target, inner.csv.is_some()) {
            (Target::Files { csv: Some(csv), .. }, true) => Some(csv.as_path()),
            _ => None,
        }
    }

    /// Closes the document and puts both files in place.
    pub fn finish(self) -> Result<Written, RunError> {
        let Inner { json, csv, .. } = self.inner.into_inner().unwrap_or_else(|p| p.into_inner());
        let json = json
            .finish()
            .map_err(|e| Self::error(&self.target, false, e))?;
        let csv = csv.map(Sink::close).transpose()?.flatten();
        Ok(Written {
            json: json.close()?,
            csv,
        })
    }
}
