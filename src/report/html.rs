//! `report.html`: a static page (no server, no JavaScript) with the summary, the events and the
//! figures of one run.

use crate::flight::summary::Summary;

use super::escape;

fn row(out: &mut String, key: &str, value: String) {
    out.push_str(&format!(
        "<tr><th>{}</th><td>{}</td></tr>\n",
        escape(key),
        escape(&value)
    ));
}

fn opt(v: Option<f64>, scale: f64, digits: usize, unit: &str) -> String {
    v.map_or("-".into(), |x| format!("{:.*} {unit}", digits, x / scale))
}

/// The page's head and title.
fn head(out: &mut String, title: &str) {
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str(&format!("<title>{}</title>\n", escape(title)));
    out.push_str("<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em}table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #bbb;padding:4px 8px;text-align:left}th{background:#f0f0f0}img{max-width:100%;border:1px solid #ddd;margin:1em 0}</style>\n");
    out.push_str("</head>\n<body>\n");
    out.push_str(&format!("<h1>{}</h1>\n", escape(title)));
}

/// The page. `figures` are (file name, caption) of images next to it, `files` (name, what it
/// holds) the run's other files, linked; `extra` is HTML inserted after the summary (a client's
/// [`section`]).
pub fn report(
    s: &Summary,
    figures: &[(&str, &str)],
    files: &[(&str, &str)],
    extra: &str,
) -> String {
    let mut out = String::new();
    head(&mut out, &s.name);
    summary_table(&mut out, s);
    out.push_str(extra);
    events_table(&mut out, s);
    figures_and_files(&mut out, figures, files);
    out.push_str("</body>\n</html>\n");
    out
}

/// The summary's table.
fn summary_table(out: &mut String, s: &Summary) {
    out.push_str("<h2>Summary</h2>\n<table>\n");
    row(out, "status", s.status.clone());
    if let Some(m) = &s.message {
        row(out, "message", m.clone());
    }
    row(out, "lift-off mass", format!("{:.2} kg", s.initial_mass_kg));
    row(out, "payload", format!("{:.3} kg", s.payload_mass_kg));
    row(
        out,
        "apex of the ascent (first apogee of the flight)",
        opt(s.apogee_altitude_m, 1e3, 3, "km"),
    );
    row(out, "time of the apex", opt(s.apogee_time_s, 1.0, 2, "s"));
    row(
        out,
        "downrange at the apex",
        opt(s.apogee_downrange_m, 1e3, 3, "km"),
    );
    row(out, "impact time", opt(s.impact_time_s, 1.0, 2, "s"));
    row(
        out,
        "impact downrange",
        opt(s.impact_downrange_m, 1e3, 3, "km"),
    );
    row(
        out,
        "max dynamic pressure (ascent)",
        opt(s.max_dynamic_pressure_pa, 1e3, 2, "kPa"),
    );
    row(out, "max Mach (ascent)", opt(s.max_mach, 1.0, 3, ""));
    row(
        out,
        "max axial load (ascent)",
        opt(s.max_axial_load_g, 1.0, 2, "g"),
    );
    if let Some(i) = &s.insertion {
        row(
            out,
            "insertion orbit",
            format!(
                "perigee {:.1} km, apogee {} km, inclination {:.3} deg ({})",
                i.orbit.perigee_altitude_m / 1e3,
                i.orbit
                    .apogee_altitude_m
                    .map_or("unbound".into(), |a| format!("{:.1}", a / 1e3)),
                i.orbit.inclination_deg,
                match i.in_orbit {
                    Some(true) => "in orbit",
                    Some(false) => "not in orbit",
                    None => "in orbit not decided: no revolution flown",
                }
            ),
        );
    }
    if let Some(m) = s.coast_min_altitude_m {
        row(
            out,
            "lowest altitude of the coast",
            format!("{:.3} km", m / 1e3),
        );
    }
    row(
        out,
        "right-hand-side evaluations / steps",
        format!("{} / {}", s.rhs_evaluations, s.steps),
    );
    row(out, "problem SHA-256", s.problem_sha256.clone());
    if s.overrides.is_empty() {
        row(out, "overrides", "none: the file as written".into());
    }
    for o in &s.overrides {
        row(out, &format!("--set {}", o.path), super::number(o.value));
    }
    row(out, "ascent version", s.ascent_version.clone());
    out.push_str("</table>\n");
}

/// The events' table.
fn events_table(out: &mut String, s: &Summary) {
    out.push_str("<h2>Events</h2>\n<table>\n<tr><th>event</th><th>time [s]</th><th>altitude [km]</th><th>downrange [km]</th><th>speed [m/s]</th><th>flight-path angle [deg]</th><th>mass [kg]</th></tr>\n");
    for e in &s.events {
        out.push_str(&format!(
            "<tr><td>{}</td><td>{:.3}</td><td>{:.3}</td><td>{:.3}</td><td>{:.1}</td><td>{:.3}</td><td>{:.3}</td></tr>\n",
            escape(&e.name),
            e.time_s,
            e.altitude_m / 1e3,
            e.downrange_m / 1e3,
            e.speed_m_s,
            e.flight_path_angle_deg,
            e.mass_kg
        ));
    }
    out.push_str("</table>\n");
}

/// The figures (file, caption) and the linked files (file, what it holds).
fn figures_and_files(out: &mut String, figures: &[(&str, &str)], files: &[(&str, &str)]) {
    out.push_str("<h2>Figures</h2>\n");
    for (file, caption) in figures {
        out.push_str(&format!(
            "<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n",
            escape(file),
            escape(caption),
            escape(caption)
        ));
    }
    out.push_str("<h2>Files</h2>\n<ul>\n");
    for (file, what) in files {
        out.push_str(&format!(
            "<li><a href=\"{0}\">{0}</a>: {1}</li>\n",
            escape(file),
            escape(what)
        ));
    }
    out.push_str("</ul>\n");
}

/// A page of a client's own (a Monte Carlo's): its title, sections (from [`section`]), figures
/// (file name, caption) and linked files (name, what it holds).
pub fn page(
    title: &str,
    sections: &str,
    figures: &[(&str, &str)],
    files: &[(&str, &str)],
) -> String {
    let mut out = String::new();
    head(&mut out, title);
    out.push_str(sections);
    figures_and_files(&mut out, figures, files);
    out.push_str("</body>\n</html>\n");
    out
}

/// A client's section of the page: a title and (label, value) rows, escaped. The optimiser hands
/// its record this way (the report draws what clients hand it).
pub fn section(title: &str, rows: &[(String, String)]) -> String {
    let mut out = format!("<h2>{}</h2>\n<table>\n", escape(title));
    for (k, v) in rows {
        row(&mut out, k, v.clone());
    }
    out.push_str("</table>\n");
    out
}
