//! Numerical integration: fixed-step RK4 (the paper's), adaptive Dormand-Prince 5(4) with dense
//! output, and event location on the interpolant.
//!
//! Both integrators advance a state `SVector<f64, N>` from `t0` toward `t_end`, call a
//! [`StepObserver`] with the interpolant of every accepted step (outputs and running maxima are taken
//! from it), and stop at the first event whose function changes sign in the requested direction,
//! located by root finding on the interpolant. Every event stops the integration; the caller applies
//! any state jump and restarts, so non-terminal events are the caller's choice. Nothing is allocated
//! inside the step loop.

mod dopri5;
mod events;
mod rk4;

pub use dopri5::dopri5;
pub use events::{find_root, Direction, Event};
pub use rk4::rk4;

use nalgebra::SVector;
use thiserror::Error;

/// An interpolant over one accepted step, `t_start..=t_end`.
pub trait Dense<const N: usize> {
    /// Start of the step, s.
    fn t_start(&self) -> f64;
    /// End of the step, s.
    fn t_end(&self) -> f64;
    /// The state at `t` in the step (extrapolates outside it).
    fn eval(&self, t: f64) -> SVector<f64, N>;
}

/// A step cut short at a located event: the same interpolant over a shorter span.
pub(crate) struct Truncated<'a, D> {
    pub inner: &'a D,
    pub t_end: f64,
}

impl<const N: usize, D: Dense<N>> Dense<N> for Truncated<'_, D> {
    fn t_start(&self) -> f64 {
        self.inner.t_start()
    }
    fn t_end(&self) -> f64 {
        self.t_end
    }
    fn eval(&self, t: f64) -> SVector<f64, N> {
        self.inner.eval(t)
    }
}

/// Receives every accepted step (truncated at a located event).
pub trait StepObserver<const N: usize> {
    /// Called once per accepted step, in time order.
    fn on_step<D: Dense<N>>(&mut self, step: &D);
}

/// An observer that ignores everything.
pub struct NoObserver;
impl<const N: usize> StepObserver<N> for NoObserver {
    fn on_step<D: Dense<N>>(&mut self, _step: &D) {}
}

/// Integrator settings.
#[derive(Debug, Clone, Copy)]
pub struct Settings<const N: usize> {
    /// Relative tolerance (Dormand-Prince).
    pub rtol: f64,
    /// Absolute tolerance per component (Dormand-Prince).
    pub atol: SVector<f64, N>,
    /// Subtracted from each component before the relative tolerance applies: the error of
    /// component i is measured against atol_i + rtol w_i max(|y0_i - o_i|, |y1_i - o_i|). The
    /// flight sets o_r = Re, so that the radius is held to rtol times the altitude, not the radius.
    pub offset: SVector<f64, N>,
    /// Weight of the relative part per component (1: the usual mixed test; 0: absolute only, for
    /// components such as angles whose size says nothing about the accuracy wanted).
    pub relative: SVector<f64, N>,
    /// Step size: the fixed step for RK4, the first trial step for Dormand-Prince (0: automatic).
    pub step_s: f64,
    /// Largest step, s.
    pub max_step_s: f64,
    /// Smallest step before the integration gives up, s.
    pub min_step_s: f64,
    /// Most steps (accepted and rejected) in one call.
    pub max_steps: usize,
}

/// Counters accumulated over calls.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
}

/// How one call ended.
#[derive(Debug, Clone, Copy)]
pub struct Outcome<const N: usize> {
    /// Where it stopped, s.
    pub t: f64,
    /// The state there.
    pub y: SVector<f64, N>,
    /// The event that stopped it (its index in the slice given), or `None` at `t_end`.
    pub event: Option<usize>,
    /// The last accepted step size, a good first trial after a restart.
    pub last_step_s: f64,
}

/// Why an integration could not continue.
#[derive(Debug, Clone, Copy, Error, PartialEq)]
#[non_exhaustive]
pub enum IntegrationError {
    /// The step size fell below the minimum.
    #[error("step size underflow at t = {t_s} s (h = {h_s:e} s)")]
    StepSizeUnderflow {
        /// Time, s.
        t_s: f64,
        /// The rejected step, s.
        h_s: f64,
    },
    /// The step budget was used up.
    #[error("step limit reached at t = {t_s} s")]
    MaxSteps {
        /// Time, s.
        t_s: f64,
    },
    /// More events were given than [`MAX_EVENTS`].
    #[error("{count} events given, at most {MAX_EVENTS} are supported")]
    TooManyEvents {
        /// How many were given.
        count: usize,
    },
    /// The state or its derivative became NaN or infinite.
    #[error("non-finite state at t = {t_s} s")]
    NonFinite {
        /// Time, s.
        t_s: f64,
    },
}

/// Most event functions one integration call watches.
pub const MAX_EVENTS: usize = 8;

/// Check a new step's state and derivative for NaN or infinity.
#[inline]
pub(crate) fn all_finite<const N: usize>(y: &SVector<f64, N>) -> bool {
    y.iter().all(|v| v.is_finite())
}
