//! The figures the README quotes from `results/`, regenerated from those files: a result that
//! changes without its sentence in the README fails here (CI runs it with every test).

mod common;
use common::*;
use std::path::Path;

/// The README as one line of words (its wrapping and bold marks dropped).
fn readme() -> String {
    let text = std::fs::read_to_string("README.md").expect("README.md");
    text.replace("**", "")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

fn json(path: &str) -> serde_json::Value {
    read_json(Path::new(path))
}

fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// "E % (Wilson L-H %)" of a probability record, as the README writes it.
fn wilson(p: &serde_json::Value, word: &str) -> String {
    format!(
        "{:.1} % ({word}{:.1}-{:.1} %)",
        100.0 * num(&p["estimate"]),
        100.0 * num(&p["wilson_low_95"]),
        100.0 * num(&p["wilson_high_95"])
    )
}

#[test]
fn the_readme_quotes_the_committed_results() {
    let text = readme();
    let leo = json("results/leo_cubesat/optimise/optimum.json");
    let aerobee = json("results/aerobee150a/optimise/optimum.json");
    let fit = &aerobee["objective"]["fit"];
    let robust = json("results/leo_cubesat_robust/optimise/optimum.json");
    let c = &robust["chance"];
    let six_mc = json("results/leo_cubesat_6dof/montecarlo/statistics.json");
    let six = json("results/leo_cubesat_6dof/optimise/optimum.json");
    let three_mc = json("results/leo_cubesat/montecarlo/statistics.json");
    let figures = [
        (
            "the leo_cubesat optimum",
            format!(
                "optimum.json`) is {:.7} kg",
                num(&leo["objective"]["value"])
            ),
        ),
        (
            "the Aerobee's fitted elevation and its apogee",
            format!(
                "{:.2} deg, apogee {:.1} km",
                num(&aerobee["design"]["launch.elevation_deg"]),
                num(&fit[0]["value"]) / 1000.0
            ),
        ),
        (
            "the Aerobee's apogee time",
            format!("at {:.1} s", num(&fit[1]["value"])),
        ),
        (
            "leo_cubesat_robust's verification",
            format!(
                "{:.1} % (Wilson {:.1}-{:.1} %) of {} independent flights",
                100.0 * num(&c["probability"]),
                100.0 * num(&c["wilson_low_95"]),
                100.0 * num(&c["wilson_high_95"]),
                thousands(c["samples"].as_u64().expect("samples"))
            ),
        ),
        (
            "leo_cubesat_robust's design samples",
            format!(
                "{:.1} % of the design's samples",
                100.0 * num(&robust["most_probable"]["met_share"])
            ),
        ),
        (
            "the 6-DOF deterministic optimum",
            format!("carries {:.4} kg", num(&six["objective"]["value"])),
        ),
        (
            "the 6-DOF Monte Carlo in the planned orbit",
            wilson(&six_mc["meets_requirements"], "Wilson "),
        ),
        (
            "the 6-DOF Monte Carlo in a lasting orbit",
            wilson(&six_mc["in_orbit"], ""),
        ),
        (
            "the point mass's Monte Carlo in the planned orbit",
            format!(
                "{:.1} %, {:.1}-{:.1} %",
                100.0 * num(&three_mc["meets_requirements"]["estimate"]),
                100.0 * num(&three_mc["meets_requirements"]["wilson_low_95"]),
                100.0 * num(&three_mc["meets_requirements"]["wilson_high_95"])
            ),
        ),
    ];
    let missing: Vec<String> = figures
        .iter()
        .filter(|(_, f)| !text.contains(f.as_str()))
        .map(|(what, f)| format!("{what}: \"{f}\""))
        .collect();
    assert!(
        missing.is_empty(),
        "the README does not quote these results:\n{}",
        missing.join("\n")
    );
}

/// 2000 -> "2,000".
fn thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}
