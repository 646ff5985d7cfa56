//! `trajectory.csv` and `events.csv`.

use crate::dynamics::spherical;
use crate::flight::{Flight, Sample};
use serde::Serialize;

/// One row of `events.csv`.
#[derive(Debug, Clone, Serialize)]
pub struct EventRow {
    /// Event name.
    pub name: String,
    /// Time, s.
    pub time_s: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Ground distance from the start, m.
    pub downrange_m: f64,
    /// Planet-relative speed, m/s.
    pub speed_m_s: f64,
    /// Flight-path angle, deg.
    pub flight_path_angle_deg: f64,
    /// Heading, deg.
    pub azimuth_deg: f64,
    /// Geocentric latitude, deg.
    pub latitude_deg: f64,
    /// Longitude, deg.
    pub longitude_deg: f64,
    /// Mass after the event, kg.
    pub mass_kg: f64,
}

/// The events of a flight as rows.
pub fn event_rows(flight: &Flight) -> Vec<EventRow> {
    flight
        .events
        .iter()
        .map(|e| EventRow {
            name: e.name.clone(),
            time_s: e.time_s,
            altitude_m: e.altitude_m,
            downrange_m: e.downrange_m,
            speed_m_s: e.state[spherical::SPEED],
            flight_path_angle_deg: e.state[spherical::FPA].to_degrees(),
            azimuth_deg: e.state[spherical::HEADING].to_degrees().rem_euclid(360.0),
            latitude_deg: e.state[spherical::LAT].to_degrees(),
            longitude_deg: e.state[spherical::LON].to_degrees(),
            mass_kg: e.state[spherical::MASS],
        })
        .collect()
}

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
