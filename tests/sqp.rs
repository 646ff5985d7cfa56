//! The SQP on standard problems with published optima.

use ascent::optimise::gradient::Scheme;
use ascent::optimise::nlp::{Kind, Nlp, Point, Scaling};
use ascent::optimise::sqp::{sqp, SqpOptions, SqpStatus};

struct Problem {
    lo: Vec<f64>,
    hi: Vec<f64>,
    kinds: Vec<Kind>,
    f: fn(&[f64]) -> (f64, Vec<f64>),
}

impl Nlp for Problem {
    fn lower(&self) -> &[f64] {
        &self.lo
    }
    fn upper(&self) -> &[f64] {
        &self.hi
    }
    fn kinds(&self) -> &[Kind] {
        &self.kinds
    }
    fn evaluate(&self, x: &[f64]) -> Option<Point> {
        let (f, c) = (self.f)(x);
        Some(Point { f, c })
    }
}

fn options(n: usize) -> SqpOptions {
    SqpOptions {
        max_iterations: 200,
        max_evaluations: 100_000,
        tolerance: 1e-9,
        constraint_tolerance: 1e-10,
        scheme: Scheme::Central,
        steps: vec![1e-6; n],
        trust_radius: 0.3,
        noise: 0.0,
    }
}

fn solve(p: &Problem, x0: &[f64]) -> (Vec<f64>, f64, ascent::optimise::sqp::SqpResult) {
    let s = Scaling::of(p);
    let r = sqp(p, &s.to_z(x0), &options(x0.len()), 0, None);
    assert_eq!(
        r.status,
        SqpStatus::Converged,
        "{:?} after {} iterations",
        r.status,
        r.iterations
    );
    (s.to_x(&r.z), r.point.f, r)
}

fn close(a: &[f64], b: &[f64], tol: f64) {
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() < tol, "{a:?} vs {b:?}");
    }
}

#[test]
fn hock_schittkowski_35() {
    // HS35: min 9 - 8x1 - 6x2 - 4x3 + 2x1^2 + 2x2^2 + x3^2 + 2x1x2 + 2x1x3,
    // x1 + x2 + 2x3 <= 3, x >= 0; x* = (4/3, 7/9, 4/9), f* = 1/9.
    let p = Problem {
        lo: vec![0.0; 3],
        hi: vec![10.0; 3],
        kinds: vec![Kind::AtMost],
        f: |x| {
            let f = 9.0 - 8.0 * x[0] - 6.0 * x[1] - 4.0 * x[2]
                + 2.0 * x[0] * x[0]
                + 2.0 * x[1] * x[1]
                + x[2] * x[2]
                + 2.0 * x[0] * x[1]
                + 2.0 * x[0] * x[2];
            (f, vec![x[0] + x[1] + 2.0 * x[2] - 3.0])
        },
    };
    let (x, f, r) = solve(&p, &[0.5, 0.5, 0.5]);
    close(&x, &[4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0], 1e-6);
    assert!((f - 1.0 / 9.0).abs() < 1e-6);
    // Multiplier of the active constraint: 2/9 (from the KKT conditions).
    assert!(
        (r.multipliers[0] - 2.0 / 9.0).abs() < 1e-5,
        "{:?}",
        r.multipliers
    );
}

#[test]
fn hock_schittkowski_71_from_its_infeasible_start() {
    // HS71: min x1 x4 (x1 + x2 + x3) + x3, x1 x2 x3 x4 >= 25, sum x^2 = 40, 1 <= x <= 5,
    // start (1, 5, 5, 1) (infeasible: sum x^2 = 52); f* = 17.0140173.
    let p = Problem {
        lo: vec![1.0; 4],
        hi: vec![5.0; 4],
        kinds: vec![Kind::AtMost, Kind::Equal],
        f: |x| {
            let f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
            (
                f,
                vec![
                    25.0 - x[0] * x[1] * x[2] * x[3],
                    x.iter().map(|v| v * v).sum::<f64>() - 40.0,
                ],
            )
        },
    };
    let (x, f, r) = solve(&p, &[1.0, 5.0, 5.0, 1.0]);
    close(&x, &[1.0, 4.742_999_63, 3.821_149_98, 1.379_408_29], 1e-6);
    assert!((f - 17.014_017_3).abs() < 1e-6, "{f}");
    assert!(r.max_violation < 1e-9);
}

#[test]
fn rosenbrock_in_the_unit_disk() {
    // min (1 - x)^2 + 100 (y - x^2)^2, x^2 + y^2 <= 1: x* = (0.7864152, 0.6176983), f* = 0.0456748.
    let p = Problem {
        lo: vec![-1.5, -1.5],
        hi: vec![1.5, 1.5],
        kinds: vec![Kind::AtMost],
        f: |x| {
            let f = (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2);
            (f, vec![x[0] * x[0] + x[1] * x[1] - 1.0])
        },
    };
    let (x, f, _) = solve(&p, &[-1.2, 1.0]);
    close(&x, &[0.786_415_2, 0.617_698_3], 1e-6);
    assert!((f - 0.045_674_8).abs() < 1e-6, "{f}");
}

#[test]
fn an_infeasible_start_with_inconsistent_linearisation_recovers() {
    // min x^2 + y^2 s.t. x y = 1 (equality), from (0.01, 3): the solution (1, 1), f = 2.
    let p = Problem {
        lo: vec![0.001, 0.001],
        hi: vec![4.0, 4.0],
        kinds: vec![Kind::Equal],
        f: |x| (x[0] * x[0] + x[1] * x[1], vec![x[0] * x[1] - 1.0]),
    };
    let (x, f, _) = solve(&p, &[0.01, 3.0]);
    close(&x, &[1.0, 1.0], 1e-6);
    assert!((f - 2.0).abs() < 1e-6);
}

#[test]
fn a_bound_constrained_optimum_on_the_box() {
    // min (x - 3)^2 + (y + 1)^2 in [0, 2] x [0, 2]: (2, 0).
    let p = Problem {
        lo: vec![0.0, 0.0],
        hi: vec![2.0, 2.0],
        kinds: vec![],
        f: |x| ((x[0] - 3.0).powi(2) + (x[1] + 1.0).powi(2), vec![]),
    };
    let (x, _, _) = solve(&p, &[1.0, 1.0]);
    close(&x, &[2.0, 0.0], 1e-9);
}

#[test]
fn an_inconsistent_linearisation_takes_the_elastic_qp() {
    // At x = 0.01 the linearised x^2 = 4 needs a step of 200, far outside the trust region:
    // the plain QP is infeasible and the elastic one moves toward feasibility. x* = 2.
    let p = Problem {
        lo: vec![0.01],
        hi: vec![3.0],
        kinds: vec![Kind::Equal],
        f: |x| (x[0], vec![x[0] * x[0] - 4.0]),
    };
    let (x, f, _) = solve(&p, &[0.01]);
    close(&x, &[2.0], 1e-7);
    assert!((f - 2.0).abs() < 1e-7);
}

#[test]
fn the_qp_reports_infeasibility_and_the_elastic_qp_relaxes_it() {
    use ascent::optimise::qp::{solve, solve_elastic, QpData};
    use nalgebra::{DMatrix, DVector};
    // d >= 1 and d <= -1 together; bounds [-5, 5].
    let b = DMatrix::identity(1, 1);
    let g = DVector::from_vec(vec![0.0]);
    let j_in = DMatrix::from_row_slice(2, 1, &[-1.0, 1.0]);
    let c_in = DVector::from_vec(vec![1.0, 1.0]);
    let none = DMatrix::zeros(0, 1);
    let empty = DVector::zeros(0);
    let (lo, hi) = (DVector::from_vec(vec![-5.0]), DVector::from_vec(vec![5.0]));
    let data = QpData {
        b: &b,
        g: &g,
        j_eq: &none,
        c_eq: &empty,
        j_in: &j_in,
        c_in: &c_in,
        lo: &lo,
        hi: &hi,
    };
    assert!(solve(&data).is_err());
    let e = solve_elastic(&data, 10.0).expect("elastic solves");
    assert!(e.d[0].abs() < 1e-6, "{}", e.d[0]);
    assert!((e.elastic_violation - 2.0).abs() < 1e-6);
    // clarabel's own example: B = [[4,1],[1,2]], g = [1,1], d1 + d2 = 1, d >= 0, d <= 0.7: (0.3, 0.7).
    let b = DMatrix::from_row_slice(2, 2, &[4.0, 1.0, 1.0, 2.0]);
    let g = DVector::from_vec(vec![1.0, 1.0]);
    let j_eq = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
    let c_eq = DVector::from_vec(vec![-1.0]);
    let none = DMatrix::zeros(0, 2);
    let (lo, hi) = (
        DVector::from_vec(vec![0.0, 0.0]),
        DVector::from_vec(vec![0.7, 0.7]),
    );
    let data = QpData {
        b: &b,
        g: &g,
        j_eq: &j_eq,
        c_eq: &c_eq,
        j_in: &none,
        c_in: &empty,
        lo: &lo,
        hi: &hi,
    };
    let s = solve(&data).expect("solves");
    assert!(
        (s.d[0] - 0.3).abs() < 1e-7 && (s.d[1] - 0.7).abs() < 1e-7,
        "{}",
        s.d
    );
    assert!((s.lambda_eq[0] + 2.9).abs() < 1e-6, "{:?}", s.lambda_eq);
}
