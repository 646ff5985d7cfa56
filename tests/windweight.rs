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
