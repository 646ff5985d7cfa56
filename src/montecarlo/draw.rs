//! Reproducible draws: every dispersed number of every sample from its own stream, keyed by
//! (seed, sample index, path) alone. Turning one dispersion off leaves the others' draws as they
//! were, and any subset of indices (a shard, a thread's share) gives the serial run's numbers.
//!
//! The stream is ChaCha8 (`rand_chacha`, whose output for a seed is fixed by the algorithm and
//! its test vectors, unlike `StdRng`), seeded with SHA-256("ascent-montecarlo-v1", seed, index,
//! path). Uniforms take the top 53 bits of a 64-bit word; normals are Box-Muller on two
//! uniforms (written here, so no library's sampling algorithm can change them); a truncated
//! normal draws again until inside.

use crate::problem::dispersion::Dispersion;
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use sha2::{Digest, Sha256};

/// The stream of one number of one sample.
pub fn stream(seed: u64, index: u64, path: &str) -> ChaCha8Rng {
    let mut h = Sha256::new();
    h.update(b"ascent-montecarlo-v1");
    h.update(seed.to_le_bytes());
    h.update(index.to_le_bytes());
    h.update(path.as_bytes());
    ChaCha8Rng::from_seed(h.finalize().into())
}

/// A uniform number in [0, 1).
pub fn uniform(rng: &mut impl RngCore) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal number (Box-Muller).
pub fn standard_normal(rng: &mut impl RngCore) -> f64 {
    let u1 = 1.0 - uniform(rng); // (0, 1]: the logarithm is finite
    let u2 = uniform(rng);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The draw of dispersion `d` for sample `index` (an offset, or the value for `uniform_value`).
pub fn offset(d: &Dispersion, seed: u64, index: u64) -> f64 {
    let mut rng = stream(seed, index, &d.path);
    match (d.normal, d.uniform()) {
        (Some(n), _) => {
            let limit = n.truncate_sigmas.unwrap_or(f64::INFINITY);
            loop {
                let z = standard_normal(&mut rng);
                if z.abs() <= limit {
                    return z * n.sigma;
                }
            }
        }
        (None, Some(u)) => u.low + (u.high - u.low) * uniform(&mut rng),
        (None, None) => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stream_of_a_key_is_fixed() {
        // Pinned: a change of generator, seeding or key would change every committed result.
        let mut a = stream(1, 0, "launch.elevation_deg");
        let first = a.next_u64();
        // The first three words, computed apart by a 30-line ChaCha8 written from Bernstein's
        // description (docs/sources/chacha8_check.py; it gives ChaCha20's published keystream
        // 0xade0b876 for the zero key): SHA-256 of the key, then the block function's words,
        // low word first.
        assert_eq!(first, 0xe3c8_3abd_5ad6_6c19);
        assert_eq!(a.next_u64(), 0x2466_3f2b_e869_5823);
        assert_eq!(a.next_u64(), 0x7abc_8f1c_bbaa_2a56);
        let mut b = stream(1, 0, "launch.elevation_deg");
        assert_eq!(b.next_u64(), first);
        assert_ne!(stream(1, 1, "launch.elevation_deg").next_u64(), first);
        assert_ne!(stream(2, 0, "launch.elevation_deg").next_u64(), first);
        assert_ne!(stream(1, 0, "launch.azimuth_deg").next_u64(), first);
    }

    #[test]
    fn normals_have_unit_variance_and_the_tails_of_a_normal() {
        let mut rng = stream(7, 0, "x");
        let n = 200_000;
        let z: Vec<f64> = (0..n).map(|_| standard_normal(&mut rng)).collect();
        let mean = z.iter().sum::<f64>() / n as f64;
        let var = z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // Standard errors: 1/sqrt(n) = 0.0022 for the mean, sqrt(2/n) = 0.0032 for the variance.
        assert!(
            mean.abs() < 0.01 && (var - 1.0).abs() < 0.015,
            "{mean} {var}"
        );
        let beyond2 = z.iter().filter(|x| x.abs() > 2.0).count() as f64 / n as f64;
        assert!((beyond2 - 0.0455).abs() < 0.002, "{beyond2}");
    }
}
