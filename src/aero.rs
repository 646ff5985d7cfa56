//! Aerodynamics: drag coefficient against Mach number, and drag.
//!
//! Drag D = q S Cd(M) k, with q = rho v^2 / 2 the dynamic pressure of the speed relative to the air
//! (the air co-rotates with the Earth, so that is the planet-relative speed v of the state), S the
//! reference area, k an optional scale factor. Cd(M) is linear between table points and held at the
//! end values outside the table (the usual practice, e.g. RocketPy's and the reference runs in
//! `shared/data/aerobee150a_reference_runs.md`). Lift and side force are zero in this version.

use serde::{Deserialize, Serialize};

/// A drag coefficient table: Mach numbers, strictly increasing, and Cd at each.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CdTable {
    /// Mach numbers, strictly increasing.
    pub mach: Vec<f64>,
    /// Drag coefficient at each Mach number.
    pub cd: Vec<f64>,
}

impl CdTable {
    /// Cd at Mach `m`: linear interpolation, clamped to the end values.
    #[inline]
    pub fn cd_at(&self, m: f64) -> f64 {
        interpolate_clamped(&self.mach, &self.cd, m)
    }
}

/// y(x) from a piecewise-linear table, held at the end values outside it; 0 for an empty table.
#[inline]
pub fn interpolate_clamped(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len().min(ys.len());
    if n == 0 {
        return 0.0;
    }
    if n == 1 || x.is_nan() || x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let i = xs[..n]
        .partition_point(|&v| v <= x)
        .saturating_sub(1)
        .min(n - 2);
    let f = (x - xs[i]) / (xs[i + 1] - xs[i]);
    ys[i] + f * (ys[i + 1] - ys[i])
}

/// Dynamic pressure q = rho v^2 / 2, Pa.
#[inline]
pub fn dynamic_pressure_pa(density_kg_m3: f64, speed_m_s: f64) -> f64 {
    0.5 * density_kg_m3 * speed_m_s * speed_m_s
}
