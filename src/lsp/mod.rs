//! `regusc lsp`: a language server over stdin/stdout (JSON-RPC with `Content-Length` framing).
//!
//! One thread, one message at a time: every open document is compiled again, whole, when it
//! changes (programs are small), and requests are answered from that compilation
//! ([`features`]). The messages are `lsp-server`'s types; the framing is read here, so that a
//! malformed message is answered with an error and the server goes on.
//!
//! **Architecture invariant:** no message makes the server panic or stop before `exit`. A malformed
//! body gets a JSON-RPC parse error, a request with bad parameters an `InvalidParams` error, a
//! request about an unknown document an empty result, and positions past the end are clamped.

pub mod convert;
pub mod features;

use convert::{uri_to_path, LineIndex};
use features::{Analysis, Options};
use lsp_server::{ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types as lsp;
use lsp_types::Uri;
use serde_json::Value;
use std::collections::HashMap;
use std::io::{self, BufRead, Read, Write};
use std::path::PathBuf;

/// The largest message body read (larger ones are skipped); a program is at most 4 MiB.
const MAX_MESSAGE: usize = 64 << 20;
/// The longest header line read.
const MAX_HEADER_LINE: u64 = 8 << 10;

/// What the server advertises.
pub fn capabilities() -> lsp::ServerCapabilities {
    lsp::ServerCapabilities {
        position_encoding: Some(lsp::PositionEncodingKind::UTF16),
        text_document_sync: Some(lsp::TextDocumentSyncCapability::Options(
            lsp::TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(lsp::TextDocumentSyncKind::FULL),
                save: Some(lsp::TextDocumentSyncSaveOptions::Supported(true)),
                ..lsp::TextDocumentSyncOptions::default()
            },
        )),
        hover_provider: Some(lsp::HoverProviderCapability::Simple(true)),
        definition_provider: Some(lsp::OneOf::Left(true)),
        document_symbol_provider: Some(lsp::OneOf::Left(true)),
        document_formatting_provider: Some(lsp::OneOf::Left(true)),
        completion_provider: Some(lsp::CompletionOptions::default()),
        ..lsp::ServerCapabilities::default()
    }
}

/// Serve until `exit` or the end of the input; the exit code is 0 after `shutdown`, 1 otherwise.
pub fn serve(input: impl BufRead, output: impl Write) -> i32 {
    let mut server = Server {
        out: output,
        docs: HashMap::new(),
        options: Options::default(),
        initialized: false,
        shut_down: false,
    };
    server.run(input)
}

struct Doc {
    version: i32,
    text: String,
    analysis: Analysis,
}

struct Server<W: Write> {
    out: W,
    docs: HashMap<Uri, Doc>,
    options: Options,
    initialized: bool,
    shut_down: bool,
}

/// One framed message as read: a message, or the reason it is not one.
enum Incoming {
    Message(Message),
    /// Not JSON, or JSON that is no JSON-RPC message (with its `id` if it had one).
    Bad(ErrorCode, String, Value),
    /// Framing that could not be read (answered with nothing: no id is known).
    Skipped(String),
}

/// Read one message; `Ok(None)` at the end of the input.
fn read_message(r: &mut impl BufRead) -> io::Result<Option<Incoming>> {
    let mut length: Option<usize> = None;
    let mut bad_header = None;
    let mut saw_header = false;
    loop {
        let mut line = String::new();
        let n = r.by_ref().take(MAX_HEADER_LINE).read_line(&mut line);
        let n = match n {
            Ok(n) => n,
            // A header that is not UTF-8.
            Err(e) if e.kind() == io::ErrorKind::InvalidData => {
                bad_header = Some("a header line is not UTF-8".to_string());
                continue;
            }
            Err(e) => return Err(e),
        };
        if n == 0 {
            return Ok(None);
        }
        let l = line.trim_end_matches(['\r', '\n']);
        if l.is_empty() {
            if saw_header {
                break;
            }
            continue;
        }
        saw_header = true;
        match l.split_once(':') {
            Some((name, value)) if name.trim().eq_ignore_ascii_case("content-length") => {
                match value.trim().parse::<usize>() {
                    Ok(v) => length = Some(v),
                    Err(_) => bad_header = Some(format!("bad Content-Length `{}`", value.trim())),
                }
            }
            Some(_) => {}
            None => bad_header = Some(format!("malformed header line `{l}`")),
        }
    }
    let Some(length) = length else {
        return Ok(Some(Incoming::Skipped(
            bad_header.unwrap_or_else(|| "no Content-Length header".to_string()),
        )));
    };
    if length > MAX_MESSAGE {
        io::copy(&mut r.by_ref().take(length as u64), &mut io::sink())?;
        return Ok(Some(Incoming::Skipped(format!(
            "a message of {length} bytes is too large"
        ))));
    }
    let mut body = vec![0u8; length];
    r.read_exact(&mut body)?;
    let value: Value = match serde_json::from_slice(&body) {
        Ok(v) => v,
        Err(e) => {
            return Ok(Some(Incoming::Bad(
                ErrorCode::ParseError,
                format!("not JSON: {e}"),
                Value::Null,
            )))
        }
    };
    let id = value.get("id").cloned().unwrap_or(Value::Null);
    Ok(Some(match serde_json::from_value::<Message>(value) {
        Ok(m) => Incoming::Message(m),
        Err(e) => Incoming::Bad(
            ErrorCode::InvalidRequest,
            format!("not a JSON-RPC message: {e}"),
            id,
        ),
    }))
}

/// A request's failure: an error code and a message for the client.
type Failure = (ErrorCode, String);

fn params<P: serde::de::DeserializeOwned>(req: &Request) -> Result<P, Failure> {
    serde_json::from_value(req.params.clone())
        .map_err(|e| (ErrorCode::InvalidParams, format!("{}: {e}", req.method)))
}

impl<W: Write> Server<W> {
    fn run(&mut self, mut input: impl BufRead) -> i32 {
        loop {
            let msg = match read_message(&mut input) {
                Ok(Some(m)) => m,
                // The client went away without `exit`.
                Ok(None) | Err(_) => return 1,
            };
            let sent = match msg {
                Incoming::Message(Message::Request(req)) => self.request(req),
                Incoming::Message(Message::Notification(n)) => {
                    if n.method == "exit" {
                        return i32::from(!self.shut_down);
                    }
                    self.notification(n)
                }
                // We send no requests, so there are no responses to wait for.
                Incoming::Message(Message::Response(_)) => Ok(()),
                Incoming::Bad(code, message, id) => self.write_raw(serde_json::json!({
                    "jsonrpc": "2.0",
                    "id": id,
                    "error": { "code": code as i32, "message": message },
                })),
                Incoming::Skipped(why) => {
                    let _ = writeln!(io::stderr(), "regusc lsp: skipped a message: {why}");
                    Ok(())
                }
            };
            if sent.is_err() {
                // The output is closed: nobody listens any more.
                return 1;
            }
        }
    }

    fn send(&mut self, msg: Message) -> io::Result<()> {
        msg.write(&mut self.out)
    }

    fn write_raw(&mut self, v: Value) -> io::Result<()> {
        let text = v.to_string();
        write!(self.out, "Content-Length: {}\r\n\r\n{text}", text.len())?;
        self.out.flush()
    }

    fn request(&mut self, req: Request) -> io::Result<()> {
        let id = req.id.clone();
        let result = if req.method == "initialize" {
            self.initialize(&req)
        } else if !self.initialized {
            Err((
                ErrorCode::ServerNotInitialized,
                "the server is not initialized".to_string(),
            ))
        } else if self.shut_down {
            Err((
                ErrorCode::InvalidRequest,
                "the server is shut down".to_string(),
            ))
        } else {
            self.handle(&req)
        };
        self.respond(id, result)
    }

    fn respond(&mut self, id: RequestId, result: Result<Value, Failure>) -> io::Result<()> {
        let resp = match result {
            Ok(v) => Response::new_ok(id, v),
            Err((code, message)) => Response::new_err(id, code as i32, message),
        };
        self.send(resp.into())
    }

    fn initialize(&mut self, req: &Request) -> Result<Value, Failure> {
        if self.initialized {
            return Err((
                ErrorCode::InvalidRequest,
                "initialize was already received".to_string(),
            ));
        }
        // Only the initialization options matter: `{"env": "karel", "lib": ["dir", ...]}`.
        let opts = req.params.get("initializationOptions");
        let env = opts
            .and_then(|o| o.get("env"))
            .and_then(Value::as_str)
            .filter(|s| !s.is_empty())
            .map(str::to_string);
        let lib_dirs = opts
            .and_then(|o| o.get("lib"))
            .and_then(Value::as_array)
            .map(|a| {
                a.iter()
                    .filter_map(Value::as_str)
                    .map(PathBuf::from)
                    .collect()
            })
            .unwrap_or_default();
        self.options = Options { env, lib_dirs };
        self.initialized = true;
        let result = lsp::InitializeResult {
            capabilities: capabilities(),
            server_info: Some(lsp::ServerInfo {
                name: "regusc".to_string(),
                version: Some(env!("CARGO_PKG_VERSION").to_string()),
            }),
        };
        serde_json::to_value(result).map_err(|e| (ErrorCode::InternalError, e.to_string()))
    }

    fn handle(&mut self, req: &Request) -> Result<Value, Failure> {
        let json = |v: Result<Value, serde_json::Error>| {
            v.map_err(|e| (ErrorCode::InternalError, e.to_string()))
        };
        match req.method.as_str() {
            "shutdown" => {
                self.shut_down = true;
                Ok(Value::Null)
            }
            "textDocument/hover" => {
                let p: lsp::HoverParams = params(req)?;
                let r = self
                    .at(&p.text_document_position_params)
                    .and_then(|(a, off)| features::hover(a, off));
                json(serde_json::to_value(r))
            }
            "textDocument/definition" => {
                let p: lsp::GotoDefinitionParams = params(req)?;
                let r = self
                    .at(&p.text_document_position_params)
                    .and_then(|(a, off)| features::definition(a, off))
                    .map(lsp::GotoDefinitionResponse::Scalar);
                json(serde_json::to_value(r))
            }
            "textDocument/documentSymbol" => {
                let p: lsp::DocumentSymbolParams = params(req)?;
                let r = self
                    .docs
                    .get(&p.text_document.uri)
                    .map(|d| lsp::DocumentSymbolResponse::Nested(features::symbols(&d.analysis)));
                json(serde_json::to_value(r))
            }
            "textDocument/completion" => {
                let p: lsp::CompletionParams = params(req)?;
                let r = self
                    .at(&p.text_document_position)
                    .map(|(a, off)| lsp::CompletionResponse::Array(features::completion(a, off)));
                json(serde_json::to_value(r))
            }
            "textDocument/formatting" => {
                let p: lsp::DocumentFormattingParams = params(req)?;
                let r = self
                    .docs
                    .get(&p.text_document.uri)
                    .and_then(|d| features::formatting(&d.text));
                json(serde_json::to_value(r))
            }
            m => Err((
                ErrorCode::MethodNotFound,
                format!("regusc lsp does not answer `{m}`"),
            )),
        }
    }

    /// The compilation of a document and the byte offset of a position in it.
    fn at(&self, p: &lsp::TextDocumentPositionParams) -> Option<(&Analysis, usize)> {
        let doc = self.docs.get(&p.text_document.uri)?;
        let offset = LineIndex::new(&doc.text).offset(p.position);
        Some((&doc.analysis, offset))
    }

    fn notification(&mut self, n: Notification) -> io::Result<()> {
        // A notification cannot be answered, so one with bad parameters is ignored.
        let p = n.params;
        match n.method.as_str() {
            "textDocument/didOpen" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidOpenTextDocumentParams>(p) {
                    let d = p.text_document;
                    return self.update(d.uri, d.version, d.text);
                }
            }
            "textDocument/didChange" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidChangeTextDocumentParams>(p) {
                    let uri = p.text_document.uri;
                    let Some(doc) = self.docs.get(&uri) else {
                        return Ok(());
                    };
                    let mut text = doc.text.clone();
                    for change in p.content_changes {
                        match change.range {
                            Some(range) => {
                                let ix = LineIndex::new(&text);
                                let start = ix.offset(range.start);
                                let end = ix.offset(range.end).max(start);
                                text.replace_range(start..end, &change.text);
                            }
                            None => text = change.text,
                        }
                    }
                    return self.update(uri, p.text_document.version, text);
                }
            }
            "textDocument/didClose" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidCloseTextDocumentParams>(p) {
                    if self.docs.remove(&p.text_document.uri).is_some() {
                        return self.publish(p.text_document.uri, Vec::new(), None);
                    }
                }
            }
            // A saved file may be a module another open document imports: check them all again.
            "textDocument/didSave" => {
                let open: Vec<(Uri, i32, String)> = self
                    .docs
                    .iter()
                    .map(|(u, d)| (u.clone(), d.version, d.text.clone()))
                    .collect();
                for (uri, version, text) in open {
                    self.update(uri, version, text)?;
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Store a document's new text, compile it and publish its diagnostics.
    fn update(&mut self, uri: Uri, version: i32, text: String) -> io::Result<()> {
        if !self.initialized || self.shut_down {
            return Ok(());
        }
        let path = uri_to_path(&uri);
        let analysis = features::analyze(&uri, path.as_deref(), &text, &self.options);
        let diagnostics = features::diagnostics(&analysis);
        self.docs.insert(
            uri.clone(),
            Doc {
                version,
                text,
                analysis,
            },
        );
        self.publish(uri, diagnostics, Some(version))
    }

    fn publish(
        &mut self,
        uri: Uri,
        diagnostics: Vec<lsp::Diagnostic>,
        version: Option<i32>,
    ) -> io::Result<()> {
        let params = lsp::PublishDiagnosticsParams {
            uri,
            diagnostics,
            version,
        };
        let n = Notification {
            method: "textDocument/publishDiagnostics".to_string(),
            params: serde_json::to_value(params).unwrap_or_default(),
        };
        self.send(n.into())
    }
}

#[cfg(test)]
mod tests;
