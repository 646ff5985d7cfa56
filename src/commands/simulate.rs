//! `ascent simulate`: fly a problem file and write its outputs.

use super::outputs::FlightRecord;
use super::{
    commit, default_out_dir, human_summary, parse_sets, prepare_out, problem_sha256, settings,
    CommandError,
};
use crate::flight::plausible::Warning;
use crate::flight::{self, FlyOptions};
use crate::optimise::design::DesignProblem;
use crate::problem::{self, Problem, ProblemError, Source};
use serde_json::Value;
use std::path::Path;
use std::sync::Arc;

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
    let record = fly_problem(&source, &problem, &value, &overrides, warnings)?;
    let (outputs, s) = record.outputs()?;
    commit(outputs, &dir)?;
    Ok((
        format!("{}\n  outputs in {}", human_summary(&s), dir.display()),
        record.flight.status.is_success(),
    ))
}

/// Fly a loaded problem (`value` its JSON with the `overrides` applied) and keep what its files
/// record. One schema for every command: the optimiser's quantities must name what the flight
/// gives.
pub fn fly_problem(
    source: &Arc<Source>,
    problem: &Problem,
    value: &Value,
    overrides: &[(String, f64)],
    warnings: Vec<Warning>,
) -> Result<FlightRecord, CommandError> {
    let flight = flight::fly_with(problem, &FlyOptions::default())
        .map_err(|e| CommandError::Input(format!("{}: {e}", source.name())))?;
    let record = FlightRecord {
        name: problem.name.clone(),
        sha: problem_sha256(value),
        overrides: settings(overrides),
        warnings,
        defaults: crate::flight::plausible::defaults_in_force(problem),
        flight,
    };
    if let Some(spec) = &problem.optimise {
        let invalid = |issues| {
            CommandError::from(ProblemError::Invalid {
                file: source.name().to_string(),
                issues,
            })
        };
        let design = DesignProblem::new(value.clone(), source.clone(), spec).map_err(invalid)?;
        let missing = design.check_quantities(&record.summary(), value);
        if !missing.is_empty() {
            return Err(invalid(missing));
        }
    }
    Ok(record)
}
