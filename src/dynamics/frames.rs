//! Frames: the local horizon (east, north, up), the rotating Earth-fixed frame (ECEF), the
//! quasi-inertial frame the dynamics use, and J2000 for reporting.
//!
//! The dynamics' inertial frame is the mean equator and equinox of the epoch, frozen: the Earth
//! turns in it about z at Omega = 7.292115e-5 rad/s, with rotation angle theta(t) = GMST(epoch) + Omega t
//! (IAU 1982 GMST, Aoki et al. 1982; Vallado, *Fundamentals of Astrodynamics and Applications*,
//! 4th ed., eq. 3-47), UT1 taken as UTC (|UT1 - UTC| < 0.9 s, i.e. < 0.004 deg). Reported ECI states
//! are rotated from that mean-of-date frame to the J2000 mean equator and equinox by the IAU 1976
//! precession matrix (Lieske et al. 1977; Vallado eq. 3-88), r_J2000 = P^T r_MOD. Nutation (< 20
//! arcsec) and polar motion are neglected, so right ascensions and inclinations are those an orbit
//! analyst reads in a J2000 (EME2000) frame to about 0.005 deg.

use nalgebra::{Matrix3, Vector3};

/// The local-horizon unit vectors at geocentric latitude `delta` and longitude `lambda` (measured in
/// whichever frame the result is wanted: ECEF longitude for ECEF axes, inertial for inertial).
#[derive(Debug, Clone, Copy)]
pub struct LocalHorizon {
    /// East.
    pub east: Vector3<f64>,
    /// North.
    pub north: Vector3<f64>,
    /// Up (along the geocentric radius).
    pub up: Vector3<f64>,
}

impl LocalHorizon {
    /// The basis at (delta, lambda), rad.
    #[inline]
    pub fn new(delta_rad: f64, lambda_rad: f64) -> Self {
        let (sd, cd) = delta_rad.sin_cos();
        let (sl, cl) = lambda_rad.sin_cos();
        LocalHorizon {
            east: Vector3::new(-sl, cl, 0.0),
            north: Vector3::new(-sd * cl, -sd * sl, cd),
            up: Vector3::new(cd * cl, cd * sl, sd),
        }
    }

    /// Components (east, north, up) of `v`.
    #[inline]
    pub fn to_local(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(self.east.dot(v), self.north.dot(v), self.up.dot(v))
    }

    /// The vector whose local components are `enu`.
    #[inline]
    pub fn from_local(&self, enu: &Vector3<f64>) -> Vector3<f64> {
        self.east * enu.x + self.north * enu.y + self.up * enu.z
    }
}

/// Unit vector of flight-path angle `phi` and heading `a` in local (east, north, up) components:
/// u_v = (cos phi sin A, cos phi cos A, sin phi) (models.md §1.1).
#[inline]
pub fn direction_enu(phi_rad: f64, heading_rad: f64) -> Vector3<f64> {
    let (sp, cp) = phi_rad.sin_cos();
    let (sa, ca) = heading_rad.sin_cos();
    Vector3::new(cp * sa, cp * ca, sp)
}

/// Flight-path angle and heading (rad) of a local (east, north, up) vector.
#[inline]
pub fn angles_of_enu(v: &Vector3<f64>) -> (f64, f64) {
    let n = v.norm();
    if n == 0.0 {
        return (0.0, 0.0);
    }
    let phi = (v.z / n).clamp(-1.0, 1.0).asin();
    let mut a = v.x.atan2(v.y);
    if a < 0.0 {
        a += std::f64::consts::TAU;
    }
    (phi, a)
}

/// The planet-fixed spherical kinematic state (r, delta, l, v, phi, A).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanetFixed {
    /// Geocentric radius, m.
    pub radius_m: f64,
    /// Geocentric latitude, rad.
    pub latitude_rad: f64,
    /// Longitude, rad.
    pub longitude_rad: f64,
    /// Speed relative to the rotating Earth, m/s.
    pub speed_m_s: f64,
    /// Flight-path angle, rad.
    pub flight_path_angle_rad: f64,
    /// Heading from north, clockwise, rad.
    pub heading_rad: f64,
}

/// A Cartesian position and velocity, m and m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cartesian {
    /// Position, m.
    pub position_m: Vector3<f64>,
    /// Velocity, m/s.
    pub velocity_m_s: Vector3<f64>,
}

/// Active rotation about z by `theta`: inertial = rot_z(theta) ecef.
#[inline]
pub fn rot_z(theta_rad: f64) -> Matrix3<f64> {
    let (s, c) = theta_rad.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Planet-fixed spherical state to the inertial frame at Earth rotation angle `theta_rad`:
/// r_i = Rz(theta) r_e, v_i = Rz(theta) (v_rel + Omega x r_e).
pub fn planet_fixed_to_inertial(s: &PlanetFixed, theta_rad: f64, omega_rad_s: f64) -> Cartesian {
    let h = LocalHorizon::new(s.latitude_rad, s.longitude_rad);
    let r_e = h.up * s.radius_m;
    let v_rel = h.from_local(&direction_enu(s.flight_path_angle_rad, s.heading_rad)) * s.speed_m_s;
    let w = Vector3::new(0.0, 0.0, omega_rad_s);
    let rot = rot_z(theta_rad);
    Cartesian {
        position_m: rot * r_e,
        velocity_m_s: rot * (v_rel + w.cross(&r_e)),
    }
}

/// Inertial position and velocity to the planet-fixed spherical state at rotation angle `theta_rad`.
pub fn inertial_to_planet_fixed(c: &Cartesian, theta_rad: f64, omega_rad_s: f64) -> PlanetFixed {
    let rot_t = rot_z(theta_rad).transpose();
    let r_e = rot_t * c.position_m;
    let w = Vector3::new(0.0, 0.0, omega_rad_s);
    let v_rel = rot_t * c.velocity_m_s - w.cross(&r_e);
    let r = r_e.norm();
    let delta = (r_e.z / r).clamp(-1.0, 1.0).asin();
    let lon = r_e.y.atan2(r_e.x);
    let h = LocalHorizon::new(delta, lon);
    let (phi, a) = angles_of_enu(&h.to_local(&v_rel));
    PlanetFixed {
        radius_m: r,
        latitude_rad: delta,
        longitude_rad: lon,
        speed_m_s: v_rel.norm(),
        flight_path_angle_rad: phi,
        heading_rad: a,
    }
}

/// Julian date of a Unix time, days.
pub fn julian_date(unix_seconds: f64) -> f64 {
    unix_seconds / 86_400.0 + 2_440_587.5
}

/// Greenwich mean sidereal time, IAU 1982 (Vallado eq. 3-47), rad in [0, 2 pi).
pub fn gmst_rad(jd_ut1: f64) -> f64 {
    let t = (jd_ut1 - 2_451_545.0) / 36_525.0;
    let seconds = 67_310.548_41 + (876_600.0 * 3_600.0 + 8_640_184.812_866) * t + 0.093_104 * t * t
        - 6.2e-6 * t * t * t;
    (seconds * std::f64::consts::TAU / 86_400.0).rem_euclid(std::f64::consts::TAU)
}

/// IAU 1976 precession matrix P with r_MOD = P r_J2000 (Vallado eq. 3-88), TT taken as UTC + 69 s.
pub fn precession_j2000_to_mod(jd_utc: f64) -> Matrix3<f64> {
    let t = (jd_utc + 69.184 / 86_400.0 - 2_451_545.0) / 36_525.0;
    let arcsec = std::f64::consts::PI / (180.0 * 3_600.0);
    let zeta = (2_306.218_1 * t + 0.301_88 * t * t + 0.017_998 * t * t * t) * arcsec;
    let theta = (2_004.310_9 * t - 0.426_65 * t * t - 0.041_833 * t * t * t) * arcsec;
    let z = (2_306.218_1 * t + 1.094_68 * t * t + 0.018_203 * t * t * t) * arcsec;
    // Passive rotations: R3(-z) R2(theta) R3(-zeta) equals the active rot_z(z) rot_y(-theta) rot_z(zeta).
    let (st, ct) = theta.sin_cos();
    let ry = Matrix3::new(ct, 0.0, -st, 0.0, 1.0, 0.0, st, 0.0, ct);
    rot_z(z) * ry * rot_z(zeta)
}
