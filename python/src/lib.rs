//! `ascent._ascent`: the native half of the Python package, a thin layer over the library.
//!
//! Each call does what its command does (the same library functions, the same files); the
//! Python half (`pysrc/ascent/__init__.py`) turns the tables into pandas or NumPy and raises
//! `ascent.Interrupted` after Ctrl-C. No flight holds the GIL: a single flight runs detached from
//! the interpreter, a batch (Monte Carlo, optimisation, sweep) on a worker thread while the
//! calling thread waits detached and checks for signals every 50 ms.

mod errors;
mod problem;
mod runs;
mod studies;

use pyo3::prelude::*;

/// Run `work` on a worker thread while this thread waits detached from the interpreter and
/// checks for signals: a KeyboardInterrupt (Ctrl-C) sets the library's stop flag, the work ends
/// at its next step with what it finished, and the result comes back with `true`. A panic in the
/// work is a `RunError`.
fn interruptible<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> PyResult<(T, bool)> {
    use std::sync::atomic::Ordering;
    let stop = &ascent::commands::INTERRUPTED;
    stop.store(false, Ordering::SeqCst);
    let caller = std::thread::current();
    std::thread::scope(|scope| {
        let handle = scope.spawn(move || {
            let t = work();
            caller.unpark();
            t
        });
        let mut interrupted = false;
        while !handle.is_finished() {
            py.detach(|| std::thread::park_timeout(std::time::Duration::from_millis(50)));
            if !interrupted && !handle.is_finished() && py.check_signals().is_err() {
                interrupted = true;
                stop.store(true, Ordering::SeqCst);
            }
        }
        let out = handle.join().map_err(|_| {
            errors::RunError::new_err("the run failed on an internal error (please report it)")
        });
        stop.store(false, Ordering::SeqCst);
        Ok((out?, interrupted))
    })
}

/// The native module: problems, flights, Monte Carlos, optimisations and sweeps.
#[pymodule]
fn _ascent(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ProblemError", py.get_type::<errors::ProblemError>())?;
    m.add("RunError", py.get_type::<errors::RunError>())?;
    m.add_class::<problem::Problem>()?;
    m.add_class::<runs::Flight>()?;
    m.add_class::<studies::MonteCarlo>()?;
    m.add_class::<studies::Optimum>()?;
    m.add_class::<studies::Pareto>()?;
    m.add_function(wrap_pyfunction!(runs::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(runs::_time_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(studies::montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(studies::optimise, m)?)?;
    m.add_function(wrap_pyfunction!(studies::pareto, m)?)?;
    Ok(())
}
