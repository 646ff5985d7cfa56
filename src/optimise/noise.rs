//! The computational noise of a function, by Moré & Wild's ECnoise (J. J. Moré and S. M. Wild,
//! "Estimating computational noise", SIAM J. Sci. Comput. 33(3), 1292-1314, 2011).
//!
//! The function is sampled at m + 1 equally spaced points x + i h p along a direction p. Its k-th
//! differences remove a smooth function's Taylor terms up to degree k - 1 and leave the noise,
//! amplified by a known factor: for independent noise of standard deviation sigma,
//! E[(Delta^k f)^2] = sigma^2 (2k)! / (k!)^2. So
//!
//!   sigma_k = sqrt( gamma_k / (m + 1 - k) * sum_i (Delta^k f_i)^2 ),  gamma_k = (k!)^2 / (2k)!,
//!
//! estimates sigma at each order k. The estimate is accepted at the first k where three successive
//! sigma_k, sigma_k+1, sigma_k+2 agree within a factor of 4 and the k-th differences change sign
//! (a smooth remainder would keep its sign). Zero differences at half the points or more mean the
//! spacing h is below the noise's resolution; no agreement means h is too large (the smooth part
//! still shows).
//!
//! This is the noise of the function as the optimiser sees it (the scatter of an adaptive
//! integrator's answer under tiny changes of its inputs), not the bias between two tolerances
//! (which the verification measures).

use super::nlp::{EvalError, Nlp, Point, Scaling};
use rayon::prelude::*;

/// The orders of differences examined (ECnoise's `levels`).
const LEVELS: usize = 6;

/// What the estimate found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Estimate {
    /// A noise level (standard deviation) was detected at this difference order.
    Noise {
        /// The noise, in the function's units.
        sigma: f64,
        /// The order k of the differences it was read from.
        order: usize,
    },
    /// The differences vanish: the function is constant at this spacing (or the spacing is
    /// below the noise's resolution); an upper bound on the noise is the spacing's own rounding.
    Resolved,
    /// No order agreed: the spacing is too wide to separate the noise from the function's
    /// curvature. The value is the smallest sigma_k, an upper bound on the noise.
    TooWide {
        /// The upper bound.
        bound: f64,
    },
    /// Not measured (a sample could not be evaluated): taken as 0, the strictest assumption.
    Unknown,
}

impl Estimate {
    /// The noise level to use: the estimate, or the bound where there is one (0 when resolved).
    pub fn level(self) -> f64 {
        match self {
            Estimate::Noise { sigma, .. } => sigma,
            Estimate::Resolved | Estimate::Unknown => 0.0,
            Estimate::TooWide { bound } => bound,
        }
    }
    /// In words, for the record.
    pub fn describe(self) -> String {
        match self {
            Estimate::Noise { sigma, order } => {
                format!("{sigma:.3e} (from differences of order {order})")
            }
            Estimate::Resolved => "none detected (differences vanish)".into(),
            Estimate::TooWide { bound } => {
                format!("at most {bound:.3e} (the spacing does not separate noise from curvature)")
            }
            Estimate::Unknown => "not measured (taken as 0)".into(),
        }
    }
}

/// ECnoise on equally spaced samples `f` (at least LEVELS + 3 of them; 9 is the usual choice).
pub fn ecnoise(f: &[f64]) -> Estimate {
    let nf = f.len();
    assert!(
        nf > LEVELS + 2,
        "ECnoise needs at least {} samples",
        LEVELS + 3
    );
    let mut diffs = f.to_vec();
    let mut level = [0.0; LEVELS];
    let mut sign_change = [false; LEVELS];
    let mut gamma = 1.0;
    // The spacing is too fine when half the samples are equal.
    let distinct = f.windows(2).filter(|w| w[0] != w[1]).count();
    if 2 * distinct < nf - 1 {
        return Estimate::Resolved;
    }
    for k in 0..LEVELS {
        let j = k + 1;
        for i in 0..nf - j {
            diffs[i] = diffs[i + 1] - diffs[i];
        }
        let d = &diffs[..nf - j];
        gamma *= 0.5 * j as f64 / (2 * j - 1) as f64;
        level[k] = (gamma * d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
        let lo = d.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        sign_change[k] = lo * hi < 0.0;
    }
    for k in 0..LEVELS - 2 {
        let w = &level[k..k + 3];
        let lo = w.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = w.iter().copied().fold(0.0, f64::max);
        if hi <= 4.0 * lo && sign_change[k] {
            return Estimate::Noise {
                sigma: level[k],
                order: k + 1,
            };
        }
    }
    if level.iter().all(|&l| l == 0.0) {
        return Estimate::Resolved;
    }
    Estimate::TooWide {
        bound: level.iter().copied().fold(f64::INFINITY, f64::min),
    }
}

/// The number of samples of a probe (Moré & Wild's usual m + 1 = 9).
pub const PROBE_POINTS: usize = 9;

/// The noise of a program's objective and each constraint near a unit-box point.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeResult {
    /// Of the objective.
    pub objective: Estimate,
    /// Of each constraint.
    pub constraints: Vec<Estimate>,
    /// Evaluations spent.
    pub evaluations: usize,
    /// Why the probe could not be completed (a sample that cannot be evaluated), if it could not.
    pub failure: Option<String>,
}

/// Probe the noise of `nlp` at unit-box point `z`: [`PROBE_POINTS`] samples, spaced by `h` (per
/// variable, the finite-difference steps) along a direction with random signs from `seed`,
/// centred on `z` moved inside the box as far as the samples need; all evaluated in parallel.
pub fn probe(nlp: &dyn Nlp, z: &[f64], h: &[f64], seed: u64) -> ProbeResult {
    use rand::{Rng, SeedableRng};
    let scaling = Scaling::of(nlp);
    // ChaCha8, stable across versions (see optimise::swarm).
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let n = z.len();
    // Moré & Wild's direction is uniform on the sphere; signs of equal size keep every variable's
    // spacing at its own difference step, which is the scale the optimiser resolves.
    let p: Vec<f64> = (0..n)
        .map(|_| if rng.random::<bool>() { 1.0 } else { -1.0 } / (n as f64).sqrt())
        .collect();
    let half = (PROBE_POINTS - 1) as f64 / 2.0;
    let centre: Vec<f64> = (0..n)
        .map(|i| {
            let reach = half * h[i] * p[i].abs();
            z[i].clamp(reach.min(0.5), (1.0 - reach).max(0.5))
        })
        .collect();
    let samples: Vec<Result<Point, EvalError>> = (0..PROBE_POINTS)
        .into_par_iter()
        .map(|j| {
            let t = j as f64 - half;
            let zp: Vec<f64> = (0..n).map(|i| centre[i] + t * h[i] * p[i]).collect();
            nlp.evaluate(&scaling.to_x(&zp))
        })
        .collect();
    let m = nlp.kinds().len();
    let points: Result<Vec<Point>, EvalError> = samples.into_iter().collect();
    match points {
        Ok(pts) => {
            let fs: Vec<f64> = pts.iter().map(|p| p.f).collect();
            ProbeResult {
                objective: ecnoise(&fs),
                constraints: (0..m)
                    .map(|r| ecnoise(&pts.iter().map(|p| p.c[r]).collect::<Vec<_>>()))
                    .collect(),
                evaluations: PROBE_POINTS,
                failure: None,
            }
        }
        Err(e) => ProbeResult {
            objective: Estimate::Unknown,
            constraints: vec![Estimate::Unknown; m],
            evaluations: PROBE_POINTS,
            failure: Some(e.0),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reproducible uniform deviate in [-1, 1) (splitmix64).
    fn uniform(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    #[test]
    fn finds_added_noise_of_known_size() {
        // A smooth function plus uniform noise of half-width a: sigma = a / sqrt(3). Over 201
        // trials the median estimate is within 20 % of it, and 80 % of single estimates lie within
        // 0.4 to 1.6 times it (9 samples make a rough estimate: Moré & Wild call it accurate to
        // within a factor of a few, which is what a tolerance needs).
        let a = 1e-6;
        let sigma = a / 3f64.sqrt();
        let mut state = 7;
        let mut ratios: Vec<f64> = (0..201)
            .map(|t| {
                let x0 = 0.3 + 0.001 * t as f64;
                let f: Vec<f64> = (0..9)
                    .map(|i| {
                        let x = x0 + 1e-3 * i as f64;
                        x.sin() * (2.0 * x).exp() + a * uniform(&mut state)
                    })
                    .collect();
                ecnoise(&f).level() / sigma
            })
            .collect();
        ratios.sort_by(f64::total_cmp);
        let median = ratios[100];
        assert!((median - 1.0).abs() < 0.2, "median ratio {median}");
        assert!(ratios[20] > 0.4 && ratios[180] < 1.6, "{ratios:?}");
    }

    #[test]
    fn a_smooth_function_on_a_wide_spacing_is_not_called_noisy() {
        // exp on spacing 0.1: the differences are the function's own, all of one sign.
        let f: Vec<f64> = (0..9).map(|i| (0.1 * i as f64).exp()).collect();
        assert!(
            matches!(ecnoise(&f), Estimate::TooWide { .. }),
            "{:?}",
            ecnoise(&f)
        );
    }

    #[test]
    fn a_constant_is_resolved() {
        assert_eq!(ecnoise(&[2.5; 9]), Estimate::Resolved);
    }

    #[test]
    fn rounding_noise_of_a_polynomial_is_near_the_unit_roundoff() {
        // A cubic in double precision at spacing 1e-5 around 1: the noise is rounding, of the order
        // of eps * |f| = 2.2e-16 * 2 (Moré & Wild's first example reads 1e-16 to 1e-15).
        let f: Vec<f64> = (0..9)
            .map(|i| {
                let x = 1.0 + 1e-5 * i as f64;
                x * x * x - 0.5 * x + 1.5 * (x + 0.1).sqrt()
            })
            .collect();
        let level = ecnoise(&f).level();
        assert!(
            level > 1e-18 && level < 2e-15,
            "{level:e} ({:?})",
            ecnoise(&f)
        );
    }
}
