//! Valid-looking problems: the committed problems with their numbers changed by the fuzzer's
//! bytes (random vehicles, states, winds, sequences and tolerances). Nothing may panic or hang,
//! a refused problem must say why, and an accepted one must fly to a status with no NaN or
//! infinity in any output (the summary's numbers, every event, every landing, the trajectory).
#![no_main]

use ascent::flight::{fly_with, summary, FlyOptions};
use ascent::problem;
use libfuzzer_sys::fuzz_target;
use serde_json::Value;

/// The seeds: problems that read no other file.
const SEEDS: [&str; 7] = [
    include_str!("../../problems/aerobee150a.json"),
    include_str!("../../problems/leo_cubesat.json"),
    include_str!("../../problems/ss520_5.json"),
    include_str!("../../problems/orbit_leo.json"),
    include_str!("../../problems/nasa_case01.json"),
    include_str!("../../problems/nasa_case09.json"),
    include_str!("../../problems/delta3_simple.json"),
];

/// Dotted paths of every number in a JSON value.
fn numbers(v: &Value, prefix: &str, out: &mut Vec<String>) {
    let join = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        Value::Number(_) => out.push(prefix.to_string()),
        Value::Object(m) => m.iter().for_each(|(k, x)| numbers(x, &join(k), out)),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| numbers(x, &join(&i.to_string()), out)),
        _ => {}
    }
}

/// A new value for a number `x` from four bytes: scaled, shifted, zeroed, negated or set to
/// the extremes a user might type.
fn mutate(x: f64, b: &[u8]) -> f64 {
    let r = f64::from(u16::from_le_bytes([b[1], b[2]])) / 65_535.0;
    match b[0] % 8 {
        0 => x * (r * 3.0),
        1 => x + (r - 0.5) * (x.abs() + 1.0),
        2 => 0.0,
        3 => -x,
        4 => x * 1e-6,
        5 => x * 1e6,
        6 => (r - 0.5) * 1e4,
        _ => x * (1.0 + (r - 0.5) * 1e-3),
    }
}

fn finite_all(xs: &[f64]) -> bool {
    xs.iter().all(|x| x.is_finite())
}

fuzz_target!(|data: &[u8]| {
    let Some((&pick, rest)) = data.split_first() else { return };
    let mut value: Value = serde_json::from_str(SEEDS[pick as usize % SEEDS.len()]).expect("seed");
    let mut paths = Vec::new();
    numbers(&value, "", &mut paths);
    for chunk in rest.chunks_exact(5).take(12) {
        let path = &paths[usize::from(u16::from_le_bytes([chunk[0], chunk[1]])) % paths.len()];
        let Ok(x) = problem::paths::get_number(&value, path) else { continue };
        let y = mutate(x, &chunk[2..]);
        let _ = problem::paths::set_number(&mut value, path, y);
    }
    let mut p = match problem::from_value(&value, "fuzz") {
        Ok(p) => p,
        Err(e) => {
            assert!(!e.to_string().trim().is_empty(), "a refusal without a reason");
            return;
        }
    };
    // Bounded work per input: a hang is a step budget or a flight time, never a loop.
    p.integrator.max_steps = p.integrator.max_steps.min(20_000);
    p.stop.max_time_s = p.stop.max_time_s.min(20_000.0);
    let options = FlyOptions { record: true, ..Default::default() };
    let Ok(f) = fly_with(&p, &options) else { return };
    assert!(f.final_time_s.is_finite());
    let s = summary::summarise(&p.name, &f, "");
    let optional = [
        s.apogee_altitude_m,
        s.apogee_time_s,
        s.apogee_downrange_m,
        s.impact_time_s,
        s.impact_downrange_m,
        s.max_dynamic_pressure_pa,
        s.max_mach,
        s.max_axial_load_g,
        s.descent_max_dynamic_pressure_pa,
        s.descent_max_deceleration_g,
        s.coast_min_altitude_m,
    ];
    assert!(optional.iter().all(|x| x.is_none_or(f64::is_finite)), "{optional:?}");
    let fs = &s.final_state;
    assert!(
        finite_all(&[fs.time_s, fs.radius_m, fs.altitude_m, fs.speed_m_s, fs.mass_kg])
            && finite_all(&[fs.geodetic_latitude_deg, fs.longitude_deg, fs.azimuth_deg]),
        "final state"
    );
    for e in &f.events {
        assert!(finite_all(e.state.as_slice()), "event {}", e.name);
    }
    for l in &f.landings {
        assert!(finite_all(&[l.time_s, l.geodetic_latitude_deg, l.longitude_deg]), "{}", l.name);
    }
    for e in &s.engines {
        assert!(finite_all(&[e.total_impulse_vacuum_n_s, e.mean_isp_vacuum_s]), "{}", e.name);
    }
    let csv = ascent::report::tables::trajectory_csv(
        &f.tracker.samples,
        &f.tracker.attitude,
        ascent::report::plots::has_air(&f),
    )
    .expect("a trajectory");
    let text = String::from_utf8_lossy(&csv);
    assert!(!text.contains("NaN") && !text.contains("inf"), "trajectory.csv");
});
