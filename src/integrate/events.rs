//! Event functions and their location on a step's interpolant.
//!
//! An event is a function g(t, y) whose sign change marks the event. At each accepted step the
//! integrator evaluates g at the step's end; a change of sign in the requested direction is then
//! located by [`find_root`] (Brent's method on the interpolant, Brent 1973, *Algorithms for
//! Minimization without Derivatives*, ch. 4) to a time tolerance of 1e-12 s (relative to |t|, with a
//! floor of 1 s). A zero of g at the very start of an integration does not fire.
//!
//! # Limitations
//! A function that changes sign twice inside one step is not seen; the step-size control keeps steps
//! short compared with the time scales of the events used by ascent (rail exit, apogee, impact).

use super::Dense;
use nalgebra::SVector;

/// Which sign changes count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// g goes from negative to positive.
    Rising,
    /// g goes from positive to negative.
    Falling,
    /// Either.
    Either,
}

impl Direction {
    /// Does the change from `before` to `after` count?
    #[inline]
    pub fn crossed(self, before: f64, after: f64) -> bool {
        match self {
            Direction::Rising => before < 0.0 && after >= 0.0,
            Direction::Falling => before > 0.0 && after <= 0.0,
            Direction::Either => (before < 0.0 && after >= 0.0) || (before > 0.0 && after <= 0.0),
        }
    }
}

/// An event: a function of time and state and the direction of crossing that fires it.
pub struct Event<'a, const N: usize> {
    /// g(t, y).
    pub g: &'a dyn Fn(f64, &SVector<f64, N>) -> f64,
    /// Which crossings count.
    pub direction: Direction,
}

/// g of every event at the start of a call, in `store`; an error if there are too many.
pub(crate) fn event_values<'s, const N: usize>(
    events: &[Event<'_, N>],
    t: f64,
    y: &SVector<f64, N>,
    store: &'s mut [f64; super::MAX_EVENTS],
) -> Result<&'s mut [f64], super::IntegrationError> {
    if events.len() > super::MAX_EVENTS {
        return Err(super::IntegrationError::TooManyEvents {
            count: events.len(),
        });
    }
    let out = &mut store[..events.len()];
    for (g, ev) in out.iter_mut().zip(events) {
        *g = (ev.g)(t, y);
    }
    Ok(out)
}

/// The earliest event crossed in a step from (`t0`, `g0`) to the step's end, and where.
///
/// `g_before[i]` holds g at the step's start; it is updated to the value at the step's end.
pub(crate) fn first_crossing<const N: usize, D: Dense<N>>(
    events: &[Event<'_, N>],
    g_before: &mut [f64],
    step: &D,
    y_end: &SVector<f64, N>,
) -> Option<(usize, f64)> {
    let t1 = step.t_end();
    let mut best: Option<(usize, f64)> = None;
    for (i, ev) in events.iter().enumerate() {
        let g1 = (ev.g)(t1, y_end);
        let g0 = g_before[i];
        if ev.direction.crossed(g0, g1) {
            let f = |t: f64| (ev.g)(t, &step.eval(t));
            let t_root = find_root(&f, step.t_start(), t1, g0, g1);
            if best.is_none_or(|(_, tb)| t_root < tb) {
                best = Some((i, t_root));
            }
        }
        g_before[i] = g1;
    }
    best
}

/// Brent's root finder on [a, b] where f(a) = fa and f(b) = fb bracket a root.
///
/// Returns the end of the final bracket on the far side of the crossing, so that g evaluated there
/// has already changed sign (the event has happened), to within 1e-12 max(1, |t|) s.
pub fn find_root(f: &dyn Fn(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    if fa == 0.0 {
        return a;
    }
    let after_sign = fb.signum();
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb.signum() == fc.signum() && fb != 0.0 {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 1e-12 * b.abs().max(1.0);
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            break;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
    }
    // b and c bracket the root; return the one on the step end's side of it (or on the root), so
    // that the event has taken place there and a restart from it does not fire again.
    if fb == 0.0 || fb.signum() == after_sign {
        b
    } else {
        c
    }
}
