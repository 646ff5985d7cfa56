//! The problem format (#24): renamed fields refused with their new names, dispersions that name
//! what they draw, directions dispersed about any nominal, and number files with a header or
//! none.

use ascent::flight;
use ascent::problem;
use serde_json::{json, Value};
use std::path::Path;

mod common;
use common::*;

fn aerobee() -> Value {
    read_json(Path::new("problems/aerobee150a.json"))
}

#[test]
fn a_renamed_field_of_an_earlier_release_is_named_with_its_new_name() {
    let mut p = aerobee();
    p["stop"]["orbit_perigee_floor_m"] = json!(100_000.0);
    p["dispersions"][0] =
        json!({"path": "launch.elevation_deg", "uniform": {"low": -1, "high": 1}});
    for (k, (file, expected)) in [
        ("stop", "`stop.orbit_floor_m`"),
        ("disp", "`dispersions.0.uniform_offset`"),
    ]
    .iter()
    .enumerate()
    {
        let mut q = p.clone();
        if k == 0 {
            q["dispersions"][0] = aerobee()["dispersions"][0].clone();
        } else {
            q["stop"]
                .as_object_mut()
                .unwrap()
                .remove("orbit_perigee_floor_m");
        }
        let dir = scratch(file, &q, &[]);
        let o = ascent_expecting(&["simulate", dir.join("p.json").to_str().unwrap()], 2);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("renamed") && err.contains(expected), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }
    // A format newer than this build's is refused.
    let mut q = aerobee();
    q["format"] = json!(problem::migration::FORMAT_VERSION + 1);
    let dir = scratch("future", &q, &[]);
    let o = ascent_expecting(&["simulate", dir.join("p.json").to_str().unwrap()], 2);
    assert!(String::from_utf8_lossy(&o.stderr).contains("`format`"));
    std::fs::remove_dir_all(&dir).ok();
}

/// The Monte Carlo of `p` (a few samples), its samples' column `path`, and its report.
fn samples(name: &str, p: &Value, path: &str) -> (Vec<f64>, String) {
    let dir = scratch(name, p, &[]);
    let out = dir.join("mc");
    ascent_expecting(
        &[
            "montecarlo",
            dir.join("p.json").to_str().unwrap(),
            "--samples",
            "200",
            "--out",
            out.to_str().unwrap(),
        ],
        0,
    );
    let text = std::fs::read_to_string(out.join("samples.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == path).expect("the column");
    let xs = lines
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    (xs, report)
}

#[test]
fn offsets_and_values_are_drawn_as_named_and_reported_as_drawn() {
    // A nominal of 1 with {"low": 0.5, "high": 1.5}: an offset draws 1.5 to 2.5, a value 0.5
    // to 1.5; the report says which, and the values an offset gives.
    let path = "vehicle.cd_scale";
    for (kind, lo, hi) in [("uniform_offset", 1.5, 2.5), ("uniform_value", 0.5, 1.5)] {
        let mut p = aerobee();
        p["vehicle"]["cd_scale"] = json!(1.0);
        p["dispersions"] = json!([{"path": path, kind: {"low": 0.5, "high": 1.5}}]);
        let (xs, report) = samples(kind, &p, path);
        assert!(xs.iter().all(|&x| (lo..=hi).contains(&x)), "{kind}: {xs:?}");
        let (min, max) = xs
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        assert!(min < lo + 0.05 && max > hi - 0.05, "{kind}: {min} to {max}");
        let said = if kind == "uniform_offset" {
            "uniform offset 0.5 to 1.5: values 1.5 to 2.5"
        } else {
            "uniform value 0.5 to 1.5"
        };
        assert!(report.contains(said), "{kind}");
    }
}

#[test]
fn a_wind_direction_disperses_about_any_nominal() {
    // Before, an offset of 0-360 deg about a nominal of 90 deg was refused (450 deg at its end);
    // a direction is taken modulo 360.
    let mut p = aerobee();
    p["environment"]["wind"] = json!({"speed_m_s": 5.0, "from_deg": 90.0});
    let path = "environment.wind.from_deg";
    p["dispersions"] = json!([{"path": path, "uniform_offset": {"low": 0.0, "high": 360.0}}]);
    // The samples record the value about the nominal (90 to 450 deg, continuous for the
    // statistics); the flight is given it modulo 360 (450 deg is 90 deg: the same wind).
    let (xs, report) = samples("wind90", &p, path);
    assert!(xs.iter().all(|&x| (90.0..450.0).contains(&x)), "{xs:?}");
    assert!(xs.iter().any(|&x| x > 360.0));
    assert!(report.contains("uniform offset 0 to 360: values 90 to 450 (a direction"));
}

#[test]
fn number_files_read_with_a_header_or_none() {
    // The same thrust curve and wind profile with a header, without one, and with semicolons or
    // spaces: the same flight to the last bit.
    let mut p = read_json(Path::new("problems/calisto.json"));
    p.as_object_mut().unwrap().remove("dispersions");
    let engine = &mut p["vehicle"]["stages"][0]["engines"][0];
    engine["thrust_file"] = json!({"file": "m.csv"});
    p["environment"]["wind"] = json!({"file": "w.csv"});
    let thrust = [(0.0, 0.0), (0.1, 2000.0), (2.0, 1800.0), (3.9, 0.0)];
    let wind = [
        (0.0, 3.0, 250.0),
        (1000.0, 6.0, 260.0),
        (20000.0, 20.0, 270.0),
    ];
    let forms: Vec<(String, String)> = vec![
        (
            format!("time_s,thrust_n\n{}", rows2(&thrust, ",")),
            format!("altitude_m,speed_m_s,from_deg\n{}", rows3(&wind, ",")),
        ),
        (rows2(&thrust, ","), rows3(&wind, ",")),
        (rows2(&thrust, ";"), rows3(&wind, ";")),
        (rows2(&thrust, " "), rows3(&wind, "\t")),
    ];
    let mut apogees = Vec::new();
    for (k, (m, w)) in forms.iter().enumerate() {
        let dir = scratch(&format!("files{k}"), &p, &[("m.csv", m), ("w.csv", w)]);
        let q = problem::load(&dir.join("p.json"), &[]).expect("reads").0;
        let f = flight::fly(&q).unwrap();
        apogees.push(f.event("apogee").unwrap().altitude_m);
        std::fs::remove_dir_all(&dir).ok();
    }
    assert!(apogees.iter().all(|a| *a == apogees[0]), "{apogees:?}");
}

fn rows2(r: &[(f64, f64)], sep: &str) -> String {
    r.iter().map(|(a, b)| format!("{a}{sep}{b}\n")).collect()
}

fn rows3(r: &[(f64, f64, f64)], sep: &str) -> String {
    r.iter()
        .map(|(a, b, c)| format!("{a}{sep}{b}{sep}{c}\n"))
        .collect()
}

#[test]
fn defaulted_fields_can_be_set_and_dispersed_as_if_written_out() {
    // Before: `--set stop.coast_orbits=0` failed on a file without `stop`, and dispersions on
    // `vehicle.cd_scale` or `environment.wind.scale` were refused unless the file wrote them.
    let mut p = aerobee();
    p.as_object_mut().unwrap().remove("stop");
    p["vehicle"].as_object_mut().unwrap().remove("cd_scale");
    let dispersions: Vec<Value> = p["dispersions"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["path"] != "vehicle.cd_scale")
        .cloned()
        .chain([
            json!({"path": "vehicle.cd_scale", "normal": {"sigma": 0.05}}),
            json!({"path": "environment.wind.scale", "uniform_value": {"low": 0.5, "high": 1.5}}),
        ])
        .collect();
    p["dispersions"] = json!(dispersions);
    let dir = scratch("defaults", &p, &[]);
    let file = dir.join("p.json");
    let (q, _) = problem::load(&file, &[("stop.coast_orbits".into(), 0.0)]).expect("loads");
    assert_eq!(q.stop.coast_orbits, Some(0.0));
    std::fs::remove_dir_all(&dir).ok();
    let (scales, _) = samples("defaults_mc", &p, "environment.wind.scale");
    assert!(scales.iter().all(|s| (0.5..=1.5).contains(s)) && scales[0] != scales[1]);
    let (cd, _) = samples("defaults_cd", &p, "vehicle.cd_scale");
    let mean = cd.iter().sum::<f64>() / cd.len() as f64;
    // The nominal is the default, 1: the mean of 200 draws of sigma 0.05 within 0.011 (3 sigma).
    assert!((mean - 1.0).abs() < 0.011, "{mean}");
}
