//! Guided ascent: the steering laws against closed forms, engine cutoff, the benchmark planet,
//! and Betts' Delta III optimum checked by an independent element conversion.

mod common;
use ascent::dynamics::spherical;
use common::*;
use serde_json::{json, Value};

fn problem_file(path: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("read")).expect("json")
}

fn fly(v: &Value) -> ascent::flight::Flight {
    let p = ascent::problem::from_value(v, "test.json").expect("valid");
    ascent::flight::fly(&p).expect("flies")
}

/// The inertial velocity at an event, m/s.
fn inertial_at(
    f: &ascent::flight::Flight,
    event: &str,
) -> (nalgebra::Vector3<f64>, nalgebra::Vector3<f64>) {
    let e = f.event(event).unwrap_or_else(|| panic!("no {event}"));
    let c = f.model.inertial(e.time_s, &e.state);
    (c.position_m, c.velocity_m_s)
}

/// One stage with a constant thrust F for `burn` s on a weightless, airless, still planet,
/// steered by `law`; lift-off from the equator at longitude 0 (inertial up = x, east = y).
fn weightless(law: Value, burn: f64, elevation_deg: f64) -> Value {
    json!({
        "name": "tangent check",
        "launch": {"latitude_deg": 0.0, "longitude_deg": 0.0, "altitude_m": 0.0,
                   "rail_length_m": 0.0, "elevation_deg": elevation_deg, "azimuth_deg": 90.0,
                   "epoch_utc": "2000-01-01T12:00:00Z"},
        "environment": {"atmosphere": "vacuum", "gravity": "spherical", "earth_shape": "sphere",
                        "planet": {"mu_m3_s2": 1.0, "radius_m": 1.0e6, "rotation_rad_s": 0.0}},
        "vehicle": {"reference_area_m2": 1.0, "payload_mass_kg": 100.0, "cd_tables": {},
                    "stages": [{"name": "s", "dry_mass_kg": 100.0, "cd_power_on": "none",
                                "engines": [{"name": "e", "propellant_mass_kg": 800.0,
                                             "thrust_n": 40000.0, "burn_time_s": burn,
                                             "rating": "vacuum"}],
                                "thrust_direction": law}]},
        "integrator": {"rtol": 1e-11, "max_step_s": 5.0},
        "stop": {"at": "burnout", "max_time_s": 1000.0, "coast_orbits": 0.0}
    })
}

/// The velocity gained under thrust F along pitch(t), by Simpson's rule over the burn:
/// (up, east) = integral of F / (m0 - mdot t) (sin, cos) pitch(t) dt.
fn quadrature(pitch: &dyn Fn(f64) -> f64, burn: f64) -> (f64, f64) {
    let (f, m0, mdot) = (40000.0, 1000.0, 800.0 / burn);
    let n = 20_000;
    let h = burn / n as f64;
    let (mut up, mut east) = (0.0, 0.0);
    for k in 0..=n {
        let t = k as f64 * h;
        let w = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let a = f / (m0 - mdot * t);
        up += w * a * pitch(t).sin();
        east += w * a * pitch(t).cos();
    }
    (up * h / 3.0, east * h / 3.0)
}

#[test]
fn the_tangent_laws_fly_their_closed_forms() {
    let cd = json!({"none": {"mach": [0.0], "cd": [0.0]}});
    let burn = 60.0;
    let (a, b, c, d) = (0.8, -0.02, 1.0, 0.01);
    type Pitch = Box<dyn Fn(f64) -> f64>;
    let cases: Vec<(Value, Pitch)> = vec![
        (
            json!({"mode": "linear_tangent", "heading_deg": 90.0,
                   "tangent_a": a, "tangent_b_per_s": b}),
            Box::new(move |t: f64| (a + b * t).atan()),
        ),
        (
            json!({"mode": "bilinear_tangent", "heading_deg": 90.0, "tangent_a": a,
                   "tangent_b_per_s": b, "tangent_c": c, "tangent_d_per_s": d}),
            Box::new(move |t: f64| (a + b * t).atan2(c + d * t)),
        ),
    ];
    for (law, pitch) in cases {
        let mut v = weightless(law.clone(), burn, a.atan().to_degrees());
        v["vehicle"]["cd_tables"] = cd.clone();
        let f = fly(&v);
        let (_, vel) = inertial_at(&f, "insertion");
        let (up, east) = quadrature(pitch.as_ref(), burn);
        let speed = up.hypot(east);
        // Inertial axes at lift-off: up = x, east = y (longitude 0 at the epoch).
        assert!(
            (vel.x - up).abs() < 1e-6 * speed,
            "{law}: up {} vs {up}",
            vel.x
        );
        assert!(
            (vel.y - east).abs() < 1e-6 * speed,
            "{law}: east {} vs {east}",
            vel.y
        );
        assert!(vel.z.abs() < 1e-9 * speed, "{law}: out of plane {}", vel.z);
    }
}

#[test]
fn a_pitch_table_is_flown_linearly_between_its_points() {
    // In the local horizon of a weightless planet much larger than the path, the table's pitch
    // is the inertial one to within the path's curvature (60 km on a 1e9 m planet: 6e-5 rad).
    let mut v = weightless(
        json!({"mode": "pitch_table", "heading_deg": 90.0,
               "table": {"time_s": [0.0, 20.0, 60.0], "pitch_deg": [60.0, 40.0, 0.0]}}),
        60.0,
        60.0,
    );
    v["vehicle"]["cd_tables"] = json!({"none": {"mach": [0.0], "cd": [0.0]}});
    v["environment"]["planet"]["radius_m"] = json!(1.0e9);
    let f = fly(&v);
    let (_, vel) = inertial_at(&f, "insertion");
    let pitch = |t: f64| {
        if t < 20.0 {
            (60.0 - t).to_radians()
        } else {
            (40.0 - (t - 20.0)).to_radians()
        }
    };
    let (up, east) = quadrature(&pitch, 60.0);
    let speed = up.hypot(east);
    assert!((vel.x - up).abs() < 2e-4 * speed, "up {} vs {up}", vel.x);
    assert!(
        (vel.y - east).abs() < 2e-4 * speed,
        "east {} vs {east}",
        vel.y
    );
}

#[test]
fn a_cutoff_leaves_the_rest_of_the_propellant_in_the_stage() {
    let v = problem_file("problems/delta3.json");
    let f = fly(&v);
    let delay = v["vehicle"]["stages"][1]["engines"][0]["cutoff"]["delay_s"]
        .as_f64()
        .expect("delay");
    // After the core stage: payload, upper stage dry and all its propellant; then the upper
    // engine's mass flow F / (Isp g0) = 16,820 kg / 700 s for `delay` seconds.
    let mdot = 16_820.0 / 700.0;
    let expected = 4164.0 + 2480.0 + 16_820.0 - mdot * delay;
    let e = f.event("insertion").expect("insertion");
    assert!(
        (e.state[spherical::MASS] - expected).abs() < 1e-6 * expected,
        "{} vs {expected}",
        e.state[spherical::MASS]
    );
    let cut = f.event("upper_engine_cutoff").expect("cutoff event");
    let ignition = f.event("upper_engine_ignition").expect("ignition");
    assert!((cut.time_s - ignition.time_s - delay).abs() < 1e-9);
}

#[test]
fn the_gravity_turn_rises_kicks_holds_and_turns() {
    let v = problem_file("problems/delta3_simple.json");
    let td = &v["vehicle"]["stages"][0]["thrust_direction"];
    let (kick_time, kick) = (
        td["kick_time_s"].as_f64().expect("t"),
        td["kick_deg"].as_f64().expect("k"),
    );
    let f = fly(&v);
    let po = f.event("core_pitch_over").expect("pitch-over");
    assert!((po.time_s - kick_time).abs() < 1e-9);
    // The rise is vertical up to the kick.
    assert!((po.state[spherical::FPA].to_degrees() - 90.0).abs() < 1e-9);
    // The turn begins where the flight-path angle has fallen to the kicked pitch.
    let gt = f.event("core_gravity_turn").expect("gravity turn");
    assert!(gt.time_s > po.time_s + kick / 1.0);
    assert!(
        (gt.state[spherical::FPA].to_degrees() - (90.0 - kick)).abs() < 1e-6,
        "{}",
        gt.state[spherical::FPA].to_degrees()
    );
}

#[test]
fn the_benchmark_planet_starts_at_rest_in_its_own_frame() {
    let v = problem_file("problems/delta3.json");
    let f = fly(&v);
    let (r, vel) = inertial_at(&f, "liftoff");
    let (re, omega, lat) = (6_378_145.0_f64, 7.29211585e-5_f64, 28.5_f64.to_radians());
    // Longitude 0 lies on the inertial x axis at the epoch; the velocity is the surface's.
    assert!((r - nalgebra::Vector3::new(re * lat.cos(), 0.0, re * lat.sin())).norm() < 1e-6);
    assert!((vel - nalgebra::Vector3::new(0.0, omega * re * lat.cos(), 0.0)).norm() < 1e-9);
    // The exponential air at the pad.
    let air = f.model.env.atmosphere_at(0.0);
    assert!((air.density_kg_m3 - 1.225).abs() < 1e-12);
}

/// Classical elements from an inertial state, written here independently of `ascent::orbit`:
/// (a, e, i, RAAN, argument of perigee), angles in degrees.
fn elements(r: [f64; 3], v: [f64; 3], mu: f64) -> (f64, f64, f64, f64, f64) {
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let norm = |a: [f64; 3]| dot(a, a).sqrt();
    let h = cross(r, v);
    let n = [-h[1], h[0], 0.0];
    let (rn, vn) = (norm(r), norm(v));
    let ev: Vec<f64> = (0..3)
        .map(|k| ((vn * vn - mu / rn) * r[k] - dot(r, v) * v[k]) / mu)
        .collect();
    let e = [ev[0], ev[1], ev[2]];
    let a = 1.0 / (2.0 / rn - vn * vn / mu);
    let i = (h[2] / norm(h)).acos().to_degrees();
    let mut raan = n[1].atan2(n[0]).to_degrees();
    if raan < 0.0 {
        raan += 360.0;
    }
    let mut w = (dot(n, e) / (norm(n) * norm(e))).acos().to_degrees();
    if e[2] < 0.0 {
        w = 360.0 - w;
    }
    (a, norm(e), i, raan, w)
}

#[test]
fn the_delta3_optimum_reaches_its_orbit_and_mass() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    ascent_expecting(
        &[
            "optimise",
            "problems/delta3.json",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let o = read_json(&out.join("optimum.json"));
    assert_eq!(o["status"], "converged", "{}", o["reason"]);
    assert_eq!(o["verified"], true);
    let mass = o["objective"]["value"].as_f64().expect("objective");
    // Betts' collocation optimum is 7,529.712 kg (his problem, not this file's bounds); the
    // optimum must come within 0.4 % of it from below (7,501.77 kg measured: 28 kg short, at
    // least 13 of them the file's bounds, README).
    assert!((7_499.6..7_529.72).contains(&mass), "{mass}");
    // Re-fly the optimum at a 1,000 times tighter tolerance.
    let mut v = read_json(&out.join("problem_optimised.json"));
    v["integrator"]["rtol"] = json!(1e-12);
    let f = fly(&v);
    let e = f.event("insertion").expect("insertion");
    let m = e.state[spherical::MASS];
    // Measured 1.3e-10 kg apart.
    assert!((m - mass).abs() < 1e-6, "{m} vs {mass}");
    let (r, vel) = inertial_at(&f, "insertion");
    let (a, ecc, i, raan, w) = elements([r.x, r.y, r.z], [vel.x, vel.y, vel.z], 3.986012e14);
    // Betts' target orbit; measured 2.2 mm in a, 3e-11 in e, 3e-8 deg in the angles.
    assert!((a - 24_361_140.0).abs() < 0.02, "a {a}");
    assert!((ecc - 0.7308).abs() < 1e-9, "e {ecc}");
    for (name, x, target) in [("i", i, 28.5), ("RAAN", raan, 269.8), ("w", w, 130.5)] {
        assert!((x - target).abs() < 1e-6, "{name} {x} vs {target}");
    }
}

#[test]
fn a_thrust_direction_left_out_is_the_file_default() {
    // The struct's Default must match what serde fills in for `{}` (kick rate 1, tangent c 1).
    let parsed: ascent::problem::ThrustDirection = serde_json::from_str("{}").expect("parses");
    assert_eq!(parsed, ascent::problem::ThrustDirection::default());
}

#[test]
fn a_steering_phase_triggered_before_its_stage_steers_takes_over_at_its_start() {
    // The upper stage's second law triggered 100 s after lift-off, long before the stage
    // steers (core separation at 261 s): it takes over at the separation, not never.
    let mut v = problem_file("problems/delta3.json");
    v["vehicle"]["stages"][1]["steering_phases"][0]["at"] =
        json!({"after": "liftoff", "delay_s": 100.0});
    let f = fly(&v);
    let sep = f.event("core_separation").expect("separation");
    let phase = f.event("upper_steering_1").expect("the phase took over");
    assert!((phase.time_s - sep.time_s).abs() < 1e-9, "{}", phase.time_s);
}
