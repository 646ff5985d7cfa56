//! `montecarlo`, `optimise` and `pareto`: the batch commands, run on a worker thread so that
//! Ctrl-C stops them as it stops the command line (with the finished work kept).

use crate::errors;
use crate::interruptible;
use crate::problem::Problem;
use crate::runs::{write, Flight};
use ascent::commands::{self, CommandError, MonteCarloRecord, OptimiseArgs, OptimiseJob};
use ascent::optimise::run::Outcome;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::PathBuf;

fn command(py: Python<'_>) -> impl Fn(CommandError) -> PyErr + '_ {
    move |e| errors::from_command(py, e)
}

fn text(bytes: Vec<u8>) -> PyResult<String> {
    String::from_utf8(bytes).map_err(|e| errors::RunError::new_err(e.to_string()))
}

/// A finished Monte Carlo: what `ascent montecarlo` writes comes from it.
#[pyclass(module = "ascent._ascent", name = "MonteCarlo", frozen)]
pub struct MonteCarlo {
    record: MonteCarloRecord,
}

#[pymethods]
impl MonteCarlo {
    /// `samples.csv`.
    fn samples_csv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = py
            .detach(|| self.record.samples_csv())
            .map_err(command(py))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// `statistics.json`'s text.
    fn statistics_json(&self, py: Python<'_>) -> PyResult<String> {
        text(
            py.detach(|| self.record.statistics_json())
                .map_err(command(py))?,
        )
    }

    /// Samples asked for, samples flown.
    #[getter]
    fn counts(&self) -> (usize, usize) {
        (self.record.plan.samples, self.record.samples.len())
    }

    /// Write what `ascent montecarlo` writes into `folder`; the names of the files written.
    fn to_files(&self, py: Python<'_>, folder: PathBuf) -> PyResult<Vec<String>> {
        write(py, || self.record.outputs(), folder)
    }
}

/// Fly a problem under its dispersions, as `ascent montecarlo` does (`samples` and `seed`
/// default to the problem's `montecarlo` section; `threads` to one per core). Returns the run
/// and whether Ctrl-C stopped it.
#[pyfunction]
#[pyo3(signature = (problem, samples=None, seed=None, threads=None))]
pub fn montecarlo(
    py: Python<'_>,
    problem: &Problem,
    samples: Option<usize>,
    seed: Option<u64>,
    threads: Option<usize>,
) -> PyResult<(MonteCarlo, bool)> {
    let p = problem;
    commands::check_dispersed(p.source.name(), &p.typed, samples).map_err(command(py))?;
    let pool = commands::thread_pool(threads).map_err(command(py))?;
    let runner = py
        .detach(|| {
            ascent::montecarlo::MonteCarlo::new(&p.value, &p.typed, p.source.clone(), samples, seed)
        })
        .map_err(errors::RunError::new_err)?;
    let (flown, stopped) = interruptible(py, || {
        pool.install(|| {
            runner.run(
                ascent::batch::Shard::WHOLE,
                Some(&commands::INTERRUPTED),
                None,
            )
        })
    })?;
    let record = MonteCarloRecord {
        plan: runner.plan.clone(),
        samples: flown,
        sha: commands::problem_sha256(&p.value),
    };
    Ok((MonteCarlo { record }, stopped))
}

/// An optimisation's outcome: what `ascent optimise` writes comes from it.
#[pyclass(module = "ascent._ascent", name = "Optimum", frozen)]
pub struct Optimum {
    job: OptimiseJob,
    outcome: Outcome,
    problem: Problem,
}

#[pymethods]
impl Optimum {
    /// `optimum.json`'s text: status and why, design, constraints, KKT, noise, verification.
    fn optimum_json(&self) -> PyResult<String> {
        text(
            ascent::report::json_bytes(&self.outcome.optimum)
                .map_err(|e| errors::RunError::new_err(e.to_string()))?,
        )
    }

    /// `history.csv`: one row per SQP iterate.
    fn history_csv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = ascent::report::tables::csv_bytes(&self.outcome.history)
            .map_err(|e| errors::RunError::new_err(e.to_string()))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Whether the optimum converged and verified (the command line's exit code 0).
    #[getter]
    fn success(&self) -> bool {
        self.outcome.success
    }

    /// The problem with the optimum applied (`problem_optimised.json`).
    fn problem(&self, py: Python<'_>) -> PyResult<Problem> {
        let (_, value) = self
            .job
            .optimised_problem(&self.outcome)
            .map_err(command(py))?;
        Problem::build(py, self.problem.source.clone(), value, Vec::new())
    }

    /// The optimum's flight.
    fn flight(&self, py: Python<'_>) -> PyResult<Flight> {
        let made = py.detach(|| self.job.outputs(&self.outcome));
        let (_, _, record) = made.map_err(command(py))?;
        Ok(Flight { record })
    }

    /// Write what `ascent optimise` writes into `folder`; the names of the files written.
    fn to_files(&self, py: Python<'_>, folder: PathBuf) -> PyResult<Vec<String>> {
        write(py, || self.job.outputs(&self.outcome).map(|o| o.0), folder)
    }
}

/// Optimise a problem's design as `ascent optimise` does (`method` auto, sqp or swarm; each
/// argument overrides the problem's `optimise` section). Returns the optimum and whether Ctrl-C
/// stopped the run.
#[pyfunction]
#[pyo3(signature = (problem, threads=None, method=None, seed=None, max_evaluations=None))]
pub fn optimise(
    py: Python<'_>,
    problem: &Problem,
    threads: Option<usize>,
    method: Option<String>,
    seed: Option<u64>,
    max_evaluations: Option<usize>,
) -> PyResult<(Optimum, bool)> {
    let method = match method {
        None => None,
        Some(m) => Some(
            serde_json::from_value(serde_json::Value::String(m.clone())).map_err(|_| {
                command(py)(CommandError::Input(format!(
                    "method: found {m:?}; allowed: \"auto\", \"sqp\" or \"swarm\""
                )))
            })?,
        ),
    };
    let args = OptimiseArgs {
        method,
        threads,
        seed,
        max_evaluations,
        ..Default::default()
    };
    let p = problem;
    let pool = commands::thread_pool(threads).map_err(command(py))?;
    let mut job = py
        .detach(|| {
            OptimiseJob::new(
                p.source.clone(),
                &p.typed,
                p.value.clone(),
                &p.overrides,
                &args,
            )
        })
        .map_err(command(py))?;
    let (outcome, stopped) = interruptible(py, || job.run(&pool, Some(&commands::INTERRUPTED)))?;
    let outcome = outcome.map_err(command(py))?;
    let optimum = Optimum {
        job,
        outcome,
        problem: p.clone(),
    };
    Ok((optimum, stopped))
}

/// A finished sweep: what `ascent pareto` writes comes from it.
#[pyclass(module = "ascent._ascent", name = "Pareto", frozen)]
pub struct Pareto {
    plan: commands::SweepPlan,
    points: Vec<ascent::pareto::Point>,
}

#[pymethods]
impl Pareto {
    /// `pareto.csv`.
    fn points_csv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = commands::sweep_csv(&self.plan, &self.points).map_err(command(py))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Each point's optimiser record (`optimum.json` of each), as JSON text.
    fn optima_json(&self) -> PyResult<String> {
        let optima: Vec<&ascent::optimise::run::Optimum> =
            self.points.iter().map(|p| &p.optimum).collect();
        serde_json::to_string(&optima).map_err(|e| errors::RunError::new_err(e.to_string()))
    }

    /// Write what `ascent pareto` writes into `folder`; the names of the files written.
    fn to_files(&self, py: Python<'_>, folder: PathBuf) -> PyResult<Vec<String>> {
        write(
            py,
            || commands::sweep_outputs(&self.plan, &self.points),
            folder,
        )
    }
}

/// Sweep one input, re-optimising the rest at each point, as `ascent pareto` does (`sweep`
/// `PATH=FROM:TO:COUNT`, default the problem's `pareto` section). Returns the sweep and whether
/// Ctrl-C stopped it.
#[pyfunction]
#[pyo3(signature = (problem, sweep=None, threads=None, independent=false))]
pub fn pareto(
    py: Python<'_>,
    problem: &Problem,
    sweep: Option<String>,
    threads: Option<usize>,
    independent: bool,
) -> PyResult<(Pareto, bool)> {
    let args = commands::ParetoArgs {
        sweep,
        threads,
        independent,
        ..Default::default()
    };
    let p = problem;
    let job = commands::ParetoJob::new(p.source.clone(), &p.typed, p.value.clone(), &args)
        .map_err(command(py))?;
    let pool = commands::thread_pool(threads).map_err(command(py))?;
    let (indexed, stopped) = interruptible(py, || {
        job.run(&pool, None, &|| {}, Some(&commands::INTERRUPTED))
    })?;
    let points = job.points(indexed.map_err(command(py))?);
    Ok((
        Pareto {
            plan: job.plan.clone(),
            points,
        },
        stopped,
    ))
}
