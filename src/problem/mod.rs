//! Problem files: JSON in, a validated [`Problem`] out, with every error naming its JSON path.
//!
//! Loading runs in four steps, each reporting what is wrong and where: JSON syntax (line and column),
//! `--set` overrides by dotted path ([`paths`]), types and unknown fields (serde, with the path of
//! the failing field), then [`validate`], which reports every out-of-range or inconsistent value at
//! once.

pub mod dispersion;
pub mod migration;
pub mod paths;
mod six_dof;
pub mod study;
mod types;
pub mod validate;
pub mod variants;
pub mod variation;

pub use six_dof::*;
pub use types::*;

use crate::propulsion::motor_file::{self, MotorCurve, MotorFileError, ThrustUnit};
use serde::Deserialize;
use serde_json::Value;
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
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

/// The sections a flight does not read: the studies run on a problem.
pub const STUDY_SECTIONS: &[&str] = &["optimise", "pareto", "dispersions", "montecarlo"];

/// Where a problem came from: its name in messages and the folder its relative files are read
/// from, with the files read so far (each is read once however often the problem is re-typed, as
/// the optimiser does for every design).
#[derive(Debug, Default)]
pub struct Source {
    name: String,
    dir: Option<PathBuf>,
    motors: Mutex<BTreeMap<MotorKey, MotorResult>>,
    winds: Mutex<BTreeMap<PathBuf, WindResult>>,
}

type WindResult = Result<Arc<[Vec<f64>; 3]>, String>;

type MotorResult = Result<Arc<MotorCurve>, MotorFileError>;
/// A motor file read: its path, the motor picked and the unit given.
type MotorKey = (PathBuf, Option<String>, Option<ThrustUnit>);

impl Source {
    /// The source of a problem file: relative files are taken from its folder.
    pub fn file(file: &Path) -> Arc<Source> {
        Arc::new(Source {
            name: file.display().to_string(),
            dir: Some(
                file.parent()
                    .map_or_else(|| PathBuf::from("."), Path::to_path_buf),
            ),
            motors: Mutex::default(),
            winds: Mutex::default(),
        })
    }

    /// A problem with no file (relative files are taken from the working directory).
    pub fn named(name: &str) -> Arc<Source> {
        Arc::new(Source {
            name: name.to_string(),
            ..Default::default()
        })
    }

    /// A problem with no file whose relative files are taken from `dir` (a problem given as a
    /// Python dict, say).
    pub fn named_in(name: &str, dir: &Path) -> Arc<Source> {
        Arc::new(Source {
            name: name.to_string(),
            dir: Some(dir.to_path_buf()),
            ..Default::default()
        })
    }

    /// The problem's name in messages.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// A path named in the problem, resolved against the problem's folder.
    pub fn resolve(&self, file: &str) -> PathBuf {
        let p = PathBuf::from(file);
        match &self.dir {
            Some(d) if p.is_relative() => d.join(p),
            _ => p,
        }
    }

    fn motor(&self, f: &ThrustFile) -> MotorResult {
        let path = self.resolve(&f.file);
        let key = (path.clone(), f.motor.clone(), f.unit);
        let mut cache = self.motors.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(hit) = cache.get(&key) {
            return hit.clone();
        }
        let read = std::fs::read_to_string(&path)
            .map_err(|e| MotorFileError {
                file: f.file.clone(),
                line: None,
                message: format!("cannot be read ({e}; looked for {})", path.display()),
            })
            .and_then(|text| {
                let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase());
                match ext.as_deref() {
                    Some("eng") => motor_file::read_eng(&text, &f.file, f.motor.as_deref()),
                    Some("csv") => motor_file::read_csv(&text, &f.file, f.unit),
                    _ => Err(MotorFileError {
                        file: f.file.clone(),
                        line: None,
                        message: "has neither the .eng (RASP) nor the .csv extension".into(),
                    }),
                }
            })
            .map(Arc::new);
        cache.insert(key, read.clone());
        read
    }

    /// A wind profile file's columns (read once per path).
    fn wind_file(&self, file: &str) -> WindResult {
        let path = self.resolve(file);
        let mut cache = self.winds.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(hit) = cache.get(&path) {
            return hit.clone();
        }
        let read = std::fs::read_to_string(&path)
            .map_err(|e| format!("cannot be read ({e}; looked for {})", path.display()))
            .and_then(|text| {
                crate::wind::read_csv(&text).map_err(|e| match e.line {
                    Some(n) => format!("line {n}: {}", e.message),
                    None => e.message,
                })
            })
            .map(Arc::new);
        cache.insert(path, read.clone());
        read
    }

    /// Read the files a typed problem names into it; the issues of those that cannot be read.
    fn load_files(&self, p: &mut Problem) -> Vec<Issue> {
        let mut issues = Vec::new();
        if let Some(w) = &mut p.environment.wind {
            if let Some(f) = &w.file {
                match self.wind_file(f) {
                    Ok(cols) => w.loaded = Some(cols),
                    Err(err) => issues.push(Issue {
                        path: "environment.wind.file".into(),
                        found: format!("\"{f}\""),
                        allowed: format!(
                            "a readable wind profile (altitude_m,speed_m_s,from_deg): {err}"
                        ),
                    }),
                }
            }
        }
        for (si, s) in p.vehicle.stages.iter_mut().enumerate() {
            for (ei, e) in s.engines.iter_mut().enumerate() {
                if let Some(f) = &e.thrust_file {
                    match self.motor(f) {
                        Ok(c) => e.loaded_curve = Some(c),
                        Err(err) => issues.push(Issue {
                            path: format!("vehicle.stages.{si}.engines.{ei}.thrust_file.file"),
                            found: format!("\"{}\"", f.file),
                            allowed: format!("a readable thrust curve: {err}"),
                        }),
                    }
                }
            }
        }
        issues
    }

    /// The issues of the physical problem at `value`, its study sections left out: what typing
    /// and validating it reports (a field error as one issue).
    pub fn physical_issues(&self, value: &Value) -> Vec<Issue> {
        let mut v = value.clone();
        if let Some(o) = v.as_object_mut() {
            for section in STUDY_SECTIONS {
                o.remove(*section);
            }
        }
        match self.problem(&v) {
            Ok(_) => Vec::new(),
            Err(ProblemError::Invalid { issues, .. }) => issues,
            Err(ProblemError::Field { path, message, .. }) => vec![Issue {
                path,
                found: "(see the message)".into(),
                allowed: message,
            }],
            Err(e) => vec![Issue {
                path: "(top level)".into(),
                found: String::new(),
                allowed: e.to_string(),
            }],
        }
    }

    /// The issues of a problem's study sections (`optimise`, `pareto`) against the problem.
    pub fn study_issues(&self, problem: &Problem, value: &Value) -> Vec<Issue> {
        let retype = |v: &Value| self.physical_issues(v);
        let mut issues = Vec::new();
        if let Some(spec) = &problem.optimise {
            issues.extend(study::check_optimise(spec, value, problem, &retype));
        }
        if let Some(sweep) = &problem.pareto {
            issues.extend(study::check_sweep(sweep, value, problem, &retype, "pareto"));
        }
        issues.extend(dispersion::check_dispersions(
            &problem.dispersions,
            value,
            problem,
            &retype,
        ));
        if let Some(mc) = &problem.montecarlo {
            issues.extend(dispersion::check_montecarlo(mc));
        }
        issues
    }

    /// The typed, validated problem of a JSON value.
    pub fn problem(&self, value: &Value) -> Result<Problem, ProblemError> {
        let name = &self.name;
        // Straight from the JSON tree (the optimiser types a problem per flight, and the path
        // tracking costs several times the reading); on failure, again with the path tracked
        // for the message.
        let mut problem: Problem = match Problem::deserialize(value) {
            Ok(p) => p,
            Err(_) => serde_path_to_error::deserialize(value).map_err(|e| {
                let path = dotted(e.path());
                let mut message = e.into_inner().to_string();
                if message.starts_with("unknown field") {
                    if let Some(h) = migration::hint(&path) {
                        message = format!("{h}; {message}");
                    }
                }
                ProblemError::Field {
                    file: name.clone(),
                    path: if path.is_empty() {
                        "(top level)".into()
                    } else {
                        path
                    },
                    message,
                }
            })?,
        };
        let mut issues = self.load_files(&mut problem);
        issues.extend(validate::validate(&problem));
        if issues.is_empty() {
            Ok(problem)
        } else {
            Err(ProblemError::Invalid {
                file: name.clone(),
                issues,
            })
        }
    }
}

/// Typed problem from JSON, then validated (relative files from the working directory).
pub fn from_value(value: &Value, name: &str) -> Result<Problem, ProblemError> {
    Source::named(name).problem(value)
}

/// Read, override, type and validate a problem file.
pub fn load(file: &Path, overrides: &[(String, f64)]) -> Result<(Problem, Value), ProblemError> {
    let source = Source::file(file);
    let (p, v) = load_from(&source, file, overrides)?;
    Ok((p, v))
}

/// As [`load`], with the source the problem's files are read through.
pub fn load_from(
    source: &Source,
    file: &Path,
    overrides: &[(String, f64)],
) -> Result<(Problem, Value), ProblemError> {
    load_value(source, read_json(file)?, overrides)
}

/// As [`load_from`], for a problem's JSON already read (a Python dict, a problem being edited):
/// the overrides as `--set` applies them, then typed and validated.
pub fn load_value(
    source: &Source,
    mut value: Value,
    overrides: &[(String, f64)],
) -> Result<(Problem, Value), ProblemError> {
    let name = source.name().to_string();
    // A `--set` may name a field the file leaves at its default; the typed reading decides
    // whether such a field exists.
    let mut added = Vec::new();
    let mut defaults: Option<Value> = None;
    for (path, x) in overrides {
        if paths::get_number(&value, path).is_err() {
            // The defaults of the problem as read so far (once).
            if defaults.is_none() {
                defaults = source
                    .problem(&value)
                    .ok()
                    .and_then(|p| serde_json::to_value(p).ok());
            }
            if let Some(d) = &defaults {
                paths::materialise(&mut value, d, path);
            }
        }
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
    match source.problem(&value) {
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
        Ok(p) => {
            // Dispersed numbers and design variables the file leaves at their defaults are
            // written out, so that they can be varied (the typed problem is the same).
            let mut value = value;
            let wanted: Vec<&str> = p
                .dispersions
                .iter()
                .map(|d| d.path.as_str())
                .chain(
                    p.optimise
                        .iter()
                        .flat_map(|o| o.variables.iter().map(|v| v.path.as_str())),
                )
                .filter(|w| paths::get_number(&value, w).is_err())
                .collect();
            if !wanted.is_empty() {
                if let Ok(d) = serde_json::to_value(&p) {
                    for w in wanted {
                        paths::materialise(&mut value, &d, w);
                    }
                }
            }
            let mut issues: Vec<Issue> = overrides
                .iter()
                .filter_map(|(path, _)| variation::check(&p, path, "--set"))
                .collect();
            issues.extend(source.study_issues(&p, &value));
            if issues.is_empty() {
                Ok((p, value))
            } else {
                Err(ProblemError::Invalid { file: name, issues })
            }
        }
        Err(e) => Err(e),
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
