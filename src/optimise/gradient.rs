//! Finite-difference derivatives of a program's objective and constraints, every perturbed point
//! evaluated in parallel (rayon; results collected in input order, so the numbers do not depend on
//! the thread count).
//!
//! Central differences f'(z) = (f(z + h) - f(z - h)) / 2h; at a bound, the second-order one-sided
//! form (-3 f(z) + 4 f(z + h) - f(z + 2h)) / 2h (mirrored at the upper bound), so the error stays
//! O(h^2) (Fornberg 1988). Forward differences (f(z + h) - f(z)) / h cost half as much.
//!
//! A perturbed point that cannot be evaluated (a flight that fails there) does not end the run:
//! the variable's difference is taken on its other side instead, and when neither side can be
//! flown the variable is *frozen*: its derivatives are reported as unknown and the optimiser holds
//! it fixed for that iteration (a local infeasibility, in the words of the issue that asked for it).

use super::nlp::{EvalError, Nlp, Point, Scaling};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

pub use crate::problem::study::Scheme;

/// Gradient of the objective and Jacobian of the constraints in the unit box.
#[derive(Debug, Clone)]
pub struct Derivatives {
    /// df/dz (0 for a frozen variable).
    pub g: DVector<f64>,
    /// dc/dz, one row per constraint (0 in a frozen variable's column).
    pub jac: DMatrix<f64>,
    /// Evaluations spent.
    pub evaluations: usize,
    /// Variables whose differences could be taken on neither side, with the cause.
    pub frozen: Vec<(usize, EvalError)>,
    /// Per variable, how much a function's noise is amplified in its derivative: a noise of
    /// standard deviation eps gives an error of standard deviation eps * gain (1 / (sqrt 2 h)
    /// central, sqrt 26 / 2h one-sided second order, sqrt 2 / h forward; 0 when frozen).
    pub noise_gain: Vec<f64>,
    /// Per variable, the objective's second difference d2f/dz2 where the stencil gives one
    /// (central: (f(z+h) - 2 f(z) + f(z-h)) / h^2; one-sided: (f(z) - 2 f(z+h) + f(z+2h)) / h^2),
    /// else NaN: the diagonal of the Hessian, for free.
    pub curvature: Vec<f64>,
}

/// The offsets (in units of h) of one variable's stencil, on the side `up` (towards 1) or down.
fn stencil(scheme: Scheme, z: f64, h: f64, prefer_central: bool, up: bool) -> Vec<f64> {
    let room_up = z + 2.0 * h <= 1.0;
    let room_down = z - 2.0 * h >= 0.0;
    let sign = if (up && room_up) || !room_down {
        1.0
    } else {
        -1.0
    };
    match scheme {
        Scheme::Central if prefer_central && room_up && room_down => vec![1.0, -1.0],
        Scheme::Central => vec![sign, 2.0 * sign],
        Scheme::Forward => vec![sign],
    }
}

/// The derivative from a stencil's values.
fn formula(offsets: &[f64], h: f64, f0: f64, vals: &[f64]) -> f64 {
    match offsets {
        [a, b] if *a == 1.0 && *b == -1.0 => (vals[0] - vals[1]) / (2.0 * h),
        [a, _] => a * (-3.0 * f0 + 4.0 * vals[0] - vals[1]) / (2.0 * h),
        [a] => (vals[0] - f0) / (a * h),
        _ => 0.0,
    }
}

/// Evaluate every (variable, offsets) stencil in parallel, in order: one result per point.
fn evaluate_all(
    nlp: &dyn Nlp,
    scaling: &Scaling,
    z: &[f64],
    h: &[f64],
    stencils: &[(usize, Vec<f64>)],
) -> Vec<Vec<Result<Point, EvalError>>> {
    let tasks: Vec<(usize, usize, f64)> = stencils
        .iter()
        .enumerate()
        .flat_map(|(s, (i, o))| o.iter().map(move |&k| (s, *i, k)))
        .collect();
    let values: Vec<Result<Point, EvalError>> = tasks
        .par_iter()
        .map(|&(_, i, k)| {
            let mut zp = z.to_vec();
            zp[i] += k * h[i];
            nlp.evaluate(&scaling.to_x(&zp))
        })
        .collect();
    let mut out: Vec<Vec<Result<Point, EvalError>>> = vec![Vec::new(); stencils.len()];
    for ((s, _, _), v) in tasks.iter().zip(values) {
        out[*s].push(v);
    }
    out
}

/// All of a stencil's points, or the first failure.
fn gather(points: Vec<Result<Point, EvalError>>) -> Result<Vec<Point>, EvalError> {
    points.into_iter().collect()
}

/// The one-sided stencil to retry a failed one with: away from the side that failed.
fn retry_stencil(
    scheme: Scheme,
    z: f64,
    h: f64,
    offsets: &[f64],
    points: &[Result<Point, EvalError>],
) -> Option<Vec<f64>> {
    let failed_up = offsets
        .iter()
        .zip(points)
        .any(|(o, p)| *o > 0.0 && p.is_err());
    let failed_down = offsets
        .iter()
        .zip(points)
        .any(|(o, p)| *o < 0.0 && p.is_err());
    if failed_up && failed_down {
        return None;
    }
    let o = stencil(scheme, z, h, false, failed_down);
    (o != offsets && o.iter().all(|k| (*k > 0.0) != failed_up)).then_some(o)
}

/// Derivatives at unit-box point `z` (where the program gives `at`), steps `h` per variable.
/// A variable whose stencil cannot be evaluated is retried on its other side (one-sided), and
/// frozen if that fails too.
pub fn differences(
    nlp: &dyn Nlp,
    scaling: &Scaling,
    z: &[f64],
    at: &Point,
    h: &[f64],
    scheme: Scheme,
) -> Derivatives {
    let n = z.len();
    let mut stencils: Vec<(usize, Vec<f64>)> = (0..n)
        .map(|i| (i, stencil(scheme, z[i], h[i], true, true)))
        .collect();
    let raw = evaluate_all(nlp, scaling, z, h, &stencils);
    let mut evaluations: usize = stencils.iter().map(|(_, o)| o.len()).sum();
    let retry: Vec<(usize, Vec<f64>)> = stencils
        .iter()
        .zip(&raw)
        .filter(|(_, pts)| pts.iter().any(|p| p.is_err()))
        .filter_map(|((i, o), pts)| Some((*i, retry_stencil(scheme, z[*i], h[*i], o, pts)?)))
        .collect();
    let mut results: Vec<Result<Vec<Point>, EvalError>> = raw.into_iter().map(gather).collect();
    if !retry.is_empty() {
        let again = evaluate_all(nlp, scaling, z, h, &retry);
        evaluations += retry.iter().map(|(_, o)| o.len()).sum::<usize>();
        for ((i, o), pts) in retry.into_iter().zip(again) {
            if let Ok(p) = gather(pts) {
                stencils[i].1 = o;
                results[i] = Ok(p);
            }
        }
    }
    assemble(at, h, &stencils, results, evaluations)
}

/// The gradient and Jacobian from the evaluated stencils.
fn assemble(
    at: &Point,
    h: &[f64],
    stencils: &[(usize, Vec<f64>)],
    results: Vec<Result<Vec<Point>, EvalError>>,
    evaluations: usize,
) -> Derivatives {
    let n = stencils.len();
    let m = at.c.len();
    let mut g = DVector::zeros(n);
    let mut jac = DMatrix::zeros(m, n);
    let mut frozen = Vec::new();
    let mut noise_gain = vec![0.0; n];
    let mut curvature = vec![f64::NAN; n];
    for ((i, offsets), r) in stencils.iter().zip(results) {
        let pts = match r {
            Ok(p) => p,
            Err(e) => {
                frozen.push((*i, e));
                continue;
            }
        };
        noise_gain[*i] = match offsets.len() {
            2 if offsets[1] == -offsets[0] => std::f64::consts::FRAC_1_SQRT_2 / h[*i],
            2 => 26f64.sqrt() / (2.0 * h[*i]),
            _ => std::f64::consts::SQRT_2 / h[*i],
        };
        let fs: Vec<f64> = pts.iter().map(|p| p.f).collect();
        let h2 = h[*i] * h[*i];
        curvature[*i] = match offsets.as_slice() {
            [a, b] if *b == -*a => (fs[0] - 2.0 * at.f + fs[1]) / h2,
            [_, _] => (at.f - 2.0 * fs[0] + fs[1]) / h2,
            _ => f64::NAN,
        };
        g[*i] = formula(offsets, h[*i], at.f, &fs);
        for r in 0..m {
            let cs: Vec<f64> = pts.iter().map(|p| p.c[r]).collect();
            jac[(r, *i)] = formula(offsets, h[*i], at.c[r], &cs);
        }
    }
    Derivatives {
        g,
        jac,
        evaluations,
        frozen,
        noise_gain,
        curvature,
    }
}
