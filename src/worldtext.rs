//! The lexical layer that every domain's world-file format shares: lines without `//` comments,
//! and whitespace-separated words with their byte offsets (for diagnostics' spans).

/// A whitespace-separated word and its byte offset in the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Word<'a> {
    pub at: usize,
    pub text: &'a str,
}

impl Word<'_> {
    /// The word as a whole number (`7`, not `+7`, `7.0` or `-1`).
    pub fn whole(self) -> Option<u64> {
        self.text.parse::<u64>().ok()
    }

    /// The word as a finite decimal number (`0.5`, `-3`, `1e-3`; not `inf` or `NaN`).
    pub fn decimal(self) -> Option<f64> {
        self.text.parse::<f64>().ok().filter(|x| x.is_finite())
    }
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
    fn numbers_are_whole_or_finite_decimals() {
        let w = |text| Word { at: 0, text };
        assert_eq!(w("7").whole(), Some(7));
        for bad in ["-1", "7.0", "x", ""] {
            assert_eq!(w(bad).whole(), None, "{bad}");
        }
        assert_eq!(w("-3").decimal(), Some(-3.0));
        assert_eq!(w("1e-3").decimal(), Some(0.001));
        for bad in ["inf", "NaN", "-infinity", "1,5", ""] {
            assert_eq!(w(bad).decimal(), None, "{bad}");
        }
    }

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
