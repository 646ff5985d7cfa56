//! One optimisation run: the start, the swarm (for a global start), the noise probe, the SQP, the
//! verification of the optimum, and the record of it all (`optimum.json`, `history.csv`).

mod probable;
mod record;

pub use probable::MostProbableRecord;

pub use record::*;

use super::design::{DesignProblem, Goal, Measured};
use super::nlp::{max_violation, Nlp, Point, Scaling};
use super::noise;
use super::spec::{MethodChoice, Op, OptimiseSpec};
use super::sqp::{self, HistoryRow, Noise, Observer, SqpOptions, SqpResult, SqpStatus};
use super::swarm::{penalised_cost, swarm, SwarmOptions};
use serde::Serialize;
use serde_json::Value;
use std::sync::atomic::{AtomicBool, Ordering};

/// Tolerance factor of the verification re-flight.
const VERIFY_FACTOR: f64 = 0.01;

/// One row of `history.csv`: an SQP iterate, its objective in the user's units (the quantity as
/// asked for, not negated for maximisation).
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct HistoryRecord {
    /// Iteration, from 0 (the SQP's start); the last equals the iterations reported.
    pub iteration: usize,
    /// Flights so far, the run's whole count.
    pub flights: usize,
    /// The objective's quantity (the sum of squared normalised residuals for a fit).
    pub objective: f64,
    /// Largest constraint violation, in the constraints' scales.
    pub max_violation_scaled: f64,
    /// KKT stationarity residual, scaled objective per unit box.
    pub stationarity_scaled: f64,
    /// Infinity norm of the step that led here, unit box.
    pub step_unit_box: f64,
    /// Merit function (scaled objective plus penalty).
    pub merit_scaled: f64,
    /// Trust-region radius for the next step, unit box.
    pub trust_radius_unit_box: f64,
}

/// What a run produced.
pub struct Outcome {
    /// The record.
    pub optimum: Optimum,
    /// The optimum design.
    pub x: Vec<f64>,
    /// History rows.
    pub history: Vec<HistoryRecord>,
    /// Whether it converged and verified.
    pub success: bool,
    /// Whether it was interrupted.
    pub interrupted: bool,
}

/// The run's observer: keeps the history, stops the SQP on Ctrl-C, and probes the noise where
/// the SQP is about to stall (recording the last probe).
struct Watch<'a> {
    rows: Vec<HistoryRow>,
    stop: Option<&'static AtomicBool>,
    design: &'a DesignProblem,
    steps: &'a [f64],
    seed: u64,
    probe: Option<noise::ProbeResult>,
}

impl Observer for Watch<'_> {
    fn iteration(&mut self, row: &HistoryRow) {
        self.rows.push(*row);
    }
    fn stop(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }
    fn noise_at(&mut self, z: &[f64]) -> Option<(Noise, usize)> {
        let probe = noise::probe(self.design, z, self.steps, self.seed);
        let spent = probe.evaluations;
        let measured = probe.failure.is_none().then(|| noise_levels(&probe));
        self.probe = Some(probe);
        measured.map(|n| (n, spent))
    }
}

/// The levels of a probe's estimates.
fn noise_levels(probe: &noise::ProbeResult) -> Noise {
    Noise {
        objective: probe.objective.level(),
        constraints: probe.constraints.iter().map(|e| e.level()).collect(),
    }
}

/// The fixed inputs of a run.
struct Setup<'a> {
    spec: &'a OptimiseSpec,
    method: MethodChoice,
    seed: u64,
    budget: usize,
    scaling: Scaling,
    x0: Vec<f64>,
    steps: Vec<f64>,
}

impl<'a> Setup<'a> {
    fn new(
        design: &DesignProblem,
        spec: &'a OptimiseSpec,
        method: MethodChoice,
        seed: u64,
        budget: usize,
    ) -> Self {
        let file = design.file_values();
        let x0 = spec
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
        let steps = spec
            .variables
            .iter()
            .map(|v| {
                let width = v.upper - v.lower;
                (spec.sqp.step * v.scale.unwrap_or(width) / width).clamp(1e-12, 0.05)
            })
            .collect();
        Setup {
            spec,
            method,
            seed,
            budget,
            scaling: Scaling::of(design),
            x0,
            steps,
        }
    }
    fn uses_swarm(&self) -> bool {
        matches!(self.method, MethodChoice::Auto | MethodChoice::Swarm)
    }
    fn uses_sqp(&self) -> bool {
        matches!(self.method, MethodChoice::Auto | MethodChoice::Sqp)
    }
}

/// Run the methods of `spec` on `design`.
pub fn run(
    design: &mut DesignProblem,
    spec: &OptimiseSpec,
    method: MethodChoice,
    seed: u64,
    max_evaluations: usize,
    stop: Option<&'static AtomicBool>,
) -> Outcome {
    design.set_stop(stop);
    let setup = Setup::new(design, spec, method, seed, max_evaluations);
    let interrupted = || stop.is_some_and(|s| s.load(Ordering::Relaxed));
    let start = match design.measure_at(&setup.x0, 1.0) {
        Ok(m) => m.0,
        Err(e) => {
            let reason = format!("the start cannot be flown: {e}");
            return finish(design, &setup, setup.x0.clone(), Ending::failed(reason));
        }
    };
    let mut z = setup.scaling.to_z(&setup.x0);
    let mut ending = Ending::default();
    if setup.uses_swarm() {
        let (record, best) = swarm_stage(design, &setup, &start);
        if let Some(best) = best {
            z = best;
        }
        ending.swarm = Some(record);
    }
    if setup.uses_sqp() && !interrupted() {
        if let Some(best) = probable::stage(design, &setup, &z, stop, &mut ending) {
            z = best;
        }
    }
    let unreachable = ending.most_probable.as_ref().is_some_and(|p| !p.reached);
    if setup.uses_sqp() && !interrupted() && !unreachable {
        let probe = noise::probe(design, &z, &setup.steps, setup.seed);
        ending.noise = Some(noise_record(design, &probe, "the SQP's start"));
        let r = sqp_stage(design, &setup, &z, noise_levels(&probe), stop, &mut ending);
        z.clone_from(&r.z);
        ending.sqp = Some(r);
    }
    ending.interrupted = interrupted();
    let x = setup.scaling.to_x(&z);
    if ending.interrupted {
        // The best point's record is flown to the end: an interrupted flight has no values.
        design.set_stop(None);
    }
    finish(design, &setup, x, ending)
}

/// What the stages left for the record.
#[derive(Default)]
struct Ending {
    swarm: Option<SwarmRecord>,
    noise: Option<NoiseRecord>,
    sqp: Option<SqpResult>,
    rows: Vec<HistoryRow>,
    start_failure: Option<String>,
    interrupted: bool,
    most_probable: Option<MostProbableRecord>,
}

impl Ending {
    fn failed(reason: String) -> Self {
        Ending {
            start_failure: Some(reason),
            ..Default::default()
        }
    }
}

/// The swarm from the whole box; its best particle replaces the start if it costs less.
fn swarm_stage(
    design: &DesignProblem,
    setup: &Setup,
    start: &Measured,
) -> (SwarmRecord, Option<Vec<f64>>) {
    let spec = setup.spec;
    let budget = if setup.method == MethodChoice::Swarm {
        setup.budget
    } else {
        setup.budget / 2
    };
    let particles = spec.swarm.particles;
    let generations =
        (spec.swarm.iterations as usize).min((budget / particles).saturating_sub(1)) as u64;
    let f_scale = start.objective.abs().max(1.0);
    let opts = SwarmOptions {
        particles,
        iterations: generations,
        seed: setup.seed,
        penalty: spec.swarm.penalty,
        objective_scale: f_scale,
    };
    let before = design.evaluations();
    match swarm(design, opts) {
        Ok(r) => {
            let start_point = Point {
                f: start.objective,
                c: start.scaled.clone(),
            };
            let start_cost =
                penalised_cost(Some(&start_point), design.kinds(), opts.penalty, f_scale);
            let improved = r.cost < start_cost;
            let record = SwarmRecord {
                generations: r.iterations,
                flights: r.evaluations,
                failed_flights: r.failed,
                failure: r.failure,
                improved_start: improved,
                error: None,
            };
            (record, improved.then_some(r.z))
        }
        Err(e) => (
            SwarmRecord {
                generations: 0,
                flights: design.evaluations() - before,
                failed_flights: 0,
                failure: None,
                improved_start: false,
                error: Some(e.to_string()),
            },
            None,
        ),
    }
}

/// The probe's estimates, named.
fn noise_record(design: &DesignProblem, probe: &noise::ProbeResult, at: &str) -> NoiseRecord {
    let mut functions = vec![NoiseEstimate {
        function: "objective".into(),
        sigma: probe.objective.level(),
        estimate: probe.objective.describe(),
    }];
    for (c, e) in design.constraints.iter().zip(&probe.constraints) {
        functions.push(NoiseEstimate {
            function: format!("{} {} {}", c.quantity, c.op.symbol(), c.value),
            sigma: e.level(),
            estimate: e.describe(),
        });
    }
    NoiseRecord {
        method: format!(
            "ECnoise (Moré & Wild 2011, SIAM J. Sci. Comput. 33): {} flights along a random direction \
             (seed), spaced by the difference steps",
            noise::PROBE_POINTS
        ),
        at: at.into(),
        flights: probe.evaluations,
        functions,
        failure: probe.failure.clone(),
    }
}

/// The SQP from unit-box point `z`.
fn sqp_stage(
    design: &DesignProblem,
    setup: &Setup,
    z: &[f64],
    noise: Noise,
    stop: Option<&'static AtomicBool>,
    ending: &mut Ending,
) -> SqpResult {
    let spec = setup.spec;
    let opts = SqpOptions {
        max_iterations: spec.sqp.max_iterations,
        max_evaluations: setup.budget,
        tolerance: spec.sqp.tolerance,
        step_tolerance: spec.sqp.step_tolerance.unwrap_or(spec.sqp.tolerance),
        constraint_tolerance: spec.sqp.constraint_tolerance,
        scheme: spec.sqp.difference,
        steps: setup.steps.clone(),
        trust_radius: spec.sqp.trust_radius,
        noise,
        // A joint probability constraint saturates where every dispersed flight fails.
        violation_ceiling: design.joint().is_some(),
    };
    let mut watch = Watch {
        rows: Vec::new(),
        stop,
        design,
        steps: &setup.steps,
        seed: setup.seed,
        probe: None,
    };
    let r = sqp::sqp(design, z, &opts, design.evaluations(), &mut watch);
    ending.rows = watch.rows;
    if let Some(p) = &watch.probe {
        ending.noise = Some(noise_record(design, p, "the SQP's last point"));
    }
    r
}

/// The optimum flown at the run's tolerance and 100 times tighter.
struct Check {
    loose: Result<(Measured, Value, Value), String>,
    tight: Result<Measured, String>,
}

impl Check {
    fn new(design: &DesignProblem, x: &[f64]) -> Self {
        Check {
            loose: design.measure_at(x, 1.0).map_err(|e| e.0),
            tight: design
                .measure_at(x, VERIFY_FACTOR)
                .map(|m| m.0)
                .map_err(|e| e.0),
        }
    }
    fn record(&self, spec: &OptimiseSpec, design: &DesignProblem) -> (Verification, bool) {
        let tol = spec.verify_tolerance;
        let mut v = Verification {
            tolerance_factor: VERIFY_FACTOR,
            objective: None,
            objective_tight: None,
            objective_difference: None,
            max_constraint_difference: None,
            max_violation_tight: None,
            tolerance: tol,
            failure: None,
        };
        match (&self.loose, &self.tight) {
            (Ok((a, _, _)), Ok(b)) => {
                v.objective = Some(a.objective_value);
                v.objective_tight = Some(b.objective_value);
                v.objective_difference =
                    Some((b.objective - a.objective).abs() / a.objective.abs().max(1.0));
                v.max_constraint_difference = Some(
                    a.scaled
                        .iter()
                        .zip(&b.scaled)
                        .map(|(p, q)| (p - q).abs())
                        .fold(0.0, f64::max),
                );
                v.max_violation_tight = Some(max_violation(design.kinds(), &b.scaled));
            }
            (Err(e), _) | (_, Err(e)) => v.failure = Some(e.clone()),
        }
        let verified = matches!(
            (v.objective_difference, v.max_constraint_difference, v.max_violation_tight),
            (Some(o), Some(c), Some(w)) if o <= tol && c <= tol && w <= spec.sqp.constraint_tolerance + tol
        );
        (v, verified)
    }
}

/// The status, the SQP's own ending, its stall test and the reason, from what the stages left.
fn status_of(
    setup: &Setup,
    ending: &Ending,
    verified: bool,
    violation: Option<f64>,
) -> (RunStatus, Option<String>, Option<String>, String) {
    if let Some(reason) = &ending.start_failure {
        return (RunStatus::EvaluationFailed, None, None, reason.clone());
    }
    let ctol = setup.spec.sqp.constraint_tolerance;
    if let Some(p) = ending.most_probable.as_ref().filter(|p| !p.reached) {
        let status = if ending.interrupted {
            RunStatus::Interrupted
        } else {
            RunStatus::Infeasible
        };
        return (status, Some(p.sqp_status.clone()), None, p.reason.clone());
    }
    let Some(r) = &ending.sqp else {
        let swarm_error = ending.swarm.as_ref().and_then(|s| s.error.clone());
        return match (ending.interrupted, swarm_error, verified) {
            (true, _, _) => (
                RunStatus::Interrupted,
                None,
                None,
                "stopped from outside".into(),
            ),
            (_, Some(e), _) => (RunStatus::SwarmFailed, None, None, e),
            (_, None, true) => (
                RunStatus::SwarmCompleted,
                None,
                None,
                "the swarm ran its generations; a swarm has no optimality test".into(),
            ),
            (_, None, false) => (
                RunStatus::Unverified,
                None,
                None,
                "the swarm's best does not agree with its re-flight 100 times tighter".into(),
            ),
        };
    };
    let sqp_status = Some(r.status.as_str().to_string());
    let stalled_by = match r.status {
        SqpStatus::Stalled(s) => Some(s.as_str().to_string()),
        _ => None,
    };
    let infeasible = violation.is_some_and(|v| v > ctol);
    let status = if ending.interrupted || r.status == SqpStatus::Interrupted {
        RunStatus::Interrupted
    } else if r.status == SqpStatus::Converged && !verified {
        RunStatus::Unverified
    } else if r.status != SqpStatus::Converged && infeasible {
        RunStatus::Infeasible
    } else {
        RunStatus::of_sqp(r.status)
    };
    let reason = if status == RunStatus::Unverified {
        format!(
            "{}; but the optimum does not agree with its re-flight 100 times tighter",
            r.reason
        )
    } else if status == RunStatus::Interrupted && r.status != SqpStatus::Interrupted {
        // Ctrl-C stops the flights under way, and the SQP may then fail on them: the cause is
        // the interrupt.
        format!(
            "interrupted by Ctrl-C (the SQP, its flights stopped, then said: {})",
            r.reason
        )
    } else {
        r.reason.clone()
    };
    (status, sqp_status, stalled_by, reason)
}

/// The objective's record and the fit's terms at the optimum.
fn objective_record(design: &DesignProblem, check: &Check) -> ObjectiveRecord {
    let (kind, quantity) = match &design.goal {
        Goal::Quantity { name, sign } => (
            if *sign > 0.0 { "minimise" } else { "maximise" },
            Some(name.clone()),
        ),
        Goal::Fit(_) => ("fit", None),
    };
    let fit = match (&design.goal, &check.loose) {
        (Goal::Fit(terms), Ok((_, sv, v))) => terms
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
    ObjectiveRecord {
        kind: kind.into(),
        quantity,
        value: check
            .loose
            .as_ref()
            .map_or(f64::NAN, |m| m.0.objective_value),
        fit,
    }
}

/// Each constraint at the optimum, with its multiplier.
fn constraint_records(
    design: &DesignProblem,
    spec: &OptimiseSpec,
    check: &Check,
    multipliers: &[f64],
) -> Vec<ConstraintRecord> {
    design
        .constraints
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let (value, scaled) = check.loose.as_ref().map_or((f64::NAN, f64::NAN), |m| {
                (m.0.constraint_values[i], m.0.scaled[i])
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
        .collect()
}

/// The history in the user's units.
fn history(design: &DesignProblem, rows: &[HistoryRow]) -> Vec<HistoryRecord> {
    let sign = match &design.goal {
        Goal::Quantity { sign, .. } => *sign,
        Goal::Fit(_) => 1.0,
    };
    rows.iter()
        .map(|r| HistoryRecord {
            iteration: r.iteration,
            flights: r.evaluations,
            objective: sign * r.objective,
            max_violation_scaled: r.max_violation,
            stationarity_scaled: r.stationarity,
            step_unit_box: r.step_norm,
            merit_scaled: r.merit,
            trust_radius_unit_box: r.trust_radius,
        })
        .collect()
}

/// Verify the design reached and write the record.
fn finish(design: &DesignProblem, setup: &Setup, x: Vec<f64>, ending: Ending) -> Outcome {
    let spec = setup.spec;
    let check = Check::new(design, &x);
    let (verification, verified) = check.record(spec, design);
    let loose_violation = check
        .loose
        .as_ref()
        .ok()
        .map(|m| max_violation(design.kinds(), &m.0.scaled));
    let (status, sqp_status, stalled_by, reason) =
        status_of(setup, &ending, verified, loose_violation);
    let finite = |v: f64| v.is_finite().then_some(v);
    let (kkt, multipliers, iterations) = match &ending.sqp {
        Some(r) => (
            Kkt {
                stationarity: finite(r.kkt.stationarity),
                stationarity_tolerance: finite(r.kkt.stationarity_tolerance),
                max_violation: finite(r.kkt.max_violation).or(loose_violation),
                constraint_tolerance: spec.sqp.constraint_tolerance,
                complementarity: finite(r.kkt.complementarity),
            },
            r.multipliers.clone(),
            r.iterations,
        ),
        None => (
            Kkt {
                stationarity: None,
                stationarity_tolerance: None,
                max_violation: loose_violation,
                constraint_tolerance: spec.sqp.constraint_tolerance,
                complementarity: None,
            },
            vec![0.0; design.constraints.len()],
            match (&ending.most_probable, &ending.swarm) {
                (Some(p), _) => p.iterations,
                (None, s) => s.as_ref().map_or(0, |s| s.generations as usize),
            },
        ),
    };
    let success = verified && !ending.interrupted && status.is_answer();
    let interrupted = status == RunStatus::Interrupted;
    let optimum = Optimum {
        status,
        sqp_status,
        stalled_by,
        reason,
        verified,
        method: match setup.method {
            MethodChoice::Auto => "auto",
            MethodChoice::Sqp => "sqp",
            MethodChoice::Swarm => "swarm",
        }
        .into(),
        iterations,
        // The optimisers' flights, the start's and the verification's two.
        evaluations: design.evaluations() + 3,
        seed: setup.seed,
        swarm: ending.swarm.clone(),
        noise: ending.noise.clone(),
        objective: objective_record(design, &check),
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
        constraints: constraint_records(design, spec, &check, &multipliers),
        kkt,
        verification,
        chance: None,
        most_probable: ending.most_probable.clone(),
        overrides: Vec::new(),
    };
    Outcome {
        optimum,
        x,
        history: history(design, &ending.rows),
        success,
        interrupted,
    }
}

/// Verify a chance-constrained optimum `x` of `design` by the independent Monte Carlo `ch`: the
/// share of its flights meeting the problem's `montecarlo.requirements` (a failed flight meets
/// none), which passes when the lower end of its 95 % Wilson interval reaches the required
/// share, and the share in a lasting orbit. `None` when interrupted.
pub fn verify_chance(
    design: &crate::optimise::design::DesignProblem,
    x: &[f64],
    ch: &crate::problem::study::ChanceSpec,
    stop: Option<&'static std::sync::atomic::AtomicBool>,
) -> Result<Option<ChanceRecord>, String> {
    let (typed, value) = design.problem_at(x)?;
    let mc = crate::montecarlo::MonteCarlo::new(
        &value,
        &typed,
        design.source(),
        Some(ch.samples),
        Some(ch.seed),
    )?;
    let samples = mc.run(crate::batch::Shard::WHOLE, stop, None);
    if samples.len() < ch.samples {
        return Ok(None);
    }
    let met = samples.iter().filter(|s| s.meets).count();
    let prob = crate::montecarlo::statistics::probability(met, samples.len());
    let in_orbit = mc.plan.orbital.then(|| {
        let k = samples.iter().filter(|s| s.in_orbit == Some(true)).count();
        crate::montecarlo::statistics::probability(k, samples.len())
    });
    Ok(Some(ChanceRecord {
        samples: samples.len(),
        seed: ch.seed,
        requirements: mc
            .plan
            .requirements
            .iter()
            .map(|r| {
                format!(
                    "{} {} {}",
                    r.quantity,
                    r.op.symbol(),
                    crate::report::number(r.value)
                )
            })
            .collect(),
        required: ch.probability,
        successes: met,
        probability: prob.estimate,
        wilson_low_95: prob.wilson_low_95,
        wilson_high_95: prob.wilson_high_95,
        // Passed on the lower confidence bound, not the point estimate.
        passed: prob.wilson_low_95 >= ch.probability,
        in_orbit,
    }))
}

/// Mark `o` unverified when its verification `c` did not pass, saying why.
pub fn apply_verification(o: &mut Optimum, c: ChanceRecord) {
    if !c.passed && o.verified {
        o.verified = false;
        o.status = RunStatus::Unverified;
        o.reason = format!(
            "{}; but an independent Monte Carlo of {} flights (seed {}) puts {:.1} % (Wilson {:.1}-{:.1} %) meeting the requirements: its lower bound is below the {:.0} % required",
            o.reason,
            c.samples,
            c.seed,
            100.0 * c.probability,
            100.0 * c.wilson_low_95,
            100.0 * c.wilson_high_95,
            100.0 * c.required
        );
    }
    o.chance = Some(c);
}
