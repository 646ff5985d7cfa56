//! Flights through every state a user can state (#24): from rest, straight up through apogee,
//! over a pole, into a wind, whatever the heading typed for a body at rest. The spherical state
//! is singular there; `integrator.state` `auto` flies those phases in planet-fixed Cartesian
//! coordinates, checked here against closed forms, the rigid body and the spherical state
//! itself where it is regular.

mod common;
use ascent::flight::{self, Flight, FlightStatus};
use ascent::problem;
use common::from_json;
use serde_json::{json, Value};

/// NASA check-case 1 (a sphere dropped from 9,144 m at rest) as the point mass, its heading,
/// gravity and wind as given.
fn drop(heading_deg: f64, gravity: &str, wind_from_north_m_s: f64) -> Value {
    let text = std::fs::read_to_string("problems/nasa_case01.json").unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["dynamics"] = json!("3dof");
    v["initial_state"]["planet_fixed"]["azimuth_deg"] = json!(heading_deg);
    v["environment"]["gravity"] = json!(gravity);
    if wind_from_north_m_s > 0.0 {
        v["environment"]["wind"] = json!({"speed_m_s": wind_from_north_m_s, "from_deg": 0.0});
        v["vehicle"]["cd_tables"] = json!({"sphere": {"mach": [0.0, 2.0], "cd": [0.1, 0.1]}});
        v["vehicle"]["payload_cd_table"] = json!("sphere");
    }
    v
}

fn fly(p: &problem::Problem) -> Flight {
    let f = flight::fly(p).expect("flies");
    assert!(
        matches!(f.status, FlightStatus::Completed | FlightStatus::Impact),
        "{:?}: {:?}",
        f.status,
        f.message
    );
    f
}

/// East and north displacement of the final state from the start, m (planet-fixed).
fn drift(f: &Flight) -> (f64, f64) {
    let s = f.tracker.samples.first().unwrap();
    let e = f.tracker.samples.last().unwrap();
    let r = e.radius_m;
    let east = (e.longitude_deg - s.longitude_deg).to_radians() * r;
    let north = (e.geocentric_latitude_deg - s.geocentric_latitude_deg).to_radians() * r;
    (east, north)
}

#[test]
fn a_body_at_rest_drifts_alike_whatever_heading_it_was_given() {
    // At rest the heading means nothing: 0, 45 and 89 deg must fly the same flight. Before the
    // Cartesian state, heading 0 lost the whole Coriolis drift and 45 / 89 deg stopped on
    // step-size underflow at 1.1e-4 s.
    let flights: Vec<Flight> = [0.0, 45.0, 89.0]
        .iter()
        .map(|&h| fly(&from_json(&format!("h{h}"), &drop(h, "j2", 0.0))))
        .collect();
    let (e0, n0) = drift(&flights[0]);
    println!("drift east {e0} m, north {n0:e} m");
    // The closed form of a drop from rest on the equator in uniform gravity: (1/3) w g t^3,
    // with g the effective gravity at the start (J2 field less the centrifugal term): 6.4004 m
    // at 30 s; flown 6.40065 m (the field grows by 0.14 % over the 4.4 km fallen).
    let (mu, a, j2, w) = (3.986_004_418e14, 6_378_137.0, 1.082_626_68e-3, 7.292_115e-5);
    let r0: f64 = a + 9_144.0;
    let g = mu / (r0 * r0) * (1.0 + 1.5 * j2 * (a / r0).powi(2)) - w * w * r0;
    let closed = w * g * 30.0_f64.powi(3) / 3.0;
    println!("closed form {closed} m");
    assert!(
        (e0 / closed - 1.0).abs() < 2e-4,
        "east drift {e0} m against {closed} m"
    );
    assert!(n0.abs() < 1e-6, "north drift {n0} m");
    for f in &flights[1..] {
        let (e, n) = drift(f);
        assert!(
            (e - e0).abs() < 1e-9 && (n - n0).abs() < 1e-9,
            "{e} {n} against {e0} {n0}"
        );
        let (a, b) = (f.final_state, flights[0].final_state);
        assert!(
            (a[0] - b[0]).abs() < 1e-9,
            "radius {} against {}",
            a[0],
            b[0]
        );
    }
}

#[test]
fn the_default_gravity_moves_a_drop_by_its_j3_term_only() {
    // J2-J4 (the default) against J2: at the equator J4 has no latitudinal pull and J3 pulls
    // south at 1.5 (mu/r^2) J3 (a/r)^3 (3.7e-5 m/s^2): 1.7 cm in 30 s, the same for every
    // heading (before: step-size underflow, the heading's singularity at rest).
    let base = fly(&from_json("j2", &drop(0.0, "j2", 0.0)));
    let (e_j2, _) = drift(&base);
    let (mu, a, j3) = (3.986_004_418e14, 6_378_137.0_f64, -2.532_153_06e-6);
    let r0: f64 = a + 9_144.0;
    let south = 1.5 * mu / (r0 * r0) * j3 * (a / r0).powi(3) * 30.0_f64.powi(2) / 2.0;
    for h in [0.0, 45.0, 89.0] {
        let f = fly(&from_json(&format!("j4_{h}"), &drop(h, "j2-j4", 0.0)));
        let (e, n) = drift(&f);
        println!(
            "heading {h}: east {e} m ({:e} m from J2's), north {n:e} m ({south:e})",
            e - e_j2
        );
        assert!(
            (n / south - 1.0).abs() < 2e-3,
            "north {n} m against {south} m"
        );
        // J3 and J4 change the radial pull by parts in 1e6: the east drift by 19 micrometres.
        assert!((e - e_j2).abs() < 5e-5, "east {e} m against J2's {e_j2} m");
    }
}

#[test]
fn a_drop_into_a_wind_flies_at_every_tolerance() {
    // A north wind pushes the sphere sideways from rest; before, the spherical state stopped on
    // step-size underflow at rtol 1e-12 and 1e-13 where the speed passed 1e-3 m/s.
    let mut last = None;
    for rtol in [1e-8, 1e-10, 1e-12, 1e-13] {
        let mut v = drop(45.0, "j2-j4", 10.0);
        v["integrator"]["rtol"] = json!(rtol);
        let f = fly(&from_json(&format!("wind{rtol:e}"), &v));
        let (e, n) = drift(&f);
        println!(
            "rtol {rtol:e}: east {e} m, north {n} m, {} steps",
            f.stats.steps
        );
        // Blown south by a north wind.
        assert!(n < -10.0, "north {n} m");
        if let Some((e1, n1)) = last {
            // Measured: 4.4e-7 m between rtol 1e-8 and 1e-10, 1e-8 m below.
            let (e1, n1): (f64, f64) = (e1, n1);
            assert!((e - e1).abs() < 1e-6 && (n - n1).abs() < 1e-6);
        }
        last = Some((e, n));
    }
}

/// A ballistic body in vacuum over a still, spherical planet of spherical gravity, from
/// (`lat`, 0) at `speed` and flight-path angle `fpa` toward `heading`, to impact.
fn ballistic(lat: f64, heading: f64, speed: f64, fpa: f64, state: &str) -> Value {
    json!({
        "name": "ballistic",
        "initial_state": {
            "epoch_utc": "2000-01-01T12:00:00Z",
            "planet_fixed": {
                "altitude_m": 0.0, "latitude_deg": lat, "longitude_deg": 0.0,
                "speed_m_s": speed, "flight_path_angle_deg": fpa, "azimuth_deg": heading
            }
        },
        "environment": {
            "atmosphere": "us76-hybrid", "gravity": "spherical", "earth_shape": "sphere",
            "earth_rotation": false
        },
        "vehicle": {"reference_area_m2": 0.01, "payload_mass_kg": 10.0, "cd_tables": {},
                    "stages": []},
        "integrator": {"rtol": 1e-11, "output_interval_s": 1.0, "state": state},
        "stop": {"at": "impact", "max_time_s": 2000.0}
    })
}

#[test]
fn a_flight_over_the_pole_is_the_same_flight_along_the_equator() {
    // On a still sphere in a central field every great circle is alike: a shot across the
    // North pole (from 89.5 deg N, heading north) must fly as the same shot along the equator.
    // The spherical state's longitude rate carries 1 / cos(latitude); `auto` takes the
    // Cartesian state near the pole.
    let polar = fly(&from_json(
        "polar",
        &ballistic(89.5, 0.0, 2_000.0, 45.0, "auto"),
    ));
    let equator = fly(&from_json(
        "equator",
        &ballistic(0.0, 90.0, 2_000.0, 45.0, "spherical"),
    ));
    let (a, b) = (
        polar.tracker.samples.last().unwrap(),
        equator.tracker.samples.last().unwrap(),
    );
    println!(
        "polar: {} s, {} m downrange, {} lat; equator {} s, {} m",
        a.time_s, a.downrange_m, a.geocentric_latitude_deg, b.time_s, b.downrange_m
    );
    // Across the pole: from 89.5 N down the other side of the meridian.
    assert!(a.geocentric_latitude_deg < 89.5 && (a.longitude_deg.abs() - 180.0).abs() < 1e-9);
    assert!((polar.final_time_s - equator.final_time_s).abs() < 1e-7);
    // Measured: 7.8e-7 m apart after 422 km.
    let apart = (a.downrange_m - b.downrange_m).abs();
    assert!(apart < 1e-5, "{} against {}", a.downrange_m, b.downrange_m);
    assert!((a.speed_m_s - b.speed_m_s).abs() < 1e-7);
    for (p, e) in polar.tracker.samples.iter().zip(&equator.tracker.samples) {
        assert!(
            (p.altitude_m - e.altitude_m).abs() < 1e-4,
            "t {}: {} against {}",
            p.time_s,
            p.altitude_m,
            e.altitude_m
        );
    }
}

#[test]
fn a_vertical_shot_rises_and_falls_by_its_energy() {
    // Straight up and back (the heading undefined all the way, the flight-path angle +-90 deg):
    // the apogee from the energy, mu/r0 - v0^2/2 = mu/r_apogee, and the fall back to the pad at
    // the launch speed after twice the rise.
    let f = fly(&from_json(
        "vertical",
        &ballistic(30.0, 0.0, 1_000.0, 90.0, "auto"),
    ));
    let mu = 3.986_004_418e14;
    let r0 = 6_378_137.0;
    let r_apogee = 1.0 / (1.0 / r0 - 1_000.0_f64.powi(2) / (2.0 * mu));
    let apogee = f.event("apogee").expect("an apogee");
    let impact = f.event("impact").expect("an impact");
    println!(
        "apogee {} m at {} s (energy: {} m), impact {} s at {} m/s",
        apogee.altitude_m,
        apogee.time_s,
        r_apogee - r0,
        impact.time_s,
        f.final_state[3]
    );
    // Measured: 5e-8 m.
    assert!((apogee.altitude_m - (r_apogee - r0)).abs() < 1e-6);
    assert!((impact.time_s - 2.0 * apogee.time_s).abs() < 1e-7);
    assert!((f.final_state[3] - 1_000.0).abs() < 1e-7);
    let last = f.tracker.samples.last().unwrap();
    assert!(
        last.downrange_m < 1e-6,
        "{} m from the pad",
        last.downrange_m
    );
}

/// A committed problem flown in the given state form, from a pad (rail length 0) if `pad`.
fn committed(name: &str, state: problem::StateForm, pad: bool) -> Flight {
    let mut p = problem::load(std::path::Path::new(&format!("problems/{name}")), &[])
        .expect("loads")
        .0;
    p.integrator.state = state;
    p.integrator.rtol = 1e-11;
    if let (true, Some(l)) = (pad, p.launch.as_mut()) {
        l.rail_length_m = 0.0;
    }
    flight::fly(&p).expect("flies")
}

/// The largest differences in time and altitude between the same events of two flights.
fn event_gaps(a: &Flight, b: &Flight) -> (f64, f64) {
    assert_eq!(a.events.len(), b.events.len());
    a.events
        .iter()
        .zip(&b.events)
        .fold((0.0, 0.0), |(t, h), (x, y)| {
            assert_eq!(x.name, y.name);
            (
                f64::max(t, (x.time_s - y.time_s).abs()),
                f64::max(h, (x.altitude_m - y.altitude_m).abs()),
            )
        })
}

#[test]
fn whole_flights_in_either_state_agree() {
    // The second formulation: every phase in Cartesian coordinates against the spherical state,
    // on committed flights launched from a pad (a rail differs: see the next test), at rtol
    // 1e-11. Measured 0.9, 1.1, 1.1 and 0.4 mm apart at the end (impact, orbit).
    for (name, apart_m) in [
        ("aerobee150a.json", 3e-3),
        ("ss520_5.json", 3e-3),
        ("leo_cubesat.json", 3e-3),
        ("orbit_leo.json", 1.5e-3),
    ] {
        let s = committed(name, problem::StateForm::Spherical, true);
        let c = committed(name, problem::StateForm::Cartesian, true);
        assert_eq!(s.status, c.status, "{name}");
        let ps = s.model.inertial(s.final_time_s, &s.final_state).position_m;
        let pc = c.model.inertial(c.final_time_s, &c.final_state).position_m;
        let (gap_t, gap_h) = event_gaps(&s, &c);
        let apart = (ps - pc).norm();
        println!(
            "{name}: end {apart:e} m apart; events {gap_t:e} s, {gap_h:e} m; steps {} / {}",
            s.stats.steps, c.stats.steps
        );
        assert!(apart < apart_m, "{name}: {apart:e} m apart");
    }
}

#[test]
fn the_spherical_rail_follows_the_horizon_a_cartesian_one_is_straight() {
    // On the rail the spherical state holds the flight-path angle in the local horizon, so its
    // rail curves with the Earth; the Cartesian rail is straight, fixed to the ground. At the
    // exit of the Aerobee's 48.8 m rail at 81 deg the straight rail's flight-path angle is
    // higher (the horizon has turned under it) by the angle its horizontal run subtends at the
    // Earth's centre, L cos(81 deg) / r: measured 1.1986e-6 rad against 1.1984e-6 rad, which
    // moves the apogee by 0.38 m. Inside the stated accuracy; `auto` keeps the spherical rail.
    let s = committed("aerobee150a.json", problem::StateForm::Spherical, false);
    let c = committed("aerobee150a.json", problem::StateForm::Cartesian, false);
    let exit = |f: &Flight| f.event("rail_exit").expect("a rail exit").state;
    let (es, ec) = (exit(&s), exit(&c));
    let r = es[0];
    let expected = 48.8 * 81.0_f64.to_radians().cos() / r;
    println!(
        "rail exit flight-path angle {:e} rad apart (closed form {expected:e})",
        es[4] - ec[4]
    );
    assert!(((ec[4] - es[4]) / expected - 1.0).abs() < 1e-3);
    let apogee = |f: &Flight| f.event("apogee").unwrap().altitude_m;
    println!("apogee {} m apart", apogee(&s) - apogee(&c));
}

/// A digitised static-fire curve: `n` points at jittered times rounded to 1 / `digits` s, the
/// thrust noisy about 2 kN, from a fixed pseudo-random sequence.
fn digitised_curve(n: usize, digits: f64) -> (Vec<f64>, Vec<f64>) {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut t, mut ts, mut fs) = (0.0_f64, Vec::new(), Vec::new());
    for _ in 0..n {
        t += 0.01 * (0.2 + 1.6 * next());
        let ti = (t * digits).round() / digits;
        if ts.last().is_none_or(|&l| ti > l) {
            ts.push(ti);
            fs.push((2_000.0 * (1.0 + 0.2 * (3.0 * ti).sin()) + 600.0 * (next() - 0.5)).max(0.0));
        }
    }
    (ts, fs)
}

#[test]
fn a_dense_thrust_curve_lit_late_flies_and_burns_its_propellant() {
    // A 480-point curve read to the millisecond, lit late: every corner ends a step, and a phase
    // that ended a rounding error after its last step used to hand on a first step of one ulp
    // (step-size underflow at h = 1.4e-14 s, in every case here). The propellant burnt is the
    // table's (the mass flow follows the thrust), to rounding.
    let (ts, fs) = digitised_curve(480, 1e3);
    for (delay, rtol) in [
        (77.7, 1e-10),
        (21.37, 1e-6),
        (1.3, 1e-10),
        (150.123456, 1e-9),
    ] {
        let v = json!({
            "name": "late dense",
            "initial_state": {"epoch_utc": "2000-01-01T12:00:00Z", "planet_fixed": {
                "altitude_m": 80000.0, "latitude_deg": 30.0, "longitude_deg": 0.0,
                "speed_m_s": 300.0, "flight_path_angle_deg": 80.0, "azimuth_deg": 90.0}},
            "vehicle": {"reference_area_m2": 0.01, "payload_mass_kg": 10.0,
                "cd_tables": {"c": {"mach": [0.0, 1.0, 2.0, 5.0], "cd": [0.3, 0.5, 0.4, 0.3]}},
                "stages": [{"name": "s", "dry_mass_kg": 5.0, "cd_power_on": "c",
                    "cd_power_off": "c", "thrust_direction": {"mode": "velocity"},
                    "engines": [{"name": "e", "propellant_mass_kg": 4.0,
                        "thrust_table": {"time_s": ts, "thrust_n": fs},
                        "ignition": {"after": "liftoff", "delay_s": delay}}]}]},
            "integrator": {"rtol": rtol},
            "stop": {"at": "impact", "max_time_s": 2000.0}
        });
        let f = fly(&from_json(&format!("dense{delay}"), &v));
        let burnout = f.event("e_burnout").expect("burns out");
        let m = burnout.state[6];
        println!(
            "lit at {delay} s, rtol {rtol:e}: {} steps, {m} kg at burnout",
            f.stats.steps
        );
        assert!((m - 15.0).abs() < 1e-11, "{m} kg at burnout");
    }
}
