//! The record of a run, as written to `optimum.json`.

use crate::optimise::spec::Op;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How a run ended: `optimum.json`'s `status`, written in snake case (the strings of the
/// files before it was typed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// The first-order conditions hold and the re-flight (and any independent Monte Carlo)
    /// agrees.
    Converged,
    /// Converged, or the swarm completed, but a re-flight or the Monte Carlo disagrees.
    Unverified,
    /// The SQP stopped by a progress test (`stalled_by` says which) at a feasible point.
    Stalled,
    /// Stopped at a point that violates the constraints: no feasible design was found.
    Infeasible,
    /// The SQP's iteration limit, at a feasible point.
    MaxIterations,
    /// The evaluation budget, at a feasible point.
    MaxEvaluations,
    /// The QP subproblem could not be solved.
    QpFailed,
    /// The start could not be flown.
    EvaluationFailed,
    /// Stopped from outside (Ctrl-C).
    Interrupted,
    /// The swarm ran its generations (a swarm has no optimality test).
    SwarmCompleted,
    /// The swarm could not run.
    SwarmFailed,
}

impl RunStatus {
    /// The name written in files.
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Converged => "converged",
            RunStatus::Unverified => "unverified",
            RunStatus::Stalled => "stalled",
            RunStatus::Infeasible => "infeasible",
            RunStatus::MaxIterations => "max_iterations",
            RunStatus::MaxEvaluations => "max_evaluations",
            RunStatus::QpFailed => "qp_failed",
            RunStatus::EvaluationFailed => "evaluation_failed",
            RunStatus::Interrupted => "interrupted",
            RunStatus::SwarmCompleted => "swarm_completed",
            RunStatus::SwarmFailed => "swarm_failed",
        }
    }
    /// Every status, for documents and tests.
    pub const ALL: [RunStatus; 11] = [
        RunStatus::Converged,
        RunStatus::Unverified,
        RunStatus::Stalled,
        RunStatus::Infeasible,
        RunStatus::MaxIterations,
        RunStatus::MaxEvaluations,
        RunStatus::QpFailed,
        RunStatus::EvaluationFailed,
        RunStatus::Interrupted,
        RunStatus::SwarmCompleted,
        RunStatus::SwarmFailed,
    ];
    /// An answer: converged, or a completed swarm.
    pub fn is_answer(self) -> bool {
        matches!(self, RunStatus::Converged | RunStatus::SwarmCompleted)
    }
    /// The status of an SQP's own ending.
    pub fn of_sqp(s: crate::optimise::sqp::SqpStatus) -> Self {
        use crate::optimise::sqp::SqpStatus;
        match s {
            SqpStatus::Converged => RunStatus::Converged,
            SqpStatus::Stalled(_) => RunStatus::Stalled,
            SqpStatus::MaxIterations => RunStatus::MaxIterations,
            SqpStatus::MaxEvaluations => RunStatus::MaxEvaluations,
            SqpStatus::QpFailed => RunStatus::QpFailed,
            SqpStatus::EvaluationFailed => RunStatus::EvaluationFailed,
            SqpStatus::Interrupted => RunStatus::Interrupted,
        }
    }
}

impl std::fmt::Display for RunStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl PartialEq<&str> for RunStatus {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

/// The record of a run, as written to `optimum.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Optimum {
    /// How it ended ([`RunStatus`]).
    pub status: RunStatus,
    /// The SQP's own ending (`converged`, `stalled`, ...), and for a stall the test that stopped
    /// it (`small_step`, `objective_unchanged`, `line_search_failed`, `noise_limited`).
    pub sqp_status: Option<String>,
    /// The stall test, when the SQP stalled.
    pub stalled_by: Option<String>,
    /// Why it ended, in words: the test that stopped it and the measures against their tolerances.
    pub reason: String,
    /// Whether the re-flight at a 100 times tighter tolerance agrees.
    pub verified: bool,
    /// `auto`, `sqp` or `swarm`.
    pub method: String,
    /// SQP iterations (swarm generations for `swarm`).
    pub iterations: usize,
    /// Flights flown, verification included.
    pub evaluations: usize,
    /// Swarm and noise-probe seed.
    pub seed: u64,
    /// The swarm stage, when one ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub swarm: Option<SwarmRecord>,
    /// The functions' noise, as last measured.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise: Option<NoiseRecord>,
    /// The objective at the optimum.
    pub objective: ObjectiveRecord,
    /// Design variable path -> value.
    #[serde(deserialize_with = "nan::map")]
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
    /// The independent Monte Carlo that verified a chance-constrained optimum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chance: Option<ChanceRecord>,
    /// The most probable design phase, when the start missed a joint probability constraint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub most_probable: Option<super::MostProbableRecord>,
    /// The `--set` overrides the run was made with (none: the file as written).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub overrides: Vec<crate::flight::summary::Setting>,
}

/// The verification of a chance-constrained optimum by an independent Monte Carlo.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ChanceRecord {
    /// Flights.
    pub samples: usize,
    /// Seed (not the optimisation's).
    pub seed: u64,
    /// The requirements (the problem's `montecarlo.requirements`), as text.
    pub requirements: Vec<String>,
    /// The share required.
    pub required: f64,
    /// Flights meeting every requirement.
    pub successes: usize,
    /// Their share.
    pub probability: f64,
    /// Its 95 % Wilson interval.
    pub wilson_low_95: f64,
    /// Upper end.
    pub wilson_high_95: f64,
    /// Whether the share's lower 95 % bound meets the required one.
    pub passed: bool,
    /// The share of the flights in a lasting orbit (orbital problems), and its 95 % Wilson
    /// interval.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub in_orbit: Option<crate::montecarlo::statistics::Probability>,
}

/// The objective.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ObjectiveRecord {
    /// `minimise`, `maximise` or `fit`.
    pub kind: String,
    /// The quantity (none for fits).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// Its value (the sum of squared normalised residuals for fits).
    #[serde(deserialize_with = "nan::f64")]
    pub value: f64,
    /// Fit terms at the optimum.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fit: Vec<FitRecord>,
}

/// One fit term.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FitRecord {
    /// Quantity.
    pub quantity: String,
    /// Observed.
    #[serde(deserialize_with = "nan::f64")]
    pub target: f64,
    /// Uncertainty.
    #[serde(deserialize_with = "nan::f64")]
    pub sigma: f64,
    /// Flown.
    #[serde(deserialize_with = "nan::f64")]
    pub value: f64,
    /// (value - target) / sigma.
    #[serde(deserialize_with = "nan::f64")]
    pub residual: f64,
}

/// A design variable against its bounds.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BoundRecord {
    /// Dotted path.
    pub path: String,
    /// Value at the optimum.
    #[serde(deserialize_with = "nan::f64")]
    pub value: f64,
    /// Lower bound.
    #[serde(deserialize_with = "nan::f64")]
    pub lower: f64,
    /// Upper bound.
    #[serde(deserialize_with = "nan::f64")]
    pub upper: f64,
    /// `lower` or `upper` when the value is on that bound (within 1e-6 of the bounds' width),
    /// else null.
    pub active: Option<String>,
}

impl BoundRecord {
    /// The record of a variable's value against its bounds.
    pub fn new(path: &str, value: f64, lower: f64, upper: f64) -> Self {
        let tol = 1e-6 * (upper - lower);
        BoundRecord {
            path: path.to_string(),
            value,
            lower,
            upper,
            active: if value <= lower + tol {
                Some("lower".into())
            } else if value >= upper - tol {
                Some("upper".into())
            } else {
                None
            },
        }
    }
}

/// One constraint.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ConstraintRecord {
    /// Quantity.
    pub quantity: String,
    /// Operator.
    pub op: Op,
    /// Bound.
    #[serde(deserialize_with = "nan::f64")]
    pub bound: f64,
    /// Value at the optimum.
    #[serde(deserialize_with = "nan::f64")]
    pub value: f64,
    /// Lagrange multiplier (objective units per constraint-scale unit; 0 when inactive).
    #[serde(deserialize_with = "nan::f64")]
    pub multiplier: f64,
    /// Within the constraint tolerance.
    pub satisfied: bool,
}

/// KKT residuals at the optimum (null where they could not be measured).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Kkt {
    /// ||grad f + J' lambda||_inf over the free variables, scaled objective per unit box.
    pub stationarity: Option<f64>,
    /// The tolerance it is held to: `optimise.sqp.tolerance`, or what the measured noise lets
    /// finite differences resolve where that is larger.
    pub stationarity_tolerance: Option<f64>,
    /// Largest scaled violation.
    pub max_violation: Option<f64>,
    /// The tolerance it is held to (`optimise.sqp.constraint_tolerance`).
    #[serde(deserialize_with = "nan::f64")]
    pub constraint_tolerance: f64,
    /// Largest |lambda c| over the inequalities, scaled objective.
    pub complementarity: Option<f64>,
}

/// The swarm stage.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SwarmRecord {
    /// Generations run after the first.
    pub generations: u64,
    /// Flights.
    pub flights: usize,
    /// Flights that failed (costed as infeasible).
    pub failed_flights: usize,
    /// One of their causes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// Whether its best particle replaced the start.
    pub improved_start: bool,
    /// Why the swarm could not run, if it could not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// One function's noise.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct NoiseEstimate {
    /// The function (`objective` or the constraint's quantity).
    pub function: String,
    /// Standard deviation, in the optimiser's units (objective as minimised; constraints scaled).
    #[serde(deserialize_with = "nan::f64")]
    pub sigma: f64,
    /// In words: the estimate and the difference order it came from, or why there is none.
    pub estimate: String,
}

/// The noise probe.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct NoiseRecord {
    /// How it was measured.
    pub method: String,
    /// Where: the SQP's start, or its last point when it was measured again there before a stall.
    pub at: String,
    /// Flights.
    pub flights: usize,
    /// Each function.
    pub functions: Vec<NoiseEstimate>,
    /// Why the probe failed, if it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

/// The optimum re-flown at a tighter tolerance.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Verification {
    /// Tolerance factor of the re-flight.
    #[serde(deserialize_with = "nan::f64")]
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
    #[serde(deserialize_with = "nan::f64")]
    pub tolerance: f64,
    /// Why a re-flight could not be measured, if one could not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

/// Numbers written by serde_json, where NaN becomes `null`, read back (null as NaN).
pub(super) mod nan {
    use serde::{Deserialize, Deserializer};
    use std::collections::BTreeMap;

    pub fn f64<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }

    pub fn map<'de, D: Deserializer<'de>>(d: D) -> Result<BTreeMap<String, f64>, D::Error> {
        let m: BTreeMap<String, Option<f64>> = BTreeMap::deserialize(d)?;
        Ok(m.into_iter()
            .map(|(k, v)| (k, v.unwrap_or(f64::NAN)))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::RunStatus;

    #[test]
    fn run_statuses_are_written_as_the_strings_of_the_files_before_them() {
        let old = [
            "converged",
            "unverified",
            "stalled",
            "infeasible",
            "max_iterations",
            "max_evaluations",
            "qp_failed",
            "evaluation_failed",
            "interrupted",
            "swarm_completed",
            "swarm_failed",
        ];
        for (s, name) in RunStatus::ALL.iter().zip(old) {
            assert_eq!(serde_json::to_value(s).expect("json"), name);
            assert_eq!(s.as_str(), name);
            let back: RunStatus = serde_json::from_value(name.into()).expect("back");
            assert_eq!(back, *s);
        }
        assert!(serde_json::from_value::<RunStatus>("done".into()).is_err());
    }
}
