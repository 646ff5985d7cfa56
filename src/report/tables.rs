//! `trajectory.csv` and `events.csv`.

use crate::flight::six::AttitudeSample;
use crate::flight::Sample;
use serde::Serialize;

mod erased {
    /// A row serialised to a JSON object (so rows of two types can be written side by side).
    pub trait Json {
        fn value(&self) -> serde_json::Result<serde_json::Value>;
    }
    impl<T: serde::Serialize> Json for T {
        fn value(&self) -> serde_json::Result<serde_json::Value> {
            serde_json::to_value(self)
        }
    }
}

pub use crate::flight::summary::{event_rows, EventRow};

/// CSV text of serialisable rows (header from the field names).
pub fn csv_bytes<T: Serialize>(rows: &[T]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    w.into_inner()
        .map_err(|e| csv::Error::from(std::io::Error::other(e.to_string())))
}

/// The columns of `trajectory.csv` that describe the air: left out of a flight that met none.
pub const AIR_COLUMNS: [&str; 8] = [
    "drag_n",
    "mach",
    "dynamic_pressure_pa",
    "pressure_pa",
    "temperature_k",
    "density_kg_m3",
    "speed_of_sound_m_s",
    "axial_load_g",
];

/// The trajectory as a table: its column names and one row of values per sample (what
/// `trajectory.csv` writes, and the Python package's columns): every field of [`Sample`], then
/// those of its [`AttitudeSample`] in a 6-DOF flight (`attitude` one per sample; empty for the
/// point mass); with `air` false (a flight that met no air) the air's columns are left out,
/// except the axial load (thrust acts in vacuum too).
pub fn trajectory_table(
    samples: &[Sample],
    attitude: &[AttitudeSample],
    air: bool,
) -> serde_json::Result<(Vec<String>, Vec<Vec<serde_json::Value>>)> {
    let keep = |name: &str| air || name == "axial_load_g" || !AIR_COLUMNS.contains(&name);
    let mut header = Vec::new();
    let mut rows = Vec::with_capacity(samples.len());
    for (i, sample) in samples.iter().enumerate() {
        let v = erased::Json::value(sample)?;
        let a = match attitude.get(i) {
            Some(a) => Some(erased::Json::value(a)?),
            None => None,
        };
        let fields: Vec<(&String, &serde_json::Value)> = v
            .as_object()
            .into_iter()
            .flatten()
            .filter(|(k, _)| keep(k))
            .chain(a.as_ref().and_then(|a| a.as_object()).into_iter().flatten())
            .collect();
        if header.is_empty() {
            header = fields.iter().map(|f| f.0.clone()).collect();
        }
        rows.push(fields.into_iter().map(|f| f.1.clone()).collect());
    }
    Ok((header, rows))
}

/// `trajectory.csv`: the [`trajectory_table`], one line per sample.
pub fn trajectory_csv(
    samples: &[Sample],
    attitude: &[AttitudeSample],
    air: bool,
) -> Result<Vec<u8>, csv::Error> {
    if air && attitude.is_empty() {
        return csv_bytes(samples);
    }
    let (header, rows) = trajectory_table(samples, attitude, air)
        .map_err(|e| csv::Error::from(std::io::Error::other(e.to_string())))?;
    let mut w = csv::Writer::from_writer(Vec::new());
    if !rows.is_empty() {
        w.write_record(&header)?;
    }
    for row in &rows {
        w.write_record(row.iter().map(|x| x.to_string()))?;
    }
    w.into_inner()
        .map_err(|e| csv::Error::from(std::io::Error::other(e.to_string())))
}
