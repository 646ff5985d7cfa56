//! Reports: the figures parse (SVG as XML, PNG decodes) with their series, the KML and the HTML
//! report are there; a small Pareto sweep verifies every feasible point and marks the best.

mod common;
use common::*;

use std::path::Path;

fn svg_polylines(path: &Path) -> usize {
    let text = std::fs::read_to_string(path).expect("svg");
    let doc = roxmltree::Document::parse(&text).expect("SVG is XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.tag_name().name() == "polyline")
        .count()
}

fn png_size(path: &Path) -> (u32, u32) {
    let decoder = png::Decoder::new(std::fs::File::open(path).expect("png"));
    let mut reader = decoder.read_info().expect("PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG decodes");
    assert!(buf.iter().any(|&b| b != 255), "an all-white picture");
    (info.width, info.height)
}

#[test]
fn simulate_draws_every_figure() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("a");
    let o = ascent(&[
        "simulate",
        "problems/aerobee150a.json",
        "--out",
        out.to_str().expect("p"),
    ]);
    assert!(o.status.success());
    // (figure, panels with one series each, pixel size)
    for (name, series, size) in [
        ("flight", 7, (1400, 1800)),
        ("atmosphere", 4, (1400, 1100)),
        ("launcher", 6, (1400, 1200)),
    ] {
        let lines = svg_polylines(&out.join(format!("{name}.svg")));
        assert!(
            lines >= series,
            "{name}: {lines} polylines for {series} series"
        );
        assert_eq!(png_size(&out.join(format!("{name}.png"))), size, "{name}");
        let svg = std::fs::read_to_string(out.join(format!("{name}.svg"))).expect("svg");
        assert!(
            svg.contains("time [s]") || svg.contains("altitude [km]"),
            "{name}: axis labels with units"
        );
    }
    let flight = std::fs::read_to_string(out.join("flight.svg")).expect("svg");
    for label in ["apogee", "impact", "booster sep.", "sustainer_burnout"] {
        assert!(flight.contains(label), "event {label} not annotated");
    }
    let kml = std::fs::read_to_string(out.join("ground_track.kml")).expect("kml");
    let doc = roxmltree::Document::parse(&kml).expect("KML is XML");
    let placemarks = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "Placemark")
        .count();
    assert_eq!(
        placemarks,
        1 + 11 + 1,
        "the track, one placemark per event and one per landing (the booster)"
    );
    assert!(kml.contains("booster lands"));
    let coords = doc
        .descendants()
        .find(|n| n.tag_name().name() == "coordinates")
        .and_then(|n| n.text())
        .expect("coordinates");
    let first: Vec<f64> = coords
        .split_whitespace()
        .next()
        .expect("point")
        .split(',')
        .map(|v| v.parse().expect("number"))
        .collect();
    // Wallops: geodetic 37.8333 N, -75.4833 E, sea level.
    assert!(
        (first[0] + 75.4833).abs() < 1e-4
            && (first[1] - 37.8333).abs() < 1e-4
            && first[2].abs() < 0.5,
        "{first:?}"
    );
    let html = std::fs::read_to_string(out.join("report.html")).expect("html");
    for needle in [
        "<table>",
        "flight.svg",
        "atmosphere.svg",
        "launcher.svg",
        "booster_separation",
        "apogee",
    ] {
        assert!(html.contains(needle), "report.html lacks {needle}");
    }
    assert!(!html.contains("<script"), "no JavaScript");
}

#[test]
fn a_flight_has_only_the_figures_and_frames_it_has() {
    let dir = tempfile::tempdir().expect("tmp");
    // A coast in orbit: no thrust, so no launcher figure; about the Earth, so an EME2000
    // ephemeris, and a ground track in geodetic latitude.
    let orbit = dir.path().join("orbit");
    let o = ascent(&[
        "simulate",
        "problems/orbit_leo.json",
        "--out",
        orbit.to_str().expect("p"),
    ]);
    assert!(o.status.success());
    assert!(!orbit.join("launcher.svg").exists() && !orbit.join("launcher.png").exists());
    let html = std::fs::read_to_string(orbit.join("report.html")).expect("html");
    assert!(
        !html.contains("launcher.svg"),
        "the report lists no launcher figure"
    );
    assert!(orbit.join("ephemeris.oem").is_file() && html.contains("ephemeris.oem"));
    let flight = std::fs::read_to_string(orbit.join("flight.svg")).expect("svg");
    assert!(flight.contains("geodetic latitude [deg]"));
    // Betts' Delta III about its benchmark planet (a sphere): no ephemeris named EME2000 about
    // the Earth, and one latitude.
    let delta = dir.path().join("delta");
    let o = ascent(&[
        "simulate",
        "problems/delta3_simple.json",
        "--out",
        delta.to_str().expect("p"),
    ]);
    assert!(o.status.code() == Some(0) || o.status.code() == Some(1));
    assert!(delta.join("flight.svg").is_file(), "{o:?}");
    assert!(!delta.join("ephemeris.oem").exists());
    let html = std::fs::read_to_string(delta.join("report.html")).expect("html");
    assert!(!html.contains("ephemeris.oem"));
    let flight = std::fs::read_to_string(delta.join("flight.svg")).expect("svg");
    assert!(flight.contains("Ground track (a sphere: one latitude)"));
    assert!(!flight.contains("geodetic latitude [deg]"));
    assert!(
        delta.join("launcher.svg").is_file(),
        "a powered flight has its launcher"
    );
}

#[test]
fn a_small_pareto_sweep_verifies_and_ranks_its_points() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("p");
    ascent_expecting(
        &[
            "pareto",
            "problems/leo_cubesat.json",
            "--sweep",
            "launch.elevation_deg=73:79:4",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let mut r = csv::Reader::from_path(out.join("pareto.csv")).expect("csv");
    let headers = r.headers().expect("header").clone();
    assert_eq!(&headers[0], "launch.elevation_deg");
    // The objective column is named by its quantity (units included).
    assert_eq!(&headers[1], "vehicle.payload_mass_kg");
    for h in [
        "launch.azimuth_deg",
        "insertion.orbit.perigee_altitude_m",
        "insertion.orbit.perigee_altitude_m_multiplier",
        "status",
        "verified",
        "non_dominated",
    ] {
        assert!(headers.iter().any(|x| x == h), "column {h}");
    }
    assert!(
        !headers.iter().skip(2).any(|x| x == "launch.elevation_deg"),
        "the swept variable is not a design variable"
    );
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.expect("row")).collect();
    assert_eq!(rows.len(), 4);
    let col = |name: &str| headers.iter().position(|h| h == name).expect(name);
    let payloads: Vec<f64> = rows.iter().map(|x| x[1].parse().expect("number")).collect();
    for x in &rows {
        assert_eq!(&x[col("verified")], "true", "{x:?}");
        assert_eq!(&x[col("status")], "converged", "{x:?}");
    }
    // The best point carries no less than any other, within the solver tolerance.
    let best = payloads.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!(payloads.iter().all(|&p| p <= best + 1e-6));
    // Lower elevations carry more here, so every point trades payload for angle: all non-dominated.
    for w in payloads.windows(2) {
        assert!(w[0] > w[1], "{payloads:?}");
    }
    assert!(rows.iter().all(|x| &x[col("non_dominated")] == "true"));
    assert!(svg_polylines(&out.join("pareto.svg")) >= 1);
    png_size(&out.join("pareto.png"));
    // The table's rows are the CSV's points, each payload as the CSV has it.
    let md = std::fs::read_to_string(out.join("pareto.md")).expect("md");
    assert!(md.contains("![Pareto front](pareto.png)"), "{md}");
    for (x, &payload) in rows.iter().zip(&payloads) {
        let row = format!("| {} | {}", &x[0], format_args!("{payload}"));
        let shown = md
            .lines()
            .find(|l| l.starts_with(&format!("| {} |", &x[0])))
            .unwrap_or_else(|| panic!("no row for {} in {md}", &x[0]));
        let cell: f64 = shown
            .split('|')
            .nth(2)
            .expect("cell")
            .trim()
            .parse()
            .expect("number");
        assert!(
            (cell - payload).abs() <= 5e-7 * payload.abs().max(1.0),
            "{row}: {shown}"
        );
    }
}

#[test]
fn the_front_marks_dominated_points() {
    use ascent::pareto::{non_dominated, Prefer};
    // (usable, elevation, payload): 80 deg carries 4 kg; 82 deg carries 5 kg and so dominates 80;
    // 84 deg carries 3 kg (steeper: on the front); 86 deg failed; 78 deg carries 4 kg (dominated).
    let pts = [
        (true, 80.0, 4.0),
        (true, 82.0, 5.0),
        (true, 84.0, 3.0),
        (false, 86.0, 9.0),
        (true, 78.0, 4.0),
    ];
    assert_eq!(
        non_dominated(&pts, true, Prefer::High),
        [false, true, true, false, false]
    );
    // Preferring low angles, 78 deg and 82 deg are the front.
    assert_eq!(
        non_dominated(&pts, true, Prefer::Low),
        [false, true, false, false, true]
    );
    // Minimising instead, the least objective wins.
    assert_eq!(
        non_dominated(&pts, false, Prefer::High),
        [false, false, true, false, false]
    );
}

/// Any optimise constraint's value can be swept (the payload against the required perigee):
/// each point's optimum meets its own swept perigee, and the payload falls as it rises.
#[test]
fn a_constraint_value_is_sweepable() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("p");
    ascent_expecting(
        &[
            "pareto",
            "problems/leo_cubesat.json",
            "--sweep",
            "optimise.constraints.0.value=170000:190000:3",
            "--out",
            out.to_str().expect("p"),
        ],
        0,
    );
    let mut r = csv::Reader::from_path(out.join("pareto.csv")).expect("csv");
    let headers = r.headers().expect("header").clone();
    let col = |name: &str| headers.iter().position(|h| h == name).expect(name);
    let (swept, payload, perigee) = (
        col("optimise.constraints.0.value"),
        col("vehicle.payload_mass_kg"),
        col("insertion.orbit.perigee_altitude_m"),
    );
    let rows: Vec<Vec<f64>> = r
        .records()
        .map(|x| {
            let x = x.expect("row");
            [swept, payload, perigee]
                .iter()
                .map(|&i| x[i].parse().expect("number"))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 3);
    for row in &rows {
        assert!(
            (row[2] - row[0]).abs() < 0.01,
            "perigee {} for {}",
            row[2],
            row[0]
        );
    }
    assert!(
        rows[0][1] > rows[1][1] && rows[1][1] > rows[2][1],
        "{rows:?}"
    );
}

/// A sweep of a number nothing reads is refused (exit 2, nothing written), not run into
/// identical points.
#[test]
fn a_sweep_that_changes_nothing_is_an_error() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("p");
    let o = ascent_expecting(
        &[
            "pareto",
            "problems/leo_cubesat.json",
            "--sweep",
            "montecarlo.samples=100:200:3",
            "--out",
            out.to_str().expect("p"),
        ],
        2,
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("the same problem at both ends"), "{stderr}");
    assert!(!out.exists());
}
