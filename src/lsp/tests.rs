//! The server loop in process, on byte strings: framing, malformed input, the order of the
//! lifecycle. (The features, through the binary, are tested in `tests/it/lsp.rs`.)

use super::serve;
use serde_json::{json, Value};

fn frame(v: &Value) -> Vec<u8> {
    let body = v.to_string();
    format!("Content-Length: {}\r\n\r\n{body}", body.len()).into_bytes()
}

/// Run the server on the input and split its output into messages.
fn run(input: &[u8]) -> (i32, Vec<Value>) {
    let mut out = Vec::new();
    let code = serve(std::io::Cursor::new(input), &mut out);
    let mut msgs = Vec::new();
    let mut rest = out.as_slice();
    while !rest.is_empty() {
        let text = String::from_utf8_lossy(rest);
        let head_end = text.find("\r\n\r\n").expect("header");
        let len: usize = text[..head_end]
            .trim_start_matches("Content-Length: ")
            .parse()
            .expect("length");
        let body = &rest[head_end + 4..head_end + 4 + len];
        msgs.push(serde_json::from_slice(body).expect("JSON"));
        rest = &rest[head_end + 4 + len..];
    }
    (code, msgs)
}

fn init() -> Vec<u8> {
    frame(
        &json!({"jsonrpc": "2.0", "id": 0, "method": "initialize", "params": {"capabilities": {}}}),
    )
}

fn end() -> Vec<u8> {
    let mut v = frame(&json!({"jsonrpc": "2.0", "id": 99, "method": "shutdown"}));
    v.extend(frame(&json!({"jsonrpc": "2.0", "method": "exit"})));
    v
}

fn response(msgs: &[Value], id: i64) -> &Value {
    msgs.iter()
        .find(|m| m["id"] == id && m.get("method").is_none())
        .unwrap_or_else(|| panic!("no response {id} in {msgs:?}"))
}

#[test]
fn lifecycle_and_exit_codes() {
    // exit after shutdown: 0; exit without shutdown, or the input ending: 1.
    let mut input = init();
    input.extend(end());
    let (code, msgs) = run(&input);
    assert_eq!(code, 0);
    assert!(response(&msgs, 0)["result"]["capabilities"]["hoverProvider"] == true);
    assert_eq!(response(&msgs, 99)["result"], Value::Null);
    let mut input = init();
    input.extend(frame(&json!({"jsonrpc": "2.0", "method": "exit"})));
    assert_eq!(run(&input).0, 1);
    assert_eq!(run(&init()).0, 1);
    assert_eq!(run(b"").0, 1);
}

#[test]
fn requests_out_of_order_are_errors() {
    let hover = |id: i64| {
        frame(
            &json!({"jsonrpc": "2.0", "id": id, "method": "textDocument/hover", "params": {
            "textDocument": {"uri": "file:///x.regus"}, "position": {"line": 0, "character": 0}}}),
        )
    };
    let mut input = hover(1);
    input.extend(init());
    input.extend(init_with_id(2));
    input.extend(hover(3));
    input.extend(frame(
        &json!({"jsonrpc": "2.0", "id": 4, "method": "shutdown"}),
    ));
    input.extend(hover(5));
    input.extend(frame(&json!({"jsonrpc": "2.0", "method": "exit"})));
    let (code, msgs) = run(&input);
    assert_eq!(code, 0);
    assert_eq!(response(&msgs, 1)["error"]["code"], -32002);
    assert_eq!(response(&msgs, 2)["error"]["code"], -32600);
    // An unknown document: an empty result, not an error.
    assert_eq!(response(&msgs, 3)["result"], Value::Null);
    assert!(response(&msgs, 3).get("error").is_none());
    assert_eq!(response(&msgs, 5)["error"]["code"], -32600);
}

fn init_with_id(id: i64) -> Vec<u8> {
    frame(&json!({"jsonrpc": "2.0", "id": id, "method": "initialize", "params": {}}))
}

#[test]
fn malformed_input_is_answered_and_survived() {
    let mut input = init();
    // Not JSON.
    input.extend(b"Content-Length: 5\r\n\r\n{bad}");
    // JSON, but no message.
    input.extend(frame(&json!({"jsonrpc": "2.0", "id": 7})));
    // A request whose parameters are wrong, and one with an invalid URI.
    input.extend(frame(
        &json!({"jsonrpc": "2.0", "id": 8, "method": "textDocument/hover", "params": "no"}),
    ));
    input.extend(frame(&json!({"jsonrpc": "2.0", "id": 9, "method": "textDocument/definition",
        "params": {"textDocument": {"uri": "not a uri at all"}, "position": {"line": 0, "character": 0}}})));
    // An unknown method.
    input.extend(frame(
        &json!({"jsonrpc": "2.0", "id": 10, "method": "textDocument/rename", "params": {}}),
    ));
    // Framing without a length, a bad length, a body that is not UTF-8, a huge length.
    input.extend(b"X-Nothing: 1\r\n\r\n");
    input.extend(b"Content-Length: many\r\n\r\n");
    input.extend(b"Content-Length: 2\r\n\r\n\xff\xfe");
    // Notifications with bad parameters are ignored.
    input.extend(frame(
        &json!({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": [1, 2]}),
    ));
    input.extend(frame(&json!({"jsonrpc": "2.0", "method": "textDocument/didChange",
        "params": {"textDocument": {"uri": "file:///nowhere.regus", "version": 2}, "contentChanges": []}})));
    // A request still works after all that.
    input.extend(frame(
        &json!({"jsonrpc": "2.0", "id": 11, "method": "textDocument/documentSymbol",
        "params": {"textDocument": {"uri": "file:///nowhere.regus"}}}),
    ));
    input.extend(end());
    let (code, msgs) = run(&input);
    assert_eq!(code, 0);
    let errors: Vec<i64> = msgs
        .iter()
        .filter(|m| m["id"].is_null())
        .map(|m| m["error"]["code"].as_i64().unwrap_or(0))
        .collect();
    // The bad body and the non-UTF-8 body are parse errors (the framing is fine).
    assert_eq!(errors, vec![-32700, -32700]);
    assert_eq!(response(&msgs, 7)["error"]["code"], -32600);
    assert_eq!(response(&msgs, 8)["error"]["code"], -32602);
    assert_eq!(response(&msgs, 9)["error"]["code"], -32602);
    assert_eq!(response(&msgs, 10)["error"]["code"], -32601);
    assert_eq!(response(&msgs, 11)["result"], Value::Null);
    assert!(msgs
        .iter()
        .all(|m| m["method"] != "textDocument/publishDiagnostics"));

    // A length past the end of the input, and one larger than any message: the server stops or
    // skips, but never panics.
    let mut input = init();
    input.extend(b"Content-Length: 100\r\n\r\n{}");
    assert_eq!(run(&input).0, 1);
    let mut input = init();
    input.extend(format!("Content-Length: {}\r\n\r\n", usize::MAX).as_bytes());
    input.extend(end());
    assert_eq!(run(&input).0, 1);
}

#[test]
fn edits_and_positions_past_the_end() {
    let uri = "untitled:Untitled-1";
    let mut input = init();
    input.extend(frame(&json!({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {
        "textDocument": {"uri": uri, "languageId": "regus", "version": 1, "text": "import karel;\nmove();\n"}}})));
    // An incremental change (the server asks for full text, but takes ranges too): `move` → `mvoe`.
    input.extend(frame(&json!({"jsonrpc": "2.0", "method": "textDocument/didChange", "params": {
        "textDocument": {"uri": uri, "version": 2},
        "contentChanges": [{"range": {"start": {"line": 1, "character": 1}, "end": {"line": 1, "character": 3}}, "text": "vo"}]}})));
    for (id, line, character) in [(2, 1, 2), (3, 40, 0), (4, 1, 4000), (5, u32::MAX, u32::MAX)] {
        input.extend(frame(
            &json!({"jsonrpc": "2.0", "id": id, "method": "textDocument/completion", "params": {
            "textDocument": {"uri": uri}, "position": {"line": line, "character": character}}}),
        ));
    }
    input.extend(end());
    let (code, msgs) = run(&input);
    assert_eq!(code, 0);
    let published: Vec<&Value> = msgs
        .iter()
        .filter(|m| m["method"] == "textDocument/publishDiagnostics")
        .collect();
    assert_eq!(published.len(), 2);
    assert_eq!(published[0]["params"]["diagnostics"], json!([]));
    let d = &published[1]["params"]["diagnostics"][0];
    assert_eq!(d["code"], "E0101");
    assert_eq!(
        d["message"],
        "unknown skill or procedure `mvoe`\nhint: did you mean `move`?"
    );
    assert_eq!(published[1]["params"]["version"], 2);
    for id in 2..=5 {
        let items = response(&msgs, id)["result"]
            .as_array()
            .cloned()
            .unwrap_or_default();
        assert!(items.iter().any(|i| i["label"] == "move"), "{id}");
    }
}
