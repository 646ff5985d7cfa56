//! The target mission: the CubeSat-to-LEO optimisation, the coast that shows the perigee holds, and
//! the SS-520-5 flight as flown.

mod common;
use common::*;
use serde_json::Value;

/// The objective of history.csv's first row (the SQP's start).
fn read_csv_first_objective(path: &std::path::Path) -> Value {
    let text = std::fs::read_to_string(path).expect("history");
    let first = text.lines().nth(1).expect("a row");
    let f: f64 = first
        .split(',')
        .nth(2)
        .expect("objective")
        .parse()
        .expect("number");
    // Maximised: the optimiser minimised its negative, whose magnitude is the same.
    Value::from(f)
}

#[test]
fn leo_cubesat_optimises_to_a_verified_orbit_whose_perigee_holds_for_a_day() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("leo");
    let o = ascent(&[
        "optimise",
        "problems/leo_cubesat.json",
        "--out",
        out.to_str().expect("p"),
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let opt = read_json(&out.join("optimum.json"));
    assert_eq!(opt["status"], "converged");
    assert_eq!(opt["verified"], true);
    let payload = opt["design"]["vehicle.payload_mass_kg"]
        .as_f64()
        .expect("payload");
    // Published for the real vehicle: "4 kg or more" (docs/sources/ss520_5.md).
    assert!((4.0..=6.5).contains(&payload), "payload {payload} kg");
    // Which variables end on their bounds is said, with the bounds.
    let bounds = opt["bounds"].as_array().expect("bounds");
    assert_eq!(
        bounds.len(),
        opt["design"].as_object().expect("design").len()
    );
    let on_bounds: Vec<&str> = bounds
        .iter()
        .filter(|b| !b["active"].is_null())
        .map(|b| b["path"].as_str().expect("path"))
        .collect();
    let text = String::from_utf8_lossy(&o.stdout);
    for p in &on_bounds {
        assert!(
            text.lines().any(|l| l.contains(p) && l.contains("BOUND")),
            "{p} not flagged in the console"
        );
    }
    for c in opt["constraints"].as_array().expect("constraints") {
        assert_eq!(c["satisfied"], true, "{c}");
    }
    // Converged means the first-order conditions hold, to a tolerance no looser than the noise
    // measured at the optimum justifies (three standard deviations of the central difference's
    // error: 3 eps_L / (sqrt 2 h)), and the reason says so.
    let kkt = &opt["kkt"];
    let num = |v: &Value| v.as_f64().expect("number");
    assert!(
        num(&kkt["stationarity"]) <= num(&kkt["stationarity_tolerance"]),
        "{kkt}"
    );
    assert!(
        num(&kkt["max_violation"]) <= num(&kkt["constraint_tolerance"]),
        "{kkt}"
    );
    assert!(
        num(&kkt["complementarity"]) <= num(&kkt["stationarity_tolerance"]),
        "{kkt}"
    );
    assert!(
        opt["reason"]
            .as_str()
            .expect("reason")
            .starts_with("the first-order conditions hold"),
        "{}",
        opt["reason"]
    );
    let noise = &opt["noise"];
    assert_eq!(noise["at"], "the SQP's last point", "{noise}");
    let multipliers: Vec<f64> = opt["constraints"]
        .as_array()
        .expect("c")
        .iter()
        .map(|c| num(&c["multiplier"]))
        .collect();
    let sigmas: Vec<f64> = noise["functions"]
        .as_array()
        .expect("f")
        .iter()
        .map(|f| num(&f["sigma"]))
        .collect();
    // eps_L in the scaled objective (scaled by |f| at the SQP's start, at least 1: the
    // multipliers are reported in kg per constraint scale, so divide by that scale again).
    let f_scale = num(&read_csv_first_objective(&out.join("history.csv")))
        .abs()
        .max(1.0);
    let eps_l = sigmas[0] / f_scale
        + multipliers
            .iter()
            .zip(&sigmas[1..])
            .map(|(l, e)| l.abs() / f_scale * e)
            .sum::<f64>();
    let h = 1e-4;
    let justified = 3.0 * eps_l / (2f64.sqrt() * h);
    let tol = num(&kkt["stationarity_tolerance"]);
    assert!(
        (tol / justified.max(1e-6) - 1.0).abs() < 1e-6,
        "tolerance {tol} against {justified} from the noise"
    );
    // The history: one row per iterate, the last the iterations reported, the payload as asked
    // for (not negated).
    let history = std::fs::read_to_string(out.join("history.csv")).expect("history");
    let rows: Vec<&str> = history.lines().skip(1).collect();
    let last: Vec<&str> = rows.last().expect("rows").split(',').collect();
    assert_eq!(last[0], opt["iterations"].to_string());
    assert_eq!(
        rows.len() as u64,
        opt["iterations"].as_u64().expect("n") + 1
    );
    let last_objective: f64 = last[2].parse().expect("objective");
    assert!(
        (last_objective - payload).abs() < 1e-9,
        "{last_objective} vs {payload}"
    );
    assert!(!history.contains("NaN"), "{history}");
    let s = read_json(&out.join("summary.json"));
    let ins = &s["insertion"];
    assert_eq!(ins["in_orbit"], true);
    // The planned 31 deg, of date (catalogue inclinations refer to the equator of date).
    let inc = ins["orbit_of_date"]["inclination_deg"].as_f64().expect("i");
    assert!((inc - 31.0).abs() < 1e-5, "{inc}");
    assert!(ins["lowest_altitude_m"].as_f64().expect("lowest") > 150_000.0);
    assert!(
        ins["orbit"]["perigee_altitude_m"]
            .as_f64()
            .expect("perigee")
            >= 180_000.0 - 1.0
    );
    assert!(ins["orbit"]["eccentricity"].as_f64().expect("e") < 1.0);
    assert!(s["max_axial_load_g"].as_f64().expect("g") <= 25.0 + 1e-4);
    assert!(s["max_dynamic_pressure_pa"].as_f64().expect("q") <= 300_000.0 + 1.0);

    // Re-fly the optimum and coast one day with drag: the perigee holds above 150 km.
    let period = ins["orbit"]["period_s"].as_f64().expect("period");
    let orbits = format!("stop.coast_orbits={}", 86_400.0 / period);
    let coast = dir.path().join("coast");
    let o = ascent(&[
        "simulate",
        out.join("problem_optimised.json").to_str().expect("p"),
        "--out",
        coast.to_str().expect("p"),
        "--set",
        &orbits,
        "--set",
        "stop.max_time_s=100000",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let c = read_json(&coast.join("summary.json"));
    assert_eq!(c["status"], "burnout");
    let lowest = c["coast_min_altitude_m"].as_f64().expect("lowest");
    assert!(lowest > 150_000.0, "lowest altitude of the coast {lowest}");
    assert!(c["final_state"]["time_s"].as_f64().expect("t") > 86_000.0);
    assert!(c["orbit"]["perigee_altitude_m"].as_f64().expect("p") > 150_000.0);
}

#[test]
fn ss520_5_reaches_the_orbit_tricom_1r_reached() {
    // 187 x 2,012 km at 31 deg: perigee within 20 km, apogee within 200 km, inclination within 1 deg.
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("ss");
    let o = ascent(&[
        "simulate",
        "problems/ss520_5.json",
        "--out",
        out.to_str().expect("p"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = read_json(&out.join("summary.json"));
    let orbit = &s["insertion"]["orbit"];
    let perigee = orbit["perigee_altitude_m"].as_f64().expect("perigee");
    let apogee = orbit["apogee_altitude_m"].as_f64().expect("apogee");
    let inc = s["insertion"]["orbit_of_date"]["inclination_deg"]
        .as_f64()
        .expect("inclination");
    assert!((perigee - 187_000.0).abs() < 20_000.0, "perigee {perigee}");
    assert!((apogee - 2_012_000.0).abs() < 200_000.0, "apogee {apogee}");
    assert!((inc - 31.0).abs() < 1.0, "inclination {inc}");
    // The mission as flown: 3 kg, lift-off about 2.6 t at thrust-to-weight about 7, from 276 m.
    assert_eq!(s["payload_mass_kg"], 3.0);
    let m0 = s["initial_mass_kg"].as_f64().expect("m0");
    assert!((m0 - 2_600.0).abs() < 1.0, "{m0}");
    let events = s["events"].as_array().expect("events");
    let mass_of = |name: &str| {
        events
            .iter()
            .find(|e| e["name"] == name)
            .and_then(|e| e["mass_kg"].as_f64())
            .expect(name)
    };
    // Jettisons and separations drop exactly their masses.
    assert!((mass_of("motor1_burnout") - (2_600.0 - 1_579.0)).abs() < 1e-6);
    assert!((mass_of("nose_fairing_jettison") - (2_600.0 - 1_579.0 - 30.0)).abs() < 1e-6);
    assert!((mass_of("insertion") - 3.0).abs() < 1e-6);
}

#[test]
fn the_fitted_ss520_5_file_is_its_own_least_squares_optimum() {
    // Re-running the fit (3 quantities to 3 figures) from the committed file stays where it is:
    // the values in the file are the fit's, to their 3 written decimals.
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("fit");
    ascent_expecting(
        &[
            "optimise",
            "problems/ss520_5.json",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let opt = read_json(&out.join("optimum.json"));
    let file = read_json(std::path::Path::new("problems/ss520_5.json"));
    for b in opt["bounds"].as_array().expect("bounds") {
        let path = b["path"].as_str().expect("path");
        let pointer: String = path.split('.').map(|p| format!("/{p}")).collect();
        let committed = file
            .pointer(&pointer)
            .and_then(|v| v.as_f64())
            .expect("value");
        let fitted = b["value"].as_f64().expect("value");
        assert!(
            (fitted - committed).abs() < 2e-3,
            "{path}: {fitted} against {committed}"
        );
        assert!(b["active"].is_null(), "{path} on a bound");
    }
    // The fit leaves residuals: the vehicle cannot match all three figures exactly.
    let f = opt["objective"]["value"].as_f64().expect("f");
    assert!(f < 30.0, "{}", opt["objective"]);
}

#[test]
fn the_two_stage_ss520_carries_140_kg_to_about_800_km() {
    // Published: 140 kg to about 800 km (docs/sources/ss520_5.md); within 15 %, nothing fitted.
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("sounding");
    ascent_expecting(
        &[
            "simulate",
            "problems/ss520_sounding.json",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["payload_mass_kg"], 140.0);
    let apogee = s["apogee_altitude_m"].as_f64().expect("apogee");
    assert!(
        (apogee - 800_000.0).abs() < 0.15 * 800_000.0,
        "apogee {apogee}"
    );
}

#[test]
fn ss520_4_with_only_its_first_stage_peaks_just_below_200_km() {
    // Published: the stack peaked just below 200 km (docs/sources/ss520_5.md); nothing fitted.
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("ss4");
    ascent_expecting(
        &[
            "simulate",
            "problems/ss520_4.json",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let s = read_json(&out.join("summary.json"));
    let apogee = s["apogee_altitude_m"].as_f64().expect("apogee");
    assert!((170_000.0..200_000.0).contains(&apogee), "apogee {apogee}");
}
