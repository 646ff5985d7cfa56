//! The Monte Carlo: reproducible, thread-count independent, its spread what the derivative
//! says, its ellipses holding their shares, its inputs checked; and the spent stages' landings.

mod common;
use ascent::batch::Shard;
use ascent::montecarlo::{draw, statistics, MonteCarlo};
use ascent::problem::{self, Source};
use common::*;
use std::path::Path;

fn setup(file: &str, samples: usize) -> (MonteCarlo, problem::Problem, serde_json::Value) {
    let source = Source::file(Path::new(file));
    let (typed, value) = problem::load_from(&source, Path::new(file), &[]).expect("loads");
    let mc = MonteCarlo::new(&value, &typed, source, Some(samples), None).expect("mc");
    (mc, typed, value)
}

#[test]
fn zero_dispersions_reproduce_the_nominal_flight_in_every_sample() {
    let (mut mc, typed, _) = setup("problems/aerobee150a.json", 40);
    for d in &mut mc.plan.dispersions {
        if let Some(n) = &mut d.normal {
            n.sigma = 0.0;
        }
        if let Some(u) = &mut d.uniform_offset {
            u.high = u.low;
        }
    }
    let mut p = typed.clone();
    p.integrator.rtol = mc.plan.rtol.unwrap_or(p.integrator.rtol);
    let f = ascent::flight::fly(&p).expect("flies");
    let s = ascent::flight::summary::summarise(&p.name, &f, "");
    let apogee = s.apogee_altitude_m.expect("apogee");
    let k = mc
        .plan
        .outputs
        .iter()
        .position(|o| o == "apogee_altitude_m")
        .expect("k");
    let samples = mc.run(Shard::WHOLE, None, None);
    assert_eq!(samples.len(), 40);
    for x in &samples {
        assert_eq!(x.inputs, mc.plan.nominal);
        assert_eq!(x.outputs[k], apogee, "sample {}", x.index);
    }
}

#[test]
fn one_small_normal_dispersion_spreads_the_output_by_the_derivative_times_sigma() {
    let (mut mc, typed, _) = setup("problems/aerobee150a.json", 1500);
    mc.plan
        .dispersions
        .retain(|d| d.path == "launch.elevation_deg");
    mc.plan.nominal.truncate(1);
    mc.plan.nominal[0] = typed.launch.as_ref().expect("launch").elevation_deg;
    let sigma = 0.05;
    mc.plan.dispersions[0].normal = Some(problem::dispersion::Normal {
        sigma,
        truncate_sigmas: None,
    });
    // The derivative by central differences of two flights at +-sigma.
    let apogee_at = |e: f64| {
        let mut p = typed.clone();
        p.launch.as_mut().expect("launch").elevation_deg = e;
        p.integrator.rtol = mc.plan.rtol.unwrap_or(p.integrator.rtol);
        let f = ascent::flight::fly(&p).expect("flies");
        f.event("apogee").expect("apogee").altitude_m
    };
    let e0 = mc.plan.nominal[0];
    let slope = (apogee_at(e0 + sigma) - apogee_at(e0 - sigma)) / (2.0 * sigma);
    let k = mc
        .plan
        .outputs
        .iter()
        .position(|o| o == "apogee_altitude_m")
        .expect("k");
    let v: Vec<f64> = mc
        .run(Shard::WHOLE, None, None)
        .iter()
        .map(|s| s.outputs[k])
        .collect();
    let m = statistics::moments(&v).expect("moments");
    // The sample standard deviation of 1,500 has a relative standard error of 1/sqrt(2n) = 1.8 %.
    let expected = slope.abs() * sigma;
    let ratio = m.standard_deviation / expected;
    assert!(
        (ratio - 1.0).abs() < 0.08,
        "{} against {expected}",
        m.standard_deviation
    );
}

#[test]
fn the_ellipses_hold_their_shares_of_a_large_normal_sample() {
    // A correlated bivariate normal of 20,000 points, 2 and 1 km with correlation 0.6, about
    // a point off Wallops; each ellipse holds its share within 4 binomial standard errors.
    let n = 20_000;
    let (lat0, lon0) = (37.7, -72.2);
    let pts: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let mut r = draw::stream(5, i, "footprint");
            let (z1, z2) = (draw::standard_normal(&mut r), draw::standard_normal(&mut r));
            let east = 2000.0 * z1;
            let north = 1000.0 * (0.6 * z1 + 0.8 * z2);
            statistics::from_east_north(east, north, lat0, lon0)
        })
        .collect();
    let f = statistics::footprint("test", &pts).expect("footprint");
    assert!((f.sigma_east_m - 2000.0).abs() < 40.0 && (f.sigma_north_m - 1000.0).abs() < 20.0);
    assert!((f.correlation - 0.6).abs() < 0.02, "{}", f.correlation);
    for e in &f.ellipses {
        let se = (e.share * (1.0 - e.share) / n as f64).sqrt();
        assert!((e.contains - e.share).abs() < 4.0 * se, "{e:?}");
    }
    assert!((f.ellipses[0].k - 1.177_410).abs() < 1e-5);
    assert!((f.ellipses[1].k - 2.145_966).abs() < 1e-5);
    assert!((f.ellipses[2].k - 3.034_854).abs() < 1e-5);
}

#[test]
fn the_same_seed_gives_the_same_bytes_on_one_thread_and_two() {
    let dir = tempfile::tempdir().expect("tmp");
    let run = |threads: &str| {
        let out = dir.path().join(format!("t{threads}"));
        ascent_expecting(
            &[
                "montecarlo",
                "problems/aerobee150a.json",
                "--samples",
                "200",
                "--threads",
                threads,
                "--out",
                out.to_str().expect("p"),
            ],
            0,
        );
        out
    };
    let (a, b) = (run("1"), run("2"));
    for f in [
        "samples.csv",
        "statistics.json",
        "footprint.kml",
        "report.html",
        "impacts.svg",
    ] {
        assert_eq!(
            std::fs::read(a.join(f)).expect("a"),
            std::fs::read(b.join(f)).expect("b"),
            "{f}"
        );
    }
    // And a shard's samples are the whole run's rows.
    let (mc, _, _) = setup("problems/aerobee150a.json", 200);
    let shard = mc.run(Shard { index: 1, count: 3 }, None, None);
    let whole = mc.run(Shard::WHOLE, None, None);
    for s in &shard {
        assert_eq!(*s, whole[s.index]);
    }
}

#[test]
fn bad_dispersions_are_refused_with_exit_2_and_nothing_written() {
    let dir = tempfile::tempdir().expect("tmp");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string("problems/aerobee150a.json").expect("r"))
            .expect("json");
    for (entry, expect) in [
        (
            serde_json::json!({"path": "launch.elevaton_deg", "normal": {"sigma": 0.1}}),
            "dispersions.0.path",
        ),
        (
            serde_json::json!({"path": "launch.elevation_deg", "normal": {"sigma": -0.1}}),
            "dispersions.0.normal.sigma",
        ),
        (
            serde_json::json!({"path": "launch.elevation_deg", "uniform_offset": {"low": 1, "high": -1}}),
            "dispersions.0.uniform_offset",
        ),
        (
            serde_json::json!({"path": "launch.elevation_deg", "uniform_offset": {"low": 0, "high": 20}}),
            "launch.elevation_deg",
        ),
    ] {
        v["dispersions"] = serde_json::json!([entry]);
        let f = dir.path().join("bad.json");
        std::fs::write(&f, serde_json::to_string(&v).expect("s")).expect("w");
        let out = dir.path().join("o");
        for command in ["montecarlo", "simulate"] {
            let o = ascent_expecting(
                &[
                    command,
                    f.to_str().expect("p"),
                    "--out",
                    out.to_str().expect("p"),
                ],
                2,
            );
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(err.contains(expect), "{command} {expect}: {err}");
            assert!(!out.exists());
        }
    }
}

#[test]
fn ctrl_c_keeps_the_finished_samples_and_their_statistics() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("mc");
    let (status, console) = interrupted_run(
        &[
            "montecarlo",
            "problems/aerobee150a.json",
            "--samples",
            "2000000",
            "--out",
            out.to_str().expect("p"),
        ],
        // 1 % of the flights done.
        20_000,
    );
    assert_eq!(status.code(), Some(130), "{status:?}");
    let rows = std::fs::read_to_string(out.join("samples.csv"))
        .expect("samples")
        .lines()
        .count()
        - 1;
    let s = read_json(&out.join("statistics.json"));
    assert_eq!(s["samples_flown"].as_u64(), Some(rows as u64));
    assert_eq!(s["interrupted"], true);
    assert!(rows > 0 && rows < 2_000_000, "{rows}");
    // The console and the report say so.
    assert!(console.contains("interrupted by Ctrl-C"), "{console}");
    let report = std::fs::read_to_string(out.join("report.html")).expect("report");
    assert!(report.contains("INTERRUPTED BY CTRL-C"));
    assert_no_temp_files(&out);
}

#[test]
fn spent_stages_are_flown_to_the_ground_and_listed() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    ascent_expecting(
        &[
            "simulate",
            "problems/leo_cubesat.json",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let s = read_json(&out.join("summary.json"));
    let landings = s["landings"].as_array().expect("landings");
    let names: Vec<&str> = landings
        .iter()
        .map(|l| l["name"].as_str().expect("n"))
        .collect();
    assert_eq!(
        names,
        [
            "nose_fairing",
            "stage1",
            "rhumb_line_section",
            "stage2",
            "stage3"
        ]
    );
    for l in landings.iter().take(4) {
        assert_eq!(l["status"], "impact");
        assert!(l["time_s"].as_f64() > l["release_time_s"].as_f64());
    }
    // The first stage (530 kg, separating at 80 s) falls short of the orbit's path, far
    // downrange of the pad; the events list its impact.
    let stage1 = &landings[1];
    let dr = stage1["downrange_m"].as_f64().expect("dr");
    assert!((100e3..800e3).contains(&dr), "{dr}");
    let events = std::fs::read_to_string(out.join("events.csv")).expect("events");
    assert!(events.contains("stage1_impact"));
    let kml = std::fs::read_to_string(out.join("ground_track.kml")).expect("kml");
    assert!(kml.contains("stage1 lands"));
}

#[test]
fn an_orbital_monte_carlo_draws_the_probability_of_its_requirements() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("mc");
    ascent_expecting(
        &[
            "montecarlo",
            "problems/leo_cubesat.json",
            "--samples",
            "60",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let svg = std::fs::read_to_string(out.join("requirements.svg")).expect("requirements figure");
    let s = read_json(&out.join("statistics.json"));
    let p = 100.0 * s["meets_requirements"]["estimate"].as_f64().expect("p");
    assert!(svg.contains(&format!("all requirements: {p:.1} %")), "{p}");
    assert!(svg.contains("meet it"));
    assert!(out.join("requirements.png").exists());
}
