//! Attitudes the way unguided vehicles hold them, the pad, the pitch-over kick, drag per stage
//! configuration, and triggers on conditions.

use ascent::dynamics::frames::{self, LocalHorizon};
use ascent::flight::{self, Flight, FlyOptions, Model};
use ascent::problem::{self, StopAt};
use nalgebra::Vector3;
use std::path::Path;

fn load(file: &str, overrides: &[(&str, f64)]) -> problem::Problem {
    let o: Vec<(String, f64)> = overrides.iter().map(|(p, v)| (p.to_string(), *v)).collect();
    problem::load(Path::new(file), &o).expect("loads").0
}

/// Fly to `t_s` and return the flight (its final configuration is the one at `t_s`).
fn fly_until(mut p: problem::Problem, t_s: f64) -> Flight {
    p.stop.at = StopAt::Time;
    p.stop.max_time_s = t_s;
    flight::fly_with(
        &p,
        &FlyOptions {
            record: false,
            ..Default::default()
        },
    )
    .expect("flies")
}

fn event_time(f: &Flight, name: &str) -> f64 {
    f.event(name).unwrap_or_else(|| panic!("{name}")).time_s
}

#[test]
fn an_attitude_in_the_launch_frame_is_the_range_documents_direction_held_in_inertial_space() {
    // leo_cubesat's stage 2 holds (pitch, heading) of the launch point's geodetic horizon.
    let p = load("problems/leo_cubesat.json", &[]);
    let td = &p.vehicle.stages[1].thrust_direction;
    let (el, az) = (td.pitch_deg.to_radians(), td.heading_deg.to_radians());
    let l = p.launch.as_ref().expect("launch");
    // Independently: the geodetic horizon from the ellipsoid normal, in ECEF, turned by GMST.
    let (phi, lam) = (l.latitude_deg.to_radians(), l.longitude_deg.to_radians());
    let east = Vector3::new(-lam.sin(), lam.cos(), 0.0);
    let north = Vector3::new(-phi.sin() * lam.cos(), -phi.sin() * lam.sin(), phi.cos());
    let up = Vector3::new(phi.cos() * lam.cos(), phi.cos() * lam.sin(), phi.sin());
    let ecef = east * (el.cos() * az.sin()) + north * (el.cos() * az.cos()) + up * el.sin();
    let jd = frames::julian_date(1_517_634_180.0); // 2018-02-03T05:03:00Z
    let expected = frames::rot_z(frames::gmst_rad(jd)) * ecef;
    let full = flight::fly(&p).expect("flies");
    let mid_stage2 =
        0.5 * (event_time(&full, "motor2_ignition") + event_time(&full, "motor2_burnout"));
    let mid_stage3 =
        0.5 * (event_time(&full, "motor3_ignition") + event_time(&full, "motor3_burnout"));
    for t in [mid_stage2, mid_stage3] {
        let axis = fly_until(p.clone(), t)
            .final_config
            .axis
            .expect("held axis");
        assert!(
            (axis - expected).norm() < 1e-12,
            "t = {t}: {axis:?} against {expected:?}"
        );
    }
}

#[test]
fn a_stage_without_attitude_control_keeps_the_stacks_axis() {
    // ss520_5 with stage 2 turned from its velocity by epsilon at the capture (the rhumb-line
    // section's jettison); until then it keeps stage 1's axis, which flew along the velocity;
    // stage 3 inherits.
    let (_, mut v) = problem::load(Path::new("problems/ss520_5.json"), &[]).expect("loads");
    v["vehicle"]["stages"][1]["thrust_direction"] = serde_json::json!({"mode": "inertial",
        "frame": "velocity", "epsilon_deg": -48.0, "mu_deg": 0.0,
        "capture": {"after": "rhumb_line_section_jettison"}});
    let p = problem::from_value(&v, "x").expect("valid");
    let eps = p.vehicle.stages[1].thrust_direction.epsilon_deg;
    let full = flight::fly(&p).expect("flies");
    let (model, _, _) = Model::new(&p).expect("model");
    let inertial_velocity_direction = |name: &str| {
        let e = full.event(name).expect(name);
        let y = &e.state;
        let u = frames::direction_enu(y[4], y[5]);
        LocalHorizon::new(y[1], y[2] + model.theta_rad(e.time_s)).from_local(&u)
    };
    let sep = event_time(&full, "stage1_separation");
    let capture = event_time(&full, "stage2_attitude");
    assert!(
        (capture - event_time(&full, "rhumb_line_section_jettison")).abs() < 1e-12,
        "captured at {capture}"
    );
    // Between separation and capture: the axis stage 1 had at separation.
    let before = fly_until(p.clone(), 0.5 * (sep + capture))
        .final_config
        .axis
        .expect("axis");
    assert!((before - inertial_velocity_direction("stage1_separation")).norm() < 1e-12);
    // After: epsilon from the velocity at the capture, in its vertical plane.
    let after = fly_until(p.clone(), capture + 1.0)
        .final_config
        .axis
        .expect("axis");
    let v_capture = inertial_velocity_direction("stage2_attitude");
    let angle = after.dot(&v_capture).clamp(-1.0, 1.0).acos().to_degrees();
    assert!((angle - eps.abs()).abs() < 1e-9, "{angle} against {eps}");
    let mid_stage3 =
        0.5 * (event_time(&full, "motor3_ignition") + event_time(&full, "motor3_burnout"));
    let third = fly_until(p, mid_stage3).final_config.axis.expect("axis");
    assert!((third - after).norm() < 1e-12);
}

#[test]
fn a_negative_kick_raises_the_flight_path_angle() {
    let with_kick = |kick: f64| {
        let mut p = load("problems/aerobee150a.json", &[]);
        p.sequence.pitch_over = Some(problem::PitchOver {
            time_s: 5.0,
            kick_deg: kick,
        });
        let f = flight::fly(&p).expect("flies");
        f.event("pitch_over").expect("kick").state[4].to_degrees()
    };
    let (none, up, down) = (with_kick(0.0), with_kick(-2.0), with_kick(2.0));
    assert!((up - none - 2.0).abs() < 1e-9, "{up} {none}");
    assert!((none - down - 2.0).abs() < 1e-9, "{down} {none}");
}

#[test]
fn a_pad_holds_the_vehicle_until_its_thrust_exceeds_its_weight() {
    // Vertical, non-rotating spherical Earth with point-mass gravity: a 100 kg vehicle whose
    // thrust rises linearly, F = k t. It stays down until k t = m(t) g, with m(t) = m0 - c k t^2 / 2
    // (c = m_p / I): then it rises.
    let text = r#"{
      "name": "pad", "launch": {"latitude_deg": 0, "longitude_deg": 0, "rail_length_m": 0,
        "elevation_deg": 90, "azimuth_deg": 90},
      "environment": {"atmosphere": "vacuum", "gravity": "spherical", "earth_shape": "sphere",
        "earth_rotation": false},
      "vehicle": {"reference_area_m2": 0.01, "payload_mass_kg": 50, "cd_tables": {"c": {"mach": [0], "cd": [0]}},
        "stages": [{"name": "s", "dry_mass_kg": 30, "cd_power_on": "c",
          "engines": [{"name": "m", "propellant_mass_kg": 20, "rating": "vacuum",
            "thrust_table": {"time_s": [0, 4], "thrust_n": [0, 4000]}}]}]},
      "integrator": {"output_interval_s": 0.001, "rtol": 1e-12},
      "stop": {"at": "time", "max_time_s": 3}
    }"#;
    let v = problem::parse_json(text, "pad").expect("json");
    let p = problem::from_value(&v, "pad").expect("valid");
    let f = flight::fly(&p).expect("flies");
    let g = ascent::gravity::MU_EARTH_M3_S2 / ascent::earth::EQUATORIAL_RADIUS_M.powi(2);
    let (k, m0, c) = (1000.0, 100.0, 20.0 / 8000.0);
    // k t = (m0 - c k t^2 / 2) g  =>  (c k g / 2) t^2 + k t - m0 g = 0.
    let a = c * k * g / 2.0;
    let t_star = (-k + (k * k + 4.0 * a * m0 * g).sqrt()) / (2.0 * a);
    let first_moving = f
        .tracker
        .samples
        .iter()
        .find(|s| s.speed_m_s > 0.0)
        .expect("it lifts off");
    assert!(
        first_moving.time_s > t_star && first_moving.time_s <= t_star + 0.0011,
        "moves at {} s, thrust equals weight at {t_star} s",
        first_moving.time_s
    );
    assert!(event_time(&f, "rail_exit") > t_star);
}

#[test]
fn each_configuration_flies_with_its_own_area_and_table() {
    // Aerobee: the booster stage with its own area, a jettison during its burn changing table and
    // area, then the sustainer with the vehicle's default area.
    let (_, mut v) = problem::load(Path::new("problems/aerobee150a.json"), &[]).expect("loads");
    v["vehicle"]["stages"][0]["reference_area_m2"] = serde_json::json!(0.2);
    v["vehicle"]["jettisons"] = serde_json::json!([{"name": "cover", "mass_kg": 1.0,
        "at": {"after": "liftoff", "delay_s": 1.5}, "cd_power_on": "power_on", "reference_area_m2": 0.15}]);
    let p = problem::from_value(&v, "x").expect("valid");
    let f = flight::fly(&p).expect("flies");
    let table = |name: &str, mach: f64| p.vehicle.cd_tables[name].cd_at(mach);
    let check = |t: f64, area: f64, name: &str| {
        let s = f
            .tracker
            .samples
            .iter()
            .find(|s| (s.time_s - t).abs() < 1e-9)
            .expect("sample");
        let expected = s.dynamic_pressure_pa * area * table(name, s.mach);
        assert!(
            (s.drag_n - expected).abs() < 1e-9 * expected,
            "t = {t}: {} against {expected}",
            s.drag_n
        );
    };
    check(1.0, 0.2, "with_booster");
    check(2.0, 0.15, "power_on");
    check(10.0, 0.114, "power_on");
}

#[test]
fn a_condition_trigger_fires_where_its_last_condition_comes_to_hold() {
    // leo_cubesat's fairing: after stage-1 burnout, once above 95 km and below 100 Pa.
    let p = load("problems/leo_cubesat.json", &[]);
    let f = flight::fly(&p).expect("flies");
    let e = f.event("nose_fairing_jettison").expect("jettison");
    assert!(e.time_s > event_time(&f, "stage1_burnout"));
    let (model, _, _) = Model::new(&p).expect("model");
    let rho = model.env.atmosphere_at(e.altitude_m).density_kg_m3;
    let q = 0.5 * rho * e.state[3] * e.state[3];
    assert!(
        e.altitude_m >= 95_000.0 - 1e-6 && q <= 100.0 + 1e-6,
        "{} m, {q} Pa",
        e.altitude_m
    );
    let at_altitude = (e.altitude_m - 95_000.0).abs() < 1e-3;
    let at_pressure = (q - 100.0).abs() < 1e-6;
    assert!(at_altitude || at_pressure, "{} m, {q} Pa", e.altitude_m);
}

#[test]
fn a_capture_before_its_stage_is_the_lowest_is_said_and_taken_at_the_stage_s_start() {
    // leo_cubesat's stage 2 captures its attitude at the rhumb-line section's jettison, just
    // after stage 1 separates. Captured 20 s earlier (while stage 1 still burns), the attitude
    // can only be taken when stage 2 is the lowest: the events say when each happened.
    let mut p = problem::load(std::path::Path::new("problems/leo_cubesat.json"), &[])
        .unwrap()
        .0;
    let sep = flight::fly(&p)
        .unwrap()
        .event("stage1_separation")
        .unwrap()
        .time_s;
    let c = p.vehicle.stages[1]
        .thrust_direction
        .capture
        .as_mut()
        .expect("a capture");
    c.after = "liftoff".into();
    c.delay_s = sep - 20.0;
    let f = flight::fly(&p).unwrap();
    let deferred = f.event("stage2_capture_deferred").expect("said");
    assert!((deferred.time_s - (sep - 20.0)).abs() < 1e-9);
    let taken = f.event("stage2_attitude").expect("taken");
    let sep2 = f.event("stage1_separation").unwrap().time_s;
    assert!(
        (taken.time_s - sep2).abs() < 1e-9,
        "{} against {sep2}",
        taken.time_s
    );
}
