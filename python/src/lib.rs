//! `ascent._ascent`: the native half of the Python package, a thin layer over the library.
//!
//! Each call does what its command does (the same library functions, the same files); the
//! Python half (`pysrc/ascent/__init__.py`) turns the tables into pandas or NumPy and raises
//! `ascent.Interrupted` after Ctrl-C. No flight holds the GIL: a single flight runs detached from
//! the interpreter, a batch (Monte Carlo, optimisation, sweep) on a worker thread while the
//! calling thread waits detached and checks for signals every 50 ms. Batches run one at a time
//! in a process (Ctrl-C stops the one running).

mod errors;
mod problem;
mod runs;
mod studies;

use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::RecvTimeoutError;
use std::sync::Mutex;
use std::time::Duration;

/// Set while a batch runs: the library's stop flag is the process's, so batches run one at a
/// time (another thread's batch waits, detached, for this one to end).
static BUSY: AtomicBool = AtomicBool::new(false);

/// Frees [`BUSY`] and the stop flag when the batch ends, however it ends.
struct Batch;

impl Drop for Batch {
    fn drop(&mut self) {
        ascent::commands::INTERRUPTED.store(false, Ordering::SeqCst);
        BUSY.store(false, Ordering::SeqCst);
    }
}

/// Wait, detached and answering signals, until no other batch runs; then hold the slot.
fn one_at_a_time(py: Python<'_>) -> PyResult<Batch> {
    while BUSY
        .compare_exchange(false, true, Ordering::SeqCst, Ordering::SeqCst)
        .is_err()
    {
        py.detach(|| std::thread::sleep(Duration::from_millis(10)));
        py.check_signals()?;
    }
    ascent::commands::INTERRUPTED.store(false, Ordering::SeqCst);
    Ok(Batch)
}

/// Run `work` on a worker thread while this thread waits detached from the interpreter and
/// answers signals: a KeyboardInterrupt (Ctrl-C; a second one too) sets the library's stop
/// flag, the work ends at its next step with what it finished, and the result comes back with
/// `true`. Another signal handler's exception also stops the work and is raised once it ended.
/// A panic in the work is a `RunError`.
fn interruptible<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> PyResult<(T, bool)> {
    let _batch = one_at_a_time(py)?;
    let stop = &ascent::commands::INTERRUPTED;
    let (tx, rx) = std::sync::mpsc::channel();
    let rx = Mutex::new(rx);
    std::thread::scope(|scope| {
        let handle = std::thread::Builder::new()
            .name("ascent-batch".into())
            .spawn_scoped(scope, move || {
                let _ = tx.send(work());
            })
            .map_err(|e| errors::RunError::new_err(format!("cannot start the run: {e}")))?;
        let mut stopped = false;
        let mut raised: Option<PyErr> = None;
        loop {
            let got = py.detach(|| {
                rx.lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .recv_timeout(Duration::from_millis(50))
            });
            match got {
                Ok(t) => {
                    let _ = handle.join();
                    return match raised {
                        Some(e) => Err(e),
                        None => Ok((t, stopped)),
                    };
                }
                Err(RecvTimeoutError::Timeout) => {
                    if let Err(e) = py.check_signals() {
                        stop.store(true, Ordering::SeqCst);
                        if e.is_instance_of::<PyKeyboardInterrupt>(py) {
                            stopped = true;
                        } else if raised.is_none() {
                            raised = Some(e);
                        }
                    }
                }
                Err(RecvTimeoutError::Disconnected) => {
                    let _ = handle.join();
                    return Err(errors::RunError::new_err(
                        "the run failed on an internal error (please report it)",
                    ));
                }
            }
        }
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
    m.add_function(wrap_pyfunction!(runs::_simulate_median_s, m)?)?;
    m.add_function(wrap_pyfunction!(studies::montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(studies::optimise, m)?)?;
    m.add_function(wrap_pyfunction!(studies::pareto, m)?)?;
    Ok(())
}
