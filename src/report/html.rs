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

/// The page. `figures` are (file name, caption) of images next to it; `extra` is HTML inserted
/// after the summary (the optimiser's table).
pub fn report(s: &Summary, figures: &[(&str, &str)], extra: &str) -> String {
    let mut out = String::new();
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str(&format!("<title>{}</title>\n", escape(&s.name)));
    out.push_str("<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em}table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #bbb;padding:4px 8px;text-align:left}th{background:#f0f0f0}img{max-width:100%;border:1px solid #ddd;margin:1em 0}</style>\n");
    out.push_str("</head>\n<body>\n");
    out.push_str(&format!("<h1>{}</h1>\n", escape(&s.name)));
    out.push_str("<h2>Summary</h2>\n<table>\n");
    row(&mut out, "status", s.status.clone());
    if let Some(m) = &s.message {
        row(&mut out, "message", m.clone());
    }
    row(
        &mut out,
        "lift-off mass",
        format!("{:.2} kg", s.initial_mass_kg),
    );
    row(&mut out, "payload", format!("{:.3} kg", s.payload_mass_kg));
    row(&mut out, "apogee", opt(s.apogee_altitude_m, 1e3, 3, "km"));
    row(
        &mut out,
        "time to apogee",
        opt(s.apogee_time_s, 1.0, 2, "s"),
    );
    row(
        &mut out,
        "apogee downrange",
        opt(s.apogee_downrange_m, 1e3, 3, "km"),
    );
    row(&mut out, "impact time", opt(s.impact_time_s, 1.0, 2, "s"));
    row(
        &mut out,
        "impact downrange",
        opt(s.impact_downrange_m, 1e3, 3, "km"),
    );
    row(
        &mut out,
        "max dynamic pressure (ascent)",
        opt(s.max_dynamic_pressure_pa, 1e3, 2, "kPa"),
    );
    row(&mut out, "max Mach (ascent)", opt(s.max_mach, 1.0, 3, ""));
    row(
        &mut out,
        "max axial load (ascent)",
        opt(s.max_axial_load_g, 1.0, 2, "g"),
    );
    if let Some(i) = &s.insertion {
        row(
            &mut out,
            "insertion orbit",
            format!(
                "{:.1} x {} km, inclination {:.3} deg ({})",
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
            &mut out,
            "lowest altitude of the coast",
            format!("{:.3} km", m / 1e3),
        );
    }
    row(
        &mut out,
        "right-hand-side evaluations / steps",
        format!("{} / {}", s.rhs_evaluations, s.steps),
    );
    row(&mut out, "problem SHA-256", s.problem_sha256.clone());
    row(&mut out, "ascent version", s.ascent_version.clone());
    out.push_str("</table>\n");
    out.push_str(extra);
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
    out.push_str("</table>\n<h2>Figures</h2>\n");
    for (file, caption) in figures {
        out.push_str(&format!(
            "<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n",
            escape(file),
            escape(caption),
            escape(caption)
        ));
    }
    out.push_str("<p>Files: summary.json, trajectory.csv, events.csv, ground_track.kml (opens in Google Earth).</p>\n");
    out.push_str("</body>\n</html>\n");
    out
}

/// The optimiser's result as an HTML section: status, objective, design and constraints.
pub fn optimum_table(o: &crate::optimise::run::Optimum) -> String {
    let mut out = String::from("<h2>Optimum</h2>\n<table>\n");
    row(
        &mut out,
        "status",
        format!(
            "{} ({})",
            o.status,
            if o.verified {
                "verified"
            } else {
                "not verified"
            }
        ),
    );
    row(
        &mut out,
        "method",
        format!(
            "{}, {} iterations, {} flights, seed {}",
            o.method, o.iterations, o.evaluations, o.seed
        ),
    );
    row(
        &mut out,
        &format!("objective ({})", o.objective.kind),
        format!(
            "{} {}",
            o.objective.value,
            o.objective.quantity.clone().unwrap_or_default()
        ),
    );
    for b in &o.bounds {
        row(
            &mut out,
            &b.path,
            match b.active {
                Some(side) => format!(
                    "{} (on its {side} bound: {} to {})",
                    b.value, b.lower, b.upper
                ),
                None => format!("{} ({} to {})", b.value, b.lower, b.upper),
            },
        );
    }
    out.push_str("</table>\n");
    if !o.constraints.is_empty() {
        out.push_str("<table>\n<tr><th>constraint</th><th>value</th><th>bound</th><th>multiplier</th><th>satisfied</th></tr>\n");
        for c in &o.constraints {
            out.push_str(&format!(
                "<tr><td>{}</td><td>{}</td><td>{} {}</td><td>{:.4e}</td><td>{}</td></tr>\n",
                escape(&c.quantity),
                c.value,
                escape(c.op.symbol()),
                c.bound,
                c.multiplier,
                if c.satisfied { "yes" } else { "no" }
            ));
        }
        out.push_str("</table>\n");
    }
    out
}
