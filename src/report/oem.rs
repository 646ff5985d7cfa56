//! `ephemeris.oem`: the flight's inertial ephemeris as a CCSDS Orbit Ephemeris Message (CCSDS
//! 502.0-B-3, *Orbit Data Messages*, the KVN form): one header, one metadata block, and a line
//! per recorded time, `epoch x y z x_dot y_dot z_dot` in km and km/s, in EME2000 (J2000) axes
//! about the Earth, times in UTC. It opens in GMAT, STK, Orekit and most orbit tools.
//!
//! The states are the trajectory's samples (the output grid and the events), turned into the
//! inertial J2000 frame as the summary's final state is; a sample at a time already written (an
//! event on the grid) is left out, since the message's times must increase. `CREATION_DATE` is
//! the ephemeris's start, so that the same problem gives the same bytes.

use crate::dynamics::spherical::{self, SphericalState};
use crate::flight::{Flight, Sample};

/// The time `t_s` after the flight's epoch, as the message writes it (microseconds).
fn time(flight: &Flight, t_s: f64) -> String {
    let at =
        flight.model.frames.epoch_utc + chrono::Duration::nanoseconds((t_s * 1e9).round() as i64);
    at.format("%Y-%m-%dT%H:%M:%S%.6f").to_string()
}

/// The spherical state of a sample (its Earth-relative speed and angles).
fn state_of(x: &Sample) -> SphericalState {
    let mut y = SphericalState::zeros();
    y[spherical::R] = x.radius_m;
    y[spherical::LAT] = x.geocentric_latitude_deg.to_radians();
    y[spherical::LON] = x.longitude_deg.to_radians();
    y[spherical::SPEED] = x.speed_m_s;
    y[spherical::FPA] = x.flight_path_angle_deg.to_radians();
    y[spherical::HEADING] = x.azimuth_deg.to_radians();
    y[spherical::MASS] = x.mass_kg;
    y
}

/// The message for a flight about the Earth with recorded samples (`None` without any, and for
/// a benchmark planet: its inertial axes are not EME2000 and its centre is not the Earth, which
/// no frame the message can name would say truly).
pub fn oem(name: &str, flight: &Flight) -> Option<String> {
    if flight.model.frames.planet {
        return None;
    }
    let samples = &flight.tracker.samples;
    let (first, last) = (samples.first()?, samples.last()?);
    let object = name.replace(['\n', '\r'], " ");
    let mut out = String::new();
    out.push_str("CCSDS_OEM_VERS = 2.0\n");
    out.push_str(&format!("CREATION_DATE = {}\n", time(flight, first.time_s)));
    out.push_str("ORIGINATOR = ascent\n\n");
    out.push_str("META_START\n");
    out.push_str(&format!("OBJECT_NAME = {object}\n"));
    out.push_str("OBJECT_ID = ascent-flight\n");
    out.push_str("CENTER_NAME = EARTH\n");
    out.push_str("REF_FRAME = EME2000\n");
    out.push_str("TIME_SYSTEM = UTC\n");
    out.push_str(&format!("START_TIME = {}\n", time(flight, first.time_s)));
    out.push_str(&format!("STOP_TIME = {}\n", time(flight, last.time_s)));
    out.push_str("META_STOP\n\n");
    out.push_str("COMMENT positions km, velocities km/s; the vehicle's centre of mass\n");
    let mut previous = f64::NEG_INFINITY;
    for x in samples {
        let stamp = time(flight, x.time_s);
        if x.time_s <= previous || (x.time_s - previous) < 1e-6 {
            continue;
        }
        previous = x.time_s;
        let c = flight.model.j2000(x.time_s, &state_of(x));
        let (p, v) = (c.position_m / 1e3, c.velocity_m_s / 1e3);
        out.push_str(&format!(
            "{stamp} {:.6} {:.6} {:.6} {:.9} {:.9} {:.9}\n",
            p.x, p.y, p.z, v.x, v.y, v.z
        ));
    }
    Some(out)
}
