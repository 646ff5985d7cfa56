//! The classical fourth-order Runge-Kutta method with a fixed step (the seed paper's integrator),
//! with a cubic Hermite interpolant between steps for outputs and event location.
//!
//! # Source
//! Kutta (1901); HNW I §II.1, Table 1.2. Hermite interpolation: HNW I §II.6, eq. (6.7).

use super::events::{event_values, first_crossing, Event};
use super::{
    all_finite, Dense, IntegrationError, Outcome, Settings, Stats, StepObserver, Truncated,
    MAX_EVENTS,
};
use nalgebra::SVector;

/// Cubic Hermite interpolant from the states and derivatives at both ends of a step.
pub struct Hermite<const N: usize> {
    t0: f64,
    t1: f64,
    y0: SVector<f64, N>,
    y1: SVector<f64, N>,
    f0: SVector<f64, N>,
    f1: SVector<f64, N>,
}

impl<const N: usize> Dense<N> for Hermite<N> {
    fn t_start(&self) -> f64 {
        self.t0
    }
    fn t_end(&self) -> f64 {
        self.t1
    }
    fn eval(&self, t: f64) -> SVector<f64, N> {
        let h = self.t1 - self.t0;
        let s = (t - self.t0) / h;
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        self.y0 * h00 + self.f0 * (h10 * h) + self.y1 * h01 + self.f1 * (h11 * h)
    }
}

/// Integrate with fixed steps of `settings.step_s` (the last one shortened to land on `t_end`),
/// stopping at the first event crossed.
#[allow(clippy::too_many_arguments)]
pub fn rk4<const N: usize, F, O>(
    f: &F,
    t0: f64,
    y0: SVector<f64, N>,
    t_end: f64,
    events: &[Event<'_, N>],
    settings: &Settings<N>,
    observer: &mut O,
    stats: &mut Stats,
) -> Result<Outcome<N>, IntegrationError>
where
    F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    O: StepObserver<N>,
{
    let mut t = t0;
    let mut y = y0;
    let dir = (t_end - t0).signum();
    let mut g_store = [0.0_f64; MAX_EVENTS];
    let g_before = event_values(events, t, &y, &mut g_store)?;
    let mut k1 = f(t, &y);
    stats.rhs_evaluations += 1;
    let mut n = 0usize;
    while (t_end - t) * dir > 0.0 {
        if n >= settings.max_steps {
            return Err(IntegrationError::MaxSteps { t_s: t });
        }
        n += 1;
        let remaining = (t_end - t) * dir;
        // Avoid a sliver of a last step: stretch the previous one by up to 1e-9 of a step.
        let (h, last) = if settings.step_s >= remaining * (1.0 - 1e-9) {
            (remaining * dir, true)
        } else {
            (settings.step_s * dir, false)
        };
        let k2 = f(t + 0.5 * h, &(y + k1 * (0.5 * h)));
        let k3 = f(t + 0.5 * h, &(y + k2 * (0.5 * h)));
        let k4 = f(t + h, &(y + k3 * h));
        let y_new = y + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
        let t_new = if last { t_end } else { t + h };
        let k_new = f(t_new, &y_new);
        stats.rhs_evaluations += 4;
        stats.steps += 1;
        if !all_finite(&y_new) || !all_finite(&k_new) {
            return Err(IntegrationError::NonFinite { t_s: t });
        }
        let step = Hermite {
            t0: t,
            t1: t_new,
            y0: y,
            y1: y_new,
            f0: k1,
            f1: k_new,
        };
        if let Some((idx, t_ev)) = first_crossing(events, g_before, &step, &y_new) {
            let y_ev = step.eval(t_ev);
            observer.on_step(&Truncated {
                inner: &step,
                t_end: t_ev,
            });
            return Ok(Outcome {
                t: t_ev,
                y: y_ev,
                event: Some(idx),
                last_step_s: settings.step_s,
            });
        }
        observer.on_step(&step);
        t = t_new;
        y = y_new;
        k1 = k_new;
    }
    Ok(Outcome {
        t,
        y,
        event: None,
        last_step_s: settings.step_s,
    })
}
