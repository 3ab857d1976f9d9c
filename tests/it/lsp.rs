//! `regusc lsp` through the built binary: a small JSON-RPC client over the server's stdin and
//! stdout, on the files of `tests/fixtures/lsp/` (a program with errors after text that is not
//! ASCII; a program importing the module beside it, with an annotated skill call).

use serde_json::{json, Value};
use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{self, Receiver};
use std::time::Duration;

struct Client {
    child: Child,
    stdin: Option<ChildStdin>,
    incoming: Receiver<Value>,
    /// Notifications read while waiting for a response.
    queue: VecDeque<Value>,
    next_id: i64,
}

impl Client {
    fn start() -> Client {
        // Where the server writes its copies of embedded modules (for go to definition).
        let cache = std::env::temp_dir().join(format!("regusc-lsp-cache-{}", std::process::id()));
        let mut child = Command::new(env!("CARGO_BIN_EXE_regusc"))
            .arg("lsp")
            .env("XDG_CACHE_HOME", &cache)
            .current_dir(crate::support::root())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("regusc lsp starts");
        let stdout = child.stdout.take().expect("stdout");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            loop {
                let mut length = None;
                loop {
                    let mut line = String::new();
                    if r.read_line(&mut line).unwrap_or(0) == 0 {
                        return;
                    }
                    let line = line.trim_end();
                    if line.is_empty() {
                        break;
                    }
                    if let Some(v) = line.strip_prefix("Content-Length: ") {
                        length = v.parse::<usize>().ok();
                    }
                }
                let mut body = vec![0; length.expect("Content-Length")];
                r.read_exact(&mut body).expect("body");
                if tx
                    .send(serde_json::from_slice(&body).expect("JSON"))
                    .is_err()
                {
                    return;
                }
            }
        });
        Client {
            stdin: child.stdin.take(),
            child,
            incoming: rx,
            queue: VecDeque::new(),
            next_id: 1,
        }
    }

    fn send(&mut self, v: Value) {
        let body = v.to_string();
        let stdin = self.stdin.as_mut().expect("stdin open");
        write!(stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).expect("write");
        stdin.flush().expect("flush");
    }

    fn recv(&mut self) -> Value {
        self.incoming
            .recv_timeout(Duration::from_secs(20))
            .expect("a message from the server within 20 s")
    }

    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        loop {
            let m = self.recv();
            if m["id"] == id && m.get("method").is_none() {
                assert!(m.get("error").is_none(), "{method}: {m}");
                return m["result"].clone();
            }
            self.queue.push_back(m);
        }
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// The next diagnostics published for `uri`.
    fn diagnostics(&mut self, uri: &str) -> Value {
        loop {
            let m = match self.queue.pop_front() {
                Some(m) => m,
                None => self.recv(),
            };
            if m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uri {
                return m["params"].clone();
            }
        }
    }

    fn open(&mut self, uri: &str, text: &str) -> Value {
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": "regus", "version": 1, "text": text}}),
        );
        self.diagnostics(uri)
    }

    fn at(&mut self, method: &str, uri: &str, pos: Value) -> Value {
        self.request(
            method,
            json!({"textDocument": {"uri": uri}, "position": pos}),
        )
    }
}

fn fixture(name: &str) -> (PathBuf, String, String) {
    let path = crate::support::root().join("tests/fixtures/lsp").join(name);
    let text = std::fs::read_to_string(&path).expect("fixture");
    let uri = file_uri(&path);
    (path, text, uri)
}

/// `file:` URI of an absolute path (written here, not taken from the server's code).
fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    for b in path
        .to_str()
        .expect("UTF-8 path")
        .replace('\\', "/")
        .bytes()
    {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    if !uri.starts_with("file:///") {
        uri.insert(7, '/');
    }
    uri
}

/// The LSP position (UTF-16 columns) of a byte offset, counted independently of the server.
fn position(text: &str, offset: usize) -> Value {
    let before = &text[..offset];
    let line = before.matches('\n').count();
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let character = before[line_start..].encode_utf16().count();
    json!({"line": line, "character": character})
}

/// The byte offset of an LSP position.
fn offset(text: &str, pos: &Value) -> usize {
    let line = pos["line"].as_u64().expect("line") as usize;
    let character = pos["character"].as_u64().expect("character") as usize;
    let start: usize = text.split_inclusive('\n').take(line).map(str::len).sum();
    let mut units = 0;
    for (i, c) in text[start..].char_indices() {
        if units >= character {
            return start + i;
        }
        units += c.len_utf16();
    }
    text.len()
}

/// The position of the `nth` occurrence of `needle`, plus `delta` bytes.
fn pos_of(text: &str, needle: &str, nth: usize, delta: usize) -> Value {
    let (i, _) = text.match_indices(needle).nth(nth).expect("needle");
    position(text, i + delta)
}

fn apply(text: &str, edits: &Value) -> String {
    let mut edits: Vec<(usize, usize, String)> = edits
        .as_array()
        .expect("edits")
        .iter()
        .map(|e| {
            (
                offset(text, &e["range"]["start"]),
                offset(text, &e["range"]["end"]),
                e["newText"].as_str().expect("newText").to_string(),
            )
        })
        .collect();
    edits.sort_by_key(|e| std::cmp::Reverse(e.0));
    let mut out = text.to_string();
    for (start, end, new) in edits {
        out.replace_range(start..end, &new);
    }
    out
}

fn markdown(hover: &Value) -> String {
    assert_eq!(hover["contents"]["kind"], "markdown", "{hover}");
    hover["contents"]["value"]
        .as_str()
        .expect("value")
        .to_string()
}

fn initialize() -> Client {
    let mut c = Client::start();
    let caps = c.request(
        "initialize",
        json!({"processId": null, "rootUri": null, "capabilities": {}}),
    );
    let caps = &caps["capabilities"];
    assert_eq!(caps["positionEncoding"], "utf-16");
    assert_eq!(caps["textDocumentSync"]["change"], 1, "full sync");
    assert_eq!(caps["textDocumentSync"]["openClose"], true);
    for cap in [
        "hoverProvider",
        "definitionProvider",
        "documentSymbolProvider",
        "documentFormattingProvider",
    ] {
        assert_eq!(caps[cap], true, "{cap}");
    }
    assert!(caps["completionProvider"].is_object());
    c.notify("initialized", json!({}));
    c
}

fn shutdown(mut c: Client) {
    assert_eq!(c.request("shutdown", Value::Null), Value::Null);
    c.notify("exit", Value::Null);
    drop(c.stdin.take());
    let status = c.child.wait().expect("server exits");
    assert_eq!(status.code(), Some(0));
}

#[test]
fn diagnostics_are_those_of_check_in_utf16_and_clear_when_fixed() {
    let (_, text, uri) = fixture("errors.regus");
    let cli = Command::new(env!("CARGO_BIN_EXE_regusc"))
        .args([
            "check",
            "--format",
            "json",
            "tests/fixtures/lsp/errors.regus",
        ])
        .current_dir(crate::support::root())
        .output()
        .expect("check runs");
    let cli: Value = serde_json::from_slice(&cli.stdout).expect("JSON");
    let expected = cli["diagnostics"].as_array().expect("diagnostics");
    assert_eq!(expected.len(), 4);

    let mut c = initialize();
    let published = c.open(&uri, &text);
    assert_eq!(published["version"], 1);
    let got = published["diagnostics"].as_array().expect("diagnostics");
    assert_eq!(got.len(), expected.len(), "{published}");
    for (g, e) in got.iter().zip(expected) {
        assert_eq!(g["code"], e["code"]);
        assert_eq!(g["source"], "regusc");
        let severity = if e["severity"] == "error" { 1 } else { 2 };
        assert_eq!(g["severity"], severity);
        let mut message = e["message"].as_str().expect("message").to_string();
        for n in e["notes"].as_array().into_iter().flatten() {
            message = format!("{message}\n{}", n.as_str().expect("note"));
        }
        if let Some(h) = e["hint"].as_str() {
            message = format!("{message}\nhint: {h}");
        }
        assert_eq!(g["message"], message);
        let start = e["start"]["offset"].as_u64().expect("offset") as usize;
        let end = e["end"]["offset"].as_u64().expect("offset") as usize;
        assert_eq!(g["range"]["start"], position(&text, start), "{g}");
        assert_eq!(g["range"]["end"], position(&text, end), "{g}");
        // The label of `regusc check` is the related information at the same place.
        let rel = &g["relatedInformation"][0];
        assert_eq!(rel["message"], e["label"]);
        assert_eq!(rel["location"]["uri"], uri.as_str());
        assert_eq!(rel["location"]["range"], g["range"]);
    }
    // `/* 😀😀 */ turnleft();`: after four spaces, `/* `, two characters of two UTF-16 units each
    // and ` */ `, `turnleft` starts at UTF-16 column 15 (byte column 19, character column 13).
    assert_eq!(
        got[2]["range"],
        json!({"start": {"line": 8, "character": 15}, "end": {"line": 8, "character": 23}})
    );
    assert_eq!(
        got[0]["range"]["start"],
        json!({"line": 4, "character": 40})
    );

    // Fixing the file clears them.
    let fixed = text
        .replace("return; move();", "move();")
        .replace("prsent", "present")
        .replace("turnleft", "turnLeft")
        .replace("markr", "marker");
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": 2}, "contentChanges": [{"text": fixed}]}),
    );
    let published = c.diagnostics(&uri);
    assert_eq!(published["version"], 2);
    assert_eq!(published["diagnostics"], json!([]));
    // Breaking it again brings one back, at the new place.
    let broken = fixed.replace("turnLeft", "turnleft");
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": 3}, "contentChanges": [{"text": broken}]}),
    );
    let published = c.diagnostics(&uri);
    assert_eq!(published["diagnostics"][0]["code"], "E0101");
    assert_eq!(
        published["diagnostics"][0]["range"]["start"],
        pos_of(&broken, "turnleft", 0, 0)
    );
    c.notify(
        "textDocument/didClose",
        json!({"textDocument": {"uri": uri}}),
    );
    assert_eq!(c.diagnostics(&uri)["diagnostics"], json!([]));
    shutdown(c);
}

#[test]
fn formatting_is_regusc_fmt() {
    let (_, text, uri) = fixture("errors.regus");
    let mut fmt = Command::new(env!("CARGO_BIN_EXE_regusc"))
        .args(["fmt", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("fmt runs");
    fmt.stdin
        .take()
        .expect("stdin")
        .write_all(text.as_bytes())
        .expect("write");
    let out = fmt.wait_with_output().expect("fmt output");
    let formatted = String::from_utf8(out.stdout).expect("UTF-8");
    assert_ne!(formatted, text, "the fixture is not formatted");

    let mut c = initialize();
    c.open(&uri, &text);
    let options = json!({"tabSize": 4, "insertSpaces": true});
    let edits = c.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri}, "options": options}),
    );
    assert_eq!(apply(&text, &edits), formatted);
    // A formatted document needs no edit; one with a syntax error gets none.
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": 2}, "contentChanges": [{"text": formatted}]}),
    );
    let edits = c.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri}, "options": options}),
    );
    assert_eq!(edits, json!([]));
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": 3}, "contentChanges": [{"text": "while ( {"}]}),
    );
    let edits = c.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri}, "options": options}),
    );
    assert_eq!(edits, Value::Null);
    shutdown(c);
}

#[test]
fn hover_definition_symbols_and_completion() {
    let (_, text, uri) = fixture("main.regus");
    let (helpers_path, helpers, helpers_uri) = fixture("helpers.regus");
    let mut c = initialize();
    // The import of the module beside the file resolves, as with `regusc check`.
    assert_eq!(c.open(&uri, &text)["diagnostics"], json!([]));

    // Hover on a skill: its signature and its comment in `stdlib/karel.regus`.
    let h = c.at("textDocument/hover", &uri, pos_of(&text, "pickUp", 0, 2));
    let md = markdown(&h);
    assert!(
        md.starts_with("```regus\nskill pickUp(o: marker)\n```"),
        "{md}"
    );
    assert!(md.contains("Remove one marker"), "{md}");
    assert!(!md.contains("@pre"), "{md}");
    assert_eq!(h["range"]["start"], pos_of(&text, "pickUp", 0, 0));
    assert_eq!(h["range"]["end"], pos_of(&text, "pickUp", 0, 6));
    // Hover on an annotated call: its @pre and @post too.
    let md = markdown(&c.at("textDocument/hover", &uri, pos_of(&text, "move", 0, 1)));
    assert!(md.starts_with("```regus\nskill move()\n```"), "{md}");
    assert!(
        md.contains("@pre(frontIsClear() and not present(marker))\n@post(true)"),
        "{md}"
    );
    // A predicate in a condition, a procedure of the other module, a parameter.
    let md = markdown(&c.at("textDocument/hover", &uri, pos_of(&text, "present", 0, 0)));
    assert!(
        md.starts_with("```regus\npred present(o: marker)\n```"),
        "{md}"
    );
    let md = markdown(&c.at(
        "textDocument/hover",
        &uri,
        pos_of(&text, "turn_around", 0, 3),
    ));
    assert!(md.starts_with("```regus\ndef turn_around()\n```"), "{md}");
    assert!(md.contains("Face the other way."), "{md}");
    let md = markdown(&c.at("textDocument/hover", &uri, pos_of(&text, "marker);", 0, 0)));
    assert!(
        md.starts_with("```regus\nobject marker: marker\n```"),
        "{md}"
    );
    let md = markdown(&c.at("textDocument/hover", &uri, pos_of(&text, "(o)", 0, 1)));
    assert!(md.starts_with("```regus\no: marker\n```"), "{md}");
    // Nothing to say about a keyword or past the end.
    assert_eq!(
        c.at("textDocument/hover", &uri, pos_of(&text, "while", 0, 1)),
        Value::Null
    );
    assert_eq!(
        c.at(
            "textDocument/hover",
            &uri,
            json!({"line": 999, "character": 0})
        ),
        Value::Null
    );

    // Definitions: a procedure of this file, one of the imported module, the module itself.
    let d = c.at(
        "textDocument/definition",
        &uri,
        pos_of(&text, "clean(marker)", 0, 2),
    );
    assert_eq!(d["uri"], uri.as_str());
    assert_eq!(d["range"]["start"], pos_of(&text, "clean", 0, 0));
    let d = c.at(
        "textDocument/definition",
        &uri,
        pos_of(&text, "turn_around", 0, 0),
    );
    assert_eq!(d["uri"], helpers_uri.as_str());
    assert_eq!(d["range"]["start"], pos_of(&helpers, "turn_around", 0, 0));
    assert_eq!(d["range"]["end"], pos_of(&helpers, "turn_around", 0, 11));
    let d = c.at(
        "textDocument/definition",
        &uri,
        pos_of(&text, "helpers", 0, 4),
    );
    assert_eq!(d["uri"], helpers_uri.as_str());
    assert_eq!(d["range"]["start"], json!({"line": 0, "character": 0}));
    assert!(helpers_path.is_file());
    // The domain's module is embedded; its definition is a copy an editor can open.
    let d = c.at(
        "textDocument/definition",
        &uri,
        pos_of(&text, "frontIsClear", 0, 0),
    );
    let karel = d["uri"].as_str().expect("uri");
    let cache = std::env::temp_dir().join(format!("regusc-lsp-cache-{}", std::process::id()));
    let copy = cache.join(format!(
        "regusc/{}/stdlib/karel.regus",
        env!("CARGO_PKG_VERSION")
    ));
    assert_eq!(karel, file_uri(&copy), "{d}");
    let embedded = std::fs::read_to_string(crate::support::root().join("stdlib/karel.regus"));
    assert_eq!(std::fs::read_to_string(&copy).ok(), embedded.ok());
    assert_eq!(d["range"]["start"]["line"], 8);

    // The outline.
    let symbols = c.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": uri}}),
    );
    let names: Vec<(&str, i64)> = symbols
        .as_array()
        .expect("symbols")
        .iter()
        .map(|s| {
            (
                s["name"].as_str().unwrap_or(""),
                s["kind"].as_i64().unwrap_or(0),
            )
        })
        .collect();
    assert_eq!(names, vec![("karel", 2), ("helpers", 2), ("clean", 12)]);
    assert_eq!(symbols[2]["detail"], "def clean(o: marker)");
    assert_eq!(symbols[2]["children"][0]["name"], "o");
    assert_eq!(
        symbols[2]["selectionRange"]["start"],
        pos_of(&text, "clean", 0, 0)
    );
    assert_eq!(
        symbols[2]["range"]["end"],
        pos_of(&text, "}\n\nwhile", 0, 1)
    );

    // Completion: the domain's predicates, skills and objects, and the procedures; a parameter
    // only inside its procedure.
    let labels = |items: &Value| -> Vec<String> {
        items
            .as_array()
            .expect("items")
            .iter()
            .map(|i| i["label"].as_str().unwrap_or("").to_string())
            .collect()
    };
    let items = c.at(
        "textDocument/completion",
        &uri,
        pos_of(&text, "pickUp", 0, 0),
    );
    let inside = labels(&items);
    for want in [
        "frontIsClear",
        "leftIsClear",
        "rightIsClear",
        "present",
        "move",
        "turnLeft",
        "turnRight",
        "pickUp",
        "put",
        "marker",
        "clean",
        "turn_around",
        "o",
        "while",
    ] {
        assert!(inside.iter().any(|l| l == want), "{want} in {inside:?}");
    }
    let put = items
        .as_array()
        .and_then(|a| a.iter().find(|i| i["label"] == "put"))
        .expect("put");
    assert_eq!(put["detail"], "skill put(o: marker)");
    assert_eq!(put["kind"], 3, "a function");
    let outside = labels(&c.at(
        "textDocument/completion",
        &uri,
        pos_of(&text, "clean(marker)", 0, 0),
    ));
    assert!(outside.iter().any(|l| l == "move"));
    assert!(!outside.iter().any(|l| l == "o"), "{outside:?}");
    shutdown(c);
    let _ = std::fs::remove_dir_all(cache);
}

#[test]
fn a_problem_in_an_imported_module_is_shown_at_its_import() {
    let dir = std::env::temp_dir().join(format!("regusc-lsp-import-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch");
    let lib = "import karel;\n\ndef twice() {\n    turnleft();\n}\n";
    std::fs::write(dir.join("lib.regus"), lib).expect("write");
    let main = "// ✓ 😀\nimport karel;\nimport lib;\ntwice();\n";
    let main_path = dir.join("main.regus");
    let uri = file_uri(&main_path);
    let mut c = initialize();
    let published = c.open(&uri, main);
    let d = &published["diagnostics"][0];
    assert_eq!(published["diagnostics"].as_array().map(Vec::len), Some(1));
    assert_eq!(d["code"], "E0101");
    assert_eq!(d["range"]["start"], pos_of(main, "import lib", 0, 0));
    assert_eq!(d["range"]["end"], pos_of(main, "import lib;", 0, 11));
    let rel = &d["relatedInformation"][0];
    assert_eq!(rel["location"]["uri"], file_uri(&dir.join("lib.regus")));
    assert_eq!(
        rel["location"]["range"]["start"],
        pos_of(lib, "turnleft", 0, 0)
    );
    shutdown(c);
    let _ = std::fs::remove_dir_all(&dir);
}
