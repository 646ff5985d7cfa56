//! The problem file's `optimise` section.

use super::gradient::Scheme;
use serde::{Deserialize, Serialize};

/// What to optimise, over what, under which constraints, and how.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimiseSpec {
    /// Design variables by dotted path.
    pub variables: Vec<Variable>,
    /// The objective.
    pub objective: Objective,
    /// Constraints on summary quantities.
    #[serde(default)]
    pub constraints: Vec<Constraint>,
    /// `auto` (default: a swarm for a global start, then SQP), `sqp` or `swarm`.
    #[serde(default)]
    pub method: MethodChoice,
    /// Seed of the swarm's random generator (default 1).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Most flights in the whole run (default 5,000).
    #[serde(default = "default_max_evaluations")]
    pub max_evaluations: usize,
    /// SQP settings.
    #[serde(default)]
    pub sqp: SqpSpec,
    /// Swarm settings.
    #[serde(default)]
    pub swarm: SwarmSpec,
    /// Largest disagreement, relative, between the optimum and its re-flight at a 100 times
    /// tighter tolerance, before the result is called unverified (default 1e-5).
    #[serde(default = "default_verify")]
    pub verify_tolerance: f64,
}

fn default_seed() -> u64 {
    1
}
fn default_max_evaluations() -> usize {
    5_000
}
fn default_verify() -> f64 {
    1e-5
}

/// One design variable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    /// Dotted path of a number in the problem (as for `--set`).
    pub path: String,
    /// Lower bound, in the field's unit.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Start (default: the value in the file, or the middle of the bounds if that lies outside).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<f64>,
    /// Typical change of the variable: the finite-difference step is `sqp.step` times this (default:
    /// `sqp.step` times the width of the bounds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
}

/// Exactly one of the three forms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Objective {
    /// Minimise this quantity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub minimise: Option<String>,
    /// Maximise this quantity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub maximise: Option<String>,
    /// Minimise sum(((q - target) / sigma)^2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<Vec<FitTerm>>,
}

/// One observation of a least-squares fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitTerm {
    /// Summary quantity, e.g. `apogee_altitude_m`.
    pub quantity: String,
    /// Observed value.
    pub target: f64,
    /// Its uncertainty (> 0).
    pub sigma: f64,
}

/// A constraint `quantity op value`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constraint {
    /// Summary quantity (dotted into `summary.json`, e.g. `orbit.perigee_altitude_m`) or a problem
    /// input path.
    pub quantity: String,
    /// `>=`, `<=` or `=`.
    pub op: Op,
    /// The bound.
    pub value: f64,
    /// Scale of the constraint (default: |value|, or 1 for 0): violations are measured in it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
}

/// Constraint operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Op {
    /// At least.
    #[serde(rename = ">=")]
    AtLeast,
    /// At most.
    #[serde(rename = "<=")]
    AtMost,
    /// Equal.
    #[serde(rename = "=")]
    Equal,
}

impl Op {
    /// The operator as written in files.
    pub fn symbol(self) -> &'static str {
        match self {
            Op::AtLeast => ">=",
            Op::AtMost => "<=",
            Op::Equal => "=",
        }
    }
}

/// Optimisation methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MethodChoice {
    /// Swarm, then SQP.
    #[default]
    Auto,
    /// SQP from the initial design.
    Sqp,
    /// Swarm only.
    Swarm,
}

/// SQP settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SqpSpec {
    /// Most iterations (default 100).
    #[serde(default = "default_iterations")]
    pub max_iterations: usize,
    /// KKT and step tolerance, unit box (default 1e-6).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Constraint tolerance, in the constraints' scales (default 1e-6).
    #[serde(default = "default_tolerance")]
    pub constraint_tolerance: f64,
    /// `central` (default) or `forward` differences.
    #[serde(default)]
    pub difference: Scheme,
    /// Difference step as a fraction of the variable's scale (default 1e-4).
    #[serde(default = "default_step")]
    pub step: f64,
    /// First trust-region radius, fraction of the bounds (default 0.25).
    #[serde(default = "default_radius")]
    pub trust_radius: f64,
}

fn default_iterations() -> usize {
    100
}
fn default_tolerance() -> f64 {
    1e-6
}
fn default_step() -> f64 {
    1e-4
}
fn default_radius() -> f64 {
    0.25
}

impl Default for SqpSpec {
    fn default() -> Self {
        SqpSpec {
            max_iterations: default_iterations(),
            tolerance: default_tolerance(),
            constraint_tolerance: default_tolerance(),
            difference: Scheme::default(),
            step: default_step(),
            trust_radius: default_radius(),
        }
    }
}

/// Swarm settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwarmSpec {
    /// Particles (default 16).
    #[serde(default = "default_particles")]
    pub particles: usize,
    /// Generations after the first (default 20).
    #[serde(default = "default_generations")]
    pub iterations: u64,
    /// Penalty weight on scaled violations (default 100).
    #[serde(default = "default_penalty")]
    pub penalty: f64,
}

fn default_particles() -> usize {
    16
}
fn default_generations() -> u64 {
    20
}
fn default_penalty() -> f64 {
    100.0
}

impl Default for SwarmSpec {
    fn default() -> Self {
        SwarmSpec {
            particles: default_particles(),
            iterations: default_generations(),
            penalty: default_penalty(),
        }
    }
}
