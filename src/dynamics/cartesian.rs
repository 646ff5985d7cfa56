//! The same forces in Earth-centred inertial Cartesian coordinates: r'' = g(r) + f, m' = -mdot.
//!
//! The inertial frame here is the one the Earth spins in at the constant rate Omega about its z axis
//! (see [`super::frames`]); g is the zonal field of [`crate::gravity`], written as a vector,
//! g = -g_c u_r + g_delta u_north. Free of singularities, it checks the spherical equations
//! (docs/sources/model_derivations.md §1.3) and flies through the poles.

use crate::gravity::Gravity;
use nalgebra::{SVector, Vector3};

/// The Cartesian state: x, y, z (m), vx, vy, vz (m/s), m (kg).
pub type CartesianState = SVector<f64, 7>;

/// Gravity acceleration at inertial position `r`, m/s^2.
#[inline]
pub fn gravity_vector(gravity: &Gravity, r: &Vector3<f64>) -> Vector3<f64> {
    let rn = r.norm();
    let rho = (r.x * r.x + r.y * r.y).sqrt();
    let s = r.z / rn;
    let c = rho / rn;
    let (g_c, g_d) = gravity.components_sc(rn, s, c);
    let u_r = r / rn;
    let (cl, sl) = if rho > 1e-9 {
        (r.x / rho, r.y / rho)
    } else {
        (1.0, 0.0)
    };
    let u_north = Vector3::new(-s * cl, -s * sl, c);
    u_r * (-g_c) + u_north * g_d
}

/// The state's derivative, given the non-gravitational specific force `f` (inertial axes, m/s^2).
#[inline]
pub fn derivatives(
    y: &CartesianState,
    gravity: &Gravity,
    specific_force: &Vector3<f64>,
    mass_flow_kg_s: f64,
) -> CartesianState {
    let r = Vector3::new(y[0], y[1], y[2]);
    let a = gravity_vector(gravity, &r) + specific_force;
    CartesianState::from([y[3], y[4], y[5], a.x, a.y, a.z, -mass_flow_kg_s])
}

/// The point mass's flight state in planet-fixed (Earth-centred, Earth-fixed) Cartesian axes:
/// position x, y, z (m), planet-relative velocity (m/s), mass (kg), path length (m), and the
/// body axis as an inertial unit vector, as in the spherical state (slots 6 to 10 alike).
pub type FlightState = SVector<f64, 11>;

/// Index of the position's x component; y and z follow.
pub const POS: usize = 0;
/// Index of the velocity's x component; y and z follow.
pub const VEL: usize = 3;

pub use super::rigid_body::vec3;

/// Acceleration relative to the rotating planet at planet-fixed position `r` moving at `v`
/// under gravity and the specific force `f` (planet-fixed axes): g + f - 2 w x v - w x (w x r).
#[inline]
pub fn planet_fixed_acceleration(
    gravity: &Gravity,
    omega_rad_s: f64,
    r: &Vector3<f64>,
    v: &Vector3<f64>,
    f: &Vector3<f64>,
) -> Vector3<f64> {
    let w = Vector3::new(0.0, 0.0, omega_rad_s);
    gravity_vector(gravity, r) + f - w.cross(v) * 2.0 - w.cross(&w.cross(r))
}
