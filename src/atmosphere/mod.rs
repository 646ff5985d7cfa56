//! Standard atmospheres behind one trait.
//!
//! - [`Us76Hybrid`] (default, `us76-hybrid`): the US Standard Atmosphere 1976 from -5 to 86 km
//!   (geopotential layers, exact), then the US 1962 temperature and molecular-weight segments of
//!   Tewari's 21-layer table from 86 to 2000 km, hydrostatically integrated with inverse-square
//!   gravity from the 1976 values at 86 km, so that pressure, density and temperature are continuous.
//! - [`TewariAtmosphere`] (`tewari`): the paper's 21-layer routine reproduced exactly, for comparison
//!   with the paper (models.md §4.1-4.3, including its known deviations, §4.4).
//! - `vacuum`: no air at all.
//!
//! # Behaviour out of range
//! Below -5 km (US 1976's lower limit) the properties are held at their -5 km values; between -5 and
//! 0 km the first layer is extended. Above 2000 km the air is a vacuum: pressure and density are zero,
//! temperature and speed of sound are held at their 2000 km values (so a Mach number stays finite).

mod tewari;
mod us76;

pub use tewari::TewariAtmosphere;
pub use us76::Us76Hybrid;

use serde::{Deserialize, Serialize};

/// Lowest altitude either model is defined at, m; below it the properties are held.
pub const FLOOR_ALTITUDE_M: f64 = -5_000.0;
/// Highest altitude of the tables, m; above it the air is a vacuum.
pub const CEILING_ALTITUDE_M: f64 = 2_000_000.0;

/// The state of the air at one altitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AtmosphereState {
    /// Kinetic temperature, K.
    pub temperature_k: f64,
    /// Static pressure, Pa.
    pub pressure_pa: f64,
    /// Density, kg/m^3.
    pub density_kg_m3: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound_m_s: f64,
    /// Dynamic viscosity (Sutherland), Pa s.
    pub viscosity_pa_s: f64,
}

/// A model of the air as a function of geometric altitude.
pub trait Atmosphere {
    /// The air at geometric altitude `altitude_m` above the ellipsoid.
    fn at(&self, altitude_m: f64) -> AtmosphereState;
}

/// The atmosphere a problem file can name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AtmosphereKind {
    /// US 1976 to 86 km, US 1962 layers above.
    #[default]
    #[serde(rename = "us76-hybrid")]
    Us76Hybrid,
    /// The paper's 21-layer routine, exactly.
    Tewari,
    /// No air.
    Vacuum,
}

/// A ready-to-evaluate atmosphere (an enum rather than a trait object: it sits in the hot loop).
#[derive(Debug, Clone)]
pub enum AtmosphereModel {
    /// See [`Us76Hybrid`].
    Us76Hybrid(Us76Hybrid),
    /// See [`TewariAtmosphere`].
    Tewari(TewariAtmosphere),
    /// No air (speed of sound 0: Mach numbers are reported as 0).
    Vacuum,
}

impl AtmosphereModel {
    /// Build the model a problem names.
    pub fn new(kind: AtmosphereKind) -> Self {
        match kind {
            AtmosphereKind::Us76Hybrid => AtmosphereModel::Us76Hybrid(Us76Hybrid::new()),
            AtmosphereKind::Tewari => AtmosphereModel::Tewari(TewariAtmosphere::new()),
            AtmosphereKind::Vacuum => AtmosphereModel::Vacuum,
        }
    }
}

impl Atmosphere for AtmosphereModel {
    #[inline]
    fn at(&self, altitude_m: f64) -> AtmosphereState {
        match self {
            AtmosphereModel::Us76Hybrid(a) => a.at(altitude_m),
            AtmosphereModel::Tewari(a) => a.at(altitude_m),
            AtmosphereModel::Vacuum => AtmosphereState {
                temperature_k: 0.0,
                pressure_pa: 0.0,
                density_kg_m3: 0.0,
                speed_of_sound_m_s: 0.0,
                viscosity_pa_s: 0.0,
            },
        }
    }
}

/// Sutherland's law, mu = beta T^1.5 / (T + S), beta = 1.458e-6 kg/(m s K^0.5), S = 110.4 K
/// (US 1976 eq. 51).
#[inline]
pub fn sutherland_viscosity_pa_s(temperature_k: f64) -> f64 {
    1.458e-6 * temperature_k * temperature_k.sqrt() / (temperature_k + 110.4)
}

/// Index of the layer holding `x`: the last base at or below it (0 below the first base).
#[inline]
pub(crate) fn layer_index(bases: &[f64], x: f64) -> usize {
    bases.partition_point(|&b| b <= x).saturating_sub(1)
}
