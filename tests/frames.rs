//! Frames, time and orbital elements against published worked examples (Vallado, *Fundamentals
//! of Astrodynamics and Applications*, 4th ed. 2013, as transcribed in the sources named below),
//! two-body propagation with a forward-back return, and the in-orbit test.

use ascent::dynamics::cartesian::{self, CartesianState};
use ascent::dynamics::frames;
use ascent::gravity::{Gravity, GravityConstants, GravityModel, MU_EARTH_M3_S2};
use ascent::integrate::{self, NoObserver, Settings, Stats};
use ascent::orbit;
use ascent::problem;
use nalgebra::{SVector, Vector3};

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

#[test]
fn gmst_matches_vallado_example_3_5() {
    // 1992 Aug 20, 12:14:00 UT1 (JD 2448855.009722...): GMST 152.578787810 deg (4th ed., p. 188;
    // JuliaSpace/SatelliteToolboxBase.jl test/time/gmst.jl), with the exact JD of 12:14:00.
    // 1992-08-20 00:00 is JD 2448854.5.
    let jd = 2_448_854.5 + (12.0 * 3600.0 + 14.0 * 60.0) / 86_400.0;
    assert!((deg(frames::gmst_rad(jd)) - 152.578_787_810).abs() < 5e-9);
}

/// Example 3-15: 2004 April 6, 07:51:28.386009 UTC (TAI - UTC = 32 s).
fn example_3_15_jd_utc() -> f64 {
    2_453_101.5 + (7.0 * 3600.0 + 51.0 * 60.0 + 28.386_009) / 86_400.0
}

#[test]
fn precession_and_nutation_angles_match_vallado_example_3_15() {
    // T_TT = 0.0426236319; zeta 0.0273055, theta 0.0237306, z 0.0273059 deg; eps_bar 23.4387368,
    // dpsi -0.0034108, deps 0.0020316 deg (SatelliteToolbox.jl test/transformations/fk5/*.jl,
    // galactics/beyond tests/frames/test_iau1980.py).
    let t = frames::tt_centuries(example_3_15_jd_utc());
    assert!((t - 0.042_623_631_9).abs() < 1e-10, "{t}");
    let (zeta, theta, z) = frames::precession_angles_rad(t);
    // The book prints 7 decimals: agreement to its rounding (5e-8 deg).
    for (got, book) in [(zeta, 0.027_305_5), (theta, 0.023_730_6), (z, 0.027_305_9)] {
        assert!(
            (deg(got) - book).abs() < 6e-8,
            "{} against {book}",
            deg(got)
        );
    }
    assert!((deg(frames::mean_obliquity_rad(t)) - 23.438_736_8).abs() < 6e-8);
    let (dpsi, deps) = frames::nutation_rad(t);
    assert!((deg(dpsi) + 0.003_410_8).abs() < 6e-8, "{}", deg(dpsi));
    assert!((deg(deps) - 0.002_031_6).abs() < 6e-8, "{}", deg(deps));
}

#[test]
fn j2000_mod_tod_and_teme_vectors_match_vallado_example_3_15() {
    // Without the celestial-pole corrections: r_J2000 = (5102.50960002, 6123.01152001,
    // 6378.13629999) km, r_MOD = (5094.0290167, 6127.8709363, 6380.2478885), r_TOD =
    // (5094.5147804, 6127.3664612, 6380.3445328) (SatelliteToolbox.jl test/transformations/fk5/fk5.jl);
    // r_TEME = (5094.1801072, 6127.6447052, 6380.3445327) (Vallado et al. 2006, AIAA 2006-6753
    // rev. 3, as in python-skyfield's tests).
    let jd = example_3_15_jd_utc();
    let j2000 = Vector3::new(5_102.509_600_02, 6_123.011_520_01, 6_378.136_299_99);
    let mod_ = Vector3::new(5_094.029_016_7, 6_127.870_936_3, 6_380.247_888_5);
    let tod = Vector3::new(5_094.514_780_4, 6_127.366_461_2, 6_380.344_532_8);
    let teme = Vector3::new(5_094.180_107_2, 6_127.644_705_2, 6_380.344_532_7);
    let p = frames::precession_j2000_to_mod(jd);
    let err = |a: Vector3<f64>, b: Vector3<f64>| (a - b).norm();
    assert!(
        err(p * j2000, mod_) < 3e-7,
        "MOD off by {} km",
        err(p * j2000, mod_)
    );
    let n = frames::mod_to_tod(jd);
    assert!(
        err(n * mod_, tod) < 3e-7,
        "TOD off by {} km",
        err(n * mod_, tod)
    );
    let m = frames::mod_to_teme(jd);
    assert!(
        err(m * mod_, teme) < 3e-7,
        "TEME off by {} km",
        err(m * mod_, teme)
    );
}

#[test]
fn elements_match_vallado_example_2_5() {
    // r = (6524.834, 6862.875, 6448.296) km, v = (4.901327, 5.533756, -1.976341) km/s:
    // a = 36127.343 km, e = 0.832853, i = 87.870 deg (an erratum: the state gives 87.869),
    // RAAN = 227.898, argp = 53.38, nu = 92.335 deg (4th ed. p. 116).
    let r = Vector3::new(6_524.834, 6_862.875, 6_448.296) * 1e3;
    let v = Vector3::new(4.901_327, 5.533_756, -1.976_341) * 1e3;
    let el = orbit::elements_from_state(&r, &v, MU_EARTH_M3_S2);
    assert!((el.semi_major_axis_m / 1e3 - 36_127.343).abs() < 0.01);
    assert!((el.eccentricity - 0.832_853).abs() < 1e-6);
    assert!((deg(el.inclination_rad) - 87.869).abs() < 1e-3);
    assert!((deg(el.raan_rad) - 227.898).abs() < 1e-3);
    assert!((deg(el.arg_perigee_rad) - 53.38).abs() < 0.01);
    assert!((deg(el.true_anomaly_rad) - 92.335).abs() < 1e-3);
    // And back: the elements give the state again.
    let (r2, v2) = orbit::state_from_elements(&el, MU_EARTH_M3_S2);
    assert!((r2 - r).norm() < 1e-6 && (v2 - v).norm() < 1e-9);
}

fn two_body(y0: CartesianState, t: f64) -> CartesianState {
    let g = Gravity::new(GravityModel::Spherical, GravityConstants::Wgs84);
    let f = |_t: f64, y: &CartesianState| cartesian::derivatives(y, &g, &Vector3::zeros(), 0.0);
    let rtol = 1e-13;
    let s = Settings {
        rtol,
        atol: SVector::<f64, 7>::from([1e-3, 1e-3, 1e-3, 1e-6, 1e-6, 1e-6, 1e-6]) * rtol,
        offset: SVector::zeros(),
        relative: SVector::repeat(1.0),
        step_s: 0.0,
        max_step_s: 60.0,
        min_step_s: 1e-9,
        max_steps: 1_000_000,
    };
    let mut stats = Stats::default();
    integrate::dopri5(&f, 0.0, y0, t, &[], &s, &mut NoObserver, &mut stats)
        .expect("integrates")
        .y
}

#[test]
fn two_body_propagation_matches_vallado_example_2_4_and_returns() {
    // r0 = (1131.340, -2282.343, 6672.423) km, v0 = (-5.64305, 4.30333, 2.42879) km/s, 40 min:
    // r = (-4219.7527, 4363.0292, -3958.7666) km, v = (3.689866, -1.916735, -6.112511) km/s
    // (poliastro's test_propagation.py, from the book).
    let y0 = CartesianState::from([
        1_131_340.0,
        -2_282_343.0,
        6_672_423.0,
        -5_643.05,
        4_303.33,
        2_428.79,
        1.0,
    ]);
    let y = two_body(y0, 2_400.0);
    let r = Vector3::new(y[0], y[1], y[2]) / 1e3;
    let v = Vector3::new(y[3], y[4], y[5]) / 1e3;
    let r_book = Vector3::new(-4_219.752_7, 4_363.029_2, -3_958.766_6);
    let v_book = Vector3::new(3.689_866, -1.916_735, -6.112_511);
    // To the book's rounding (5e-5 km, 5e-7 km/s per component).
    assert!((r - r_book).norm() < 1e-4, "{} km", (r - r_book).norm());
    assert!((v - v_book).norm() < 1e-6, "{} km/s", (v - v_book).norm());
    // Forward, back, forward, back: home again (nyx's reversibility test).
    let back = two_body(two_body(two_body(y, -2_400.0), 2_400.0), -2_400.0);
    let home = (Vector3::new(back[0], back[1], back[2]) - Vector3::new(y0[0], y0[1], y0[2])).norm();
    assert!(home < 1e-4, "{home} m from the start");
}

fn orbit_with_perigee(perigee_km: f64, physics: &str) -> problem::Problem {
    let re = ascent::earth::EQUATORIAL_RADIUS_M;
    let (rp, ra) = (re + perigee_km * 1e3, re + 1_500e3);
    let text = format!(
        r#"{{"name": "o",
        "initial_state": {{"epoch_utc": "2018-02-03T05:03:00Z", "orbit": {{
          "semi_major_axis_m": {a}, "eccentricity": {e}, "inclination_deg": 31,
          "raan_deg": 0, "arg_perigee_deg": 0, "true_anomaly_deg": 180}}}},
        "environment": {physics},
        "vehicle": {{"reference_area_m2": 0.03, "payload_mass_kg": 3,
          "cd_tables": {{"tumbling": {{"mach": [0], "cd": [2.2]}}}},
          "stages": [{{"name": "kick", "dry_mass_kg": 1, "cd_power_on": "tumbling",
            "engines": [{{"name": "m", "propellant_mass_kg": 1e-9, "isp_s": 200, "burn_time_s": 1}}]}}]}},
        "integrator": {{"rtol": 1e-11}},
        "stop": {{"at": "burnout"}}}}"#,
        a = 0.5 * (rp + ra),
        e = (ra - rp) / (ra + rp)
    );
    problem::from_value(&problem::parse_json(&text, "o").expect("json"), "o").expect("valid")
}

fn insertion(p: &problem::Problem) -> ascent::flight::summary::Insertion {
    let f = ascent::flight::fly(p).expect("flies");
    ascent::flight::summary::summarise("o", &f, "")
        .insertion
        .expect("insertion")
}

#[test]
fn in_orbit_means_a_revolution_above_the_floor() {
    // Insertion at apogee (a kick of 1e-9 kg of propellant: the perigee moves by micrometres).
    // Point-mass gravity in a vacuum over a sphere: the lowest altitude over the revolution is the
    // Kepler perigee exactly.
    let kepler = r#"{"atmosphere": "vacuum", "gravity": "spherical", "earth_shape": "sphere"}"#;
    let ins = insertion(&orbit_with_perigee(250.0, kepler));
    let lowest = ins.lowest_altitude_m.expect("flown");
    assert!((lowest - 250_000.0).abs() < 3e-3, "{lowest} m");
    assert_eq!(ins.in_orbit, Some(true));
    // The full physics: a 250 km perigee survives its revolution; a 107 km one is taken below it
    // by drag (it would not last): not in orbit, though its osculating perigee is above 100 km.
    let full = r#"{"atmosphere": "us76-hybrid", "gravity": "j2-j4"}"#;
    assert_eq!(
        insertion(&orbit_with_perigee(250.0, full)).in_orbit,
        Some(true)
    );
    let low = insertion(&orbit_with_perigee(107.0, full));
    assert_eq!(low.in_orbit, Some(false));
    assert!(low.lowest_altitude_m.expect("flown") < 107_000.0);
    assert!(low.orbit.perigee_altitude_m > 100_000.0);
}
