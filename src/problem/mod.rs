//! Problem files: JSON in, a validated [`Problem`] out, with every error naming its JSON path.
//!
//! Loading runs in four steps, each reporting what is wrong and where: JSON syntax (line and column),
//! `--set` overrides by dotted path ([`paths`]), types and unknown fields (serde, with the path of
//! the failing field), then [`validate`], which reports every out-of-range or inconsistent value at
//! once.

pub mod paths;
mod types;
pub mod validate;

pub use types::*;

use serde_json::Value;
use std::fmt;
use std::path::Path;
use thiserror::Error;

/// One thing wrong with a problem: where, what was found, what is allowed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Issue {
    /// Dotted JSON path of the field.
    pub path: String,
    /// What the file holds there.
    pub found: String,
    /// What would be accepted.
    pub allowed: String,
}

impl fmt::Display for Issue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}`: found {}; {}", self.path, self.found, self.allowed)
    }
}

/// Why a problem could not be loaded.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ProblemError {
    /// The file could not be read.
    #[error("cannot read {file}: {source}")]
    Io {
        /// The file.
        file: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The text is not JSON.
    #[error("{file}: not valid JSON at line {line}, column {column}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// Line, from 1.
        line: usize,
        /// Column, from 1.
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// A field has the wrong type, is unknown, or is missing.
    #[error("{file}: `{path}`: {message}")]
    Field {
        /// The file.
        file: String,
        /// Dotted path of the field.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A `--set` or design-variable path is wrong.
    #[error("{file}: {source}")]
    Path {
        /// The file.
        file: String,
        /// The cause.
        source: paths::PathError,
    },
    /// Values out of range or inconsistent: all of them.
    #[error("{file}: {} problem(s):\n{}", .issues.len(), .issues.iter().map(|i| format!("  - {i}")).collect::<Vec<_>>().join("\n"))]
    Invalid {
        /// The file.
        file: String,
        /// Everything found wrong.
        issues: Vec<Issue>,
    },
}

/// Read a problem file as JSON (no validation yet).
pub fn read_json(file: &Path) -> Result<Value, ProblemError> {
    let name = file.display().to_string();
    let text = std::fs::read_to_string(file).map_err(|source| ProblemError::Io {
        file: name.clone(),
        source,
    })?;
    parse_json(&text, &name)
}

/// Parse problem text as JSON.
pub fn parse_json(text: &str, name: &str) -> Result<Value, ProblemError> {
    serde_json::from_str(text).map_err(|e| ProblemError::Syntax {
        file: name.into(),
        line: e.line(),
        column: e.column(),
        message: strip_position(&e.to_string()),
    })
}

fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_string(),
        None => message.to_string(),
    }
}

/// Apply `PATH=VALUE` overrides to a problem's JSON.
pub fn apply_overrides(
    value: &mut Value,
    overrides: &[(String, f64)],
    name: &str,
) -> Result<(), ProblemError> {
    for (path, x) in overrides {
        paths::set_number(value, path, *x).map_err(|source| ProblemError::Path {
            file: name.into(),
            source,
        })?;
    }
    Ok(())
}

/// Typed problem from JSON, then validated.
pub fn from_value(value: &Value, name: &str) -> Result<Problem, ProblemError> {
    let problem: Problem = serde_path_to_error::deserialize(value).map_err(|e| {
        let path = dotted(e.path());
        ProblemError::Field {
            file: name.into(),
            path: if path.is_empty() {
                "(top level)".into()
            } else {
                path
            },
            message: e.into_inner().to_string(),
        }
    })?;
    let issues = validate::validate(&problem);
    if issues.is_empty() {
        Ok(problem)
    } else {
        Err(ProblemError::Invalid {
            file: name.into(),
            issues,
        })
    }
}

/// Read, override, type and validate a problem file.
pub fn load(file: &Path, overrides: &[(String, f64)]) -> Result<(Problem, Value), ProblemError> {
    let name = file.display().to_string();
    let mut value = read_json(file)?;
    // A `--set` may name a field the file leaves at its default; the typed reading decides
    // whether such a field exists.
    let mut added = Vec::new();
    for (path, x) in overrides {
        match paths::set_or_add_number(&mut value, path, *x) {
            Ok(true) => added.push(path.clone()),
            Ok(false) => {}
            Err(source) => {
                return Err(ProblemError::Path {
                    file: name.clone(),
                    source,
                })
            }
        }
    }
    match from_value(&value, &name) {
        Err(ProblemError::Field { path, message, .. })
            if added.contains(&path) && message.starts_with("unknown field") =>
        {
            // An added key the format does not know: the path does not exist.
            let (parent, part) = path
                .rsplit_once('.')
                .unwrap_or(("the problem", path.as_str()));
            Err(ProblemError::Path {
                file: name,
                source: paths::PathError::Missing {
                    path: path.clone(),
                    parent: format!("`{parent}`"),
                    part: format!("`{part}`"),
                    available: message,
                },
            })
        }
        other => Ok((other?, value)),
    }
}

fn dotted(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for seg in path.iter() {
        let part = match seg {
            Segment::Seq { index } => index.to_string(),
            Segment::Map { key } => key.clone(),
            Segment::Enum { variant } => variant.clone(),
            Segment::Unknown => "?".into(),
        };
        if !out.is_empty() {
            out.push('.');
        }
        out.push_str(&part);
    }
    out
}
