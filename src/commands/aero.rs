//! `ascent aero`: the aerodynamics estimated from a problem's geometry, its drawings, and the
//! static margin over its flight.

use super::{commit, default_out_dir, encode_error, parse_sets, prepare_out, CommandError};
use crate::aero::estimate::Estimate;
use crate::flight::{self, model::Model, FlyOptions};
use crate::problem::{self, Problem, Source};
use crate::report::drawing::{self, Drawing};
use crate::report::plots::{Figure, Panel, Series};
use crate::report::tables::csv_bytes;
use crate::report::{json_bytes, OutputSet};
use serde::Serialize;
use std::path::Path;

/// One row of `aero.csv`.
#[derive(Debug, Serialize)]
struct AeroRow {
    configuration: String,
    mach: f64,
    ca_power_off: f64,
    ca_power_on: f64,
    cn_alpha_per_rad: f64,
    cp_from_nose_m: f64,
    cm_q: Option<f64>,
    cl_p: f64,
    cl_0: f64,
    cm_q_about_cg_from_nose_m: Option<f64>,
    friction: f64,
    forebody: f64,
    boat_tail: f64,
    fins: f64,
    base_power_off: f64,
    base_power_on: f64,
    reference_area_m2: f64,
    reference_length_m: f64,
}

/// One row of `components.csv`: a surface's share of the normal force at Mach 0.
#[derive(Debug, Serialize)]
struct ComponentRow {
    configuration: String,
    surface: String,
    cn_alpha_per_rad: f64,
    cp_from_nose_m: f64,
}

/// One configuration in `aero.json`.
#[derive(Debug, Serialize)]
struct ConfigurationSummary {
    configuration: String,
    length_m: f64,
    reference_diameter_m: f64,
    reference_area_m2: f64,
    cn_alpha_per_rad_mach_0: f64,
    cp_from_nose_m_mach_0: f64,
    cg_from_nose_m_full: Option<f64>,
    cg_from_nose_m_burnt: Option<f64>,
    static_margin_calibres_full_mach_0: Option<f64>,
    static_margin_calibres_burnt_mach_0: Option<f64>,
    body_lift_k_a_plan_over_a_ref: f64,
    body_lift_centre_from_nose_m: f64,
    component_mass_kg_estimated: Option<f64>,
    component_mass_centre_from_nose_m: Option<f64>,
    ca_power_off_mach_0_5: f64,
}

/// One row of `static_margin.csv`.
#[derive(Debug, Serialize)]
struct MarginRow {
    time_s: f64,
    mach: f64,
    altitude_m: f64,
    cg_from_nose_m: f64,
    static_margin_calibres: f64,
    total_incidence_deg: f64,
}

/// Estimate the aerodynamics of every configuration with a geometry and write `aero.csv`,
/// `components.csv`, `aero.json` and a drawing of each; for a 6-DOF problem, fly it and write
/// the static margin over the flight. Exit 2 if no stage states a geometry.
pub fn aero(
    file: &Path,
    out_dir: Option<&Path>,
    sets: &[String],
) -> Result<(String, i32), CommandError> {
    let overrides = parse_sets(sets)?;
    let (problem, _) = problem::load_from(&Source::file(file), file, &overrides)?;
    super::plausibility(file, &problem)?;
    let dir =
        prepare_out(&out_dir.map_or_else(|| default_out_dir(file, "aero"), Path::to_path_buf))?;
    let (model, _, _) = Model::new(&problem)
        .map_err(|e| CommandError::Input(format!("{}: {e}", file.display())))?;
    let estimates: Vec<(usize, &Estimate)> = model
        .vehicle
        .estimates
        .iter()
        .enumerate()
        .filter_map(|(i, e)| e.as_deref().map(|e| (i, e)))
        .collect();
    if estimates.is_empty() {
        return Err(CommandError::Input(format!(
            "{}: vehicle.stages: no stage states a `geometry`; allowed: a stage with a \
             `geometry` to estimate its aerodynamics from",
            file.display()
        )));
    }
    let mut outputs = OutputSet::new();
    let mut text = format!("aero: {}", problem.name);
    let (rows, components, summaries) = tables(&model, &problem, &estimates);
    for s in &summaries {
        text.push_str(&format!(
            "\n  {}: C_N_alpha {:.3} /rad at {:.3} m from the tip (Mach 0); C_A {:.3} at Mach 0.5{}",
            s.configuration,
            s.cn_alpha_per_rad_mach_0,
            s.cp_from_nose_m_mach_0,
            s.ca_power_off_mach_0_5,
            s.static_margin_calibres_full_mach_0
                .map_or(String::new(), |m| format!("; static margin {m:.2} calibres full")),
        ));
    }
    outputs.add("aero.csv", csv_bytes(&rows).map_err(|e| encode_error(&e))?);
    outputs.add(
        "components.csv",
        csv_bytes(&components).map_err(|e| encode_error(&e))?,
    );
    outputs.add(
        "aero.json",
        json_bytes(&summaries).map_err(|e| encode_error(&e))?,
    );
    for ((i, e), s) in estimates.iter().zip(&summaries) {
        let mut cgs = Vec::new();
        if let Some(x) = s.cg_from_nose_m_full {
            cgs.push(("full".to_string(), x));
        }
        if let Some(x) = s.cg_from_nose_m_burnt {
            cgs.push(("burnt".to_string(), x));
        }
        let d = Drawing {
            title: drawing_title(&problem, s),
            configuration: e.configuration.clone(),
            cp_from_nose_m: s.cp_from_nose_m_mach_0,
            cg_from_nose_m: cgs,
        };
        let name = &problem.vehicle.stages[*i].name;
        let svg = drawing::render_svg(&d).map_err(|e| encode_error(&e))?;
        outputs.add(format!("{name}_drawing.svg"), svg.into_bytes());
        outputs.add(
            format!("{name}_drawing.png"),
            drawing::render_png(&d).map_err(|e| encode_error(&e))?,
        );
    }
    if problem.dynamics == problem::Dynamics::SixDof {
        text.push_str(&margin_over_flight(&problem, &mut outputs)?);
    }
    commit(outputs, &dir)?;
    text.push_str(&format!("\n  outputs in {}", dir.display()));
    Ok((text, 0))
}

fn drawing_title(p: &Problem, s: &ConfigurationSummary) -> String {
    let margin = s
        .static_margin_calibres_full_mach_0
        .map_or(String::new(), |m| {
            format!(", static margin {m:.2} cal (full, Mach 0)")
        });
    format!(
        "{}: {} ({:.3} m, {:.0} mm){margin}",
        p.name,
        s.configuration,
        s.length_m,
        1e3 * s.reference_diameter_m
    )
}

/// The centres of mass of stage `i`'s configuration, full and burnt, as the 6-DOF flight has
/// them (with the fins' estimated mass), else as stated.
fn cg_of(model: &Model, p: &Problem, i: usize) -> Option<(f64, f64)> {
    match &model.six {
        Some(six) => six.bodies.get(i).map(|b| b.cg_from_nose_m),
        None => p.vehicle.stages[i].six_dof.as_ref().map(|s| {
            let (a, b) = s.mass_properties.cg_from_nose_m.ends();
            let offset = crate::vehicle::nose_base_offset_m(&p.vehicle);
            (a + offset, b + offset)
        }),
    }
}

type Tables = (Vec<AeroRow>, Vec<ComponentRow>, Vec<ConfigurationSummary>);

fn tables(model: &Model, p: &Problem, estimates: &[(usize, &Estimate)]) -> Tables {
    let (mut rows, mut components, mut summaries) = (Vec::new(), Vec::new(), Vec::new());
    for (i, e) in estimates {
        let name = p.vehicle.stages[*i].name.clone();
        let cg = cg_of(model, p, *i);
        let about = cg.map(|(a, b)| 0.5 * (a + b));
        let cm_q = about.map(|x| e.pitch_damping(x));
        for (k, r) in e.rows.iter().enumerate() {
            rows.push(AeroRow {
                configuration: name.clone(),
                mach: r.mach,
                ca_power_off: r.drag.power_off(),
                ca_power_on: r.drag.power_on(),
                cn_alpha_per_rad: r.cn_alpha_per_rad,
                cp_from_nose_m: r.cp_from_nose_m,
                cm_q: cm_q.as_ref().map(|c| c[k]),
                cl_p: r.cl_p,
                cl_0: r.cl_0,
                cm_q_about_cg_from_nose_m: about,
                friction: r.drag.friction,
                forebody: r.drag.forebody,
                boat_tail: r.drag.boat_tail,
                fins: r.drag.fins,
                base_power_off: r.drag.base_power_off,
                base_power_on: r.drag.base_power_on,
                reference_area_m2: e.reference_area_m2,
                reference_length_m: e.reference_length_m,
            });
        }
        let r0 = &e.rows[0];
        for s in &r0.surfaces {
            components.push(ComponentRow {
                configuration: name.clone(),
                surface: s.name.clone(),
                cn_alpha_per_rad: s.cn_alpha_per_rad,
                cp_from_nose_m: s.cp_from_nose_m,
            });
        }
        let d = e.reference_length_m;
        let half = e
            .rows
            .iter()
            .find(|r| r.mach >= 0.5)
            .map_or(0.0, |r| r.drag.power_off());
        summaries.push(ConfigurationSummary {
            configuration: name,
            length_m: e.configuration.length_m,
            reference_diameter_m: d,
            reference_area_m2: e.reference_area_m2,
            cn_alpha_per_rad_mach_0: r0.cn_alpha_per_rad,
            cp_from_nose_m_mach_0: r0.cp_from_nose_m,
            cg_from_nose_m_full: cg.map(|c| c.0),
            cg_from_nose_m_burnt: cg.map(|c| c.1),
            static_margin_calibres_full_mach_0: cg.map(|c| (r0.cp_from_nose_m - c.0) / d),
            static_margin_calibres_burnt_mach_0: cg.map(|c| (r0.cp_from_nose_m - c.1) / d),
            body_lift_k_a_plan_over_a_ref: e.body_lift.0,
            body_lift_centre_from_nose_m: e.body_lift.1,
            component_mass_kg_estimated: e.component_mass().map(|m| m.mass_kg),
            component_mass_centre_from_nose_m: e.component_mass().map(|m| m.x_m),
            ca_power_off_mach_0_5: half,
        });
    }
    (rows, components, summaries)
}

/// Fly the problem and write the static margin up to apogee; the console's line about it.
fn margin_over_flight(p: &Problem, outputs: &mut OutputSet) -> Result<String, CommandError> {
    let f = flight::fly_with(p, &FlyOptions::default())
        .map_err(|e| CommandError::Input(e.to_string()))?;
    let end = f.event("apogee").map_or(f.final_time_s, |e| e.time_s);
    let tr = &f.tracker;
    let rows: Vec<MarginRow> = tr
        .samples
        .iter()
        .zip(&tr.attitude)
        .filter(|(s, a)| s.time_s <= end && a.static_margin_calibres.is_finite())
        .map(|(s, a)| MarginRow {
            time_s: s.time_s,
            mach: s.mach,
            altitude_m: s.altitude_m,
            cg_from_nose_m: a.cg_from_nose_m,
            static_margin_calibres: a.static_margin_calibres,
            total_incidence_deg: a.total_incidence_deg,
        })
        .collect();
    if rows.is_empty() {
        return Ok("\n  static margin: no rows before apogee".into());
    }
    let least = rows
        .iter()
        .min_by(|a, b| {
            a.static_margin_calibres
                .total_cmp(&b.static_margin_calibres)
        })
        .map_or(f64::NAN, |r| r.static_margin_calibres);
    let line = |label: &str, colour, pts: Vec<(f64, f64)>| Series {
        label: label.into(),
        points: pts,
        scatter: false,
        colour,
    };
    let panel = |title: &str, x: &str, pts| Panel {
        title: title.into(),
        x_label: x.into(),
        y_label: "static margin [calibres]".into(),
        series: vec![line("static margin", 0, pts)],
        markers: Vec::new(),
        log_x: false,
        aspect: None,
    };
    let fig = Figure {
        title: format!("{}: static margin to apogee", p.name),
        panels: vec![
            panel(
                "Against time",
                "time [s]",
                rows.iter()
                    .map(|r| (r.time_s, r.static_margin_calibres))
                    .collect(),
            ),
            panel(
                "Against Mach",
                "Mach",
                rows.iter()
                    .map(|r| (r.mach, r.static_margin_calibres))
                    .collect(),
            ),
        ],
        columns: 2,
        size: (1400, 500),
    };
    outputs.add(
        "static_margin.csv",
        csv_bytes(&rows).map_err(|e| encode_error(&e))?,
    );
    super::add_figure(outputs, "static_margin", &fig)?;
    Ok(format!(
        "\n  static margin over the flight to apogee: least {least:.2} calibres ({:?})",
        f.status
    ))
}
