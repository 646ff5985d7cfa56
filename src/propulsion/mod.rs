//! Propulsion: engines with a constant thrust or a thrust-versus-time curve, given at sea level or
//! in vacuum, and the ambient-pressure correction over the nozzle exit area.
//!
//! # The law
//! Every engine is held internally by its **vacuum** thrust history F_vac(t), so that
//!
//! ```text
//! F(t, p_a) = max(F_vac(t) - p_a A_e, 0)          (Sutton & Biblarz, 9th ed., eq. 2-14)
//! mdot(t)   = F_vac(t) / (g0 Isp_vac)             (choked nozzle: the flow follows the chamber)
//! ```
//!
//! A curve rated at sea level is converted point by point: F_vac = F_sl + p_sl A_e where the
//! motor thrusts (F_sl > 0) and 0 where it does not (before ignition, after burnout). The vacuum
//! impulse I_vac = integral of F_vac is then the motor's invariant: exactly the propellant m_p is
//! burnt (m_p = I_vac / (g0 Isp_vac)).
//!
//! **Re-designing the grain for another burn time.** A curve stretched to a burn time t_b keeps its
//! shape and its *vacuum* impulse: F_vac'(t) = F_vac(t / k) / k with k = t_b / t_nat. The vacuum Isp
//! is unchanged (the same propellant in the same nozzle); at sea level a longer burn loses more to
//! back pressure (I_sl = I_vac - p_sl A_e t_b), as it should. A constant-thrust engine given by its
//! Isp keeps its Isp and propellant, so its thrust follows the burn time; one given by thrust and
//! burn time has its Isp fixed by those two and its burn time cannot be varied (the problem checks
//! refuse it, see `problem::variation`).

pub mod motor_file;

/// Sea-level pressure, Pa (US 1976).
pub const SEA_LEVEL_PRESSURE_PA: f64 = 101_325.0;

/// The time history of an engine's vacuum thrust, from ignition.
#[derive(Debug, Clone, PartialEq)]
pub enum ThrustCurve {
    /// Constant vacuum thrust `thrust_n` for `burn_time_s`.
    Constant {
        /// Vacuum thrust, N.
        thrust_n: f64,
        /// Burn time, s.
        burn_time_s: f64,
    },
    /// Piecewise-linear vacuum thrust; `time_s` starts at 0 and its last value is the burn time.
    Table {
        /// Times from ignition, s, strictly increasing from 0.
        time_s: Vec<f64>,
        /// Vacuum thrust at each time, N.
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

    /// Vacuum thrust `tau_s` after ignition, N (0 before ignition and after burnout).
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

    /// Integral of the vacuum thrust from ignition to `tau_s` (clamped to the burn), N s.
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

    /// The times inside the burn where the thrust has a corner (table breakpoints), s from
    /// ignition: the flight ends integration steps on them.
    pub fn breakpoints_s(&self) -> &[f64] {
        match self {
            ThrustCurve::Constant { .. } => &[],
            ThrustCurve::Table { time_s, .. } => {
                let n = time_s.len();
                if n > 2 {
                    &time_s[1..n - 1]
                } else {
                    &[]
                }
            }
        }
    }

    /// The same curve with its time axis stretched to `burn_time_s` at the same impulse.
    pub fn stretched(&self, burn_time_s: f64) -> ThrustCurve {
        let natural = self.burn_time_s();
        if !(natural > 0.0 && burn_time_s > 0.0) {
            return self.clone();
        }
        let k = burn_time_s / natural;
        match self {
            ThrustCurve::Constant { thrust_n, .. } => ThrustCurve::Constant {
                thrust_n: thrust_n / k,
                burn_time_s,
            },
            ThrustCurve::Table { time_s, thrust_n } => ThrustCurve::Table {
                time_s: time_s.iter().map(|t| t * k).collect(),
                thrust_n: thrust_n.iter().map(|f| f / k).collect(),
            },
        }
    }
}

/// A ready-to-fly engine.
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    /// Its name in events (`<name>_ignition`, `<name>_burnout`).
    pub name: String,
    /// Vacuum thrust history.
    pub curve: ThrustCurve,
    /// Nozzle exit area, m^2.
    pub exit_area_m2: f64,
    /// Propellant burnt over the whole burn, kg.
    pub propellant_kg: f64,
    /// m_p / I_vac, kg/(N s).
    flow_per_thrust: f64,
}

impl Engine {
    /// An engine from its vacuum curve and propellant load; `None` if the curve has no impulse.
    pub fn new(
        name: String,
        curve: ThrustCurve,
        exit_area_m2: f64,
        propellant_kg: f64,
    ) -> Option<Self> {
        let impulse = curve.impulse_ns(f64::INFINITY);
        if !(impulse.is_finite() && impulse > 0.0 && propellant_kg > 0.0) {
            return None;
        }
        Some(Engine {
            name,
            flow_per_thrust: propellant_kg / impulse,
            curve,
            exit_area_m2,
            propellant_kg,
        })
    }

    /// Thrust `tau_s` after ignition at ambient pressure `p_a`, N.
    #[inline]
    pub fn thrust_n(&self, tau_s: f64, ambient_pressure_pa: f64) -> f64 {
        let f_vac = self.curve.thrust_n(tau_s);
        if f_vac <= 0.0 {
            return 0.0;
        }
        (f_vac - ambient_pressure_pa * self.exit_area_m2).max(0.0)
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

    /// Vacuum specific impulse, s.
    pub fn vacuum_isp_s(&self) -> f64 {
        1.0 / (self.flow_per_thrust * crate::earth::STANDARD_GRAVITY_M_S2)
    }

    /// Total impulse delivered at a constant ambient pressure `p_a` over the whole burn, N s
    /// (the integral of max(F_vac - p_a A_e, 0), by the curve's own segments).
    pub fn impulse_at_pressure_ns(&self, ambient_pressure_pa: f64) -> f64 {
        let loss = ambient_pressure_pa * self.exit_area_m2;
        match &self.curve {
            ThrustCurve::Constant {
                thrust_n,
                burn_time_s,
            } => (thrust_n - loss).max(0.0) * burn_time_s,
            ThrustCurve::Table { time_s, thrust_n } => {
                // Each segment is linear; the clamp at zero cuts it at most once.
                let mut total = 0.0;
                for i in 0..time_s.len().saturating_sub(1) {
                    let (t0, t1) = (time_s[i], time_s[i + 1]);
                    let (a, b) = (thrust_n[i] - loss, thrust_n[i + 1] - loss);
                    let dt = t1 - t0;
                    total += if a >= 0.0 && b >= 0.0 {
                        0.5 * (a + b) * dt
                    } else if a <= 0.0 && b <= 0.0 {
                        0.0
                    } else {
                        let positive = a.max(b);
                        0.5 * positive * dt * positive / (a - b).abs()
                    };
                }
                total
            }
        }
    }
}

/// A tabulated curve converted from its rating to vacuum: F_vac = F + p_ref A_e where F > 0.
pub fn table_to_vacuum(
    time_s: &[f64],
    thrust_n: &[f64],
    reference_pressure_pa: f64,
    exit_area_m2: f64,
) -> ThrustCurve {
    ThrustCurve::Table {
        time_s: time_s.to_vec(),
        thrust_n: thrust_n
            .iter()
            .map(|&f| {
                if f > 0.0 {
                    f + reference_pressure_pa * exit_area_m2
                } else {
                    0.0
                }
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clamped_segment_is_integrated_exactly() {
        // 0 -> 10 N over 1 s with 4 N lost: the positive part is a triangle of 0.6 s x 6 N.
        let e = Engine::new(
            "e".into(),
            ThrustCurve::Table {
                time_s: vec![0.0, 1.0],
                thrust_n: vec![0.0, 10.0],
            },
            1.0,
            1.0,
        )
        .expect("engine");
        assert!((e.impulse_at_pressure_ns(4.0) - 0.5 * 0.6 * 6.0).abs() < 1e-12);
        assert!((e.impulse_at_pressure_ns(0.0) - 5.0).abs() < 1e-12);
    }
}
