//! Tewari's translational equations over a rotating, oblate Earth in the planet-fixed spherical
//! state (r, delta, l, v, phi, A), plus mass and path length.
//!
//! # Source
//! Tewari, *Atmospheric and Space Flight Dynamics* (2007), ch. 12, as re-derived and verified
//! against a Cartesian integration in `docs/sources/model_derivations.md` §1.2-1.3 (the seed paper's printed forms
//! carry OCR and transcription errors, §1.4):
//!
//! ```text
//! r'     = v sin(phi)
//! delta' = v cos(phi) cos(A) / r
//! l'     = v cos(phi) sin(A) / (r cos(delta))
//! v'     = a_v - g_c sin(phi) + g_delta cos(phi) cos(A)
//!          + Omega^2 r cos(delta) [sin(phi) cos(delta) - cos(phi) sin(delta) cos(A)]
//! phi'   = (a_n - g_c cos(phi) - g_delta sin(phi) cos(A) + (v^2/r) cos(phi) + 2 Omega v cos(delta) sin(A)
//!          + Omega^2 r cos(delta) [cos(phi) cos(delta) + sin(phi) sin(delta) cos(A)]) / v
//! A'     = (a_s - g_delta sin(A) + (v^2/r) cos^2(phi) sin(A) tan(delta)
//!          + 2 Omega v [sin(delta) cos(phi) - cos(delta) sin(phi) cos(A)]
//!          + Omega^2 r sin(delta) cos(delta) sin(A)) / (v cos(phi))
//! m'     = -mdot,    s' = v   (path length, for the launch rail)
//! ```
//!
//! # Singularities and how they are handled
//! - **v -> 0** (phi' and A' carry 1/v): on the launch rail phi and A are held (the rail supplies the
//!   normal force), so a flight starts at v = 0 without dividing by it. Off the rail, below
//!   [`MIN_TURNING_SPEED_M_S`] the direction of flight is held too; it is undefined there.
//! - **Vertical flight** (phi = 90 deg, A' carries 1/cos phi): where |cos phi| < 1e-9 the heading
//!   is held; a vertical launch keeps the rail's azimuth until the pitch-over kick tips it over.
//! - **The poles** (l' carries 1/cos delta): within 1e-9 of a pole, l' and the tan(delta) term are
//!   set to zero; a flight through a pole should use the Cartesian form.

use super::trig::sin_cos;
use crate::gravity::Gravity;
use nalgebra::SVector;

/// The spherical state: r (m), delta (rad), l (rad), v (m/s), phi (rad), A (rad), m (kg), s (m),
/// and the body axis as an inertial unit vector (x, y, z): integrated only for a stage that
/// weathercocks at a finite rate (`thrust_direction.weathercock_rate_per_s`); otherwise carried
/// unchanged and left out of the error norm.
pub type SphericalState = SVector<f64, 11>;

/// Components of the translational state (the body axis follows).
pub const TRANSLATIONAL: usize = 8;

/// Index of the geocentric radius.
pub const R: usize = 0;
/// Index of the geocentric latitude.
pub const LAT: usize = 1;
/// Index of the longitude.
pub const LON: usize = 2;
/// Index of the planet-relative speed.
pub const SPEED: usize = 3;
/// Index of the flight-path angle.
pub const FPA: usize = 4;
/// Index of the heading.
pub const HEADING: usize = 5;
/// Index of the mass.
pub const MASS: usize = 6;
/// Index of the path length.
pub const PATH: usize = 7;
/// Index of the body axis's first (inertial x) component; y and z follow.
pub const AXIS: usize = 8;

/// Below this speed off the rail, the flight direction is held (phi' = A' = 0), m/s.
pub const MIN_TURNING_SPEED_M_S: f64 = 1e-3;

/// Non-gravitational specific force resolved on the wind axes (docs/sources/model_derivations.md §1.1), m/s^2.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WindAxisForce {
    /// a_v: along the relative velocity.
    pub along_m_s2: f64,
    /// a_n: normal to v in the vertical plane, upward.
    pub normal_m_s2: f64,
    /// a_s: horizontal, to the right of v.
    pub side_m_s2: f64,
}

/// The state's derivative.
///
/// `hold_direction` freezes phi and A (the launch rail); then a vehicle at rest whose forces would
/// push it backward stays put (v' is clamped at zero while v <= 0).
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn derivatives(
    y: &SphericalState,
    gravity: &Gravity,
    omega_rad_s: f64,
    force: WindAxisForce,
    mass_flow_kg_s: f64,
    hold_direction: bool,
) -> SphericalState {
    derivatives_with_trig(
        y,
        Trig::of(y),
        gravity,
        omega_rad_s,
        force,
        mass_flow_kg_s,
        hold_direction,
    )
}

/// Sines and cosines of the state's angles, computed once per evaluation.
#[derive(Debug, Clone, Copy)]
pub struct Trig {
    /// sin, cos of the geocentric latitude.
    pub lat: (f64, f64),
    /// sin, cos of the flight-path angle.
    pub fpa: (f64, f64),
    /// sin, cos of the heading.
    pub heading: (f64, f64),
}

impl Trig {
    /// The sines and cosines of `y`'s angles.
    #[inline]
    pub fn of(y: &SphericalState) -> Self {
        Trig {
            lat: sin_cos(y[LAT]),
            fpa: sin_cos(y[FPA]),
            heading: sin_cos(y[HEADING]),
        }
    }
}

/// As [`derivatives`], with the angles' sines and cosines given.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn derivatives_with_trig(
    y: &SphericalState,
    trig: Trig,
    gravity: &Gravity,
    omega_rad_s: f64,
    force: WindAxisForce,
    mass_flow_kg_s: f64,
    hold_direction: bool,
) -> SphericalState {
    let r = y[R];
    let v = y[SPEED];
    let (sd, cd) = trig.lat;
    let (sp, cp) = trig.fpa;
    let (sa, ca) = trig.heading;
    let (g_c, g_d) = gravity.components_sc(r, sd, cd);
    let w2r = omega_rad_s * omega_rad_s * r;

    let r_dot = v * sp;
    let delta_dot = v * cp * ca / r;
    let near_pole = cd.abs() < 1e-9;
    let lon_dot = if near_pole {
        0.0
    } else {
        v * cp * sa / (r * cd)
    };
    let mut v_dot =
        force.along_m_s2 - g_c * sp + g_d * cp * ca + w2r * cd * (sp * cd - cp * sd * ca);

    let (phi_dot, a_dot) = if hold_direction {
        if v <= 0.0 && v_dot < 0.0 {
            v_dot = 0.0;
        }
        (0.0, 0.0)
    } else if v < MIN_TURNING_SPEED_M_S {
        (0.0, 0.0)
    } else {
        let phi_dot = (force.normal_m_s2 - g_c * cp - g_d * sp * ca
            + (v * v / r) * cp
            + 2.0 * omega_rad_s * v * cd * sa
            + w2r * cd * (cp * cd + sp * sd * ca))
            / v;
        let a_dot = if cp.abs() < 1e-9 {
            0.0
        } else {
            let tan_d = if near_pole { 0.0 } else { sd / cd };
            (force.side_m_s2 - g_d * sa
                + (v * v / r) * cp * cp * sa * tan_d
                + 2.0 * omega_rad_s * v * (sd * cp - cd * sp * ca)
                + w2r * sd * cd * sa)
                / (v * cp)
        };
        (phi_dot, a_dot)
    };
    SphericalState::from([
        r_dot,
        delta_dot,
        lon_dot,
        v_dot,
        phi_dot,
        a_dot,
        -mass_flow_kg_s,
        v.max(0.0),
        0.0,
        0.0,
        0.0,
    ])
}
