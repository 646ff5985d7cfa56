//! The vehicle ready to fly: stages bottom to top, their engines, aerodynamic tables and thrust
//! pointing, built from the problem file's [`crate::problem::Vehicle`].

use crate::aero::CdTable;
use crate::earth::STANDARD_GRAVITY_M_S2;
use crate::problem::{self, Rating, ThrustMode, Trigger};
use crate::propulsion::{Engine, ThrustCurve, SEA_LEVEL_PRESSURE_PA};

/// Thrust pointing of a stage, radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pointing {
    /// Along the velocity relative to the air (zero angle of attack).
    Velocity,
    /// Pitch and heading held in the local horizon.
    Local {
        /// Pitch above the horizontal, rad.
        pitch_rad: f64,
        /// Heading from north, rad.
        heading_rad: f64,
    },
    /// At angles from the velocity: t = cos e cos m u_v + sin e cos m u_phi + sin m u_A
    /// (models.md §1.1, the seed's Eq. 14).
    Relative {
        /// epsilon, in the vertical plane toward up, rad.
        epsilon_rad: f64,
        /// mu, toward the right of the velocity, rad.
        mu_rad: f64,
    },
    /// Pitch and heading of the local horizon when the stage becomes the lowest, then held in
    /// inertial space.
    Inertial {
        /// Pitch above the horizontal at the start, rad.
        pitch_rad: f64,
        /// Heading from north at the start, rad.
        heading_rad: f64,
    },
}

/// One stage.
#[derive(Debug, Clone)]
pub struct Stage {
    /// Name.
    pub name: String,
    /// Inert mass, kg.
    pub dry_mass_kg: f64,
    /// Indices into [`Vehicle::engines`].
    pub engines: Vec<usize>,
    /// When it separates.
    pub separation: Trigger,
    /// Index into [`Vehicle::cd_tables`] while thrusting.
    pub cd_power_on: usize,
    /// Index into [`Vehicle::cd_tables`] while coasting.
    pub cd_power_off: usize,
    /// Thrust pointing while it is the lowest stage.
    pub pointing: Pointing,
}

/// An engine and the trigger that lights it.
#[derive(Debug, Clone)]
pub struct MountedEngine {
    /// The engine.
    pub engine: Engine,
    /// Its stage.
    pub stage: usize,
    /// When it ignites.
    pub ignition: Trigger,
}

/// The whole vehicle.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Stages, bottom first.
    pub stages: Vec<Stage>,
    /// Every engine of every stage.
    pub engines: Vec<MountedEngine>,
    /// Cd tables by index.
    pub cd_tables: Vec<CdTable>,
    /// Table for the payload alone.
    pub payload_cd: Option<usize>,
    /// Reference area, m^2.
    pub reference_area_m2: f64,
    /// Factor on Cd.
    pub cd_scale: f64,
    /// Payload mass, kg.
    pub payload_mass_kg: f64,
    /// Masses dropped at events: (name, mass kg, trigger).
    pub jettisons: Vec<(String, f64, Trigger)>,
}

impl Vehicle {
    /// Build from a validated problem's vehicle. Returns the dotted path and reason of anything that
    /// validation should have caught (it is checked again here, so this never panics).
    pub fn new(spec: &problem::Vehicle) -> Result<Self, (String, String)> {
        let names: Vec<&String> = spec.cd_tables.keys().collect();
        let table = |path: String, name: &str| -> Result<usize, (String, String)> {
            names
                .iter()
                .position(|n| n.as_str() == name)
                .ok_or((path, format!("unknown Cd table \"{name}\"")))
        };
        let mut stages = Vec::new();
        let mut engines = Vec::new();
        for (si, s) in spec.stages.iter().enumerate() {
            let sp = format!("vehicle.stages.{si}");
            let on = table(format!("{sp}.cd_power_on"), &s.cd_power_on)?;
            let off = match &s.cd_power_off {
                Some(n) => table(format!("{sp}.cd_power_off"), n)?,
                None => on,
            };
            let mut ids = Vec::new();
            for (ei, e) in s.engines.iter().enumerate() {
                ids.push(engines.len());
                engines.push(MountedEngine {
                    engine: build_engine(e).map_err(|m| (format!("{sp}.engines.{ei}"), m))?,
                    stage: si,
                    ignition: e.ignition.clone(),
                });
            }
            let td = &s.thrust_direction;
            let (pitch_rad, heading_rad) = (td.pitch_deg.to_radians(), td.heading_deg.to_radians());
            stages.push(Stage {
                name: s.name.clone(),
                dry_mass_kg: s.dry_mass_kg,
                engines: ids,
                separation: s.separation.clone().unwrap_or(Trigger {
                    after: format!("{}_burnout", s.name),
                    delay_s: 0.0,
                }),
                cd_power_on: on,
                cd_power_off: off,
                pointing: match td.mode {
                    ThrustMode::Velocity => Pointing::Velocity,
                    ThrustMode::Local => Pointing::Local {
                        pitch_rad,
                        heading_rad,
                    },
                    ThrustMode::Inertial => Pointing::Inertial {
                        pitch_rad,
                        heading_rad,
                    },
                    ThrustMode::Relative => Pointing::Relative {
                        epsilon_rad: td.epsilon_deg.to_radians(),
                        mu_rad: td.mu_deg.to_radians(),
                    },
                },
            });
        }
        let payload_cd = match &spec.payload_cd_table {
            Some(n) => Some(table("vehicle.payload_cd_table".into(), n)?),
            None => None,
        };
        Ok(Vehicle {
            stages,
            engines,
            cd_tables: spec.cd_tables.values().cloned().collect(),
            payload_cd,
            reference_area_m2: spec.reference_area_m2,
            cd_scale: spec.cd_scale,
            payload_mass_kg: spec.payload_mass_kg,
            jettisons: spec
                .jettisons
                .iter()
                .map(|j| (j.name.clone(), j.mass_kg, j.at.clone()))
                .collect(),
        })
    }

    /// Lift-off mass: payload, jettisoned masses, every stage's inert mass and every engine's
    /// propellant, kg.
    pub fn initial_mass_kg(&self) -> f64 {
        self.payload_mass_kg
            + self.jettisons.iter().map(|j| j.1).sum::<f64>()
            + self.stages.iter().map(|s| s.dry_mass_kg).sum::<f64>()
            + self
                .engines
                .iter()
                .map(|e| e.engine.propellant_kg)
                .sum::<f64>()
    }
}

/// An engine from its file form: constant thrust from `thrust_n` or from m_p g0 Isp / t_b; a table
/// optionally stretched to `burn_time_s` at the same impulse.
fn build_engine(e: &problem::Engine) -> Result<Engine, String> {
    let curve = match (&e.thrust_table, e.burn_time_s) {
        (Some(t), burn) => {
            let natural = t.time_s.last().copied().unwrap_or(0.0);
            let k = match burn {
                Some(b) if natural > 0.0 => b / natural,
                _ => 1.0,
            };
            ThrustCurve::Table {
                time_s: t.time_s.iter().map(|x| x * k).collect(),
                thrust_n: t.thrust_n.iter().map(|f| f / k).collect(),
            }
        }
        (None, Some(burn)) => {
            let thrust_n = match (e.thrust_n, e.isp_s) {
                (Some(f), _) => f,
                (None, Some(isp)) => e.propellant_mass_kg * STANDARD_GRAVITY_M_S2 * isp / burn,
                (None, None) => return Err("needs thrust_n or isp_s".into()),
            };
            ThrustCurve::Constant {
                thrust_n,
                burn_time_s: burn,
            }
        }
        (None, None) => return Err("needs burn_time_s or a thrust_table".into()),
    };
    let p_ref = match e.rating {
        Rating::SeaLevel => SEA_LEVEL_PRESSURE_PA,
        Rating::Vacuum => 0.0,
    };
    Engine::new(
        e.name.clone(),
        curve,
        p_ref,
        e.nozzle_exit_area_m2,
        e.propellant_mass_kg,
    )
    .ok_or_else(|| "has no impulse".to_string())
}
