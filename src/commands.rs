//! The command-line commands as library functions: `main.rs` parses arguments and calls these.

use crate::atmosphere::{Atmosphere, AtmosphereKind, AtmosphereModel};
use crate::flight::{self, FlyOptions};
use crate::problem::{self, ProblemError};
use crate::report::{self, summary, tables, OutputSet};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a command failed, and the exit code that goes with it.
#[derive(Debug, Error)]
pub enum CommandError {
    /// Bad input: exit code 2, nothing written.
    #[error("{0}")]
    Input(String),
    /// The run failed after the input was accepted: exit code 1.
    #[error("{0}")]
    Run(String),
}

impl CommandError {
    /// The process exit code.
    pub fn exit_code(&self) -> i32 {
        match self {
            CommandError::Input(_) => 2,
            CommandError::Run(_) => 1,
        }
    }
}

impl From<ProblemError> for CommandError {
    fn from(e: ProblemError) -> Self {
        CommandError::Input(e.to_string())
    }
}

/// `ascent atmosphere`: a CSV table of the model on stdout.
pub fn atmosphere(
    kind: AtmosphereKind,
    from_km: f64,
    to_km: f64,
    step_km: f64,
) -> Result<String, CommandError> {
    if !(from_km.is_finite() && to_km.is_finite() && step_km.is_finite()) {
        return Err(CommandError::Input(
            "--from-km, --to-km and --step-km must be finite numbers".into(),
        ));
    }
    if step_km <= 0.0 {
        return Err(CommandError::Input(format!(
            "--step-km: found {step_km}; allowed: above 0"
        )));
    }
    if to_km < from_km {
        return Err(CommandError::Input(format!(
            "--to-km ({to_km}) is below --from-km ({from_km}); allowed: --to-km >= --from-km"
        )));
    }
    let n = ((to_km - from_km) / step_km + 1e-9).floor() as u64 + 1;
    if n > 10_000_000 {
        return Err(CommandError::Input(format!(
            "{n} rows requested; allowed: at most 10,000,000 (raise --step-km)"
        )));
    }
    let model = AtmosphereModel::new(kind);
    let mut out = String::from(
        "altitude_m,temperature_k,pressure_pa,density_kg_m3,speed_of_sound_m_s,viscosity_pa_s\n",
    );
    for i in 0..n {
        let h = (from_km + i as f64 * step_km) * 1000.0;
        let a = model.at(h);
        out.push_str(&format!(
            "{h},{},{:e},{:e},{},{:e}\n",
            a.temperature_k, a.pressure_pa, a.density_kg_m3, a.speed_of_sound_m_s, a.viscosity_pa_s
        ));
    }
    Ok(out)
}

/// Parse `--set PATH=VALUE` arguments.
pub fn parse_sets(sets: &[String]) -> Result<Vec<(String, f64)>, CommandError> {
    sets.iter()
        .map(|s| {
            problem::paths::parse_assignment(s)
                .map_err(|e| CommandError::Input(format!("--set: {e}")))
        })
        .collect()
}

/// Default output directory: `results/<problem file stem>/`.
pub fn default_out_dir(problem_file: &Path) -> PathBuf {
    let stem = problem_file
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "run".into());
    PathBuf::from("results").join(stem)
}

/// SHA-256 of a problem's canonical JSON (sorted keys, compact).
pub fn problem_sha256(value: &serde_json::Value) -> String {
    let bytes = serde_json::to_vec(value).unwrap_or_default();
    let digest = Sha256::digest(&bytes);
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

/// The files `simulate` writes for a flight.
pub fn flight_outputs(
    name: &str,
    flight: &flight::Flight,
    sha: &str,
) -> Result<(OutputSet, summary::Summary), CommandError> {
    let s = summary::summarise(name, flight, sha);
    let mut out = OutputSet::new();
    let enc = |e: &dyn std::fmt::Display| CommandError::Run(format!("cannot encode outputs: {e}"));
    out.add("summary.json", report::json_bytes(&s).map_err(|e| enc(&e))?);
    out.add(
        "trajectory.csv",
        tables::trajectory_csv(&flight.tracker.samples).map_err(|e| enc(&e))?,
    );
    out.add(
        "events.csv",
        tables::csv_bytes(&tables::event_rows(flight)).map_err(|e| enc(&e))?,
    );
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
        format!(
            "  max q {} kPa, max Mach {}, max axial load {} g",
            s.max_dynamic_pressure_pa
                .map_or("-".into(), |q| format!("{:.2}", q / 1000.0)),
            s.max_mach.map_or("-".into(), |m| format!("{m:.3}")),
            s.max_axial_load_g.map_or("-".into(), |g| format!("{g:.2}")),
        ),
    ];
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

/// `ascent simulate`: fly a problem file and write its outputs. Returns the human summary and
/// whether the flight reached its stop.
pub fn simulate(
    file: &Path,
    out_dir: Option<&Path>,
    sets: &[String],
) -> Result<(String, bool), CommandError> {
    let overrides = parse_sets(sets)?;
    let (problem, value) = problem::load(file, &overrides)?;
    let flight = flight::fly_with(&problem, &FlyOptions::default())
        .map_err(|e| CommandError::Input(format!("{}: {e}", file.display())))?;
    let sha = problem_sha256(&value);
    let (outputs, s) = flight_outputs(&problem.name, &flight, &sha)?;
    let dir = out_dir.map_or_else(|| default_out_dir(file), Path::to_path_buf);
    outputs
        .commit(&dir)
        .map_err(|e| CommandError::Run(format!("cannot write {}: {e}", dir.display())))?;
    Ok((
        format!("{}\n  outputs in {}", human_summary(&s), dir.display()),
        flight.status.is_success(),
    ))
}
