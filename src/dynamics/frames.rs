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
#[derive(Debug, Clone, Copy, PartialEq)]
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
        let (sd, cd) = super::trig::sin_cos(delta_rad);
        let (sl, cl) = super::trig::sin_cos(lambda_rad);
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
/// u_v = (cos phi sin A, cos phi cos A, sin phi) (docs/sources/model_derivations.md §1.1).
#[inline]
pub fn direction_enu(phi_rad: f64, heading_rad: f64) -> Vector3<f64> {
    let (sp, cp) = super::trig::sin_cos(phi_rad);
    let (sa, ca) = super::trig::sin_cos(heading_rad);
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

/// TAI - UTC, s, at a UTC Julian date: the leap seconds of IERS Bulletin C since 1972 (none has
/// been added since 2017-01-01). Before 1972 the 1972 value is used.
pub fn tai_minus_utc_s(jd_utc: f64) -> f64 {
    // (Julian date at 0h UTC of the day the value starts, TAI - UTC in s)
    const STEPS: [(f64, f64); 28] = [
        (2_441_317.5, 10.0), // 1972-01-01
        (2_441_499.5, 11.0), // 1972-07-01
        (2_441_683.5, 12.0), // 1973-01-01
        (2_442_048.5, 13.0), // 1974-01-01
        (2_442_413.5, 14.0), // 1975-01-01
        (2_442_778.5, 15.0), // 1976-01-01
        (2_443_144.5, 16.0), // 1977-01-01
        (2_443_509.5, 17.0), // 1978-01-01
        (2_443_874.5, 18.0), // 1979-01-01
        (2_444_239.5, 19.0), // 1980-01-01
        (2_444_786.5, 20.0), // 1981-07-01
        (2_445_151.5, 21.0), // 1982-07-01
        (2_445_516.5, 22.0), // 1983-07-01
        (2_446_247.5, 23.0), // 1985-07-01
        (2_447_161.5, 24.0), // 1988-01-01
        (2_447_892.5, 25.0), // 1990-01-01
        (2_448_257.5, 26.0), // 1991-01-01
        (2_448_804.5, 27.0), // 1992-07-01
        (2_449_169.5, 28.0), // 1993-07-01
        (2_449_534.5, 29.0), // 1994-07-01
        (2_450_083.5, 30.0), // 1996-01-01
        (2_450_630.5, 31.0), // 1997-07-01
        (2_451_179.5, 32.0), // 1999-01-01
        (2_453_736.5, 33.0), // 2006-01-01
        (2_454_832.5, 34.0), // 2009-01-01
        (2_456_109.5, 35.0), // 2012-07-01
        (2_457_204.5, 36.0), // 2015-07-01
        (2_457_754.5, 37.0), // 2017-01-01
    ];
    STEPS
        .iter()
        .rev()
        .find(|(jd, _)| jd_utc >= *jd)
        .map_or(STEPS[0].1, |s| s.1)
}

/// Julian centuries of TT since J2000.0 at a UTC Julian date: TT = UTC + (TAI - UTC) + 32.184 s.
pub fn tt_centuries(jd_utc: f64) -> f64 {
    let jd_tt = jd_utc + (tai_minus_utc_s(jd_utc) + 32.184) / 86_400.0;
    (jd_tt - 2_451_545.0) / 36_525.0
}

/// Active rotation about x by `theta`.
#[inline]
pub fn rot_x(theta_rad: f64) -> Matrix3<f64> {
    let (s, c) = theta_rad.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// The IAU 1976 precession angles (zeta, theta, z), rad, at TT centuries `t` since J2000
/// (Lieske et al. 1977; Vallado eq. 3-89).
pub fn precession_angles_rad(t: f64) -> (f64, f64, f64) {
    let arcsec = std::f64::consts::PI / (180.0 * 3_600.0);
    let zeta = (2_306.218_1 * t + 0.301_88 * t * t + 0.017_998 * t * t * t) * arcsec;
    let theta = (2_004.310_9 * t - 0.426_65 * t * t - 0.041_833 * t * t * t) * arcsec;
    let z = (2_306.218_1 * t + 1.094_68 * t * t + 0.018_203 * t * t * t) * arcsec;
    (zeta, theta, z)
}

/// IAU 1976 precession matrix P with r_MOD = P r_J2000 (Vallado eq. 3-88) at a UTC Julian date.
pub fn precession_j2000_to_mod(jd_utc: f64) -> Matrix3<f64> {
    let (zeta, theta, z) = precession_angles_rad(tt_centuries(jd_utc));
    // Passive rotations: R3(-z) R2(theta) R3(-zeta) equals the active rot_z(z) rot_y(-theta) rot_z(zeta).
    let (st, ct) = theta.sin_cos();
    let ry = Matrix3::new(ct, 0.0, -st, 0.0, 1.0, 0.0, st, 0.0, ct);
    rot_z(z) * ry * rot_z(zeta)
}

/// Mean obliquity of the ecliptic, IAU 1980 (Vallado eq. 3-81), rad, at TT centuries `t`.
pub fn mean_obliquity_rad(t: f64) -> f64 {
    let arcsec = 84_381.448 - 46.815_0 * t - 0.000_59 * t * t + 0.001_813 * t * t * t;
    (arcsec / 3_600.0).to_radians()
}

/// The IAU 1980 nutation series: multiples of the fundamental arguments (l, l', F, D, Omega) and
/// the coefficients of the longitude sine (A + B t) and the obliquity cosine (C + D t), in units
/// of 0.0001 arcsec. The 106 terms of Seidelmann (1982), "1980 IAU theory of nutation", Celest.
/// Mech. 27, as tabulated in the *Explanatory Supplement to the Astronomical Almanac* (1992),
/// Table 3.222.1 (Vallado's `nut80.dat`).
#[rustfmt::skip]
const NUTATION_1980: [([i8; 5], [f64; 4]); 106] = [
    ([0, 0, 0, 0, 1], [-171_996.0, -174.2, 92_025.0, 8.9]),
    ([0, 0, 0, 0, 2], [2_062.0, 0.2, -895.0, 0.5]),
    ([-2, 0, 2, 0, 1], [46.0, 0.0, -24.0, 0.0]),
    ([2, 0, -2, 0, 0], [11.0, 0.0, 0.0, 0.0]),
    ([-2, 0, 2, 0, 2], [-3.0, 0.0, 1.0, 0.0]),
    ([1, -1, 0, -1, 0], [-3.0, 0.0, 0.0, 0.0]),
    ([0, -2, 2, -2, 1], [-2.0, 0.0, 1.0, 0.0]),
    ([2, 0, -2, 0, 1], [1.0, 0.0, 0.0, 0.0]),
    ([0, 0, 2, -2, 2], [-13_187.0, -1.6, 5_736.0, -3.1]),
    ([0, 1, 0, 0, 0], [1_426.0, -3.4, 54.0, -0.1]),
    ([0, 1, 2, -2, 2], [-517.0, 1.2, 224.0, -0.6]),
    ([0, -1, 2, -2, 2], [217.0, -0.5, -95.0, 0.3]),
    ([0, 0, 2, -2, 1], [129.0, 0.1, -70.0, 0.0]),
    ([2, 0, 0, -2, 0], [48.0, 0.0, 1.0, 0.0]),
    ([0, 0, 2, -2, 0], [-22.0, 0.0, 0.0, 0.0]),
    ([0, 2, 0, 0, 0], [17.0, -0.1, 0.0, 0.0]),
    ([0, 1, 0, 0, 1], [-15.0, 0.0, 9.0, 0.0]),
    ([0, 2, 2, -2, 2], [-16.0, 0.1, 7.0, 0.0]),
    ([0, -1, 0, 0, 1], [-12.0, 0.0, 6.0, 0.0]),
    ([-2, 0, 0, 2, 1], [-6.0, 0.0, 3.0, 0.0]),
    ([0, -1, 2, -2, 1], [-5.0, 0.0, 3.0, 0.0]),
    ([2, 0, 0, -2, 1], [4.0, 0.0, -2.0, 0.0]),
    ([0, 1, 2, -2, 1], [4.0, 0.0, -2.0, 0.0]),
    ([1, 0, 0, -1, 0], [-4.0, 0.0, 0.0, 0.0]),
    ([2, 1, 0, -2, 0], [1.0, 0.0, 0.0, 0.0]),
    ([0, 0, -2, 2, 1], [1.0, 0.0, 0.0, 0.0]),
    ([0, 1, -2, 2, 0], [-1.0, 0.0, 0.0, 0.0]),
    ([0, 1, 0, 0, 2], [1.0, 0.0, 0.0, 0.0]),
    ([-1, 0, 0, 1, 1], [1.0, 0.0, 0.0, 0.0]),
    ([0, 1, 2, -2, 0], [-1.0, 0.0, 0.0, 0.0]),
    ([0, 0, 2, 0, 2], [-2_274.0, -0.2, 977.0, -0.5]),
    ([1, 0, 0, 0, 0], [712.0, 0.1, -7.0, 0.0]),
    ([0, 0, 2, 0, 1], [-386.0, -0.4, 200.0, 0.0]),
    ([1, 0, 2, 0, 2], [-301.0, 0.0, 129.0, -0.1]),
    ([1, 0, 0, -2, 0], [-158.0, 0.0, -1.0, 0.0]),
    ([-1, 0, 2, 0, 2], [123.0, 0.0, -53.0, 0.0]),
    ([0, 0, 0, 2, 0], [63.0, 0.0, -2.0, 0.0]),
    ([1, 0, 0, 0, 1], [63.0, 0.1, -33.0, 0.0]),
    ([-1, 0, 0, 0, 1], [-58.0, -0.1, 32.0, 0.0]),
    ([-1, 0, 2, 2, 2], [-59.0, 0.0, 26.0, 0.0]),
    ([1, 0, 2, 0, 1], [-51.0, 0.0, 27.0, 0.0]),
    ([0, 0, 2, 2, 2], [-38.0, 0.0, 16.0, 0.0]),
    ([2, 0, 0, 0, 0], [29.0, 0.0, -1.0, 0.0]),
    ([1, 0, 2, -2, 2], [29.0, 0.0, -12.0, 0.0]),
    ([2, 0, 2, 0, 2], [-31.0, 0.0, 13.0, 0.0]),
    ([0, 0, 2, 0, 0], [26.0, 0.0, -1.0, 0.0]),
    ([-1, 0, 2, 0, 1], [21.0, 0.0, -10.0, 0.0]),
    ([-1, 0, 0, 2, 1], [16.0, 0.0, -8.0, 0.0]),
    ([1, 0, 0, -2, 1], [-13.0, 0.0, 7.0, 0.0]),
    ([-1, 0, 2, 2, 1], [-10.0, 0.0, 5.0, 0.0]),
    ([1, 1, 0, -2, 0], [-7.0, 0.0, 0.0, 0.0]),
    ([0, 1, 2, 0, 2], [7.0, 0.0, -3.0, 0.0]),
    ([0, -1, 2, 0, 2], [-7.0, 0.0, 3.0, 0.0]),
    ([1, 0, 2, 2, 2], [-8.0, 0.0, 3.0, 0.0]),
    ([1, 0, 0, 2, 0], [6.0, 0.0, 0.0, 0.0]),
    ([2, 0, 2, -2, 2], [6.0, 0.0, -3.0, 0.0]),
    ([0, 0, 0, 2, 1], [-6.0, 0.0, 3.0, 0.0]),
    ([0, 0, 2, 2, 1], [-7.0, 0.0, 3.0, 0.0]),
    ([1, 0, 2, -2, 1], [6.0, 0.0, -3.0, 0.0]),
    ([0, 0, 0, -2, 1], [-5.0, 0.0, 3.0, 0.0]),
    ([1, -1, 0, 0, 0], [5.0, 0.0, 0.0, 0.0]),
    ([2, 0, 2, 0, 1], [-5.0, 0.0, 3.0, 0.0]),
    ([0, 1, 0, -2, 0], [-4.0, 0.0, 0.0, 0.0]),
    ([1, 0, -2, 0, 0], [4.0, 0.0, 0.0, 0.0]),
    ([0, 0, 0, 1, 0], [-4.0, 0.0, 0.0, 0.0]),
    ([1, 1, 0, 0, 0], [-3.0, 0.0, 0.0, 0.0]),
    ([1, 0, 2, 0, 0], [3.0, 0.0, 0.0, 0.0]),
    ([1, -1, 2, 0, 2], [-3.0, 0.0, 1.0, 0.0]),
    ([-1, -1, 2, 2, 2], [-3.0, 0.0, 1.0, 0.0]),
    ([-2, 0, 0, 0, 1], [-2.0, 0.0, 1.0, 0.0]),
    ([3, 0, 2, 0, 2], [-3.0, 0.0, 1.0, 0.0]),
    ([0, -1, 2, 2, 2], [-3.0, 0.0, 1.0, 0.0]),
    ([1, 1, 2, 0, 2], [2.0, 0.0, -1.0, 0.0]),
    ([-1, 0, 2, -2, 1], [-2.0, 0.0, 1.0, 0.0]),
    ([2, 0, 0, 0, 1], [2.0, 0.0, -1.0, 0.0]),
    ([1, 0, 0, 0, 2], [-2.0, 0.0, 1.0, 0.0]),
    ([3, 0, 0, 0, 0], [2.0, 0.0, 0.0, 0.0]),
    ([0, 0, 2, 1, 2], [2.0, 0.0, -1.0, 0.0]),
    ([-1, 0, 0, 0, 2], [1.0, 0.0, -1.0, 0.0]),
    ([1, 0, 0, -4, 0], [-1.0, 0.0, 0.0, 0.0]),
    ([-2, 0, 2, 2, 2], [1.0, 0.0, -1.0, 0.0]),
    ([-1, 0, 2, 4, 2], [-2.0, 0.0, 1.0, 0.0]),
    ([2, 0, 0, -4, 0], [-1.0, 0.0, 0.0, 0.0]),
    ([1, 1, 2, -2, 2], [1.0, 0.0, -1.0, 0.0]),
    ([1, 0, 2, 2, 1], [-1.0, 0.0, 1.0, 0.0]),
    ([-2, 0, 2, 4, 2], [-1.0, 0.0, 1.0, 0.0]),
    ([-1, 0, 4, 0, 2], [1.0, 0.0, 0.0, 0.0]),
    ([1, -1, 0, -2, 0], [1.0, 0.0, 0.0, 0.0]),
    ([2, 0, 2, -2, 1], [1.0, 0.0, -1.0, 0.0]),
    ([2, 0, 2, 2, 2], [-1.0, 0.0, 0.0, 0.0]),
    ([1, 0, 0, 2, 1], [-1.0, 0.0, 0.0, 0.0]),
    ([0, 0, 4, -2, 2], [1.0, 0.0, 0.0, 0.0]),
    ([3, 0, 2, -2, 2], [1.0, 0.0, 0.0, 0.0]),
    ([1, 0, 2, -2, 0], [-1.0, 0.0, 0.0, 0.0]),
    ([0, 1, 2, 0, 1], [1.0, 0.0, 0.0, 0.0]),
    ([-1, -1, 0, 2, 1], [1.0, 0.0, 0.0, 0.0]),
    ([0, 0, -2, 0, 1], [-1.0, 0.0, 0.0, 0.0]),
    ([0, 0, 2, -1, 2], [-1.0, 0.0, 0.0, 0.0]),
    ([0, 1, 0, 2, 0], [-1.0, 0.0, 0.0, 0.0]),
    ([1, 0, -2, -2, 0], [-1.0, 0.0, 0.0, 0.0]),
    ([0, -1, 2, 0, 1], [-1.0, 0.0, 0.0, 0.0]),
    ([1, 1, 0, -2, 1], [-1.0, 0.0, 0.0, 0.0]),
    ([1, 0, -2, 2, 0], [-1.0, 0.0, 0.0, 0.0]),
    ([2, 0, 0, 2, 0], [1.0, 0.0, 0.0, 0.0]),
    ([0, 0, 2, 4, 2], [-1.0, 0.0, 0.0, 0.0]),
    ([0, 1, 0, 1, 0], [1.0, 0.0, 0.0, 0.0]),
];

/// The five fundamental (Delaunay) arguments l, l', F, D, Omega of the IAU 1980 theory, rad, at TT
/// centuries `t` (Vallado eq. 3-82).
pub fn delaunay_arguments_rad(t: f64) -> [f64; 5] {
    let poly = |deg0: f64, c: [f64; 3]| -> f64 {
        let arcsec = (c[0] + (c[1] + c[2] * t) * t) * t;
        (deg0 + arcsec / 3_600.0).to_radians()
    };
    [
        poly(134.962_981_39, [1_717_915_922.633_0, 31.310, 0.064]),
        poly(357.527_723_33, [129_596_581.224_0, -0.577, -0.012]),
        poly(93.271_910_28, [1_739_527_263.137_0, -13.257, 0.011]),
        poly(297.850_363_06, [1_602_961_601.328_0, -6.891, 0.019]),
        poly(125.044_522_22, [-6_962_890.539_0, 7.455, 0.008]),
    ]
}

/// Nutation in longitude and obliquity (delta psi, delta epsilon), rad, IAU 1980, at TT
/// centuries `t` (no celestial-pole offsets).
pub fn nutation_rad(t: f64) -> (f64, f64) {
    let args = delaunay_arguments_rad(t);
    let (mut dpsi, mut deps) = (0.0, 0.0);
    // Smallest terms first, for the rounding.
    for (m, c) in NUTATION_1980.iter().rev() {
        let arg: f64 = m.iter().zip(args).map(|(&k, a)| f64::from(k) * a).sum();
        let (s, co) = arg.sin_cos();
        dpsi += (c[0] + c[1] * t) * s;
        deps += (c[2] + c[3] * t) * co;
    }
    let unit = (1e-4 / 3_600.0_f64).to_radians();
    (dpsi * unit, deps * unit)
}

/// The matrix from mean-of-date to TEME (true equator, mean equinox of date: the frame of
/// two-line elements and catalogue inclinations) at a UTC Julian date: r_TOD = N r_MOD with
/// N = R1(-eps) R3(-dpsi) R1(eps_bar) (passive; Vallado eq. 3-86), then r_TEME = R3(Eq) r_TOD with
/// the equation of the equinoxes Eq = dpsi cos(eps_bar) (Vallado §3.7, TEME).
pub fn mod_to_teme(jd_utc: f64) -> Matrix3<f64> {
    let t = tt_centuries(jd_utc);
    let (dpsi, deps) = nutation_rad(t);
    let eps_bar = mean_obliquity_rad(t);
    let eps = eps_bar + deps;
    // Passive R1(a) = rot_x(-a), R3(a) = rot_z(-a).
    let n = rot_x(eps) * rot_z(dpsi) * rot_x(-eps_bar);
    rot_z(-dpsi * eps_bar.cos()) * n
}

/// The matrix from mean-of-date to true-of-date alone (the N of [`mod_to_teme`]).
pub fn mod_to_tod(jd_utc: f64) -> Matrix3<f64> {
    let t = tt_centuries(jd_utc);
    let (dpsi, deps) = nutation_rad(t);
    let eps_bar = mean_obliquity_rad(t);
    rot_x(eps_bar + deps) * rot_z(dpsi) * rot_x(-eps_bar)
}
