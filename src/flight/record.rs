//! What a flight leaves behind: samples on the output grid and at events, the running maxima of
//! dynamic pressure, Mach number and axial load (refined inside each step), and the lowest altitude.

use super::model::{Config, Forces, Model};
use super::six::AttitudeSample;
use crate::dynamics::rigid_body::SixState;
use crate::dynamics::spherical::{self, SphericalState};
use crate::integrate::{Dense, StepObserver};
use nalgebra::SVector;
use serde::Serialize;

/// What the tracker reads of a state of the equations in use: the loads, a row, and (6-DOF)
/// the attitude's row.
pub trait Equations<const N: usize> {
    /// The forces' scalars at state `y` (see [`Model::loads`]).
    fn loads(&self, cfg: &Config, t: f64, y: &SVector<f64, N>) -> Forces;
    /// A row of `trajectory.csv`.
    fn sample(&self, cfg: &Config, t: f64, y: &SVector<f64, N>) -> Sample;
    /// The attitude's part of the row (6-DOF).
    fn attitude(&self, _cfg: &Config, _t: f64, _y: &SVector<f64, N>) -> Option<AttitudeSample> {
        None
    }
}

/// Equations whose state is not the spherical one: the sequence and the events read its
/// spherical view, the altitude and Mach number its own arithmetic.
pub trait Viewed<const N: usize>: Equations<N> {
    /// The state's derivative and the forces behind it.
    fn rhs(&self, cfg: &Config, t: f64, y: &SVector<f64, N>) -> (SVector<f64, N>, Forces);
    /// The spherical state of `y` at `t`.
    fn view(&self, t: f64, y: &SVector<f64, N>) -> SphericalState;
    /// The altitude, m, as the equations take it.
    fn altitude_m(&self, y: &SVector<f64, N>) -> f64;
    /// The Mach number under `cfg`, as the equations take it.
    fn mach(&self, cfg: &Config, y: &SVector<f64, N>) -> f64;
}

impl Equations<11> for Model {
    #[inline]
    fn loads(&self, cfg: &Config, t: f64, y: &SphericalState) -> Forces {
        Model::loads(self, cfg, t, y)
    }
    fn sample(&self, cfg: &Config, t: f64, y: &SphericalState) -> Sample {
        Tracker::sample(self, cfg, t, y)
    }
}

/// The 6-DOF equations of a model, as the tracker reads them.
pub struct SixDof<'a>(pub &'a Model);

impl Equations<15> for SixDof<'_> {
    #[inline]
    fn loads(&self, cfg: &Config, t: f64, y: &SixState) -> Forces {
        self.0.six_rhs(cfg, t, y).1
    }
    fn sample(&self, cfg: &Config, t: f64, y: &SixState) -> Sample {
        let (_, f) = self.0.six_rhs(cfg, t, y);
        Tracker::sample_with(self.0, cfg, t, &self.0.spherical_view(t, y), &f)
    }
    fn attitude(&self, cfg: &Config, t: f64, y: &SixState) -> Option<AttitudeSample> {
        Some(self.0.attitude_sample(cfg, t, y))
    }
}

/// The 6-DOF equations in despun axes ([`crate::dynamics::rigid_body::despun_to_body`]): the
/// integrated state turns with the spin `rate` from `t0`; every reading is of the body's state.
/// Without a spin (`None`) the state is the body's and nothing is converted.
pub struct Despun<'a> {
    /// The body's equations.
    pub inner: SixDof<'a>,
    /// The axes' start and rate (rad/s).
    pub spin: Option<(f64, f64)>,
}

impl Despun<'_> {
    /// The body's state at `t` from the integrated one.
    #[inline]
    pub fn body(&self, t: f64, y: &SixState) -> SixState {
        match self.spin {
            Some((t0, rate)) => crate::dynamics::rigid_body::despun_to_body(y, rate * (t - t0)),
            None => *y,
        }
    }

    /// The integrated state's rate and the forces at `t`.
    #[inline]
    pub fn rhs(&self, cfg: &Config, t: f64, y: &SixState) -> (SixState, Forces) {
        match self.spin {
            Some((t0, rate)) => {
                let phi = rate * (t - t0);
                let yb = crate::dynamics::rigid_body::despun_to_body(y, phi);
                let (dy, f) = self.inner.0.six_rhs(cfg, t, &yb);
                (
                    crate::dynamics::rigid_body::despun_rate(y, &dy, phi, rate),
                    f,
                )
            }
            None => self.inner.0.six_rhs(cfg, t, y),
        }
    }
}

impl Viewed<15> for Despun<'_> {
    #[inline]
    fn rhs(&self, cfg: &Config, t: f64, y: &SixState) -> (SixState, Forces) {
        Despun::rhs(self, cfg, t, y)
    }
    fn view(&self, t: f64, y: &SixState) -> SphericalState {
        self.inner.0.spherical_view(t, &self.body(t, y))
    }
    // Despinning turns the attitude and rates only.
    #[inline]
    fn altitude_m(&self, y: &SixState) -> f64 {
        self.inner.0.six_altitude_m(y)
    }
    #[inline]
    fn mach(&self, cfg: &Config, y: &SixState) -> f64 {
        self.inner.0.six_mach(cfg, y)
    }
}

impl Equations<15> for Despun<'_> {
    #[inline]
    fn loads(&self, cfg: &Config, t: f64, y: &SixState) -> Forces {
        self.inner.loads(cfg, t, &self.body(t, y))
    }
    fn sample(&self, cfg: &Config, t: f64, y: &SixState) -> Sample {
        self.inner.sample(cfg, t, &self.body(t, y))
    }
    fn attitude(&self, cfg: &Config, t: f64, y: &SixState) -> Option<AttitudeSample> {
        self.inner.attitude(cfg, t, &self.body(t, y))
    }
}

/// One row of `trajectory.csv`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Sample {
    /// Time from the start, s.
    pub time_s: f64,
    /// Geocentric radius, m.
    pub radius_m: f64,
    /// Altitude above the ellipsoid along the radius, m.
    pub altitude_m: f64,
    /// Geocentric latitude, deg.
    pub geocentric_latitude_deg: f64,
    /// Geodetic latitude (WGS84), deg: the latitude of maps, KML and the launch input.
    pub geodetic_latitude_deg: f64,
    /// Longitude, deg, in (-180, 180].
    pub longitude_deg: f64,
    /// Ground distance from the start, m.
    pub downrange_m: f64,
    /// Speed relative to the Earth, m/s.
    pub speed_m_s: f64,
    /// Flight-path angle, deg.
    pub flight_path_angle_deg: f64,
    /// Heading, deg.
    pub azimuth_deg: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Thrust, N.
    pub thrust_n: f64,
    /// Drag, N.
    pub drag_n: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure, Pa.
    pub dynamic_pressure_pa: f64,
    /// Axial load, g.
    pub axial_load_g: f64,
    /// Magnitude of the non-gravitational acceleration (thrust and aerodynamic forces over the
    /// mass: what an accelerometer on board reads), m/s^2.
    pub non_gravitational_acceleration_m_s2: f64,
    /// Lowest attached stage, from 1 (0: the payload alone).
    pub stage: usize,
    /// Ambient pressure, Pa.
    pub pressure_pa: f64,
    /// Ambient temperature, K.
    pub temperature_k: f64,
    /// Ambient density, kg/m^3.
    pub density_kg_m3: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound_m_s: f64,
}

/// The largest value of a quantity and where it happened.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Peak {
    /// The value.
    pub value: f64,
    /// Time, s.
    pub time_s: f64,
    /// Altitude, m.
    pub altitude_m: f64,
}

impl Default for Peak {
    fn default() -> Self {
        Peak {
            value: f64::NEG_INFINITY,
            time_s: 0.0,
            altitude_m: 0.0,
        }
    }
}

impl Peak {
    fn offer(&mut self, value: f64, t: f64, altitude: f64) {
        if value > self.value {
            *self = Peak {
                value,
                time_s: t,
                altitude_m: altitude,
            };
        }
    }
}

/// Running records over the whole flight.
#[derive(Debug, Clone, Default)]
pub struct Tracker {
    /// Rows, when recording.
    pub samples: Vec<Sample>,
    /// Whether to record rows.
    pub record: bool,
    /// Output interval, s.
    pub interval_s: f64,
    /// Index of the next grid time (k * interval), so the grid does not drift.
    pub next_sample: u64,
    /// Largest dynamic pressure up to the first apogee (the ascent), Pa.
    pub max_q: Peak,
    /// Largest Mach number up to the first apogee.
    pub max_mach: Peak,
    /// Largest axial load up to the first apogee, g.
    pub max_axial_load: Peak,
    /// Largest dynamic pressure after the first apogee (re-entry), Pa.
    pub descent_max_q: Peak,
    /// Largest axial load after the first apogee (re-entry deceleration counts as negative), g.
    pub descent_max_deceleration: Peak,
    /// Past the first apogee: peaks go to the descent records.
    pub descending: bool,
    /// Lowest altitude after the first apogee (orbit coasts), m.
    pub min_altitude: Peak,
    /// Whether the lowest altitude is being tracked.
    pub track_min_altitude: bool,
    /// The lowest altitude over the first revolution after insertion (when the coast lasted it).
    pub revolution_min_altitude: Option<Peak>,
    /// A 6-DOF flight: its attitude rows (one per row of `samples`) and its peaks are kept.
    pub six_dof: bool,
    /// The 6-DOF part of each row.
    pub attitude: Vec<AttitudeSample>,
    /// Largest total incidence up to the first apogee, rad (6-DOF).
    pub max_incidence: Peak,
    /// Largest dynamic pressure times total incidence up to the first apogee, Pa rad (6-DOF).
    pub max_q_alpha: Peak,
    /// The least static margin up to the first apogee, negated (a peak), calibres (6-DOF).
    pub least_static_margin: Peak,
}

impl Tracker {
    /// A sample of state `y` at `t` under `cfg`.
    pub fn sample(model: &Model, cfg: &Config, t: f64, y: &SphericalState) -> Sample {
        let (_, f) = model.spherical_rhs(cfg, t, y);
        Self::sample_with(model, cfg, t, y, &f)
    }

    /// A sample of state `y` at `t` under `cfg` with the forces `f` there.
    pub fn sample_with(
        model: &Model,
        cfg: &Config,
        t: f64,
        y: &SphericalState,
        f: &Forces,
    ) -> Sample {
        let air = model.env.atmosphere_at(f.altitude_m);
        let (geocentric_latitude_deg, geodetic_latitude_deg, longitude_deg) = position_deg(y);
        Sample {
            time_s: t,
            radius_m: y[spherical::R],
            altitude_m: f.altitude_m,
            geocentric_latitude_deg,
            geodetic_latitude_deg,
            longitude_deg,
            downrange_m: model.downrange_m(y),
            speed_m_s: y[spherical::SPEED],
            flight_path_angle_deg: y[spherical::FPA].to_degrees(),
            azimuth_deg: y[spherical::HEADING].to_degrees().rem_euclid(360.0),
            mass_kg: y[spherical::MASS],
            thrust_n: f.thrust_n,
            drag_n: f.drag_n,
            mach: f.mach,
            dynamic_pressure_pa: f.dynamic_pressure_pa,
            axial_load_g: f.axial_load_g,
            non_gravitational_acceleration_m_s2: f.specific_force_enu.norm(),
            stage: if cfg.lowest < model.vehicle.stages.len() {
                cfg.lowest + 1
            } else {
                0
            },
            pressure_pa: air.pressure_pa,
            temperature_k: air.temperature_k,
            density_kg_m3: air.density_kg_m3,
            speed_of_sound_m_s: air.speed_of_sound_m_s,
        }
    }

    /// Record a row at an event (or a segment end) when recording.
    pub fn push_sample<E: Equations<N>, const N: usize>(
        &mut self,
        eq: &E,
        cfg: &Config,
        t: f64,
        y: &SVector<f64, N>,
    ) {
        if self.record {
            self.samples.push(eq.sample(cfg, t, y));
            match eq.attitude(cfg, t, y) {
                Some(a) => self.attitude.push(a),
                // A rigid body's coast flown as the point mass: its rows have no attitude.
                None if self.six_dof => self.attitude.push(AttitudeSample::absent()),
                None => {}
            }
        }
    }

    fn offer(&mut self, f: &Forces, t: f64) {
        if self.descending {
            self.descent_max_q
                .offer(f.dynamic_pressure_pa, t, f.altitude_m);
            self.descent_max_deceleration
                .offer(-f.axial_load_g, t, f.altitude_m);
        } else {
            self.max_q.offer(f.dynamic_pressure_pa, t, f.altitude_m);
            self.max_mach.offer(mach_in_air(f), t, f.altitude_m);
            self.max_axial_load.offer(f.axial_load_g, t, f.altitude_m);
            if self.six_dof {
                self.max_incidence
                    .offer(incidence_in_air(f), t, f.altitude_m);
                self.max_q_alpha
                    .offer(f.dynamic_pressure_pa * f.incidence_rad(), t, f.altitude_m);
                if f.static_margin_calibres.is_finite() {
                    self.least_static_margin
                        .offer(-f.static_margin_calibres, t, f.altitude_m);
                }
            }
        }
        if self.track_min_altitude {
            self.min_altitude.offer(-f.altitude_m, t, f.altitude_m);
        }
    }
}

/// Above this altitude the peak Mach number is not tracked: the air is no longer a continuum and
/// a Mach number of the orbital speed there means nothing, m.
pub const MACH_CEILING_M: f64 = 100_000.0;

/// The Mach number where it means something (below [`MACH_CEILING_M`]), else 0.
/// Geocentric and geodetic latitude and the longitude wrapped to (-180, 180], in degrees.
pub(crate) fn position_deg(y: &SphericalState) -> (f64, f64, f64) {
    let geodetic = crate::earth::geocentric_to_geodetic(y[spherical::R], y[spherical::LAT]).0;
    (
        y[spherical::LAT].to_degrees(),
        geodetic.to_degrees(),
        crate::earth::wrap_longitude_deg(y[spherical::LON].to_degrees()),
    )
}

/// Below this dynamic pressure the incidence is not tracked for its peak: near a vertical
/// flight's apogee the air-relative velocity swings through any angle at no load, Pa.
pub const INCIDENCE_FLOOR_PA: f64 = 1000.0;

/// The total incidence where the air loads the body (dynamic pressure of at least
/// [`INCIDENCE_FLOOR_PA`]), else 0.
fn incidence_in_air(f: &Forces) -> f64 {
    if f.dynamic_pressure_pa >= INCIDENCE_FLOOR_PA {
        f.incidence_rad()
    } else {
        0.0
    }
}

fn mach_in_air(f: &Forces) -> f64 {
    if f.altitude_m < MACH_CEILING_M {
        f.mach
    } else {
        0.0
    }
}

/// Observes one segment's steps for the tracker.
pub struct SegmentObserver<'a, E, const N: usize> {
    /// Records.
    pub tracker: &'a mut Tracker,
    /// Physics.
    pub model: &'a E,
    /// The segment's configuration.
    pub cfg: &'a Config,
    /// The forces at the end of the previous step (the start of the next one).
    pub last: Option<(f64, Forces)>,
    /// The integrator's latest evaluation (time, state, forces): reused where it is at a step's
    /// end.
    #[allow(clippy::type_complexity)]
    pub latest: &'a std::cell::Cell<Option<(f64, SVector<f64, N>, SVector<f64, N>, Forces)>>,
}

/// The maximum of `f` on [a, b] by Brent's method (parabolic interpolation safeguarded by golden
/// sections; Brent 1973, *Algorithms for Minimization without Derivatives*, ch. 5): (t, f(t)).
///
/// The peak's time is located to 1e-8 of the span (or a few ulps of t), so its value to about
/// 1e-16 relative: the function is flat there. At most 60 evaluations.
fn brent_max(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    const C: f64 = 0.381_966_011_250_105_1; // (3 - sqrt 5) / 2
    let g = |x: f64| -f(x);
    let (mut a, mut b) = (a, b);
    let floor = (1e-8 * (b - a)).max(4.0 * f64::EPSILON * a.abs().max(b.abs()));
    let mut x = a + C * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = g(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        let tol1 = floor;
        let tol2 = 2.0 * tol1;
        if (x - m).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // The parabola through (x, w, v).
            let r = (x - w) * (fx - fv);
            let q0 = (x - v) * (fx - fw);
            let mut p = (x - v) * q0 - (x - w) * r;
            let mut q = 2.0 * (q0 - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let e_prev = e;
            e = d;
            if p.abs() < (0.5 * q * e_prev).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(m - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= m { a - x } else { b - x };
            d = C * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = g(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, -fx)
}

impl<E: Equations<N>, const N: usize> SegmentObserver<'_, E, N> {
    /// The rows of `trajectory.csv` on the output grid inside `step`, when recording.
    fn sample_rows<D: Dense<N>>(&mut self, step: &D) {
        let (t0, t1) = (step.t_start(), step.t_end());
        if self.tracker.record {
            loop {
                let t = self.tracker.next_sample as f64 * self.tracker.interval_s;
                if t > t1 + 1e-9 {
                    break;
                }
                if t >= t0 - 1e-9 {
                    let y = step.eval(t.clamp(t0, t1));
                    let s = self.model.sample(self.cfg, t, &y);
                    self.tracker.samples.push(s);
                    match self.model.attitude(self.cfg, t, &y) {
                        Some(a) => self.tracker.attitude.push(a),
                        None if self.tracker.six_dof => {
                            self.tracker.attitude.push(AttitudeSample::absent());
                        }
                        None => {}
                    }
                }
                self.tracker.next_sample += 1;
            }
        }
    }
}

impl<E: Equations<N>, const N: usize> StepObserver<N> for SegmentObserver<'_, E, N> {
    fn on_step<D: Dense<N>>(&mut self, step: &D) {
        let (t0, t1) = (step.t_start(), step.t_end());
        let tm = 0.5 * (t0 + t1);
        let eval = |t: f64| self.model.loads(self.cfg, t, &step.eval(t));
        let f0 = match self.last {
            Some((t, f)) if t == t0 => f,
            _ => eval(t0),
        };
        // The integrator's last evaluation of an accepted Dormand-Prince step is at its end (FSAL);
        // the interpolant gives that state again to rounding.
        let at_end = |y: &SVector<f64, N>| {
            let e = step.eval(t1);
            y.iter()
                .zip(e.iter())
                .all(|(a, b)| (a - b).abs() <= 1e-12 * a.abs().max(1.0))
        };
        let f1 = match self.latest.get() {
            Some((t, y, _, f)) if t == t1 && at_end(&y) => f,
            _ => eval(t1),
        };
        // Which running record each quantity is offered to (descent records after the ascent).
        let quantities: [fn(&Forces) -> f64; 7] = [
            |f| f.dynamic_pressure_pa,
            mach_in_air,
            |f| f.axial_load_g,
            |f| -f.axial_load_g,
            |f| -f.altitude_m,
            incidence_in_air,
            |f| f.dynamic_pressure_pa * f.incidence_rad(),
        ];
        let tr = &*self.tracker;
        let record_of = |i: usize| -> Option<f64> {
            match (i, tr.descending) {
                (0, false) => Some(tr.max_q.value),
                (0, true) => Some(tr.descent_max_q.value),
                (1, false) => Some(tr.max_mach.value),
                (2, false) => Some(tr.max_axial_load.value),
                (3, true) => Some(tr.descent_max_deceleration.value),
                (4, _) if tr.track_min_altitude => Some(tr.min_altitude.value),
                (5, false) if tr.six_dof => Some(tr.max_incidence.value),
                (6, false) if tr.six_dof => Some(tr.max_q_alpha.value),
                _ => None,
            }
        };
        // A step can raise a record only if its ends come within reach of it: within 10 % of it
        // and their own difference (an interior peak cannot rise further above both ends in a
        // step the integrator accepted). The midpoint is flown only for those.
        let candidates: Vec<usize> = (0..quantities.len())
            .filter(|&i| {
                record_of(i).is_some_and(|r| {
                    let q = quantities[i];
                    let (q0, q1) = (q(&f0), q(&f1));
                    !r.is_finite() || q0.max(q1) >= r - 0.1 * r.abs() - (q1 - q0).abs()
                })
            })
            .collect();
        if candidates.is_empty() {
            self.tracker.offer(&f0, t0);
            self.tracker.offer(&f1, t1);
            self.last = Some((t1, f1));
            self.sample_rows(step);
            return;
        }
        let fm = eval(tm);
        self.tracker.offer(&f0, t0);
        self.tracker.offer(&fm, tm);
        self.tracker.offer(&f1, t1);
        // A step holds an interior peak of a quantity where the parabola through its three samples
        // is concave with its vertex inside (a small margin catches peaks at the ends): locate the
        // peak there on the interpolant, so that it is smooth in the inputs, as constraints need.
        for i in candidates {
            let q = quantities[i];
            let (q0, qm, q1) = (q(&f0), q(&fm), q(&f1));
            let curvature = 2.0 * (q0 + q1) - 4.0 * qm;
            if (t1 - t0) <= 0.0 || curvature >= 0.0 {
                continue;
            }
            let vertex = -(4.0 * qm - 3.0 * q0 - q1) / (2.0 * curvature);
            if (-0.05..=1.05).contains(&vertex) {
                let (t, _) = brent_max(&|t| q(&eval(t)), t0, t1);
                let f = eval(t);
                self.tracker.offer(&f, t);
            }
        }
        self.last = Some((t1, f1));
        self.sample_rows(step);
    }
}

#[cfg(test)]
mod tests {
    use super::brent_max;
    use std::cell::Cell;

    #[test]
    fn brent_finds_a_peak_quickly_and_ends_far_from_t_zero() {
        let n = Cell::new(0);
        let f = |t: f64| {
            n.set(n.get() + 1);
            -(t - 2.3).powi(2) + 1.0 + 0.1 * (t - 2.3).powi(3)
        };
        let (t, v) = brent_max(&f, 0.0, 5.0);
        assert!((t - 2.3).abs() < 1e-7 && (v - 1.0).abs() < 1e-14, "{t} {v}");
        assert!(n.get() < 20, "{} evaluations", n.get());
        // A 10 ms step at t = 1e6 s: 1e-8 of it is below an ulp of t; the search still ends.
        let peak = 1e6 + 0.004;
        let (t, _) = brent_max(&|t: f64| -(t - peak).powi(2), 1e6, 1e6 + 0.01);
        assert!((t - peak).abs() < 1e-6, "{t}");
    }
}
