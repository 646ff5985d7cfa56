//! The ground (#24): every body lands at the launch site's height by default, at a stated
//! height, or on a terrain table, not on the ellipsoid.

mod common;
use ascent::flight::{self, Flight};
use ascent::problem;
use common::from_json;
use serde_json::{json, Value};

/// A body dropped at rest from 9,144 m over a still sphere of central gravity, in vacuum.
fn drop(ground: Value) -> Value {
    let mut v = json!({
        "name": "drop",
        "initial_state": {"epoch_utc": "2000-01-01T12:00:00Z", "planet_fixed": {
            "altitude_m": 9144.0, "latitude_deg": 30.0, "longitude_deg": 131.0,
            "speed_m_s": 0.0, "flight_path_angle_deg": 0.0, "azimuth_deg": 0.0}},
        "environment": {"atmosphere": "vacuum", "gravity": "spherical", "earth_shape": "sphere",
                        "earth_rotation": false},
        "vehicle": {"reference_area_m2": 0.01, "payload_mass_kg": 10.0, "cd_tables": {},
                    "stages": []},
        "integrator": {"rtol": 1e-12},
        "stop": {"at": "impact", "max_time_s": 1000.0}
    });
    if let Value::Object(g) = ground {
        for (k, x) in g {
            v["environment"][k] = x;
        }
    }
    v
}

fn impact(f: &Flight) -> &flight::EventRecord {
    f.event("impact").expect("an impact")
}

#[test]
fn a_drop_lands_on_the_stated_ground_at_the_speed_its_energy_gives() {
    let f = flight::fly(&from_json("h", &drop(json!({"ground_height_m": 1000.0})))).unwrap();
    let e = impact(&f);
    let mu: f64 = 3.986_004_418e14;
    let a: f64 = 6_378_137.0;
    let v: f64 = (2.0 * mu * (1.0 / (a + 1000.0) - 1.0 / (a + 9144.0))).sqrt();
    println!(
        "impact at {} m, {} m/s (energy: {v} m/s)",
        e.altitude_m, e.state[3]
    );
    assert!((e.altitude_m - 1000.0).abs() < 1e-6);
    assert!((e.state[3] - v).abs() < 1e-7);
    // Without a stated ground a given-state flight lands on the ellipsoid.
    let f0 = flight::fly(&from_json("0", &drop(json!({})))).unwrap();
    assert!(impact(&f0).altitude_m.abs() < 1e-6);
}

#[test]
fn a_drop_lands_on_the_terrain_under_it() {
    // A tilted plane, h = 500 + 300 (lat - 29) + 200 (lon - 130), which bilinear interpolation
    // holds exactly; the body falls at 30 N 131 E onto 1,000 m.
    let lats = [29.0, 30.5, 31.0];
    let lons = [130.0, 130.7, 132.0];
    let heights: Vec<Vec<f64>> = lats
        .iter()
        .map(|la| {
            lons.iter()
                .map(|lo| 500.0 + 300.0 * (la - 29.0) + 200.0 * (lo - 130.0))
                .collect()
        })
        .collect();
    let ground =
        json!({"terrain": {"latitude_deg": lats, "longitude_deg": lons, "height_m": heights}});
    let f = flight::fly(&from_json("t", &drop(ground))).unwrap();
    let e = impact(&f);
    println!("impact at {} m", e.altitude_m);
    assert!((e.altitude_m - 1000.0).abs() < 1e-6);
}

#[test]
fn a_launched_rocket_lands_at_its_site_s_height() {
    // Calisto from Spaceport America, 1,400 m: before, it fell on through the ground to the
    // ellipsoid (impact 6.6 s and 70 m downrange later).
    let p = problem::load(std::path::Path::new("problems/calisto.json"), &[])
        .unwrap()
        .0;
    let f = flight::fly(&p).unwrap();
    let e = impact(&f);
    assert!((e.altitude_m - 1400.0).abs() < 1e-6, "{} m", e.altitude_m);
    // A stated ground wins over the site's.
    let mut q = p.clone();
    q.environment.ground_height_m = Some(1_000.0);
    let g = flight::fly(&q).unwrap();
    assert!((impact(&g).altitude_m - 1000.0).abs() < 1e-6);
    assert!(impact(&g).time_s > e.time_s);
}

#[test]
fn a_tumbling_spent_stage_falls_at_its_terminal_speed() {
    // The Aerobee's booster given a tumbling descent (Cd 1.2 on its side, 2.6 m x 0.38 m): it
    // lands at the terminal speed sqrt(2 m g / (rho Cd A)) of the air at the ground (0.4 %:
    // gravity there is 9.80 m/s^2 and the fall has not quite settled), sooner and nearer than
    // nose-first (released at 258 m/s, a tumbling booster is stopped by its drag).
    let path = std::path::Path::new("problems/aerobee150a.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["vehicle"]["cd_tables"]["tumbling"] = json!({"mach": [0.0, 5.0], "cd": [1.2, 1.2]});
    let area = 2.6 * 0.38;
    v["vehicle"]["stages"][0]["descent"] =
        json!({"cd_table": "tumbling", "reference_area_m2": area});
    v.as_object_mut().unwrap().remove("dispersions");
    let tumbling = flight::fly(&from_json("tumble", &v)).unwrap();
    let nose = flight::fly(&problem::load(path, &[]).unwrap().0).unwrap();
    let land = |f: &Flight| {
        f.landings
            .iter()
            .find(|l| l.name == "booster")
            .unwrap()
            .clone()
    };
    let (t, n) = (land(&tumbling), land(&nose));
    let mass = t.mass_kg;
    let rho = 1.225; // the ground at Wallops, 0 m
    let g = 9.80;
    let terminal = (2.0 * mass * g / (rho * 1.2 * area)).sqrt();
    let speed = t.event.state[3];
    println!(
        "tumbling: {speed} m/s at {} s (terminal {terminal}); nose-first {} m/s at {} s",
        t.time_s, n.event.state[3], n.time_s
    );
    assert!(
        (speed / terminal - 1.0).abs() < 0.01,
        "{speed} against {terminal}"
    );
    assert!(t.time_s < n.time_s && t.downrange_m < n.downrange_m);
}

#[test]
fn a_body_started_on_the_ground_going_down_has_landed() {
    // NASA's cannonball fired into the ground (flight-path angle -45 deg at 0 m): the altitude
    // never falls through the ground, it starts on it. Before, it flew on underground for
    // 11,153 s to a step-size underflow (found by the numbers fuzz target).
    let text = std::fs::read_to_string("problems/nasa_case09.json").unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["initial_state"]["planet_fixed"]["flight_path_angle_deg"] = json!(-45.0);
    let f = flight::fly(&from_json("into", &v)).unwrap();
    assert_eq!(f.status, flight::FlightStatus::PrematureImpact);
    assert_eq!(impact(&f).time_s, 0.0);
}
