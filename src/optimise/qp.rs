//! The SQP's quadratic subproblem, solved by clarabel (an interior-point conic solver).
//!
//! min 1/2 d' B d + g' d  s.t.  c_eq + J_eq d = 0,  c_in + J_in d <= 0,  lo <= d <= hi.
//! In clarabel's form A d + s = b, s in {0}^m_eq x R+^(m_in + 2n): rows [J_eq; J_in; I; -I],
//! b = [-c_eq; -c_in; hi; -lo]. Its dual z satisfies B d + g + A' z = 0, so z holds the Lagrange
//! multipliers of L = f + lambda' c directly (`docs/sources/crates.md` §1, verified).
//!
//! When the linearised constraints are inconsistent, [`solve_elastic`] relaxes them with slacks
//! penalised in L1 (Gill, Murray & Saunders, SNOPT's elastic mode, SIAM Review 47, 2005).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus,
    SupportedConeT::{NonnegativeConeT, ZeroConeT},
};
use nalgebra::{DMatrix, DVector};
use thiserror::Error;

/// Why a QP gave no step.
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum QpError {
    /// clarabel ended with this status.
    #[error("QP solver status {0}")]
    Status(String),
    /// The data were refused.
    #[error("QP setup: {0}")]
    Setup(String),
}

/// A QP's solution.
#[derive(Debug, Clone)]
pub struct QpSolution {
    /// The step.
    pub d: DVector<f64>,
    /// Multipliers of the equality constraints.
    pub lambda_eq: Vec<f64>,
    /// Multipliers of the inequality constraints (>= 0).
    pub lambda_in: Vec<f64>,
    /// Multipliers of the upper and lower bounds, per variable (upper - lower).
    pub lambda_bounds: Vec<f64>,
    /// L1 norm of the linearised violation the step leaves: the elastic slacks (0 for a QP whose
    /// linearised constraints are met; the SQP sets it for a step it shortens).
    pub elastic_violation: f64,
}

/// Dense to clarabel CSC, keeping the upper triangle only when `upper`.
fn to_csc(m: &DMatrix<f64>, upper: bool) -> CscMatrix<f64> {
    let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    for c in 0..m.ncols() {
        for r in 0..m.nrows() {
            if (!upper || r <= c) && m[(r, c)] != 0.0 {
                rows.push(r);
                cols.push(c);
                vals.push(m[(r, c)]);
            }
        }
    }
    CscMatrix::new_from_triplets(m.nrows(), m.ncols(), rows, cols, vals)
}

/// The QP's data.
pub struct QpData<'a> {
    /// Hessian model B (positive definite).
    pub b: &'a DMatrix<f64>,
    /// Objective gradient.
    pub g: &'a DVector<f64>,
    /// Equality Jacobian rows and values.
    pub j_eq: &'a DMatrix<f64>,
    /// Equality values.
    pub c_eq: &'a DVector<f64>,
    /// Inequality Jacobian.
    pub j_in: &'a DMatrix<f64>,
    /// Inequality values.
    pub c_in: &'a DVector<f64>,
    /// Lower bounds on d.
    pub lo: &'a DVector<f64>,
    /// Upper bounds on d.
    pub hi: &'a DVector<f64>,
}

/// Solve min 1/2 x'Px + q'x, A x + s = b, s in the cones, scaled first: x = sigma x~ (sigma
/// the size of the step's box) and the objective divided by kappa (its size over that box), so
/// that clarabel's absolute tolerances are relative to the problem's own scale: near an optimum
/// the step and the model's decrease are tiny (steps of 1e-9, decreases of 1e-15) and unscaled
/// they would sit below the solver's tolerances. The duals are mapped back: z = kappa z~ / sigma.
fn run(
    p: &DMatrix<f64>,
    q: &[f64],
    a: &DMatrix<f64>,
    b: &[f64],
    m_eq: usize,
    m_in: usize,
    sigma: f64,
) -> Result<(Vec<f64>, Vec<f64>), QpError> {
    let sigma = sigma.max(f64::MIN_POSITIVE);
    let q_max = q.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let kappa = (sigma * sigma * p.amax())
        .max(sigma * q_max)
        .max(f64::MIN_POSITIVE);
    let p_s = p * (sigma * sigma / kappa);
    let q_s: Vec<f64> = q.iter().map(|v| v * sigma / kappa).collect();
    let b_s: Vec<f64> = b.iter().map(|v| v / sigma).collect();
    let settings = DefaultSettingsBuilder::<f64>::default()
        .verbose(false)
        .max_iter(200)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .build()
        .map_err(|e| QpError::Setup(e.to_string()))?;
    let cones = [ZeroConeT(m_eq), NonnegativeConeT(m_in)];
    let mut solver = DefaultSolver::new(
        &to_csc(&p_s, true),
        &q_s,
        &to_csc(a, false),
        &b_s,
        &cones,
        settings,
    )
    .map_err(|e| QpError::Setup(e.to_string()))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok((
            solver.solution.x.iter().map(|v| v * sigma).collect(),
            solver
                .solution
                .z
                .iter()
                .map(|v| v * kappa / sigma)
                .collect(),
        )),
        other => Err(QpError::Status(format!("{other:?}"))),
    }
}

/// The size of a step box: the largest |bound|.
fn box_size(lo: &DVector<f64>, hi: &DVector<f64>) -> f64 {
    lo.amax().max(hi.amax())
}

/// Solve the QP as posed.
pub fn solve(data: &QpData<'_>) -> Result<QpSolution, QpError> {
    let n = data.g.len();
    let (me, mi) = (data.c_eq.len(), data.c_in.len());
    let eye = DMatrix::<f64>::identity(n, n);
    let mut a = DMatrix::<f64>::zeros(me + mi + 2 * n, n);
    a.rows_mut(0, me).copy_from(data.j_eq);
    a.rows_mut(me, mi).copy_from(data.j_in);
    a.rows_mut(me + mi, n).copy_from(&eye);
    a.rows_mut(me + mi + n, n).copy_from(&(-&eye));
    let b: Vec<f64> = (-data.c_eq)
        .iter()
        .chain((-data.c_in).iter())
        .chain(data.hi.iter())
        .chain((-data.lo).iter())
        .copied()
        .collect();
    let (x, z) = run(
        data.b,
        data.g.as_slice(),
        &a,
        &b,
        me,
        mi + 2 * n,
        box_size(data.lo, data.hi),
    )?;
    Ok(QpSolution {
        d: DVector::from_vec(x),
        lambda_eq: z[..me].to_vec(),
        lambda_in: z[me..me + mi].to_vec(),
        lambda_bounds: (0..n)
            .map(|i| z[me + mi + i] - z[me + mi + n + i])
            .collect(),
        elastic_violation: 0.0,
    })
}

/// Solve the elastic QP: the constraints relaxed by slacks s+, s- (equalities) and t
/// (inequalities) >= 0, with rho (sum s+ + s- + t) added to the objective.
pub fn solve_elastic(data: &QpData<'_>, rho: f64) -> Result<QpSolution, QpError> {
    let n = data.g.len();
    let (me, mi) = (data.c_eq.len(), data.c_in.len());
    let nv = n + 2 * me + mi;
    let mut p = DMatrix::<f64>::zeros(nv, nv);
    p.view_mut((0, 0), (n, n)).copy_from(data.b);
    let mut q = vec![rho; nv];
    q[..n].copy_from_slice(data.g.as_slice());
    // Rows: equalities (m_eq), inequalities (m_in), d upper (n), d lower (n), slacks >= 0 (nv - n).
    let rows = me + mi + 2 * n + (nv - n);
    let mut a = DMatrix::<f64>::zeros(rows, nv);
    let mut b = vec![0.0; rows];
    for i in 0..me {
        for j in 0..n {
            a[(i, j)] = data.j_eq[(i, j)];
        }
        a[(i, n + i)] = -1.0;
        a[(i, n + me + i)] = 1.0;
        b[i] = -data.c_eq[i];
    }
    for i in 0..mi {
        for j in 0..n {
            a[(me + i, j)] = data.j_in[(i, j)];
        }
        a[(me + i, n + 2 * me + i)] = -1.0;
        b[me + i] = -data.c_in[i];
    }
    for j in 0..n {
        a[(me + mi + j, j)] = 1.0;
        b[me + mi + j] = data.hi[j];
        a[(me + mi + n + j, j)] = -1.0;
        b[me + mi + n + j] = -data.lo[j];
    }
    for k in 0..nv - n {
        a[(me + mi + 2 * n + k, n + k)] = -1.0;
    }
    let (x, z) = run(&p, &q, &a, &b, me, rows - me, box_size(data.lo, data.hi))?;
    Ok(QpSolution {
        d: DVector::from_vec(x[..n].to_vec()),
        lambda_eq: z[..me].to_vec(),
        lambda_in: z[me..me + mi].to_vec(),
        lambda_bounds: (0..n)
            .map(|i| z[me + mi + i] - z[me + mi + n + i])
            .collect(),
        elastic_violation: x[n..].iter().sum(),
    })
}
