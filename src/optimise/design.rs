//! The flight as a nonlinear program: design variables set by dotted path, one flight per
//! evaluation, the objective and constraints read from its summary.

use super::nlp::{EvalError, Kind, Nlp, Point};
use super::spec::{Constraint, Op, OptimiseSpec};
use crate::flight::summary::{self, Summary};
use crate::flight::{self, FlyOptions};
use crate::problem::dispersion::Dispersion;
use crate::problem::variants::Variants;
use crate::problem::{paths, study, Issue, Problem, Source};
use indicatif::ProgressBar;
use serde_json::Value;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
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
    /// The joint probability constraint's share as its quantile sees it (the smooth share the
    /// most-probable-design phase maximises), when the program has one.
    pub chance_share: Option<f64>,
}

/// The design problem.
pub struct DesignProblem {
    base: Value,
    /// The designs' problem trees (the base without its study sections, a design written in).
    variants: Variants,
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
    /// The chance constraints' dispersed flights (common random numbers), if any.
    chance: Option<Chance>,
    /// Set from outside (Ctrl-C): evaluations then fail at once, so that every stage (a swarm's
    /// generation, a gradient) ends promptly and the run keeps its best point.
    stop: Option<&'static AtomicBool>,
}

/// The quantity of a joint probability constraint: the share of dispersed flights that meet every
/// `montecarlo.requirements` entry.
pub const REQUIREMENTS_MET: &str = "montecarlo.requirements_met";

/// The dispersed flights chance constraints are taken over: the same samples for every design.
struct Chance {
    /// Trees with the variables and the dispersed numbers written in.
    variants: Variants,
    /// For each written path: the variable it is (its index in the design), if it is one.
    variable: Vec<Option<usize>>,
    /// For each written path: its value in the file.
    file_value: Vec<f64>,
    /// For each written path: its dispersion, if dispersed.
    dispersion: Vec<Option<Dispersion>>,
    /// Offsets of each sample, per written path (0 where not dispersed).
    offsets: Vec<Vec<f64>>,
    /// The percentile constraints: (constraint index, percentile, samples). A joint
    /// probability constraint (`montecarlo.requirements_met >= p`) is the (1 - p) quantile of
    /// the requirements' smallest scaled margin, which must be at least 0.
    constraints: Vec<(usize, f64, usize)>,
    /// The requirements a joint probability constraint counts (empty without one).
    requirements: Vec<Constraint>,
    /// The samples' tolerance against the file's: `montecarlo.rtol / integrator.rtol` (1 without
    /// a `montecarlo.rtol`), so that the design's samples fly as its verification's do.
    rtol_factor: f64,
}

/// Whether a quantity is an angle defined modulo 360 deg (orbital node, argument of perigee,
/// anomaly, longitude, azimuth): constraints and fits on it compare across 0/360 without a kink.
pub fn is_periodic(quantity: &str) -> bool {
    [
        "raan_deg",
        "arg_perigee_deg",
        "true_anomaly_deg",
        "longitude_deg",
        "azimuth_deg",
    ]
    .iter()
    .any(|s| quantity.ends_with(s))
}

/// `q` re-expressed in the 360-deg branch nearest `reference` when `quantity` is periodic (so a
/// constraint near 0/360 is smooth: the wrap moves to the far side of the circle), else `q`.
pub fn near(quantity: &str, q: f64, reference: f64) -> f64 {
    if is_periodic(quantity) {
        reference + (q - reference + 180.0).rem_euclid(360.0) - 180.0
    } else {
        q
    }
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

pub use crate::flight::summary::quantity;

/// Does `name` name a number of the summary or the problem? The insertion of a first guess
/// that falls short of orbit is not in its summary: its quantities are checked against the
/// insertion's fields (its flights are failures until the optimiser reaches orbit, not a
/// misspelt name).
fn quantity_exists(summary: &Value, problem: &Value, name: &str) -> bool {
    let pointer = |v: &Value, name: &str| {
        let p: String = name.split('.').map(|s| format!("/{s}")).collect();
        v.pointer(&p).is_some()
    };
    let unreached = || {
        let Some(rest) = name.strip_prefix("insertion.") else {
            return false;
        };
        if summary.get("insertion").is_some() {
            return false;
        }
        match rest.split_once('.') {
            Some(("orbit" | "orbit_of_date", element)) => {
                pointer(summary, &format!("orbit.{element}"))
            }
            Some(_) => false,
            None => matches!(
                rest,
                "time_s" | "altitude_m" | "mass_kg" | "in_orbit" | "lowest_altitude_m"
            ),
        }
    };
    name == REQUIREMENTS_MET || pointer(summary, name) || pointer(problem, name) || unreached()
}

impl DesignProblem {
    /// Check the section against the problem (the same checks as every command's, in
    /// [`crate::problem::study::check_optimise`]) and build the program. Every issue is reported.
    pub fn new(base: Value, source: Arc<Source>, spec: &OptimiseSpec) -> Result<Self, Vec<Issue>> {
        let typed = source.problem(&base).map_err(|e| match e {
            crate::problem::ProblemError::Invalid { issues, .. } => issues,
            other => vec![Issue {
                path: "(top level)".into(),
                found: String::new(),
                allowed: other.to_string(),
            }],
        })?;
        let retype = |v: &Value| source.physical_issues(v);
        let issues = study::check_optimise(spec, &base, &typed, &retype);
        if !issues.is_empty() {
            return Err(issues);
        }
        let goal = match (
            &spec.objective.minimise,
            &spec.objective.maximise,
            &spec.objective.fit,
        ) {
            (Some(q), _, _) => Goal::Quantity {
                name: q.clone(),
                sign: 1.0,
            },
            (None, Some(q), _) => Goal::Quantity {
                name: q.clone(),
                sign: -1.0,
            },
            (None, None, terms) => Goal::Fit(
                terms
                    .iter()
                    .flatten()
                    .map(|t| (t.quantity.clone(), t.target, t.sigma))
                    .collect(),
            ),
        };
        let scales = spec
            .constraints
            .iter()
            .map(|c| c.scale_or_default())
            .collect();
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
        } || spec.constraints.iter().any(|c| needs_coast(&c.quantity))
            || (spec
                .constraints
                .iter()
                .any(|c| c.quantity == REQUIREMENTS_MET)
                && typed
                    .montecarlo
                    .as_ref()
                    .is_some_and(|m| m.requirements.iter().any(|r| needs_coast(&r.quantity))));
        let paths: Vec<String> = spec.variables.iter().map(|v| v.path.clone()).collect();
        let variants = Variants::new(&base, &paths);
        let chance = Chance::new(&base, &typed, spec, &paths);
        Ok(DesignProblem {
            variants,
            base,
            source,
            paths,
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
            chance,
            stop: None,
        })
    }

    /// Show progress on a bar (ticked once per flight).
    pub fn set_progress(&mut self, bar: ProgressBar) {
        self.progress = Some(bar);
    }

    /// Make evaluations fail at once when `stop` is set.
    pub fn set_stop(&mut self, stop: Option<&'static AtomicBool>) {
        self.stop = stop;
    }

    /// Where the problem's files are read from.
    pub fn source(&self) -> Arc<Source> {
        self.source.clone()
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

    /// The typed, validated problem at design `x` (with its study sections, as written out).
    pub fn problem_at(&self, x: &[f64]) -> Result<(Problem, Value), String> {
        let v = self.value_at(x).map_err(|e| e.to_string())?;
        let p = self.source.problem(&v).map_err(|e| e.to_string())?;
        Ok((p, v))
    }

    /// Call `f` on the problem tree a flight of design `x` is typed from: the base without its
    /// study sections (a flight does not read them), the design written into a scratch copy
    /// (the paths were checked to name numbers) that is kept for the next design, so that no
    /// evaluation clones the tree.
    fn with_design<R>(
        &self,
        x: &[f64],
        f: impl FnOnce(&Value) -> Result<R, EvalError>,
    ) -> Result<R, EvalError> {
        self.variants.with(x, f).unwrap_or_else(|(path, xi)| {
            Err(EvalError(format!(
                "the design {} cannot be written: {path} = {xi}",
                self.describe(x)
            )))
        })
    }

    /// Type, fly and summarise the problem tree `v` of design `x`.
    fn fly_value(
        &self,
        v: &Value,
        x: &[f64],
        tolerance_factor: f64,
        record: bool,
    ) -> Result<(flight::Flight, Summary), EvalError> {
        let p = self.source.problem(v).map_err(|e| {
            EvalError(format!(
                "the design {} is not a valid problem: {e}",
                self.describe(x)
            ))
        })?;
        let options = FlyOptions {
            record,
            tolerance_factor,
            coast: self.coast || record,
            drops: record,
            ..Default::default()
        };
        let f = flight::fly_with(&p, &options).map_err(|e| {
            EvalError(format!(
                "the design {} cannot be flown: {e}",
                self.describe(x)
            ))
        })?;
        let s = summary::summarise(&p.name, &f, "");
        Ok((f, s))
    }

    /// The design's values in the file (the start).
    pub fn file_values(&self) -> Vec<f64> {
        self.paths
            .iter()
            .map(|p| paths::get_number(&self.base, p).unwrap_or(f64::NAN))
            .collect()
    }

    /// Fly design `x` at `tolerance_factor` times the file's tolerance and summarise it; the
    /// problem tree as flown (without the study sections) comes with it.
    pub fn fly(
        &self,
        x: &[f64],
        tolerance_factor: f64,
        record: bool,
    ) -> Result<(flight::Flight, Summary, Value), EvalError> {
        self.with_design(x, |v| {
            let (f, s) = self.fly_value(v, x, tolerance_factor, record)?;
            Ok((f, s, v.clone()))
        })
    }

    /// A design in words: `path = value` for each variable.
    pub fn describe(&self, x: &[f64]) -> String {
        self.paths
            .iter()
            .zip(x)
            .map(|(p, v)| format!("{p} = {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Objective and constraints of a flown design; an error if the flight failed or a quantity
    /// is missing (null) in it.
    pub fn measure(
        &self,
        flight: &flight::Flight,
        s: &Summary,
        problem: &Value,
    ) -> Result<Measured, EvalError> {
        if !flight.status.is_success() {
            return Err(EvalError(format!(
                "the flight ended {}{}",
                flight.status.as_str(),
                flight
                    .message
                    .as_ref()
                    .map_or(String::new(), |m| format!(": {m}"))
            )));
        }
        let sv = serde_json::to_value(s)
            .map_err(|e| EvalError(format!("cannot read the flight's summary: {e}")))?;
        let read = |name: &str| {
            quantity(&sv, problem, name).ok_or_else(|| {
                EvalError(format!(
                    "the flight gives no value of {name} (it did not happen)"
                ))
            })
        };
        let (objective, objective_value) = match &self.goal {
            Goal::Quantity { name, sign } => {
                let q = read(name)?;
                (sign * q, q)
            }
            Goal::Fit(terms) => {
                let mut sum = 0.0;
                for (q, target, sigma) in terms {
                    let r = (near(q, read(q)?, *target) - target) / sigma;
                    sum += r * r;
                }
                (sum, sum)
            }
        };
        let mut values = Vec::with_capacity(self.constraints.len());
        let mut scaled = Vec::with_capacity(self.constraints.len());
        for (c, s) in self.constraints.iter().zip(&self.scales) {
            if c.quantity == REQUIREMENTS_MET {
                // Its value is the dispersed flights' (apply_chance); none from one flight.
                values.push(f64::NAN);
                scaled.push(f64::NAN);
                continue;
            }
            let q = near(&c.quantity, read(&c.quantity)?, c.value);
            values.push(q);
            scaled.push(match c.op {
                Op::AtMost | Op::Equal => (q - c.value) / s,
                Op::AtLeast => (c.value - q) / s,
            });
        }
        Ok(Measured {
            objective,
            objective_value,
            constraint_values: values,
            scaled,
            chance_share: None,
        })
    }

    /// Fly design `x` at `tolerance_factor` and measure it: the measurement, the summary as JSON
    /// and the problem as flown (for reading further quantities).
    pub fn measure_at(
        &self,
        x: &[f64],
        tolerance_factor: f64,
    ) -> Result<(Measured, Value, Value), EvalError> {
        let (f, s, v) = self.fly(x, tolerance_factor, false)?;
        let mut m = self.measure(&f, &s, &v)?;
        self.apply_chance(x, tolerance_factor, &mut m)?;
        let sv = serde_json::to_value(&s)
            .map_err(|e| EvalError(format!("cannot read the flight's summary: {e}")))?;
        Ok((m, sv, v))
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
        if let Some(ch) = &self.chance {
            for (i, r) in ch.requirements.iter().enumerate() {
                names.push((
                    format!("montecarlo.requirements.{i}.quantity"),
                    r.quantity.clone(),
                ));
            }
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

    /// Replace each chance constraint's nominal value in `m` by its percentile over the
    /// dispersed flights of design `x`.
    fn apply_chance(
        &self,
        x: &[f64],
        tolerance_factor: f64,
        m: &mut Measured,
    ) -> Result<(), EvalError> {
        let Some(ch) = &self.chance else {
            return Ok(());
        };
        let n = ch.offsets.len();
        let indices: Vec<usize> = (0..n).collect();
        let flown = crate::batch::run(&indices, self.stop, None, |i| {
            self.chance_sample(ch, x, i, tolerance_factor * ch.rtol_factor)
        });
        if flown.len() < n {
            return Err(EvalError("stopped from outside (Ctrl-C)".into()));
        }
        for (k, &(ci, pct, count)) in ch.constraints.iter().enumerate() {
            let c = &self.constraints[ci];
            if c.quantity == REQUIREMENTS_MET {
                self.apply_joint(ch, &flown, (ci, pct, count), m);
                continue;
            }
            let mut q: Vec<f64> = flown
                .iter()
                .take(count)
                .filter_map(|(_, v)| v.as_ref().map(|v| v[k]))
                .filter(|q| !q.is_nan())
                .collect();
            let failed = count.min(n) - q.len();
            let Some(worst) = (match c.op {
                Op::AtLeast => q.iter().copied().reduce(f64::min),
                _ => q.iter().copied().reduce(f64::max),
            }) else {
                return Err(EvalError(format!(
                    "no dispersed flight of the design {} gives {}",
                    self.describe(x),
                    c.quantity
                )));
            };
            // A failed flight counts as a violation: the worst of the others, or a whole scale
            // beyond the limit if that is worse.
            let violated = match c.op {
                Op::AtLeast => worst.min(c.value - self.scales[ci]),
                _ => worst.max(c.value + self.scales[ci]),
            };
            q.extend(std::iter::repeat_n(violated, failed));
            q.sort_by(f64::total_cmp);
            let value = crate::montecarlo::statistics::harrell_davis(&q, pct);
            m.constraint_values[ci] = value;
            m.scaled[ci] = match c.op {
                Op::AtMost | Op::Equal => (value - c.value) / self.scales[ci],
                Op::AtLeast => (c.value - value) / self.scales[ci],
            };
        }
        Ok(())
    }

    /// A joint probability constraint from the dispersed flights: its value is the share of
    /// them meeting every requirement; its residual, smooth in the design under common random
    /// numbers, is minus the Harrell-Davis (1 - p) quantile of the smallest scaled margin (a
    /// failed flight misses by 1, a whole scale).
    fn apply_joint(
        &self,
        ch: &Chance,
        flown: &[(usize, Option<Vec<f64>>)],
        (ci, pct, count): (usize, f64, usize),
        m: &mut Measured,
    ) {
        let first = ch.constraints.len();
        let mut margins: Vec<f64> = flown
            .iter()
            .take(count)
            .map(|(_, v)| {
                v.as_ref().map_or(-1.0, |v| {
                    ch.requirements
                        .iter()
                        .enumerate()
                        .map(|(r, req)| {
                            // A requirement's quantity the flight lacks: missed by a scale.
                            let m = req.margin(v[first + r]);
                            if m.is_nan() {
                                -1.0
                            } else {
                                m
                            }
                        })
                        .fold(f64::INFINITY, f64::min)
                })
            })
            .collect();
        let met = margins.iter().filter(|&&x| x >= 0.0).count();
        margins.sort_by(f64::total_cmp);
        let quantile = crate::montecarlo::statistics::harrell_davis(&margins, pct);
        m.constraint_values[ci] = met as f64 / margins.len().max(1) as f64;
        m.scaled[ci] = -quantile;
        m.chance_share = Some(crate::montecarlo::statistics::harrell_davis_share(
            &margins, 0.0,
        ));
    }

    /// The chance constraints' quantities in dispersed flight `i` of design `x` (`None`: the
    /// flight failed or lacks one).
    fn chance_sample(
        &self,
        ch: &Chance,
        x: &[f64],
        i: usize,
        tolerance_factor: f64,
    ) -> Option<Vec<f64>> {
        let values: Vec<f64> = (0..ch.variable.len())
            .map(|k| {
                let v = ch.variable[k].map_or(ch.file_value[k], |j| x[j]);
                match &ch.dispersion[k] {
                    Some(d) => d.written(d.apply(v, ch.offsets[i][k])),
                    None => v,
                }
            })
            .collect();
        ch.variants
            .with(&values, |v| {
                let (f, s) = self.fly_value(v, x, tolerance_factor, false).ok()?;
                // A flight that did not end well fails its sample, as in the Monte Carlo that
                // verifies the optimum.
                if !f.status.is_success() {
                    return None;
                }
                let sv = serde_json::to_value(&s).ok()?;
                let values = ch
                    .constraints
                    .iter()
                    .map(|&(ci, _, _)| &self.constraints[ci])
                    .chain(&ch.requirements)
                    .map(|c| {
                        if c.quantity == REQUIREMENTS_MET {
                            return f64::NAN;
                        }
                        // A quantity the flight lacks (no lowest altitude for an orbit that
                        // does not last) misses its constraint, not the flight's others.
                        quantity(&sv, v, &c.quantity)
                            .map_or(f64::NAN, |q| near(&c.quantity, q, c.value))
                    })
                    .collect();
                Some(values)
            })
            .ok()
            .flatten()
    }

    /// The dispersed flights per evaluation (0 without chance constraints).
    pub fn chance_samples(&self) -> usize {
        self.chance.as_ref().map_or(0, |c| c.offsets.len())
    }

    /// One evaluation, as the optimisers count it: design `x` flown, measured, and its chance
    /// constraints applied over its dispersed flights.
    pub fn evaluate_measured(&self, x: &[f64]) -> Result<Measured, EvalError> {
        if self.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            return Err(EvalError("stopped from outside (Ctrl-C)".into()));
        }
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        if let Some(p) = &self.progress {
            p.inc(1);
        }
        self.with_design(x, |v| {
            let (f, s) = self.fly_value(v, x, self.tolerance_factor, false)?;
            let mut m = self.measure(&f, &s, v)?;
            self.apply_chance(x, self.tolerance_factor, &mut m)?;
            Ok(m)
        })
    }

    /// The joint probability constraint (`montecarlo.requirements_met`): its index among the
    /// constraints and the share its design samples must reach (the target, backed off).
    pub fn joint(&self) -> Option<(usize, f64)> {
        let ch = self.chance.as_ref()?;
        ch.constraints
            .iter()
            .find(|&&(ci, _, _)| self.constraints[ci].quantity == REQUIREMENTS_MET)
            .map(|&(ci, pct, _)| (ci, 1.0 - pct / 100.0))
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
    fn evaluate(&self, x: &[f64]) -> Result<Point, EvalError> {
        self.evaluate_measured(x).map(|m| Point {
            f: m.objective,
            c: m.scaled,
        })
    }
}

/// The share the design's `n` samples must meet so that a true share of `p` clears the lower
/// 95 % bound of a verification of `verify` flights: p + 1.96 (sqrt(p (1 - p) / n) +
/// sqrt(p (1 - p) / verify)), at most 1 - 1 / (2 n) (a quantile the samples can give).
pub fn back_off(p: f64, n: usize, verify: usize) -> f64 {
    let v = p * (1.0 - p);
    let up = p + 1.96 * ((v / n.max(1) as f64).sqrt() + (v / verify.max(1) as f64).sqrt());
    up.min(1.0 - 0.5 / n.max(1) as f64)
}

impl Chance {
    /// The dispersed flights of `spec`'s percentile constraints, if it has any.
    fn new(
        base: &Value,
        typed: &Problem,
        spec: &OptimiseSpec,
        variables: &[String],
    ) -> Option<Chance> {
        let constraints: Vec<(usize, f64, usize)> = spec
            .constraints
            .iter()
            .enumerate()
            .filter_map(|(i, c)| {
                let samples = c.samples.unwrap_or(study::DEFAULT_CHANCE_SAMPLES);
                if c.quantity == REQUIREMENTS_MET {
                    // At least p of the flights: the margin's (1 - p) quantile, p backed off by
                    // the sampling errors of the design's samples and of the verification.
                    let p = match &spec.chance {
                        Some(ch) if ch.back_off => back_off(c.value, samples, ch.samples),
                        _ => c.value,
                    };
                    return Some((i, 100.0 * (1.0 - p), samples));
                }
                c.percentile.map(|p| (i, p, samples))
            })
            .collect();
        let joint = spec
            .constraints
            .iter()
            .any(|c| c.quantity == REQUIREMENTS_MET);
        let requirements = match (&typed.montecarlo, joint) {
            (Some(mc), true) => mc.requirements.clone(),
            _ => Vec::new(),
        };
        if constraints.is_empty() {
            return None;
        }
        let mut paths: Vec<String> = variables.to_vec();
        for d in &typed.dispersions {
            if !paths.contains(&d.path) {
                paths.push(d.path.clone());
            }
        }
        let dispersion: Vec<Option<Dispersion>> = paths
            .iter()
            .map(|p| typed.dispersions.iter().find(|d| d.path == *p).cloned())
            .collect();
        let seed = typed.montecarlo.as_ref().map_or(1, |m| m.seed);
        let n = constraints.iter().map(|c| c.2).max().unwrap_or(0);
        let offsets = (0..n)
            .map(|i| {
                dispersion
                    .iter()
                    .map(|d| {
                        d.as_ref()
                            .map_or(0.0, |d| crate::montecarlo::draw::offset(d, seed, i as u64))
                    })
                    .collect()
            })
            .collect();
        Some(Chance {
            variants: Variants::new(base, &paths),
            variable: paths
                .iter()
                .map(|p| variables.iter().position(|v| v == p))
                .collect(),
            file_value: paths
                .iter()
                .map(|p| paths::get_number(base, p).unwrap_or(f64::NAN))
                .collect(),
            dispersion,
            offsets,
            constraints,
            requirements,
            rtol_factor: typed
                .montecarlo
                .as_ref()
                .and_then(|m| m.rtol)
                .map_or(1.0, |r| r / typed.integrator.rtol),
        })
    }
}
