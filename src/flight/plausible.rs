//! What a valid problem may still get wrong: plausibility warnings (they do not stop a run;
//! `--strict` makes them bad input), and every engine's figures, printed and in the summary, that
//! would show a unit typed wrong.
//!
//! The checks and their bounds:
//! - a launch elevation under 5 deg (radians typed as degrees: 1.4 "deg" is 80 deg);
//! - a thrust-to-weight ratio under 1 over the first second after lift-off (the vehicle cannot
//!   leave the pad, or falls off a short rail);
//! - a mean vacuum specific impulse outside 100-480 s (no chemical propellant; thrust in kN typed
//!   as N gives 1/1000 of it, in N typed as kN 1000 times);
//! - a RASP motor whose total impulse is outside its designation's letter class (a K motor has
//!   1,280.01-2,560 N s), when its name starts with one.

use super::model::Model;
use crate::earth::STANDARD_GRAVITY_M_S2;
use crate::problem::Problem;
use crate::propulsion::SEA_LEVEL_PRESSURE_PA;
use serde::Serialize;

/// A warning: the field it concerns and what looks wrong.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    /// JSON path of the field.
    pub path: String,
    /// What was found and why it is implausible.
    pub message: String,
}

/// An engine's figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EngineFigures {
    /// Its name.
    pub name: String,
    /// Propellant, kg.
    pub propellant_kg: f64,
    /// Burn time, s.
    pub burn_time_s: f64,
    /// Total impulse in vacuum, N s.
    pub total_impulse_vacuum_n_s: f64,
    /// Total impulse at sea-level pressure, N s.
    pub total_impulse_sea_level_n_s: f64,
    /// Mean specific impulse in vacuum (total impulse over propellant weight), s.
    pub mean_isp_vacuum_s: f64,
    /// Mean specific impulse at sea level, s.
    pub mean_isp_sea_level_s: f64,
}

/// The figures of every engine of `model`.
pub fn engine_figures(model: &Model) -> Vec<EngineFigures> {
    model
        .vehicle
        .engines
        .iter()
        .map(|m| {
            let e = &m.engine;
            let vacuum = e.impulse_at_pressure_ns(0.0);
            let sea_level = e.impulse_at_pressure_ns(SEA_LEVEL_PRESSURE_PA);
            let weight = e.propellant_kg * STANDARD_GRAVITY_M_S2;
            EngineFigures {
                name: e.name.clone(),
                propellant_kg: e.propellant_kg,
                burn_time_s: e.curve.burn_time_s(),
                total_impulse_vacuum_n_s: vacuum,
                total_impulse_sea_level_n_s: sea_level,
                mean_isp_vacuum_s: vacuum / weight,
                mean_isp_sea_level_s: sea_level / weight,
            }
        })
        .collect()
}

/// Lowest launch elevation taken as meant, deg.
pub const MIN_ELEVATION_DEG: f64 = 5.0;
/// The range of mean vacuum specific impulse of chemical propulsion taken as plausible, s.
pub const ISP_RANGE_S: (f64, f64) = (100.0, 480.0);

/// The warnings of a problem flown with `model`.
pub fn warnings(p: &Problem, model: &Model) -> Vec<Warning> {
    let mut out = Vec::new();
    if let Some(l) = &p.launch {
        if l.elevation_deg < MIN_ELEVATION_DEG {
            out.push(Warning {
                path: "launch.elevation_deg".into(),
                message: format!(
                    "{} deg: a launch under {MIN_ELEVATION_DEG} deg above the horizon (radians \
                     typed as degrees? {} rad is {:.1} deg)",
                    l.elevation_deg,
                    l.elevation_deg,
                    l.elevation_deg.to_degrees()
                ),
            });
        }
        if let Some(w) = lift_off_thrust_to_weight(p, model) {
            out.push(w);
        }
    }
    for (i, f) in engine_figures(model).iter().enumerate() {
        let path = engine_path(p, i);
        let isp = f.mean_isp_vacuum_s;
        if !(ISP_RANGE_S.0..=ISP_RANGE_S.1).contains(&isp) {
            out.push(Warning {
                path: path.clone(),
                message: format!(
                    "mean vacuum Isp {isp:.1} s ({:.4e} N s from {} kg of propellant): outside \
                     {}-{} s, beyond chemical propulsion (thrust in kN under a newton header, or \
                     a propellant mass in the wrong unit?)",
                    f.total_impulse_vacuum_n_s, f.propellant_kg, ISP_RANGE_S.0, ISP_RANGE_S.1
                ),
            });
        }
        if let Some((letter, lo, hi)) = rasp_class(&f.name) {
            let i_sl = f.total_impulse_sea_level_n_s;
            if !(lo..=hi).contains(&i_sl) {
                out.push(Warning {
                    path,
                    message: format!(
                        "total impulse {i_sl:.1} N s, outside the {letter} class its name gives \
                         ({lo}-{hi} N s)"
                    ),
                });
            }
        }
    }
    out
}

/// The defaults that decide a flight and that a reader of the file might not expect, each as
/// (path, what acts): a stage with no `separation` separates at its own burnout, the top one
/// from the payload (a two-stage sounding rocket's apogee 136 km instead of 208 km with the
/// second stage kept).
pub fn defaults_in_force(p: &Problem) -> Vec<Warning> {
    let n = p.vehicle.stages.len();
    let falls = p
        .vehicle
        .stages
        .iter()
        .enumerate()
        .filter(|(_, s)| s.descent.is_none())
        .filter(|(_, s)| s.separation.as_ref().is_none_or(|t| t.after != "never"))
        .map(|(i, s)| Warning {
            path: format!("vehicle.stages.{i}.descent"),
            message: format!(
                "not given: the spent stage `{}` falls nose-first, on its power-off Cd table and \
                 area (a tumbling stage falls slower: give `descent`)",
                s.name
            ),
        });
    p.vehicle
        .stages
        .iter()
        .enumerate()
        .filter(|(_, s)| s.separation.is_none())
        .map(|(i, s)| Warning {
            path: format!("vehicle.stages.{i}.separation"),
            message: if i + 1 == n && p.vehicle.payload_mass_kg > 0.0 {
                format!(
                    "not given: the top stage `{}` separates from the payload at its own burnout \
                     (`{{\"after\": \"never\"}}` keeps it attached)",
                    s.name
                )
            } else {
                format!("not given: stage `{}` separates at its own burnout", s.name)
            },
        })
        .chain(falls)
        .collect()
}

/// The JSON path of engine `i` (in the model's order: stage by stage, engine by engine).
fn engine_path(p: &Problem, i: usize) -> String {
    let mut k = 0;
    for (s, stage) in p.vehicle.stages.iter().enumerate() {
        for e in 0..stage.engines.len() {
            if k == i {
                return format!("vehicle.stages.{s}.engines.{e}");
            }
            k += 1;
        }
    }
    format!("vehicle.engines.{i}")
}

/// A warning when the engines lit at lift-off never lift the lift-off weight in the first second
/// (thrust at the site's pressure).
fn lift_off_thrust_to_weight(p: &Problem, model: &Model) -> Option<Warning> {
    let v = &model.vehicle;
    let pressure = crate::atmosphere::Atmosphere::at(
        &model.env.atmosphere,
        p.launch.as_ref().map_or(0.0, |l| l.altitude_m),
    )
    .pressure_pa;
    let lit: Vec<(&crate::vehicle::MountedEngine, f64)> = v
        .engines
        .iter()
        .filter(|m| m.ignition.after == "liftoff" && m.ignition.when.is_empty())
        .map(|m| (m, m.ignition.delay_s))
        .filter(|(_, d)| *d < 1.0)
        .collect();
    if lit.is_empty() {
        return None;
    }
    let weight = v.initial_mass_kg() * STANDARD_GRAVITY_M_S2;
    let best = (0..=1000)
        .map(|k| {
            let t = k as f64 * 1e-3;
            lit.iter()
                .map(|(m, d)| m.engine.thrust_n(t - d, pressure))
                .sum::<f64>()
        })
        .fold(0.0, f64::max);
    (best < weight).then(|| Warning {
        path: "vehicle".into(),
        message: format!(
            "thrust-to-weight {:.3} at most in the first second after lift-off ({best:.1} N \
             against {weight:.1} N): the vehicle cannot leave the launcher",
            best / weight
        ),
    })
}

/// The letter class of a RASP designation (`K1000T`, `AeroTech_K1000T`, `M1670`): the letter and
/// its total-impulse range, N s (NAR: A is 1.26-2.5 N s, each letter doubling).
fn rasp_class(name: &str) -> Option<(char, f64, f64)> {
    let base = name.rsplit(['_', ' ', '-']).next().unwrap_or(name);
    let mut chars = base.chars();
    let letter = chars.next()?.to_ascii_uppercase();
    let digits: String = chars.take_while(char::is_ascii_digit).collect();
    if !letter.is_ascii_uppercase() || letter > 'O' || digits.is_empty() {
        return None;
    }
    let n = letter as i32 - 'A' as i32;
    let hi = 2.5 * 2f64.powi(n);
    Some((letter, hi / 2.0, hi))
}

#[cfg(test)]
mod tests {
    use super::rasp_class;

    #[test]
    fn rasp_designations_give_their_letter_class() {
        assert_eq!(rasp_class("K1000T"), Some(('K', 1280.0, 2560.0)));
        assert_eq!(rasp_class("Cesaroni_M1670"), Some(('M', 5120.0, 10240.0)));
        assert_eq!(rasp_class("sustainer_engine"), None);
        assert_eq!(rasp_class("motor1"), None);
    }
}
