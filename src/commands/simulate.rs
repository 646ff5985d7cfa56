//! `ascent simulate`: fly a problem file and write its outputs.

use super::{
    commit, default_out_dir, flight_outputs, human_summary, parse_sets, prepare_out,
    problem_sha256, settings, CommandError,
};
use crate::flight::{self, FlyOptions};
use crate::optimise::design::DesignProblem;
use crate::problem::{self, ProblemError, Source};
use std::path::Path;

/// Fly a problem file and write its outputs (default `results/<stem>/simulate/`). Returns the
/// human summary and whether the flight reached its stop.
pub fn simulate(
    file: &Path,
    out_dir: Option<&Path>,
    sets: &[String],
) -> Result<(String, bool), CommandError> {
    let overrides = parse_sets(sets)?;
    let source = Source::file(file);
    let (problem, value) = problem::load_from(&source, file, &overrides)?;
    let warnings = super::plausibility(file, &problem)?;
    let dir =
        prepare_out(&out_dir.map_or_else(|| default_out_dir(file, "simulate"), Path::to_path_buf))?;
    let flight = flight::fly_with(&problem, &FlyOptions::default())
        .map_err(|e| CommandError::Input(format!("{}: {e}", file.display())))?;
    let sha = problem_sha256(&value);
    let (outputs, s) = flight_outputs(
        &problem.name,
        &flight,
        &sha,
        &settings(&overrides),
        "",
        &[],
        (
            &warnings,
            &crate::flight::plausible::defaults_in_force(&problem),
        ),
    )?;
    // One schema for every command: the optimiser's quantities must name what a flight gives.
    if let Some(spec) = &problem.optimise {
        let invalid = |issues| {
            CommandError::from(ProblemError::Invalid {
                file: file.display().to_string(),
                issues,
            })
        };
        let design = DesignProblem::new(value.clone(), source, spec).map_err(invalid)?;
        let missing = design.check_quantities(&s, &value);
        if !missing.is_empty() {
            return Err(invalid(missing));
        }
    }
    commit(outputs, &dir)?;
    Ok((
        format!("{}\n  outputs in {}", human_summary(&s), dir.display()),
        flight.status.is_success(),
    ))
}
