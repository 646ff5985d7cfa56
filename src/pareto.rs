//! Pareto sweeps: the objective (payload) against one swept input (launch angle), with every other
//! design variable re-optimised at each point.
//!
//! The sweep is flown as two warm-started chains, one from each end toward the middle, run in
//! parallel: each point starts the SQP from its neighbour's optimum, and a point whose warm start
//! does not converge and verify is restarted globally (swarm, then SQP). A point is non-dominated
//! when no other verified point has at least its objective and a swept value at least as good (the
//! preferred direction is given: for a launch elevation, higher is usually preferred, since the
//! impact points move closer), one of the two strictly.

use crate::optimise::design::DesignProblem;
use crate::optimise::run::{self, Optimum};
use crate::optimise::spec::{MethodChoice, OptimiseSpec};
use crate::problem::{paths, Issue, Source};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// The sweep, from `--sweep PATH=FROM:TO:COUNT` or the problem's `pareto` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Dotted path of the swept number.
    pub path: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of points (2 or more).
    pub count: usize,
    /// Which end of the swept range is preferred in the trade: `high` (default) or `low`.
    #[serde(default)]
    pub prefer: Prefer,
}

/// The preferred direction of the swept value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Prefer {
    /// Higher values are better.
    #[default]
    High,
    /// Lower values are better.
    Low,
}

impl SweepSpec {
    /// Parse `PATH=FROM:TO:COUNT`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "--sweep `{text}`: allowed: PATH=FROM:TO:COUNT, e.g. launch.elevation_deg=60:89:30"
            )
        };
        let (path, range) = text.split_once('=').ok_or_else(bad)?;
        let parts: Vec<&str> = range.split(':').collect();
        if parts.len() != 3 || path.trim().is_empty() {
            return Err(bad());
        }
        let from: f64 = parts[0].trim().parse().map_err(|_| bad())?;
        let to: f64 = parts[1].trim().parse().map_err(|_| bad())?;
        let count: usize = parts[2].trim().parse().map_err(|_| bad())?;
        Ok(SweepSpec {
            path: path.trim().to_string(),
            from,
            to,
            count,
            prefer: Prefer::High,
        })
    }

    /// The swept values.
    pub fn values(&self) -> Vec<f64> {
        let n = self.count.max(1);
        (0..n)
            .map(|i| {
                if n == 1 {
                    self.from
                } else {
                    self.from + (self.to - self.from) * i as f64 / (n - 1) as f64
                }
            })
            .collect()
    }

    /// Range and consistency checks against the problem.
    pub fn check(&self, problem: &Value) -> Vec<Issue> {
        let mut issues = Vec::new();
        if let Err(e) = paths::get_number(problem, &self.path) {
            issues.push(Issue {
                path: "pareto.path".into(),
                found: format!("\"{}\"", self.path),
                allowed: format!("allowed: a path to a number ({e})"),
            });
        }
        if !(self.from.is_finite() && self.to.is_finite() && self.from != self.to) {
            issues.push(Issue {
                path: "pareto.from".into(),
                found: format!("{} to {}", self.from, self.to),
                allowed: "allowed: two different finite values".into(),
            });
        }
        if !(2..=1000).contains(&self.count) {
            issues.push(Issue {
                path: "pareto.count".into(),
                found: self.count.to_string(),
                allowed: "allowed: 2 to 1,000 points".into(),
            });
        }
        issues
    }
}

/// One point of the sweep.
#[derive(Debug, Clone)]
pub struct Point {
    /// The swept value.
    pub value: f64,
    /// The optimisation's record.
    pub optimum: Optimum,
    /// Whether a global restart was needed.
    pub restarted: bool,
    /// On the non-dominated front.
    pub non_dominated: bool,
}

impl Point {
    /// Converged (or a completed swarm) and verified.
    pub fn ok(&self) -> bool {
        self.optimum.verified
            && (self.optimum.status == "converged" || self.optimum.status == "swarm_completed")
    }
}

fn optimise_point(
    base: &Value,
    source: &Arc<Source>,
    spec: &OptimiseSpec,
    warm: Option<&[f64]>,
    sweep: &SweepSpec,
    value: f64,
    stop: Option<&AtomicBool>,
) -> Result<Point, Vec<Issue>> {
    let mut v = base.clone();
    paths::set_number(&mut v, &sweep.path, value).map_err(|e| {
        vec![Issue {
            path: "pareto.path".into(),
            found: sweep.path.clone(),
            allowed: e.to_string(),
        }]
    })?;
    let attempt = |method: MethodChoice, start: Option<&[f64]>| -> Result<Optimum, Vec<Issue>> {
        let mut s = spec.clone();
        if let Some(x) = start {
            for (var, &xi) in s.variables.iter_mut().zip(x) {
                var.initial = Some(xi.clamp(var.lower, var.upper));
            }
        }
        let mut design = DesignProblem::new(v.clone(), source.clone(), &s)?;
        Ok(run::run(&mut design, &s, method, s.seed, s.max_evaluations, stop).optimum)
    };
    let mut optimum = match warm {
        Some(x) => attempt(MethodChoice::Sqp, Some(x))?,
        None => attempt(MethodChoice::Auto, None)?,
    };
    let mut restarted = false;
    let converged = |o: &Optimum| o.verified && o.status == "converged";
    let interrupted = stop.is_some_and(|s| s.load(Ordering::Relaxed));
    if warm.is_some() && !converged(&optimum) && !interrupted {
        restarted = true;
        let global = attempt(MethodChoice::Auto, None)?;
        if converged(&global) || !converged(&optimum) {
            optimum = global;
        }
    }
    Ok(Point {
        value,
        optimum,
        restarted,
        non_dominated: false,
    })
}

fn chain(
    base: &Value,
    source: &Arc<Source>,
    spec: &OptimiseSpec,
    sweep: &SweepSpec,
    values: &[f64],
    tick: &(dyn Fn() + Sync),
    stop: Option<&AtomicBool>,
) -> Result<Vec<Point>, Vec<Issue>> {
    let mut out: Vec<Point> = Vec::with_capacity(values.len());
    for &value in values {
        if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            break;
        }
        let warm: Option<Vec<f64>> = out.last().filter(|p| p.ok()).map(|p| {
            spec.variables
                .iter()
                .map(|v| p.optimum.design.get(&v.path).copied().unwrap_or(f64::NAN))
                .collect()
        });
        out.push(optimise_point(
            base,
            source,
            spec,
            warm.as_deref(),
            sweep,
            value,
            stop,
        )?);
        tick();
    }
    Ok(out)
}

/// Run the sweep. `spec` is the problem's optimisation; the swept path is taken out of its design
/// variables if it is one. When `stop` is set, each chain ends after its current point (the points
/// done so far are returned; an interrupted point has status `interrupted`).
pub fn sweep(
    base: &Value,
    source: &Arc<Source>,
    spec: &OptimiseSpec,
    sweep: &SweepSpec,
    tick: &(dyn Fn() + Sync),
    stop: Option<&AtomicBool>,
) -> Result<Vec<Point>, Vec<Issue>> {
    let mut spec = spec.clone();
    spec.variables.retain(|v| v.path != sweep.path);
    if spec.variables.is_empty() {
        return Err(vec![Issue {
            path: "optimise.variables".into(),
            found: format!("only the swept `{}`", sweep.path),
            allowed: "allowed: at least one design variable besides the swept one".into(),
        }]);
    }
    let values = sweep.values();
    let mid = values.len().div_ceil(2);
    let (first, second) = values.split_at(mid);
    let reversed: Vec<f64> = second.iter().rev().copied().collect();
    let (a, b) = rayon::join(
        || chain(base, source, &spec, sweep, first, tick, stop),
        || chain(base, source, &spec, sweep, &reversed, tick, stop),
    );
    let mut points = a?;
    points.extend(b?.into_iter().rev());
    mark_front(&mut points, sweep.prefer);
    Ok(points)
}

/// Mark the non-dominated verified points.
pub fn mark_front(points: &mut [Point], prefer: Prefer) {
    let entries: Vec<(bool, f64, f64)> = points
        .iter()
        .map(|p| (p.ok(), p.value, p.optimum.objective.value))
        .collect();
    let maximise = points
        .first()
        .is_some_and(|p| p.optimum.objective.kind == "maximise");
    for (p, nd) in points
        .iter_mut()
        .zip(non_dominated(&entries, maximise, prefer))
    {
        p.non_dominated = nd;
    }
}

/// Which of (usable, swept value, objective) entries no other usable entry dominates: another is at
/// least as good in both the objective (`maximise` or not) and the swept value (`prefer`), and
/// strictly better in one.
pub fn non_dominated(entries: &[(bool, f64, f64)], maximise: bool, prefer: Prefer) -> Vec<bool> {
    let better_value = |a: f64, b: f64| match prefer {
        Prefer::High => a >= b,
        Prefer::Low => a <= b,
    };
    let better_objective = |a: f64, b: f64| if maximise { a >= b } else { a <= b };
    entries
        .iter()
        .enumerate()
        .map(|(i, &(ok_i, v_i, f_i))| {
            ok_i && !entries.iter().enumerate().any(|(j, &(ok_j, v_j, f_j))| {
                j != i
                    && ok_j
                    && better_objective(f_j, f_i)
                    && better_value(v_j, v_i)
                    && (f_j != f_i || v_j != v_i)
            })
        })
        .collect()
}
