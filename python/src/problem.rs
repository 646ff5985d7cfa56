//! `Problem`: a problem file or dict, read, typed and validated as every command reads it.

use crate::errors;
use ascent::problem::{self as schema, paths, Source};
use pyo3::prelude::*;
use serde_json::Value;
use std::path::PathBuf;
use std::sync::Arc;

/// A problem, validated. Numbers set with `set` are applied as the command line's `--set`
/// applies them (and recorded in the outputs as overrides); any other value replaces the JSON
/// at its path. Every change is validated at once; a change that is refused leaves the problem
/// as it was.
#[pyclass(module = "ascent._ascent", name = "Problem", frozen)]
#[derive(Clone)]
pub struct Problem {
    /// Where its relative files are read from, and its name in messages.
    pub source: Arc<Source>,
    /// The JSON as given, with the non-number changes.
    base: Value,
    /// The numbers set, in order (`--set`).
    pub overrides: Vec<(String, f64)>,
    /// The typed problem.
    pub typed: schema::Problem,
    /// The JSON as flown: the overrides applied, the varied defaults written out.
    pub value: Value,
    /// Its plausibility warnings.
    pub warnings: Vec<ascent::flight::plausible::Warning>,
}

impl Problem {
    /// Read, type and validate `base` with `overrides`.
    pub fn build(
        py: Python<'_>,
        source: Arc<Source>,
        base: Value,
        overrides: Vec<(String, f64)>,
    ) -> PyResult<Self> {
        let (typed, value) = schema::load_value(&source, base.clone(), &overrides)
            .map_err(|e| errors::from_problem(py, &e))?;
        let warnings = ascent::commands::plausibility_warnings(&typed);
        Ok(Problem {
            source,
            base,
            overrides,
            typed,
            value,
            warnings,
        })
    }
}

#[pymethods]
impl Problem {
    /// Read a problem file (relative files are read from its folder).
    #[staticmethod]
    fn from_path(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let value = schema::read_json(&path).map_err(|e| errors::from_problem(py, &e))?;
        Problem::build(py, Source::file(&path), value, Vec::new())
    }

    /// A problem from its JSON text, named `name` in messages, its relative files read from
    /// `folder`.
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str, name: &str, folder: PathBuf) -> PyResult<Self> {
        let value = schema::parse_json(text, name).map_err(|e| errors::from_problem(py, &e))?;
        Problem::build(py, Source::named_in(name, &folder), value, Vec::new())
    }

    /// This problem with the number at `path` set to `value`, as `--set path=value` sets it.
    fn with_number(&self, py: Python<'_>, path: String, value: f64) -> PyResult<Self> {
        let mut overrides = self.overrides.clone();
        overrides.retain(|(p, _)| *p != path);
        overrides.push((path, value));
        Problem::build(py, self.source.clone(), self.base.clone(), overrides)
    }

    /// This problem with the JSON at `path` replaced by `json` (any JSON text).
    fn with_json(&self, py: Python<'_>, path: &str, json: &str) -> PyResult<Self> {
        let v = schema::parse_json(json, path).map_err(|e| errors::from_problem(py, &e))?;
        let mut base = self.base.clone();
        // A field the file leaves at its default is there to be set, as `to_json` shows it.
        if let Ok(defaults) = serde_json::to_value(&self.typed) {
            paths::materialise(&mut base, &defaults, path);
        }
        paths::set_or_add_value(&mut base, path, v).map_err(|source| {
            let e = schema::ProblemError::Path {
                file: self.source.name().to_string(),
                source,
            };
            errors::from_problem(py, &e)
        })?;
        // A number set before at this path gives way to the new value.
        let overrides = self
            .overrides
            .iter()
            .filter(|(p, _)| p != path && !p.starts_with(&format!("{path}.")))
            .cloned()
            .collect();
        Problem::build(py, self.source.clone(), base, overrides)
    }

    /// The problem's name (its `name` field).
    #[getter]
    fn name(&self) -> String {
        self.typed.name.clone()
    }

    /// Where the problem came from (its file, or the name it was given).
    #[getter]
    fn source(&self) -> String {
        self.source.name().to_string()
    }

    /// The numbers set, as (path, value) pairs in order.
    #[getter]
    fn overrides(&self) -> Vec<(String, f64)> {
        self.overrides.clone()
    }

    /// The JSON as flown (the numbers set applied), as text.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.value).map_err(|e| errors::RunError::new_err(e.to_string()))
    }

    /// The plausibility warnings, as (path, message) pairs.
    #[getter]
    fn warnings(&self) -> Vec<(String, String)> {
        self.warnings
            .iter()
            .map(|w| (w.path.clone(), w.message.clone()))
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Problem({:?} from {:?}, {} number(s) set)",
            self.typed.name,
            self.source.name(),
            self.overrides.len()
        )
    }
}
