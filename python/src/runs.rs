//! `simulate` and its `Flight`.

use crate::errors;
use crate::problem::Problem;
use ascent::commands::FlightRecord;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use serde_json::Value;
use std::path::PathBuf;

/// A flown problem: what `ascent simulate` writes comes from it.
#[pyclass(module = "ascent._ascent", name = "Flight", frozen)]
pub struct Flight {
    pub record: FlightRecord,
}

/// Encoding a record for Python cannot fail on the library's own types; if it ever does, say so.
fn encode(e: impl std::fmt::Display) -> PyErr {
    errors::RunError::new_err(format!("cannot encode the outputs: {e}"))
}

/// A column of the trajectory: its name, its kind (`i` 64-bit integers, `f` doubles; NaN where
/// a value is missing or not finite) and its values as little-endian bytes.
type Column = (String, char, Vec<u8>);

fn column(name: &str, values: &[&Value]) -> Column {
    let integer = values.iter().all(|v| v.is_i64());
    let mut bytes = Vec::with_capacity(8 * values.len());
    for v in values {
        if integer {
            bytes.extend_from_slice(&v.as_i64().unwrap_or(0).to_le_bytes());
        } else {
            bytes.extend_from_slice(&v.as_f64().unwrap_or(f64::NAN).to_le_bytes());
        }
    }
    (name.to_string(), if integer { 'i' } else { 'f' }, bytes)
}

#[pymethods]
impl Flight {
    /// How the flight ended (`impact`, `orbit`, `time_limit`, ...).
    #[getter]
    fn status(&self) -> &'static str {
        self.record.flight.status.as_str()
    }

    /// Why, for a flight that failed.
    #[getter]
    fn message(&self) -> Option<String> {
        self.record.flight.message.clone()
    }

    /// `summary.json`'s text.
    fn summary_json(&self) -> PyResult<String> {
        let bytes = ascent::report::json_bytes(&self.record.summary()).map_err(encode)?;
        String::from_utf8(bytes).map_err(encode)
    }

    /// The events (`events.csv`'s rows) as JSON text.
    fn events_json(&self) -> PyResult<String> {
        let rows = ascent::report::tables::event_rows(&self.record.flight);
        serde_json::to_string(&rows).map_err(encode)
    }

    /// `trajectory.csv`'s columns, as (name, kind, bytes) triples.
    fn trajectory_columns<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Vec<(String, char, Bound<'py, PyBytes>)>> {
        let f = &self.record.flight;
        let air = ascent::report::plots::has_air(f);
        let (header, rows) = py
            .detach(|| {
                ascent::report::tables::trajectory_table(
                    &f.tracker.samples,
                    &f.tracker.attitude,
                    air,
                )
            })
            .map_err(encode)?;
        Ok(header
            .iter()
            .enumerate()
            .map(|(k, name)| {
                let values: Vec<&Value> = rows
                    .iter()
                    .map(|r| r.get(k).unwrap_or(&Value::Null))
                    .collect();
                let (n, kind, bytes) = column(name, &values);
                (n, kind, PyBytes::new(py, &bytes))
            })
            .collect())
    }

    /// Write what `ascent simulate` writes into `folder`; the names of the files written.
    fn to_files(&self, py: Python<'_>, folder: PathBuf) -> PyResult<Vec<String>> {
        write(py, || self.record.outputs().map(|(o, _)| o), folder)
    }

    fn __repr__(&self) -> String {
        format!(
            "Flight({:?}: {}, {:.3} s)",
            self.record.name,
            self.status(),
            self.record.flight.final_time_s
        )
    }
}

/// Make a set of outputs (detached) and write it into `folder`; the names written.
pub fn write(
    py: Python<'_>,
    make: impl FnOnce() -> Result<ascent::report::OutputSet, ascent::commands::CommandError> + Send,
    folder: PathBuf,
) -> PyResult<Vec<String>> {
    let written = py.detach(|| {
        let outputs = make()?;
        let names: Vec<String> = outputs.names().map(String::from).collect();
        ascent::commands::commit(outputs, &folder)?;
        Ok(names)
    });
    written.map_err(|e| errors::from_command(py, e))
}

/// Fly a problem (detached from the interpreter) as `ascent simulate` flies it.
#[pyfunction]
pub fn simulate(py: Python<'_>, problem: &Problem) -> PyResult<Flight> {
    let p = problem;
    let record = py.detach(|| {
        ascent::commands::fly_problem(
            &p.source,
            &p.typed,
            &p.value,
            &p.overrides,
            p.warnings.clone(),
        )
    });
    record
        .map(|record| Flight { record })
        .map_err(|e| errors::from_command(py, e))
}

/// The median time, in seconds, of `n` flights of `problem` as `simulate` flies them, timed
/// inside Rust: the reference the package's overhead is measured against (its tests).
#[pyfunction]
pub fn _simulate_median_s(py: Python<'_>, problem: &Problem, n: usize) -> PyResult<f64> {
    let p = problem;
    let times = py.detach(|| {
        (0..n.max(1))
            .map(|_| {
                let started = std::time::Instant::now();
                let flown = ascent::commands::fly_problem(
                    &p.source,
                    &p.typed,
                    &p.value,
                    &p.overrides,
                    p.warnings.clone(),
                )
                .map(drop);
                flown.map(|()| started.elapsed().as_secs_f64())
            })
            .collect::<Result<Vec<f64>, _>>()
    });
    let mut times = times.map_err(|e| errors::from_command(py, e))?;
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}
