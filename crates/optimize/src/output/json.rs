//! A pretty-printed JSON object written field by field, with one array
//! written element by element, byte for byte as `serde_json`'s pretty
//! printer writes the whole object (two spaces a level).

use serde::Serialize;
use std::io::{self, Write};

/// The top-level object of a result document, written as it is computed.
///
/// [`JsonStream::fields`] writes a struct's fields as the object's own (as
/// `#[serde(flatten)]` would), [`JsonStream::begin_rows`],
/// [`JsonStream::row`] and [`JsonStream::end_rows`] write one field whose
/// value is an array, one element at a time. The text is exactly what
/// `serde_json::to_writer_pretty` gives for the same object held whole
/// (tested), so a streamed result reads like any other.
pub struct JsonStream<W: Write> {
    w: W,
    fields: usize,
    rows: Option<usize>,
}

/// Indentation of an array element inside the top-level object.
const ROW_INDENT: &str = "\n    ";

impl<W: Write> JsonStream<W> {
    /// Starts the object.
    pub fn new(mut w: W) -> io::Result<Self> {
        w.write_all(b"{")?;
        Ok(Self {
            w,
            fields: 0,
            rows: None,
        })
    }

    fn next_field(&mut self) -> io::Result<()> {
        if self.rows.is_some() {
            return Err(io::Error::other("a field inside the rows"));
        }
        let sep: &[u8] = if self.fields == 0 { b"\n  " } else { b",\n  " };
        self.fields += 1;
        self.w.write_all(sep)
    }

    /// Writes the fields of `value`, which must serialise as an object (an
    /// empty one writes nothing).
    pub fn fields<T: Serialize + ?Sized>(&mut self, value: &T) -> io::Result<()> {
        let text = serde_json::to_string_pretty(value)?;
        if text == "{}" {
            return Ok(());
        }
        let inner = text
            .strip_prefix("{\n  ")
            .and_then(|t| t.strip_suffix("\n}"))
            .ok_or_else(|| io::Error::other("fields of a value that is not an object"))?;
        self.next_field()?;
        self.w.write_all(inner.as_bytes())
    }

    /// Writes one field whose value is JSON text as it stands in a document
    /// at this depth (a value read back from a document as it stands).
    pub fn field_raw(&mut self, key: &str, raw: &str) -> io::Result<()> {
        self.next_field()?;
        serde_json::to_writer(&mut self.w, key)?;
        self.w.write_all(b": ")?;
        self.w.write_all(raw.as_bytes())
    }

    /// Opens the field `key` as an array.
    pub fn begin_rows(&mut self, key: &str) -> io::Result<()> {
        self.next_field()?;
        serde_json::to_writer(&mut self.w, key)?;
        self.w.write_all(b": [")?;
        self.rows = Some(0);
        Ok(())
    }

    /// Writes one element of the open array.
    pub fn row<T: Serialize + ?Sized>(&mut self, value: &T) -> io::Result<()> {
        self.row_raw(&row_text(value)?)
    }

    /// Writes one element of the open array as JSON text as it stands in a
    /// document at this depth.
    pub fn row_raw(&mut self, raw: &str) -> io::Result<()> {
        let n = self
            .rows
            .as_mut()
            .ok_or_else(|| io::Error::other("a row outside the rows"))?;
        let first = *n == 0;
        *n += 1;
        if !first {
            self.w.write_all(b",")?;
        }
        self.w.write_all(ROW_INDENT.as_bytes())?;
        self.w.write_all(raw.as_bytes())
    }

    /// Closes the open array.
    pub fn end_rows(&mut self) -> io::Result<()> {
        match self.rows.take() {
            Some(0) => self.w.write_all(b"]"),
            Some(_) => self.w.write_all(b"\n  ]"),
            None => Err(io::Error::other("no rows to end")),
        }
    }

    /// Closes the object (and a trailing newline) and returns the writer.
    pub fn finish(mut self) -> io::Result<W> {
        if self.rows.is_some() {
            self.end_rows()?;
        }
        self.w
            .write_all(if self.fields == 0 { b"}\n" } else { b"\n}\n" })?;
        Ok(self.w)
    }
}

/// The text of an element of the rows array as it stands in the document
/// (for rows rendered in parallel and written with
/// [`JsonStream::row_raw`] in order): serde_json's pretty layout, two
/// levels deeper, written in one pass.
pub fn row_text<T: Serialize + ?Sized>(value: &T) -> io::Result<String> {
    let mut out = Vec::with_capacity(2048);
    let mut ser = serde_json::Serializer::with_formatter(&mut out, RowFormatter::new());
    value.serialize(&mut ser)?;
    // serde_json writes only valid UTF-8.
    String::from_utf8(out).map_err(io::Error::other)
}

/// The text of a top-level field's value as the document writes it
/// (serde_json's pretty layout, indented as at depth 1), for
/// [`JsonStream::field_raw`]; `null` for a value that cannot be serialised.
pub fn field_text(value: &impl Serialize) -> String {
    serde_json::to_string_pretty(value)
        .unwrap_or_else(|_| "null".into())
        .replace('\n', "\n  ")
}

/// serde_json's `PrettyFormatter` (two spaces a level) starting at the
/// depth of a row: its lines indented as [`ROW_INDENT`] indents them.
struct RowFormatter {
    depth: usize,
    has_value: bool,
}

impl RowFormatter {
    /// Rows are elements of an array inside the top-level object.
    const DEPTH: usize = 2;

    fn new() -> Self {
        Self {
            depth: Self::DEPTH,
            has_value: false,
        }
    }

    fn newline<W: ?Sized + Write>(&self, w: &mut W, comma: bool) -> io::Result<()> {
        // A comma, a newline and the indentation, in one write.
        const LINE: &[u8] = b",\n                                                              ";
        let (mut from, mut n) = (usize::from(!comma), 2 * self.depth);
        loop {
            let k = n.min(LINE.len() - 2);
            w.write_all(&LINE[from..2 + k])?;
            n -= k;
            if n == 0 {
                return Ok(());
            }
            from = 2;
        }
    }

    fn open<W: ?Sized + Write>(&mut self, w: &mut W, bracket: &[u8]) -> io::Result<()> {
        self.depth += 1;
        self.has_value = false;
        w.write_all(bracket)
    }

    fn close<W: ?Sized + Write>(&mut self, w: &mut W, bracket: &[u8]) -> io::Result<()> {
        self.depth -= 1;
        if self.has_value {
            self.newline(w, false)?;
        }
        w.write_all(bracket)
    }
}

impl serde_json::ser::Formatter for RowFormatter {
    fn begin_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.open(w, b"[")
    }

    fn end_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.close(w, b"]")
    }

    fn begin_array_value<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        self.newline(w, !first)
    }

    fn end_array_value<W: ?Sized + Write>(&mut self, _w: &mut W) -> io::Result<()> {
        self.has_value = true;
        Ok(())
    }

    fn begin_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.open(w, b"{")
    }

    fn end_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.close(w, b"}")
    }

    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        self.newline(w, !first)
    }

    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }

    fn end_object_value<W: ?Sized + Write>(&mut self, _w: &mut W) -> io::Result<()> {
        self.has_value = true;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// The streamed text equals serde_json's for the whole object.
    #[test]
    fn streamed_equals_whole() {
        let head = json!({"kind": "sweep", "description": null, "units": {"a": "W", "b": {}}});
        let rows = [
            json!({"design": {"x": 1.5, "y": [1, 2]}, "ok": true, "s": "a\nb"}),
            json!([]),
            json!({}),
            json!(3.25e-12),
            json!({"a": [{"b": [[], [{}]]}, {}], "c": {"d": {"e": [1, {"f": null, "g": -0.5}]}}}),
        ];
        let tail = json!({"evaluations": 4, "empty": [], "nested": [[1], {"z": null}]});
        for n in 0..=rows.len() {
            let mut s = JsonStream::new(Vec::new()).unwrap();
            s.fields(&head).unwrap();
            s.begin_rows("designs").unwrap();
            for r in &rows[..n] {
                s.row(r).unwrap();
            }
            s.end_rows().unwrap();
            s.fields(&tail).unwrap();
            let got = String::from_utf8(s.finish().unwrap()).unwrap();
            let mut whole = head.clone();
            whole["designs"] = json!(rows[..n]);
            for (k, v) in tail.as_object().unwrap() {
                whole[k] = v.clone();
            }
            let want = serde_json::to_string_pretty(&whole).unwrap() + "\n";
            assert_eq!(got, want, "{n} rows");
        }
    }

    #[test]
    fn an_empty_object_and_raw_fields() {
        let s = JsonStream::new(Vec::new()).unwrap();
        assert_eq!(s.finish().unwrap(), b"{}\n");
        let mut s = JsonStream::new(Vec::new()).unwrap();
        s.field_raw("a", "[\n    1\n  ]").unwrap();
        s.fields(&json!({})).unwrap();
        let text = String::from_utf8(s.finish().unwrap()).unwrap();
        assert_eq!(text, "{\n  \"a\": [\n    1\n  ]\n}\n");
    }

    #[test]
    fn misuse_is_an_error_not_bad_json() {
        let mut s = JsonStream::new(Vec::new()).unwrap();
        assert!(s.row(&1).is_err());
        assert!(s.fields(&json!([1])).is_err());
        s.begin_rows("r").unwrap();
        assert!(s.fields(&json!({"a": 1})).is_err());
    }
}
