//! The spherical equations against their Cartesian twin, conservation laws and J2 nodal regression.

use ascent::dynamics::cartesian::CartesianState;
use ascent::dynamics::frames;
use ascent::dynamics::spherical::{self, SphericalState};
use ascent::flight::{Config, Model};
use ascent::integrate::{self, Direction, Event, NoObserver, Settings, Stats};
use ascent::problem;
use nalgebra::{SVector, Vector3};
use std::path::Path;

fn load(name: &str) -> problem::Problem {
    problem::load(Path::new(&format!("problems/{name}")), &[])
        .expect("problem loads")
        .0
}

fn settings<const N: usize>(rtol: f64, atol: SVector<f64, N>) -> Settings<N> {
    Settings {
        rtol,
        atol,
        offset: nalgebra::SVector::zeros(),
        relative: nalgebra::SVector::repeat(1.0),
        step_s: 0.0,
        max_step_s: 60.0,
        min_step_s: 1e-12,
        max_steps: 10_000_000,
    }
}

/// Absolute floors of the spherical state's components (the body axis is not integrated here:
/// infinite floors leave it out of the error norm).
fn floors() -> SVector<f64, 11> {
    SVector::<f64, 11>::from([
        1e3,
        1e-3,
        1e-3,
        10.0,
        1e-3,
        1e-3,
        1.0,
        1e3,
        f64::INFINITY,
        f64::INFINITY,
        f64::INFINITY,
    ])
}

fn fly_both(
    model: &Model,
    cfg: &Config,
    y0: SphericalState,
    t0: f64,
    t1: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let rtol = 1e-12;
    let floors = floors();
    let mut st = Stats::default();
    let f_s = |t: f64, y: &SphericalState| model.spherical_rhs(cfg, t, y).0;
    let s = integrate::dopri5(
        &f_s,
        t0,
        y0,
        t1,
        &[],
        &settings(rtol, floors * rtol),
        &mut NoObserver,
        &mut st,
    )
    .expect("spherical");
    let c0 = model.inertial(t0, &y0);
    let yc0 = CartesianState::from([
        c0.position_m.x,
        c0.position_m.y,
        c0.position_m.z,
        c0.velocity_m_s.x,
        c0.velocity_m_s.y,
        c0.velocity_m_s.z,
        y0[spherical::MASS],
    ]);
    let f_c = |t: f64, y: &CartesianState| model.cartesian_rhs(cfg, t, y);
    let atol_c = SVector::<f64, 7>::from([1e3, 1e3, 1e3, 10.0, 10.0, 10.0, 1.0]) * rtol;
    let c = integrate::dopri5(
        &f_c,
        t0,
        yc0,
        t1,
        &[],
        &settings(rtol, atol_c),
        &mut NoObserver,
        &mut st,
    )
    .expect("cartesian");
    let r_s = model.inertial(t1, &s.y).position_m;
    let r_c = Vector3::new(c.y[0], c.y[1], c.y[2]);
    (r_s, r_c)
}

/// The Aerobee's sustainer burning off the rail at 2 km, at `speed` m/s and path angle `fpa_deg`.
fn sustainer_burning(
    p: &problem::Problem,
    speed: f64,
    fpa_deg: f64,
) -> (Model, Config, SphericalState) {
    let (model, mut cfg, _) = Model::new(p).expect("model");
    cfg.on_rail = false;
    cfg.lowest = 1;
    cfg.ignited_at = vec![None, Some(0.0)];
    let delta = 37.6_f64.to_radians();
    let y0 = SphericalState::from([
        model.env.shape.radius_m(delta) + 2_000.0,
        delta,
        -1.3,
        speed,
        fpa_deg.to_radians(),
        80_f64.to_radians(),
        600.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ]);
    (model, cfg, y0)
}

#[test]
fn powered_ascent_agrees_with_the_cartesian_formulation() {
    // The Aerobee's sustainer burning, drag on, J2-J4, rotating Earth: 45 s of powered flight from
    // 2 km at 500 m/s, and a thrust held in a fixed local attitude too.
    let p = load("aerobee150a.json");
    let (model, cfg, y0) = sustainer_burning(&p, 500.0, 75.0);
    let (r_s, r_c) = fly_both(&model, &cfg, y0, 1.0, 46.0);
    let d = (r_s - r_c).norm();
    // Measured 1.4e-6 m (the tolerance sits within 10x of it).
    assert!(d < 1e-5, "powered ascent differs by {d} m");
}

#[test]
fn thrust_off_the_velocity_agrees_with_the_cartesian_formulation() {
    // The paper's thrust angles epsilon and mu put thrust on the normal and side axes, a_n and a_s
    // of the spherical equations: the Cartesian twin checks their signs and projections.
    let mut p = load("aerobee150a.json");
    p.vehicle.stages[1].thrust_direction.mode = problem::ThrustMode::Relative;
    p.vehicle.stages[1].thrust_direction.epsilon_deg = 8.0;
    p.vehicle.stages[1].thrust_direction.mu_deg = -5.0;
    let (model, cfg, y0) = sustainer_burning(&p, 500.0, 60.0);
    let (r_s, r_c) = fly_both(&model, &cfg, y0, 1.0, 46.0);
    let d = (r_s - r_c).norm();
    // Measured 3.9e-7 m.
    assert!(d < 3e-6, "thrust at epsilon, mu: {d} m");
}

#[test]
fn powered_ascent_in_a_wind_agrees_with_the_cartesian_formulation() {
    // Drag and a weathercocking thrust axis on the air-relative velocity, through a sheared
    // profile, in both formulations.
    let mut p = load("aerobee150a.json");
    p.environment.wind = Some(problem::Wind::table(
        vec![0.0, 5_000.0, 15_000.0],
        vec![4.0, 15.0, 30.0],
        vec![250.0, 300.0, 20.0],
    ));
    let (model, cfg, y0) = sustainer_burning(&p, 300.0, 75.0);
    let (r_s, r_c) = fly_both(&model, &cfg, y0, 1.0, 46.0);
    let d = (r_s - r_c).norm();
    // Measured 3.8e-6 m.
    assert!(d < 3e-5, "powered ascent in wind differs by {d} m");
}

#[test]
fn coasting_orbit_agrees_with_the_cartesian_formulation() {
    let p = load("orbit_leo.json");
    let (model, cfg, y0) = Model::new(&p).expect("model");
    let (r_s, r_c) = fly_both(&model, &cfg, y0, 0.0, 2.0 * 5_550.0);
    let d = (r_s - r_c).norm();
    // Measured 1.16e-4 m after two revolutions.
    assert!(d < 1e-3, "two orbits differ by {d} m");
}

/// Inertial energy v^2/2 - U and the polar angular momentum (r x v)_z: both conserved by an
/// axisymmetric, time-independent field in the inertial frame.
fn invariants(model: &Model, t: f64, y: &SphericalState) -> (f64, f64) {
    let c = model.inertial(t, y);
    let r = c.position_m.norm();
    let delta = (c.position_m.z / r).asin();
    let energy = 0.5 * c.velocity_m_s.norm_squared() - model.env.gravity.potential(r, delta);
    (energy, c.position_m.cross(&c.velocity_m_s).z)
}

#[test]
fn energy_and_polar_angular_momentum_are_conserved_over_ten_orbits() {
    let p = load("orbit_leo.json");
    let (model, cfg, y0) = Model::new(&p).expect("model");
    let rtol = 1e-12;
    let floors = floors();
    let f = |t: f64, y: &SphericalState| model.spherical_rhs(&cfg, t, y).0;
    let mut st = Stats::default();
    let out = integrate::dopri5(
        &f,
        0.0,
        y0,
        10.0 * 5_550.0,
        &[],
        &settings(rtol, floors * rtol),
        &mut NoObserver,
        &mut st,
    )
    .expect("ok");
    let (e0, h0) = invariants(&model, 0.0, &y0);
    let (e1, h1) = invariants(&model, out.t, &out.y);
    // Measured 1.6e-14 (energy) and 1.8e-13 (h_z) over ten revolutions at rtol 1e-12.
    assert!(
        ((e1 - e0) / e0).abs() < 1e-13,
        "energy drift {}",
        (e1 - e0) / e0
    );
    assert!(
        ((h1 - h0) / h0).abs() < 1e-12,
        "h_z drift {}",
        (h1 - h0) / h0
    );
}

/// The right ascension of the node at each ascending-node crossing (z = 0 rising, inertial frame).
fn node_crossings(
    model: &Model,
    cfg: &Config,
    y0: SphericalState,
    t_end: f64,
) -> Vec<(f64, f64, f64)> {
    let rtol = 1e-11;
    let floors = floors();
    let f = |t: f64, y: &SphericalState| model.spherical_rhs(cfg, t, y).0;
    let z = |t: f64, y: &SphericalState| model.inertial(t, y).position_m.z;
    let ev = [Event {
        g: &z,
        direction: Direction::Rising,
    }];
    let (mut t, mut y) = (0.0, y0);
    let mut st = Stats::default();
    let mut out = Vec::new();
    loop {
        let o = integrate::dopri5(
            &f,
            t,
            y,
            t_end,
            &ev,
            &settings(rtol, floors * rtol),
            &mut NoObserver,
            &mut st,
        )
        .expect("ok");
        t = o.t;
        y = o.y;
        if o.event.is_none() {
            break;
        }
        let c = model.inertial(t, &y);
        let el = ascent::orbit::elements_from_state(
            &c.position_m,
            &c.velocity_m_s,
            model.env.gravity.mu_m3_s2,
        );
        out.push((t, el.raan_rad, el.semi_major_axis_m));
    }
    out
}

#[test]
fn j2_nodal_regression_and_nodal_period_match_theory() {
    let mut p = load("orbit_leo.json");
    p.environment.gravity = ascent::gravity::GravityModel::J2;
    let (model, cfg, y0) = Model::new(&p).expect("model");
    let nodes = node_crossings(&model, &cfg, y0, 86_400.0);
    assert!(nodes.len() >= 14, "{} node crossings", nodes.len());
    let (t_a, raan_a, _) = nodes[0];
    let (t_b, raan_b, _) = nodes[nodes.len() - 1];
    let mut d_raan = raan_b - raan_a;
    if d_raan > std::f64::consts::PI {
        d_raan -= std::f64::consts::TAU;
    }
    let rate = d_raan / (t_b - t_a);
    // -3/2 n J2 (Re/p)^2 cos i, with the problem's mean elements.
    let g = &model.env.gravity;
    let (a, e, i) = (6_778_137.0_f64, 0.0005_f64, 51.6_f64.to_radians());
    let n = (g.mu_m3_s2 / a.powi(3)).sqrt();
    let pr = a * (1.0 - e * e);
    let expect = -1.5 * n * g.j[0] * (g.radius_m / pr).powi(2) * i.cos();
    assert!(
        ((rate - expect) / expect).abs() < 0.01,
        "nodal rate {rate} vs {expect}"
    );
    // Nodal period 2 pi / (M' + w'), with the secular J2 rates (Vallado §9.6):
    // M' + w' = n_bar [1 + 3/4 J2 (Re/p)^2 (6 - 8 sin^2 i)], n_bar from the mean semi-major axis,
    // taken as the orbit average of the osculating one.
    let mean_a = mean_semi_major_axis(&model, &cfg, y0, t_a);
    let n_bar = (g.mu_m3_s2 / mean_a.powi(3)).sqrt();
    let k = 0.75 * g.j[0] * (g.radius_m / (mean_a * (1.0 - e * e))).powi(2);
    let expect_period = std::f64::consts::TAU / (n_bar * (1.0 + k * (6.0 - 8.0 * i.sin().powi(2))));
    let period = (t_b - t_a) / (nodes.len() - 1) as f64;
    assert!(
        ((period - expect_period) / expect_period).abs() < 2e-4,
        "nodal period {period} vs {expect_period}"
    );
    let _ = frames::julian_date(0.0);
}

struct MeanA<'a> {
    model: &'a Model,
    sum: f64,
    n: usize,
}

impl integrate::StepObserver<11> for MeanA<'_> {
    fn on_step<D: integrate::Dense<11>>(&mut self, step: &D) {
        for k in 0..10 {
            let t = step.t_start() + (step.t_end() - step.t_start()) * (k as f64 + 0.5) / 10.0;
            let c = self.model.inertial(t, &step.eval(t));
            let el = ascent::orbit::elements_from_state(
                &c.position_m,
                &c.velocity_m_s,
                self.model.env.gravity.mu_m3_s2,
            );
            // Weight by time: equal sub-intervals of each step.
            self.sum += el.semi_major_axis_m * (step.t_end() - step.t_start()) / 10.0;
            self.n += 1;
        }
    }
}

fn mean_semi_major_axis(model: &Model, cfg: &Config, y0: SphericalState, t_node: f64) -> f64 {
    let rtol = 1e-11;
    let floors = floors();
    let f = |t: f64, y: &SphericalState| model.spherical_rhs(cfg, t, y).0;
    let mut st = Stats::default();
    let to_node = integrate::dopri5(
        &f,
        0.0,
        y0,
        t_node,
        &[],
        &settings(rtol, floors * rtol),
        &mut NoObserver,
        &mut st,
    )
    .expect("ok");
    let mut obs = MeanA {
        model,
        sum: 0.0,
        n: 0,
    };
    let span = 5_550.0;
    integrate::dopri5(
        &f,
        t_node,
        to_node.y,
        t_node + span,
        &[],
        &settings(rtol, floors * rtol),
        &mut obs,
        &mut st,
    )
    .expect("ok");
    assert!(obs.n > 0);
    obs.sum / span
}
