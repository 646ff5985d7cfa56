//! The command-line commands as library functions: `main.rs` parses arguments and calls these.

use crate::atmosphere::{Atmosphere, AtmosphereKind, AtmosphereModel};
use crate::flight::summary;
use crate::flight::{self, FlyOptions};
use crate::problem::{self, ProblemError, Source};
use crate::report::{self, tables, OutputSet};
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
    extra_html: &str,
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
    if !flight.tracker.samples.is_empty() {
        use crate::report::plots;
        let figures = [
            (
                "flight",
                plots::flight_figure(name, flight),
                "Characteristic curves, ground track and the altitude profile with the events",
            ),
            (
                "atmosphere",
                plots::atmosphere_figure(name, flight),
                "The atmosphere along the flight",
            ),
            (
                "launcher",
                plots::launcher_figure(name, flight),
                "The launcher: thrust, mass, Mach number, drag",
            ),
        ];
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
        out.add(
            "ground_track.kml",
            crate::report::kml::kml(name, flight).into_bytes(),
        );
        let list: Vec<(String, &str)> = figures
            .iter()
            .map(|(f, _, c)| (format!("{f}.svg"), *c))
            .collect();
        let refs: Vec<(&str, &str)> = list.iter().map(|(f, c)| (f.as_str(), *c)).collect();
        out.add(
            "report.html",
            crate::report::html::report(&s, &refs, extra_html).into_bytes(),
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
    let (outputs, s) = flight_outputs(&problem.name, &flight, &sha, "")?;
    // One schema for every command: the optimiser's quantities must name what a flight gives.
    if let Some(spec) = &problem.optimise {
        let source = Source::file(file);
        let invalid = |issues| {
            CommandError::from(ProblemError::Invalid {
                file: file.display().to_string(),
                issues,
            })
        };
        let design = crate::optimise::design::DesignProblem::new(value.clone(), source, spec)
            .map_err(invalid)?;
        let missing = design.check_quantities(&s, &value);
        if !missing.is_empty() {
            return Err(invalid(missing));
        }
    }
    let dir = out_dir.map_or_else(|| default_out_dir(file), Path::to_path_buf);
    outputs
        .commit(&dir)
        .map_err(|e| CommandError::Run(format!("cannot write {}: {e}", dir.display())))?;
    Ok((
        format!("{}\n  outputs in {}", human_summary(&s), dir.display()),
        flight.status.is_success(),
    ))
}

/// Options of `ascent optimise` given on the command line (each overrides the file).
#[derive(Debug, Clone, Default)]
pub struct OptimiseArgs {
    /// Output directory.
    pub out: Option<PathBuf>,
    /// Method.
    pub method: Option<crate::optimise::spec::MethodChoice>,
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
fn optimise_spec(
    name: &str,
    problem: &crate::problem::Problem,
) -> Result<crate::optimise::spec::OptimiseSpec, CommandError> {
    problem.optimise.clone().ok_or_else(|| {
        CommandError::Input(format!(
            "{name}: `optimise`: missing; allowed: an object with variables, objective and constraints (docs/problem-format.md)"
        ))
    })
}

/// A rayon pool of `threads` threads (default: one per core).
fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, CommandError> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        if t == 0 || t > 1024 {
            return Err(CommandError::Input(format!(
                "--threads: found {t}; allowed: 1 to 1024"
            )));
        }
        builder = builder.num_threads(t);
    }
    builder
        .build()
        .map_err(|e| CommandError::Run(format!("cannot start threads: {e}")))
}

/// Set by Ctrl-C: the optimiser stops at its next iteration and writes what it has.
pub static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// `ascent optimise`: returns the human summary and the exit code (0 converged and verified, 1 not,
/// 130 interrupted).
pub fn optimise(file: &Path, args: &OptimiseArgs) -> Result<(String, i32), CommandError> {
    use crate::optimise::{design::DesignProblem, run};
    let name = file.display().to_string();
    let overrides = parse_sets(&args.sets)?;
    let source = Source::file(file);
    let (problem, value) = problem::load_from(&source, file, &overrides)?;
    let spec = optimise_spec(&name, &problem)?;
    let pool = thread_pool(args.threads)?;
    let invalid = |issues| {
        CommandError::from(ProblemError::Invalid {
            file: name.clone(),
            issues,
        })
    };
    let design = DesignProblem::new(value.clone(), source.clone(), &spec).map_err(invalid)?;
    // Every quantity named must exist in a flight's summary (or the problem).
    let start = design.file_values();
    let (flight0, summary0, v0) = design
        .fly(&start, 1.0, false)
        .map_err(|e| CommandError::Input(format!("{name}: the file's design: {e}")))?;
    let missing = design.check_quantities(&summary0, &v0);
    if !missing.is_empty() {
        return Err(invalid(missing));
    }
    drop(flight0);
    let _ = problem;
    let method = args.method.unwrap_or(spec.method);
    let seed = args.seed.unwrap_or(spec.seed);
    let budget = args.max_evaluations.unwrap_or(spec.max_evaluations);
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(budget as u64),
        indicatif::ProgressDrawTarget::stderr(),
    );
    let mut design = design.with_progress(bar.clone());
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst));
    // The signal a script (or a test) can wait for: the work has begun, Ctrl-C now keeps it.
    bar.suspend(|| {
        eprintln!(
            "{name}: optimising {} variables under {} constraints (up to {budget} flights); Ctrl-C stops and keeps the best point",
            spec.variables.len(),
            spec.constraints.len()
        )
    });
    let started = std::time::Instant::now();
    let mut outcome =
        pool.install(|| run::run(&mut design, &spec, method, seed, budget, Some(&INTERRUPTED)));
    bar.finish_and_clear();
    outcome.optimum.run.wall_time_s = started.elapsed().as_secs_f64();
    outcome.optimum.run.threads = pool.current_num_threads();

    // Outputs: the record, the history, the optimised problem and the optimum's flight.
    let (p_opt, v_opt) = design.problem_at(&outcome.x).map_err(CommandError::Run)?;
    let flight = flight::fly_with(&p_opt, &FlyOptions::default())
        .map_err(|e| CommandError::Run(e.to_string()))?;
    let sha = problem_sha256(&v_opt);
    let (mut outputs, s) = flight_outputs(
        &p_opt.name,
        &flight,
        &sha,
        &crate::report::html::optimum_table(&outcome.optimum),
    )?;
    let enc = |e: &dyn std::fmt::Display| CommandError::Run(format!("cannot encode outputs: {e}"));
    outputs.add(
        "optimum.json",
        report::json_bytes(&outcome.optimum).map_err(|e| enc(&e))?,
    );
    outputs.add(
        "history.csv",
        tables::csv_bytes(&outcome.history).map_err(|e| enc(&e))?,
    );
    outputs.add(
        "problem_optimised.json",
        report::json_bytes(&v_opt).map_err(|e| enc(&e))?,
    );
    let dir = args.out.clone().unwrap_or_else(|| default_out_dir(file));
    outputs
        .commit(&dir)
        .map_err(|e| CommandError::Run(format!("cannot write {}: {e}", dir.display())))?;
    let o = &outcome.optimum;
    let mut text = vec![format!(
        "{}: {} ({}verified), {} iterations, {} flights, {:.3} s on {} threads",
        p_opt.name,
        o.status,
        if o.verified { "" } else { "not " },
        o.iterations,
        o.evaluations,
        o.run.wall_time_s,
        o.run.threads
    )];
    text.push(format!(
        "  objective ({}) = {}",
        o.objective.kind, o.objective.value
    ));
    for b in &o.bounds {
        text.push(format!(
            "  {} = {}{}",
            b.path,
            b.value,
            match b.active {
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
    text.push(human_summary(&s));
    text.push(format!("  outputs in {}", dir.display()));
    let code = if outcome.interrupted {
        130
    } else if outcome.success {
        0
    } else {
        1
    };
    Ok((text.join("\n"), code))
}

/// `ascent gallery`: regenerate the committed outputs of the canonical runs in `results/`:
/// the Aerobee reconstruction, the leo_cubesat optimum and its Pareto sweep of payload against
/// launch elevation, the SS-520-5 flight, the SS-520-4 and two-stage SS-520 checks and the
/// reference orbit.
pub fn gallery() -> Result<(String, i32), CommandError> {
    let mut lines = Vec::new();
    let mut code = 0;
    for name in ["aerobee150a", "leo_cubesat"] {
        let file = PathBuf::from(format!("problems/{name}.json"));
        let (text, c) = optimise(&file, &OptimiseArgs::default())?;
        lines.push(text);
        code = code.max(c);
    }
    let (text, c) = pareto(
        Path::new("problems/leo_cubesat.json"),
        &ParetoArgs::default(),
    )?;
    lines.push(text);
    code = code.max(c);
    for name in ["ss520_5", "ss520_4", "ss520_sounding", "orbit_leo"] {
        let file = PathBuf::from(format!("problems/{name}.json"));
        let (text, ok) = simulate(&file, None, &[])?;
        lines.push(text);
        if !ok {
            code = code.max(1);
        }
    }
    Ok((lines.join("\n\n"), code))
}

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
}

/// `ascent pareto`: sweep one input, re-optimising the rest at each point. Returns the human
/// summary and the exit code (0 when every point converged and verified, 1 otherwise).
pub fn pareto(file: &Path, args: &ParetoArgs) -> Result<(String, i32), CommandError> {
    use crate::pareto::{self, SweepSpec};
    let name = file.display().to_string();
    let overrides = parse_sets(&args.sets)?;
    let source = Source::file(file);
    let (typed, value) = problem::load_from(&source, file, &overrides)?;
    let spec = optimise_spec(&name, &typed)?;
    let invalid = |issues| {
        CommandError::from(ProblemError::Invalid {
            file: name.clone(),
            issues,
        })
    };
    let sweep = match (&args.sweep, &typed.pareto) {
        (Some(s), _) => {
            let sweep = SweepSpec::parse(s).map_err(CommandError::Input)?;
            let retype = |v: &serde_json::Value| source.physical_issues(v);
            let issues = problem::study::check_sweep(&sweep, &value, &typed, &retype, "--sweep");
            if !issues.is_empty() {
                return Err(invalid(issues));
            }
            sweep
        }
        (None, Some(p)) => p.clone(),
        (None, None) => {
            return Err(CommandError::Input(format!(
                "{name}: no sweep: give --sweep PATH=FROM:TO:COUNT or a `pareto` section"
            )))
        }
    };
    crate::optimise::design::DesignProblem::new(value.clone(), source.clone(), &spec)
        .map_err(invalid)?;
    let pool = thread_pool(args.threads)?;
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(sweep.count as u64),
        indicatif::ProgressDrawTarget::stderr(),
    );
    let started = std::time::Instant::now();
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst));
    bar.suspend(|| {
        eprintln!(
            "{name}: sweeping {} over {} points from {} to {}; Ctrl-C stops and keeps the points done",
            sweep.path, sweep.count, sweep.from, sweep.to
        )
    });
    let points = pool
        .install(|| {
            pareto::sweep(
                &value,
                &source,
                &spec,
                &sweep,
                &|| bar.inc(1),
                Some(&INTERRUPTED),
            )
        })
        .map_err(invalid)?;
    let interrupted = INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst);
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();

    // pareto.csv
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec![sweep.path.clone(), "objective".to_string()];
    header.extend(
        spec.variables
            .iter()
            .filter(|v| v.path != sweep.path)
            .map(|v| v.path.clone()),
    );
    for c in &spec.constraints {
        header.push(c.quantity.clone());
        header.push(format!("{}_multiplier", c.quantity));
    }
    header.extend(
        [
            "status",
            "verified",
            "non_dominated",
            "start",
            "evaluations",
        ]
        .map(String::from),
    );
    let enc = |e: &dyn std::fmt::Display| CommandError::Run(format!("cannot encode outputs: {e}"));
    w.write_record(&header).map_err(|e| enc(&e))?;
    for p in &points {
        let o = &p.optimum;
        let mut row = vec![p.value.to_string(), o.objective.value.to_string()];
        row.extend(
            spec.variables
                .iter()
                .filter(|v| v.path != sweep.path)
                .map(|v| {
                    o.design
                        .get(&v.path)
                        .map_or(String::new(), |x| x.to_string())
                }),
        );
        for c in &o.constraints {
            row.push(c.value.to_string());
            row.push(c.multiplier.to_string());
        }
        row.extend([
            o.status.clone(),
            o.verified.to_string(),
            p.non_dominated.to_string(),
            p.start.clone(),
            o.evaluations.to_string(),
        ]);
        w.write_record(&row).map_err(|e| enc(&e))?;
    }
    let csv_bytes = w.into_inner().map_err(|e| enc(&e))?;
    let objective_name = match (&spec.objective.maximise, &spec.objective.minimise) {
        (Some(q), _) => q.clone(),
        (_, Some(q)) => q.clone(),
        _ => "sum of squared residuals".into(),
    };
    let fig = crate::report::plots::pareto_figure(
        &format!("{name}: {objective_name} against {}", sweep.path),
        &sweep.path,
        &objective_name,
        &points,
    );
    let mut outputs = OutputSet::new();
    outputs.add("pareto.csv", csv_bytes);
    outputs.add(
        "pareto.svg",
        crate::report::plots::render_svg(&fig)
            .map_err(|e| enc(&e))?
            .into_bytes(),
    );
    outputs.add(
        "pareto.png",
        crate::report::plots::render_png(&fig).map_err(|e| enc(&e))?,
    );
    let mut md = format!(
        "# Pareto sweep: {objective_name} against {}\n\nProblem `{name}`; {} points from {} to {}, every other design variable re-optimised at each (warm-started from the neighbour, restarted globally where that failed). {} of {} converged and verified; wall time {wall:.1} s.\n\n![Pareto front](pareto.png)\n\n| {} | {objective_name} | status | verified | non-dominated |\n|---|---|---|---|---|\n",
        sweep.path,
        sweep.count,
        sweep.from,
        sweep.to,
        points.iter().filter(|p| p.ok()).count(),
        points.len(),
        sweep.path,
    );
    for p in &points {
        md.push_str(&format!(
            "| {:.4} | {:.4} | {} | {} | {} |\n",
            p.value,
            p.optimum.objective.value,
            p.optimum.status,
            if p.optimum.verified { "yes" } else { "no" },
            if p.non_dominated { "yes" } else { "" }
        ));
    }
    outputs.add("pareto.md", md.into_bytes());
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| default_out_dir(file).join("pareto"));
    outputs
        .commit(&dir)
        .map_err(|e| CommandError::Run(format!("cannot write {}: {e}", dir.display())))?;
    let ok = points.iter().filter(|p| p.ok()).count();
    let best = points.iter().filter(|p| p.ok()).max_by(|a, b| {
        a.optimum
            .objective
            .value
            .total_cmp(&b.optimum.objective.value)
    });
    let text = format!(
        "{name}: {ok} of {} points converged and verified in {wall:.1} s on {} threads{}\n  outputs in {}",
        points.len(),
        pool.current_num_threads(),
        best.map_or(String::new(), |b| format!(
            "; largest {objective_name} {:.4} at {} = {:.4}",
            b.optimum.objective.value, sweep.path, b.value
        )),
        dir.display()
    );
    let code = if interrupted {
        130
    } else if ok == points.len() {
        0
    } else {
        1
    };
    Ok((text, code))
}
