//! Helpers shared by the test modules.

use regusc::diag::{ColorChoice, Diagnostic};
use regusc::session::{Compiled, Session};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Run the built binary with `args`, from the crate's folder.
pub fn regusc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_regusc"))
        .args(args)
        .current_dir(crate::support::root())
        .output()
        .expect("binary runs")
}

/// Run the built binary with `args`, which must succeed, and read its standard output as JSON.
pub fn regusc_json(args: &[&str]) -> serde_json::Value {
    let out = regusc(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("json")
}

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The header of a fixture: `// key: value` lines at the top of the file.
pub fn header(src: &str, key: &str) -> Vec<String> {
    let prefix = format!("// {key}:");
    src.lines()
        .take_while(|l| l.starts_with("//"))
        .filter_map(|l| l.strip_prefix(&prefix))
        .map(|v| v.trim().to_string())
        .collect()
}

/// Compile a fixture file; the display name is its path relative to the crate, so that snapshots do
/// not depend on where the crate is checked out.
pub fn compile_fixture(path: &Path, sketch: bool, annotations: bool) -> (Session, Compiled) {
    let bytes = std::fs::read(path).expect("fixture readable");
    let text = String::from_utf8_lossy(&bytes).into_owned();
    let env = header(&text, "env")
        .into_iter()
        .next()
        .unwrap_or_else(|| default_env(path).to_string());
    let mut s = if env == "none" {
        Session::new()
    } else {
        Session::with_env(&env)
    };
    s.options.sketch = sketch;
    s.options.keep_annotations = annotations;
    let rel = path
        .strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string();
    let mut pre = Vec::new();
    let id = regusc::resolve::add_file_bytes(&mut s.map, rel, bytes, &mut pre);
    assert!(pre.iter().all(|d| d.code == "E0003"));
    // Imports are searched beside the fixture, as the CLI does for a file.
    // (Relative to the crate, where cargo runs the tests, so that snapshots name no machine path.)
    let dir = path.parent().expect("parent");
    s.loader
        .lib_dirs
        .push(dir.strip_prefix(root()).unwrap_or(dir).to_path_buf());
    // A module of a curriculum's `lib/` imports its siblings as `lib.x`, from the folder above
    // (as `regusc check --lib DIR` takes it).
    if dir.file_name().is_some_and(|n| n == "lib") {
        let up = dir.parent().expect("parent");
        s.loader
            .lib_dirs
            .push(up.strip_prefix(root()).unwrap_or(up).to_path_buf());
    }
    let compiled = if pre.is_empty() {
        s.compile(id)
    } else {
        // Mirror `Session::add_path`: the decoding error belongs to the next compile.
        let mut c = s.compile(id);
        c.diagnostics.splice(0..0, pre);
        c.program = None;
        c
    };
    (s, compiled)
}

/// The domain of a file under a folder (or a file) named after it (`programs/minigrid/...`,
/// `stdlib/minigrid.regus`); Karel otherwise.
pub fn default_env(path: &Path) -> &'static str {
    let rel = path.strip_prefix(root()).unwrap_or(path);
    rel.iter()
        .filter_map(|c| Path::new(c).file_stem().and_then(|s| s.to_str()))
        .find_map(|c| {
            regusc::resolve::domains()
                .iter()
                .find(|d| d.name == c)
                .map(|d| d.name)
        })
        .unwrap_or("karel")
}

pub fn render(s: &Session, diags: &[Diagnostic]) -> String {
    s.render(diags, ColorChoice::Never)
}

/// A fresh scratch folder for one test (`kind`: the test module).
pub fn scratch(kind: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("regusc-{kind}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch");
    d
}

/// Write `text` to `dir/name`; the path as a string, for command lines.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p.display().to_string()
}
