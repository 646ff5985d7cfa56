//! Dotted paths into a problem's JSON: `launch.elevation_deg`, `vehicle.stages.1.engines.0.burn_time_s`.
//!
//! A path names an object key or an array index at each dot. `--set` and the optimiser's design
//! variables use them; a path that does not exist, or names something other than a number, is an
//! error that says which part is wrong and what is there instead.

use serde_json::Value;
use thiserror::Error;

/// Why a path does not name a number.
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum PathError {
    /// A part of the path does not exist.
    #[error("`{path}` does not exist: {parent} has no {part} (it has {available})")]
    Missing {
        /// The whole path.
        path: String,
        /// The part that exists.
        parent: String,
        /// The part that does not.
        part: String,
        /// What is there instead.
        available: String,
    },
    /// The path exists but is not a number.
    #[error("`{path}` is {found}, not a number")]
    NotANumber {
        /// The whole path.
        path: String,
        /// What it is.
        found: String,
    },
    /// The value given is not a finite number.
    #[error("`{path}`: `{value}` is not a finite number")]
    BadValue {
        /// The whole path.
        path: String,
        /// The text given.
        value: String,
    },
    /// `PATH=VALUE` was malformed.
    #[error("`{0}` is not of the form PATH=VALUE")]
    Malformed(String),
}

fn kind(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(_) => "a boolean".into(),
        Value::Number(_) => "a number".into(),
        Value::String(s) => format!("the string \"{s}\""),
        Value::Array(a) => format!("an array of {}", a.len()),
        Value::Object(_) => "an object".into(),
    }
}

fn describe(v: &Value) -> String {
    match v {
        Value::Object(m) => {
            let keys: Vec<&str> = m.keys().map(String::as_str).collect();
            if keys.is_empty() {
                "no fields".into()
            } else {
                format!("fields {}", keys.join(", "))
            }
        }
        Value::Array(a) if a.is_empty() => "no entries".into(),
        Value::Array(a) => format!("entries 0..{}", a.len() - 1),
        other => format!("no parts: it is {}", kind(other)),
    }
}

/// The JSON pointer (RFC 6901) of a dotted path.
fn pointer(path: &str) -> String {
    path.split('.')
        .map(|p| format!("/{}", p.replace('~', "~0").replace('/', "~1")))
        .collect()
}

/// The error for a path that does not resolve: the first part that is missing, and what is there.
fn missing(root: &Value, path: &str) -> PathError {
    let mut cur = root;
    let mut parent = String::new();
    for part in path.split('.') {
        let next = match cur {
            Value::Object(m) => m.get(part),
            Value::Array(a) => part.parse::<usize>().ok().and_then(|i| a.get(i)),
            _ => None,
        };
        match next {
            Some(v) => {
                if !parent.is_empty() {
                    parent.push('.');
                }
                parent.push_str(part);
                cur = v;
            }
            None => break,
        }
    }
    let part = path
        .split('.')
        .nth(if parent.is_empty() {
            0
        } else {
            parent.split('.').count()
        })
        .unwrap_or("")
        .to_string();
    PathError::Missing {
        path: path.into(),
        parent: if parent.is_empty() {
            "the problem".into()
        } else {
            format!("`{parent}`")
        },
        part: format!("`{part}`"),
        available: describe(cur),
    }
}

/// A JSON number; whole numbers are written as integers, so that integer fields (step counts)
/// still read.
pub fn json_number(value: f64) -> Option<serde_json::Number> {
    if value.fract() == 0.0 && value.abs() < 9.0e15 {
        Some(serde_json::Number::from(value as i64))
    } else {
        serde_json::Number::from_f64(value)
    }
}

/// The number at `path`.
pub fn get_number(root: &Value, path: &str) -> Result<f64, PathError> {
    let v = root
        .pointer(&pointer(path))
        .ok_or_else(|| missing(root, path))?;
    v.as_f64().ok_or_else(|| PathError::NotANumber {
        path: path.into(),
        found: kind(v),
    })
}

/// Set the number at `path` (which must exist and hold a number) to `value`.
pub fn set_number(root: &mut Value, path: &str, value: f64) -> Result<(), PathError> {
    if !value.is_finite() {
        return Err(PathError::BadValue {
            path: path.into(),
            value: value.to_string(),
        });
    }
    if root.pointer(&pointer(path)).is_none() {
        return Err(missing(root, path));
    }
    let v = root
        .pointer_mut(&pointer(path))
        .ok_or_else(|| PathError::Malformed(path.into()))?;
    if !v.is_number() {
        return Err(PathError::NotANumber {
            path: path.into(),
            found: kind(v),
        });
    }
    *v = json_number(value)
        .map(Value::Number)
        .ok_or_else(|| PathError::BadValue {
            path: path.into(),
            value: value.to_string(),
        })?;
    Ok(())
}

/// The object that holds the last part of `path` (`None`: there is none), and that part.
fn holder<'a, 'p>(
    root: &'a mut Value,
    path: &'p str,
) -> (Option<&'a mut serde_json::Map<String, Value>>, &'p str) {
    let (parent, last) = match path.rsplit_once('.') {
        Some((p, l)) => (Some(p), l),
        None => (None, path),
    };
    let target = match parent {
        Some(p) => root.pointer_mut(&pointer(p)),
        None => Some(root),
    };
    (target.and_then(Value::as_object_mut), last)
}

/// As [`set_number`], but a missing last part under an existing object is added (a field left at
/// its default in the file, such as `stop.coast_orbits`). Returns whether it was added; the typed
/// reading that follows rejects a key the format does not know.
pub fn set_or_add_number(root: &mut Value, path: &str, value: f64) -> Result<bool, PathError> {
    match set_number(root, path, value) {
        Ok(()) => Ok(false),
        Err(e @ PathError::Missing { .. }) => {
            let (holder, last) = holder(root, path);
            match holder {
                Some(obj) if !obj.contains_key(last) => {
                    obj.insert(
                        last.to_string(),
                        Value::Number(json_number(value).ok_or(e)?),
                    );
                    Ok(true)
                }
                _ => Err(e),
            }
        }
        Err(e) => Err(e),
    }
}

/// Set the value at `path` to any JSON value: an existing field, array element or the last part
/// under an existing object (added). Returns whether it was added; the typed reading that follows
/// rejects what the format does not know.
pub fn set_or_add_value(root: &mut Value, path: &str, value: Value) -> Result<bool, PathError> {
    if path.is_empty() {
        return Err(PathError::Malformed(path.into()));
    }
    if let Some(v) = root.pointer_mut(&pointer(path)) {
        *v = value;
        return Ok(false);
    }
    let e = missing(root, path);
    match holder(root, path).0 {
        Some(obj) => {
            let last = path.rsplit_once('.').map_or(path, |(_, l)| l);
            obj.insert(last.to_string(), value);
            Ok(true)
        }
        None => Err(e),
    }
}

/// Write into `root` the part of `defaults` (the typed problem written out, every default in
/// it) that `path` needs and `root` leaves out: the first missing object on the way, whole. So a
/// field the file leaves at its default (`stop.coast_orbits` in a file without `stop`) can be
/// set and dispersed like one written out. Whether anything was written.
pub fn materialise(root: &mut Value, defaults: &Value, path: &str) -> bool {
    let mut here = root;
    let mut def = defaults;
    for part in path.split('.') {
        let (next_here, next_def) = match (here, def) {
            (Value::Object(o), Value::Object(d)) => {
                if !o.contains_key(part) {
                    return match d.get(part) {
                        Some(sub) => {
                            o.insert(part.to_string(), sub.clone());
                            true
                        }
                        None => false,
                    };
                }
                match (o.get_mut(part), d.get(part)) {
                    (Some(h), Some(dd)) => (h, dd),
                    _ => return false,
                }
            }
            (Value::Array(a), Value::Array(d)) => match part.parse::<usize>() {
                Ok(i) if i < a.len() && i < d.len() => (&mut a[i], &d[i]),
                _ => return false,
            },
            _ => return false,
        };
        here = next_here;
        def = next_def;
    }
    false
}

/// Parse `PATH=VALUE`.
pub fn parse_assignment(text: &str) -> Result<(String, f64), PathError> {
    let (path, value) = text
        .split_once('=')
        .ok_or_else(|| PathError::Malformed(text.into()))?;
    let path = path.trim();
    if path.is_empty() {
        return Err(PathError::Malformed(text.into()));
    }
    let x: f64 = value.trim().parse().map_err(|_| PathError::BadValue {
        path: path.into(),
        value: value.trim().into(),
    })?;
    if !x.is_finite() {
        return Err(PathError::BadValue {
            path: path.into(),
            value: value.trim().into(),
        });
    }
    Ok((path.to_string(), x))
}
