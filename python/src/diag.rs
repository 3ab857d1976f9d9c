//! `regusc.Diagnostic`: the library's diagnostic as a plain Python object, lines and columns
//! 1-based as `regusc check --format json` gives them.

use pyo3::prelude::*;
use regusc::diag::{self, ColorChoice};
use regusc::span::SourceMap;

/// One problem of a program or a world file: a stable code (`E0101`), a severity, a message, where
/// it is (1-based lines and columns; `None` for a problem that belongs to no place), the label at
/// that place and a hint that says what to do.
#[pyclass(module = "regusc", frozen, get_all)]
#[derive(Clone, Debug)]
pub struct Diagnostic {
    /// The stable error code, such as `"E0101"` (explained in docs/errors.md).
    pub code: String,
    /// `"error"` or `"warning"`.
    pub severity: String,
    pub message: String,
    /// The file's display name (`name=` of `check`/`compile`, or a module's path).
    pub file: Option<String>,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub end_line: Option<usize>,
    pub end_column: Option<usize>,
    /// What is wrong at that spot.
    pub label: Option<String>,
    /// What to do (`"did you mean `turnLeft`?"`).
    pub hint: Option<String>,
    pub notes: Vec<String>,
    /// The diagnostic as `regusc check` prints it (no colour).
    pub rendered: String,
}

#[pymethods]
impl Diagnostic {
    #[getter]
    fn is_error(&self) -> bool {
        self.severity == "error"
    }

    fn __repr__(&self) -> String {
        let at = match (self.line, self.column) {
            (Some(l), Some(c)) => format!(", line={l}, column={c}"),
            _ => String::new(),
        };
        format!(
            "Diagnostic(code={:?}, severity={:?}{at}, message={:?})",
            self.code, self.severity, self.message
        )
    }

    fn __str__(&self) -> String {
        self.rendered.clone()
    }
}

/// One diagnostic, placed in `map`.
pub fn convert(map: &SourceMap, d: &diag::Diagnostic) -> Diagnostic {
    let j = diag::to_json(map, d);
    Diagnostic {
        code: j.code.to_string(),
        severity: if d.is_error() { "error" } else { "warning" }.to_string(),
        message: j.message,
        file: j.file,
        line: j.start.map(|p| p.line),
        column: j.start.map(|p| p.column),
        end_line: j.end.map(|p| p.line),
        end_column: j.end.map(|p| p.column),
        label: j.label,
        hint: j.hint,
        notes: j.notes,
        rendered: diag::render(map, std::slice::from_ref(d), ColorChoice::Never),
    }
}

pub fn convert_all(map: &SourceMap, ds: &[diag::Diagnostic]) -> Vec<Diagnostic> {
    ds.iter().map(|d| convert(map, d)).collect()
}

/// An exception of type `E` whose message is the rendered errors and whose `.diagnostics` are
/// `ds`.
pub fn error_with<E: pyo3::PyTypeInfo>(
    py: Python<'_>,
    summary: &str,
    ds: Vec<Diagnostic>,
) -> PyErr {
    let text: String = ds
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.rendered.as_str())
        .collect();
    let message = if text.is_empty() {
        summary.to_string()
    } else {
        format!("{summary}\n{text}")
    };
    let err = PyErr::from_type(py.get_type::<E>(), message);
    match err.value(py).setattr("diagnostics", ds) {
        Ok(()) => err,
        Err(e) => e,
    }
}
