//! A particle swarm over the unit box, through argmin's `ParticleSwarm`, its population evaluated in
//! parallel by argmin's rayon `bulk_cost` (results in input order: the same bytes whatever the thread
//! count), seeded.
//!
//! Constraints enter by an exact-plus-quadratic penalty on the scaled violations,
//! cost = f / f_scale + rho (||v||_1 + ||v||_2^2); an unevaluable point (failed flight) costs
//! [`FAILED_COST`], finite so that the swarm can compare it.
//!
//! # References
//! Kennedy & Eberhart (1995), "Particle swarm optimization", Proc. ICNN; argmin's implementation
//! follows Zambrano-Bigiarini, Clerc & Rojas (2013), doi 10.1109/CEC.2013.6557848.

use super::nlp::{EvalError, Kind, Nlp, Point, Scaling};
use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::particleswarm::ParticleSwarm;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Cost of a point that cannot be evaluated.
pub const FAILED_COST: f64 = 1e12;

/// Settings.
#[derive(Debug, Clone, Copy)]
pub struct SwarmOptions {
    /// Particles.
    pub particles: usize,
    /// Iterations (generations) after the first.
    pub iterations: u64,
    /// Seed of the random generator.
    pub seed: u64,
    /// Penalty weight rho on the scaled violations.
    pub penalty: f64,
    /// Objective scale f_scale.
    pub objective_scale: f64,
}

/// The best particle.
#[derive(Debug, Clone)]
pub struct SwarmResult {
    /// Unit-box position.
    pub z: Vec<f64>,
    /// Its penalised cost.
    pub cost: f64,
    /// Evaluations spent.
    pub evaluations: usize,
    /// Generations run.
    pub iterations: u64,
    /// Particles whose flights failed (costed at [`FAILED_COST`]).
    pub failed: usize,
    /// One of their causes (the first in alphabetical order, so that it does not depend on the
    /// order in which threads finish).
    pub failure: Option<String>,
}

struct Penalised<'a> {
    nlp: &'a dyn Nlp,
    scaling: Scaling,
    kinds: Vec<Kind>,
    options: SwarmOptions,
    failed: &'a AtomicUsize,
    failure: &'a Mutex<Option<String>>,
}

/// The penalised cost of a point.
pub fn penalised_cost(p: Option<&Point>, kinds: &[Kind], rho: f64, f_scale: f64) -> f64 {
    match p {
        None => FAILED_COST,
        Some(p) => {
            let v: Vec<f64> = super::nlp::violations(kinds, &p.c).collect();
            let cost = p.f / f_scale
                + rho * (v.iter().sum::<f64>() + v.iter().map(|x| x * x).sum::<f64>());
            if cost.is_finite() {
                cost.min(FAILED_COST)
            } else {
                FAILED_COST
            }
        }
    }
}

impl CostFunction for Penalised<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, z: &Self::Param) -> Result<f64, Error> {
        let p = self.nlp.evaluate(&self.scaling.to_x(z));
        if let Err(EvalError(cause)) = &p {
            self.failed.fetch_add(1, Ordering::Relaxed);
            if let Ok(mut first) = self.failure.lock() {
                if first.as_ref().is_none_or(|f| cause < f) {
                    *first = Some(cause.clone());
                }
            }
        }
        Ok(penalised_cost(
            p.as_ref().ok(),
            &self.kinds,
            self.options.penalty,
            self.options.objective_scale,
        ))
    }
}

/// Run the swarm. Errors are argmin's (none are expected from a finite cost).
pub fn swarm(nlp: &dyn Nlp, options: SwarmOptions) -> Result<SwarmResult, Error> {
    let n = nlp.lower().len();
    let failed = AtomicUsize::new(0);
    let failure = Mutex::new(None);
    let problem = Penalised {
        nlp,
        scaling: Scaling::of(nlp),
        kinds: nlp.kinds().to_vec(),
        options,
        failed: &failed,
        failure: &failure,
    };
    let solver = ParticleSwarm::new((vec![0.0; n], vec![1.0; n]), options.particles.max(2))
        // ChaCha8: a generator whose output for a seed is fixed by its algorithm (StdRng's may change
        // with the rand version, and every swarm result with it).
        .with_rng_generator(ChaCha8Rng::seed_from_u64(options.seed));
    let res = Executor::new(problem, solver)
        .configure(|s| s.max_iters(options.iterations))
        .run()?;
    let state = res.state();
    let best = state
        .get_best_param()
        .ok_or_else(|| Error::msg("particle swarm ended without a best particle"))?;
    let iterations = state.get_iter();
    Ok(SwarmResult {
        z: best.position.iter().map(|v| v.clamp(0.0, 1.0)).collect(),
        cost: best.cost,
        evaluations: options.particles.max(2) * (iterations as usize + 1),
        iterations,
        failed: failed.load(Ordering::Relaxed),
        failure: failure.lock().ok().and_then(|f| f.clone()),
    })
}
