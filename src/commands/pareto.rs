//! `ascent pareto`: sweep one input, re-optimising the rest at each point.

use super::optimise::optimise_spec;
use super::{
    catch_interrupt, commit, default_out_dir, encode_error, end_bar, interrupted, parse_sets,
    prepare_out, progress_bar, thread_pool, CommandError, EXIT_INTERRUPTED, EXIT_NOT_A_SUCCESS,
    INTERRUPTED,
};
use crate::optimise::design::DesignProblem;
use crate::optimise::spec::OptimiseSpec;
use crate::pareto::{self, Point, SweepSpec};
use crate::problem::{self, ProblemError, Source};
use crate::report::plots::{self, SweepPoint};
use crate::report::{number, OutputSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Options of `ascent pareto`.
#[derive(Debug, Clone, Default)]
pub struct ParetoArgs {
    /// `PATH=FROM:TO:COUNT` (default: the problem's `pareto` section).
    pub sweep: Option<String>,
    /// Output directory.
    pub out: Option<PathBuf>,
    /// Threads.
    pub threads: Option<usize>,
    /// `--set` overrides.
    pub sets: Vec<String>,
    /// Optimise every point from its own start (no warm-started chains).
    pub independent: bool,
    /// `K/N`: the points i with i mod N = K only, independently, into their shard file.
    pub shard: Option<String>,
}

/// What a sweep's outputs are written from (a shard file carries it).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepPlan {
    /// The problem as named on the command line.
    pub name: String,
    /// The optimisation.
    pub spec: OptimiseSpec,
    /// The sweep.
    pub sweep: SweepSpec,
    /// Independent mode.
    pub independent: bool,
}

/// Write a sweep's outputs (its points in index order, the front marked) into `dir`: what
/// `ascent pareto` writes and what `ascent merge` writes from the shards.
pub(super) fn write_sweep(
    plan: &SweepPlan,
    points: &[Point],
    dir: &Path,
) -> Result<(), CommandError> {
    commit(sweep_outputs(plan, points)?, dir)
}

/// A sweep's files (its points in index order, the front marked).
pub fn sweep_outputs(plan: &SweepPlan, points: &[Point]) -> Result<OutputSet, CommandError> {
    let (name, spec, sweep) = (&plan.name, &plan.spec, &plan.sweep);
    let fig = figure(name, spec, sweep, points);
    let mut outputs = OutputSet::new();
    outputs.add("pareto.csv", csv_bytes(spec, sweep, points)?);
    super::add_figure(&mut outputs, "pareto", &fig)?;
    outputs.add(
        "pareto.md",
        markdown(name, spec, sweep, points, plan.independent).into_bytes(),
    );
    if let Some(fig) = probability_figure(name, spec, points) {
        super::add_figure(&mut outputs, "payload_probability", &fig)?;
    }
    Ok(outputs)
}

/// A sweep's `pareto.csv`.
pub fn sweep_csv(plan: &SweepPlan, points: &[Point]) -> Result<Vec<u8>, CommandError> {
    csv_bytes(&plan.spec, &plan.sweep, points)
}

/// The plot a launch team shows a customer, for a sweep of chance-constrained optima: each
/// point's objective (the payload) against the share of its independent Monte Carlo's flights
/// in the planned orbit (meeting the requirements) and in any lasting orbit. `None` without
/// verifications.
fn probability_figure(name: &str, spec: &OptimiseSpec, points: &[Point]) -> Option<plots::Figure> {
    spec.chance.as_ref()?;
    let objective = objective_name(spec);
    let with: Vec<(&Point, &crate::optimise::run::ChanceRecord)> = points
        .iter()
        .filter_map(|p| p.optimum.chance.as_ref().map(|c| (p, c)))
        .filter(|(p, _)| p.optimum.objective.value.is_finite())
        .collect();
    if with.is_empty() {
        return None;
    }
    let series =
        |label: &str, colour, f: &dyn Fn(&crate::optimise::run::ChanceRecord) -> Option<f64>| {
            plots::Series {
                label: label.into(),
                points: with
                    .iter()
                    .filter_map(|(p, c)| f(c).map(|x| (100.0 * x, p.optimum.objective.value)))
                    .collect(),
                scatter: false,
                colour,
            }
        };
    let flights = with[0].1.samples;
    let panel = plots::Panel {
        title: format!(
            "each point a chance-constrained optimum, measured on {flights} independent flights"
        ),
        x_label: "probability [%]".into(),
        y_label: plots::quantity_axis(&objective, 0.0).0,
        series: [
            series("planned orbit (requirements met)", 0, &|c| {
                Some(c.probability)
            }),
            series("its lower 95 % bound", 2, &|c| Some(c.wilson_low_95)),
            series("any lasting orbit", 1, &|c| {
                c.in_orbit.as_ref().map(|p| p.estimate)
            }),
        ]
        .into_iter()
        .filter(|s| !s.points.is_empty())
        .collect(),
        markers: Vec::new(),
        log_x: false,
        aspect: None,
    };
    Some(plots::Figure {
        title: format!(
            "{name}: {} against the probability of the orbit",
            plots::quantity_axis(&objective, 0.0)
                .0
                .rsplit_once(" [")
                .map_or(objective.clone(), |(w, _)| w.to_string())
        ),
        panels: vec![panel],
        columns: 1,
        size: (1000, 650),
    })
}

/// The sweep of the command line (checked against the problem) or of the file.
fn sweep_of(
    name: &str,
    args: &ParetoArgs,
    source: &Source,
    typed: &problem::Problem,
    value: &serde_json::Value,
) -> Result<SweepSpec, CommandError> {
    match (&args.sweep, &typed.pareto) {
        (Some(s), _) => {
            let sweep = SweepSpec::parse(s).map_err(CommandError::Input)?;
            let retype = |v: &serde_json::Value| source.physical_issues(v);
            let issues = problem::study::check_sweep(&sweep, value, typed, &retype, "--sweep");
            if issues.is_empty() {
                Ok(sweep)
            } else {
                Err(ProblemError::Invalid {
                    file: name.to_string(),
                    issues,
                }
                .into())
            }
        }
        (None, Some(p)) => Ok(p.clone()),
        (None, None) => Err(CommandError::Input(format!(
            "{name}: no sweep: give --sweep PATH=FROM:TO:COUNT or a `pareto` section"
        ))),
    }
}

/// The objective's name as the files show it.
fn objective_name(spec: &OptimiseSpec) -> String {
    match (&spec.objective.maximise, &spec.objective.minimise) {
        (Some(q), _) | (_, Some(q)) => q.clone(),
        _ => "sum of squared residuals".into(),
    }
}

/// pareto.csv: one row per point; the objective and design only where the point verified.
fn csv_bytes(
    spec: &OptimiseSpec,
    sweep: &SweepSpec,
    points: &[Point],
) -> Result<Vec<u8>, CommandError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let free: Vec<&str> = spec
        .variables
        .iter()
        .filter(|v| v.path != sweep.path)
        .map(|v| v.path.as_str())
        .collect();
    let mut header = vec![sweep.path.clone(), objective_name(spec)];
    header.extend(free.iter().map(|s| s.to_string()));
    for c in &spec.constraints {
        header.push(c.quantity.clone());
        header.push(format!("{}_multiplier", c.quantity));
    }
    if spec.chance.is_some() {
        header.extend(
            [
                "verification_probability",
                "verification_wilson_low_95",
                "verification_wilson_high_95",
                "verification_in_orbit_probability",
            ]
            .map(String::from),
        );
    }
    header.extend(
        [
            "status",
            "verified",
            "non_dominated",
            "start",
            "attempts",
            "flights",
        ]
        .map(String::from),
    );
    w.write_record(&header).map_err(|e| encode_error(&e))?;
    for p in points {
        let o = &p.optimum;
        let shown = |x: f64| if p.ok() { x.to_string() } else { String::new() };
        let mut row = vec![p.value.to_string(), shown(o.objective.value)];
        row.extend(
            free.iter()
                .map(|path| o.design.get(*path).map_or(String::new(), |x| shown(*x))),
        );
        for c in &o.constraints {
            row.push(shown(c.value));
            row.push(shown(c.multiplier));
        }
        if spec.chance.is_some() {
            // The verification is shown for every point that had one (an unverified optimum is
            // still a design whose probability was measured).
            let c = o.chance.as_ref();
            let cell = |f: &dyn Fn(&crate::optimise::run::ChanceRecord) -> Option<f64>| {
                c.and_then(f).map_or(String::new(), |x| x.to_string())
            };
            row.push(cell(&|c| Some(c.probability)));
            row.push(cell(&|c| Some(c.wilson_low_95)));
            row.push(cell(&|c| Some(c.wilson_high_95)));
            row.push(cell(&|c| c.in_orbit.as_ref().map(|p| p.estimate)));
        }
        row.extend([
            o.status.to_string(),
            o.verified.to_string(),
            p.non_dominated.to_string(),
            p.start.clone(),
            p.attempts.join("; "),
            o.evaluations.to_string(),
        ]);
        w.write_record(&row).map_err(|e| encode_error(&e))?;
    }
    w.into_inner().map_err(|e| encode_error(&e))
}

/// pareto.md: the table and the picture.
fn markdown(
    name: &str,
    spec: &OptimiseSpec,
    sweep: &SweepSpec,
    points: &[Point],
    independent: bool,
) -> String {
    let objective = objective_name(spec);
    let method = if independent {
        "each optimised from the file's own start (swarm, then SQP: the independent mode, whose points depend on their index alone)"
    } else {
        "warm-started from the neighbour, restarted globally where that failed, then repaired from converged neighbours, and each kept at the best optimum from either neighbour's and the problem's start"
    };
    let mut md = format!(
        "# Pareto sweep: {objective} against {}\n\nProblem `{name}`; {} points from {} to {}, every other design variable re-optimised at each ({method}). {} of {} converged and verified; a point without a verified optimum has no objective.\n\n![Pareto front](pareto.png)\n\n| {} | {objective} | status | non-dominated | start or attempts |\n|---|---|---|---|---|\n",
        sweep.path,
        sweep.count,
        sweep.from,
        sweep.to,
        points.iter().filter(|p| p.ok()).count(),
        points.len(),
        sweep.path,
    );
    for p in points {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            number(p.value),
            if p.ok() {
                number(p.optimum.objective.value)
            } else {
                "-".into()
            },
            p.optimum.status,
            if p.non_dominated { "yes" } else { "" },
            if p.ok() {
                p.start.clone()
            } else {
                p.attempts.join("; ")
            }
        ));
    }
    md
}

/// The figure's points: an objective only where the point verified.
fn figure(name: &str, spec: &OptimiseSpec, sweep: &SweepSpec, points: &[Point]) -> plots::Figure {
    let objective = objective_name(spec);
    let sweep_points: Vec<SweepPoint> = points
        .iter()
        .map(|p| SweepPoint {
            swept: p.value,
            objective: p.ok().then_some(p.optimum.objective.value),
            non_dominated: p.non_dominated,
        })
        .collect();
    // The quantities' words in the title (their units are on the axes).
    let words = |q: &str| {
        let label = plots::quantity_axis(q, 0.0).0;
        label
            .rsplit_once(" [")
            .map_or(label.clone(), |(w, _)| w.to_string())
    };
    plots::pareto_figure(
        &format!(
            "{name}: {} against {}",
            words(&objective),
            words(&sweep.path)
        ),
        &sweep.path,
        &objective,
        spec.objective.maximise.is_some(),
        &sweep_points,
    )
}

/// The console's account: the best point, and every point without a verified optimum and why.
fn console(
    name: &str,
    spec: &OptimiseSpec,
    sweep: &SweepSpec,
    points: &[Point],
    wall: f64,
    threads: usize,
    dir: &Path,
) -> String {
    let objective = objective_name(spec);
    let ok = points.iter().filter(|p| p.ok()).count();
    let maximise = spec.objective.maximise.is_some();
    let best = points.iter().filter(|p| p.ok()).max_by(|a, b| {
        let (x, y) = (a.optimum.objective.value, b.optimum.objective.value);
        if maximise {
            x.total_cmp(&y)
        } else {
            y.total_cmp(&x)
        }
    });
    let mut lines = vec![format!(
        "{name}: {ok} of {} points converged and verified in {wall:.1} s on {threads} threads{}",
        points.len(),
        best.map_or(String::new(), |b| format!(
            "; best {objective} {} at {} = {}",
            number(b.optimum.objective.value),
            sweep.path,
            number(b.value)
        ))
    )];
    for p in points.iter().filter(|p| !p.ok()) {
        lines.push(format!(
            "  {} = {}: {} ({}): {}",
            sweep.path,
            number(p.value),
            p.optimum.status,
            p.attempts.join("; "),
            p.optimum.reason
        ));
    }
    lines.push(format!("  outputs in {}", dir.display()));
    lines.join("\n")
}

/// `ascent pareto`: returns the human summary and the exit code: 0 when the sweep completed
/// with at least one verified point (infeasible points are a result of a trade study, named on
/// the console and in the files), 1 when no point verified, 130 when interrupted.
pub fn pareto(file: &Path, args: &ParetoArgs) -> Result<(String, i32), CommandError> {
    let name = file.display().to_string();
    let overrides = parse_sets(&args.sets)?;
    let source = Source::file(file);
    let (typed, value) = problem::load_from(&source, file, &overrides)?;
    super::plausibility(file, &typed)?;
    let shard = args
        .shard
        .as_deref()
        .map(crate::batch::Shard::parse)
        .transpose()
        .map_err(CommandError::Input)?;
    let job = ParetoJob::new(source, &typed, value, args)?;
    let pool = thread_pool(args.threads)?;
    let dir = prepare_out(&args.out.clone().unwrap_or_else(|| match args.shard {
        Some(_) => default_out_dir(file, "pareto").join("shards"),
        None => default_out_dir(file, "pareto"),
    }))?;
    let sweep = &job.plan.sweep;
    let bar = progress_bar(sweep.count as u64, "points");
    catch_interrupt();
    bar.suspend(|| {
        eprintln!(
            "{name}: sweeping {} over {} points from {} to {}; Ctrl-C stops and keeps the points done",
            sweep.path, sweep.count, sweep.from, sweep.to
        )
    });
    let started = std::time::Instant::now();
    let tick = || bar.inc(1);
    let indexed = job.run(&pool, shard, &tick, Some(&INTERRUPTED))?;
    end_bar(&bar);
    let wall = started.elapsed().as_secs_f64();
    let plan = &job.plan;
    if let Some(shard) = shard {
        let sha = super::problem_sha256(&job.value);
        let run = crate::batch::RunId {
            kind: "pareto".into(),
            problem_sha256: sha,
            ascent_version: env!("CARGO_PKG_VERSION").into(),
            seed: plan.spec.seed,
            total: plan.sweep.count,
            shard_count: shard.count,
        };
        return super::write_shard(&name, run, shard, plan, indexed, ("points", wall), &dir);
    }
    let points = job.points(indexed);
    write_sweep(plan, &points, &dir)?;
    let ok = points.iter().filter(|p| p.ok()).count();
    let code = if interrupted() {
        EXIT_INTERRUPTED
    } else if ok == 0 {
        EXIT_NOT_A_SUCCESS
    } else {
        0
    };
    Ok((
        console(
            &name,
            &plan.spec,
            &plan.sweep,
            &points,
            wall,
            pool.current_num_threads(),
            &dir,
        ),
        code,
    ))
}

/// A sweep checked and ready to run: what `ascent pareto` and the Python package share.
pub struct ParetoJob {
    /// What its outputs are written from.
    pub plan: SweepPlan,
    /// The problem's JSON.
    pub value: serde_json::Value,
    source: Arc<Source>,
}

impl ParetoJob {
    /// Check the problem's section, the sweep (it must change something) and the design.
    /// A shard is always independent.
    pub fn new(
        source: Arc<Source>,
        typed: &problem::Problem,
        value: serde_json::Value,
        args: &ParetoArgs,
    ) -> Result<Self, CommandError> {
        let name = source.name().to_string();
        let spec = optimise_spec(&name, typed)?;
        let sweep = sweep_of(&name, args, &source, typed, &value)?;
        let invalid = |issues| {
            CommandError::from(ProblemError::Invalid {
                file: name.clone(),
                issues,
            })
        };
        pareto::sweep_changes_something(&value, &source, &sweep).map_err(invalid)?;
        DesignProblem::new(value.clone(), source.clone(), &spec).map_err(invalid)?;
        Ok(ParetoJob {
            plan: SweepPlan {
                name,
                spec,
                sweep,
                independent: args.independent || args.shard.is_some(),
            },
            value,
            source,
        })
    }

    /// Sweep the points (of `shard` only, when given) on `pool`, calling `tick` after each;
    /// `stop` ends the sweep with the points done. The points with their indices.
    pub fn run(
        &self,
        pool: &rayon::ThreadPool,
        shard: Option<crate::batch::Shard>,
        tick: &(dyn Fn() + Sync),
        stop: Option<&'static std::sync::atomic::AtomicBool>,
    ) -> Result<Vec<(usize, Point)>, CommandError> {
        let (value, source, plan) = (&self.value, &self.source, &self.plan);
        pool.install(|| {
            if plan.independent {
                let part = shard.unwrap_or(crate::batch::Shard::WHOLE);
                pareto::sweep_independent(value, source, &plan.spec, &plan.sweep, part, tick, stop)
            } else {
                pareto::sweep(value, source, &plan.spec, &plan.sweep, tick, stop)
                    .map(|p| p.into_iter().enumerate().collect())
            }
        })
        .map_err(|issues| {
            CommandError::from(ProblemError::Invalid {
                file: plan.name.clone(),
                issues,
            })
        })
    }

    /// The points of a whole sweep in index order, the front marked.
    pub fn points(&self, indexed: Vec<(usize, Point)>) -> Vec<Point> {
        let mut points: Vec<Point> = indexed.into_iter().map(|(_, p)| p).collect();
        if self.plan.independent {
            pareto::mark_front(&mut points, self.plan.sweep.prefer);
        }
        points
    }
}
