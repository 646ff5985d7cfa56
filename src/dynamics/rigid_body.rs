//! The six-degree-of-freedom state and the rigid body's rotational equations: quaternion
//! kinematics and Euler's equations for a body that loses mass through a nozzle.
//!
//! # Frames and conventions (written once, here)
//! - **ECEF**: the Earth-fixed frame that turns with the Earth at Omega about its z axis; the
//!   6-DOF position and velocity are the centre of mass's, in ECEF axes, the velocity relative
//!   to the Earth. Cartesian, so a flight from rest, straight up or over a pole has no
//!   singularity; the spherical quantities (radius, latitudes, speed, flight-path angle,
//!   heading) are outputs.
//! - **Body axes**: x forward along the vehicle's axis (toward the nose), y to the right, z
//!   completing the right-handed set ("down" when y is horizontal); for a body that is not a
//!   rocket (the NASA brick) its principal axes as the source gives them.
//! - **Quaternion** `q_body_to_ecef`: Hamilton, scalar first (w, x, y, z), v_ecef = q v_body q*.
//!   It is integrated freely and normalised wherever it is used; the flight renormalises the
//!   state at every phase boundary (its drift is tested: `tests/six_dof.rs`).
//! - **Body rates** omega: the body's angular velocity relative to inertial space, body axes
//!   (p roll, q pitch, r yaw), as NASA's check-cases give them. The attitude turns relative to
//!   the Earth at omega - C_be Omega_e.
//! - **Euler angles** (outputs and given attitudes): yaw psi, pitch theta, roll phi, the 3-2-1
//!   sequence from the local geodetic north-east-down frame to the body: C_nb = Rz(psi) Ry(theta)
//!   Rx(phi).
//!
//! # Equations
//! ```text
//! q'     = 1/2 q (0, omega - C_be Omega_e)
//! I w'   = M - w x (I w) - I' w - mdot [r_e x (w x r_e)]
//! ```
//! The rotational equation is Eke's for a variable-mass body about its instantaneous centre of
//! mass (F. O. Eke and T. C. Mao, "On the dynamics of variable mass systems", Int. J. Mech. Eng.
//! Educ. 30 (2002); A. Nanjangud and F. O. Eke, arXiv:1612.00884), keeping the two terms that do
//! not vanish for an axisymmetric jet without swirl: the inertia's own rate I' (negative while
//! propellant burns: anti-damping) and the momentum flux through the nozzle exit at r_e from the
//! centre of mass (jet damping, mdot > 0 the flow out). For a transverse rate the two together
//! damp when l_e^2 exceeds the rate of the transverse inertia per unit mass burnt, the classical
//! condition.
//!
//! About the axis the no-whirl assumption is dropped: gas leaves the burning surface with that
//! surface's swirl and, in the short time it spends in the chamber, keeps its angular momentum to
//! the exit (a free vortex), so the exhaust carries away the burnt propellant's own angular
//! momentum and the roll equation has no I'xx p term (Ixx p' = M_x). The no-whirl form
//! (Nanjangud, "Variable-mass systems", axisymmetric chapter, eq. 13: J w3' = -(J' - mdot R^2/2)
//! w3, whose author calls the assumption unrealistic) would spin a stage whose Ixx falls to a
//! seventh up about sevenfold; spun solid stages fly through their burns at nearly their spin-up
//! rate. The transverse rows keep both terms (the assumption is defended for the transverse
//! rates: Wang and Eke, J. Appl. Mech. 62, 1995, as cited there).

use nalgebra::{Matrix3, Quaternion, SVector, UnitQuaternion, Vector3};

/// The 6-DOF state: ECEF position (m) and velocity relative to the Earth (m/s), the quaternion
/// body to ECEF (w, x, y, z), body rates relative to inertial space (rad/s, body axes), mass
/// (kg) and path length (m, for the launch rail).
pub type SixState = SVector<f64, 15>;

/// Index of the ECEF position's x; y and z follow.
pub const POS: usize = 0;
/// Index of the ECEF velocity's x.
pub const VEL: usize = 3;
/// Index of the quaternion's scalar part; x, y, z follow.
pub const QUAT: usize = 6;
/// Index of the roll rate p; q and r follow.
pub const RATES: usize = 10;
/// Index of the mass.
pub const MASS: usize = 13;
/// Index of the path length.
pub const PATH: usize = 14;

/// A 3-vector of a state (of any length) from index `i`.
#[inline]
pub fn vec3<const N: usize>(y: &nalgebra::SVector<f64, N>, i: usize) -> Vector3<f64> {
    Vector3::new(y[i], y[i + 1], y[i + 2])
}

/// Write a 3-vector into the state from index `i`.
#[inline]
pub fn set_vec3(y: &mut SixState, i: usize, v: &Vector3<f64>) {
    y[i] = v.x;
    y[i + 1] = v.y;
    y[i + 2] = v.z;
}

/// The state's attitude, normalised.
#[inline]
pub fn attitude(y: &SixState) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(
        y[QUAT],
        y[QUAT + 1],
        y[QUAT + 2],
        y[QUAT + 3],
    ))
}

/// Write an attitude into the state.
#[inline]
pub fn set_attitude(y: &mut SixState, q: &UnitQuaternion<f64>) {
    let c = q.quaternion();
    y[QUAT] = c.w;
    y[QUAT + 1] = c.i;
    y[QUAT + 2] = c.j;
    y[QUAT + 3] = c.k;
}

/// Despun axes: a state whose quaternion and rates are those of axes that turn with the body's
/// spin, q = q_s (x) r(phi) and w = R(phi)^T w_s, r(phi) the roll by phi about body x. A body
/// spinning at about the axes' rate `rate` (phi = rate (t - t0)) changes slowly in them, so an
/// integrator need not follow every turn; the change of variables is exact (any inertia).
/// The body's state from the despun one at roll `phi`.
pub fn despun_to_body(y: &SixState, phi: f64) -> SixState {
    let r = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), phi);
    let qs = Quaternion::new(y[QUAT], y[QUAT + 1], y[QUAT + 2], y[QUAT + 3]);
    let qb = qs * r.quaternion();
    let mut out = *y;
    out[QUAT] = qb.w;
    out[QUAT + 1] = qb.i;
    out[QUAT + 2] = qb.j;
    out[QUAT + 3] = qb.k;
    set_vec3(&mut out, RATES, &(r.inverse() * vec3(y, RATES)));
    out
}

/// The despun state's rate from the body's rate `dy_body` (at the same instant, roll `phi`,
/// axes turning at `rate`): q_s' = q_b' (x) r^-1 - 1/2 q_s (x) (0, rate, 0, 0) and
/// w_s' = R w_b' + rate e_x x w_s; the rest as the body's.
pub fn despun_rate(y: &SixState, dy_body: &SixState, phi: f64, rate: f64) -> SixState {
    let r = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), phi);
    let qs = Quaternion::new(y[QUAT], y[QUAT + 1], y[QUAT + 2], y[QUAT + 3]);
    let dqb = Quaternion::new(
        dy_body[QUAT],
        dy_body[QUAT + 1],
        dy_body[QUAT + 2],
        dy_body[QUAT + 3],
    );
    let dqs = dqb * r.inverse().quaternion() - qs * Quaternion::new(0.0, 0.5 * rate, 0.0, 0.0);
    let mut out = *dy_body;
    out[QUAT] = dqs.w;
    out[QUAT + 1] = dqs.i;
    out[QUAT + 2] = dqs.j;
    out[QUAT + 3] = dqs.k;
    let ws = vec3(y, RATES);
    let dws = r * vec3(dy_body, RATES) + Vector3::new(rate, 0.0, 0.0).cross(&ws);
    set_vec3(&mut out, RATES, &dws);
    out
}

/// The norm of the state's (unnormalised) quaternion.
#[inline]
pub fn quaternion_norm(y: &SixState) -> f64 {
    (y[QUAT] * y[QUAT]
        + y[QUAT + 1] * y[QUAT + 1]
        + y[QUAT + 2] * y[QUAT + 2]
        + y[QUAT + 3] * y[QUAT + 3])
        .sqrt()
}

/// The time derivative of unit quaternion `q` (body to ECEF) for a body turning at
/// `omega_rel_body` relative to ECEF, body axes: q' = 1/2 q (0, w). Returned as (w, x, y, z).
#[inline]
pub fn quaternion_rate(q: &UnitQuaternion<f64>, omega_rel_body: &Vector3<f64>) -> [f64; 4] {
    let w = Quaternion::new(0.0, omega_rel_body.x, omega_rel_body.y, omega_rel_body.z);
    let d = q.quaternion() * w * 0.5;
    [d.w, d.i, d.j, d.k]
}

/// The body's angular acceleration from Euler's equation for a variable-mass body (module
/// docs): I w' = M - w x (I w) - I' w - mdot [r_e x (w x r_e)], without I'xx p in roll.
///
/// **Units:** kg m^2, kg m^2/s, rad/s, N m, kg/s, m.
#[inline]
pub fn angular_acceleration(
    inertia: &Matrix3<f64>,
    inertia_rate: &Matrix3<f64>,
    omega: &Vector3<f64>,
    moment: &Vector3<f64>,
    mass_flow_kg_s: f64,
    nozzle_from_cg: &Vector3<f64>,
) -> Vector3<f64> {
    let jet = nozzle_from_cg.cross(&omega.cross(nozzle_from_cg)) * mass_flow_kg_s;
    let mut changing = inertia_rate * omega;
    // The exhaust's swirl carries the burnt propellant's roll angular momentum (module docs).
    changing.x -= inertia_rate.m11 * omega.x;
    let rhs = moment - omega.cross(&(inertia * omega)) - changing - jet;
    solve3(inertia, &rhs)
}

/// `a^-1 b` for a symmetric positive-definite 3x3 inertia (a division per axis for a diagonal
/// tensor, the inverse otherwise).
#[inline]
fn solve3(a: &Matrix3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    if a.m12 == 0.0 && a.m13 == 0.0 && a.m23 == 0.0 && a.m21 == 0.0 && a.m31 == 0.0 && a.m32 == 0.0
    {
        return Vector3::new(b.x / a.m11, b.y / a.m22, b.z / a.m33);
    }
    a.try_inverse()
        .map_or_else(|| Vector3::repeat(f64::NAN), |inv| inv * b)
}

/// The local geodetic north-east-down axes at geodetic latitude `phi` and longitude `lambda`,
/// as the columns of the matrix C_en (NED components to ECEF).
pub fn ned_to_ecef(geodetic_latitude_rad: f64, longitude_rad: f64) -> Matrix3<f64> {
    let (sp, cp) = geodetic_latitude_rad.sin_cos();
    let (sl, cl) = longitude_rad.sin_cos();
    let north = Vector3::new(-sp * cl, -sp * sl, cp);
    let east = Vector3::new(-sl, cl, 0.0);
    let down = Vector3::new(-cp * cl, -cp * sl, -sp);
    Matrix3::from_columns(&[north, east, down])
}

/// The 3-2-1 Euler angles (yaw, pitch, roll), rad, of the rotation `c_nb` (body to NED).
pub fn euler_321_rad(c_nb: &Matrix3<f64>) -> (f64, f64, f64) {
    let pitch = (-c_nb.m31).clamp(-1.0, 1.0).asin();
    let yaw = c_nb.m21.atan2(c_nb.m11);
    let roll = c_nb.m32.atan2(c_nb.m33);
    (yaw, pitch, roll)
}

/// The rotation body to NED of 3-2-1 Euler angles: C_nb = Rz(yaw) Ry(pitch) Rx(roll).
pub fn from_euler_321(yaw_rad: f64, pitch_rad: f64, roll_rad: f64) -> Matrix3<f64> {
    let z = Matrix3::from(nalgebra::Rotation3::from_axis_angle(
        &Vector3::z_axis(),
        yaw_rad,
    ));
    let y = Matrix3::from(nalgebra::Rotation3::from_axis_angle(
        &Vector3::y_axis(),
        pitch_rad,
    ));
    let x = Matrix3::from(nalgebra::Rotation3::from_axis_angle(
        &Vector3::x_axis(),
        roll_rad,
    ));
    z * y * x
}

/// The unit quaternion of a rotation matrix (orthonormal by construction: no iterative fit,
/// which can miss half-turns).
pub fn quaternion_of(c: &Matrix3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(*c))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_despun_rate_is_the_rate_of_the_despun_state() {
        // y_s(t) = despun(y_b(t)) along a body motion y_b(t) = y_b0 + t dy_b: the despun
        // state's derivative by central differences against despun_rate.
        let mut yb = SixState::zeros();
        let q = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
        set_attitude(&mut yb, &q);
        set_vec3(&mut yb, RATES, &Vector3::new(12.0, 0.3, -0.2));
        let mut dyb = SixState::zeros();
        let dq = quaternion_rate(&q, &Vector3::new(12.0, 0.3, -0.2));
        for (k, d) in dq.iter().enumerate() {
            dyb[QUAT + k] = *d;
        }
        set_vec3(&mut dyb, RATES, &Vector3::new(0.1, -0.4, 0.25));
        let (t0, rate) = (0.7, 11.5);
        // The despun state of a body state at t: the inverse turn.
        let despun = |y: &SixState, t: f64| despun_to_body(y, -rate * (t - t0));
        let at = |t: f64| despun(&(yb + dyb * t), t);
        let h = 1e-5;
        let fd = (at(h) - at(-h)) / (2.0 * h);
        let ys = at(0.0);
        let analytic = despun_rate(&ys, &dyb, rate * (0.0 - t0), rate);
        for i in QUAT..QUAT + 7 {
            assert!(
                (fd[i] - analytic[i]).abs() < 1e-8,
                "{i}: {} {}",
                fd[i],
                analytic[i]
            );
        }
        // And back: the body's state again.
        let back = despun_to_body(&ys, rate * (0.0 - t0));
        assert!((back - yb).norm() < 1e-14);
    }

    #[test]
    fn a_burning_spinner_keeps_its_spin_and_its_transverse_rate_follows_the_classical_condition() {
        // Ixx falling at 2 kg m^2/s, Iyy at 10: the roll rate holds (free vortex); the pitch rate
        // changes at -(I'yy + mdot le^2) q / Iyy (anti-damping against jet damping).
        let inertia = Matrix3::from_diagonal(&Vector3::new(10.0, 200.0, 200.0));
        let rate = Matrix3::from_diagonal(&Vector3::new(-2.0, -10.0, -10.0));
        let (mdot, le) = (5.0, 1.2);
        let omega = Vector3::new(12.0, 0.1, 0.0);
        let nozzle = Vector3::new(-le, 0.0, 0.0);
        let a = angular_acceleration(&inertia, &rate, &omega, &Vector3::zeros(), mdot, &nozzle);
        assert_eq!(a.x, 0.0);
        // Pitch: no gyroscopic term (r = 0); yaw: the gyroscopic (Iyy - Ixx) p q / Izz alone.
        let q_dot = -(-10.0 + mdot * le * le) * 0.1 / 200.0;
        assert!((a.y - q_dot).abs() < 1e-15, "{} {q_dot}", a.y);
        let r_dot = -(200.0 - 10.0) * 12.0 * 0.1 / 200.0;
        assert!((a.z - r_dot).abs() < 1e-14, "{} {r_dot}", a.z);
    }

    #[test]
    fn euler_angles_round_trip() {
        for &(y, p, r) in &[(0.3, -0.4, 1.2), (-2.9, 1.1, -0.2), (1.0, 0.0, 3.0)] {
            let c = from_euler_321(y, p, r);
            let (y2, p2, r2) = euler_321_rad(&c);
            assert!((y - y2).abs() < 1e-14 && (p - p2).abs() < 1e-14 && (r - r2).abs() < 1e-14);
        }
    }

    #[test]
    fn ned_axes_at_the_origin_are_up_east_and_down_the_radius() {
        let c = ned_to_ecef(0.0, 0.0);
        assert_eq!(c.column(0).into_owned(), Vector3::new(0.0, 0.0, 1.0));
        assert_eq!(c.column(1).into_owned(), Vector3::new(0.0, 1.0, 0.0));
        assert_eq!(c.column(2).into_owned(), Vector3::new(-1.0, 0.0, 0.0));
    }

    #[test]
    fn euler_equation_of_a_symmetric_top_without_torque() {
        // Euler: I_z w_z' = (I_x - I_y) w_x w_y: the transverse rate turns at (I_x - I_t)/I_t p.
        let i = Matrix3::from_diagonal(&Vector3::new(2.0, 5.0, 5.0));
        let w = Vector3::new(3.0, 0.1, 0.0);
        let a = angular_acceleration(
            &i,
            &Matrix3::zeros(),
            &w,
            &Vector3::zeros(),
            0.0,
            &Vector3::zeros(),
        );
        let lambda = (2.0 - 5.0) / 5.0 * 3.0;
        assert!(
            (a.z - lambda * 0.1).abs() < 1e-15 && a.x == 0.0 && a.y == 0.0,
            "{a}"
        );
    }
}
