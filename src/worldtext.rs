//! The lexical layer that every domain's world-file format shares: lines without `//` comments,
//! and whitespace-separated words with their byte offsets (for diagnostics' spans).

/// A whitespace-separated word and its byte offset in the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Word<'a> {
    pub at: usize,
    pub text: &'a str,
}

/// The lines of `text` as (offset of the line, content without comment and line end).
pub fn lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut offset = 0usize;
    text.split_inclusive('\n').map(move |raw| {
        let at = offset;
        offset += raw.len();
        let no_comment = match raw.find("//") {
            Some(p) => raw.get(..p).unwrap_or(raw),
            None => raw,
        };
        (at, no_comment.trim_end())
    })
}

/// The words of `line`, which starts at byte offset `at` of the file.
pub fn words(at: usize, line: &str) -> Vec<Word<'_>> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, ch) in line.char_indices() {
        if ch.is_whitespace() {
            if let Some(s) = start.take() {
                out.push(Word {
                    at: at + s,
                    text: line.get(s..i).unwrap_or(""),
                });
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(s) = start {
        out.push(Word {
            at: at + s,
            text: line.get(s..).unwrap_or(""),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_lose_comments_and_words_keep_offsets() {
        let text = "grid 3 4 // size\n\n  hero 1\té\n";
        let l: Vec<(usize, &str)> = lines(text).collect();
        assert_eq!(l, vec![(0, "grid 3 4"), (17, ""), (18, "  hero 1\té")]);
        let w = words(18, l[2].1);
        assert_eq!(
            w,
            vec![
                Word {
                    at: 20,
                    text: "hero"
                },
                Word { at: 25, text: "1" },
                Word { at: 27, text: "é" }
            ]
        );
    }
}
