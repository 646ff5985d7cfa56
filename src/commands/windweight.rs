//! `ascent windweight PROBLEM.json --wind WIND.csv [--out DIR]`: launcher settings for today's
//! wind (the Lewis method, refined by flights through the measured profile).

use super::{
    commit, default_out_dir, encode_error, flight_outputs, parse_sets, prepare_out, problem_sha256,
    settings, CommandError, EXIT_NOT_A_SUCCESS,
};
use crate::flight::{self, FlyOptions};
use crate::problem::{self, Source, Wind};
use crate::report::{html, json_bytes, number, plots};
use crate::windweight::{self, Limits, Weighting};
use std::path::{Path, PathBuf};

/// What `ascent windweight` was asked.
#[derive(Debug, Clone, Default)]
pub struct WindWeightArgs {
    /// The measured profile (CSV: altitude_m, speed_m_s, from_deg).
    pub wind: PathBuf,
    /// Output directory.
    pub out: Option<PathBuf>,
    /// Miss tolerance, m (default 100).
    pub tolerance_m: Option<f64>,
    /// `--set` overrides.
    pub sets: Vec<String>,
}

/// The launcher's limits: the bounds of the problem's `optimise` variables on
/// `launch.elevation_deg` and `launch.azimuth_deg` where it has them, else 0-90 and -360-360 deg.
fn limits(p: &problem::Problem, tolerance_m: f64) -> Limits {
    let bound = |path: &str, default: (f64, f64)| {
        p.optimise
            .as_ref()
            .and_then(|o| o.variables.iter().find(|v| v.path == path))
            .map_or(default, |v| (v.lower, v.upper))
    };
    Limits {
        elevation_deg: bound("launch.elevation_deg", (0.0, 90.0)),
        azimuth_deg: bound("launch.azimuth_deg", (-360.0, 360.0)),
        tolerance_m,
    }
}

/// `ascent windweight`: the summary and the exit code (0 go, 1 no-go with the reason).
pub fn windweight(file: &Path, args: &WindWeightArgs) -> Result<(String, i32), CommandError> {
    let overrides = parse_sets(&args.sets)?;
    let source = Source::file(file);
    let (mut p, value) = problem::load_from(&source, file, &overrides)?;
    let warnings = super::plausibility(file, &p)?;
    let tolerance = args.tolerance_m.unwrap_or(100.0);
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(CommandError::Input(format!(
            "--tolerance-m: found {tolerance}; allowed: above 0"
        )));
    }
    // The measured profile, read and checked as a problem's wind file would be.
    let wind_path = std::path::absolute(&args.wind).unwrap_or_else(|_| args.wind.clone());
    let mut v = value.clone();
    v["environment"]["wind"] = serde_json::json!({"file": wind_path.display().to_string()});
    let with_wind = source.problem(&v).map_err(|e| match e {
        problem::ProblemError::Invalid { issues, .. } => CommandError::Input(format!(
            "--wind {}: {}",
            args.wind.display(),
            issues
                .iter()
                .map(|i| i.allowed.clone())
                .collect::<Vec<_>>()
                .join("; ")
        )),
        other => CommandError::from(other),
    })?;
    let measured: Wind = with_wind.environment.wind.clone().ok_or_else(|| {
        CommandError::Input(format!("--wind {}: no wind read", args.wind.display()))
    })?;
    let dir = prepare_out(
        &args
            .out
            .clone()
            .unwrap_or_else(|| default_out_dir(file, "windweight")),
    )?;
    let lim = limits(&p, tolerance);
    let w = windweight::weight(&p, &measured, lim).map_err(CommandError::Run)?;
    // The corrected flight through the measured wind.
    if let Some(l) = p.launch.as_mut() {
        l.elevation_deg = w.elevation_deg;
        l.azimuth_deg = w.azimuth_deg;
    }
    p.environment.wind = Some(measured);
    let f = flight::fly_with(&p, &FlyOptions::default())
        .map_err(|e| CommandError::Run(e.to_string()))?;
    let rows = section_rows(&w);
    let extra = html::section("Wind weighting", &rows);
    let files = [
        (
            "settings.json",
            "the corrected settings, ballistic wind and misses",
        ),
        (
            "weighting.csv",
            "the layers: range effect, weight, cumulative weight, measured wind",
        ),
        ("weighting.png", "the weighting curve"),
    ];
    let (mut out, _) = flight_outputs(
        &p.name,
        &f,
        &problem_sha256(&value),
        &settings(&overrides),
        &extra,
        &files,
        (&warnings, &crate::flight::plausible::defaults_in_force(&p)),
    )?;
    out.add(
        "settings.json",
        json_bytes(&w).map_err(|e| encode_error(&e))?,
    );
    out.add(
        "weighting.csv",
        crate::report::tables::csv_bytes(&w.layers).map_err(|e| encode_error(&e))?,
    );
    let fig = figure(&p.name, &w);
    out.add(
        "weighting.svg",
        plots::render_svg(&fig)
            .map_err(|e| encode_error(&e))?
            .into_bytes(),
    );
    out.add(
        "weighting.png",
        plots::render_png(&fig).map_err(|e| encode_error(&e))?,
    );
    commit(out, &dir)?;
    let mut text = rows
        .iter()
        .map(|(k, v)| format!("  {k}: {v}"))
        .collect::<Vec<_>>()
        .join("\n");
    text = format!(
        "{}: wind weighting\n{text}\n  outputs in {}",
        p.name,
        dir.display()
    );
    Ok((text, if w.go { 0 } else { EXIT_NOT_A_SUCCESS }))
}

fn section_rows(w: &Weighting) -> Vec<(String, String)> {
    vec![
        (
            "settings".into(),
            format!(
                "elevation {:.3} deg, azimuth {:.3} deg (nominal {}, {})",
                w.elevation_deg,
                w.azimuth_deg,
                number(w.nominal_elevation_deg),
                number(w.nominal_azimuth_deg)
            ),
        ),
        (
            "ballistic wind".into(),
            format!(
                "{:.2} m/s from {:.1} deg",
                w.ballistic_wind_speed_m_s, w.ballistic_wind_from_deg
            ),
        ),
        (
            "miss".into(),
            format!(
                "uncorrected {:.0} m, linear correction {:.0} m (at {:.3}, {:.3} deg), refined {:.0} m after {} steps",
                w.uncorrected_miss_m,
                w.linear_miss_m,
                w.linear_elevation_deg,
                w.linear_azimuth_deg,
                w.residual_miss_m,
                w.refinement_steps
            ),
        ),
        (
            "decision".into(),
            w.reason.clone().unwrap_or_else(|| "go: within the launcher's limits and the tolerance".into()),
        ),
    ]
}

fn figure(name: &str, w: &Weighting) -> plots::Figure {
    let mut curve = vec![(0.0, 0.0)];
    curve.extend(
        w.layers
            .iter()
            .map(|l| (l.cumulative_weight, l.top_m / 1e3)),
    );
    plots::Figure {
        title: format!("{name}: wind weighting"),
        panels: vec![plots::Panel {
            title: "Cumulative wind weighting".into(),
            x_label: "cumulative weight [-]".into(),
            y_label: "altitude above the launcher [km]".into(),
            series: vec![plots::Series {
                label: "weighting curve".into(),
                points: curve,
                scatter: false,
                colour: 0,
            }],
            markers: Vec::new(),
            log_x: false,
            aspect: None,
        }],
        columns: 1,
        size: (900, 700),
    }
}
