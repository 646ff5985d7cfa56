//! Valid problems that are probably wrong (#24): warnings that cannot be missed and do not fail
//! the run, `--strict` for scripts, and every engine's impulse and Isp in the summary.

use serde_json::{json, Value};
use std::path::Path;

mod common;
use common::*;

fn problem(name: &str) -> Value {
    read_json(Path::new(&format!("problems/{name}")))
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn radians_typed_as_degrees_warn_and_strict_refuses_them() {
    let mut p = problem("aerobee150a.json");
    p["launch"]["elevation_deg"] = json!(1.4);
    let dir = scratch("elevation", &p, &[]);
    let file = dir.join("p.json");
    let out = dir.join("out");
    let args = [
        "simulate",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    // The run goes on (exit 0: it reached its stop), the warning on the console and in the
    // summary.
    let o = ascent_expecting(&args, 0);
    assert!(
        stderr(&o).contains("`launch.elevation_deg`: 1.4 deg"),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("1.4 rad is 80.2 deg"));
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["warnings"][0]["path"], "launch.elevation_deg");
    // Under --strict: bad input, nothing written.
    let strict_out = dir.join("strict");
    let o = ascent_expecting(
        &[
            "--strict",
            "simulate",
            file.to_str().unwrap(),
            "--out",
            strict_out.to_str().unwrap(),
        ],
        2,
    );
    assert!(stderr(&o).contains("refused under --strict"));
    assert!(!strict_out.exists());
    // The committed problem has none.
    let o = ascent_expecting(
        &[
            "--strict",
            "simulate",
            "problems/aerobee150a.json",
            "--out",
            out.to_str().unwrap(),
        ],
        0,
    );
    assert!(!stderr(&o).contains("warning"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn thrust_in_kilonewtons_under_a_newton_header_shows_in_the_isp() {
    // Calisto's M1670 curve written in kN under `thrust_n`: a thousandth of the impulse, a mean
    // Isp of 0.2 s, and an impulse far below the M class its name gives.
    let eng = std::fs::read_to_string("problems/data/Cesaroni_M1670.eng").unwrap();
    let mut csv = String::from("time_s,thrust_n\n");
    for line in eng.lines().skip(1) {
        let cells: Vec<f64> = line
            .split_whitespace()
            .filter_map(|c| c.parse().ok())
            .collect();
        if let [t, f] = cells[..] {
            csv.push_str(&format!("{t},{}\n", f / 1000.0));
        }
    }
    let mut p = problem("calisto.json");
    let engine = &mut p["vehicle"]["stages"][0]["engines"][0];
    engine["thrust_file"] = json!({"file": "kn.csv"});
    engine.as_object_mut().unwrap().remove("total_impulse_ns");
    p.as_object_mut().unwrap().remove("dispersions");
    let dir = scratch("kn", &p, &[("kn.csv", csv.as_str())]);
    let file = dir.join("p.json");
    let out = dir.join("out");
    let o = ascent(&[
        "simulate",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert!(
        err.contains("`vehicle.stages.0.engines.0`: mean vacuum Isp 0.2 s"),
        "{err}"
    );
    assert!(err.contains("outside the M class"), "{err}");
    // The thrust-to-weight warning too: 2.2 N at most against 188 N.
    assert!(err.contains("thrust-to-weight 0.012"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn every_engine_s_impulse_and_isp_are_in_the_summary() {
    // The Aerobee's booster: 117.9 kg burnt at 178.9 s (the file's thrust and burn time);
    // independently, I = F t for its constant thrust.
    let p = problem("aerobee150a.json");
    let dir = scratch("engines", &p, &[]);
    let out = dir.join("out");
    let o = ascent_expecting(
        &[
            "simulate",
            dir.join("p.json").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        0,
    );
    let s = read_json(&out.join("summary.json"));
    let engines = s["engines"].as_array().unwrap();
    assert_eq!(engines.len(), 2);
    let sustainer = &engines[1];
    let stage = &p["vehicle"]["stages"][1]["engines"][0];
    let (f, t, m) = (
        stage["thrust_n"].as_f64().unwrap(),
        stage["burn_time_s"].as_f64().unwrap(),
        stage["propellant_mass_kg"].as_f64().unwrap(),
    );
    // Rated at sea level: the sea-level impulse is F t, the sea-level mean Isp F t / (m g0).
    let i_sl = sustainer["total_impulse_sea_level_n_s"].as_f64().unwrap();
    assert!(
        (i_sl / (f * t) - 1.0).abs() < 1e-12,
        "{i_sl} against {}",
        f * t
    );
    let isp = sustainer["mean_isp_sea_level_s"].as_f64().unwrap();
    assert!((isp - f * t / (m * 9.80665)).abs() < 1e-9);
    assert!(String::from_utf8_lossy(&o.stdout).contains("sustainer_engine"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_separation_default_is_said_where_it_acts() {
    // The Aerobee's sustainer without `separation`: it leaves the payload at its burnout, and
    // the console and the summary say so (a default, not a doubt: --strict lets it pass).
    let mut p = problem("aerobee150a.json");
    p["vehicle"]["stages"][1]
        .as_object_mut()
        .unwrap()
        .remove("separation");
    let dir = scratch("separation", &p, &[]);
    let out = dir.join("out");
    let o = ascent_expecting(
        &[
            "--strict",
            "simulate",
            dir.join("p.json").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        0,
    );
    let err = stderr(&o);
    assert!(
        err.contains("`vehicle.stages.1.separation`: not given: the top stage `sustainer` separates from the payload at its own burnout"),
        "{err}"
    );
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["defaults"][0]["path"], "vehicle.stages.1.separation");
    std::fs::remove_dir_all(&dir).ok();
}
