//! A result document read as a stream of bytes: its top-level fields' text,
//! and the elements of one list field handed over one at a time, never the
//! whole document in memory.
//!
//! The scanner follows JSON's structure (strings and their escapes, nested
//! objects and lists, scalars) and hands each field's and each row's exact
//! text to `serde_json` to check; it copies row text as it stands, so a
//! merge writes the bytes the shards hold. A merge of a 1.3 GB sweep in
//! four shards took 16 s with it, 55 s with `serde_json`'s reader-based
//! deserializer (`docs/scale.md`).

use std::io::{BufReader, Read};

/// What a scan found: every top-level field but the rows' as (key, text),
/// the rows' field as (key, `None`) in its place, and the number of rows.
pub type Scanned = (Vec<(String, Option<String>)>, usize);

/// Bytes that end a scalar.
const DELIMITER: [bool; 256] = table(b",}] \n\r\t");
/// Bytes that open or close a string, an object or a list.
const STRUCTURAL: [bool; 256] = table(b"\"{}[]");

const fn table(bytes: &[u8]) -> [bool; 256] {
    let mut t = [false; 256];
    let mut i = 0;
    while i < bytes.len() {
        t[bytes[i] as usize] = true;
        i += 1;
    }
    t
}

/// A byte source with one byte of look-ahead and its offset.
struct Bytes<R: Read> {
    r: BufReader<R>,
    buf: Vec<u8>,
    at: usize,
    len: usize,
    offset: u64,
}

impl<R: Read> Bytes<R> {
    fn new(r: R) -> Self {
        Self {
            r: BufReader::with_capacity(1 << 16, r),
            buf: vec![0; 1 << 20],
            at: 0,
            len: 0,
            offset: 0,
        }
    }

    #[inline]
    fn peek(&mut self) -> Result<Option<u8>, String> {
        if self.at == self.len {
            self.len = self
                .r
                .read(&mut self.buf)
                .map_err(|e| format!("cannot read: {e}"))?;
            self.at = 0;
            if self.len == 0 {
                return Ok(None);
            }
        }
        Ok(Some(self.buf[self.at]))
    }

    #[inline]
    fn next(&mut self) -> Result<u8, String> {
        let b = self.peek()?.ok_or_else(|| {
            format!(
                "not a result document: it ends early (at byte {})",
                self.offset
            )
        })?;
        self.at += 1;
        self.offset += 1;
        Ok(b)
    }

    fn skip_ws(&mut self) -> Result<(), String> {
        while let Some(b' ' | b'\n' | b'\r' | b'\t') = self.peek()? {
            self.next()?;
        }
        Ok(())
    }

    fn expect(&mut self, want: u8) -> Result<(), String> {
        match self.next()? {
            b if b == want => Ok(()),
            b => Err(self.unexpected(b, &format!("{:?}", want as char))),
        }
    }

    fn unexpected(&self, b: u8, want: &str) -> String {
        format!(
            "not a result document: {:?} at byte {} where {want} belongs",
            b as char,
            self.offset.saturating_sub(1)
        )
    }

    /// Appends one JSON value's exact text to `out`, a buffer at a time.
    fn value(&mut self, out: &mut Vec<u8>) -> Result<(), String> {
        let mut lexer = Lexer::default();
        loop {
            if self.peek()?.is_none() {
                return Err(format!(
                    "not a result document: it ends early (at byte {})",
                    self.offset
                ));
            }
            let buf = &self.buf[self.at..self.len];
            let (i, done) = lexer.advance(buf, self.offset)?;
            out.extend_from_slice(&buf[..i]);
            self.at += i;
            self.offset += i as u64;
            if done {
                return Ok(());
            }
        }
    }

    /// The rest of a string after its opening quote.
    fn string_rest(&mut self, out: &mut Vec<u8>) -> Result<(), String> {
        loop {
            let b = self.next()?;
            out.push(b);
            match b {
                b'\\' => out.push(self.next()?),
                b'"' => return Ok(()),
                _ => {}
            }
        }
    }
}

/// Checks that `text` is one JSON value.
fn check(text: &[u8], what: &str) -> Result<(), String> {
    serde_json::from_slice::<serde::de::IgnoredAny>(text)
        .map(|_| ())
        .map_err(|e| format!("not a result document: {what}: {e}"))
}

/// Scans a result document whose list field is `rows_key(kind)` (decided
/// once the `"kind"` field has been read): every row goes to `on_row`,
/// checked to be JSON first when `check_rows` (a second pass over a file
/// already checked skips it). Errors are in words, for the caller to prefix
/// with the file.
pub fn scan<R: Read>(
    r: R,
    rows_key: impl Fn(&str) -> Option<&'static str>,
    check_rows: bool,
    on_row: &mut dyn FnMut(&[u8]) -> std::io::Result<()>,
) -> Result<Scanned, String> {
    let mut s = Bytes::new(r);
    let mut fields = Vec::new();
    let mut rows = 0;
    let mut key_of_rows: Option<&'static str> = None;
    s.skip_ws()?;
    s.expect(b'{')?;
    s.skip_ws()?;
    if s.peek()? == Some(b'}') {
        s.next()?;
    } else {
        loop {
            s.skip_ws()?;
            let mut key = Vec::new();
            match s.next()? {
                b'"' => {
                    key.push(b'"');
                    s.string_rest(&mut key)?;
                }
                b => return Err(s.unexpected(b, "a field's name")),
            }
            let key: String = serde_json::from_slice(&key)
                .map_err(|e| format!("not a result document: a field's name: {e}"))?;
            s.skip_ws()?;
            s.expect(b':')?;
            s.skip_ws()?;
            if key_of_rows == Some(key.as_str()) {
                s.expect(b'[')?;
                s.skip_ws()?;
                if s.peek()? == Some(b']') {
                    s.next()?;
                } else {
                    let mut row = Vec::with_capacity(4096);
                    loop {
                        s.skip_ws()?;
                        row.clear();
                        s.value(&mut row)?;
                        if check_rows {
                            check(&row, &format!("row {rows}"))?;
                        }
                        on_row(&row).map_err(|e| format!("cannot write: {e}"))?;
                        rows += 1;
                        s.skip_ws()?;
                        match s.next()? {
                            b',' => {}
                            b']' => break,
                            b => return Err(s.unexpected(b, "',' or ']'")),
                        }
                    }
                }
                fields.push((key, None));
            } else {
                let mut text = Vec::new();
                s.value(&mut text)?;
                check(&text, &format!("\"{key}\""))?;
                let text = String::from_utf8(text)
                    .map_err(|_| format!("not a result document: \"{key}\" is not UTF-8"))?;
                if key == "kind" {
                    let kind: String = serde_json::from_str(&text).unwrap_or_default();
                    key_of_rows = rows_key(&kind);
                }
                fields.push((key, Some(text)));
            }
            s.skip_ws()?;
            match s.next()? {
                b',' => {}
                b'}' => break,
                b => return Err(s.unexpected(b, "',' or '}'")),
            }
        }
    }
    s.skip_ws()?;
    if let Some(b) = s.peek()? {
        return Err(s.unexpected(b, "the end"));
    }
    Ok((fields, rows))
}

/// Where [`Bytes::value`] is inside a value, from one buffer to the next.
#[derive(Default)]
struct Lexer {
    depth: usize,
    in_string: bool,
    escaped: bool,
    scalar: bool,
}

impl Lexer {
    /// Goes through `buf` (which starts at byte `offset` of the document)
    /// until the value ends: the bytes of the value in `buf`, and whether
    /// it ended there.
    fn advance(&mut self, buf: &[u8], offset: u64) -> Result<(usize, bool), String> {
        let mut i = 0;
        while i < buf.len() {
            if self.in_string {
                // Straight to the next quote or backslash.
                if self.escaped {
                    self.escaped = false;
                    i += 1;
                    continue;
                }
                while i < buf.len() && buf[i] != b'"' && buf[i] != b'\\' {
                    i += 1;
                }
                if i == buf.len() {
                    break;
                }
                if buf[i] == b'\\' {
                    self.escaped = true;
                } else {
                    self.in_string = false;
                    if self.depth == 0 {
                        return Ok((i + 1, true));
                    }
                }
                i += 1;
                continue;
            }
            if self.scalar {
                while i < buf.len() && !DELIMITER[usize::from(buf[i])] {
                    i += 1;
                }
                return Ok((i, i < buf.len()));
            }
            if self.depth > 0 {
                // Straight to the next quote or bracket.
                while i < buf.len() && !STRUCTURAL[usize::from(buf[i])] {
                    i += 1;
                }
                if i == buf.len() {
                    break;
                }
            }
            let b = buf[i];
            match b {
                b'"' => self.in_string = true,
                b'{' | b'[' => self.depth += 1,
                b'}' | b']' => {
                    if self.depth == 0 {
                        let at = offset + i as u64;
                        return Err(format!(
                            "not a result document: {:?} at byte {at} where a value belongs",
                            b as char
                        ));
                    }
                    self.depth -= 1;
                    if self.depth == 0 {
                        return Ok((i + 1, true));
                    }
                }
                _ if self.depth == 0 => self.scalar = true,
                _ => {}
            }
            i += 1;
        }
        Ok((i, false))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows_of(doc: &str) -> Result<(Scanned, Vec<String>), String> {
        let mut rows = Vec::new();
        let scanned = scan(
            doc.as_bytes(),
            |k| (k == "sweep").then_some("designs"),
            true,
            &mut |r| {
                rows.push(String::from_utf8(r.to_vec()).unwrap());
                Ok(())
            },
        )?;
        Ok((scanned, rows))
    }

    #[test]
    fn fields_and_rows_as_they_stand() {
        let doc = "{\n  \"kind\": \"sweep\",\n  \"units\": {\"a\": \"W\"},\n  \"designs\": [\n    {\n      \"s\": \"a \\\" ] } , [\",\n      \"x\": [1, -2.5e-3]\n    },\n    []\n  ],\n  \"n\": 12,\n  \"t\": true\n}\n";
        let ((fields, n), rows) = rows_of(doc).unwrap();
        assert_eq!(n, 2);
        assert_eq!(
            rows,
            [
                "{\n      \"s\": \"a \\\" ] } , [\",\n      \"x\": [1, -2.5e-3]\n    }",
                "[]"
            ]
        );
        let keys: Vec<&str> = fields.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, ["kind", "units", "designs", "n", "t"]);
        assert_eq!(fields[1].1.as_deref(), Some("{\"a\": \"W\"}"));
        assert_eq!(fields[2].1, None);
        assert_eq!(fields[3].1.as_deref(), Some("12"));
        let ((_, n), _) = rows_of("{\"kind\": \"sweep\", \"designs\": []}").unwrap();
        assert_eq!(n, 0);
    }

    #[test]
    fn broken_documents_are_errors() {
        for bad in [
            "",
            "[1]",
            "{\"kind\": \"sweep\", \"designs\": [{\"a\": 1}",
            "{\"kind\": \"sweep\", \"designs\": [{\"a\": 1,}]}",
            "{\"kind\": \"sweep\", \"designs\": [{\"a\": nul}]}",
            "{\"kind\": \"sweep\" \"n\": 1}",
            "{\"kind\": \"sweep\", \"n\": 1} x",
            "{\"kind\": \"sweep\", \"n\": tru}",
            "{\"kind\": \"sweep\", \"n\": \"open}",
        ] {
            assert!(rows_of(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn a_value_ends_where_it_ends_whatever_the_buffers() {
        let text = b"{\"s\": \"a \\\" } [\", \"x\": [1, 2]}, 7";
        // The object ends at the first '}' outside a string, before ", 7".
        let object = text.len() - 3;
        for cut in 1..object {
            let mut lexer = Lexer::default();
            let (i, done) = lexer.advance(&text[..cut], 0).unwrap();
            assert_eq!((i, done), (cut, false), "first buffer of {cut}");
            let (j, done) = lexer.advance(&text[cut..], cut as u64).unwrap();
            assert_eq!((cut + j, done), (object, true), "cut at {cut}");
        }
        // A scalar ends at its delimiter, a stray bracket is an error.
        assert_eq!(Lexer::default().advance(b"12.5e3, ", 0).unwrap(), (6, true));
        assert_eq!(Lexer::default().advance(b"12", 0).unwrap(), (2, false));
        assert!(
            Lexer::default()
                .advance(b"]", 4)
                .unwrap_err()
                .contains("at byte 4")
        );
    }
}
