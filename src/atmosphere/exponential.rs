//! An isothermal exponential atmosphere, rho = rho0 exp(-h / H): the benchmark model of launch
//! trajectory optimisation (Betts' Delta III, `problems/delta3.json`).
//!
//! Only the density is given by such benchmarks. The pressure and temperature that go with it
//! are those of an isothermal column in hydrostatic balance under constant gravity g0: dp/dh =
//! -rho g0 with p = rho R T gives H = R T / g0, so T = g0 H / R and p = rho g0 H. With H = 7,200 m
//! that is 246 K and 86.5 kPa at the ground (the thrust's back pressure); the speed of sound is
//! sqrt(gamma R T) = 314 m/s.

use super::{sutherland_viscosity_pa_s, Atmosphere, AtmosphereState};
use crate::earth::STANDARD_GRAVITY_M_S2;

/// Specific gas constant of air (US 1976: R* / M0), J/(kg K).
pub const AIR_GAS_CONSTANT_J_KG_K: f64 = 287.052_87;
/// Ratio of specific heats of air.
pub const GAMMA: f64 = 1.4;

/// rho = rho0 exp(-h / H), isothermal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exponential {
    /// Density at zero altitude, kg/m^3.
    pub density_kg_m3: f64,
    /// Scale height, m.
    pub scale_height_m: f64,
}

impl Exponential {
    /// The column's temperature, K.
    pub fn temperature_k(&self) -> f64 {
        STANDARD_GRAVITY_M_S2 * self.scale_height_m / AIR_GAS_CONSTANT_J_KG_K
    }
}

impl Atmosphere for Exponential {
    #[inline]
    fn at(&self, altitude_m: f64) -> AtmosphereState {
        let t = self.temperature_k();
        let rho = self.density_kg_m3 * (-altitude_m / self.scale_height_m).exp();
        AtmosphereState {
            temperature_k: t,
            pressure_pa: rho * STANDARD_GRAVITY_M_S2 * self.scale_height_m,
            density_kg_m3: rho,
            speed_of_sound_m_s: (GAMMA * AIR_GAS_CONSTANT_J_KG_K * t).sqrt(),
            viscosity_pa_s: sutherland_viscosity_pa_s(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The density is the formula's, and the pressure is in hydrostatic balance with it:
    /// dp/dh = -rho g0, checked by a central difference.
    #[test]
    fn density_and_hydrostatic_balance() {
        let a = Exponential {
            density_kg_m3: 1.225,
            scale_height_m: 7200.0,
        };
        let s = a.at(7200.0);
        assert!((s.density_kg_m3 - 1.225 / std::f64::consts::E).abs() < 1e-15);
        let (h, dh) = (12_000.0, 1.0);
        let dp = (a.at(h + dh).pressure_pa - a.at(h - dh).pressure_pa) / (2.0 * dh);
        let rho_g = a.at(h).density_kg_m3 * STANDARD_GRAVITY_M_S2;
        assert!((dp + rho_g).abs() < 1e-8 * rho_g, "{dp} {rho_g}");
        // The ideal-gas law holds: p = rho R T.
        let ideal = s.density_kg_m3 * AIR_GAS_CONSTANT_J_KG_K * s.temperature_k;
        assert!((s.pressure_pa - ideal).abs() < 1e-12 * ideal);
    }

    /// The isothermal column's speed of sound in closed form: a = sqrt(gamma R T) with
    /// T = g0 H / R is sqrt(gamma g0 H), at every altitude (a cargo-mutants survivor).
    #[test]
    fn the_speed_of_sound_is_the_isothermal_columns() {
        let a = Exponential {
            density_kg_m3: 1.225,
            scale_height_m: 7200.0,
        };
        let expected = (GAMMA * STANDARD_GRAVITY_M_S2 * 7200.0).sqrt();
        for h in [0.0, 10_000.0, 80_000.0] {
            let c = a.at(h).speed_of_sound_m_s;
            assert!(
                (c - expected).abs() < 1e-12 * expected,
                "{h}: {c} {expected}"
            );
        }
    }
}
