//! The 6-DOF flight against NASA's check-cases (NASA/TM-2015-218675: six simulation tools'
//! published trajectories, tests/data/nasa_checkcases/), closed forms of rigid-body motion, and
//! the 3-DOF flight it must reduce to.

use ascent::dynamics::rigid_body as rb;
use ascent::flight::{self, Flight};
use ascent::problem;
use std::collections::BTreeMap;
use std::path::Path;

fn load(name: &str) -> problem::Problem {
    problem::load(Path::new(&format!("problems/{name}")), &[])
        .expect("problem loads")
        .0
}

/// Rows of a reference file: per time, per tool, column name to value.
type Reference = BTreeMap<u64, BTreeMap<String, BTreeMap<String, f64>>>;

fn reference(case: &str) -> Reference {
    let text = std::fs::read_to_string(format!("tests/data/nasa_checkcases/{case}.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut out = Reference::new();
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let t: f64 = cells[0].parse().unwrap();
        let row = header[2..]
            .iter()
            .zip(&cells[2..])
            .map(|(h, c)| (h.to_string(), c.parse::<f64>().unwrap()))
            .collect();
        out.entry(t.round() as u64)
            .or_default()
            .insert(cells[1].to_string(), row);
    }
    out
}

/// Our value of `column` at whole second `t` of a flight sampled every 0.1 s.
fn ours(f: &Flight, t: u64, column: &str) -> f64 {
    let i = f
        .tracker
        .samples
        .iter()
        .rposition(|s| (s.time_s - t as f64).abs() < 1e-9)
        .expect("a row at the whole second");
    let s = &f.tracker.samples[i];
    let a = || &f.tracker.attitude[i];
    match column {
        "yaw_rad" => a().yaw_deg.to_radians(),
        "pitch_rad" => a().pitch_deg.to_radians(),
        "roll_rad" => a().roll_deg.to_radians(),
        "p_rad_s" => a().roll_rate_deg_s.to_radians(),
        "q_rad_s" => a().pitch_rate_deg_s.to_radians(),
        "r_rad_s" => a().yaw_rate_deg_s.to_radians(),
        "altitude_m" => s.altitude_m,
        "longitude_rad" => s.longitude_deg.to_radians(),
        other => panic!("no column {other}"),
    }
}

/// The largest distance of our value outside the tools' range at any whole second (0: inside
/// at every one), and the widest spread of the tools, for `column`; `skip` tools left out.
fn outside_spread(f: &Flight, r: &Reference, column: &str, skip: &[&str]) -> (f64, f64) {
    let (mut worst, mut spread) = (0.0_f64, 0.0_f64);
    for (&t, tools) in r {
        let values: Vec<f64> = tools
            .iter()
            .filter(|(name, _)| !skip.contains(&name.as_str()))
            .map(|(_, row)| row[column])
            .collect();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let v = ours(f, t, column);
        worst = worst.max(lo - v).max(v - hi);
        spread = spread.max(hi - lo);
    }
    (worst, spread)
}

/// A problem from JSON, loaded and checked as a file is.
fn from_json(name: &str, json: &serde_json::Value) -> problem::Problem {
    let dir = std::env::temp_dir().join(format!("ascent_six_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("p.json");
    std::fs::write(&file, json.to_string()).unwrap();
    problem::load(&file, &[]).expect("valid").0
}

fn fly(name: &str) -> Flight {
    let f = flight::fly(&load(name)).expect("flies");
    assert_eq!(f.status, flight::FlightStatus::Completed, "{:?}", f.message);
    f
}

const ATTITUDE: [&str; 6] = [
    "yaw_rad",
    "pitch_rad",
    "roll_rad",
    "p_rad_s",
    "q_rad_s",
    "r_rad_s",
];

#[test]
fn tumbling_brick_sits_inside_the_six_tools_spread() {
    // Case 2: free rotation about the intermediate axis. sim_02's Euler angles drift from its own
    // body rates (tests/data/nasa_checkcases/README.md), so its attitude is left out; its rates
    // are kept.
    let f = fly("nasa_case02.json");
    let r = reference("case_02");
    for column in ATTITUDE {
        let skip: &[&str] = if column.ends_with("_rad") {
            &["sim_02"]
        } else {
            &[]
        };
        let (worst, spread) = outside_spread(&f, &r, column, skip);
        // Inside the tools' range to 1e-7 (rad, rad/s): their own spread is 2e-5 to 5e-5.
        assert!(
            worst <= 1e-7,
            "{column}: {worst:e} outside a spread of {spread:e}"
        );
    }
}

#[test]
fn damped_tumbling_brick_sits_inside_the_six_tools_spread() {
    // Case 3: damping moments on the rates relative to the air (sim_05 and sim_06's
    // convention; sim_01, 02 and 04 damp the rates relative to inertial space).
    // We fly within 3e-6 rad of sim_05, which is at the range's edge much of the time, and
    // sim_05's rows at most whole seconds are interpolated from its own samples (README there):
    // inside the range to 1e-5, against a spread of 1e-3 to 1e-2.
    let f = fly("nasa_case03.json");
    let r = reference("case_03");
    for column in ATTITUDE {
        let (worst, spread) = outside_spread(&f, &r, column, &[]);
        assert!(
            worst <= 1e-5,
            "{column}: {worst:e} outside a spread of {spread:e}"
        );
    }
}

#[test]
fn spheres_sit_inside_the_six_tools_spread() {
    // Cases 1, 6, 9: a sphere has no moments; its flight is the point mass's. Altitude to 1 mm
    // and longitude to 1e-10 rad (0.6 mm) outside the tools' range at most.
    for (name, case) in [
        ("nasa_case01.json", "case_01"),
        ("nasa_case06.json", "case_06"),
        ("nasa_case09.json", "case_09"),
    ] {
        let f = fly(name);
        let r = reference(case);
        let (worst, spread) = outside_spread(&f, &r, "altitude_m", &[]);
        assert!(
            worst <= 1e-3,
            "{case} altitude {worst:e} m outside {spread:e}"
        );
        let (worst, spread) = outside_spread(&f, &r, "longitude_rad", &[]);
        assert!(
            worst <= 1e-10,
            "{case} longitude {worst:e} rad outside {spread:e}"
        );
    }
}

/// A problem flown as the point mass, in the given state form.
fn point_mass(name: &str, state: problem::StateForm) -> Flight {
    let mut p = load(name);
    p.dynamics = problem::Dynamics::ThreeDof;
    p.integrator.state = state;
    let f = flight::fly(&p).expect("flies");
    assert_eq!(f.status, flight::FlightStatus::Completed, "{:?}", f.message);
    f
}

#[test]
fn spheres_in_three_dof_sit_inside_the_six_tools_spread_and_on_the_rigid_body() {
    // Cases 1 and 6 start at rest (the spherical state's singularity: `auto` flies them in
    // Cartesian coordinates), case 9 at 1,000 ft/s; the point mass must fly them as the rigid
    // body does: measured 1.6e-8 m (case 1) and 8e-9 m (case 6) apart after 30 s.
    for (name, case) in [
        ("nasa_case01.json", "case_01"),
        ("nasa_case06.json", "case_06"),
        ("nasa_case09.json", "case_09"),
    ] {
        let f3 = point_mass(name, problem::StateForm::Auto);
        let r = reference(case);
        let (worst, spread) = outside_spread(&f3, &r, "altitude_m", &[]);
        assert!(
            worst <= 1e-3,
            "{case} altitude {worst:e} m outside {spread:e}"
        );
        let (worst, spread) = outside_spread(&f3, &r, "longitude_rad", &[]);
        assert!(
            worst <= 1e-10,
            "{case} longitude {worst:e} rad outside {spread:e}"
        );
        let f6 = fly(name);
        let p3 = f3
            .model
            .inertial(f3.final_time_s, &f3.final_state)
            .position_m;
        let p6 = f6
            .model
            .inertial(f6.final_time_s, &f6.final_state)
            .position_m;
        let apart = (p3 - p6).norm();
        println!("{case}: 3-DOF and 6-DOF {apart:e} m apart");
        assert!(apart < 1e-6, "{case}: {apart:e} m apart");
    }
}

#[test]
fn cannonball_in_six_dof_is_the_point_mass_flight() {
    // Case 9 flown by both sets of equations: the same forces, so the same path.
    let p6 = load("nasa_case09.json");
    let mut p3 = p6.clone();
    p3.dynamics = problem::Dynamics::ThreeDof;
    let f6 = flight::fly(&p6).unwrap();
    let f3 = flight::fly(&p3).unwrap();
    let last6 = f6.tracker.samples.last().unwrap();
    let last3 = f3.tracker.samples.last().unwrap();
    let c6 = f6
        .model
        .inertial(f6.final_time_s, &f6.final_state)
        .position_m;
    let c3 = f3
        .model
        .inertial(f3.final_time_s, &f3.final_state)
        .position_m;
    assert!((c6 - c3).norm() < 1e-3, "{} m apart", (c6 - c3).norm());
    assert!((last6.speed_m_s - last3.speed_m_s).abs() < 1e-6);
}

#[test]
fn quaternion_norm_drifts_by_the_integration_error_only() {
    // The quaternion is integrated freely inside a phase and renormalised at its boundaries;
    // the tumbling brick flies its 30 s in one phase. Its norm drifts by 2.6e-10 at rtol 1e-10
    // (the rotation is always taken from the normalised quaternion).
    let f = fly("nasa_case02.json");
    let y = f.final_six_state.expect("a 6-DOF flight");
    let drift = (rb::quaternion_norm(&y) - 1.0).abs();
    println!("quaternion norm drift over 30 s: {drift:e}");
    assert!(drift > 0.0 && drift < 5e-10, "{drift:e}");
}

/// The inertial attitude of each row (the frames coincide without Earth rotation): body x and
/// the angular momentum direction, from the rows' quaternion and rates.
fn axis_and_momentum(
    f: &Flight,
    ix: f64,
    it: f64,
) -> Vec<(f64, nalgebra::Vector3<f64>, nalgebra::Vector3<f64>)> {
    f.tracker
        .samples
        .iter()
        .zip(&f.tracker.attitude)
        .map(|(s, a)| {
            let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                a.quaternion_body_to_ecef_w,
                a.quaternion_body_to_ecef_x,
                a.quaternion_body_to_ecef_y,
                a.quaternion_body_to_ecef_z,
            ));
            let w = nalgebra::Vector3::new(a.roll_rate_deg_s, a.pitch_rate_deg_s, a.yaw_rate_deg_s)
                .map(f64::to_radians);
            let h = q * nalgebra::Vector3::new(ix * w.x, it * w.y, it * w.z);
            (s.time_s, q * nalgebra::Vector3::x(), h)
        })
        .collect()
}

/// A body of `payload_six_dof` inertia (ix, it, it) and rates (p, q, r) deg/s, without air or
/// Earth rotation: torque-free.
fn free_body(ix: f64, it: f64, rates: [f64; 3], seconds: f64) -> Flight {
    let mut p = load("nasa_case02.json");
    p.environment.atmosphere = ascent::atmosphere::AtmosphereKind::Vacuum;
    p.environment.earth_rotation = false;
    p.stop.max_time_s = seconds;
    p.integrator.output_interval_s = 0.01;
    let mp = &mut p.vehicle.payload_six_dof.as_mut().unwrap().mass_properties;
    mp.ixx_kg_m2 = problem::Varying::Constant(ix);
    mp.iyy_kg_m2 = problem::Varying::Constant(it);
    mp.izz_kg_m2 = None;
    p.initial_state
        .as_mut()
        .unwrap()
        .attitude
        .as_mut()
        .unwrap()
        .body_rates_deg_s = Some(rates);
    let f = flight::fly(&p).unwrap();
    assert_eq!(f.status, flight::FlightStatus::Completed);
    f
}

#[test]
fn torque_free_symmetric_top_cones_and_precesses_as_the_closed_form() {
    // Ix = 2, It = 5 kg m^2, p = 3 rad/s, transverse 0.4 rad/s: the axis cones about the fixed
    // angular momentum H at tan(theta) = It w_t / (Ix p) and precesses about it at |H| / It
    // (e.g. Kaplan, *Modern Spacecraft Dynamics and Control*, 1976, §3.2).
    let (ix, it, p, wt) = (2.0, 5.0, 3.0_f64, 0.4_f64);
    let f = free_body(ix, it, [p.to_degrees(), wt.to_degrees(), 0.0], 20.0);
    let rows = axis_and_momentum(&f, ix, it);
    let h0 = rows[0].2;
    let h_norm = (ix * p).hypot(it * wt);
    let cone = (it * wt / (ix * p)).atan();
    let rate = h_norm / it;
    let u = h0.normalize();
    let e1 = (rows[0].1 - u * rows[0].1.dot(&u)).normalize();
    let e2 = u.cross(&e1);
    let (mut unwrapped, mut last) = (0.0_f64, 0.0_f64);
    let (mut dh, mut dcone, mut dphase) = (0.0_f64, 0.0_f64, 0.0_f64);
    for (t, axis, h) in &rows {
        dh = dh.max((h - h0).norm() / h_norm);
        dcone = dcone.max((axis.dot(&u).clamp(-1.0, 1.0).acos() - cone).abs());
        let phase = axis.dot(&e2).atan2(axis.dot(&e1));
        let mut d = phase - last;
        d -= (d / std::f64::consts::TAU).round() * std::f64::consts::TAU;
        unwrapped += d;
        last = phase;
        dphase = dphase.max((unwrapped - rate * t).abs());
    }
    println!("over 20 s: |dH|/H {dh:e}, cone {dcone:e} rad, precession phase {dphase:e} rad");
    assert!(
        dh < 1e-9 && dcone < 3e-9 && dphase < 3e-9,
        "{dh:e} {dcone:e} {dphase:e}"
    );
}

#[test]
fn short_period_matches_the_linearised_theory() {
    // A statically stable body flown level at 300 m/s in air of constant density, started at 2
    // deg incidence: alpha'' - (M_q - a) alpha' + (-M_alpha - a M_q) alpha = 0 with
    // a = q S C_N_alpha / (m V), M_alpha = -q S C_N_alpha l / I, M_q = q S d^2 C_m_q / (2 V I)
    // (e.g. Etkin, *Dynamics of Atmospheric Flight*, 1972, §9.3, the short-period approximation).
    let (m, it, s, d, cna, l, cmq, v, rho): (f64, f64, f64, f64, f64, f64, f64, f64, f64) =
        (10.0, 1.0, 0.01, 0.1, 10.0, 0.1, -100.0, 300.0, 0.4);
    let json = serde_json::json!({
        "name": "short period", "dynamics": "6dof",
        "initial_state": {"epoch_utc": "2000-01-01T12:00:00Z",
            "planet_fixed": {"altitude_m": 10000.0, "latitude_deg": 0.0, "longitude_deg": 0.0,
                "speed_m_s": v, "flight_path_angle_deg": 0.0, "azimuth_deg": 90.0},
            "attitude": {"yaw_deg": 90.0, "pitch_deg": 2.0, "roll_deg": 0.0, "body_rates_deg_s": [0.0, 0.0, 0.0]}},
        "environment": {"atmosphere": "exponential", "earth_rotation": false, "gravity": "spherical",
            "exponential_atmosphere": {"density_kg_m3": rho, "scale_height_m": 1e6}},
        "vehicle": {"reference_area_m2": s, "payload_mass_kg": m, "cd_tables": {}, "stages": [],
            "payload_six_dof": {"mass_properties": {"cg_from_nose_m": 1.0, "ixx_kg_m2": 0.1, "iyy_kg_m2": it},
                "aerodynamics": {"reference_length_m": d, "cn_alpha_per_rad": cna, "cp_from_nose_m": 1.0 + l, "cm_q_per_rad": cmq}}},
        "integrator": {"method": "dopri5", "rtol": 1e-10, "output_interval_s": 0.001},
        "stop": {"at": "time", "max_time_s": 3.0}
    });
    let p = from_json("short_period", &json);
    let f = flight::fly(&p).unwrap();
    assert_eq!(f.status, flight::FlightStatus::Completed, "{:?}", f.message);
    // The density at the 10 km flown: rho exp(-h / H).
    let qbar = 0.5 * rho * (-10_000.0_f64 / 1e6).exp() * v * v;
    let a = qbar * s * cna / (m * v);
    let m_alpha = -qbar * s * cna * l / it;
    let m_q = qbar * s * d * d * cmq / (2.0 * v * it);
    let wn2 = -m_alpha - a * m_q;
    let sigma = 0.5 * (a - m_q);
    let wd = (wn2 - sigma * sigma).sqrt();
    // Extremes of alpha (parabolic refinement on the 1 ms rows).
    let alpha: Vec<(f64, f64)> = f
        .tracker
        .samples
        .iter()
        .zip(&f.tracker.attitude)
        .map(|(s, a)| (s.time_s, a.angle_of_attack_deg))
        .collect();
    let mut extremes = Vec::new();
    for w in alpha.windows(3) {
        let (a0, a1, a2) = (w[0].1, w[1].1, w[2].1);
        if (a1 - a0) * (a2 - a1) < 0.0 && w[2].0 > w[0].0 {
            let h = w[1].0 - w[0].0;
            let c = (a0 - 2.0 * a1 + a2) / (h * h);
            let b = (a2 - a0) / (2.0 * h);
            extremes.push((w[1].0 - b / c, a1 - b * b / (2.0 * c)));
        }
    }
    assert!(extremes.len() >= 10, "{} extremes", extremes.len());
    let n = extremes.len() - 1;
    let half_period = (extremes[n].0 - extremes[0].0) / n as f64;
    let measured_wd = std::f64::consts::PI / half_period;
    // Successive peak-to-peak swings decay by exp(-sigma T/2).
    let swing = |k: usize| (extremes[k + 1].1 - extremes[k].1).abs();
    let measured_sigma = (swing(0) / swing(n - 1)).ln() / (extremes[n - 1].0 - extremes[0].0);
    println!("damped frequency {measured_wd} against {wd} rad/s, decay {measured_sigma} against {sigma} /s");
    assert!(
        (measured_wd / wd - 1.0).abs() < 2e-3,
        "frequency {measured_wd} against {wd}"
    );
    assert!(
        (measured_sigma / sigma - 1.0).abs() < 5e-3,
        "damping {measured_sigma} against {sigma}"
    );
}

#[test]
fn a_stiffer_rocket_tends_to_the_point_mass_gravity_turn() {
    // Calisto with its normal-force slope times k and its transverse inertia over k (no pitch
    // damping): the weathercock frequency grows as k and the incidence that turns the body
    // along the gravity turn falls as 1/k^2, so the flight tends to the 3-DOF zero-incidence
    // turn. Measured: the apogee downrange gap 34.8, 6.0, 0.82, 0.53 m at k = 1, 10, 100, 1000
    // (about 1/k, to a floor of 0.5 m, 0.08 %: the jet damping's moment, not scaled); the
    // apogee altitude gap 4.5, 0.79, 0.10, 0.064 m. With the real inertia and damping the
    // gap stays near 11 m at k = 1000: the normal force that turns the body's inertia against
    // its damping is a real side force, which the point mass does not have.
    let p6 = load("calisto.json");
    let mut p3 = p6.clone();
    p3.dynamics = problem::Dynamics::ThreeDof;
    let point = flight::fly(&p3).unwrap();
    let apogee = |f: &Flight| {
        let e = f.event("apogee").expect("apogee");
        (e.altitude_m, e.downrange_m)
    };
    let (h3, x3) = apogee(&point);
    let mut gaps = Vec::new();
    for k in [1.0, 10.0, 100.0, 1000.0] {
        let mut p = p6.clone();
        let six = p.vehicle.stages[0].six_dof.as_mut().unwrap();
        let a = six.aerodynamics.as_mut().unwrap();
        if let Some(problem::OneOrMany::Many(v)) = &mut a.cn_alpha_per_rad {
            v.iter_mut().for_each(|c| *c *= k);
        }
        a.cm_q_per_rad = None;
        if let problem::Varying::Burn { full, burnt } = &mut six.mass_properties.iyy_kg_m2 {
            *full /= k;
            *burnt /= k;
        }
        let f = flight::fly(&p).unwrap();
        assert_eq!(f.status, flight::FlightStatus::Impact, "{:?}", f.message);
        let (h, x) = apogee(&f);
        println!("k {k}: apogee {h:.3} m (3-DOF {h3:.3}), downrange {x:.3} m (3-DOF {x3:.3})");
        gaps.push(((h - h3).abs(), (x - x3).abs()));
    }
    assert!(
        gaps[1].1 < 0.2 * gaps[0].1 && gaps[2].1 < 0.2 * gaps[1].1,
        "{gaps:?}"
    );
    assert!(gaps[3].1 < 0.6 && gaps[3].0 < 0.08, "{gaps:?}");
}

#[test]
fn spinning_stage_cones_under_a_thrust_offset_as_the_closed_form() {
    // A stage spinning at p about its axis, thrust T through a line offset d from the centre of
    // mass (nozzle at the centre of mass: no jet damping; constant inertia): a body-fixed
    // torque M = T d. Small angles, the axis' deviation xi (complex) obeys
    // I_t xi'' - i I_x p xi' = M e^(i p t), so from rest
    // xi = A e^(ipt) - A (I_t / I_x) e^(i nu t) - A (1 - I_t / I_x), A = M / ((I_x - I_t) p^2),
    // nu = I_x p / I_t: the spin-rate circle and the nutation about a displaced mean axis (e.g.
    // Thomson, *Introduction to Space Dynamics*, 1961, ch. 7; Wie, *Space Vehicle Dynamics and
    // Control*, 2008, §6.4).
    let (ix, it, p, thrust, d): (f64, f64, f64, f64, f64) = (2.0, 10.0, 20.0, 1000.0, 1e-3);
    let json = serde_json::json!({
        "name": "coning", "dynamics": "6dof",
        "initial_state": {"epoch_utc": "2000-01-01T12:00:00Z",
            "planet_fixed": {"altitude_m": 500000.0, "latitude_deg": 10.0, "longitude_deg": 20.0,
                "speed_m_s": 7000.0, "flight_path_angle_deg": 0.0, "azimuth_deg": 90.0},
            "attitude": {"yaw_deg": 30.0, "pitch_deg": 20.0, "roll_deg": 0.0, "body_rates_deg_s": [p.to_degrees(), 0.0, 0.0]}},
        "environment": {"atmosphere": "vacuum", "earth_rotation": false, "gravity": "spherical"},
        "vehicle": {"reference_area_m2": 0.1, "payload_mass_kg": 10.0, "cd_tables": {"none": {"mach": [0.0], "cd": [0.0]}},
            "stages": [{"name": "spinner", "dry_mass_kg": 50.0, "cd_power_on": "none",
                "engines": [{"name": "motor", "thrust_n": thrust, "isp_s": 300.0, "propellant_mass_kg": 1.7}],
                "separation": {"after": "never"},
                "six_dof": {"mass_properties": {"cg_from_nose_m": 1.0, "ixx_kg_m2": ix, "iyy_kg_m2": it},
                    "nozzle_exit_from_nose_m": 1.0, "thrust_offset_m": d}}],
            "payload_six_dof": {"mass_properties": {"cg_from_nose_m": 0.5, "ixx_kg_m2": 0.1, "iyy_kg_m2": 0.1}}},
        "integrator": {"method": "dopri5", "rtol": 1e-10, "output_interval_s": 0.005},
        "stop": {"at": "time", "max_time_s": 4.9}
    });
    let f = flight::fly(&from_json("coning", &json)).unwrap();
    assert_eq!(f.status, flight::FlightStatus::Completed, "{:?}", f.message);
    let rows = axis_and_momentum(&f, ix, it);
    let x0 = rows[0].1;
    let a = thrust * d / ((ix - it) * p * p);
    let nu = ix * p / it;
    let mut worst = 0.0_f64;
    let mut largest = 0.0_f64;
    for (t, axis, _) in &rows {
        let deviation = axis.dot(&x0).clamp(-1.0, 1.0).acos();
        // |xi| / |A| = |e^(ipt) - k e^(i nu t) - (1 - k)|, k = I_t / I_x.
        let k = it / ix;
        let (re, im) = (
            (p * t).cos() - k * (nu * t).cos() - (1.0 - k),
            (p * t).sin() - k * (nu * t).sin(),
        );
        let theory = a.abs() * re.hypot(im);
        worst = worst.max((deviation - theory).abs());
        largest = largest.max(theory);
    }
    println!("coning: largest deviation {largest:e} rad, worst error {worst:e} rad");
    // Second order in the angle: (3e-3)^2 ~ 1e-5 relative.
    assert!(
        largest > 2.5e-3 && worst < 2e-5 * largest,
        "{worst:e} of {largest:e}"
    );
}

/// A two-stage 6-DOF rocket: a booster, then a spun-up sustainer that separates with a
/// tip-off, its configurations' centres of mass apart.
fn two_stage() -> serde_json::Value {
    serde_json::json!({
        "name": "two stages", "dynamics": "6dof",
        "launch": {"latitude_deg": 37.8, "longitude_deg": -75.5, "altitude_m": 0.0, "rail_length_m": 10.0,
            "elevation_deg": 84.0, "azimuth_deg": 90.0},
        "environment": {"atmosphere": "us76-hybrid", "gravity": "j2-j4"},
        "vehicle": {"reference_area_m2": 0.05, "payload_mass_kg": 20.0,
            "cd_tables": {"body": {"mach": [0.0, 1.0, 3.0], "cd": [0.4, 0.6, 0.35]}},
            "stages": [
                {"name": "booster", "dry_mass_kg": 60.0, "cd_power_on": "body",
                 "engines": [{"name": "booster_motor", "thrust_n": 30000.0, "isp_s": 230.0, "propellant_mass_kg": 120.0}],
                 "separation": {"after": "booster_motor_burnout", "delay_s": 0.5},
                 "six_dof": {"mass_properties": {"cg_from_nose_m": {"full": 3.2, "burnt": 2.6},
                        "ixx_kg_m2": {"full": 3.0, "burnt": 2.0}, "iyy_kg_m2": {"full": 400.0, "burnt": 300.0}},
                    "aerodynamics": {"reference_length_m": 0.25, "cn_alpha_per_rad": 9.0, "cp_from_nose_m": 3.9, "cm_q_per_rad": -600.0},
                    "nozzle_exit_from_nose_m": 5.0, "tip_off": {"pitch_deg_s": 1.5, "yaw_deg_s": -0.5}}},
                {"name": "sustainer", "dry_mass_kg": 25.0, "cd_power_on": "body",
                 "engines": [{"name": "sustainer_motor", "thrust_n": 6000.0, "isp_s": 250.0, "propellant_mass_kg": 45.0,
                    "ignition": {"after": "booster_separation", "delay_s": 1.0}}],
                 "separation": {"after": "never"},
                 "six_dof": {"mass_properties": {"cg_from_nose_m": {"full": 1.7, "burnt": 1.4},
                        "ixx_kg_m2": {"full": 0.8, "burnt": 0.6}, "iyy_kg_m2": {"full": 40.0, "burnt": 30.0}},
                    "aerodynamics": {"reference_length_m": 0.25, "cn_alpha_per_rad": 6.0, "cp_from_nose_m": 2.2, "cm_q_per_rad": -300.0},
                    "nozzle_exit_from_nose_m": 2.8,
                    "spin": {"rate_rpm": 180.0, "at": {"after": "booster_separation", "delay_s": 0.5}}}}],
            "payload_six_dof": {"mass_properties": {"cg_from_nose_m": 0.5, "ixx_kg_m2": 0.2, "iyy_kg_m2": 1.5}}},
        "integrator": {"method": "dopri5", "rtol": 1e-9, "output_interval_s": 0.1},
        "stop": {"at": "apogee", "max_time_s": 600.0}
    })
}

#[test]
fn staging_keeps_mass_moves_the_centre_of_mass_and_adds_the_tip_off_and_spin() {
    let p6 = from_json("two_stage", &two_stage());
    let f6 = flight::fly(&p6).unwrap();
    assert_eq!(f6.status, flight::FlightStatus::Apogee, "{:?}", f6.message);
    let mut p3 = p6.clone();
    p3.dynamics = problem::Dynamics::ThreeDof;
    let f3 = flight::fly(&p3).unwrap();
    // The same mass flows on the same clock: the same mass at every timed event.
    for name in [
        "booster_motor_burnout",
        "booster_separation",
        "sustainer_motor_ignition",
        "sustainer_motor_burnout",
    ] {
        let (e6, e3) = (f6.event(name).unwrap(), f3.event(name).unwrap());
        assert_eq!(e6.time_s, e3.time_s, "{name}");
        let (m6, m3) = (
            e6.state[ascent::dynamics::spherical::MASS],
            e3.state[ascent::dynamics::spherical::MASS],
        );
        assert!((m6 - m3).abs() < 1e-9, "{name}: {m6} against {m3}");
    }
    // At the separation the stack's centre of mass jumps forward along the axis, from the
    // burnt booster configuration's 2.6 m to the full sustainer's 1.7 m from the nose.
    let before = f6.event("booster_motor_burnout").unwrap();
    let sep = f6.event("booster_separation").unwrap();
    let ts = sep.time_s;
    let a_sep = sep.attitude.unwrap();
    assert!((a_sep.cg_from_nose_m - 1.7).abs() < 1e-12);
    assert!((before.attitude.unwrap().cg_from_nose_m - 2.6).abs() < 1e-12);
    // The same flight stopped 0.1 ns before the separation (it moves 1e-7 m in that time).
    let mut pa = p6.clone();
    pa.stop.at = problem::StopAt::Time;
    pa.stop.max_time_s = ts - 1e-10;
    let fa = flight::fly(&pa).unwrap();
    let ya = fa.final_six_state.unwrap();
    let yb = f6.model.six_initial(&sep.state); // position and velocity of the view
    let shift = rb::vec3(&yb, rb::POS) - rb::vec3(&ya, rb::POS);
    let axis = rb::attitude(&ya) * nalgebra::Vector3::x();
    let (forward, jump) = (shift.dot(&axis), shift.norm());
    assert!(
        (forward - 0.9).abs() < 1e-6 && (jump - 0.9).abs() < 1e-6,
        "the centre of mass moved {jump} m, {forward} m forward"
    );
    // The separation turns the body about its own axis to the reference roll (body y
    // horizontal), keeping its angular velocity in inertial space, then adds the tip-off in the
    // new body axes: the roll rate and the transverse rate's size are kept.
    let rates_before = rb::vec3(&ya, rb::RATES).map(f64::to_degrees);
    let (dy, dz) = (a_sep.pitch_rate_deg_s - 1.5, a_sep.yaw_rate_deg_s + 0.5);
    assert!(
        (dy.hypot(dz) - rates_before.y.hypot(rates_before.z)).abs() < 1e-6,
        "{rates_before:?} {dy} {dz}"
    );
    assert!((a_sep.roll_rate_deg_s - rates_before.x).abs() < 1e-6);
    // Body y horizontal: its geodetic down component, cos(pitch) sin(roll) in the 3-2-1 Euler
    // angles, is zero to the angle between the geodetic and the geocentric verticals (the
    // reference's): under 0.19 deg (3.4e-3).
    let down = a_sep.pitch_deg.to_radians().cos() * a_sep.roll_deg.to_radians().sin();
    assert!(down.abs() < 3.4e-3, "{down}");
    // The spin-up half a second later sets the roll rate.
    let spin = f6.event("sustainer_spin_up").unwrap().attitude.unwrap();
    assert!(
        (spin.spin_rate_rpm - 180.0).abs() < 1e-9,
        "{}",
        spin.spin_rate_rpm
    );
    assert!(f6
        .tracker
        .attitude
        .iter()
        .all(|a| a.total_incidence_deg.is_finite()));
}

#[test]
fn calisto_flies_as_rocketpy_computes_it() {
    // RocketPy's saved standard-atmosphere flight of the same rocket (docs/sources/calisto.md
    // §9.2; a simulation, not a flight: a check of two implementations of the same models, whose
    // known differences are RocketPy's Somigliana gravity, no Coriolis and its ISA's heights).
    // Measured: apogee 3,306.14 m above the pad against 3,305.62 (+0.52 m) at 25.888 s against
    // 25.885; rail exit 25.797 m/s against 25.799; apogee downrange 590.6 m against 587.6; Mach
    // 0.8589 against 0.860 (RocketPy's test asserts 0.85999 within 0.5 %); static margin 2.052
    // calibres at lift-off and 2.154 at rail exit against RocketPy's asserted 2.05 and 2.14,
    // each within 0.1.
    let p = load("calisto.json");
    let f = flight::fly(&p).unwrap();
    assert_eq!(f.status, flight::FlightStatus::Impact, "{:?}", f.message);
    let s = ascent::flight::summary::summarise("calisto", &f, "");
    let apogee_agl = s.apogee_altitude_m.unwrap() - 1400.0;
    // Bounds at about twice the differences measured.
    assert!((apogee_agl - 3305.619).abs() < 1.0, "apogee {apogee_agl}");
    assert!((s.apogee_time_s.unwrap() - 25.885).abs() < 0.006);
    assert!((s.apogee_downrange_m.unwrap() - 587.57).abs() / 587.57 < 0.01);
    assert!((s.max_mach.unwrap() - 0.85999).abs() / 0.85999 < 0.003);
    let six = s.six_dof.unwrap();
    assert!((six.rail_exit_speed_m_s.unwrap() - 25.799).abs() < 0.005);
    assert!((six.initial_static_margin_calibres.unwrap() - 2.05).abs() < 0.005);
    assert!((six.rail_exit_static_margin_calibres.unwrap() - 2.14).abs() < 0.03);
}

#[test]
fn a_rocket_too_heavy_for_its_thrust_waits_on_the_rail() {
    // The rail holds the vehicle until the thrust beats the weight along it: with Calisto's
    // thrust curve (100 N at 0.055 s, 1,500 N at 0.092 s) and 19.2 kg, it moves once the
    // thrust passes m g sin(85 deg) = 187.5 N at 0.0573 s; nothing moves before.
    let p = load("calisto.json");
    let mut early = p.clone();
    early.stop.at = problem::StopAt::Time;
    early.stop.max_time_s = 0.057;
    let f = flight::fly(&early).unwrap();
    let y = f.final_state;
    assert_eq!(
        y[ascent::dynamics::spherical::SPEED],
        0.0,
        "moved before the thrust beat the weight"
    );
    early.stop.max_time_s = 0.06;
    let f = flight::fly(&early).unwrap();
    assert!(f.final_state[ascent::dynamics::spherical::SPEED] > 0.0);
}

/// The short-period body of `short_period_matches_the_linearised_theory` with its aerodynamics
/// replaced.
fn level_body(name: &str, aerodynamics: serde_json::Value, seconds: f64) -> Flight {
    let json = serde_json::json!({
        "name": name, "dynamics": "6dof",
        "initial_state": {"epoch_utc": "2000-01-01T12:00:00Z",
            "planet_fixed": {"altitude_m": 10000.0, "latitude_deg": 0.0, "longitude_deg": 0.0,
                "speed_m_s": 300.0, "flight_path_angle_deg": 0.0, "azimuth_deg": 90.0},
            "attitude": {"yaw_deg": 90.0, "pitch_deg": 2.0, "roll_deg": 0.0, "body_rates_deg_s": [0.0, 0.0, 0.0]}},
        "environment": {"atmosphere": "exponential", "earth_rotation": false, "gravity": "spherical",
            "exponential_atmosphere": {"density_kg_m3": 0.4, "scale_height_m": 1e6}},
        "vehicle": {"reference_area_m2": 0.01, "payload_mass_kg": 10.0, "cd_tables": {}, "stages": [],
            "payload_six_dof": {"mass_properties": {"cg_from_nose_m": 1.0, "ixx_kg_m2": 0.1, "iyy_kg_m2": 1.0},
                "aerodynamics": aerodynamics}},
        "integrator": {"method": "dopri5", "rtol": 1e-10, "output_interval_s": 0.001},
        "stop": {"at": "time", "max_time_s": seconds}
    });
    let f = flight::fly(&from_json(name, &json)).unwrap();
    assert_eq!(f.status, flight::FlightStatus::Completed, "{:?}", f.message);
    f
}

#[test]
fn a_tabulated_normal_force_flies_as_its_slope() {
    // C_N = 10 sin(alpha_t) given as a table every 0.5 deg to 20 deg: the same oscillation as
    // the slope (the table's chord error, 10 (0.0087^2 / 8) sin ~ 1e-5 of C_N, is all that
    // differs).
    let slope = serde_json::json!({"reference_length_m": 0.1, "cn_alpha_per_rad": 10.0,
        "cp_from_nose_m": 1.1, "cm_q_per_rad": -100.0});
    let incidence: Vec<f64> = (0..=40).map(|k| 0.5 * k as f64).collect();
    let cn: Vec<f64> = incidence
        .iter()
        .map(|d: &f64| 10.0 * d.to_radians().sin())
        .collect();
    let table = serde_json::json!({"reference_length_m": 0.1, "cp_from_nose_m": 1.1, "cm_q_per_rad": -100.0,
        "normal_force": {"incidence_deg": incidence, "cn": [cn]}});
    let a = level_body("slope", slope, 2.0);
    let b = level_body("table", table, 2.0);
    let worst = a
        .tracker
        .attitude
        .iter()
        .zip(&b.tracker.attitude)
        .map(|(x, y)| (x.angle_of_attack_deg - y.angle_of_attack_deg).abs())
        .fold(0.0, f64::max);
    println!("table against slope: {worst:e} deg");
    assert!(worst > 0.0 && worst < 1e-4, "{worst:e} deg");
}

#[test]
fn an_aerodynamic_misalignment_trims_the_body_by_its_angle() {
    // Heavily damped, the body settles at the trim incidence where the normal force of its
    // turned aerodynamic axis balances: gravity's share is the same with and without the
    // misalignment, so the trims differ by the misalignment itself (the normal force is linear).
    let aero = |eps: f64| {
        serde_json::json!({"reference_length_m": 0.1, "cn_alpha_per_rad": 10.0, "cp_from_nose_m": 1.1,
            "cm_q_per_rad": -3000.0, "misalignment_deg": eps, "misalignment_azimuth_deg": 90.0})
    };
    let settled = |f: &Flight| f.tracker.attitude.last().unwrap().angle_of_attack_deg;
    let (a0, a1) = (
        settled(&level_body("trim0", aero(0.0), 4.0)),
        settled(&level_body("trim1", aero(1.0), 4.0)),
    );
    println!("trim {a0} deg, with a 1 deg misalignment {a1} deg");
    assert!(((a1 - a0) - 1.0).abs() < 1e-4, "{a0} {a1}");
}

#[test]
fn malformed_six_dof_sections_are_refused_with_their_paths() {
    // An empty normal-force table, one that does not start at 0 deg with C_N 0, a tensor that is
    // not positive definite, a stage without its section: each named by its path.
    let mut json = two_stage();
    let a = &mut json["vehicle"]["stages"][1]["six_dof"];
    a["aerodynamics"] = serde_json::json!({"reference_length_m": 0.25, "cp_from_nose_m": 2.2,
        "normal_force": {"incidence_deg": [], "cn": [[]]}});
    a["mass_properties"]["ixy_kg_m2"] = serde_json::json!(100.0);
    json["vehicle"]["stages"][0]["six_dof"]["aerodynamics"] = serde_json::json!({"reference_length_m": 0.25,
        "cp_from_nose_m": 3.9, "normal_force": {"incidence_deg": [2.0, 10.0], "cn": [[0.1, 1.0]]}});
    let dir = std::env::temp_dir().join(format!("ascent_six_bad_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("p.json");
    std::fs::write(&file, json.to_string()).unwrap();
    let err = problem::load(&file, &[]).expect_err("refused").to_string();
    for path in [
        "vehicle.stages.1.six_dof.aerodynamics.normal_force.incidence_deg",
        "vehicle.stages.1.six_dof.mass_properties.ixy_kg_m2",
        "vehicle.stages.0.six_dof.aerodynamics.normal_force.incidence_deg",
        "vehicle.stages.0.six_dof.aerodynamics.normal_force.cn.0.0",
    ] {
        assert!(err.contains(path), "{path} not named in: {err}");
    }
    let mut json = two_stage();
    json["vehicle"]["stages"][0]
        .as_object_mut()
        .unwrap()
        .remove("six_dof");
    std::fs::write(&file, json.to_string()).unwrap();
    let err = problem::load(&file, &[]).expect_err("refused").to_string();
    assert!(err.contains("vehicle.stages.0.six_dof"), "{err}");
}

#[test]
fn a_six_dof_monte_carlo_reports_the_attitude_figures_and_a_point_mass_one_does_not() {
    use ascent::montecarlo::MonteCarlo;
    let plan = |file: &str| {
        let source = problem::Source::file(Path::new(file));
        let (p, v) = problem::load_from(&source, Path::new(file), &[]).expect("loads");
        MonteCarlo::new(&v, &p, source, Some(4), None)
            .expect("plan")
            .plan
    };
    let six = plan("problems/calisto.json");
    for q in [
        "six_dof.max_total_incidence_deg",
        "six_dof.max_q_alpha_pa_deg",
        "six_dof.rail_exit_static_margin_calibres",
    ] {
        assert!(
            six.outputs.iter().any(|o| o == q),
            "{q} missing: {:?}",
            six.outputs
        );
    }
    let point = plan("problems/aerobee150a.json");
    assert!(
        point.outputs.iter().all(|o| !o.starts_with("six_dof")),
        "{:?}",
        point.outputs
    );
}

/// SS-520-5 in 6-DOF (problems/ss520_5_6dof.json, every 6-DOF figure an estimate,
/// docs/sources/ss520_6dof.md): it reaches a lasting orbit, perigee within 10 km of the flown
/// 187 km and apogee within 20 % of the flown 2,012 km (185.7 x 1,678 km: the 3-DOF gives
/// 177.4 x 1,983 km at the elevation fitted in 3-DOF); the canted fins spin the first stage at
/// burnout within 15 % of their steady helix rate V delta integral c (r + y) / integral
/// c (r + y)^2 (the roll lags an accelerating rocket); and the spun-up upper stack, finless and
/// axisymmetric, keeps its spin in the coast after stage-1 separation (no roll torque).
#[test]
fn ss520_5_in_six_dof_reaches_orbit_spun_by_its_fins() {
    let f = flight::fly(&load("ss520_5_6dof.json")).expect("flies");
    assert!(f.status.is_success(), "{:?}", f.status);
    let s = ascent::flight::summary::summarise("ss520", &f, "");
    let orbit = s.insertion.expect("an insertion").orbit;
    let (per, apo) = (
        orbit.perigee_altitude_m,
        orbit.apogee_altitude_m.expect("bound"),
    );
    assert!(
        (per - 187e3).abs() < 10e3 && (apo - 2012e3).abs() < 0.2 * 2012e3,
        "{per} x {apo}"
    );
    let burnout = f.event("stage1_burnout").expect("burnout");
    let spin = burnout
        .attitude
        .expect("6-DOF")
        .roll_rate_deg_s
        .to_radians();
    let outline = ascent::aero::geometry::Planform::Trapezoidal {
        root_chord_m: 1.0,
        tip_chord_m: 0.45,
        span_m: 0.55,
        sweep_m: 0.55,
    }
    .outline();
    let fin = |k| ascent::aero::geometry::FinShape::roll_integral(&outline, 0.26, k);
    let helix = burnout.state[3] * 0.2f64.to_radians() * fin(1) / fin(2);
    assert!(
        (spin - helix).abs() < 0.15 * helix,
        "{spin} against {helix} rad/s"
    );
    let rate = |t: f64| {
        let i = f
            .tracker
            .samples
            .iter()
            .position(|s| s.time_s >= t)
            .expect("a row");
        f.tracker.attitude[i].spin_rate_rpm
    };
    assert!(
        (rate(85.0) - rate(99.0)).abs() < 1e-9 * rate(85.0),
        "{} {}",
        rate(85.0),
        rate(99.0)
    );
}

/// The target vehicle's deterministic optimum in 6-DOF (problems/leo_cubesat_6dof.json, SQP
/// from the point mass's optimum) converges and verifies, and its payload is the point mass's
/// (problems/leo_cubesat.json optimised here too) within 0.1 %: the finned first stage's own
/// pitch-over moves the launch elevation (1.45 deg lower), and the re-pointed upper stack
/// recovers the payload (4.0999 against 4.0990 kg).
#[test]
fn leo_cubesat_in_six_dof_optimises_to_the_point_mass_payload() {
    let dir = tempfile::tempdir().expect("tmp");
    let optimum = |file: &Path, name: &str| {
        let out = dir.path().join(name);
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_ascent"))
            .args(["optimise", file.to_str().expect("path"), "--out"])
            .arg(&out)
            .output()
            .expect("runs");
        assert_eq!(
            status.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&status.stdout)
        );
        let o: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("optimum.json")).expect("r"))
                .expect("json");
        assert_eq!(o["status"], "converged");
        o["objective"]["value"].as_f64().expect("payload")
    };
    // Like for like: the spin rockets' propellant carried in stage 2's dry mass, as the point
    // mass carries it, instead of burnt at the spin-up.
    let mut v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string("problems/leo_cubesat_6dof.json").expect("reads"),
    )
    .expect("json");
    let stage = &mut v["vehicle"]["stages"][1];
    let rate =
        stage["six_dof"]["spin"]["rate_rpm"].as_f64().expect("rpm") * std::f64::consts::TAU / 60.0;
    let ixx = stage["six_dof"]["mass_properties"]["ixx_kg_m2"]["full"]
        .as_f64()
        .expect("ixx");
    let spin_kg = ixx * rate / (0.26 * 9.80665 * 200.0);
    let dry = stage["dry_mass_kg"].as_f64().expect("dry");
    stage["dry_mass_kg"] = serde_json::json!(dry + spin_kg);
    stage["six_dof"]["spin"]
        .as_object_mut()
        .expect("spin")
        .remove("motors");
    let like = dir.path().join("like.json");
    std::fs::write(&like, serde_json::to_string(&v).expect("s")).expect("w");
    let six = optimum(&like, "six");
    let three = optimum(Path::new("problems/leo_cubesat.json"), "three");
    // 4.0996 against 4.0990 kg.
    assert!(
        ((six - three) / three).abs() < 1e-3,
        "{six} against {three} kg"
    );
    // Booked, the 0.34 kg burnt at 80 s instead of carried through stage 2's burn is worth
    // about 36 g of payload.
    let booked = optimum(Path::new("problems/leo_cubesat_6dof.json"), "booked");
    assert!(
        booked - six > 0.02 && booked - six < 0.05,
        "{booked} against {six}"
    );
}

#[test]
fn a_spun_stages_errors_act_from_its_reference_roll_so_its_flight_is_smooth_in_its_timing() {
    // leo_cubesat_6dof's stage 2 with a 0.15 deg thrust misalignment and tip-off: at 2 Hz each
    // 10 ms later ignition would turn the misalignment 7.2 deg further round in inertial space
    // if the phase ran on (36 deg over the six ignitions, a swing of kilometres in perigee);
    // from the reference roll the perigee moves smoothly with the ignition delay.
    let perigee = |delay: f64| {
        let (p, _) = problem::load(
            std::path::Path::new("problems/leo_cubesat_6dof.json"),
            &[
                ("stop.coast_orbits".to_string(), 0.0),
                (
                    "vehicle.stages.1.six_dof.thrust_misalignment_deg".to_string(),
                    0.15,
                ),
                (
                    "vehicle.stages.0.six_dof.tip_off.pitch_deg_s".to_string(),
                    0.5,
                ),
                (
                    "vehicle.stages.1.six_dof.tip_off.yaw_deg_s".to_string(),
                    0.5,
                ),
                (
                    "vehicle.stages.1.engines.0.ignition.delay_s".to_string(),
                    delay,
                ),
            ],
        )
        .expect("loads");
        let f = flight::fly(&p).expect("flies");
        let s = flight::summary::summarise("", &f, "");
        s.insertion.expect("an insertion").orbit.perigee_altitude_m
    };
    let delays: Vec<f64> = (0..6).map(|k| 180.55 + 0.01 * k as f64).collect();
    let p: Vec<f64> = delays.iter().map(|&d| perigee(d)).collect();
    // The least-squares line through them, and the largest departure from it.
    let n = p.len() as f64;
    let (mx, my) = (delays.iter().sum::<f64>() / n, p.iter().sum::<f64>() / n);
    let sxy: f64 = delays
        .iter()
        .zip(&p)
        .map(|(x, y)| (x - mx) * (y - my))
        .sum();
    let sxx: f64 = delays.iter().map(|x| (x - mx).powi(2)).sum();
    let slope = sxy / sxx;
    let worst = delays
        .iter()
        .zip(&p)
        .map(|(x, y)| (y - my - slope * (x - mx)).abs())
        .fold(0.0, f64::max);
    assert!((p[5] - p[0]).abs() < 1_000.0, "{p:?}");
    // 40 m per 10 ms, 0.16 m off the line at rtol 1e-9.
    assert!(worst < 1.0, "{worst} m off the line: {p:?}");
}

#[test]
fn spin_rockets_carry_their_propellant_from_lift_off_and_burn_it_at_the_spin_up() {
    // The sustainer's full roll inertia spun from rest to 180 rpm by rockets at 0.1 m and Isp
    // 200 s: m = Ixx w / (r g0 Isp), from the closed form of the angular impulse.
    let mut j = two_stage();
    j["vehicle"]["stages"][1]["six_dof"]["spin"]["motors"] =
        serde_json::json!({"radius_m": 0.1, "isp_s": 200.0});
    let ixx = j["vehicle"]["stages"][1]["six_dof"]["mass_properties"]["ixx_kg_m2"]["full"]
        .as_f64()
        .expect("a full Ixx");
    let expected = ixx * 180.0 * std::f64::consts::TAU / 60.0 / (0.1 * 9.80665 * 200.0);
    let with = flight::fly(&from_json("spun", &j)).expect("flies");
    let without = flight::fly(&from_json("two_stage", &two_stage())).expect("flies");
    let m = |f: &Flight, name: &str| {
        f.event(name).expect(name).state[ascent::dynamics::spherical::MASS]
    };
    // Carried from lift-off...
    assert!((m(&with, "liftoff") - m(&without, "liftoff") - expected).abs() < 1e-12);
    assert!(
        (m(&with, "booster_separation") - m(&without, "booster_separation") - expected).abs()
            < 1e-9
    );
    // ... and gone at the spin-up (the event is recorded after it).
    assert!((m(&with, "sustainer_spin_up") - m(&without, "sustainer_spin_up")).abs() < 1e-9);
    assert!(expected > 0.01, "{expected}");
}

#[test]
fn a_spinning_body_flies_the_same_in_despun_axes_in_a_fifth_of_the_steps() {
    // leo_cubesat_6dof's optimum with a stage-2 misalignment and a tip-off (coning, nutation),
    // to insertion at rtol 1e-10: the body's axes against axes turning with the spin (an exact
    // change of variables), 9 mm apart in perigee; 3,334 steps against 16,286.
    let fly = |despin: bool| {
        let (mut p, _) = problem::load(
            Path::new("problems/leo_cubesat_6dof.json"),
            &[
                ("stop.coast_orbits".to_string(), 0.0),
                ("integrator.rtol".to_string(), 1e-10),
                (
                    "vehicle.stages.1.six_dof.thrust_misalignment_deg".to_string(),
                    0.1,
                ),
                (
                    "vehicle.stages.0.six_dof.tip_off.pitch_deg_s".to_string(),
                    0.5,
                ),
            ],
        )
        .expect("loads");
        p.integrator.despin = despin;
        let f = flight::fly(&p).expect("flies");
        let s = flight::summary::summarise("", &f, "");
        let o = s.insertion.expect("an insertion").orbit;
        (
            o.perigee_altitude_m,
            o.apogee_altitude_m.expect("an apogee"),
            s.steps,
        )
    };
    let (body, despun) = (fly(false), fly(true));
    assert!((body.0 - despun.0).abs() < 0.05, "{body:?} {despun:?}");
    assert!((body.1 - despun.1).abs() < 0.05, "{body:?} {despun:?}");
    assert!(3 * despun.2 < body.2, "{body:?} {despun:?}");
}
