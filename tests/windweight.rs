//! Wind weighting (the Lewis method): no correction in still air, the linear method agreeing
//! with the refined one to first order, the corrected flight landing on the still-air point,
//! settings beyond the launcher refused.

mod common;
use ascent::problem::{self, Wind};
use ascent::windweight::{self, Limits};
use common::*;
use std::path::Path;

fn aerobee() -> problem::Problem {
    problem::load(Path::new("problems/aerobee150a.json"), &[])
        .expect("loads")
        .0
}

fn profile(speed: Vec<f64>, from: Vec<f64>, altitude: Vec<f64>) -> Wind {
    Wind::table(altitude, speed, from)
}

const LIMITS: Limits = Limits {
    elevation_deg: (75.0, 89.0),
    azimuth_deg: (-360.0, 360.0),
    tolerance_m: 50.0,
};

#[test]
fn a_calm_measured_wind_needs_no_correction() {
    // A wind of 1e-6 m/s: the weighting runs, and the settings stay the nominal ones.
    let w = windweight::weight(
        &aerobee(),
        &profile(vec![1e-6, 1e-6], vec![270.0, 270.0], vec![0.0, 30_000.0]),
        LIMITS,
    )
    .expect("weights");
    assert!((w.elevation_deg - 81.0).abs() < 1e-4 && (w.azimuth_deg - 90.0).abs() < 1e-4);
    assert!(w.uncorrected_miss_m < 1.0 && w.go);
}

/// (linear settings' distance from the refined ones, the refined correction's size), deg, for a
/// constant wind of `speed` from 290 deg.
fn linear_against_refined(speed: f64) -> (f64, f64) {
    let w = windweight::weight(
        &aerobee(),
        &profile(vec![speed, speed], vec![290.0, 290.0], vec![0.0, 40_000.0]),
        LIMITS,
    )
    .expect("weights");
    // The weights sum to 1: the ballistic wind of a constant wind is that wind.
    assert!((w.ballistic_wind_speed_m_s - speed).abs() < 1e-6 * speed);
    assert!((w.ballistic_wind_from_deg - 290.0).abs() < 1e-6);
    assert!(w.residual_miss_m < LIMITS.tolerance_m);
    let refined = ((w.elevation_deg - 81.0).powi(2) + (w.azimuth_deg - 90.0).powi(2)).sqrt();
    let gap = ((w.elevation_deg - w.linear_elevation_deg).powi(2)
        + (w.azimuth_deg - w.linear_azimuth_deg).powi(2))
    .sqrt();
    (gap, refined)
}

#[test]
fn for_a_constant_wind_the_linear_correction_is_the_refined_one_to_first_order() {
    // The gap is second order: 4 times larger for twice the wind, while the correction doubles.
    let (g1, r1) = linear_against_refined(0.5);
    let (g2, r2) = linear_against_refined(1.0);
    assert!((r2 / r1 - 2.0).abs() < 0.1, "{r1} {r2}");
    assert!((3.2..4.8).contains(&(g2 / g1)), "{g1} {g2}");
    assert!(g2 < 0.1 * r2, "{g2} against {r2}");
}

#[test]
fn the_corrected_flight_through_a_sheared_profile_lands_on_the_still_air_point() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("ww");
    ascent_expecting(
        &[
            "windweight",
            "problems/aerobee150a.json",
            "--wind",
            "tests/data/winds/aerobee_profile.csv",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let s = read_json(&out.join("settings.json"));
    let f = |k: &str| s[k].as_f64().expect(k);
    // The floor asked for is 10 % of the uncorrected miss; the refinement reaches the tolerance.
    assert!(f("residual_miss_m") < 0.1 * f("uncorrected_miss_m"));
    assert!(f("residual_miss_m") < 100.0, "{}", f("residual_miss_m"));
    assert!(f("linear_miss_m") < 0.1 * f("uncorrected_miss_m"));
    // Most of the weight is near the ground, where the rocket is slow and weathercocks.
    let layers = s["layers"].as_array().expect("layers");
    let below_500: f64 = layers
        .iter()
        .filter(|l| l["top_m"].as_f64() <= Some(500.0))
        .map(|l| l["weight"].as_f64().expect("w"))
        .sum();
    assert!((0.5..0.9).contains(&below_500), "{below_500}");
    let last = layers.last().expect("last")["cumulative_weight"]
        .as_f64()
        .expect("c");
    assert!((last - 1.0).abs() < 1e-12);
    for f in [
        "weighting.csv",
        "weighting.png",
        "summary.json",
        "report.html",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // The corrected flight itself lands where settings.json says.
    let summary = read_json(&out.join("summary.json"));
    let lat = summary["final_state"]["geodetic_latitude_deg"]
        .as_f64()
        .expect("lat");
    assert!((lat - f("target_geodetic_latitude_deg")).abs() < 0.01);
}

#[test]
fn settings_beyond_the_launcher_are_refused() {
    // 15 m/s of head wind at every altitude: the correction lowers the elevation below 75 deg.
    let w = windweight::weight(
        &aerobee(),
        &profile(vec![15.0, 15.0], vec![90.0, 90.0], vec![0.0, 40_000.0]),
        LIMITS,
    )
    .expect("weights");
    assert!(!w.go);
    assert!(
        w.reason
            .as_deref()
            .unwrap_or("")
            .contains("outside the launcher's 75 to 89 deg"),
        "{:?}",
        w.reason
    );
}

/// The leo_cubesat optimum, optimised here once for the whole test binary (not read from the
/// committed `results/`, which a regression there would move with it): its
/// `problem_optimised.json`.
fn leo_optimum_file() -> &'static Path {
    static FILE: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
    FILE.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("ascent_ww_leo_{}", std::process::id()));
        let out = dir.join("opt");
        ascent_expecting(
            &[
                "optimise",
                "problems/leo_cubesat.json",
                "--out",
                out.to_str().expect("p"),
            ],
            0,
        );
        out.join("problem_optimised.json")
    })
}

/// The leo_cubesat optimum: an unguided orbital launcher.
fn leo_optimum() -> problem::Problem {
    problem::load(leo_optimum_file(), &[]).expect("loads").0
}

/// The insertion perigee altitude (m) and inclination of date (deg) of `p` flown at (`e`, `a`)
/// through `wind`, from the summary's own elements (not the weighting's).
fn insertion(p: &problem::Problem, e: f64, a: f64, wind: Option<Wind>) -> (f64, f64, f64) {
    let mut p = p.clone();
    let l = p.launch.as_mut().expect("launch");
    l.elevation_deg = e;
    l.azimuth_deg = a;
    p.environment.wind = wind;
    let f = ascent::flight::fly(&p).expect("flies");
    let s = ascent::flight::summary::summarise("o", &f, "");
    let o = s.insertion.expect("insertion").orbit_of_date;
    (
        o.perigee_altitude_m,
        o.inclination_deg,
        o.apogee_altitude_m.expect("bound"),
    )
}

const ORBIT_LIMITS: Limits = Limits {
    elevation_deg: (55.0, 85.0),
    azimuth_deg: (60.0, 130.0),
    tolerance_m: 50.0,
};

#[test]
fn an_orbital_launcher_is_brought_back_to_its_still_air_orbit() {
    let p = leo_optimum();
    let l = p.launch.clone().expect("launch");
    // A westerly sounding, 3 to 30 m/s.
    let wind = profile(
        vec![3.0, 8.0, 15.0, 30.0, 20.0],
        vec![250.0, 260.0, 265.0, 270.0, 270.0],
        vec![0.0, 1_000.0, 5_000.0, 12_000.0, 30_000.0],
    );
    let w = windweight::weight(&p, &wind, ORBIT_LIMITS).expect("weights");
    assert_eq!(w.target, "orbit");
    assert!(w.go, "{:?}", w.reason);
    let (hp0, i0, _) = insertion(&p, l.elevation_deg, l.azimuth_deg, None);
    let (hp1, i1, _) = insertion(&p, l.elevation_deg, l.azimuth_deg, Some(wind.clone()));
    let (hp2, i2, ha2) = insertion(&p, w.elevation_deg, w.azimuth_deg, Some(wind));
    // Uncorrected, the wind moves the orbit far (tens of km of perigee).
    assert!((hp1 - hp0).abs() > 10_000.0, "{hp1} vs {hp0}");
    // Corrected, perigee and inclination are back within the tolerance (inclination as its
    // cross-track metres at perigee), and well inside 10 % of the uncorrected miss.
    let r = 6_378_137.0 + hp0;
    let miss = |hp: f64, i: f64| (hp - hp0).hypot((i - i0).to_radians() * r);
    assert!(miss(hp2, i2) < 50.0, "{} m", miss(hp2, i2));
    assert!(miss(hp2, i2) < 0.1 * miss(hp1, i1));
    // The apogee is not controlled; it is reported.
    assert!((w.corrected_apogee_altitude_m.expect("apogee") - ha2).abs() < 1.0);
}

#[test]
fn in_still_air_an_orbital_launcher_needs_no_correction() {
    let p = leo_optimum();
    let l = p.launch.clone().expect("launch");
    let calm = profile(vec![1e-6, 1e-6], vec![270.0, 270.0], vec![0.0, 30_000.0]);
    let w = windweight::weight(&p, &calm, ORBIT_LIMITS).expect("weights");
    assert!((w.elevation_deg - l.elevation_deg).abs() < 1e-4);
    assert!((w.azimuth_deg - l.azimuth_deg).abs() < 1e-4);
    assert!(w.uncorrected_miss_m < 1.0 && w.go);
}

#[test]
fn an_orbital_correction_beyond_the_launcher_is_refused() {
    // The committed launcher limits (70 to 85 deg) cannot take the example sounding.
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("w");
    let o = ascent(&[
        "windweight",
        leo_optimum_file().to_str().expect("p"),
        "--wind",
        "problems/winds/example_sounding.csv",
        "--out",
        out.to_str().expect("p"),
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let s = read_json(&out.join("settings.json"));
    assert_eq!(s["target"], "orbit");
    assert_eq!(s["go"], false);
    let reason = s["reason"].as_str().expect("reason");
    assert!(
        reason.contains("outside the launcher's 70 to 85 deg"),
        "{reason}"
    );
}

#[test]
fn for_an_orbital_launcher_the_linear_correction_is_near_the_refined_one() {
    // The correction grows like the wind, and the linear method's settings stay within 10 % of
    // it. (They are off by a fixed 7.8 %, not a share that falls with the wind: its unit-wind
    // and tilt effects are differences of 1 m/s and 0.5 deg, over which this launcher's orbit
    // is already curved; the refinement removes it.)
    let p = leo_optimum();
    let l = p.launch.clone().expect("launch");
    let gap = |speed: f64| {
        let wind = profile(vec![speed, speed], vec![270.0, 270.0], vec![0.0, 40_000.0]);
        let w = windweight::weight(&p, &wind, ORBIT_LIMITS).expect("weights");
        let correction = (w.elevation_deg - l.elevation_deg).hypot(w.azimuth_deg - l.azimuth_deg);
        let gap =
            (w.linear_elevation_deg - w.elevation_deg).hypot(w.linear_azimuth_deg - w.azimuth_deg);
        (gap, correction)
    };
    let (g1, c1) = gap(0.25);
    let (g2, c2) = gap(0.5);
    assert!(g1 < 0.1 * c1 && g2 < 0.1 * c2, "{g1} vs {c1}, {g2} vs {c2}");
    assert!((c2 / c1 - 2.0).abs() < 0.05, "{c1} {c2}");
}
