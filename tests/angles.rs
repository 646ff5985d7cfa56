//! Constraints on angles defined modulo 360 deg compare across 0/360 without a kink.

mod common;
use ascent::optimise::design::{is_periodic, near};
use common::*;

#[test]
fn periodic_quantities_are_taken_in_the_branch_nearest_the_bound() {
    assert!(is_periodic("insertion.orbit.raan_deg") && is_periodic("final_state.longitude_deg"));
    assert!(!is_periodic("insertion.orbit.inclination_deg"));
    assert!((near("insertion.orbit.raan_deg", 359.5, 0.5) - -0.5).abs() < 1e-12);
    assert!((near("insertion.orbit.raan_deg", 0.2, 359.0) - 360.2).abs() < 1e-12);
    assert!((near("final_state.longitude_deg", -179.7, 180.0) - 180.3).abs() < 1e-9);
    assert_eq!(near("insertion.orbit.inclination_deg", 359.5, 0.5), 359.5);
}

#[test]
fn an_impact_on_the_antimeridian_is_found_across_the_seam() {
    // The Aerobee moved west so that at 81 deg it lands just east of 180 deg (written -179.7):
    // the elevation that puts the impact exactly on 180 deg is found from either side.
    let dir = tempfile::tempdir().expect("tmp");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string("problems/aerobee150a.json").expect("r"))
            .expect("json");
    v["launch"]["longitude_deg"] = serde_json::json!(176.99);
    v["optimise"] = serde_json::json!({
        "method": "sqp",
        "variables": [{"path": "launch.elevation_deg", "lower": 75.0, "upper": 89.0, "initial": 81.0}],
        "objective": {"minimise": "launch.elevation_deg"},
        "constraints": [{"quantity": "final_state.longitude_deg", "op": "=", "value": 180.0, "scale": 1.0}]
    });
    let f = dir.path().join("seam.json");
    std::fs::write(&f, serde_json::to_string(&v).expect("s")).expect("w");
    let out = dir.path().join("o");
    ascent_expecting(
        &[
            "optimise",
            f.to_str().expect("p"),
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let o = read_json(&out.join("optimum.json"));
    assert_eq!(o["status"], "converged", "{}", o["reason"]);
    let lon = o["constraints"][0]["value"].as_f64().expect("lon");
    assert!((lon - 180.0).abs() < 1e-5, "{lon}");
    let s = read_json(&out.join("summary.json"));
    let written = s["final_state"]["longitude_deg"].as_f64().expect("lon");
    assert!((written.abs() - 180.0).abs() < 1e-5, "{written}");
}
