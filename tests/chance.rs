//! Chance-constrained optimisation: a percentile over common random numbers, checked against an
//! independent Monte Carlo of the same samples, and verified by one of other samples.

mod common;
use common::*;
use std::path::Path;

/// The Aerobee at the highest launch elevation whose 10th-percentile impact range (over 60
/// dispersed flights) is at least 250 km, verified by 500 other flights whose share meeting it
/// must be at least 75 % at the lower end of its 95 % Wilson interval.
fn problem(dir: &std::path::Path) -> std::path::PathBuf {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string("problems/aerobee150a.json").expect("r"))
            .expect("json");
    v["montecarlo"] = serde_json::json!({
        "seed": 3,
        "rtol": 1e-7,
        "requirements": [{"quantity": "impact_downrange_m", "op": ">=", "value": 250000.0}]
    });
    v["optimise"] = serde_json::json!({
        "method": "sqp",
        "variables": [{"path": "launch.elevation_deg", "lower": 75.0, "upper": 89.0, "initial": 80.0}],
        "objective": {"maximise": "launch.elevation_deg"},
        "constraints": [{"quantity": "impact_downrange_m", "op": ">=", "value": 250000.0,
                         "percentile": 10.0, "samples": 60}],
        "chance": {"probability": 0.75, "samples": 500, "seed": 77}
    });
    let f = dir.join("chance.json");
    std::fs::write(&f, serde_json::to_string_pretty(&v).expect("s")).expect("w");
    f
}

/// `ascent optimise FILE [SETS] --out OUT`, expecting exit code `code`; its optimum.json.
fn optimise(file: &Path, sets: &[&str], out: &Path, code: i32) -> serde_json::Value {
    let mut args = vec!["optimise", file.to_str().expect("p")];
    args.extend_from_slice(sets);
    args.extend(["--out", out.to_str().expect("p")]);
    ascent_expecting(&args, code);
    read_json(&out.join("optimum.json"))
}

#[test]
fn a_percentile_constraint_holds_at_the_optimum_as_an_independent_monte_carlo_measures_it() {
    let dir = tempfile::tempdir().expect("tmp");
    let file = problem(dir.path());
    let out = dir.path().join("o");
    let o = optimise(&file, &[], &out, 0);
    assert_eq!(o["status"], "converged", "{}", o["reason"]);
    let c = &o["constraints"][0];
    let value = c["value"].as_f64().expect("value");
    // Active: the elevation is pushed up until the 10th percentile reaches 250 km.
    assert!((value - 250_000.0).abs() < 1.0, "{value}");
    // The same 60 samples flown by `montecarlo` (its own code path, at the same `montecarlo.rtol`
    // as the design's samples) at the optimum give the same Harrell-Davis 10th percentile.
    let mc = dir.path().join("mc");
    ascent_expecting(
        &[
            "montecarlo",
            out.join("problem_optimised.json").to_str().expect("p"),
            "--samples",
            "60",
            "--out",
            mc.to_str().expect("p"),
        ],
        0,
    );
    let (header, rows) = {
        let text = std::fs::read_to_string(mc.join("samples.csv")).expect("csv");
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let h: Vec<String> = r.headers().expect("h").iter().map(String::from).collect();
        let rows: Vec<Vec<String>> = r
            .records()
            .map(|x| x.expect("row").iter().map(String::from).collect())
            .collect();
        (h, rows)
    };
    let k = header
        .iter()
        .position(|h| h == "impact_downrange_m")
        .expect("column");
    let mut q: Vec<f64> = rows.iter().map(|r| r[k].parse().expect("num")).collect();
    q.sort_by(f64::total_cmp);
    let hd = ascent::montecarlo::statistics::harrell_davis(&q, 10.0);
    assert!((hd - value).abs() < 1e-6 * value, "{hd} against {value}");
    // The verification: 500 other flights, and the share meeting the requirement reported.
    let ch = &o["chance"];
    assert_eq!(ch["samples"], 500);
    let p = ch["probability"].as_f64().expect("p");
    assert!(ch["wilson_low_95"].as_f64() < Some(p) && ch["wilson_high_95"].as_f64() > Some(p));
    // Passed on the lower confidence bound, not the point estimate.
    let low = ch["wilson_low_95"].as_f64().expect("low");
    assert_eq!(ch["passed"], low >= 0.75);
    assert_eq!(o["chance"]["passed"], true);
}

#[test]
fn a_verification_that_falls_short_makes_the_optimum_unverified() {
    let dir = tempfile::tempdir().expect("tmp");
    let file = problem(dir.path());
    let out = dir.path().join("o");
    let o = optimise(
        &file,
        &["--set", "optimise.chance.probability=0.995"],
        &out,
        1,
    );
    assert_eq!(o["status"], "unverified");
    assert_eq!(o["chance"]["passed"], false);
    assert!(o["reason"]
        .as_str()
        .expect("r")
        .contains("independent Monte Carlo"));
}

#[test]
fn chance_constraints_without_dispersions_or_with_equality_are_refused() {
    let dir = tempfile::tempdir().expect("tmp");
    let file = problem(dir.path());
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).expect("r")).expect("json");
    v["optimise"]["constraints"][0]["op"] = serde_json::json!("=");
    v["optimise"]["constraints"][0]["percentile"] = serde_json::json!(120.0);
    std::fs::write(&file, serde_json::to_string(&v).expect("s")).expect("w");
    let o = ascent_expecting(&["simulate", file.to_str().expect("p")], 2);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("optimise.constraints.0.percentile")
            && err.contains("optimise.constraints.0.op"),
        "{err}"
    );
}

#[test]
fn a_joint_probability_of_one_requirement_is_its_percentile() {
    // With a single requirement, "at least 90 % of the flights meet it" is the 10th percentile
    // of its scaled margin at least 0, and the Harrell-Davis estimate is equivariant: the same
    // optimum as the percentile constraint, to the optimiser's tolerance.
    let dir = tempfile::tempdir().expect("tmp");
    let file = problem(dir.path());
    let mut v = read_json(&file);
    v["optimise"]["constraints"] = serde_json::json!([
        {"quantity": "montecarlo.requirements_met", "op": ">=", "value": 0.9, "samples": 60}
    ]);
    // The equivalence holds without the back-off (which the default adds to the joint form).
    v["optimise"]["chance"]["back_off"] = serde_json::json!(false);
    let joint = dir.path().join("joint.json");
    std::fs::write(&joint, serde_json::to_string_pretty(&v).expect("s")).expect("w");
    let a = optimise(&file, &[], &dir.path().join("percentile"), 0);
    let b = optimise(&joint, &[], &dir.path().join("joint"), 0);
    assert_eq!(b["status"], "converged", "{}", b["reason"]);
    let e = |o: &serde_json::Value| o["objective"]["value"].as_f64().expect("e");
    assert!((e(&a) - e(&b)).abs() < 1e-4, "{} vs {}", e(&a), e(&b));
    // Its reported value is the share of the 60 samples that meet the requirement.
    let share = b["constraints"][0]["value"].as_f64().expect("share");
    assert!((0.85..=0.95).contains(&share), "{share}");
    assert!((share * 60.0 - (share * 60.0).round()).abs() < 1e-9);
}

/// The joint probability is backed off by the sampling errors by default: at 60 design samples
/// and 500 verification flights a 90 % requirement becomes 0.9 + 1.96 (sqrt(0.09 / 60) +
/// sqrt(0.09 / 500)) = 1.0018, capped at 1 - 1/120, so the design's samples must all but all
/// meet it; the optimum is more conservative (lower elevation here) than without, and its
/// verification's lower bound clears the target.
#[test]
fn the_joint_probability_is_backed_off_by_the_sampling_errors() {
    let p = ascent::optimise::design::back_off(0.9, 200, 2000);
    let exact = 0.9 + 1.96 * ((0.09f64 / 200.0).sqrt() + (0.09f64 / 2000.0).sqrt());
    assert!((p - exact).abs() < 1e-15, "{p}");
    assert!((ascent::optimise::design::back_off(0.9, 60, 500) - (1.0 - 0.5 / 60.0)).abs() < 1e-15);
    let dir = tempfile::tempdir().expect("tmp");
    let file = problem(dir.path());
    let mut v = read_json(&file);
    v["optimise"]["constraints"] = serde_json::json!([
        {"quantity": "montecarlo.requirements_met", "op": ">=", "value": 0.9, "samples": 60}
    ]);
    let backed = dir.path().join("backed.json");
    std::fs::write(&backed, serde_json::to_string_pretty(&v).expect("s")).expect("w");
    v["optimise"]["chance"]["back_off"] = serde_json::json!(false);
    let plain = dir.path().join("plain.json");
    std::fs::write(&plain, serde_json::to_string_pretty(&v).expect("s")).expect("w");
    let a = optimise(&backed, &[], &dir.path().join("a"), 0);
    let b = optimise(&plain, &[], &dir.path().join("b"), 0);
    let e = |o: &serde_json::Value| o["objective"]["value"].as_f64().expect("e");
    assert!(e(&a) < e(&b) - 0.05, "{} against {}", e(&a), e(&b));
    assert!(a["chance"]["wilson_low_95"].as_f64().expect("low") >= 0.75);
}

/// The probability curve: `pareto` over a joint probability's required value, each point a
/// chance-constrained optimum whose independent verification (its target the swept value)
/// clears it at the lower 95 % bound; the objective falls as the probability rises; the
/// customer's plot is written.
#[test]
fn a_sweep_over_the_required_probability_verifies_every_point() {
    let dir = tempfile::tempdir().expect("tmp");
    let file = problem(dir.path());
    let mut v = read_json(&file);
    v["optimise"]["constraints"] = serde_json::json!([
        {"quantity": "montecarlo.requirements_met", "op": ">=", "value": 0.8, "samples": 60}
    ]);
    v["optimise"]["chance"] = serde_json::json!({"probability": 0.8, "samples": 300, "seed": 77});
    let joint = dir.path().join("joint.json");
    std::fs::write(&joint, serde_json::to_string_pretty(&v).expect("s")).expect("w");
    let out = dir.path().join("sweep");
    ascent_expecting(
        &[
            "pareto",
            joint.to_str().expect("p"),
            "--sweep",
            "optimise.constraints.0.value=0.6:0.9:2",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let mut r = csv::Reader::from_path(out.join("pareto.csv")).expect("csv");
    let h = r.headers().expect("h").clone();
    let col = |name: &str| h.iter().position(|x| x == name).expect(name);
    let (swept, objective, low, verified) = (
        col("optimise.constraints.0.value"),
        1,
        col("verification_wilson_low_95"),
        col("verified"),
    );
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.expect("row")).collect();
    assert_eq!(rows.len(), 2);
    let num = |row: &csv::StringRecord, i: usize| row[i].parse::<f64>().expect("number");
    for row in &rows {
        assert_eq!(&row[verified], "true");
        assert!(num(row, low) >= num(row, swept), "{row:?}");
    }
    assert!(num(&rows[0], objective) > num(&rows[1], objective));
    assert!(out.join("payload_probability.png").exists());
}

/// A target no design can meet: the Aerobee's impact range inside a 30 km window 90 % of the
/// time, over a spread of about 110 km. The run first maximises the share itself (the most
/// probable design phase) and ends `infeasible` there, in a few iterations, with the share it
/// reached; that share is the best a brute-force scan of the elevation finds on the same 60
/// samples (flown by `montecarlo`, its own code path), to within what the smoothing gives away.
#[test]
fn an_unreachable_probability_ends_infeasible_at_the_most_probable_design() {
    let dir = tempfile::tempdir().expect("tmp");
    let file = problem(dir.path());
    let mut v = read_json(&file);
    v["montecarlo"]["requirements"] = serde_json::json!([
        {"quantity": "impact_downrange_m", "op": ">=", "value": 300000.0},
        {"quantity": "impact_downrange_m", "op": "<=", "value": 330000.0}
    ]);
    v["optimise"]["constraints"] = serde_json::json!([
        {"quantity": "montecarlo.requirements_met", "op": ">=", "value": 0.9, "samples": 60}
    ]);
    let window = dir.path().join("window.json");
    std::fs::write(&window, serde_json::to_string_pretty(&v).expect("s")).expect("w");
    let o = optimise(&window, &[], &dir.path().join("o"), 1);
    assert_eq!(o["status"], "infeasible", "{}", o["reason"]);
    let p = &o["most_probable"];
    assert_eq!(p["reached"], false);
    assert!(p["iterations"].as_u64() < Some(20), "{p}");
    let reason = o["reason"].as_str().expect("r");
    assert!(reason.contains("no design found meets"), "{reason}");
    let met = p["met_share"].as_f64().expect("met");
    // The scan: the share of the same 60 flights in the window, every 0.05 deg.
    let mut best: f64 = 0.0;
    for k in 0..=280 {
        let el = 75.0 + 0.05 * f64::from(k);
        let out = dir.path().join("scan");
        ascent_expecting(
            &[
                "montecarlo",
                window.to_str().expect("p"),
                "--samples",
                "60",
                "--set",
                &format!("launch.elevation_deg={el}"),
                "--out",
                out.to_str().expect("p"),
            ],
            0,
        );
        let s = read_json(&out.join("statistics.json"));
        best = best.max(s["meets_requirements"]["estimate"].as_f64().expect("share"));
    }
    eprintln!("most probable design: {met} of the samples; the scan's best {best}");
    assert!(best < 0.9 && best > 0.2, "{best}");
    // Achieved: 34 of 60 against the scan's 33 (a 0.05 deg grid can step over the best
    // elevation's narrow window); never below the scan, at most two samples above it.
    let gained = (met - best) * 60.0;
    assert!(
        (-1e-9..=2.0 + 1e-9).contains(&gained),
        "{met} against the scan's {best}"
    );
}

/// A quantity some dispersed flights lack misses only the constraints on it. At 6 kg on
/// leo_cubesat_robust's trajectory, 12 of the first 40 dispersed flights have no lowest altitude
/// (their orbit does not last a revolution): the joint constraint on a lasting orbit counts them
/// as misses, and the 95th percentile of max q is that of all 40 flights, as `montecarlo` (its
/// own code path) flies them. Before, such a flight failed every chance constraint: its max q
/// counted as a whole scale over the limit.
#[test]
fn a_quantity_a_flight_lacks_misses_only_its_own_constraint() {
    let mut v = read_json(Path::new("problems/leo_cubesat_robust.json"));
    v["montecarlo"]["requirements"] = serde_json::json!([
        {"quantity": "insertion.lowest_altitude_m", "op": ">=", "value": 150000.0}
    ]);
    v["optimise"]["variables"] = serde_json::json!([
        {"path": "vehicle.payload_mass_kg", "lower": 0.1, "upper": 20.0}
    ]);
    v["optimise"]["constraints"] = serde_json::json!([
        {"quantity": "montecarlo.requirements_met", "op": ">=", "value": 0.5, "samples": 40},
        {"quantity": "max_dynamic_pressure_pa", "op": "<=", "value": 300000.0,
         "percentile": 95.0, "samples": 40}
    ]);
    let dir = tempfile::tempdir().expect("tmp");
    let file = dir.path().join("lasting.json");
    std::fs::write(&file, serde_json::to_string_pretty(&v).expect("s")).expect("w");
    let spec: ascent::optimise::spec::OptimiseSpec =
        serde_json::from_value(v["optimise"].clone()).expect("spec");
    let design = ascent::optimise::design::DesignProblem::new(
        v.clone(),
        ascent::problem::Source::named("lasting"),
        &spec,
    )
    .expect("design");
    let m = design.evaluate_measured(&[6.0]).expect("flies");
    let mc = dir.path().join("mc");
    ascent_expecting(
        &[
            "montecarlo",
            file.to_str().expect("p"),
            "--samples",
            "40",
            "--set",
            "vehicle.payload_mass_kg=6",
            "--out",
            mc.to_str().expect("p"),
        ],
        0,
    );
    let mut r = csv::Reader::from_path(mc.join("samples.csv")).expect("csv");
    let h = r.headers().expect("h").clone();
    let col = |name: &str| h.iter().position(|x| x == name).expect(name);
    let (lowest, q) = (
        col("insertion.lowest_altitude_m"),
        col("max_dynamic_pressure_pa"),
    );
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.expect("row")).collect();
    let lacking = rows.iter().filter(|r| r[lowest].is_empty()).count();
    let lasting = rows
        .iter()
        .filter(|r| r[lowest].parse::<f64>().is_ok_and(|h| h >= 150_000.0))
        .count();
    assert!(lacking >= 5, "{lacking} flights without a lowest altitude");
    assert_eq!(m.constraint_values[0], lasting as f64 / 40.0);
    let mut qs: Vec<f64> = rows.iter().map(|r| r[q].parse().expect("q")).collect();
    qs.sort_by(f64::total_cmp);
    let hd = ascent::montecarlo::statistics::harrell_davis(&qs, 95.0);
    assert!(
        (m.constraint_values[1] - hd).abs() < 1e-6 * hd,
        "{} against {hd}",
        m.constraint_values[1]
    );
}
