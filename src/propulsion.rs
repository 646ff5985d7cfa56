//! Propulsion: engines with a constant thrust or a thrust-versus-time table, thrust given at sea
//! level or in vacuum, corrected for the ambient pressure over the nozzle exit area.
//!
//! Thrust (Sutton & Biblarz, *Rocket Propulsion Elements*, 9th ed., eq. 2-14):
//! F(t, p_a) = F_ref(t) + (p_ref - p_a) A_e, with p_ref = 101,325 Pa for a sea-level rating and 0 for a
//! vacuum rating, never below zero.
//!
//! Mass flow follows the reference thrust, not the ambient correction (the flow through a choked
//! nozzle does not depend on the back pressure): mdot(t) = m_p F_ref(t) / I_ref, with I_ref the
//! integral of F_ref over the burn, so exactly the propellant m_p is burnt. For a constant thrust
//! this is m_p / t_b, and F_ref / mdot = g0 Isp_ref (models.md §1.2: T and Isp of the same condition).

/// Sea-level pressure, Pa (US 1976).
pub const SEA_LEVEL_PRESSURE_PA: f64 = 101_325.0;

/// The time history of an engine's reference thrust, from ignition.
#[derive(Debug, Clone, PartialEq)]
pub enum ThrustCurve {
    /// Constant thrust `thrust_n` for `burn_time_s`.
    Constant {
        /// Reference thrust, N.
        thrust_n: f64,
        /// Burn time, s.
        burn_time_s: f64,
    },
    /// Piecewise-linear thrust; `time_s` starts at 0 and its last value is the burn time.
    Table {
        /// Times from ignition, s, strictly increasing from 0.
        time_s: Vec<f64>,
        /// Reference thrust at each time, N.
        thrust_n: Vec<f64>,
    },
}

impl ThrustCurve {
    /// Burn time, s.
    pub fn burn_time_s(&self) -> f64 {
        match self {
            ThrustCurve::Constant { burn_time_s, .. } => *burn_time_s,
            ThrustCurve::Table { time_s, .. } => time_s.last().copied().unwrap_or(0.0),
        }
    }

    /// Reference thrust `tau_s` after ignition, N (0 before ignition and after burnout).
    #[inline]
    pub fn thrust_n(&self, tau_s: f64) -> f64 {
        if !(0.0..=self.burn_time_s()).contains(&tau_s) {
            return 0.0;
        }
        match self {
            ThrustCurve::Constant { thrust_n, .. } => *thrust_n,
            ThrustCurve::Table { time_s, thrust_n } => {
                crate::aero::interpolate_clamped(time_s, thrust_n, tau_s)
            }
        }
    }

    /// Integral of the reference thrust from ignition to `tau_s` (clamped to the burn), N s.
    pub fn impulse_ns(&self, tau_s: f64) -> f64 {
        let tau = tau_s.clamp(0.0, self.burn_time_s());
        match self {
            ThrustCurve::Constant { thrust_n, .. } => thrust_n * tau,
            ThrustCurve::Table { time_s, thrust_n } => {
                let mut total = 0.0;
                for i in 0..time_s.len().saturating_sub(1) {
                    let (t0, t1) = (time_s[i], time_s[i + 1]);
                    if tau <= t0 {
                        break;
                    }
                    let te = tau.min(t1);
                    let f_end =
                        thrust_n[i] + (thrust_n[i + 1] - thrust_n[i]) * (te - t0) / (t1 - t0);
                    total += 0.5 * (thrust_n[i] + f_end) * (te - t0);
                }
                total
            }
        }
    }
}

/// A ready-to-fly engine.
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    /// Its name in events (`<name>_ignition`, `<name>_burnout`).
    pub name: String,
    /// Reference thrust history.
    pub curve: ThrustCurve,
    /// Ambient pressure of the thrust rating, Pa: sea level or 0 (vacuum).
    pub reference_pressure_pa: f64,
    /// Nozzle exit area, m^2.
    pub exit_area_m2: f64,
    /// Propellant burnt over the whole burn, kg.
    pub propellant_kg: f64,
    /// m_p / I_ref, kg/(N s).
    flow_per_thrust: f64,
}

impl Engine {
    /// An engine from its curve, rating and propellant load; `None` if the curve has no impulse.
    pub fn new(
        name: String,
        curve: ThrustCurve,
        reference_pressure_pa: f64,
        exit_area_m2: f64,
        propellant_kg: f64,
    ) -> Option<Self> {
        let impulse = curve.impulse_ns(f64::INFINITY);
        if impulse.is_nan() || impulse <= 0.0 {
            return None;
        }
        Some(Engine {
            name,
            flow_per_thrust: propellant_kg / impulse,
            curve,
            reference_pressure_pa,
            exit_area_m2,
            propellant_kg,
        })
    }

    /// Thrust `tau_s` after ignition at ambient pressure `p_a`, N.
    #[inline]
    pub fn thrust_n(&self, tau_s: f64, ambient_pressure_pa: f64) -> f64 {
        let f_ref = self.curve.thrust_n(tau_s);
        if f_ref <= 0.0 {
            return 0.0;
        }
        (f_ref + (self.reference_pressure_pa - ambient_pressure_pa) * self.exit_area_m2).max(0.0)
    }

    /// Mass flow `tau_s` after ignition, kg/s.
    #[inline]
    pub fn mass_flow_kg_s(&self, tau_s: f64) -> f64 {
        self.curve.thrust_n(tau_s) * self.flow_per_thrust
    }

    /// Propellant burnt from ignition to `tau_s`, kg.
    pub fn propellant_used_kg(&self, tau_s: f64) -> f64 {
        self.curve.impulse_ns(tau_s) * self.flow_per_thrust
    }

    /// Specific impulse of the reference rating, s.
    pub fn reference_isp_s(&self) -> f64 {
        1.0 / (self.flow_per_thrust * crate::earth::STANDARD_GRAVITY_M_S2)
    }
}
