//! Hardening: arbitrary numbers in a valid problem never panic and every flight ends with a
//! status; Ctrl-C stops an optimisation cleanly with the best point so far.

use ascent::flight::{self, FlyOptions};
use ascent::problem;
use proptest::prelude::*;
use serde_json::Value;

mod common;
use common::*;

/// Dotted paths of every number in a JSON value.
fn numbers(v: &Value, prefix: String, out: &mut Vec<String>) {
    match v {
        Value::Number(_) => out.push(prefix),
        Value::Object(m) => {
            for (k, x) in m {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                numbers(x, p, out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                numbers(x, format!("{prefix}.{i}"), out);
            }
        }
        _ => {}
    }
}

fn base(file: &str) -> (Value, Vec<String>) {
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(file).expect("file")).expect("json");
    let mut paths = Vec::new();
    numbers(&v, String::new(), &mut paths);
    (v, paths)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]
    /// Replace up to three numbers of a real problem by anything finite: it is refused with issues,
    /// or it flies to a status, never a panic, within its step budget.
    #[test]
    fn arbitrary_numbers_never_panic(
        file in prop::sample::select(vec!["problems/aerobee150a.json", "problems/leo_cubesat.json", "problems/orbit_leo.json"]),
        picks in prop::collection::vec((any::<prop::sample::Index>(), prop_oneof![
            -1e12..1e12f64, -10.0..10.0f64, Just(0.0), Just(-1.0), Just(1e300), Just(-1e300), Just(1e-300)
        ]), 1..4),
    ) {
        let (mut v, paths) = base(file);
        for (i, x) in &picks {
            let p = i.get(&paths);
            problem::paths::set_number(&mut v, p, *x).expect("path exists");
        }
        if let Ok(mut p) = problem::from_value(&v, "fuzz") {
            p.integrator.max_steps = p.integrator.max_steps.min(20_000);
            let f = flight::fly_with(&p, &FlyOptions { record: false, ..Default::default() });
            if let Ok(f) = f {
                prop_assert!(f.final_time_s.is_finite());
                prop_assert!(f.stats.steps as usize <= p.integrator.max_steps + 1);
            }
        }
    }
}

#[test]
fn ctrl_c_stops_an_optimisation_with_its_best_point() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("int");
    // A swarm of 2,000 generations (32,000 flights, tens of seconds): the interrupt lands in it.
    let child = spawn_started(
        &[
            "optimise",
            "problems/leo_cubesat.json",
            "--out",
            out.to_str().expect("p"),
            "--threads",
            "1",
            "--set",
            "optimise.swarm.iterations=2000",
            "--max-evaluations",
            "100000",
        ],
        "Ctrl-C stops",
    );
    let status = interrupt(child);
    assert_eq!(status.code(), Some(130), "exit status {status:?}");
    let opt: Value =
        serde_json::from_slice(&std::fs::read(out.join("optimum.json")).expect("written"))
            .expect("json");
    assert_eq!(opt["status"], "interrupted");
    assert!(opt["design"]["vehicle.payload_mass_kg"].as_f64().is_some());
    for f in ["summary.json", "history.csv", "problem_optimised.json"] {
        assert!(out.join(f).exists(), "{f}");
    }
}

#[test]
fn ctrl_c_during_the_sqp_prints_the_best_point_s_values_not_nan() {
    // Interrupted inside the SQP (its flights stopped half-way), the best point is flown to the
    // end for its record: before, the objective and every constraint printed "NaN ... VIOLATED".
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("sqp");
    let (status, console) = interrupted_run(
        &[
            "optimise",
            "problems/leo_cubesat_robust.json",
            "--out",
            out.to_str().expect("p"),
            "--method",
            "sqp",
        ],
        // 40 of the budget's 4,000 flights: inside the most probable design phase.
        40,
    );
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert!(console.contains("interrupted"), "{console}");
    assert!(!console.contains("NaN"), "{console}");
    let opt = read_json(&out.join("optimum.json"));
    assert_eq!(opt["status"], "interrupted");
    assert!(
        opt["objective"]["value"].as_f64().is_some(),
        "{}",
        opt["objective"]
    );
    for c in opt["constraints"].as_array().expect("constraints") {
        assert!(c["value"].as_f64().is_some(), "{c}");
    }
    assert!(!opt["reason"].as_str().unwrap().contains("held fixed"));
}

#[test]
fn a_killed_run_leaves_the_previous_results_intact() {
    // A first complete run, then a second one killed at once: the first run's files stay whole.
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("keep");
    ascent_expecting(
        &[
            "simulate",
            "problems/aerobee150a.json",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let before = std::fs::read(out.join("summary.json")).expect("summary");
    let mut child = spawn_started(
        &[
            "optimise",
            "problems/leo_cubesat.json",
            "--out",
            out.to_str().expect("p"),
        ],
        "Ctrl-C stops",
    );
    child.kill().expect("killed");
    let _ = child.wait();
    assert_eq!(
        std::fs::read(out.join("summary.json")).expect("summary"),
        before
    );
    assert_no_temp_files(&out);
}

#[test]
fn ctrl_c_stops_a_pareto_sweep_and_keeps_what_it_has() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("p");
    // Ctrl-C once three points are done, so that there is something to keep.
    let child = spawn_progressed(
        &[
            "pareto",
            "problems/leo_cubesat.json",
            "--sweep",
            "launch.elevation_deg=70:88:30",
            "--out",
            out.to_str().expect("p"),
        ],
        3,
    );
    let status = interrupt(child);
    assert_eq!(status.code(), Some(130), "{status:?}");
    let text = std::fs::read_to_string(out.join("pareto.csv")).expect("pareto.csv written");
    let rows = text.lines().count() - 1;
    assert!((1..30).contains(&rows), "{rows} rows");
    // Each row is a point the sweep reached: a finished status, and at most one a thread (the
    // points under way at the Ctrl-C) `interrupted`.
    let header: Vec<&str> = text.lines().next().expect("header").split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "status")
        .expect("a status column");
    let statuses: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).expect("a status"))
        .collect();
    assert!(statuses.iter().all(|s| !s.is_empty()), "{statuses:?}");
    let cut = statuses.iter().filter(|s| **s == "interrupted").count();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert!(cut <= threads, "{statuses:?}");
    assert!(out.join("pareto.png").exists());
}

/// The files of directory `dir` (not the stray temporary files a killed writer leaves), by name.
/// Written atomically with the rest of their set (src/report/mod.rs), each is whole.
fn files_of(dir: &std::path::Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .expect("dir")
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.ends_with(".tmp"))
        // A file of the earlier set that the new one does not write is removed as it lands.
        .filter_map(|n| std::fs::read(dir.join(&n)).ok().map(|bytes| (n, bytes)))
        .collect()
}

#[test]
fn a_run_killed_while_it_writes_leaves_every_file_whole() {
    // The Aerobee's results, then the reference orbit's written over them and killed as soon
    // as its first file lands: every file is then byte for byte the Aerobee's or the orbit's
    // (from a complete run elsewhere), never a torn one; some kill must land mid-set.
    let dir = tempfile::tempdir().expect("tmp");
    let path = |name: &str| dir.path().join(name);
    let run = |problem: &str, out: &std::path::Path| {
        ascent_expecting(&["simulate", problem, "--out", out.to_str().expect("p")], 0);
    };
    run("problems/aerobee150a.json", &path("aerobee"));
    run("problems/orbit_leo.json", &path("orbit"));
    let (aerobee, orbit) = (files_of(&path("aerobee")), files_of(&path("orbit")));
    let mut mixed = 0;
    for attempt in 0..5 {
        let out = path(&format!("killed{attempt}"));
        run("problems/aerobee150a.json", &out);
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_ascent"))
            .args(["simulate", "problems/orbit_leo.json", "--out"])
            .arg(&out)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("starts");
        // Wait on the directory for the first file that is no longer the Aerobee's.
        let changed = |files: &std::collections::BTreeMap<String, Vec<u8>>| {
            files.iter().any(|(n, b)| aerobee.get(n) != Some(b))
        };
        let started = std::time::Instant::now();
        while !changed(&files_of(&out)) && started.elapsed().as_secs() < 60 {
            if child.try_wait().expect("wait").is_some() {
                break;
            }
        }
        child.kill().ok();
        let _ = child.wait();
        let after = files_of(&out);
        for (name, bytes) in &after {
            assert!(
                aerobee.get(name) == Some(bytes) || orbit.get(name) == Some(bytes),
                "{name} is neither the Aerobee's nor the orbit's ({} bytes)",
                bytes.len()
            );
        }
        let new = after
            .iter()
            .filter(|(n, b)| orbit.get(*n) == Some(*b))
            .count();
        let old = after
            .iter()
            .filter(|(n, b)| aerobee.get(*n) == Some(*b) && orbit.get(*n) != Some(*b))
            .count();
        if new > 0 && old > 0 {
            mixed += 1;
        }
    }
    eprintln!("{mixed} of 5 kills landed between two files");
    assert!(mixed > 0, "no kill landed between two files");
}
