//! The library's errors as Python exceptions: bad input is `ProblemError` (a `ValueError`) whose
//! `.errors` lists every JSON path, value found and rule, as the command line prints them; a run
//! that failed after its input was accepted is `RunError`; files that cannot be written are
//! `OSError`.

use ascent::commands::CommandError;
use ascent::problem::paths::PathError;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

pyo3::create_exception!(
    ascent,
    ProblemError,
    PyValueError,
    "A problem that cannot be read, typed or validated. `.errors` is a list of dicts with `path` \
     (dotted JSON path, '' for the whole file), `found`, `allowed` and `message` (the line the \
     command line prints)."
);
pyo3::create_exception!(
    ascent,
    RunError,
    PyRuntimeError,
    "A run that failed after its input was accepted; the message says why."
);

/// One entry of `ProblemError.errors`.
struct Entry {
    path: String,
    found: Option<String>,
    allowed: Option<String>,
    message: String,
}

/// The whole file's path is '' (the messages say "(top level)").
fn top_level(path: &str) -> String {
    if path == "(top level)" {
        String::new()
    } else {
        path.to_string()
    }
}

fn path_of(e: &PathError) -> String {
    match e {
        PathError::Missing { path, .. }
        | PathError::NotANumber { path, .. }
        | PathError::BadValue { path, .. } => path.clone(),
        _ => String::new(),
    }
}

fn entries(e: &ascent::problem::ProblemError) -> Vec<Entry> {
    use ascent::problem::ProblemError as P;
    match e {
        P::Invalid { issues, .. } => issues
            .iter()
            .map(|i| Entry {
                path: top_level(&i.path),
                found: Some(i.found.clone()),
                allowed: Some(i.allowed.clone()),
                message: i.to_string(),
            })
            .collect(),
        P::Field { path, message, .. } => vec![Entry {
            path: top_level(path),
            found: None,
            allowed: None,
            message: format!("`{path}`: {message}"),
        }],
        P::Path { source, .. } => vec![Entry {
            path: path_of(source),
            found: None,
            allowed: None,
            message: source.to_string(),
        }],
        other => vec![Entry {
            path: String::new(),
            found: None,
            allowed: None,
            message: other.to_string(),
        }],
    }
}

/// A `ProblemError` with its `.errors`.
fn problem_error(py: Python<'_>, message: String, entries: Vec<Entry>) -> PyErr {
    let err = ProblemError::new_err(message);
    let list = PyList::empty(py);
    for e in entries {
        let d = PyDict::new(py);
        let filled = d
            .set_item("path", e.path)
            .and_then(|()| d.set_item("found", e.found))
            .and_then(|()| d.set_item("allowed", e.allowed))
            .and_then(|()| d.set_item("message", e.message))
            .and_then(|()| list.append(d));
        if let Err(e) = filled {
            return e;
        }
    }
    match err.value(py).setattr("errors", list) {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// A problem's error as a `ProblemError`.
pub fn from_problem(py: Python<'_>, e: &ascent::problem::ProblemError) -> PyErr {
    problem_error(py, e.to_string(), entries(e))
}

/// A command's error as its Python exception.
pub fn from_command(py: Python<'_>, e: CommandError) -> PyErr {
    match e {
        CommandError::Problem(p) => from_problem(py, &p),
        CommandError::Input(m) => {
            let entry = Entry {
                path: String::new(),
                found: None,
                allowed: None,
                message: m.clone(),
            };
            problem_error(py, m, vec![entry])
        }
        CommandError::Io(m) => PyOSError::new_err(m),
        other => RunError::new_err(other.to_string()),
    }
}
