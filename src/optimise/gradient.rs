//! Finite-difference derivatives of a program's objective and constraints, every perturbed point
//! evaluated in parallel (rayon; results collected in input order, so the numbers do not depend on
//! the thread count).
//!
//! Central differences f'(z) = (f(z + h) - f(z - h)) / 2h; at a bound, the second-order one-sided
//! form (-3 f(z) + 4 f(z + h) - f(z + 2h)) / 2h (mirrored at the upper bound), so the error stays
//! O(h^2) (Fornberg 1988). Forward differences (f(z + h) - f(z)) / h cost half as much.

use super::nlp::{Nlp, Point, Scaling};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

/// Which difference formula.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// One evaluation per variable, error O(h).
    Forward,
    /// Two evaluations per variable, error O(h^2).
    #[default]
    Central,
}

/// Gradient of the objective and Jacobian of the constraints in the unit box.
#[derive(Debug, Clone)]
pub struct Derivatives {
    /// df/dz.
    pub g: DVector<f64>,
    /// dc/dz, one row per constraint.
    pub jac: DMatrix<f64>,
    /// Evaluations spent.
    pub evaluations: usize,
}

/// Derivatives at unit-box point `z` (where the program gives `at`), steps `h` per variable.
/// `None` when a perturbed point cannot be evaluated.
pub fn differences(
    nlp: &dyn Nlp,
    scaling: &Scaling,
    z: &[f64],
    at: &Point,
    h: &[f64],
    scheme: Scheme,
) -> Option<Derivatives> {
    let n = z.len();
    // (variable, offsets in units of h): the stencil used for each variable.
    let stencils: Vec<(usize, Vec<f64>)> = (0..n)
        .map(|i| {
            let up = z[i] + 2.0 * h[i] <= 1.0;
            let down = z[i] - 2.0 * h[i] >= 0.0;
            let offsets = match scheme {
                Scheme::Central if up && down => vec![1.0, -1.0],
                Scheme::Central if up => vec![1.0, 2.0],
                Scheme::Central => vec![-1.0, -2.0],
                Scheme::Forward if up => vec![1.0],
                Scheme::Forward => vec![-1.0],
            };
            (i, offsets)
        })
        .collect();
    let tasks: Vec<(usize, f64)> = stencils
        .iter()
        .flat_map(|(i, o)| o.iter().map(move |&k| (*i, k)))
        .collect();
    let values: Vec<Option<Point>> = tasks
        .par_iter()
        .map(|&(i, k)| {
            let mut zp = z.to_vec();
            zp[i] += k * h[i];
            nlp.evaluate(&scaling.to_x(&zp))
        })
        .collect();
    let m = at.c.len();
    let mut g = DVector::zeros(n);
    let mut jac = DMatrix::zeros(m, n);
    let mut next = 0;
    for (i, offsets) in &stencils {
        let pts: Vec<&Point> = values[next..next + offsets.len()]
            .iter()
            .map(|p| p.as_ref())
            .collect::<Option<Vec<_>>>()?;
        next += offsets.len();
        let hi = h[*i];
        let d = |f0: f64, vals: &[f64]| -> f64 {
            match offsets.as_slice() {
                [a, b] if *a == 1.0 && *b == -1.0 => (vals[0] - vals[1]) / (2.0 * hi),
                [a, _] if *a == 1.0 => (-3.0 * f0 + 4.0 * vals[0] - vals[1]) / (2.0 * hi),
                [a, _] if *a == -1.0 && offsets.len() == 2 => {
                    (3.0 * f0 - 4.0 * vals[0] + vals[1]) / (2.0 * hi)
                }
                [a] => (vals[0] - f0) / (a * hi),
                _ => 0.0,
            }
        };
        g[*i] = d(at.f, &pts.iter().map(|p| p.f).collect::<Vec<_>>());
        for r in 0..m {
            jac[(r, *i)] = d(at.c[r], &pts.iter().map(|p| p.c[r]).collect::<Vec<_>>());
        }
    }
    Some(Derivatives {
        g,
        jac,
        evaluations: tasks.len(),
    })
}
