//! Osculating Keplerian elements from an inertial state, and back.
//!
//! # Source
//! Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed., Algorithm 9 (RV2COE) and
//! Algorithm 10 (COE2RV). Perigee and apogee altitudes are r_p - Re and r_a - Re above the
//! equatorial radius Re = 6,378,137 m.

use crate::earth::EQUATORIAL_RADIUS_M;
use nalgebra::Vector3;
use serde::Serialize;
use std::f64::consts::TAU;

/// Osculating elements. Angles in radians.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Elements {
    /// Semi-major axis, m (negative for a hyperbola).
    pub semi_major_axis_m: f64,
    /// Eccentricity.
    pub eccentricity: f64,
    /// Inclination, rad.
    pub inclination_rad: f64,
    /// Right ascension of the ascending node, rad.
    pub raan_rad: f64,
    /// Argument of perigee, rad.
    pub arg_perigee_rad: f64,
    /// True anomaly, rad.
    pub true_anomaly_rad: f64,
}

impl Elements {
    /// Perigee radius a (1 - e), m.
    pub fn perigee_radius_m(&self) -> f64 {
        self.semi_major_axis_m * (1.0 - self.eccentricity)
    }
    /// Apogee radius a (1 + e), m (infinite when e >= 1).
    pub fn apogee_radius_m(&self) -> f64 {
        if self.eccentricity >= 1.0 {
            f64::INFINITY
        } else {
            self.semi_major_axis_m * (1.0 + self.eccentricity)
        }
    }
    /// Perigee altitude above the equatorial radius, m.
    pub fn perigee_altitude_m(&self) -> f64 {
        self.perigee_radius_m() - EQUATORIAL_RADIUS_M
    }
    /// Apogee altitude above the equatorial radius, m.
    pub fn apogee_altitude_m(&self) -> f64 {
        self.apogee_radius_m() - EQUATORIAL_RADIUS_M
    }
    /// Period 2 pi sqrt(a^3/mu), s.
    pub fn period_s(&self, mu: f64) -> f64 {
        TAU * (self.semi_major_axis_m.powi(3) / mu).sqrt()
    }
}

/// Elements from position (m) and velocity (m/s).
pub fn elements_from_state(r: &Vector3<f64>, v: &Vector3<f64>, mu: f64) -> Elements {
    let rn = r.norm();
    let vn2 = v.norm_squared();
    let h = r.cross(v);
    let hn = h.norm();
    let node = Vector3::z().cross(&h);
    let nn = node.norm();
    let e_vec = (r * (vn2 - mu / rn) - v * r.dot(v)) / mu;
    let e = e_vec.norm();
    let energy = vn2 / 2.0 - mu / rn;
    let a = -mu / (2.0 * energy);
    let inc = (h.z / hn).clamp(-1.0, 1.0).acos();
    let angle = |x: f64| x.clamp(-1.0, 1.0).acos();
    // Equatorial orbits have no node: measure from the x axis. Circular ones no perigee: from the node.
    let raan = if nn > 1e-12 * hn {
        let o = angle(node.x / nn);
        if node.y < 0.0 {
            TAU - o
        } else {
            o
        }
    } else {
        0.0
    };
    let reference = if nn > 1e-12 * hn {
        node / nn
    } else {
        Vector3::x()
    };
    let argp = if e > 1e-11 {
        let w = angle(reference.dot(&e_vec) / e);
        if e_vec.dot(&h.cross(&reference)) < 0.0 {
            TAU - w
        } else {
            w
        }
    } else {
        0.0
    };
    let from = if e > 1e-11 { e_vec / e } else { reference };
    let nu = {
        let x = angle(from.dot(r) / rn);
        if r.dot(&h.cross(&from)) < 0.0 {
            TAU - x
        } else {
            x
        }
    };
    Elements {
        semi_major_axis_m: a,
        eccentricity: e,
        inclination_rad: inc,
        raan_rad: raan,
        arg_perigee_rad: argp,
        true_anomaly_rad: nu,
    }
}

/// Position (m) and velocity (m/s) from elements (elliptic orbits).
pub fn state_from_elements(el: &Elements, mu: f64) -> (Vector3<f64>, Vector3<f64>) {
    let p = el.semi_major_axis_m * (1.0 - el.eccentricity * el.eccentricity);
    let (sn, cn) = el.true_anomaly_rad.sin_cos();
    let r_pf = Vector3::new(cn, sn, 0.0) * (p / (1.0 + el.eccentricity * cn));
    let v_pf = Vector3::new(-sn, el.eccentricity + cn, 0.0) * (mu / p).sqrt();
    let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), el.raan_rad)
        * nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), el.inclination_rad)
        * nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), el.arg_perigee_rad);
    (rot * r_pf, rot * v_pf)
}
