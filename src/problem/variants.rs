//! Variants of one problem that differ in a few numbers (designs, dispersed samples): each is
//! written into a pooled copy of the problem tree and typed from it, so that no flight clones
//! or re-parses the tree.

use super::{paths, STUDY_SECTIONS};
use serde_json::Value;
use std::sync::Mutex;

/// A problem tree and the numbers its variants change.
pub struct Variants {
    /// The tree without its study sections: what each flight is typed from.
    base: Value,
    /// JSON pointers of the numbers.
    pointers: Vec<String>,
    /// Their dotted paths.
    paths: Vec<String>,
    /// Copies of `base` to write variants into, one per thread at work.
    scratch: Mutex<Vec<Value>>,
}

impl Variants {
    /// The variants of `value` in the numbers at `paths` (checked to name numbers by the caller).
    pub fn new(value: &Value, paths: &[String]) -> Self {
        let mut base = value.clone();
        if let Some(o) = base.as_object_mut() {
            for section in STUDY_SECTIONS {
                o.remove(*section);
            }
        }
        Variants {
            base,
            pointers: paths
                .iter()
                .map(|p| p.split('.').map(|s| format!("/{s}")).collect())
                .collect(),
            paths: paths.to_vec(),
            scratch: Mutex::new(Vec::new()),
        }
    }

    /// The tree without its study sections.
    pub fn base(&self) -> &Value {
        &self.base
    }

    /// Call `f` on the tree with the numbers `x` written in (the copy is kept for the next
    /// variant); `Err((path, value))` when one cannot be written (not a finite JSON number, or
    /// the path does not exist).
    pub fn with<R>(&self, x: &[f64], f: impl FnOnce(&Value) -> R) -> Result<R, (String, f64)> {
        let mut v = self
            .scratch
            .lock()
            .ok()
            .and_then(|mut pool| pool.pop())
            .unwrap_or_else(|| self.base.clone());
        let mut written = Ok(());
        for ((pointer, path), &xi) in self.pointers.iter().zip(&self.paths).zip(x) {
            match (paths::json_number(xi), v.pointer_mut(pointer)) {
                (Some(n), Some(slot)) => *slot = Value::Number(n),
                _ => {
                    written = Err((path.clone(), xi));
                    break;
                }
            }
        }
        let out = written.map(|()| f(&v));
        if let Ok(mut pool) = self.scratch.lock() {
            pool.push(v);
        }
        out
    }
}
