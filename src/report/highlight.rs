//! ReGuS source as highlighted HTML: keywords, the domain's skills, predicates and objects,
//! procedures, comments and holes each get a class; runs of `@pre`/`@post` lines become one
//! foldable group.

use super::escape;
use crate::domain::DomainInfo;

const KEYWORDS: &[&str] = &[
    "while", "if", "else", "def", "import", "return", "skip", "not", "and", "or", "true", "false",
    "type", "object", "pred", "skill",
];

/// The class of a word: a keyword, or one of the domain's names, or none.
fn word_class(word: &str, call: bool, info: &DomainInfo) -> Option<&'static str> {
    if KEYWORDS.contains(&word) {
        Some("kw")
    } else if info.skills.contains(&word) {
        Some("sk")
    } else if info.predicates.contains(&word) {
        Some("pr")
    } else if info.objects.contains(&word) {
        Some("ob")
    } else if call {
        Some("pc")
    } else {
        None
    }
}

/// One line of code (no newline) as HTML.
fn line_html(line: &str, info: &DomainInfo, out: &mut String) {
    let chars: Vec<(usize, char)> = line.char_indices().collect();
    let mut i = 0;
    while i < chars.len() {
        let (at, c) = chars[i];
        if line[at..].starts_with("//") {
            out.push_str("<span class=\"cm\">");
            out.push_str(&escape(&line[at..]));
            out.push_str("</span>");
            return;
        }
        if line[at..].starts_with("??") {
            out.push_str("<span class=\"hole\">??</span>");
            i += 2;
            continue;
        }
        if c == '@' || c.is_ascii_alphabetic() || c == '_' {
            i += 1;
            while i < chars.len() && (chars[i].1.is_ascii_alphanumeric() || chars[i].1 == '_') {
                i += 1;
            }
            let end = chars.get(i).map_or(line.len(), |(b, _)| *b);
            let word = &line[at..end];
            let call = line[end..].trim_start().starts_with('(');
            let class = if c == '@' {
                Some("an")
            } else {
                word_class(word, call, info)
            };
            match class {
                Some(k) => {
                    out.push_str("<span class=\"");
                    out.push_str(k);
                    out.push_str("\">");
                    out.push_str(&escape(word));
                    out.push_str("</span>");
                }
                None => out.push_str(&escape(word)),
            }
            continue;
        }
        if c.is_ascii_digit() {
            let start = at;
            while i < chars.len() && (chars[i].1.is_ascii_digit() || chars[i].1 == '.') {
                i += 1;
            }
            let end = chars.get(i).map_or(line.len(), |(b, _)| *b);
            out.push_str("<span class=\"nu\">");
            out.push_str(&line[start..end]);
            out.push_str("</span>");
            continue;
        }
        let mut buf = [0u8; 4];
        out.push_str(&escape(c.encode_utf8(&mut buf)));
        i += 1;
    }
}

fn is_annotation(line: &str) -> bool {
    let t = line.trim_start();
    t.starts_with("@pre") || t.starts_with("@post")
}

/// The whole program as the inside of a `<pre>`: one `<span class="ln">` per line, annotation
/// lines grouped in `<span class="ann">` (the page's script folds them).
pub fn program_html(source: &str, info: &DomainInfo) -> String {
    let mut out = String::with_capacity(source.len() * 3);
    let lines: Vec<&str> = source.lines().collect();
    let mut n = 0;
    let mut i = 0;
    while i < lines.len() {
        if is_annotation(lines[i]) {
            let start = i;
            while i < lines.len() && is_annotation(lines[i]) {
                i += 1;
            }
            let indent: String = lines[start]
                .chars()
                .take_while(|c| c.is_whitespace())
                .collect();
            out.push_str(&format!(
                "<span class=\"ann\"><span class=\"stub\" title=\"show the annotations\">{indent}⋯ {} annotation{}\n</span>",
                i - start,
                if i - start == 1 { "" } else { "s" }
            ));
            for line in &lines[start..i] {
                n += 1;
                out.push_str(&format!("<span class=\"ln\" data-n=\"{n}\">"));
                line_html(line, info, &mut out);
                out.push_str("\n</span>");
            }
            out.push_str("</span>");
        } else {
            n += 1;
            out.push_str(&format!("<span class=\"ln\" data-n=\"{n}\">"));
            line_html(lines[i], info, &mut out);
            out.push_str("\n</span>");
            i += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_follow_the_domain() {
        let html = program_html(
            "// c <x>\nwhile (not present(marker)) {\n    @pre(frontIsClear())\n    @post(true)\n    move(); ??\n}\n",
            &crate::karel::KAREL,
        );
        assert!(
            html.contains("<span class=\"cm\">// c &lt;x&gt;</span>"),
            "{html}"
        );
        assert!(html.contains("<span class=\"kw\">while</span>"));
        assert!(
            html.contains("<span class=\"pr\">present</span>(<span class=\"ob\">marker</span>)")
        );
        assert!(html.contains("<span class=\"sk\">move</span>"));
        assert!(html.contains("<span class=\"hole\">??</span>"));
        // The two annotation lines are one group, folded to a stub that counts them.
        assert_eq!(html.matches("<span class=\"ann\">").count(), 1);
        assert!(html.contains("⋯ 2 annotations"));
        assert!(html.contains("<span class=\"an\">@pre</span>"));
        assert_eq!(html.matches("class=\"ln\"").count(), 6);
    }
}
