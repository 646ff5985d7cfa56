//! Sequential quadratic programming in the unit box of the variables.
//!
//! Each iteration solves a QP (clarabel) built from a quasi-Newton model of the Lagrangian's
//! Hessian, the linearised constraints, the variable bounds and a trust region; falls back to the
//! elastic QP when the linearisation is inconsistent; takes a backtracking line search on the L1
//! exact-penalty merit function phi = f + mu ||c+||_1 (Han 1977; Powell 1978) with mu kept above the
//! largest multiplier; and updates the Hessian model by damped BFGS (Powell 1978, "A fast algorithm
//! for nonlinearly constrained optimization calculations", LNM 630): with s the step and y the
//! change of the Lagrangian's gradient, y is replaced by theta y + (1 - theta) B s where
//! s'y < 0.2 s'Bs, theta = 0.8 s'Bs / (s'Bs - s'y), keeping B positive definite.
//!
//! Convergence: the largest constraint violation below the constraint tolerance and either the
//! objective changing by less than the tolerance on two successive steps (SLSQP's test, Kraft 1988,
//! DFVLR-FB 88-28), the step or the KKT stationarity residual ||grad f + J' lambda + bound multipliers||_inf below the
//! tolerance (Nocedal & Wright, *Numerical Optimization*, 2nd ed., §18), or, for an objective
//! computed by an adaptive integrator, the decrease the QP model promises, -(g'd + d'Bd/2), below
//! the objective's noise level (Moré & Wild 2011, "Estimating computational noise", SIAM J. Sci.
//! Comput. 33: a point is optimal once no step can be resolved above the noise).

use super::gradient::{differences, Scheme};
use super::nlp::{l1_violation, max_violation, Kind, Nlp, Point, Scaling};
use super::qp::{self, QpData};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use std::sync::atomic::{AtomicBool, Ordering};

/// How an SQP run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SqpStatus {
    /// The KKT conditions hold to the tolerances.
    Converged,
    /// Iteration limit.
    MaxIterations,
    /// Evaluation budget used up.
    MaxEvaluations,
    /// No step along the QP direction reduced the merit function.
    LineSearchFailed,
    /// The QP subproblem could not be solved.
    QpFailed,
    /// The starting point or a gradient could not be evaluated.
    EvaluationFailed,
    /// Stopped from outside (Ctrl-C).
    Interrupted,
}

impl SqpStatus {
    /// The name used in files.
    pub fn as_str(self) -> &'static str {
        match self {
            SqpStatus::Converged => "converged",
            SqpStatus::MaxIterations => "max_iterations",
            SqpStatus::MaxEvaluations => "max_evaluations",
            SqpStatus::LineSearchFailed => "line_search_failed",
            SqpStatus::QpFailed => "qp_failed",
            SqpStatus::EvaluationFailed => "evaluation_failed",
            SqpStatus::Interrupted => "interrupted",
        }
    }
}

/// Settings.
#[derive(Debug, Clone)]
pub struct SqpOptions {
    /// Most iterations.
    pub max_iterations: usize,
    /// Most evaluations (gradients included).
    pub max_evaluations: usize,
    /// Tolerance on the step (unit box) and the KKT residual.
    pub tolerance: f64,
    /// Tolerance on constraint violations (in the constraints' own scaled units).
    pub constraint_tolerance: f64,
    /// Difference formula.
    pub scheme: Scheme,
    /// Difference steps per variable, unit box.
    pub steps: Vec<f64>,
    /// First trust-region radius, unit box.
    pub trust_radius: f64,
    /// Noise level of the objective divided by its scale (0 for exact functions): when the QP
    /// step promises no more decrease than this, the point is optimal to within what the
    /// objective can resolve.
    pub noise: f64,
}

/// One row of the history.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct HistoryRow {
    /// Iteration, from 0 (the start).
    pub iteration: usize,
    /// Evaluations so far.
    pub evaluations: usize,
    /// Objective.
    pub objective: f64,
    /// Largest constraint violation.
    pub max_violation: f64,
    /// Infinity norm of the step taken (unit box).
    pub step_norm: f64,
    /// Merit function value (scaled objective plus penalty).
    pub merit: f64,
}

/// The outcome.
#[derive(Debug, Clone)]
pub struct SqpResult {
    /// How it ended.
    pub status: SqpStatus,
    /// Final point, unit box.
    pub z: Vec<f64>,
    /// Objective and constraints there.
    pub point: Point,
    /// Iterations done.
    pub iterations: usize,
    /// Evaluations spent by this run.
    pub evaluations: usize,
    /// Constraint multipliers, objective units per constraint unit.
    pub multipliers: Vec<f64>,
    /// KKT stationarity residual (scaled objective, unit box).
    pub stationarity: f64,
    /// Largest violation.
    pub max_violation: f64,
    /// Largest |lambda_i c_i| over the inequalities.
    pub complementarity: f64,
    /// One row per iteration.
    pub history: Vec<HistoryRow>,
}

struct Split {
    eq: Vec<usize>,
    ineq: Vec<usize>,
}

fn rows(m: &DMatrix<f64>, idx: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(idx.len(), m.ncols(), |r, c| m[(idx[r], c)])
}

fn pick(v: &[f64], idx: &[usize]) -> DVector<f64> {
    DVector::from_iterator(idx.len(), idx.iter().map(|&i| v[i]))
}

/// Minimise from unit-box point `z0`. `spent` counts evaluations made outside (for the budget);
/// `stop` is polled between iterations.
pub fn sqp(
    nlp: &dyn Nlp,
    z0: &[f64],
    opt: &SqpOptions,
    spent: usize,
    stop: Option<&AtomicBool>,
) -> SqpResult {
    let scaling = Scaling::of(nlp);
    let kinds = nlp.kinds().to_vec();
    let split = Split {
        eq: (0..kinds.len())
            .filter(|&i| kinds[i] == Kind::Equal)
            .collect(),
        ineq: (0..kinds.len())
            .filter(|&i| kinds[i] == Kind::AtMost)
            .collect(),
    };
    let n = z0.len();
    let mut z: Vec<f64> = z0.iter().map(|v| v.clamp(0.0, 1.0)).collect();
    let mut evaluations = 0usize;
    let fail = |status, z: Vec<f64>, evaluations| SqpResult {
        status,
        point: Point {
            f: f64::NAN,
            c: vec![f64::NAN; kinds.len()],
        },
        z,
        iterations: 0,
        evaluations,
        multipliers: vec![0.0; kinds.len()],
        stationarity: f64::NAN,
        max_violation: f64::NAN,
        complementarity: f64::NAN,
        history: Vec::new(),
    };
    let Some(mut pt) = nlp.evaluate(&scaling.to_x(&z)) else {
        return fail(SqpStatus::EvaluationFailed, z, 1);
    };
    evaluations += 1;
    let f_scale = pt.f.abs().max(1.0);
    let Some(mut der) = differences(nlp, &scaling, &z, &pt, &opt.steps, opt.scheme) else {
        return fail(SqpStatus::EvaluationFailed, z, evaluations);
    };
    evaluations += der.evaluations;
    let mut b = DMatrix::<f64>::identity(n, n);
    let mut mu = 1.0_f64;
    let mut radius = opt.trust_radius;
    let mut history = vec![HistoryRow {
        iteration: 0,
        evaluations: spent + evaluations,
        objective: pt.f,
        max_violation: max_violation(&kinds, &pt.c),
        step_norm: 0.0,
        merit: pt.f / f_scale + mu * l1_violation(&kinds, &pt.c),
    }];
    let mut lambda = vec![0.0; kinds.len()];
    let mut stationarity = f64::INFINITY;
    let mut status = SqpStatus::MaxIterations;
    let mut iterations = 0;
    let mut still = 0;
    for k in 1..=opt.max_iterations {
        if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            status = SqpStatus::Interrupted;
            break;
        }
        iterations = k;
        let g = &der.g / f_scale;
        let c_eq = pick(&pt.c, &split.eq);
        let c_in = pick(&pt.c, &split.ineq);
        let j_eq = rows(&der.jac, &split.eq);
        let j_in = rows(&der.jac, &split.ineq);
        let lo = DVector::from_iterator(n, z.iter().map(|zi| (-radius).max(-zi)));
        let hi = DVector::from_iterator(n, z.iter().map(|zi| radius.min(1.0 - zi)));
        let data = QpData {
            b: &b,
            g: &g,
            j_eq: &j_eq,
            c_eq: &c_eq,
            j_in: &j_in,
            c_in: &c_in,
            lo: &lo,
            hi: &hi,
        };
        let sol = match qp::solve(&data) {
            Ok(s) => s,
            Err(_) => {
                let rho = 1e3 * (1.0 + g.amax());
                match qp::solve_elastic(&data, rho) {
                    Ok(s) => s,
                    Err(_) => {
                        status = SqpStatus::QpFailed;
                        break;
                    }
                }
            }
        };
        for (j, &i) in split.eq.iter().enumerate() {
            lambda[i] = sol.lambda_eq[j];
        }
        for (j, &i) in split.ineq.iter().enumerate() {
            lambda[i] = sol.lambda_in[j];
        }
        // KKT residual with the bound multipliers of the true box only (not the trust region).
        let mut r = &g + der.jac.transpose() * DVector::from_vec(lambda.clone());
        for i in 0..n {
            let at_bound = (z[i] <= 1e-8 && r[i] > 0.0) || (z[i] >= 1.0 - 1e-8 && r[i] < 0.0);
            if at_bound {
                r[i] = 0.0;
            }
        }
        stationarity = r.amax();
        let viol = max_violation(&kinds, &pt.c);
        let d = sol.d.clone();
        let d_norm = d.amax();
        // The merit decrease the QP model promises, and whether the trust region cut the step.
        let predicted = -(g.dot(&d) + 0.5 * d.dot(&(&b * &d)))
            + mu * (l1_violation(&kinds, &pt.c) - sol.elastic_violation);
        let resolved = opt.noise > 0.0 && predicted <= opt.noise;
        let free_step = d_norm < 0.5 * radius;
        if viol <= opt.constraint_tolerance
            && ((d_norm <= opt.tolerance && free_step) || stationarity <= opt.tolerance || resolved)
        {
            status = SqpStatus::Converged;
            iterations = k - 1;
            break;
        }
        // Penalty above the largest multiplier; allowed to relax by half an iteration, so that one
        // large multiplier far from the solution does not swamp the merit function with noise.
        let lambda_max = lambda.iter().fold(0.0_f64, |a, l| a.max(l.abs()));
        mu = (0.5 * mu).max(1.1 * lambda_max + 1e-6);
        let merit = |p: &Point| p.f / f_scale + mu * l1_violation(&kinds, &p.c);
        let phi0 = merit(&pt);
        let slope = g.dot(&d) - mu * (l1_violation(&kinds, &pt.c) - sol.elastic_violation);
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..12 {
            if spent + evaluations >= opt.max_evaluations {
                break;
            }
            let zt: Vec<f64> = z
                .iter()
                .zip(d.iter())
                .map(|(zi, di)| (zi + alpha * di).clamp(0.0, 1.0))
                .collect();
            evaluations += 1;
            // Armijo, relaxed by twice the noise level (Berahas, Byrd & Nocedal 2019, "Derivative-
            // free optimization of noisy functions via quasi-Newton methods", SIAM J. Optim. 29).
            let armijo =
                |p: &Point, a: f64| merit(p) <= phi0 + 1e-4 * a * slope.min(0.0) + 2.0 * opt.noise;
            let trial = nlp.evaluate(&scaling.to_x(&zt));
            if let Some(p) = trial {
                if armijo(&p, alpha) {
                    accepted = Some((zt, p));
                    break;
                }
                if alpha == 1.0 && spent + evaluations < opt.max_evaluations {
                    // Second-order correction (Fletcher 1982; Nocedal & Wright §15.6): re-solve the QP
                    // with the constraints' values at the trial point, c(z + d) + J (d' - d), against
                    // the Maratos effect.
                    let c_eq2 = pick(&p.c, &split.eq) - &j_eq * &d;
                    let c_in2 = pick(&p.c, &split.ineq) - &j_in * &d;
                    let soc = QpData {
                        c_eq: &c_eq2,
                        c_in: &c_in2,
                        ..data
                    };
                    if let Ok(corr) = qp::solve(&soc) {
                        let zc: Vec<f64> = z
                            .iter()
                            .zip(corr.d.iter())
                            .map(|(zi, di)| (zi + di).clamp(0.0, 1.0))
                            .collect();
                        evaluations += 1;
                        if let Some(pc) = nlp.evaluate(&scaling.to_x(&zc)) {
                            if armijo(&pc, 1.0) {
                                accepted = Some((zc, pc));
                                break;
                            }
                        }
                    }
                }
            }
            alpha *= 0.5;
        }
        let Some((zt, pt_new)) = accepted else {
            if spent + evaluations >= opt.max_evaluations {
                status = SqpStatus::MaxEvaluations;
                break;
            }
            if viol <= opt.constraint_tolerance && opt.noise > 0.0 && predicted <= 10.0 * opt.noise
            {
                // The promised decrease is within the objective's noise: nothing more to resolve.
                status = SqpStatus::Converged;
                break;
            }
            if radius > 1e-6 {
                radius *= 0.25;
                continue;
            }
            status = SqpStatus::LineSearchFailed;
            break;
        };
        if spent + evaluations + 2 * n > opt.max_evaluations {
            z = zt;
            pt = pt_new;
            status = SqpStatus::MaxEvaluations;
            break;
        }
        let Some(der_new) = differences(nlp, &scaling, &zt, &pt_new, &opt.steps, opt.scheme) else {
            status = SqpStatus::EvaluationFailed;
            break;
        };
        evaluations += der_new.evaluations;
        // Damped BFGS on the Lagrangian's gradient, with the new multipliers at both points.
        let lam = DVector::from_vec(lambda.clone());
        let grad_l =
            |dv: &super::gradient::Derivatives| &dv.g / f_scale + dv.jac.transpose() * &lam;
        let s = DVector::from_iterator(n, zt.iter().zip(&z).map(|(a, b)| a - b));
        let mut y = grad_l(&der_new) - grad_l(&der);
        let bs = &b * &s;
        let sbs = s.dot(&bs);
        if sbs > 1e-16 {
            let sy = s.dot(&y);
            if sy < 0.2 * sbs {
                let theta = 0.8 * sbs / (sbs - sy);
                y = &y * theta + &bs * (1.0 - theta);
            }
            let sy = s.dot(&y);
            b += &y * y.transpose() / sy - &bs * bs.transpose() / sbs;
        }
        let step = s.amax();
        if alpha == 1.0 && d_norm >= 0.9 * radius {
            radius = (2.0 * radius).min(1.0);
        } else if alpha < 1.0 {
            radius = (alpha * d_norm).max(1e-6);
        }
        let f_change = (pt_new.f - pt.f).abs() / f_scale;
        z = zt;
        pt = pt_new;
        der = der_new;
        history.push(HistoryRow {
            iteration: k,
            evaluations: spent + evaluations,
            objective: pt.f,
            max_violation: max_violation(&kinds, &pt.c),
            step_norm: step,
            merit: merit(&pt),
        });
        // SLSQP's test (Kraft 1988): the objective has stopped changing, on two steps running,
        // at a feasible point.
        if f_change <= opt.tolerance.max(opt.noise)
            && max_violation(&kinds, &pt.c) <= opt.constraint_tolerance
        {
            still += 1;
            if still >= 2 {
                status = SqpStatus::Converged;
                break;
            }
        } else {
            still = 0;
        }
    }
    let complementarity = split
        .ineq
        .iter()
        .map(|&i| (lambda[i] * pt.c[i]).abs())
        .fold(0.0, f64::max);
    SqpResult {
        status,
        max_violation: max_violation(&kinds, &pt.c),
        z,
        point: pt,
        iterations,
        evaluations,
        multipliers: lambda.iter().map(|l| l * f_scale).collect(),
        stationarity,
        complementarity: complementarity * f_scale,
        history,
    }
}
