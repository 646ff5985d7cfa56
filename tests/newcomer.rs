//! What a newcomer meets running the README: exit codes a script can use, one place per command,
//! outputs that say how they were made, values named for what they are, and an ephemeris other
//! tools read.

mod common;
use common::*;
use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// A CSV file as (header, rows of numbers or text).
fn csv_table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("csv");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}: {header:?}"));
    rows.iter().map(|r| r[i].parse().expect("number")).collect()
}

/// Simulate `problem` with `--set` overrides into `out`; its output.
fn simulate_into(out: &Path, problem: &str, sets: &[&str]) -> std::process::Output {
    let mut args = vec!["simulate", problem];
    for s in sets {
        args.extend(["--set", s]);
    }
    args.extend(["--out", out.to_str().expect("p")]);
    ascent_expecting(&args, 0)
}

/// Simulate `problem` with `--set` overrides into a fresh folder; the summary and the folder.
fn simulate_with(problem: &str, sets: &[&str]) -> (Value, tempfile::TempDir) {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    simulate_into(&out, problem, sets);
    (read_json(&out.join("summary.json")), dir)
}

#[test]
fn a_sweep_with_infeasible_points_completes_and_names_them() {
    // 81 deg converges; 82 deg cannot reach the orbit within the q and load limits.
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("p");
    let o = ascent_expecting(
        &[
            "pareto",
            "problems/leo_cubesat.json",
            "--sweep",
            "launch.elevation_deg=81:82:2",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("1 of 2 points converged"), "{text}");
    let named = text
        .lines()
        .find(|l| l.contains("launch.elevation_deg = 82:"))
        .unwrap_or_else(|| panic!("the failed point is not named: {text}"));
    assert!(
        named.contains("infeasible") && named.contains("global"),
        "{named}"
    );
    // Its objective is not tabulated as if it were a result.
    let (header, rows) = csv_table(&out.join("pareto.csv"));
    let status = header.iter().position(|h| h == "status").expect("status");
    let failed = rows
        .iter()
        .find(|r| r[status] == "infeasible")
        .expect("row");
    assert_eq!(failed[1], "", "{failed:?}");
    let attempts = header
        .iter()
        .position(|h| h == "attempts")
        .expect("attempts");
    assert!(failed[attempts].contains("global"), "{failed:?}");
}

#[test]
fn an_output_place_that_cannot_be_written_is_refused_before_the_work() {
    // A directory below a file: nothing can be written there.
    let dir = tempfile::tempdir().expect("tmp");
    let file = dir.path().join("a_file");
    std::fs::write(&file, "x").expect("w");
    let bad = file.join("out");
    let started = std::time::Instant::now();
    let o = ascent(&[
        "optimise",
        "problems/leo_cubesat.json",
        "--out",
        bad.to_str().expect("p"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--out") && err.contains("cannot be written"),
        "{err}"
    );
    // Found at once, not after a thousand flights.
    assert!(started.elapsed().as_secs_f64() < 5.0);
}

#[test]
fn simulate_and_optimise_each_have_their_own_place() {
    let dir = tempfile::tempdir().expect("tmp");
    let problem = std::fs::canonicalize("problems/aerobee150a.json").expect("path");
    for command in ["simulate", "optimise"] {
        let o = Command::new(env!("CARGO_BIN_EXE_ascent"))
            .args([command, problem.to_str().expect("p")])
            .current_dir(dir.path())
            .output()
            .expect("runs");
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let root = dir.path().join("results/aerobee150a");
    let simulated = read_json(&root.join("simulate/summary.json"));
    let optimised = read_json(&root.join("optimise/summary.json"));
    assert!(root.join("optimise/optimum.json").exists());
    assert!(!root.join("simulate/optimum.json").exists());
    // Each directory describes its own run: the file's 81 deg, the optimum's 80.87 deg.
    assert_ne!(
        simulated["apogee_altitude_m"],
        optimised["apogee_altitude_m"]
    );
}

#[test]
fn files_of_an_earlier_run_are_not_left_beside_a_new_one() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    simulate_into(&out, "problems/aerobee150a.json", &[]);
    assert!(out.join("atmosphere.png").exists());
    std::fs::write(out.join("my_notes.txt"), "mine").expect("w");
    // A vacuum flight into the same place: no atmosphere to draw, so the old figure goes; the
    // user's own file stays.
    simulate_into(&out, "problems/orbit_leo.json", &[]);
    assert!(!out.join("atmosphere.png").exists());
    assert!(out.join("my_notes.txt").exists());
    let s = read_json(&out.join("summary.json"));
    assert!(s["name"].as_str().expect("name").contains("400 km"));
}

#[test]
fn overrides_are_recorded_in_the_outputs() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    simulate_into(
        &out,
        "problems/aerobee150a.json",
        &["launch.elevation_deg=85"],
    );
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["overrides"][0]["path"], "launch.elevation_deg");
    assert_eq!(num(&s["overrides"][0]["value"]), 85.0);
    let html = std::fs::read_to_string(out.join("report.html")).expect("html");
    assert!(
        html.contains("--set launch.elevation_deg") && html.contains(">85<"),
        "{html}"
    );
    // Without overrides the report says the file ran as written.
    let plain = dir.path().join("plain");
    simulate_into(&plain, "problems/aerobee150a.json", &[]);
    assert!(read_json(&plain.join("summary.json"))
        .get("overrides")
        .is_none());
    let html = std::fs::read_to_string(plain.join("report.html")).expect("html");
    assert!(html.contains("none: the file as written"));
}

#[test]
fn longitudes_are_wrapped_and_latitudes_named() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    // A day of a 400 km orbit: 16 revolutions, 5,000 deg of unwrapped longitude.
    simulate_into(&out, "problems/orbit_leo.json", &[]);
    let (header, rows) = csv_table(&out.join("trajectory.csv"));
    let lon = column(&header, &rows, "longitude_deg");
    assert!(lon.iter().all(|l| *l > -180.0 && *l <= 180.0));
    // It does go round: the seam is crossed many times.
    let crossings = lon
        .windows(2)
        .filter(|w| (w[1] - w[0]).abs() > 180.0)
        .count();
    assert!(crossings >= 14, "{crossings}");
    let s = read_json(&out.join("summary.json"));
    let l = num(&s["final_state"]["longitude_deg"]);
    assert!(l > -180.0 && l <= 180.0);
    // Geodetic and geocentric latitudes, both named; they differ by at most 0.2 deg.
    let gc = column(&header, &rows, "geocentric_latitude_deg");
    let gd = column(&header, &rows, "geodetic_latitude_deg");
    assert!(gc.iter().zip(&gd).all(|(c, d)| (c - d).abs() < 0.2));
    assert!(gc.iter().zip(&gd).any(|(c, d)| (c - d).abs() > 0.1));
    assert!(!header.iter().any(|h| h == "latitude_deg"));
    // At the launcher the geodetic latitude is the one given.
    let a = dir.path().join("a");
    simulate_into(&a, "problems/aerobee150a.json", &[]);
    let (h2, r2) = csv_table(&a.join("trajectory.csv"));
    let launch = read_json(Path::new("problems/aerobee150a.json"));
    let given = num(&launch["launch"]["latitude_deg"]);
    assert!((column(&h2, &r2, "geodetic_latitude_deg")[0] - given).abs() < 1e-9);
    assert!(h2
        .iter()
        .any(|h| h == "non_gravitational_acceleration_m_s2"));
}

#[test]
fn a_vacuum_case_leaves_out_what_does_not_apply() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    let o = simulate_into(&out, "problems/orbit_leo.json", &[]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(!text.contains("max q") && !text.contains("Mach"), "{text}");
    let s = read_json(&out.join("summary.json"));
    assert!(s["max_dynamic_pressure_pa"].is_null() && s["max_mach"].is_null());
    let (header, _) = csv_table(&out.join("trajectory.csv"));
    for air in ["mach", "dynamic_pressure_pa", "density_kg_m3", "drag_n"] {
        assert!(!header.iter().any(|h| h == air), "{air} in {header:?}");
    }
    assert!(!out.join("atmosphere.png").exists() && out.join("flight.png").exists());
}

#[test]
fn the_peak_mach_number_is_taken_below_100_km_only() {
    let (s, dir) = simulate_with(
        "problems/ss520_5.json",
        &["integrator.output_interval_s=0.1"],
    );
    let out = dir.path().join("o");
    let peak = num(&s["max_mach"]);
    // An orbital flight: no re-entry, so every row below 100 km is the ascent's.
    let (header, rows) = csv_table(&out.join("trajectory.csv"));
    let (h, mach) = (
        column(&header, &rows, "altitude_m"),
        column(&header, &rows, "mach"),
    );
    let below = h
        .iter()
        .zip(&mach)
        .filter(|(h, _)| **h < 100_000.0)
        .map(|(_, m)| *m)
        .fold(0.0, f64::max);
    let above = h
        .iter()
        .zip(&mach)
        .filter(|(h, _)| **h >= 100_000.0)
        .map(|(_, m)| *m)
        .fold(0.0, f64::max);
    // The refined peak sits on the sampled maximum below 100 km, not on the higher Mach numbers
    // of the upper stages' burns in the near-vacuum above.
    assert!(above > peak, "{above} {peak}");
    assert!(peak >= below && peak < below * 1.001, "{peak} {below}");
}

#[test]
fn a_long_coast_is_not_cut_short_by_the_ascent_time_limit() {
    let (s, _dir) = simulate_with(
        "problems/ss520_5.json",
        &["stop.coast_orbits=3", "stop.max_time_s=1000"],
    );
    let period = num(&s["insertion"]["orbit"]["period_s"]);
    let insertion = num(&s["insertion"]["time_s"]);
    assert!(num(&s["final_state"]["time_s"]) >= insertion + 3.0 * period - 1.0);
    assert!(s["coast_min_altitude_m"].is_number());
}

/// An OEM read back by a reader written here from the standard's description (CCSDS 502.0-B-3,
/// KVN: `KEY = value` header and metadata, then `epoch x y z vx vy vz` lines).
struct Oem {
    header: std::collections::BTreeMap<String, String>,
    states: Vec<(String, [f64; 6])>,
}

fn read_oem(text: &str) -> Oem {
    let mut header = std::collections::BTreeMap::new();
    let mut states = Vec::new();
    let mut in_meta = false;
    for line in text.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if line == "META_START" || line == "META_STOP" {
            in_meta = line == "META_START";
            continue;
        }
        if line.starts_with("COMMENT") {
            continue;
        }
        if let Some((k, v)) = line.split_once('=') {
            header.insert(k.trim().to_string(), v.trim().to_string());
            continue;
        }
        assert!(!in_meta, "data inside the metadata: {line}");
        let fields: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(fields.len(), 7, "{line}");
        let mut v = [0.0; 6];
        for (i, f) in fields[1..].iter().enumerate() {
            v[i] = f.parse().expect("number");
        }
        states.push((fields[0].to_string(), v));
    }
    Oem { header, states }
}

#[test]
fn the_ephemeris_is_a_ccsds_oem_that_reads_back() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    simulate_into(&out, "problems/orbit_leo.json", &[]);
    let oem = read_oem(&std::fs::read_to_string(out.join("ephemeris.oem")).expect("oem"));
    for (k, v) in [
        ("CCSDS_OEM_VERS", "2.0"),
        ("CENTER_NAME", "EARTH"),
        ("REF_FRAME", "EME2000"),
        ("TIME_SYSTEM", "UTC"),
    ] {
        assert_eq!(oem.header.get(k).map(String::as_str), Some(v), "{k}");
    }
    // Times increase, and the metadata's span is that of the data.
    assert!(oem.states.windows(2).all(|w| w[0].0 < w[1].0));
    assert_eq!(oem.header["START_TIME"], oem.states[0].0);
    assert_eq!(oem.header["STOP_TIME"], oem.states.last().expect("last").0);
    let problem = read_json(Path::new("problems/orbit_leo.json"));
    let epoch = problem["initial_state"]["epoch_utc"]
        .as_str()
        .expect("epoch");
    assert!(
        oem.states[0].0.starts_with(&epoch[..19]),
        "{} {epoch}",
        oem.states[0].0
    );
    // In km and km/s: the last state is the summary's J2000 state.
    let s = read_json(&out.join("summary.json"));
    let eci = &s["final_state"]["eci"];
    let last = oem.states.last().expect("last").1;
    for (i, key) in ["x_m", "y_m", "z_m", "vx_m_s", "vy_m_s", "vz_m_s"]
        .iter()
        .enumerate()
    {
        assert!((last[i] - num(&eci[key]) / 1e3).abs() < 2e-6, "{key}");
    }
    // The velocities are the positions' rates: a central difference over the 60 s grid agrees
    // to the orbit's curvature (|a| dt^2 / 6 ~ 5 m/s for 8.7 m/s^2 over 60 s, relative 1e-3).
    let seconds = |t: &str| {
        let hms: Vec<f64> = t[11..]
            .split(':')
            .map(|x| x.parse().expect("time"))
            .collect();
        let day: f64 = t[8..10].parse().expect("day");
        day * 86_400.0 + hms[0] * 3_600.0 + hms[1] * 60.0 + hms[2]
    };
    let mut checked = 0;
    for w in oem.states.windows(3) {
        let (t0, t1, t2) = (seconds(&w[0].0), seconds(&w[1].0), seconds(&w[2].0));
        if (t1 - t0 - 60.0).abs() > 1e-3 || (t2 - t1 - 60.0).abs() > 1e-3 {
            continue;
        }
        for k in 0..3 {
            let rate = (w[2].1[k] - w[0].1[k]) / (t2 - t0);
            assert!(
                (rate - w[1].1[3 + k]).abs() < 1e-2,
                "{rate} {}",
                w[1].1[3 + k]
            );
        }
        checked += 1;
    }
    assert!(checked > 1_000, "{checked}");
    // Radius and speed of a 400 km circular orbit.
    let r = (last[0] * last[0] + last[1] * last[1] + last[2] * last[2]).sqrt();
    assert!((6_700.0..6_850.0).contains(&r), "{r}");
}

#[test]
fn the_report_reads_like_a_design_review_page() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    ascent_expecting(
        &[
            "optimise",
            "problems/leo_cubesat.json",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let html = std::fs::read_to_string(out.join("report.html")).expect("html");
    // Numbers at a person's precision; bounds and met constraints said as such; the files linked.
    assert!(
        !html.contains("0000000000"),
        "long digit runs in the report"
    );
    assert!(html.contains("ON ITS LOWER BOUND"));
    assert!(html.contains("met within the constraint tolerance"));
    assert!(html.contains("apex of the ascent"));
    for f in [
        "summary.json",
        "optimum.json",
        "ephemeris.oem",
        "history.csv",
    ] {
        assert!(
            html.contains(&format!("<a href=\"{f}\">")),
            "{f} not linked"
        );
    }
}

#[test]
fn the_gallery_says_where_it_needs_to_be_run() {
    let o = ascent(&["gallery", "--root", "/nonexistent-ascent-root"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--root") && err.contains("problems/leo_cubesat.json"),
        "{err}"
    );
}
