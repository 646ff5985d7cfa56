//! The point mass in planet-fixed Cartesian coordinates: the same forces as the spherical
//! state's, integrated where that state is singular (at rest, in vertical flight, over a pole).
//!
//! r' = v, v' = g(r) + f - 2 w x v - w x (w x r) (planet-fixed axes), m' = -mdot, s' = |v|.
//! The forces are [`Model::forces_at_altitude`]'s, given the direction of flight relative to the
//! ground; where that is undefined (slower than [`spherical::MIN_TURNING_SPEED_M_S`]) and on the
//! rail, the direction held from the phase's start (the launcher's, or the spherical state's
//! flight-path angle and heading). A held direction (the rail, a guided vertical rise) takes
//! only the acceleration along it, as the spherical equations do.

use super::model::{Config, Forces, Model, Steer};
use super::record::{Equations, Sample, Tracker, Viewed};
use crate::atmosphere::Atmosphere;
use crate::dynamics::cartesian::{self, FlightState, POS, VEL};
use crate::dynamics::frames::{self, Cartesian, LocalHorizon};
use crate::dynamics::spherical::{self, SphericalState};
use crate::vehicle::Pointing;
use nalgebra::Vector3;

/// Where the spherical state is taken as singular: slower than this (m/s), ...
pub const SINGULAR_SPEED_M_S: f64 = 1.0;
/// ... or with the flight-path angle or the latitude closer than this to +-90 deg, rad
/// (0.057 deg: the cosine under 1e-3).
pub const SINGULAR_ANGLE_RAD: f64 = 1e-3;

/// How far the spherical state `y` is from its singularities, in units of their thresholds
/// (below 1: singular).
pub fn singular_margin(y: &SphericalState) -> f64 {
    // The angles' distances from +-90 deg stand for their cosines (equal to 1e-7 relative at
    // the threshold; no trigonometry in every step's event check).
    let right = std::f64::consts::FRAC_PI_2;
    let speed = y[spherical::SPEED] / SINGULAR_SPEED_M_S;
    let fpa = (right - y[spherical::FPA].abs()).abs() / SINGULAR_ANGLE_RAD;
    let lat = (right - y[spherical::LAT].abs()).abs() / SINGULAR_ANGLE_RAD;
    speed.min(fpa).min(lat)
}

/// The point mass's equations in planet-fixed Cartesian coordinates, with the direction held
/// from the start of a phase.
pub struct PointMass<'a> {
    /// The model.
    pub model: &'a Model,
    /// The held direction, planet-fixed axes (unit).
    pub held: Vector3<f64>,
    /// Its flight-path angle and heading where it was taken, rad (the view's at rest).
    pub held_angles: (f64, f64),
}

impl<'a> PointMass<'a> {
    /// The equations of a phase starting at spherical state `y`.
    pub fn at(model: &'a Model, y: &SphericalState) -> Self {
        let (fpa, heading) = (y[spherical::FPA], y[spherical::HEADING]);
        let h = LocalHorizon::new(y[spherical::LAT], y[spherical::LON]);
        PointMass {
            model,
            held: h.from_local(&frames::direction_enu(fpa, heading)),
            held_angles: (fpa, heading),
        }
    }

    /// The Cartesian state of spherical state `y`.
    pub fn state_of(y: &SphericalState) -> FlightState {
        let c = frames::planet_fixed_to_inertial(&Model::planet_fixed(y), 0.0, 0.0);
        let mut out = FlightState::zeros();
        for k in 0..3 {
            out[POS + k] = c.position_m[k];
            out[VEL + k] = c.velocity_m_s[k];
        }
        for k in spherical::MASS..11 {
            out[k] = y[k];
        }
        out
    }

    /// The direction of flight over the ground (planet-fixed axes, unit) and the speed.
    #[inline]
    fn direction(&self, cfg: &Config, v: &Vector3<f64>) -> (Vector3<f64>, f64) {
        let speed = v.norm();
        if cfg.on_rail || speed < spherical::MIN_TURNING_SPEED_M_S {
            (self.held, speed)
        } else {
            (v / speed, speed)
        }
    }

    /// The state's derivative and the forces behind it.
    pub fn rhs(&self, cfg: &Config, t: f64, y: &FlightState) -> (FlightState, Forces) {
        let model = self.model;
        let r = cartesian::vec3(y, POS);
        let v = cartesian::vec3(y, VEL);
        let (horizon, altitude) = model.place(&r);
        let (u, speed) = self.direction(cfg, &v);
        let u_enu = horizon.to_local(&u);
        let weathercock = match model.pointing(cfg) {
            Some(&Pointing::Weathercock { rate_per_s }) => Some(rate_per_s),
            _ => None,
        };
        let body = weathercock.and_then(|_| Model::body_axis_of(y));
        let delta = r.z.atan2((r.x * r.x + r.y * r.y).sqrt());
        let lon = r.y.atan2(r.x);
        let mut forces = model.forces_at_altitude(
            cfg,
            t,
            altitude,
            delta,
            lon,
            &u_enu,
            speed,
            y[spherical::MASS],
            body.as_ref(),
        );
        let f = horizon.from_local(&forces.specific_force_enu);
        let env = &model.env;
        let mut acc =
            cartesian::planet_fixed_acceleration(&env.gravity, env.omega_rad_s, &r, &v, &f);
        let held = cfg.on_rail || (cfg.rising && forces.thrust_n > 0.0);
        let mut dy = FlightState::zeros();
        if held {
            // Only the acceleration along the held direction acts; at rest, none backward.
            let along = u.dot(&acc);
            let stays = v.dot(&u) <= 0.0 && along < 0.0;
            acc = u * if stays { 0.0 } else { along };
            forces.specific_force_enu = u_enu * forces.specific_force_enu.dot(&u_enu);
            dy[spherical::PATH] = v.dot(&u).max(0.0);
        } else {
            dy[spherical::PATH] = speed;
        }
        if matches!(cfg.steer, Steer::Pitching { .. }) && speed > 0.0 {
            // A gravity turn's pitch-over keeps its plane (yaw control trims the drift).
            let side = u.cross(&horizon.up);
            if side.norm_squared() > 0.0 {
                let side = side.normalize();
                acc -= side * side.dot(&acc);
            }
        }
        for k in 0..3 {
            dy[POS + k] = v[k];
            dy[VEL + k] = acc[k];
        }
        dy[spherical::MASS] = -forces.mass_flow_kg_s;
        if let (Some(k), Some(a), false) = (weathercock, body, held) {
            // The axis turns toward the air-relative velocity: d(axis)/dt = k (u - (u . a) a).
            let (u_air, _) = model.air_relative(altitude, &u_enu, speed);
            let u_air = frames::rot_z(model.theta_rad(t)) * horizon.from_local(&u_air);
            let a = a.normalize();
            let da = (u_air - a * u_air.dot(&a)) * k;
            for k in 0..3 {
                dy[spherical::AXIS + k] = da[k];
            }
        }
        (dy, forces)
    }
}

impl Model {
    /// The integrated body axis of a state whose slots 8 to 10 hold it (`None`: all zero).
    #[inline]
    pub fn body_axis_of(y: &FlightState) -> Option<Vector3<f64>> {
        let a = cartesian::vec3(y, spherical::AXIS);
        (a.norm_squared() > 0.0).then_some(a)
    }
}

impl Equations<11> for PointMass<'_> {
    #[inline]
    fn loads(&self, cfg: &Config, t: f64, y: &FlightState) -> Forces {
        self.rhs(cfg, t, y).1
    }
    fn sample(&self, cfg: &Config, t: f64, y: &FlightState) -> Sample {
        let (_, f) = self.rhs(cfg, t, y);
        Tracker::sample_with(self.model, cfg, t, &self.view(t, y), &f)
    }
}

impl Viewed<11> for PointMass<'_> {
    #[inline]
    fn rhs(&self, cfg: &Config, t: f64, y: &FlightState) -> (FlightState, Forces) {
        PointMass::rhs(self, cfg, t, y)
    }

    fn view(&self, _t: f64, y: &FlightState) -> SphericalState {
        let c = Cartesian {
            position_m: cartesian::vec3(y, POS),
            velocity_m_s: cartesian::vec3(y, VEL),
        };
        let pf = frames::inertial_to_planet_fixed(&c, 0.0, 0.0);
        // At rest the direction of flight is the held one.
        let (fpa, heading) = if pf.speed_m_s > 0.0 {
            (pf.flight_path_angle_rad, pf.heading_rad)
        } else {
            self.held_angles
        };
        let mut out = SphericalState::from([
            pf.radius_m,
            pf.latitude_rad,
            pf.longitude_rad,
            pf.speed_m_s,
            fpa,
            heading,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ]);
        for k in spherical::MASS..11 {
            out[k] = y[k];
        }
        out
    }

    #[inline]
    fn altitude_m(&self, y: &FlightState) -> f64 {
        self.model.place(&cartesian::vec3(y, POS)).1
    }

    fn mach(&self, cfg: &Config, y: &FlightState) -> f64 {
        // The arithmetic of the equations' (Model::forces_at_altitude).
        let (horizon, altitude) = self.model.place(&cartesian::vec3(y, POS));
        let (u, speed) = self.direction(cfg, &cartesian::vec3(y, VEL));
        let (_, air_speed) = self
            .model
            .air_relative(altitude, &horizon.to_local(&u), speed);
        let air = self.model.env.atmosphere.air(altitude, cfg.air_layer);
        if air.speed_of_sound_m_s > 0.0 {
            air_speed / air.speed_of_sound_m_s
        } else {
            0.0
        }
    }
}
