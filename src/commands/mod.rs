//! The command-line commands as library functions: `main.rs` parses arguments and calls these.
//! One file a command; this one holds what they share: errors and exit codes, `--set`, where
//! outputs go (checked before any work), thread pools, progress bars and the interrupt flag.
//!
//! Exit codes, for scripts: 0 the command did what was asked (a flight reached its stop, an
//! optimum converged and verified, a sweep completed with at least one verified point); 1 it ran
//! but the result is not a success (the status and its reason are in the outputs and on the
//! console); 2 bad input (nothing written); 3 the outputs could not be written; 130 interrupted
//! by Ctrl-C (finished work written).

mod aero;
mod atmosphere;
mod gallery;
mod merge;
mod montecarlo;
mod optimise;
mod outputs;
mod pareto;
mod schema;
mod simulate;
mod windweight;

pub use aero::aero;
pub use atmosphere::atmosphere;
pub use gallery::gallery;
pub use merge::merge;
pub use montecarlo::{check_dispersed, montecarlo, MonteCarloArgs, MonteCarloRecord};
pub use optimise::{optimise, OptimiseArgs, OptimiseJob};
pub use outputs::{flight_outputs, human_summary, FlightRecord};
pub use pareto::{pareto, sweep_csv, sweep_outputs, ParetoArgs, ParetoJob, SweepPlan};
pub use schema::schema;
pub use simulate::{fly_problem, simulate};
pub use windweight::{windweight, WindWeightArgs};

use crate::flight::summary::Setting;
use crate::problem::{self, ProblemError};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Exit code: the run completed but its result is not a success.
pub const EXIT_NOT_A_SUCCESS: i32 = 1;
/// Exit code: interrupted by Ctrl-C.
pub const EXIT_INTERRUPTED: i32 = 130;

/// Why a command failed, and the exit code that goes with it.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum CommandError {
    /// Bad input: exit code 2, nothing written.
    #[error("{0}")]
    Input(String),
    /// A problem that cannot be read, typed or validated: bad input (exit code 2), with every
    /// issue kept (the Python package lists them).
    #[error("{0}")]
    Problem(ProblemError),
    /// The run failed after the input was accepted: exit code 1.
    #[error("{0}")]
    Run(String),
    /// The outputs could not be written: exit code 3.
    #[error("{0}")]
    Io(String),
}

impl CommandError {
    /// The process exit code.
    pub fn exit_code(&self) -> i32 {
        match self {
            CommandError::Input(_) | CommandError::Problem(_) => 2,
            CommandError::Run(_) => 1,
            CommandError::Io(_) => 3,
        }
    }
}

impl From<ProblemError> for CommandError {
    fn from(e: ProblemError) -> Self {
        CommandError::Problem(e)
    }
}

/// `--strict`: plausibility warnings are bad input (exit 2, nothing written).
static STRICT: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Make plausibility warnings bad input for the commands that follow (`--strict`).
pub fn set_strict(on: bool) {
    STRICT.store(on, std::sync::atomic::Ordering::Relaxed);
}

/// The plausibility warnings of a loaded problem (see [`crate::flight::plausible`]), printed on
/// the console; under `--strict` they are bad input. A problem whose model cannot be built has
/// none here: the run reports why.
pub fn plausibility(
    file: &Path,
    p: &problem::Problem,
) -> Result<Vec<crate::flight::plausible::Warning>, CommandError> {
    let warnings = plausibility_warnings(p);
    let text: Vec<String> = warnings
        .iter()
        .map(|w| format!("`{}`: {}", w.path, w.message))
        .collect();
    if STRICT.load(std::sync::atomic::Ordering::Relaxed) && !warnings.is_empty() {
        return Err(CommandError::Input(format!(
            "{}: {} plausibility warning(s), refused under --strict:\n  - {}",
            file.display(),
            warnings.len(),
            text.join("\n  - ")
        )));
    }
    for t in &text {
        eprintln!("warning: {}: {t}", file.display());
    }
    // Defaults that act, said where they act (not doubts: `--strict` lets them pass).
    for d in crate::flight::plausible::defaults_in_force(p) {
        eprintln!("note: {}: `{}`: {}", file.display(), d.path, d.message);
    }
    Ok(warnings)
}

/// The plausibility warnings of a loaded problem, unprinted (none when its model cannot be
/// built: the run reports why).
pub fn plausibility_warnings(p: &problem::Problem) -> Vec<crate::flight::plausible::Warning> {
    match crate::flight::model::Model::new(p) {
        Ok((model, _, _)) => crate::flight::plausible::warnings(p, &model),
        Err(_) => Vec::new(),
    }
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

/// The overrides as recorded in the outputs.
pub fn settings(overrides: &[(String, f64)]) -> Vec<Setting> {
    overrides
        .iter()
        .map(|(path, value)| Setting {
            path: path.clone(),
            value: *value,
        })
        .collect()
}

/// Default output directory of a command: `results/<problem file stem>/<command>/`, so that
/// each command's files describe one run of it.
pub fn default_out_dir(problem_file: &Path, command: &str) -> PathBuf {
    let stem = problem_file
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "run".into());
    PathBuf::from("results").join(stem).join(command)
}

/// Make sure the output directory can be written before any work is done: a file is written and
/// removed in it (the directories made for the check are removed again, so that bad input found
/// later still leaves nothing behind). Bad input (exit 2) if it cannot.
pub fn prepare_out(dir: &Path) -> Result<PathBuf, CommandError> {
    let refuse = |e: std::io::Error| {
        CommandError::Input(format!(
            "--out {}: cannot be written ({e}); allowed: a directory this user can write",
            dir.display()
        ))
    };
    // The topmost directory this check creates.
    let mut created = None;
    let mut probe = dir.to_path_buf();
    while !probe.exists() {
        created = Some(probe.clone());
        match probe.parent() {
            Some(p) if !p.as_os_str().is_empty() => probe = p.to_path_buf(),
            _ => break,
        }
    }
    let checked = std::fs::create_dir_all(dir).and_then(|()| {
        tempfile::Builder::new()
            .prefix(".ascent-write-check.")
            .suffix(".tmp")
            .tempfile_in(dir)
            .map(drop)
    });
    if let Some(top) = created {
        let _ = std::fs::remove_dir_all(top);
    }
    checked.map_err(refuse)?;
    Ok(dir.to_path_buf())
}

/// Write a set of outputs into `dir` (exit 3 if that fails now).
pub fn commit(outputs: crate::report::OutputSet, dir: &Path) -> Result<(), CommandError> {
    outputs
        .commit(dir)
        .map(|_| ())
        .map_err(|e| CommandError::Io(format!("cannot write {}: {e}", dir.display())))
}

/// A figure as `<stem>.svg` and `<stem>.png` in `out`.
pub fn add_figure(
    out: &mut crate::report::OutputSet,
    stem: &str,
    fig: &crate::report::plots::Figure,
) -> Result<(), CommandError> {
    use crate::report::plots;
    out.add(
        format!("{stem}.svg"),
        plots::render_svg(fig)
            .map_err(|e| encode_error(&e))?
            .into_bytes(),
    );
    out.add(
        format!("{stem}.png"),
        plots::render_png(fig).map_err(|e| encode_error(&e))?,
    );
    Ok(())
}

/// An encoding failure of an output (exit 1: nothing a user did).
pub fn encode_error(e: &dyn std::fmt::Display) -> CommandError {
    CommandError::Run(format!("cannot encode outputs: {e}"))
}

/// Write a batch command's shard file atomically into `dir` (the whole run's identity, the
/// plan its outputs are written from, and the shard's results) and say so; nothing when
/// interrupted (a partial shard would pass for a whole one). `what` names the results
/// (`samples`, `points`).
pub fn write_shard<P: serde::Serialize, R: serde::Serialize>(
    name: &str,
    run: crate::batch::RunId,
    shard: crate::batch::Shard,
    plan: &P,
    results: Vec<R>,
    (what, wall): (&str, f64),
    dir: &Path,
) -> Result<(String, i32), CommandError> {
    let n = results.len();
    if interrupted() {
        return Ok((
            format!(
                "{name}: shard {}/{} interrupted after {n} {what}; no shard file written (run it again)",
                shard.index, shard.count
            ),
            EXIT_INTERRUPTED,
        ));
    }
    let file = crate::batch::ShardFile {
        run,
        shard_index: shard.index,
        plan,
        results,
    };
    let bytes = crate::report::json_bytes(&file).map_err(|e| encode_error(&e))?;
    let file_name = shard.file_name();
    let path = crate::report::write_atomic(dir, &file_name, &bytes)
        .map_err(|e| CommandError::Io(format!("{}: {e}", dir.join(&file_name).display())))?;
    Ok((
        format!(
            "{name}: shard {}/{}: {n} {what} in {wall:.2} s, written to {}",
            shard.index,
            shard.count,
            path.display()
        ),
        0,
    ))
}

/// SHA-256 of a problem's canonical JSON (sorted keys, compact).
pub fn problem_sha256(value: &serde_json::Value) -> String {
    let bytes = serde_json::to_vec(value).unwrap_or_default();
    let digest = Sha256::digest(&bytes);
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

/// A rayon pool of `threads` threads (default: one per core).
pub fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, CommandError> {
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

/// Set by Ctrl-C: the optimiser stops at its next step and writes what it has.
pub static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Route Ctrl-C to [`INTERRUPTED`].
pub fn catch_interrupt() {
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst));
}

/// Whether Ctrl-C was pressed.
pub fn interrupted() -> bool {
    INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst)
}

/// A progress bar on stderr counting `what` (flights, points) of `len`, with the rate and the
/// time left, on a terminal; elsewhere (a log, a pipe, a batch job) a line `progress: N/LEN
/// what` when 1 % of the work is done and at every further tenth, so that a log shows how far a
/// long run is and a script can wait on it.
pub fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        let target = indicatif::ProgressDrawTarget::term_like_with_hz(
            Box::new(ProgressLines {
                what: what.to_string(),
                next: std::sync::atomic::AtomicU64::new(10),
            }),
            10,
        );
        let bar = indicatif::ProgressBar::with_draw_target(Some(len), target);
        if let Ok(style) = indicatif::ProgressStyle::with_template("{pos}/{len}") {
            bar.set_style(style);
        }
        return bar;
    }
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len),
        indicatif::ProgressDrawTarget::stderr(),
    );
    let template = format!("{{bar:30}} {{pos}}/{{len}} {what} ({{per_sec}}, {{eta}} left) {{msg}}");
    if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
        bar.set_style(style);
    }
    bar
}

/// The progress bar's drawing where stderr is not a terminal: each drawing is "pos/len"; a line
/// is printed when pos reaches the next milestone (1 % of len, then each tenth).
#[derive(Debug)]
struct ProgressLines {
    what: String,
    /// The next milestone, in per mille of the work (10, then 100, 200, ...).
    next: std::sync::atomic::AtomicU64,
}

impl ProgressLines {
    fn draw(&self, s: &str) {
        use std::sync::atomic::Ordering;
        let Some((pos, len)) = s.trim().split_once('/') else {
            return;
        };
        let (Ok(pos), Ok(len)) = (pos.parse::<u64>(), len.parse::<u64>()) else {
            return;
        };
        let per_mille = (1000 * pos).checked_div(len).unwrap_or(1000);
        let next = self.next.load(Ordering::Relaxed);
        if pos > 0 && per_mille >= next {
            eprintln!("progress: {pos}/{len} {}", self.what);
            let after = if per_mille < 100 {
                100
            } else {
                (per_mille / 100 + 1) * 100
            };
            self.next.store(after, Ordering::Relaxed);
        }
    }
}

impl indicatif::TermLike for ProgressLines {
    fn width(&self) -> u16 {
        80
    }
    fn move_cursor_up(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_down(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_right(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_left(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn write_line(&self, s: &str) -> std::io::Result<()> {
        self.draw(s);
        Ok(())
    }
    fn write_str(&self, s: &str) -> std::io::Result<()> {
        self.draw(s);
        Ok(())
    }
    fn clear_line(&self) -> std::io::Result<()> {
        Ok(())
    }
    fn flush(&self) -> std::io::Result<()> {
        Ok(())
    }
}

/// End a bar at the real end of the work (a run that needs fewer than its budget ends at 100 %).
pub fn end_bar(bar: &indicatif::ProgressBar) {
    bar.set_length(bar.position());
    bar.finish();
}
