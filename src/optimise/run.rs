//! One optimisation run: the methods in order, the verification of the optimum, and the record of
//! it all (`optimum.json`, `history.csv`).

use super::design::{DesignProblem, Goal};
use super::nlp::{max_violation, Nlp, Scaling};
use super::spec::{MethodChoice, Op, OptimiseSpec};
use super::sqp::{sqp, HistoryRow, SqpOptions, SqpStatus};
use super::swarm::{penalised_cost, swarm, SwarmOptions};
use serde::Serialize;
use std::collections::BTreeMap;
use std::sync::atomic::AtomicBool;

/// The record of a run, as written to `optimum.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Optimum {
    /// `converged`, or why not (`unverified`, `max_iterations`, `max_evaluations`, `interrupted`, ...).
    pub status: String,
    /// Whether the re-flight at a 100 times tighter tolerance agrees.
    pub verified: bool,
    /// `auto`, `sqp` or `swarm`.
    pub method: String,
    /// SQP iterations (swarm generations for `swarm`).
    pub iterations: usize,
    /// Flights flown, verification included.
    pub evaluations: usize,
    /// Swarm seed.
    pub seed: u64,
    /// The objective at the optimum.
    pub objective: ObjectiveRecord,
    /// Design variable path -> value.
    pub design: BTreeMap<String, f64>,
    /// Each design variable with its bounds, and which bound it ends on: an optimum on a bound
    /// is a statement about the bound.
    pub bounds: Vec<BoundRecord>,
    /// Each constraint at the optimum.
    pub constraints: Vec<ConstraintRecord>,
    /// KKT residuals.
    pub kkt: Kkt,
    /// The re-flight.
    pub verification: Verification,
    /// Things that differ between otherwise identical runs.
    pub run: RunInfo,
}

/// The objective.
#[derive(Debug, Clone, Serialize)]
pub struct ObjectiveRecord {
    /// `minimise`, `maximise` or `fit`.
    pub kind: String,
    /// The quantity (none for fits).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// Its value (the sum of squared normalised residuals for fits).
    pub value: f64,
    /// Fit terms at the optimum.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub fit: Vec<FitRecord>,
}

/// One fit term.
#[derive(Debug, Clone, Serialize)]
pub struct FitRecord {
    /// Quantity.
    pub quantity: String,
    /// Observed.
    pub target: f64,
    /// Uncertainty.
    pub sigma: f64,
    /// Flown.
    pub value: f64,
    /// (value - target) / sigma.
    pub residual: f64,
}

/// A design variable against its bounds.
#[derive(Debug, Clone, Serialize)]
pub struct BoundRecord {
    /// Dotted path.
    pub path: String,
    /// Value at the optimum.
    pub value: f64,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// `lower` or `upper` when the value is on that bound (within 1e-6 of the bounds' width),
    /// else null.
    pub active: Option<&'static str>,
}

impl BoundRecord {
    fn new(path: &str, value: f64, lower: f64, upper: f64) -> Self {
        let tol = 1e-6 * (upper - lower);
        BoundRecord {
            path: path.to_string(),
            value,
            lower,
            upper,
            active: if value <= lower + tol {
                Some("lower")
            } else if value >= upper - tol {
                Some("upper")
            } else {
                None
            },
        }
    }
}

/// One constraint.
#[derive(Debug, Clone, Serialize)]
pub struct ConstraintRecord {
    /// Quantity.
    pub quantity: String,
    /// Operator.
    pub op: Op,
    /// Bound.
    pub bound: f64,
    /// Value at the optimum.
    pub value: f64,
    /// Lagrange multiplier (objective units per constraint-scale unit; 0 when inactive).
    pub multiplier: f64,
    /// Within the constraint tolerance.
    pub satisfied: bool,
}

/// KKT residuals at the optimum.
#[derive(Debug, Clone, Serialize)]
pub struct Kkt {
    /// ||grad L||_inf in the unit box, scaled objective.
    pub stationarity: Option<f64>,
    /// Largest scaled violation.
    pub max_violation: Option<f64>,
    /// Largest |lambda c| over the inequalities.
    pub complementarity: Option<f64>,
    /// The objective's estimated noise (scaled), below which no decrease is resolved.
    pub noise_level: f64,
}

/// The optimum re-flown at a tighter tolerance.
#[derive(Debug, Clone, Serialize)]
pub struct Verification {
    /// Tolerance factor of the re-flight.
    pub tolerance_factor: f64,
    /// Objective at the run's tolerance.
    pub objective: Option<f64>,
    /// Objective at the tight tolerance.
    pub objective_tight: Option<f64>,
    /// Relative difference of the two.
    pub objective_difference: Option<f64>,
    /// Largest difference of the scaled constraints.
    pub max_constraint_difference: Option<f64>,
    /// Largest scaled violation at the tight tolerance.
    pub max_violation_tight: Option<f64>,
    /// The tolerance they are held to.
    pub tolerance: f64,
}

/// Wall time and threads: left out when comparing runs.
#[derive(Debug, Clone, Serialize)]
pub struct RunInfo {
    /// Wall time, s.
    pub wall_time_s: f64,
    /// Threads used.
    pub threads: usize,
}

/// What a run produced.
pub struct Outcome {
    /// The record.
    pub optimum: Optimum,
    /// The optimum design.
    pub x: Vec<f64>,
    /// History rows.
    pub history: Vec<HistoryRow>,
    /// Whether it converged and verified.
    pub success: bool,
    /// Whether it was interrupted.
    pub interrupted: bool,
}

/// Run the methods of `spec` on `design`.
pub fn run(
    design: &mut DesignProblem,
    spec: &OptimiseSpec,
    method: MethodChoice,
    seed: u64,
    max_evaluations: usize,
    stop: Option<&AtomicBool>,
) -> Outcome {
    let scaling = Scaling::of(design);
    let file = design.file_values();
    let x0: Vec<f64> = spec
        .variables
        .iter()
        .zip(&file)
        .map(|(v, &f)| {
            v.initial.unwrap_or(if f >= v.lower && f <= v.upper {
                f
            } else {
                0.5 * (v.lower + v.upper)
            })
        })
        .collect();
    let mut z = scaling.to_z(&x0);
    let steps: Vec<f64> = spec
        .variables
        .iter()
        .map(|v| {
            let width = v.upper - v.lower;
            (spec.sqp.step * v.scale.unwrap_or(width) / width).clamp(1e-12, 0.05)
        })
        .collect();
    let mut history = Vec::new();
    let mut iterations = 0;
    let mut status = SqpStatus::MaxIterations;
    let mut kkt = Kkt {
        stationarity: None,
        max_violation: None,
        complementarity: None,
        noise_level: 0.0,
    };
    let mut multipliers = vec![0.0; design.constraints.len()];
    let kinds = design.kinds().to_vec();
    // The start at the run's tolerance and 100 times tighter: the objective's scale, and the merit
    // function's noise (how much objective and constraints move between the two).
    let start = design.measure_at(&x0, 1.0).map(|m| m.0);
    let start_tight = design.measure_at(&x0, 0.01).map(|m| m.0);
    let f_scale = start.as_ref().map_or(1.0, |m| m.objective.abs().max(1.0));
    let noise = match (&start, &start_tight) {
        (Some(a), Some(b)) => {
            let dc: f64 = a
                .scaled
                .iter()
                .zip(&b.scaled)
                .map(|(p, q)| (p - q).abs())
                .sum();
            ((a.objective - b.objective).abs() / f_scale + dc).max(1e-15)
        }
        _ => 1e-9,
    };
    if matches!(method, MethodChoice::Auto | MethodChoice::Swarm) {
        let budget = if method == MethodChoice::Swarm {
            max_evaluations
        } else {
            max_evaluations / 2
        };
        let particles = spec.swarm.particles;
        let generations =
            (spec.swarm.iterations as usize).min((budget / particles).saturating_sub(1)) as u64;
        let opts = SwarmOptions {
            particles,
            iterations: generations,
            seed,
            penalty: spec.swarm.penalty,
            objective_scale: f_scale,
        };
        if let Ok(r) = swarm(design, opts) {
            let start_point = start.as_ref().map(|m| super::nlp::Point {
                f: m.objective,
                c: m.scaled.clone(),
            });
            let start_cost = penalised_cost(start_point.as_ref(), &kinds, opts.penalty, f_scale);
            let objective = if r.cost < start_cost {
                z = r.z.clone();
                design.evaluate(&scaling.to_x(&z)).map_or(f64::NAN, |p| p.f)
            } else {
                start_point.map_or(f64::NAN, |p| p.f)
            };
            iterations = r.iterations as usize;
            history.push(HistoryRow {
                iteration: 0,
                evaluations: design.evaluations(),
                objective,
                max_violation: f64::NAN,
                step_norm: 0.0,
                merit: r.cost.min(start_cost),
            });
        }
    }
    let interrupted = || stop.is_some_and(|s| s.load(std::sync::atomic::Ordering::Relaxed));
    if matches!(method, MethodChoice::Auto | MethodChoice::Sqp) && !interrupted() {
        let opts = SqpOptions {
            max_iterations: spec.sqp.max_iterations,
            max_evaluations,
            tolerance: spec.sqp.tolerance,
            constraint_tolerance: spec.sqp.constraint_tolerance,
            scheme: spec.sqp.difference,
            steps,
            trust_radius: spec.sqp.trust_radius,
            noise,
        };
        let r = sqp(design, &z, &opts, design.evaluations(), stop);
        status = r.status;
        iterations = r.iterations;
        z = r.z.clone();
        multipliers = r.multipliers.clone();
        kkt = Kkt {
            stationarity: r.stationarity.is_finite().then_some(r.stationarity),
            max_violation: r.max_violation.is_finite().then_some(r.max_violation),
            complementarity: r.complementarity.is_finite().then_some(r.complementarity),
            noise_level: noise,
        };
        let offset = history.len();
        history.extend(r.history.into_iter().map(|mut h| {
            h.iteration += offset;
            h
        }));
    }
    let x = scaling.to_x(&z);
    // Verification: the run's tolerance and 100 times tighter.
    let loose_run = design.measure_at(&x, 1.0);
    let tight = design.measure_at(&x, 0.01).map(|m| m.0);
    let loose = loose_run.as_ref().map(|m| m.0.clone());
    // Flights: the optimisers', the two of the start and the two of the verification.
    let flights = design.evaluations() + 4;
    let tol = spec.verify_tolerance;
    let (obj_diff, con_diff, viol_tight) = match (&loose, &tight) {
        (Some(a), Some(b)) => (
            Some((b.objective - a.objective).abs() / a.objective.abs().max(1.0)),
            Some(
                a.scaled
                    .iter()
                    .zip(&b.scaled)
                    .map(|(p, q)| (p - q).abs())
                    .fold(0.0, f64::max),
            ),
            Some(max_violation(&kinds, &b.scaled)),
        ),
        _ => (None, None, None),
    };
    let verified = matches!((obj_diff, con_diff, viol_tight), (Some(o), Some(c), Some(v))
        if o <= tol && c <= tol && v <= spec.sqp.constraint_tolerance + tol);
    if kkt.max_violation.is_none() {
        kkt.max_violation = loose.as_ref().map(|m| max_violation(&kinds, &m.scaled));
    }
    let was_interrupted = interrupted() || status == SqpStatus::Interrupted;
    let status_text = if was_interrupted {
        "interrupted".to_string()
    } else if method == MethodChoice::Swarm {
        if verified {
            "swarm_completed"
        } else {
            "unverified"
        }
        .to_string()
    } else if status == SqpStatus::Converged && !verified {
        "unverified".to_string()
    } else if status != SqpStatus::Converged
        && kkt
            .max_violation
            .is_some_and(|v| v > spec.sqp.constraint_tolerance)
    {
        // Stopped short at a point that violates the constraints: no feasible design was found.
        format!("infeasible ({})", status.as_str())
    } else {
        status.as_str().to_string()
    };
    let success = (status == SqpStatus::Converged || method == MethodChoice::Swarm)
        && verified
        && !was_interrupted;
    let (kind, quantity) = match &design.goal {
        Goal::Quantity { name, sign } => (
            if *sign > 0.0 { "minimise" } else { "maximise" },
            Some(name.clone()),
        ),
        Goal::Fit(_) => ("fit", None),
    };
    let fit = match (&design.goal, &loose_run) {
        (Goal::Fit(terms), Some((_, sv, v))) => terms
            .iter()
            .map(|(q, t, sg)| {
                let value = super::design::quantity(sv, v, q).unwrap_or(f64::NAN);
                FitRecord {
                    quantity: q.clone(),
                    target: *t,
                    sigma: *sg,
                    value,
                    residual: (value - t) / sg,
                }
            })
            .collect(),
        _ => Vec::new(),
    };
    let constraints = design
        .constraints
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let (value, scaled) = loose.as_ref().map_or((f64::NAN, f64::NAN), |m| {
                (m.constraint_values[i], m.scaled[i])
            });
            let satisfied = match c.op {
                Op::Equal => scaled.abs() <= spec.sqp.constraint_tolerance,
                _ => scaled <= spec.sqp.constraint_tolerance,
            };
            ConstraintRecord {
                quantity: c.quantity.clone(),
                op: c.op,
                bound: c.value,
                value,
                multiplier: multipliers.get(i).copied().unwrap_or(0.0),
                satisfied,
            }
        })
        .collect();
    let optimum = Optimum {
        status: status_text,
        verified,
        method: match method {
            MethodChoice::Auto => "auto",
            MethodChoice::Sqp => "sqp",
            MethodChoice::Swarm => "swarm",
        }
        .into(),
        iterations,
        evaluations: flights,
        seed,
        objective: ObjectiveRecord {
            kind: kind.into(),
            quantity,
            value: loose.as_ref().map_or(f64::NAN, |m| m.objective_value),
            fit,
        },
        design: design
            .paths
            .iter()
            .cloned()
            .zip(x.iter().copied())
            .collect(),
        bounds: spec
            .variables
            .iter()
            .zip(&x)
            .map(|(v, &xi)| BoundRecord::new(&v.path, xi, v.lower, v.upper))
            .collect(),
        constraints,
        kkt,
        verification: Verification {
            tolerance_factor: 0.01,
            objective: loose.as_ref().map(|m| m.objective_value),
            objective_tight: tight.as_ref().map(|m| m.objective_value),
            objective_difference: obj_diff,
            max_constraint_difference: con_diff,
            max_violation_tight: viol_tight,
            tolerance: tol,
        },
        run: RunInfo {
            wall_time_s: 0.0,
            threads: rayon::current_num_threads(),
        },
    };
    Outcome {
        optimum,
        x,
        history,
        success,
        interrupted: was_interrupted,
    }
}
