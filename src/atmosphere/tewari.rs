//! Tewari's 21-layer hybrid standard atmosphere, reproduced exactly (docs/sources/model_derivations.md §4.1-4.2).
//!
//! # Source
//! Tewari, *Atmospheric and Space Flight Dynamics* (2007), routine `atmosphere.m`, as transcribed in
//! `Zagil3112/FlightProfile` `Matlab/atmosphere.m` and `tewariAtmosphere.m` (docs/sources/model_derivations.md §4.1); the
//! isothermal in-layer formula uses `(h + Z_i)` (the `tewariAtmosphere.m` form, docs/sources/model_derivations.md §4.2).
//!
//! Gravity is linearised, g = g0 (1 - B z), B = 2/re. In a gradient layer (LR != 0):
//! C1 = 1 + B (T_i/LR_i - Z_i), C2 = C1 g0 / (R LR_i), T_M = T_i + LR_i (h - Z_i),
//! P = P_i (T_M/T_i)^(-C2) exp(B g0 (h - Z_i)/(R LR_i)),
//! rho = rho_i (T_M/T_i)^(-(C2+1)) exp(B g0 (h - Z_i)/(R LR_i)).
//! In an isothermal layer: C = -g0 (h - Z_i)(1 - B (h + Z_i)/2)/(R T_i), P = P_i e^C, rho = rho_i e^C.
//! Base values are propagated with the same formulas, using the tabulated T_{i+1}/T_i in gradient
//! layers. Kinetic temperature T = M(h) T_M / M0, a = sqrt(gamma R T).

use super::{
    layer_index, sutherland_viscosity_pa_s, Atmosphere, AtmosphereState, CEILING_ALTITUDE_M,
    FLOOR_ALTITUDE_M,
};

/// One row of the 21-layer table: base altitude (geometric, m), molecular-scale temperature at the
/// base (K), lapse rate (K/m), molecular weight (kg/kmol).
#[derive(Debug, Clone, Copy)]
pub struct Layer1962 {
    pub base_m: f64,
    pub temperature_k: f64,
    pub lapse_k_m: f64,
    pub molecular_weight: f64,
}

const fn row(base_km: f64, t: f64, lapse: f64, m: f64) -> Layer1962 {
    Layer1962 {
        base_m: base_km * 1000.0,
        temperature_k: t,
        lapse_k_m: lapse,
        molecular_weight: m,
    }
}

/// The 21 layers and the 2000 km top (docs/sources/model_derivations.md §4.1, R).
pub(crate) const TABLE: [Layer1962; 22] = [
    row(0.0, 288.15, -6.5e-3, 28.964),
    row(11.0191, 216.65, 0.0, 28.964),
    row(20.0631, 216.65, 1.0e-3, 28.964),
    row(32.1619, 228.65, 2.8e-3, 28.964),
    row(47.3501, 270.65, 0.0, 28.964),
    row(51.4125, 270.65, -2.8e-3, 28.964),
    row(71.8020, 214.65, -2.0e-3, 28.962),
    row(86.0, 186.946, 1.693e-3, 28.962),
    row(100.0, 210.65, 5.0e-3, 28.880),
    row(110.0, 260.65, 1.0e-2, 28.560),
    row(120.0, 360.65, 2.0e-2, 28.070),
    row(150.0, 960.65, 1.5e-2, 26.920),
    row(160.0, 1110.60, 1.0e-2, 26.660),
    row(170.0, 1210.65, 7.0e-3, 26.500),
    row(190.0, 1350.65, 5.0e-3, 25.850),
    row(230.0, 1550.65, 4.0e-3, 24.690),
    row(300.0, 1830.65, 3.3e-3, 22.660),
    row(400.0, 2160.65, 2.6e-3, 19.940),
    row(500.0, 2420.65, 1.7e-3, 17.940),
    row(600.0, 2590.65, 1.1e-3, 16.840),
    row(700.0, 2700.00, 0.0, 16.170),
    row(2000.0, 2700.00, 0.0, 16.17),
];

const R_J_KG_K: f64 = 287.0;
const G0_M_S2: f64 = 9.806;
const RE_M: f64 = 6_378_140.0;
const B_PER_M: f64 = 2.0 / RE_M;
const M0: f64 = 28.964;
const P0_PA: f64 = 101_325.0;
const GAMMA: f64 = 1.405;

/// The paper's atmosphere, with its base pressures and densities propagated once at construction.
#[derive(Debug, Clone)]
pub struct TewariAtmosphere {
    bases_m: [f64; 22],
    pressure_pa: [f64; 22],
    density_kg_m3: [f64; 22],
}

impl Default for TewariAtmosphere {
    fn default() -> Self {
        Self::new()
    }
}

impl TewariAtmosphere {
    /// Propagate the base values layer by layer (docs/sources/model_derivations.md §4.2, "base propagation").
    pub fn new() -> Self {
        let mut pressure = [0.0; 22];
        let mut density = [0.0; 22];
        pressure[0] = P0_PA;
        density[0] = P0_PA / (R_J_KG_K * TABLE[0].temperature_k);
        for i in 0..21 {
            let (p, rho) = in_layer(i, TABLE[i + 1].base_m, pressure[i], density[i], true);
            pressure[i + 1] = p;
            density[i + 1] = rho;
        }
        TewariAtmosphere {
            bases_m: TABLE.map(|l| l.base_m),
            pressure_pa: pressure,
            density_kg_m3: density,
        }
    }

    /// Base pressure (Pa) and density (kg/m^3) of layer `i` (0-based; 21 is the 2000 km top).
    pub fn base_values(&self, i: usize) -> Option<(f64, f64)> {
        Some((*self.pressure_pa.get(i)?, *self.density_kg_m3.get(i)?))
    }
}

/// Pressure and density at `h_m` inside layer `i`, from the layer's base values. With
/// `tabulated_top`, a gradient layer uses the table's next base temperature (base propagation).
fn in_layer(i: usize, h_m: f64, p_i: f64, rho_i: f64, tabulated_top: bool) -> (f64, f64) {
    let layer = TABLE[i];
    let dz = h_m - layer.base_m;
    if layer.lapse_k_m != 0.0 {
        let lr = layer.lapse_k_m;
        let c1 = 1.0 + B_PER_M * (layer.temperature_k / lr - layer.base_m);
        let c2 = c1 * G0_M_S2 / (R_J_KG_K * lr);
        let t_m = if tabulated_top {
            TABLE[i + 1].temperature_k
        } else {
            layer.temperature_k + lr * dz
        };
        let ratio = t_m / layer.temperature_k;
        let e = (B_PER_M * G0_M_S2 * dz / (R_J_KG_K * lr)).exp();
        (
            p_i * ratio.powf(-c2) * e,
            rho_i * ratio.powf(-(c2 + 1.0)) * e,
        )
    } else {
        let c = -G0_M_S2 * dz * (1.0 - B_PER_M * (h_m + layer.base_m) / 2.0)
            / (R_J_KG_K * layer.temperature_k);
        let e = c.exp();
        (p_i * e, rho_i * e)
    }
}

impl TewariAtmosphere {
    /// The air at `altitude_m` by the formulas of layer `i`.
    fn state(&self, altitude_m: f64, i: usize) -> AtmosphereState {
        let h = altitude_m.max(FLOOR_ALTITUDE_M);
        let top = h > CEILING_ALTITUDE_M;
        let h = h.min(CEILING_ALTITUDE_M);
        let i = i.min(20);
        let layer = TABLE[i];
        let (p, rho) = in_layer(i, h, self.pressure_pa[i], self.density_kg_m3[i], false);
        let t_m = layer.temperature_k + layer.lapse_k_m * (h - layer.base_m);
        let next = TABLE[i + 1];
        let frac = (h - layer.base_m) / (next.base_m - layer.base_m);
        let m = layer.molecular_weight + frac * (next.molecular_weight - layer.molecular_weight);
        let t = (m * t_m / M0).max(1.0);
        AtmosphereState {
            temperature_k: t,
            pressure_pa: if top { 0.0 } else { p },
            density_kg_m3: if top { 0.0 } else { rho },
            speed_of_sound_m_s: (GAMMA * R_J_KG_K * t).sqrt(),
            viscosity_pa_s: sutherland_viscosity_pa_s(t),
        }
    }
}

impl Atmosphere for TewariAtmosphere {
    fn at(&self, altitude_m: f64) -> AtmosphereState {
        self.state(altitude_m, self.layer(altitude_m))
    }

    fn layer(&self, altitude_m: f64) -> usize {
        layer_index(
            &self.bases_m[..21],
            altitude_m.clamp(FLOOR_ALTITUDE_M, CEILING_ALTITUDE_M),
        )
    }

    fn at_layer(&self, altitude_m: f64, layer: usize) -> AtmosphereState {
        // A layer is continued into its neighbours only (see the hybrid model's `locked`).
        let actual = self.layer(altitude_m);
        self.state(
            altitude_m,
            if actual.abs_diff(layer) > 1 {
                actual
            } else {
                layer
            },
        )
    }
}
