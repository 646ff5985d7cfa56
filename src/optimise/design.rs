//! The flight as a nonlinear program: design variables set by dotted path, one flight per
//! evaluation, the objective and constraints read from its summary.

use super::nlp::{Kind, Nlp, Point};
use super::spec::{Constraint, Op, OptimiseSpec};
use crate::flight::summary::{self, Summary};
use crate::flight::{self, FlyOptions};
use crate::problem::{paths, variation, Issue, Problem, Source};
use indicatif::ProgressBar;
use serde_json::Value;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// The objective as the optimisers minimise it.
#[derive(Debug, Clone)]
pub enum Goal {
    /// Minimise sign * quantity (sign -1 to maximise).
    Quantity {
        /// The quantity.
        name: String,
        /// +1 minimise, -1 maximise.
        sign: f64,
    },
    /// sum(((q - target) / sigma)^2).
    Fit(Vec<(String, f64, f64)>),
}

/// Everything one flight gives the optimiser, in the user's units.
#[derive(Debug, Clone)]
pub struct Measured {
    /// The objective as minimised (negated for maximisation).
    pub objective: f64,
    /// The objective's quantity as the user asked for it (the fit's sum of squares for fits).
    pub objective_value: f64,
    /// Each constraint's quantity.
    pub constraint_values: Vec<f64>,
    /// Each constraint in its scaled, optimiser form (<= 0 or = 0).
    pub scaled: Vec<f64>,
}

/// The design problem.
pub struct DesignProblem {
    base: Value,
    source: Arc<Source>,
    /// Variable paths.
    pub paths: Vec<String>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    kinds: Vec<Kind>,
    /// The goal.
    pub goal: Goal,
    /// Constraints.
    pub constraints: Vec<Constraint>,
    scales: Vec<f64>,
    tolerance_factor: f64,
    /// Whether the flights must coast after insertion (a quantity read depends on the coast).
    coast: bool,
    evaluations: AtomicUsize,
    progress: Option<ProgressBar>,
}

/// Does a summary quantity depend on the coast after insertion (the revolution of the in-orbit
/// check, the coast's lowest altitude, the final state)?
pub fn needs_coast(quantity: &str) -> bool {
    ["coast_", "final_state", "orbit.", "descent_", "impact_"]
        .iter()
        .any(|p| quantity.starts_with(p))
        || quantity.contains("lowest_altitude")
        || quantity.contains("in_orbit")
}

/// Look a quantity up: in the summary first, then among the problem's inputs.
pub fn quantity(summary: &Value, problem: &Value, name: &str) -> Option<f64> {
    paths::get_number(summary, name)
        .or_else(|_| paths::get_number(problem, name))
        .ok()
}

fn quantity_exists(summary: &Value, problem: &Value, name: &str) -> bool {
    let pointer = |v: &Value| {
        let p: String = name.split('.').map(|s| format!("/{s}")).collect();
        v.pointer(&p).is_some()
    };
    pointer(summary) || pointer(problem)
}

impl DesignProblem {
    /// Check the section against the problem and build the program. Every issue is reported.
    pub fn new(base: Value, source: Arc<Source>, spec: &OptimiseSpec) -> Result<Self, Vec<Issue>> {
        let mut issues = Vec::new();
        let typed = source.problem(&base).ok();
        let mut push = |path: String, found: String, allowed: &str| {
            issues.push(Issue {
                path,
                found,
                allowed: allowed.to_string(),
            })
        };
        if spec.variables.is_empty() {
            push(
                "optimise.variables".into(),
                "an empty list".into(),
                "allowed: at least one variable",
            );
        }
        for (i, v) in spec.variables.iter().enumerate() {
            let p = format!("optimise.variables.{i}");
            if let Err(e) = paths::get_number(&base, &v.path) {
                push(
                    format!("{p}.path"),
                    format!("\"{}\"", v.path),
                    &format!("allowed: a path to a number ({e})"),
                );
            } else if let Some(issue) = typed
                .as_ref()
                .and_then(|t| variation::check(t, &v.path, &format!("{p}.path")))
            {
                push(issue.path, issue.found, &issue.allowed);
            }
            if !(v.lower.is_finite() && v.upper.is_finite() && v.lower < v.upper) {
                push(
                    format!("{p}.lower"),
                    format!("{} to {}", v.lower, v.upper),
                    "allowed: finite bounds with lower < upper",
                );
            }
            if let Some(x0) = v.initial {
                if !(x0 >= v.lower && x0 <= v.upper) {
                    push(
                        format!("{p}.initial"),
                        x0.to_string(),
                        "allowed: a value within the bounds",
                    );
                }
            }
            if let Some(s) = v.scale {
                if !(s.is_finite() && s > 0.0) {
                    push(format!("{p}.scale"), s.to_string(), "allowed: above 0");
                }
            }
        }
        let goal = match (
            &spec.objective.minimise,
            &spec.objective.maximise,
            &spec.objective.fit,
        ) {
            (Some(q), None, None) => Goal::Quantity {
                name: q.clone(),
                sign: 1.0,
            },
            (None, Some(q), None) => Goal::Quantity {
                name: q.clone(),
                sign: -1.0,
            },
            (None, None, Some(terms)) if !terms.is_empty() => {
                for (i, t) in terms.iter().enumerate() {
                    if !(t.sigma.is_finite() && t.sigma > 0.0) {
                        push(
                            format!("optimise.objective.fit.{i}.sigma"),
                            t.sigma.to_string(),
                            "allowed: above 0",
                        );
                    }
                    if !t.target.is_finite() {
                        push(
                            format!("optimise.objective.fit.{i}.target"),
                            t.target.to_string(),
                            "allowed: a finite number",
                        );
                    }
                }
                Goal::Fit(
                    terms
                        .iter()
                        .map(|t| (t.quantity.clone(), t.target, t.sigma))
                        .collect(),
                )
            }
            _ => {
                push(
                    "optimise.objective".into(),
                    "not exactly one of minimise, maximise and fit".into(),
                    "allowed: {\"maximise\": \"vehicle.payload_mass_kg\"}, {\"minimise\": ...} or {\"fit\": [...]}",
                );
                Goal::Fit(Vec::new())
            }
        };
        let mut scales = Vec::new();
        for (i, c) in spec.constraints.iter().enumerate() {
            let s = c
                .scale
                .unwrap_or(if c.value != 0.0 { c.value.abs() } else { 1.0 });
            if !(s.is_finite() && s > 0.0 && c.value.is_finite()) {
                push(
                    format!("optimise.constraints.{i}"),
                    format!("value {} scale {s}", c.value),
                    "allowed: a finite value and a scale above 0",
                );
            }
            scales.push(s);
        }
        if spec.max_evaluations < 4 {
            push(
                "optimise.max_evaluations".into(),
                spec.max_evaluations.to_string(),
                "allowed: 4 or more",
            );
        }
        if !(spec.verify_tolerance.is_finite() && spec.verify_tolerance > 0.0) {
            push(
                "optimise.verify_tolerance".into(),
                spec.verify_tolerance.to_string(),
                "allowed: above 0",
            );
        }
        let s = &spec.sqp;
        if !(s.step > 0.0 && s.step < 0.1) {
            push(
                "optimise.sqp.step".into(),
                s.step.to_string(),
                "allowed: above 0 and below 0.1",
            );
        }
        if !(s.tolerance > 0.0 && s.constraint_tolerance > 0.0) {
            push(
                "optimise.sqp.tolerance".into(),
                format!("{} / {}", s.tolerance, s.constraint_tolerance),
                "allowed: above 0",
            );
        }
        if !(s.trust_radius > 0.0 && s.trust_radius <= 1.0) {
            push(
                "optimise.sqp.trust_radius".into(),
                s.trust_radius.to_string(),
                "allowed: above 0, at most 1",
            );
        }
        if spec.swarm.particles < 2 || spec.swarm.particles > 10_000 {
            push(
                "optimise.swarm.particles".into(),
                spec.swarm.particles.to_string(),
                "allowed: 2 to 10,000",
            );
        }
        if !issues.is_empty() {
            return Err(issues);
        }
        let kinds = spec
            .constraints
            .iter()
            .map(|c| {
                if c.op == Op::Equal {
                    Kind::Equal
                } else {
                    Kind::AtMost
                }
            })
            .collect();
        let coast = match &goal {
            Goal::Quantity { name, .. } => needs_coast(name),
            Goal::Fit(terms) => terms.iter().any(|(q, _, _)| needs_coast(q)),
        } || spec.constraints.iter().any(|c| needs_coast(&c.quantity));
        Ok(DesignProblem {
            base,
            source,
            paths: spec.variables.iter().map(|v| v.path.clone()).collect(),
            lower: spec.variables.iter().map(|v| v.lower).collect(),
            upper: spec.variables.iter().map(|v| v.upper).collect(),
            kinds,
            goal,
            constraints: spec.constraints.clone(),
            scales,
            tolerance_factor: 1.0,
            coast,
            evaluations: AtomicUsize::new(0),
            progress: None,
        })
    }

    /// Show progress on a bar (ticked once per flight).
    pub fn with_progress(mut self, bar: ProgressBar) -> Self {
        self.progress = Some(bar);
        self
    }

    /// Flights flown so far.
    pub fn evaluations(&self) -> usize {
        self.evaluations.load(Ordering::Relaxed)
    }

    /// The problem JSON with the design `x` applied.
    pub fn value_at(&self, x: &[f64]) -> Result<Value, paths::PathError> {
        let mut v = self.base.clone();
        for (p, &xi) in self.paths.iter().zip(x) {
            paths::set_number(&mut v, p, xi)?;
        }
        Ok(v)
    }

    /// The typed, validated problem at design `x`.
    pub fn problem_at(&self, x: &[f64]) -> Result<(Problem, Value), String> {
        let v = self.value_at(x).map_err(|e| e.to_string())?;
        let p = self.source.problem(&v).map_err(|e| e.to_string())?;
        Ok((p, v))
    }

    /// The design's values in the file (the start).
    pub fn file_values(&self) -> Vec<f64> {
        self.paths
            .iter()
            .map(|p| paths::get_number(&self.base, p).unwrap_or(f64::NAN))
            .collect()
    }

    /// Fly design `x` at `tolerance_factor` times the file's tolerance and summarise it.
    pub fn fly(
        &self,
        x: &[f64],
        tolerance_factor: f64,
        record: bool,
    ) -> Option<(flight::Flight, Summary, Value)> {
        let (p, v) = self.problem_at(x).ok()?;
        let options = FlyOptions {
            record,
            tolerance_factor,
            coast: self.coast || record,
            ..Default::default()
        };
        let f = flight::fly_with(&p, &options).ok()?;
        let s = summary::summarise(&p.name, &f, "");
        Some((f, s, v))
    }

    /// Objective and constraints of a flown design; `None` if the flight failed or a quantity is
    /// missing (null).
    pub fn measure(
        &self,
        flight: &flight::Flight,
        s: &Summary,
        problem: &Value,
    ) -> Option<Measured> {
        if !flight.status.is_success() {
            return None;
        }
        let sv = serde_json::to_value(s).ok()?;
        let (objective, objective_value) = match &self.goal {
            Goal::Quantity { name, sign } => {
                let q = quantity(&sv, problem, name)?;
                (sign * q, q)
            }
            Goal::Fit(terms) => {
                let mut sum = 0.0;
                for (q, target, sigma) in terms {
                    let r = (quantity(&sv, problem, q)? - target) / sigma;
                    sum += r * r;
                }
                (sum, sum)
            }
        };
        let mut values = Vec::with_capacity(self.constraints.len());
        let mut scaled = Vec::with_capacity(self.constraints.len());
        for (c, s) in self.constraints.iter().zip(&self.scales) {
            let q = quantity(&sv, problem, &c.quantity)?;
            values.push(q);
            scaled.push(match c.op {
                Op::AtMost | Op::Equal => (q - c.value) / s,
                Op::AtLeast => (c.value - q) / s,
            });
        }
        Some(Measured {
            objective,
            objective_value,
            constraint_values: values,
            scaled,
        })
    }

    /// Fly design `x` at `tolerance_factor` and measure it: the measurement, the summary as JSON
    /// and the problem as flown (for reading further quantities).
    pub fn measure_at(&self, x: &[f64], tolerance_factor: f64) -> Option<(Measured, Value, Value)> {
        let (f, s, v) = self.fly(x, tolerance_factor, false)?;
        let m = self.measure(&f, &s, &v)?;
        Some((m, serde_json::to_value(&s).ok()?, v))
    }

    /// Check that every quantity the objective and constraints name exists in a summary.
    pub fn check_quantities(&self, s: &Summary, problem: &Value) -> Vec<Issue> {
        let Ok(sv) = serde_json::to_value(s) else {
            return Vec::new();
        };
        let mut names: Vec<(String, String)> = match &self.goal {
            Goal::Quantity { name, sign } => vec![(
                format!(
                    "optimise.objective.{}",
                    if *sign > 0.0 { "minimise" } else { "maximise" }
                ),
                name.clone(),
            )],
            Goal::Fit(t) => t
                .iter()
                .enumerate()
                .map(|(i, (q, _, _))| (format!("optimise.objective.fit.{i}.quantity"), q.clone()))
                .collect(),
        };
        for (i, c) in self.constraints.iter().enumerate() {
            names.push((
                format!("optimise.constraints.{i}.quantity"),
                c.quantity.clone(),
            ));
        }
        names
            .into_iter()
            .filter(|(_, q)| !quantity_exists(&sv, problem, q))
            .map(|(path, q)| Issue {
                path,
                found: format!("\"{q}\""),
                allowed: "allowed: a key of summary.json (dotted, e.g. orbit.perigee_altitude_m) or a path of the problem".into(),
            })
            .collect()
    }

    /// A copy that flies at a different tolerance (for verification).
    pub fn set_tolerance_factor(&mut self, factor: f64) {
        self.tolerance_factor = factor;
    }
}

impl Nlp for DesignProblem {
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn kinds(&self) -> &[Kind] {
        &self.kinds
    }
    fn evaluate(&self, x: &[f64]) -> Option<Point> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        if let Some(p) = &self.progress {
            p.inc(1);
        }
        let (f, s, v) = self.fly(x, self.tolerance_factor, false)?;
        let m = self.measure(&f, &s, &v)?;
        Some(Point {
            f: m.objective,
            c: m.scaled,
        })
    }
}
