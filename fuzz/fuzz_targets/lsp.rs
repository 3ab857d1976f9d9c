//! The language server's message loop on an arbitrary session: framed messages (documents opened,
//! changed whole or by ranges, closed, saved; hover, definition, symbols, completion, formatting at
//! arbitrary positions; unknown methods, bad parameters, raw bytes) between `initialize` and
//! `shutdown`/`exit`. The server must answer every request and end with exit code 0.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use serde_json::{json, Value};

#[derive(Arbitrary, Debug)]
enum Msg {
    Open {
        doc: u8,
        text: String,
    },
    Change {
        doc: u8,
        version: i32,
        text: String,
    },
    Edit {
        doc: u8,
        start: (u32, u32),
        end: (u32, u32),
        text: String,
    },
    Close {
        doc: u8,
    },
    Save {
        doc: u8,
    },
    Hover {
        doc: u8,
        at: (u32, u32),
    },
    Definition {
        doc: u8,
        at: (u32, u32),
    },
    Symbols {
        doc: u8,
    },
    Completion {
        doc: u8,
        at: (u32, u32),
    },
    Formatting {
        doc: u8,
    },
    Unknown {
        method: String,
    },
    BadParams {
        method: u8,
        params: String,
    },
    Raw(Vec<u8>),
}

#[derive(Arbitrary, Debug)]
struct Script {
    /// `import` lines (and so the domain) each document starts from.
    domain: u8,
    msgs: Vec<Msg>,
}

fn uri(doc: u8) -> String {
    format!("file:///nonexistent-regusc-fuzz/doc{}.regus", doc % 3)
}

fn pos(at: (u32, u32)) -> Value {
    json!({"line": at.0 % 64, "character": at.1 % 256})
}

fn frame(out: &mut Vec<u8>, v: Value) {
    let body = v.to_string();
    out.extend(format!("Content-Length: {}\r\n\r\n{body}", body.len()).bytes());
}

const METHODS: [&str; 7] = [
    "textDocument/hover",
    "textDocument/definition",
    "textDocument/documentSymbol",
    "textDocument/completion",
    "textDocument/formatting",
    "textDocument/didOpen",
    "textDocument/didChange",
];

fuzz_target!(|s: Script| {
    let mut input = Vec::new();
    let mut requests = Vec::new();
    frame(
        &mut input,
        json!({"jsonrpc": "2.0", "id": 0, "method": "initialize", "params": {"capabilities": {}}}),
    );
    frame(
        &mut input,
        json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}),
    );
    let prefix = format!("import {};\n", regusc_fuzz::domain(s.domain).name);
    let mut id = 1;
    for m in s.msgs.iter().take(64) {
        let doc = |d: &u8| json!({"uri": uri(*d)});
        let (method, params, is_request) = match m {
            Msg::Open { doc, text } => (
                "textDocument/didOpen",
                json!({"textDocument": {"uri": uri(*doc), "languageId": "regus", "version": 1,
                    "text": format!("{prefix}{text}")}}),
                false,
            ),
            Msg::Change { doc, version, text } => (
                "textDocument/didChange",
                json!({"textDocument": {"uri": uri(*doc), "version": version},
                    "contentChanges": [{"text": text}]}),
                false,
            ),
            Msg::Edit {
                doc,
                start,
                end,
                text,
            } => (
                "textDocument/didChange",
                json!({"textDocument": {"uri": uri(*doc), "version": 2},
                    "contentChanges": [{"range": {"start": pos(*start), "end": pos(*end)}, "text": text}]}),
                false,
            ),
            Msg::Close { doc: d } => (
                "textDocument/didClose",
                json!({"textDocument": doc(d)}),
                false,
            ),
            Msg::Save { doc: d } => (
                "textDocument/didSave",
                json!({"textDocument": doc(d)}),
                false,
            ),
            Msg::Hover { doc: d, at } => (
                "textDocument/hover",
                json!({"textDocument": doc(d), "position": pos(*at)}),
                true,
            ),
            Msg::Definition { doc: d, at } => (
                "textDocument/definition",
                json!({"textDocument": doc(d), "position": pos(*at)}),
                true,
            ),
            Msg::Symbols { doc: d } => (
                "textDocument/documentSymbol",
                json!({"textDocument": doc(d)}),
                true,
            ),
            Msg::Completion { doc: d, at } => (
                "textDocument/completion",
                json!({"textDocument": doc(d), "position": pos(*at)}),
                true,
            ),
            Msg::Formatting { doc: d } => (
                "textDocument/formatting",
                json!({"textDocument": doc(d), "options": {"tabSize": 4, "insertSpaces": true}}),
                true,
            ),
            Msg::Unknown { method } => {
                if method == "exit" || method == "shutdown" {
                    continue;
                }
                requests.push(id);
                frame(
                    &mut input,
                    json!({"jsonrpc": "2.0", "id": id, "method": method}),
                );
                id += 1;
                continue;
            }
            Msg::BadParams { method, params } => {
                let method = METHODS[*method as usize % METHODS.len()];
                let params =
                    serde_json::from_str::<Value>(params).unwrap_or(Value::String(params.clone()));
                requests.push(id);
                frame(
                    &mut input,
                    json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}),
                );
                id += 1;
                continue;
            }
            Msg::Raw(bytes) => {
                // A body that is not JSON (JSON could be an early `exit`), framed so that the
                // next message is still read.
                if serde_json::from_slice::<Value>(bytes).is_ok() {
                    continue;
                }
                input.extend(format!("Content-Length: {}\r\n\r\n", bytes.len()).bytes());
                input.extend(bytes);
                continue;
            }
        };
        if is_request {
            requests.push(id);
            frame(
                &mut input,
                json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}),
            );
            id += 1;
        } else {
            frame(
                &mut input,
                json!({"jsonrpc": "2.0", "method": method, "params": params}),
            );
        }
    }
    frame(
        &mut input,
        json!({"jsonrpc": "2.0", "id": 100_000, "method": "shutdown"}),
    );
    frame(&mut input, json!({"jsonrpc": "2.0", "method": "exit"}));
    let mut out = Vec::new();
    let code = regusc::lsp::serve(std::io::Cursor::new(&input), &mut out);
    assert_eq!(
        code, 0,
        "the server did not end with 0 after shutdown and exit"
    );
    // Every request is answered.
    let text = String::from_utf8_lossy(&out);
    for id in requests.iter().chain([&100_000]) {
        assert!(
            text.contains(&format!("\"id\":{id},")) || text.contains(&format!("\"id\":{id}}}")),
            "request {id} got no answer"
        );
    }
});
