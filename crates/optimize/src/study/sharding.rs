//! How a kind's runs split into shards (`--shard I/N`) and how `optimize
//! merge` joins them back: rows concatenated, or, for a kind whose shards
//! each keep a piece of one result (a front), the kind's own merge
//! ([`FrontMerge`]), so that `merge` knows no kind.

use std::path::{Path, PathBuf};

/// How a kind's runs split into shards and merge back.
#[derive(Debug, Clone, Copy)]
pub enum Sharding {
    /// The kind runs whole.
    None,
    /// One row per item of the work list under this field, written as
    /// computed in bounded memory; a merge concatenates the shards' rows.
    Rows(&'static str),
    /// A shard works on its piece of the list and keeps a piece of one
    /// result (a front); a merge joins the pieces as the kind says.
    Front(&'static FrontMerge),
}

impl Sharding {
    /// The result's field that a merge joins.
    pub fn field(self) -> Option<&'static str> {
        match self {
            Sharding::None => None,
            Sharding::Rows(f) => Some(f),
            Sharding::Front(m) => Some(m.field),
        }
    }

    /// Whether the kind runs whole.
    pub fn is_none(self) -> bool {
        matches!(self, Sharding::None)
    }
}

/// A study's work list, which shards split.
#[derive(Debug, Clone, Copy)]
pub struct Work {
    /// The result's field a merge joins (`"designs"`, `"front"`).
    pub rows: &'static str,
    /// Items in the whole list (designs, sample points).
    pub len: usize,
}

/// The merge of a kind whose shards each keep a piece of one result.
pub struct FrontMerge {
    /// The result's field holding a shard's piece (`"front"`).
    pub field: &'static str,
    /// The fields that are a shard's piece's own (they may differ between
    /// shards), made anew by [`FrontMerge::merge`]; every other field must
    /// be equal in every shard.
    pub own: &'static [&'static str],
    /// Joins the shards' pieces.
    pub merge: fn(&Pieces) -> Result<Joined, PieceError>,
}

impl std::fmt::Debug for FrontMerge {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.debug_struct("FrontMerge")
            .field("field", &self.field)
            .field("own", &self.own)
            .finish_non_exhaustive()
    }
}

/// The shards of one study, checked and in shard order, as a merge reads
/// them.
pub struct Pieces<'a> {
    /// Each shard's result.
    pub shards: &'a [Piece<'a>],
    /// Items in the whole work list.
    pub of: usize,
    /// Model evaluations, summed over the shards.
    pub evaluations: u64,
}

/// One shard's result: its file and the text of each top-level field's
/// value as written (`None` at a list of rows streamed).
#[derive(Clone, Copy)]
pub struct Piece<'a> {
    /// The shard's result file (named in errors).
    pub path: &'a Path,
    /// Its fields, in the document's order.
    pub fields: &'a [(String, Option<String>)],
}

impl<'a> Piece<'a> {
    /// The text of field `key`'s value, if it has one.
    pub fn raw(&self, key: &str) -> Option<&'a str> {
        self.fields
            .iter()
            .find(|(k, _)| k == key)
            .and_then(|(_, v)| v.as_deref())
    }

    /// Field `key`'s value, read as `T`.
    pub fn read<T: serde::de::DeserializeOwned>(&self, key: &str) -> Result<T, PieceError> {
        self.raw(key)
            .and_then(|r| serde_json::from_str(r).ok())
            .ok_or_else(|| self.error(format!("has no \"{key}\"")))
    }

    /// An error about this shard.
    pub fn error(&self, message: impl Into<String>) -> PieceError {
        PieceError {
            path: self.path.to_path_buf(),
            message: message.into(),
        }
    }
}

/// The merged pieces: the text of each field a kind makes anew (as written
/// at depth 1, [`crate::output::field_text`]; `None`: the field is left out
/// of the result), and the length of the merged list.
#[derive(Debug, Default)]
pub struct Joined {
    /// Each field made anew, by name.
    pub fields: Vec<(&'static str, Option<String>)>,
    /// Items in the merged list (points of the merged front).
    pub rows: usize,
    /// The merged result's CSV table, made anew, for a kind whose table is
    /// computed from the whole result (written when the shards were run
    /// with one); `None`: the pieces have no table to merge.
    pub csv: Option<String>,
}

/// Why a shard's piece cannot be merged.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct PieceError {
    /// The shard's result file.
    pub path: PathBuf,
    /// What is wrong with it.
    pub message: String,
}
