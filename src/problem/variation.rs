//! Which numbers of a problem may be varied (by `--set`, a design variable, a sweep or a
//! dispersion) without the variation changing something it does not name.
//!
//! An engine of constant thrust given by `thrust_n` and `burn_time_s` has its Isp fixed by those
//! two and its propellant (Isp = F t_b / (m_p g0)): varying any of the three alone would silently
//! change the Isp, so none may be varied; give the engine by `isp_s` (thrust follows the burn time,
//! Isp and propellant held) or by `thrust_n` and `isp_s` (burn time follows). An engine given by
//! `isp_s` rated at sea level with a nozzle exit area has a vacuum impulse that grows with its burn
//! time (I_vac = m_p g0 Isp_sl + p_sl A_e t_b), which breaks the law of `crate::propulsion`: its
//! burn time may be varied only when the Isp is rated in vacuum, or the exit area is 0.

use super::{Engine, Issue, Problem, Rating};

/// Why varying `path` of `problem` is refused; `by` names who varies it (e.g. `--set`,
/// `optimise.variables.3.path`), and is the issue's path.
pub fn check(problem: &Problem, path: &str, by: &str) -> Option<Issue> {
    let parts: Vec<&str> = path.split('.').collect();
    let ["vehicle", "stages", si, "engines", ei, field] = parts.as_slice() else {
        return None;
    };
    let engine = problem
        .vehicle
        .stages
        .get(si.parse::<usize>().ok()?)?
        .engines
        .get(ei.parse::<usize>().ok()?)?;
    let reason = refusal(engine, field)?;
    Some(Issue {
        path: by.to_string(),
        found: format!("`{path}`"),
        allowed: reason,
    })
}

fn refusal(e: &Engine, field: &str) -> Option<String> {
    let curve = e.thrust_table.is_some() || e.thrust_file.is_some();
    if curve {
        return None;
    }
    let given_thrust_and_burn = e.thrust_n.is_some() && e.burn_time_s.is_some();
    if given_thrust_and_burn && matches!(field, "burn_time_s" | "thrust_n" | "propellant_mass_kg") {
        return Some(format!(
            "not variable: engine `{}` is given by thrust_n and burn_time_s, so varying {field} alone would change its Isp (F t_b / (m_p g0)); give it by isp_s and burn_time_s (thrust follows, Isp and propellant held) or by thrust_n and isp_s (burn time follows)",
            e.name
        ));
    }
    let sea_level_isp =
        e.isp_s.is_some() && e.rating == Rating::SeaLevel && e.nozzle_exit_area_m2 > 0.0;
    if field == "burn_time_s" && sea_level_isp {
        return Some(format!(
            "not variable: engine `{}` has a sea-level Isp and a nozzle exit area, so its vacuum impulse would grow with its burn time (m_p g0 Isp_sl + p_sl A_e t_b); give its Isp in vacuum (rating \"vacuum\") to vary the burn time at a fixed vacuum Isp",
            e.name
        ));
    }
    None
}
