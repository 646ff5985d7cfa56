//! `trajectory.csv` and `events.csv`.

use crate::flight::Sample;
use serde::Serialize;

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

/// `trajectory.csv`.
pub fn trajectory_csv(samples: &[Sample]) -> Result<Vec<u8>, csv::Error> {
    csv_bytes(samples)
}
