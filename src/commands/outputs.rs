//! What every flown run writes: the summary, the tables, the figures, the KML and the report,
//! and the few lines a person reads on the console.

use super::{encode_error, CommandError};
use crate::flight;
use crate::flight::summary::{self, Setting};
use crate::report::{self, tables, OutputSet};

/// A flight with what its files record: what `simulate` writes comes from this, for the
/// command and for the Python package alike.
#[derive(Debug)]
pub struct FlightRecord {
    /// The problem's name.
    pub name: String,
    /// The flight.
    pub flight: flight::Flight,
    /// SHA-256 of the problem's JSON as flown.
    pub sha: String,
    /// The `--set` overrides applied.
    pub overrides: Vec<Setting>,
    /// The problem's plausibility warnings.
    pub warnings: Vec<crate::flight::plausible::Warning>,
    /// The defaults that act.
    pub defaults: Vec<crate::flight::plausible::Warning>,
}

impl FlightRecord {
    /// `summary.json` as a value.
    pub fn summary(&self) -> summary::Summary {
        let mut s = summary::summarise(&self.name, &self.flight, &self.sha);
        s.overrides.clone_from(&self.overrides);
        s.warnings.clone_from(&self.warnings);
        s.defaults.clone_from(&self.defaults);
        s
    }

    /// The files `simulate` writes, with the summary.
    pub fn outputs(&self) -> Result<(OutputSet, summary::Summary), CommandError> {
        flight_outputs(
            &self.name,
            &self.flight,
            &self.sha,
            &self.overrides,
            "",
            &[],
            (&self.warnings, &self.defaults),
        )
    }
}

/// The files `simulate` writes for a flight.
pub fn flight_outputs(
    name: &str,
    flight: &flight::Flight,
    sha: &str,
    overrides: &[Setting],
    extra_html: &str,
    extra_files: &[(&str, &str)],
    (warnings, defaults): (
        &[crate::flight::plausible::Warning],
        &[crate::flight::plausible::Warning],
    ),
) -> Result<(OutputSet, summary::Summary), CommandError> {
    let mut s = summary::summarise(name, flight, sha);
    s.overrides = overrides.to_vec();
    s.warnings = warnings.to_vec();
    s.defaults = defaults.to_vec();
    let mut out = OutputSet::new();
    let enc = |e: &dyn std::fmt::Display| encode_error(e);
    out.add("summary.json", report::json_bytes(&s).map_err(|e| enc(&e))?);
    out.add(
        "trajectory.csv",
        tables::trajectory_csv(
            &flight.tracker.samples,
            &flight.tracker.attitude,
            crate::report::plots::has_air(flight),
        )
        .map_err(|e| enc(&e))?,
    );
    out.add(
        "events.csv",
        tables::csv_bytes(&tables::event_rows(flight)).map_err(|e| enc(&e))?,
    );
    if !flight.tracker.samples.is_empty() {
        use crate::report::plots;
        let mut figures = vec![(
            "flight",
            plots::flight_figure(name, flight),
            "Characteristic curves, ground track and the altitude profile with the events",
        )];
        // A flight that met no air has no atmosphere to draw.
        if plots::has_air(flight) {
            figures.push((
                "atmosphere",
                plots::atmosphere_figure(name, flight),
                "The atmosphere along the flight",
            ));
        }
        // A flight without thrust (a coast, a benchmark's unpowered body) has no launcher.
        if plots::has_thrust(flight) {
            figures.push((
                "launcher",
                plots::launcher_figure(name, flight),
                "The launcher over its powered flight: thrust, mass, axial load, and in air dynamic pressure, Mach number and drag",
            ));
        }
        if let Some(f) = plots::attitude_figure(name, flight) {
            figures.push((
                "attitude",
                f,
                "The attitude (6-DOF): incidence, body rates, Euler angles and static margin",
            ));
        }
        for (file, fig, _) in &figures {
            out.add(
                format!("{file}.svg"),
                plots::render_svg(fig).map_err(|e| enc(&e))?.into_bytes(),
            );
            out.add(
                format!("{file}.png"),
                plots::render_png(fig).map_err(|e| enc(&e))?,
            );
        }
        let oem = crate::report::oem::oem(name, flight);
        let has_oem = oem.is_some();
        if let Some(oem) = oem {
            out.add("ephemeris.oem", oem.into_bytes());
        }
        out.add(
            "ground_track.kml",
            crate::report::kml::kml(name, flight).into_bytes(),
        );
        let list: Vec<(String, &str)> = figures
            .iter()
            .map(|(f, _, c)| (format!("{f}.svg"), *c))
            .collect();
        let refs: Vec<(&str, &str)> = list.iter().map(|(f, c)| (f.as_str(), *c)).collect();
        let mut files: Vec<(&str, &str)> = vec![
            ("summary.json", "the flight's figures"),
            (
                "trajectory.csv",
                "the trajectory, one row per output interval and per event",
            ),
            ("events.csv", "one row per event"),
            (
                "ground_track.kml",
                "the ground track (opens in Google Earth)",
            ),
        ];
        if has_oem {
            files.push((
                "ephemeris.oem",
                "the inertial ephemeris, CCSDS OEM (EME2000, km, km/s: GMAT, STK, Orekit)",
            ));
        }
        files.extend_from_slice(extra_files);
        out.add(
            "report.html",
            crate::report::html::report(&s, &refs, &files, extra_html).into_bytes(),
        );
    }
    Ok((out, s))
}

/// A few lines for a person.
pub fn human_summary(s: &summary::Summary) -> String {
    let km = |m: Option<f64>| m.map_or("-".to_string(), |v| format!("{:.3} km", v / 1000.0));
    let mut lines = vec![
        format!("{}: {}", s.name, s.status),
        format!(
            "  apogee {} at {} s, downrange {}",
            km(s.apogee_altitude_m),
            s.apogee_time_s.map_or("-".into(), |t| format!("{t:.2}")),
            km(s.apogee_downrange_m)
        ),
    ];
    // What does not apply is left out: a vacuum case has no dynamic pressure or Mach number.
    let mut loads = Vec::new();
    if let Some(q) = s.max_dynamic_pressure_pa {
        loads.push(format!("max q {:.2} kPa", q / 1000.0));
    }
    if let Some(m) = s.max_mach {
        loads.push(format!("max Mach {m:.3}"));
    }
    if let Some(g) = s.max_axial_load_g.filter(|g| *g > 0.0) {
        loads.push(format!("max axial load {g:.2} g"));
    }
    if !loads.is_empty() {
        lines.push(format!("  {}", loads.join(", ")));
    }
    // Every engine's figures, where a unit typed wrong would show.
    for e in &s.engines {
        lines.push(format!(
            "  {:<24} {:.3} kN s in vacuum ({:.3} at sea level) from {:.2} kg in {:.2} s: mean \
             Isp {:.1} s vacuum, {:.1} s sea level",
            e.name,
            e.total_impulse_vacuum_n_s / 1000.0,
            e.total_impulse_sea_level_n_s / 1000.0,
            e.propellant_kg,
            e.burn_time_s,
            e.mean_isp_vacuum_s,
            e.mean_isp_sea_level_s
        ));
    }
    for e in s
        .events
        .iter()
        .filter(|e| e.name.ends_with("burnout") || e.name.ends_with("separation"))
    {
        lines.push(format!(
            "  {:<24} t = {:>8.2} s  h = {:>9.3} km  v = {:>8.1} m/s",
            e.name,
            e.time_s,
            e.altitude_m / 1000.0,
            e.speed_m_s
        ));
    }
    if let Some(t) = s.impact_time_s {
        lines.push(format!(
            "  impact at {t:.2} s, downrange {}",
            km(s.impact_downrange_m)
        ));
    }
    let o = &s.orbit;
    if o.eccentricity < 1.0 && o.perigee_altitude_m > 0.0 {
        lines.push(format!(
            "  orbit {:.1} x {:.1} km, inclination {:.3} deg",
            o.perigee_altitude_m / 1000.0,
            o.apogee_altitude_m.unwrap_or(f64::INFINITY) / 1000.0,
            o.inclination_deg
        ));
    }
    if let Some(m) = &s.message {
        lines.push(format!("  note: {m}"));
    }
    lines.join("\n")
}
