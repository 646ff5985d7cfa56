//! `ascent optimise`: the optimiser on a problem file, its record and the optimum's flight.

use super::outputs::FlightRecord;
use super::{
    catch_interrupt, commit, default_out_dir, encode_error, end_bar, flight_outputs, human_summary,
    interrupted, parse_sets, prepare_out, problem_sha256, progress_bar, settings, thread_pool,
    CommandError, EXIT_INTERRUPTED, EXIT_NOT_A_SUCCESS, INTERRUPTED,
};
use crate::flight::summary::{Setting, Summary};
use crate::flight::{self, FlyOptions};
use crate::optimise::design::DesignProblem;
use crate::optimise::run::{self, Optimum, Outcome};
use crate::optimise::spec::{MethodChoice, OptimiseSpec};
use crate::problem::{self, Problem, ProblemError, Source};
use crate::report::OutputSet;
use crate::report::{self, html, number, tables};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Options of `ascent optimise` given on the command line (each overrides the file).
#[derive(Debug, Clone, Default)]
pub struct OptimiseArgs {
    /// Output directory.
    pub out: Option<PathBuf>,
    /// Method.
    pub method: Option<MethodChoice>,
    /// Threads (default: all cores).
    pub threads: Option<usize>,
    /// Seed.
    pub seed: Option<u64>,
    /// Flight budget.
    pub max_evaluations: Option<usize>,
    /// `--set` overrides.
    pub sets: Vec<String>,
}

/// The problem's `optimise` section (typed and checked when the problem was read).
pub(super) fn optimise_spec(name: &str, problem: &Problem) -> Result<OptimiseSpec, CommandError> {
    problem.optimise.clone().ok_or_else(|| {
        CommandError::Input(format!(
            "{name}: `optimise`: missing; allowed: an object with variables, objective and constraints (docs/problem-format.md)"
        ))
    })
}

/// An optimisation checked and ready to run: what `ascent optimise` and the Python package
/// share.
pub struct OptimiseJob {
    /// The problem's name in messages.
    pub name: String,
    /// The problem's `optimise` section.
    pub spec: OptimiseSpec,
    /// The design problem.
    pub design: DesignProblem,
    /// The `--set` overrides, as recorded.
    pub overrides: Vec<Setting>,
    /// The method.
    pub method: MethodChoice,
    /// The swarm's seed.
    pub seed: u64,
    /// The flight budget.
    pub budget: usize,
}

impl OptimiseJob {
    /// Check the problem's section and its quantities (on a flight of the file's design).
    pub fn new(
        source: Arc<Source>,
        problem: &Problem,
        value: Value,
        overrides: &[(String, f64)],
        args: &OptimiseArgs,
    ) -> Result<Self, CommandError> {
        let name = source.name().to_string();
        let spec = optimise_spec(&name, problem)?;
        let invalid = |issues| {
            CommandError::from(ProblemError::Invalid {
                file: name.clone(),
                issues,
            })
        };
        let design = DesignProblem::new(value, source, &spec).map_err(invalid)?;
        let (_, summary0, v0) = design
            .fly(&design.file_values(), 1.0, false)
            .map_err(|e| CommandError::Input(format!("{name}: the file's design: {e}")))?;
        let missing = design.check_quantities(&summary0, &v0);
        if !missing.is_empty() {
            return Err(invalid(missing));
        }
        Ok(OptimiseJob {
            method: args.method.unwrap_or(spec.method),
            seed: args.seed.unwrap_or(spec.seed),
            budget: args.max_evaluations.unwrap_or(spec.max_evaluations),
            name,
            spec,
            design,
            overrides: settings(overrides),
        })
    }

    /// Run the methods on `pool`, then verify a chance-constrained optimum (unless stopped):
    /// the outcome. `stop` ends the run at its next step with the best point.
    pub fn run(
        &mut self,
        pool: &rayon::ThreadPool,
        stop: Option<&'static AtomicBool>,
    ) -> Result<Outcome, CommandError> {
        let (spec, method, seed, budget) = (&self.spec, self.method, self.seed, self.budget);
        let design = &mut self.design;
        let mut outcome = pool.install(|| run::run(design, spec, method, seed, budget, stop));
        outcome.optimum.overrides.clone_from(&self.overrides);
        let stopped = stop.is_some_and(|s| s.load(Ordering::SeqCst));
        if !(outcome.interrupted || stopped) {
            self.verify_chance(pool, stop, &mut outcome)?;
        }
        Ok(outcome)
    }

    /// A chance-constrained optimum's verification: an independent Monte Carlo (its own seed
    /// and sample count) of the optimum's problem; the optimum is `unverified` when the lower
    /// bound of the share meeting the requirements falls short of the required one.
    fn verify_chance(
        &self,
        pool: &rayon::ThreadPool,
        stop: Option<&'static AtomicBool>,
        outcome: &mut Outcome,
    ) -> Result<(), CommandError> {
        let Some(ch) = &self.spec.chance else {
            return Ok(());
        };
        let record = pool
            .install(|| crate::optimise::run::verify_chance(&self.design, &outcome.x, ch, stop))
            .map_err(CommandError::Run)?;
        let Some(record) = record else {
            return Ok(());
        };
        let passed = record.passed;
        crate::optimise::run::apply_verification(&mut outcome.optimum, record);
        if !passed {
            outcome.success = false;
        }
        Ok(())
    }

    /// The optimum's problem (its JSON).
    pub fn optimised_problem(&self, outcome: &Outcome) -> Result<(Problem, Value), CommandError> {
        self.design
            .problem_at(&outcome.x)
            .map_err(CommandError::Run)
    }

    /// The record, the history, the optimised problem and the optimum's flight: every file
    /// `ascent optimise` writes, with the summary and the optimum's flight.
    pub fn outputs(
        &self,
        outcome: &Outcome,
    ) -> Result<(OutputSet, Summary, FlightRecord), CommandError> {
        let (p_opt, v_opt) = self.optimised_problem(outcome)?;
        let flight = flight::fly_with(&p_opt, &FlyOptions::default())
            .map_err(|e| CommandError::Run(e.to_string()))?;
        let section = html::section("Optimum", &optimum_rows(&outcome.optimum));
        let record = FlightRecord {
            name: p_opt.name.clone(),
            sha: problem_sha256(&v_opt),
            overrides: self.overrides.clone(),
            // The optimum's own warnings (a design variable may have moved a figure out of
            // bounds).
            warnings: crate::flight::plausible::warnings(&p_opt, &flight.model),
            defaults: crate::flight::plausible::defaults_in_force(&p_opt),
            flight,
        };
        let (mut outputs, s) = flight_outputs(
            &record.name,
            &record.flight,
            &record.sha,
            &record.overrides,
            &section,
            &[
                ("optimum.json", "the optimiser's record: status and why, design, constraints, KKT, noise, verification"),
                ("history.csv", "one row per SQP iterate"),
                ("problem_optimised.json", "the problem with the optimum applied (runs with ascent simulate)"),
            ],
            (&record.warnings, &record.defaults),
        )?;
        outputs.add(
            "optimum.json",
            report::json_bytes(&outcome.optimum).map_err(|e| encode_error(&e))?,
        );
        outputs.add(
            "history.csv",
            tables::csv_bytes(&outcome.history).map_err(|e| encode_error(&e))?,
        );
        outputs.add(
            "problem_optimised.json",
            report::json_bytes(&v_opt).map_err(|e| encode_error(&e))?,
        );
        Ok((outputs, s, record))
    }
}

/// Everything checked before the run.
struct Prepared {
    job: OptimiseJob,
    dir: PathBuf,
    pool: rayon::ThreadPool,
}

/// Read and check the problem, its section, its quantities (on a flight of the file's design)
/// and the output directory.
fn prepare(file: &Path, args: &OptimiseArgs) -> Result<Prepared, CommandError> {
    let overrides = parse_sets(&args.sets)?;
    let source = Source::file(file);
    let (problem, value) = problem::load_from(&source, file, &overrides)?;
    super::plausibility(file, &problem)?;
    // The section first: a problem without one is refused before anything else.
    optimise_spec(&file.display().to_string(), &problem)?;
    let pool = thread_pool(args.threads)?;
    let job = OptimiseJob::new(source, &problem, value, &overrides, args)?;
    let dir = prepare_out(
        &args
            .out
            .clone()
            .unwrap_or_else(|| default_out_dir(file, "optimise")),
    )?;
    Ok(Prepared { job, dir, pool })
}

/// Run the methods with a progress bar and Ctrl-C, and verify; the outcome and its wall time.
fn run_optimiser(p: &mut Prepared) -> Result<(Outcome, f64), CommandError> {
    let job = &mut p.job;
    let bar = progress_bar(job.budget as u64, "flights of the budget");
    job.design.set_progress(bar.clone());
    catch_interrupt();
    // The signal a script (or a test) can wait for: the work has begun, Ctrl-C now keeps it.
    bar.suspend(|| {
        eprintln!(
            "{}: optimising {} variables under {} constraints (up to {} flights); Ctrl-C stops and keeps the best point",
            job.name,
            job.spec.variables.len(),
            job.spec.constraints.len(),
            job.budget
        )
    });
    let started = std::time::Instant::now();
    let outcome = job.run(&p.pool, Some(&INTERRUPTED));
    end_bar(&bar);
    Ok((outcome?, started.elapsed().as_secs_f64()))
}

/// The verification Monte Carlo in words.
fn chance_line(c: &crate::optimise::run::ChanceRecord) -> String {
    format!(
        "independent Monte Carlo: {:.1} % of {} flights (seed {}; Wilson 95 % {:.1}-{:.1} %) meet {}; required {:.0} %: {}",
        100.0 * c.probability,
        c.samples,
        c.seed,
        100.0 * c.wilson_low_95,
        100.0 * c.wilson_high_95,
        c.requirements.join(" and "),
        100.0 * c.required,
        if c.passed { "passed" } else { "FAILED" }
    )
}

/// The optimum as rows for the report: status and why, design against bounds, constraints.
pub fn optimum_rows(o: &Optimum) -> Vec<(String, String)> {
    let mut rows = vec![
        (
            "status".to_string(),
            format!(
                "{} ({})",
                o.status,
                if o.verified {
                    "verified"
                } else {
                    "not verified"
                }
            ),
        ),
        ("why".into(), o.reason.clone()),
        (
            "method".into(),
            format!(
                "{}, {} iterations, {} flights, seed {}",
                o.method, o.iterations, o.evaluations, o.seed
            ),
        ),
        (
            format!("objective ({})", o.objective.kind),
            format!(
                "{} {}",
                number(o.objective.value),
                o.objective.quantity.clone().unwrap_or_default()
            ),
        ),
    ];
    if let Some(c) = &o.chance {
        rows.push(("chance verification".into(), chance_line(c)));
    }
    for b in &o.bounds {
        let range = format!("{} to {}", number(b.lower), number(b.upper));
        rows.push((
            b.path.clone(),
            match b.active.as_deref() {
                Some(side) => format!(
                    "{} ON ITS {} BOUND ({range})",
                    number(b.value),
                    side.to_uppercase()
                ),
                None => format!("{} ({range})", number(b.value)),
            },
        ));
    }
    for c in &o.constraints {
        rows.push((
            format!("{} {} {}", c.quantity, c.op.symbol(), number(c.bound)),
            format!(
                "{} ({}; multiplier {:.3e})",
                number(c.value),
                if c.satisfied {
                    "met within the constraint tolerance"
                } else {
                    "VIOLATED"
                },
                c.multiplier
            ),
        ));
    }
    for s in &o.overrides {
        rows.push((format!("--set {}", s.path), number(s.value)));
    }
    rows
}

/// The console's account of the run.
fn console(p: &Prepared, o: &Optimum, s: &Summary, wall: f64) -> String {
    let mut text = vec![format!(
        "{}: {} ({}verified), {} iterations, {} flights, {wall:.3} s on {} threads",
        s.name,
        o.status,
        if o.verified { "" } else { "not " },
        o.iterations,
        o.evaluations,
        p.pool.current_num_threads()
    )];
    text.push(format!("  why: {}", o.reason));
    text.push(format!(
        "  objective ({}) = {}",
        o.objective.kind, o.objective.value
    ));
    if let Some(c) = &o.chance {
        text.push(format!("  {}", chance_line(c)));
    }
    for b in &o.bounds {
        text.push(format!(
            "  {} = {}{}",
            b.path,
            b.value,
            match b.active.as_deref() {
                Some(side) => format!(
                    "  ON ITS {} BOUND ({} to {})",
                    side.to_uppercase(),
                    b.lower,
                    b.upper
                ),
                None => String::new(),
            }
        ));
    }
    for c in &o.constraints {
        text.push(format!(
            "  {} = {} ({} {}){}",
            c.quantity,
            c.value,
            c.op.symbol(),
            c.bound,
            if c.satisfied { "" } else { "  VIOLATED" }
        ));
    }
    text.push(human_summary(s));
    text.push(format!("  outputs in {}", p.dir.display()));
    text.join("\n")
}

/// `ascent optimise`: returns the human summary and the exit code (0 converged and verified, 1
/// not, 130 interrupted; 2 and 3 as errors).
pub fn optimise(file: &Path, args: &OptimiseArgs) -> Result<(String, i32), CommandError> {
    let mut p = prepare(file, args)?;
    let (outcome, wall) = run_optimiser(&mut p)?;
    let (outputs, s, _) = p.job.outputs(&outcome)?;
    commit(outputs, &p.dir)?;
    let code = if outcome.interrupted || interrupted() {
        EXIT_INTERRUPTED
    } else if outcome.success {
        0
    } else {
        EXIT_NOT_A_SUCCESS
    };
    Ok((console(&p, &outcome.optimum, &s, wall), code))
}
