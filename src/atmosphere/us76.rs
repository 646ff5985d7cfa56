//! US Standard Atmosphere 1976 to 86 km, then the US 1962 layers of Tewari's table to 2000 km.
//!
//! # Source
//! *U.S. Standard Atmosphere, 1976*, NOAA-S/T 76-1562 (NASA-TM-X-74335): constants and layers as in
//! docs/sources/model_derivations.md §4.5 (R* = 8314.32 J/(kmol K), M0 = 28.9644, g0 = 9.80665 m/s^2, r0 = 6,356,766 m).
//!
//! Below 86 km (geopotential H = r0 Z / (r0 + Z), eqs. 18, 23, 33a-b):
//! T_M = T_b + L_b (H - H_b);
//! P = P_b [T_b / T_M]^(g0 M0 / (R* L_b)) for L_b != 0, P = P_b exp(-g0 M0 (H - H_b) / (R* T_b))
//! otherwise; rho = P M0 / (R* T_M); T = T_M (M/M0), with M/M0 from Table 8 between 80 and 86 km;
//! a = sqrt(gamma R* T_M / M0), gamma = 1.4.
//!
//! Above 86 km the molecular-scale temperature runs linearly in geometric altitude between the
//! tabulated bases of the 21-layer table (docs/sources/model_derivations.md §4.1, the US 1962 segments; within 0.05 K of the
//! table's own lapse rates), and the hydrostatic equation dP/dz = -P M0 g(z) / (R* T_M) with
//! inverse-square gravity g = g0 (r0 / (r0 + z))^2 is integrated exactly in each layer (derivation on
//! [`hydrostatic_integral`]). It starts from the 1976 pressure at 86 km, so pressure, density and
//! molecular-scale temperature are continuous there; the kinetic temperature uses the table's
//! molecular weights scaled to the 1976 M/M0 at 86 km (0.999579), so it is continuous too.

use super::tewari::TABLE;
use super::{
    layer_index, sutherland_viscosity_pa_s, Air, Atmosphere, AtmosphereState, CEILING_ALTITUDE_M,
    FLOOR_ALTITUDE_M,
};

/// Universal gas constant R*, J/(kmol K) (US 1976).
pub const GAS_CONSTANT_J_KMOL_K: f64 = 8_314.32;
/// Sea-level mean molecular weight M0, kg/kmol.
pub const SEA_LEVEL_MOLECULAR_WEIGHT: f64 = 28.964_4;
/// Standard gravity g0, m/s^2.
const G0_M_S2: f64 = 9.806_65;
/// Effective Earth radius r0 of the geopotential, m.
pub const GEOPOTENTIAL_RADIUS_M: f64 = 6_356_766.0;
const GAMMA: f64 = 1.4;
const SEA_LEVEL_PRESSURE_PA: f64 = 101_325.0;

/// Geopotential layer bases H_b (m'), and lapse rates L_b (K/m'), US 1976 Table 4.
const BASES_GEOPOTENTIAL_M: [f64; 8] = [
    0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0, 84_852.0,
];
const LAPSE_K_PER_M: [f64; 7] = [-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3];

/// Geometric altitude of the 1976/1962 junction, m.
const JUNCTION_M: f64 = 86_000.0;
/// Index of the 86 km row in the 21-layer table.
const JUNCTION_ROW: usize = 7;
const UPPER_LAYERS: usize = TABLE.len() - JUNCTION_ROW;

/// M/M0 between 80 and 86 km geometric, every 0.5 km (US 1976 Table 8).
const MOLECULAR_WEIGHT_RATIO_80_86: [f64; 13] = [
    1.000000, 0.999996, 0.999988, 0.999969, 0.999938, 0.999904, 0.999864, 0.999822, 0.999778,
    0.999731, 0.999681, 0.999633, 0.999579,
];

/// The hybrid atmosphere with its layer base values computed once.
#[derive(Debug, Clone)]
pub struct Us76Hybrid {
    base_temperature_k: [f64; 8],
    base_pressure_pa: [f64; 8],
    upper_base_m: [f64; UPPER_LAYERS],
    upper_temperature_k: [f64; UPPER_LAYERS],
    upper_pressure_pa: [f64; UPPER_LAYERS],
    /// The geometric altitude of each layer's base, by layer id (0-6 the 1976 layers, 7 and
    /// above the 1962 ones), m.
    layer_base_m: [f64; 7 + UPPER_LAYERS],
}

impl Default for Us76Hybrid {
    fn default() -> Self {
        Self::new()
    }
}

/// g0 M0 / R*, K/m.
const HYDROSTATIC_K_PER_M: f64 = G0_M_S2 * SEA_LEVEL_MOLECULAR_WEIGHT / GAS_CONSTANT_J_KMOL_K;

/// ln(P/P_b) across part of a 1976 geopotential layer.
fn geopotential_log_ratio(t_b: f64, lapse: f64, dh: f64) -> f64 {
    if lapse == 0.0 {
        -HYDROSTATIC_K_PER_M * dh / t_b
    } else {
        (HYDROSTATIC_K_PER_M / lapse) * (t_b / (t_b + lapse * dh)).ln()
    }
}

/// The integral I = int_{z_b}^{z} dz' / ((r0 + z')^2 T_M(z')) for T_M linear in z, so that
/// ln(P/P_b) = -(g0 M0 r0^2 / R*) I.
///
/// With u = r0 + z and T_M = a + L u (a = T_b - L u_b), partial fractions give
/// int du / (u^2 (a + L u)) = (L/a^2) ln((a + L u)/u) - 1/(a u), so
/// I = (L/a^2) ln(T_M u_b / (T_b u)) + (u - u_b) / (a u u_b); for L = 0, I = (u - u_b)/(T_b u u_b).
fn hydrostatic_integral(t_b: f64, lapse: f64, z_b: f64, z: f64) -> f64 {
    let u_b = GEOPOTENTIAL_RADIUS_M + z_b;
    let u = GEOPOTENTIAL_RADIUS_M + z;
    if lapse == 0.0 {
        (u - u_b) / (t_b * u * u_b)
    } else {
        let a = t_b - lapse * u_b;
        let t_m = t_b + lapse * (z - z_b);
        (lapse / (a * a)) * (t_m * u_b / (t_b * u)).ln() + (u - u_b) / (a * u * u_b)
    }
}

impl Us76Hybrid {
    /// Propagate the base temperatures and pressures of all layers.
    pub fn new() -> Self {
        let mut t = [0.0; 8];
        let mut p = [0.0; 8];
        t[0] = 288.15;
        p[0] = SEA_LEVEL_PRESSURE_PA;
        for b in 0..7 {
            let dh = BASES_GEOPOTENTIAL_M[b + 1] - BASES_GEOPOTENTIAL_M[b];
            t[b + 1] = t[b] + LAPSE_K_PER_M[b] * dh;
            p[b + 1] = p[b] * geopotential_log_ratio(t[b], LAPSE_K_PER_M[b], dh).exp();
        }
        let mut upper_base_m = [0.0; UPPER_LAYERS];
        let mut upper_t = [0.0; UPPER_LAYERS];
        let mut upper_p = [0.0; UPPER_LAYERS];
        for k in 0..UPPER_LAYERS {
            upper_base_m[k] = TABLE[JUNCTION_ROW + k].base_m;
            upper_t[k] = TABLE[JUNCTION_ROW + k].temperature_k;
        }
        // Start from the 1976 values at exactly 86 km geometric (84.852 km' is 86.00007 km):
        // 186.946 K, the table's 86 km value, and 0.37338 Pa.
        let z = JUNCTION_M;
        let h = GEOPOTENTIAL_RADIUS_M * z / (GEOPOTENTIAL_RADIUS_M + z);
        let dh = h - BASES_GEOPOTENTIAL_M[6];
        upper_t[0] = t[6] + LAPSE_K_PER_M[6] * dh;
        upper_p[0] = p[6] * geopotential_log_ratio(t[6], LAPSE_K_PER_M[6], dh).exp();
        for k in 0..UPPER_LAYERS - 1 {
            let lapse = (upper_t[k + 1] - upper_t[k]) / (upper_base_m[k + 1] - upper_base_m[k]);
            let i = hydrostatic_integral(upper_t[k], lapse, upper_base_m[k], upper_base_m[k + 1]);
            upper_p[k + 1] = upper_p[k] * (-upper_constant() * i).exp();
        }
        let mut layer_base_m = [f64::NEG_INFINITY; 7 + UPPER_LAYERS];
        for (b, base) in layer_base_m.iter_mut().enumerate().skip(1) {
            *base = if b < 7 {
                let h = BASES_GEOPOTENTIAL_M[b];
                GEOPOTENTIAL_RADIUS_M * h / (GEOPOTENTIAL_RADIUS_M - h)
            } else {
                upper_base_m[b - 7]
            };
        }
        Us76Hybrid {
            layer_base_m,
            base_temperature_k: t,
            base_pressure_pa: p,
            upper_base_m,
            upper_temperature_k: upper_t,
            upper_pressure_pa: upper_p,
        }
    }

    /// The layer of an id of [`Atmosphere::layer`].
    fn layer_of_id(layer: usize) -> Layer {
        if layer < 7 {
            Layer::Lower(layer)
        } else {
            Layer::Upper((layer - 7).min(UPPER_LAYERS - 2))
        }
    }

    /// The layer whose formulas give the air at `z_m` when layer `id` is locked: that one while
    /// `z_m` lies in it or in a neighbour (a phase continues its layer a little past a corner),
    /// the layer holding `z_m` beyond (a corner's event was stepped over: a layer continued far
    /// from its bounds gives nonsense, such as a temperature clamped at 1 K and Mach 391 in
    /// orbit).
    #[inline]
    fn locked(&self, z_m: f64, id: usize) -> Layer {
        let below = id
            .checked_sub(1)
            .map_or(f64::NEG_INFINITY, |b| self.layer_base_m[b]);
        let above = self
            .layer_base_m
            .get(id + 2)
            .copied()
            .unwrap_or(f64::INFINITY);
        if (below..above).contains(&z_m) {
            Self::layer_of_id(id)
        } else {
            self.layer_of(z_m)
        }
    }

    /// The layer holding geometric altitude `z_m`: a 1976 layer below 86 km (index into the
    /// geopotential bases), a 1962 one above (index into the upper bases).
    fn layer_of(&self, z_m: f64) -> Layer {
        if z_m < JUNCTION_M {
            let h = GEOPOTENTIAL_RADIUS_M * z_m / (GEOPOTENTIAL_RADIUS_M + z_m);
            Layer::Lower(layer_index(&BASES_GEOPOTENTIAL_M[..7], h))
        } else {
            Layer::Upper(layer_index(&self.upper_base_m[..UPPER_LAYERS - 1], z_m))
        }
    }

    /// Molecular-scale temperature (K) and pressure (Pa) at geometric altitude `z_m` by the
    /// formulas of `layer` (continued analytically beyond its bounds).
    fn temperature_pressure(&self, z_m: f64, layer: Layer) -> (f64, f64) {
        match layer {
            Layer::Lower(b) => {
                let h = GEOPOTENTIAL_RADIUS_M * z_m / (GEOPOTENTIAL_RADIUS_M + z_m);
                let dh = h - BASES_GEOPOTENTIAL_M[b];
                let t_b = self.base_temperature_k[b];
                let lapse = LAPSE_K_PER_M[b];
                let p = self.base_pressure_pa[b] * geopotential_log_ratio(t_b, lapse, dh).exp();
                (t_b + lapse * dh, p)
            }
            Layer::Upper(k) => {
                let (z_b, t_b) = (self.upper_base_m[k], self.upper_temperature_k[k]);
                let lapse =
                    (self.upper_temperature_k[k + 1] - t_b) / (self.upper_base_m[k + 1] - z_b);
                let i = hydrostatic_integral(t_b, lapse, z_b, z_m);
                (
                    t_b + lapse * (z_m - z_b),
                    self.upper_pressure_pa[k] * (-upper_constant() * i).exp(),
                )
            }
        }
    }

    /// The air at `altitude_m` by the formulas of `layer`.
    #[inline]
    fn state(&self, altitude_m: f64, layer: Layer) -> AtmosphereState {
        let z = altitude_m.clamp(FLOOR_ALTITUDE_M, CEILING_ALTITUDE_M);
        let (t_m, p) = self.temperature_pressure(z, layer);
        let t_m = t_m.max(1.0);
        let t = t_m * molecular_weight_ratio(&self.upper_base_m, z);
        let vacuum = altitude_m > CEILING_ALTITUDE_M;
        AtmosphereState {
            temperature_k: t,
            pressure_pa: if vacuum { 0.0 } else { p },
            density_kg_m3: if vacuum {
                0.0
            } else {
                p * SEA_LEVEL_MOLECULAR_WEIGHT / (GAS_CONSTANT_J_KMOL_K * t_m)
            },
            speed_of_sound_m_s: (GAMMA * GAS_CONSTANT_J_KMOL_K * t_m / SEA_LEVEL_MOLECULAR_WEIGHT)
                .sqrt(),
            viscosity_pa_s: sutherland_viscosity_pa_s(t),
        }
    }
}

/// A layer of the hybrid model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Layer {
    Lower(usize),
    Upper(usize),
}

/// The geometric altitudes of the layer bases, where the lapse rate changes: the 1976 geopotential
/// bases converted (Z = r0 H / (r0 - H)), the 86 km junction and the 1962 bases above, m.
pub(crate) fn kink_altitudes_m() -> Vec<f64> {
    let lower = BASES_GEOPOTENTIAL_M[1..7]
        .iter()
        .map(|&h| GEOPOTENTIAL_RADIUS_M * h / (GEOPOTENTIAL_RADIUS_M - h));
    let upper = TABLE[JUNCTION_ROW..].iter().map(|l| l.base_m);
    lower.chain(upper).collect()
}

/// g0 M0 r0^2 / R*, K m.
#[inline]
fn upper_constant() -> f64 {
    HYDROSTATIC_K_PER_M * GEOPOTENTIAL_RADIUS_M * GEOPOTENTIAL_RADIUS_M
}

/// M/M0 at geometric altitude `z_m`: 1 below 80 km, US 1976 Table 8 to 86 km, then the 21-layer
/// table's molecular weights scaled to join at 86 km.
fn molecular_weight_ratio(upper_base_m: &[f64; UPPER_LAYERS], z_m: f64) -> f64 {
    if z_m <= 80_000.0 {
        1.0
    } else if z_m < JUNCTION_M {
        let x = (z_m - 80_000.0) / 500.0;
        let i = (x as usize).min(11);
        let f = x - i as f64;
        MOLECULAR_WEIGHT_RATIO_80_86[i] * (1.0 - f) + MOLECULAR_WEIGHT_RATIO_80_86[i + 1] * f
    } else {
        let k = layer_index(&upper_base_m[..UPPER_LAYERS - 1], z_m) + JUNCTION_ROW;
        let (lo, hi) = (TABLE[k], TABLE[k + 1]);
        let f = ((z_m - lo.base_m) / (hi.base_m - lo.base_m)).clamp(0.0, 1.0);
        let m = lo.molecular_weight + f * (hi.molecular_weight - lo.molecular_weight);
        MOLECULAR_WEIGHT_RATIO_80_86[12] * m / TABLE[JUNCTION_ROW].molecular_weight
    }
}

impl Atmosphere for Us76Hybrid {
    fn at(&self, altitude_m: f64) -> AtmosphereState {
        let z = altitude_m.clamp(FLOOR_ALTITUDE_M, CEILING_ALTITUDE_M);
        self.state(altitude_m, self.layer_of(z))
    }

    #[inline]
    fn air(&self, altitude_m: f64, layer: Option<usize>) -> Air {
        let z = altitude_m.clamp(FLOOR_ALTITUDE_M, CEILING_ALTITUDE_M);
        let l = match layer {
            Some(l) => self.locked(z, l),
            None => self.layer_of(z),
        };
        let (t_m, p) = self.temperature_pressure(z, l);
        let t_m = t_m.max(1.0);
        if altitude_m > CEILING_ALTITUDE_M {
            return Air {
                pressure_pa: 0.0,
                density_kg_m3: 0.0,
                speed_of_sound_m_s: (GAMMA * GAS_CONSTANT_J_KMOL_K * t_m
                    / SEA_LEVEL_MOLECULAR_WEIGHT)
                    .sqrt(),
            };
        }
        Air {
            pressure_pa: p,
            density_kg_m3: p * SEA_LEVEL_MOLECULAR_WEIGHT / (GAS_CONSTANT_J_KMOL_K * t_m),
            speed_of_sound_m_s: (GAMMA * GAS_CONSTANT_J_KMOL_K * t_m / SEA_LEVEL_MOLECULAR_WEIGHT)
                .sqrt(),
        }
    }

    /// 0-6 the 1976 layers, 7 and above the 1962 ones.
    fn layer(&self, altitude_m: f64) -> usize {
        match self.layer_of(altitude_m.clamp(FLOOR_ALTITUDE_M, CEILING_ALTITUDE_M)) {
            Layer::Lower(b) => b,
            Layer::Upper(k) => 7 + k,
        }
    }

    #[inline]
    fn at_layer(&self, altitude_m: f64, layer: usize) -> AtmosphereState {
        let z = altitude_m.clamp(FLOOR_ALTITUDE_M, CEILING_ALTITUDE_M);
        self.state(altitude_m, self.locked(z, layer))
    }
}
