//! The language server's edge conversions: byte offsets to LSP positions and back, and `file:` URIs
//! to paths and back.
//!
//! regusc works in byte offsets; LSP positions are a line and a column in UTF-16 code units (the
//! encoding every client supports). A line ends at `\n`; a `\r` before it belongs to the line, but a
//! column past the line's end stops before it. Every conversion
//! is total: offsets past the end, offsets inside a character, lines past the last and columns past
//! a line's end are clamped, never an error.

use lsp_types::{Position, Range, Uri};
use std::path::{Path, PathBuf};

/// The line starts of one text, for converting offsets and positions.
pub struct LineIndex<'a> {
    text: &'a str,
    starts: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    pub fn new(text: &'a str) -> LineIndex<'a> {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { text, starts }
    }

    /// The position of a byte offset (clamped to the text, and back to a character boundary).
    pub fn position(&self, offset: usize) -> Position {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.starts.partition_point(|&s| s <= offset) - 1;
        let start = self.starts[line];
        let character: usize = self.text[start..offset].chars().map(char::len_utf16).sum();
        Position::new(line as u32, character as u32)
    }

    /// The range of a byte range.
    pub fn range(&self, range: std::ops::Range<usize>) -> Range {
        let start = self.position(range.start);
        let end = self.position(range.end.max(range.start));
        Range::new(start, end)
    }

    /// The byte offset of a position. A line past the last is the end of the text; a column past
    /// the end of its line is the end of the line; a column inside a surrogate pair is the start of
    /// that character.
    pub fn offset(&self, pos: Position) -> usize {
        let Some(&start) = self.starts.get(pos.line as usize) else {
            return self.text.len();
        };
        let end = self
            .starts
            .get(pos.line as usize + 1)
            .map_or(self.text.len(), |&next| next - 1);
        let line = &self.text[start..end];
        let line = line.strip_suffix('\r').unwrap_or(line);
        let mut units = 0usize;
        for (i, c) in line.char_indices() {
            units += c.len_utf16();
            if units > pos.character as usize {
                return start + i;
            }
        }
        start + line.len()
    }

    /// The range of the whole text.
    pub fn full_range(&self) -> Range {
        Range::new(Position::new(0, 0), self.position(self.text.len()))
    }
}

/// The path of a `file:` URI (`None` for other schemes and for URIs that name no local file).
pub fn uri_to_path(uri: &Uri) -> Option<PathBuf> {
    let s = uri.as_str();
    let rest = s
        .strip_prefix("file://")
        .or_else(|| s.strip_prefix("FILE://"))?;
    // `file:///p` or `file://localhost/p`; other hosts are not local.
    let path = match rest.find('/') {
        Some(0) => rest,
        Some(i) if rest[..i].eq_ignore_ascii_case("localhost") => &rest[i..],
        _ => return None,
    };
    let path = path.split(['?', '#']).next().unwrap_or(path);
    let bytes = percent_decode(path)?;
    let decoded = String::from_utf8(bytes).ok()?;
    // `file:///c:/x` is `c:/x` on Windows.
    if cfg!(windows) {
        let b = decoded.as_bytes();
        if b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':' {
            return Some(PathBuf::from(&decoded[1..]));
        }
    }
    Some(PathBuf::from(decoded))
}

fn percent_decode(s: &str) -> Option<Vec<u8>> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Some(out)
}

/// The `file:` URI of an absolute path (`None` for a relative one or one that is not UTF-8).
pub fn path_to_uri(path: &Path) -> Option<Uri> {
    if !path.is_absolute() {
        return None;
    }
    let s = path.to_str()?;
    let s = s.replace('\\', "/");
    let mut out = String::from("file://");
    if !s.starts_with('/') {
        out.push('/');
    }
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~:".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pos(line: u32, character: u32) -> Position {
        Position::new(line, character)
    }

    #[test]
    fn ascii_lines() {
        let text = "ab\ncd\n";
        let ix = LineIndex::new(text);
        assert_eq!(ix.position(0), pos(0, 0));
        assert_eq!(ix.position(2), pos(0, 2));
        assert_eq!(ix.position(3), pos(1, 0));
        assert_eq!(ix.position(6), pos(2, 0));
        assert_eq!(ix.offset(pos(1, 1)), 4);
        assert_eq!(ix.full_range(), Range::new(pos(0, 0), pos(2, 0)));
    }

    #[test]
    fn non_ascii_columns_count_utf16_units() {
        // `é` is 2 bytes and 1 unit; `日` 3 bytes and 1 unit; `😀` 4 bytes and 2 units.
        let text = "// é日😀\nmove();";
        let ix = LineIndex::new(text);
        let e = text.find('é').unwrap_or(0);
        let sun = text.find('日').unwrap_or(0);
        let smile = text.find('😀').unwrap_or(0);
        assert_eq!(ix.position(e), pos(0, 3));
        assert_eq!(ix.position(sun), pos(0, 4));
        assert_eq!(ix.position(smile), pos(0, 5));
        assert_eq!(ix.position(smile + 4), pos(0, 7));
        let mv = text.find("move").unwrap_or(0);
        assert_eq!(ix.position(mv), pos(1, 0));
        // And back.
        assert_eq!(ix.offset(pos(0, 3)), e);
        assert_eq!(ix.offset(pos(0, 4)), sun);
        assert_eq!(ix.offset(pos(0, 5)), smile);
        assert_eq!(ix.offset(pos(0, 7)), smile + 4);
        assert_eq!(ix.offset(pos(1, 4)), mv + 4);
        for off in 0..=text.len() {
            if text.is_char_boundary(off) {
                assert_eq!(ix.offset(ix.position(off)), off, "offset {off}");
            }
        }
    }

    #[test]
    fn out_of_range_is_clamped() {
        let text = "a😀b\r\nxy";
        let ix = LineIndex::new(text);
        // Inside the 4 bytes of the emoji: back to its start.
        assert_eq!(ix.position(2), pos(0, 1));
        // Past the end of the text.
        assert_eq!(ix.position(1000), pos(1, 2));
        // Between the two units of the surrogate pair: the start of the character.
        assert_eq!(ix.offset(pos(0, 2)), 1);
        // Past the end of a line: its end, before `\r\n`.
        assert_eq!(ix.offset(pos(0, 99)), 6);
        // Past the last line: the end of the text.
        assert_eq!(ix.offset(pos(7, 0)), text.len());
        assert_eq!(ix.offset(pos(u32::MAX, u32::MAX)), text.len());
        // A reversed range is empty, at its start.
        let (start, end) = (5, 2);
        assert_eq!(ix.range(start..end), Range::new(pos(0, 3), pos(0, 3)));
        let empty = LineIndex::new("");
        assert_eq!(empty.position(3), pos(0, 0));
        assert_eq!(empty.offset(pos(0, 5)), 0);
    }

    #[test]
    fn file_uris() {
        let uri: Uri = "file:///tmp/a%20b/caf%C3%A9.regus".parse().expect("uri");
        assert_eq!(
            uri_to_path(&uri),
            Some(PathBuf::from("/tmp/a b/café.regus"))
        );
        let local: Uri = "file://localhost/x.regus".parse().expect("uri");
        assert_eq!(uri_to_path(&local), Some(PathBuf::from("/x.regus")));
        for other in [
            "untitled:Untitled-1",
            "file://server/share/x",
            "file:///not-utf8%FF",
        ] {
            let uri: Uri = other.parse().expect("uri");
            assert_eq!(uri_to_path(&uri), None, "{other}");
        }
        if cfg!(unix) {
            let back = path_to_uri(Path::new("/tmp/a b/café.regus")).expect("absolute");
            assert_eq!(back.as_str(), "file:///tmp/a%20b/caf%C3%A9.regus");
            assert_eq!(
                uri_to_path(&back),
                Some(PathBuf::from("/tmp/a b/café.regus"))
            );
        }
        assert!(path_to_uri(Path::new("relative.regus")).is_none());
    }
}
