//! Wind weighting of an unguided rocket (the Lewis method, range practice): the launcher
//! elevation and azimuth that bring the vehicle, flying through a measured wind, to the impact
//! point it has in still air, or, for an orbital problem, to the still-air insertion orbit's
//! perigee altitude and plane. The "miss" is then the 2-vector (perigee altitude error, the
//! orbit normal's tilt from the still-air one along the direction the launcher azimuth tilts it,
//! times the perigee radius), both in metres, and every step below applies to it unchanged; the
//! layer weighting takes the perigee's sensitivity. (The plane is measured by its normal, not
//! its inclination: a due-east launch sits at the inclination's minimum, where the azimuth
//! does not change it to first order.)
//!
//! 1. The nominal flight in still air: the target impact point.
//! 2. The unit-wind effect: the impact's displacement for a constant 1 m/s wind toward
//!    downrange and toward the right of the launch azimuth (a 2 x 2 map, local east/north m per
//!    m/s).
//! 3. The layer sensitivity: 1 m/s toward downrange inside one altitude layer only; the
//!    displacement along range per layer, normalised, is the weighting; its running sum against
//!    altitude the weighting curve.
//! 4. The ballistic wind: the layers' mean measured winds weighted (a vector); the expected
//!    displacement is the unit-wind effect applied to it.
//! 5. The launcher-tilt effect: the displacement per degree of elevation and of azimuth (still
//!    air).
//! 6. The linear correction cancels the expected displacement through the tilt effect.
//! 7. Refinement: Newton steps on full flights through the measured profile (the Jacobian by
//!    differences of flights through it) until the miss is below the tolerance.

use crate::flight::{self, Flight, FlyOptions};
use crate::montecarlo::statistics::east_north;
use crate::problem::{Problem, Wind};
use serde::Serialize;

/// Default layer boundaries, m above the launcher: fine near the ground, where a
/// fin-stabilised rocket is slow and turns into the wind, coarser above.
pub const LAYERS_M: &[f64] = &[
    0.0, 100.0, 200.0, 300.0, 500.0, 750.0, 1000.0, 1500.0, 2000.0, 3000.0, 4000.0, 5000.0, 6000.0,
    8000.0, 10000.0, 12000.0, 15000.0, 20000.0, 25000.0, 30000.0,
];

/// The launcher's limits and the refinement's tolerance.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// Elevation, deg.
    pub elevation_deg: (f64, f64),
    /// Azimuth, deg.
    pub azimuth_deg: (f64, f64),
    /// Miss below which the refinement stops, m.
    pub tolerance_m: f64,
}

/// One layer of the weighting.
#[derive(Debug, Clone, Serialize)]
pub struct Layer {
    /// Bottom, m.
    pub bottom_m: f64,
    /// Top, m.
    pub top_m: f64,
    /// Range displacement (impact) or perigee change (orbit) for 1 m/s toward downrange in the
    /// layer alone, m.
    pub range_effect_m: f64,
    /// Its share of the sum.
    pub weight: f64,
    /// The running sum from the ground.
    pub cumulative_weight: f64,
    /// Mean measured wind in the layer toward east, m/s.
    pub wind_east_m_s: f64,
    /// Toward north, m/s.
    pub wind_north_m_s: f64,
}

/// What the weighting brings the vehicle back to.
#[derive(Debug, Clone, Copy)]
enum Target {
    /// The still-air impact point: geodetic latitude and longitude, deg.
    Impact(f64, f64),
    /// The still-air insertion orbit.
    Orbit {
        /// Perigee altitude above the equatorial radius, m.
        perigee_m: f64,
        /// Inclination of date, deg (reported).
        inclination_deg: f64,
        /// Apogee altitude, m (reported, not controlled).
        apogee_m: f64,
        /// Its plane's unit normal (inertial).
        normal: [f64; 3],
        /// The direction the launcher azimuth tilts that normal (unit, inertial).
        tilt: [f64; 3],
        /// Perigee radius, m (the plane error's lever arm).
        radius_m: f64,
    },
}

/// The whole result.
#[derive(Debug, Clone, Serialize)]
pub struct Weighting {
    /// `impact`: to the still-air impact point; `orbit`: to the still-air insertion orbit's
    /// perigee altitude and plane.
    pub target: &'static str,
    /// The miss's two components: (east, north) m of the impact point, or (perigee altitude
    /// error, the orbit plane's tilt along the azimuth's direction times the perigee radius) m.
    pub miss_components: &'static str,
    /// The elevation and azimuth as given, deg.
    pub nominal_elevation_deg: f64,
    /// Azimuth as given.
    pub nominal_azimuth_deg: f64,
    /// Still-air impact point: geodetic latitude, deg (impact only).
    pub target_geodetic_latitude_deg: Option<f64>,
    /// Still-air impact point: longitude, deg (impact only).
    pub target_longitude_deg: Option<f64>,
    /// Still-air insertion perigee altitude, m (orbit only).
    pub target_perigee_altitude_m: Option<f64>,
    /// Still-air insertion inclination of date, deg (orbit only).
    pub target_inclination_deg: Option<f64>,
    /// Still-air insertion apogee altitude, m (orbit only; not controlled).
    pub target_apogee_altitude_m: Option<f64>,
    /// Insertion apogee altitude of the corrected flight through the wind, m (orbit only).
    pub corrected_apogee_altitude_m: Option<f64>,
    /// Miss (east, north), m, per m/s of constant wind toward downrange.
    pub unit_wind_downrange_m: [f64; 2],
    /// Per m/s toward the right of the azimuth.
    pub unit_wind_crossrange_m: [f64; 2],
    /// Impact displacement (east, north) per degree of elevation, m.
    pub tilt_per_elevation_deg_m: [f64; 2],
    /// Per degree of azimuth.
    pub tilt_per_azimuth_deg_m: [f64; 2],
    /// The layers.
    pub layers: Vec<Layer>,
    /// Ballistic wind toward (east, north), m/s.
    pub ballistic_wind_m_s: [f64; 2],
    /// Its speed, m/s.
    pub ballistic_wind_speed_m_s: f64,
    /// The direction it blows from, deg.
    pub ballistic_wind_from_deg: f64,
    /// The displacement the ballistic wind predicts, (east, north) m.
    pub predicted_displacement_m: [f64; 2],
    /// Miss through the measured wind at the nominal settings, m.
    pub uncorrected_miss_m: f64,
    /// The linear correction's settings, deg.
    pub linear_elevation_deg: f64,
    /// Azimuth.
    pub linear_azimuth_deg: f64,
    /// Miss at the linear settings, m.
    pub linear_miss_m: f64,
    /// The refined settings, deg.
    pub elevation_deg: f64,
    /// Azimuth.
    pub azimuth_deg: f64,
    /// Miss at the refined settings, m.
    pub residual_miss_m: f64,
    /// Newton steps taken.
    pub refinement_steps: usize,
    /// Within the launcher's limits and the tolerance.
    pub go: bool,
    /// Why not, when not.
    pub reason: Option<String>,
}

/// The direction a wind toward azimuth `toward_deg` blows from.
fn from_of(toward_deg: f64) -> f64 {
    (toward_deg + 180.0).rem_euclid(360.0)
}

struct Setup<'a> {
    problem: &'a Problem,
    launch_altitude_m: f64,
    target: Target,
}

impl Setup<'_> {
    /// The problem flown at (`e`, `a`) through `wind`.
    fn flight(&self, e: f64, a: f64, wind: Option<Wind>) -> Result<Flight, String> {
        let mut p = self.problem.clone();
        if let Some(l) = p.launch.as_mut() {
            l.elevation_deg = e;
            l.azimuth_deg = a;
        }
        p.environment.wind = wind;
        fly(&p)
    }

    /// The miss of the problem flown at (`e`, `a`) through `wind` from the target, m.
    fn miss(&self, e: f64, a: f64, wind: Option<Wind>) -> Result<[f64; 2], String> {
        let f = self.flight(e, a, wind)?;
        match self.target {
            Target::Impact(lat0, lon0) => {
                let (lat, lon) = impact(&f)?;
                let d = east_north(&[(lat, lon)], lat0, lon0)[0];
                Ok([d.0, d.1])
            }
            Target::Orbit {
                perigee_m,
                normal,
                tilt,
                radius_m,
                ..
            } => {
                let i = insertion(&f)?;
                let out_of_plane: f64 = (0..3).map(|k| (i.normal[k] - normal[k]) * tilt[k]).sum();
                Ok([i.perigee_m - perigee_m, out_of_plane * radius_m])
            }
        }
    }

    /// A miss's component along downrange (impact) or its perigee part (orbit), m.
    fn along(&self, d: [f64; 2], azimuth_deg: f64) -> f64 {
        match self.target {
            Target::Impact(..) => {
                let (sa, ca) = azimuth_deg.to_radians().sin_cos();
                d[0] * sa + d[1] * ca
            }
            Target::Orbit { .. } => d[0],
        }
    }
}

/// A flight's insertion orbit: what the orbital weighting reads of it.
#[derive(Debug, Clone, Copy)]
struct Inserted {
    /// Perigee altitude above the equatorial radius, m.
    perigee_m: f64,
    /// Inclination of date, deg.
    inclination_deg: f64,
    /// Apogee altitude, m.
    apogee_m: f64,
    /// The plane's unit normal (inertial axes of the dynamics).
    normal: [f64; 3],
}

fn insertion(f: &Flight) -> Result<Inserted, String> {
    let e = f.event("insertion").ok_or_else(|| {
        format!(
            "the flight does not reach insertion ({})",
            f.status.as_str()
        )
    })?;
    let el = f.model.elements_of_date(e.time_s, &e.state);
    let r = f.model.env.gravity.radius_m;
    let c = f.model.inertial(e.time_s, &e.state);
    let h = c.position_m.cross(&c.velocity_m_s).normalize();
    Ok(Inserted {
        perigee_m: el.perigee_radius_m() - r,
        inclination_deg: el.inclination_rad.to_degrees(),
        apogee_m: el.apogee_radius_m() - r,
        normal: [h.x, h.y, h.z],
    })
}

fn fly(p: &Problem) -> Result<Flight, String> {
    let options = FlyOptions {
        record: false,
        drops: false,
        coast: false,
        ..Default::default()
    };
    flight::fly_with(p, &options).map_err(|e| e.to_string())
}

fn impact(f: &Flight) -> Result<(f64, f64), String> {
    let e = f
        .event("impact")
        .ok_or_else(|| format!("the flight does not come down ({})", f.status.as_str()))?;
    let (_, lat, lon) = flight::record::position_deg(&e.state);
    Ok((lat, lon))
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}
fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}
/// Solve [c0 c1] x = r for the 2 x 2 matrix of columns c0, c1.
fn solve(c0: [f64; 2], c1: [f64; 2], r: [f64; 2]) -> Option<[f64; 2]> {
    let det = c0[0] * c1[1] - c1[0] * c0[1];
    (det.abs() > 1e-12).then(|| {
        [
            (r[0] * c1[1] - c1[0] * r[1]) / det,
            (c0[0] * r[1] - r[0] * c0[1]) / det,
        ]
    })
}

/// Weight the wind `measured` (altitudes above mean sea level, as the profile gives them) for
/// `problem` (an unguided rocket launched from a rail; its own wind is ignored).
pub fn weight(problem: &Problem, measured: &Wind, limits: Limits) -> Result<Weighting, String> {
    let launch = problem
        .launch
        .as_ref()
        .ok_or("wind weighting needs a launch from a launcher (`launch`)")?;
    let (e0, a0) = (launch.elevation_deg, launch.azimuth_deg);
    let mut still = problem.clone();
    still.environment.wind = None;
    let f0 = fly(&still)?;
    let target = target_of(&still, &f0)?;
    let s = Setup {
        problem: &still,
        launch_altitude_m: launch.altitude_m,
        target,
    };
    // 2. The unit-wind effect.
    let unit = |toward: f64| Some(Wind::constant(1.0, from_of(toward)));
    let d_range = s.miss(e0, a0, unit(a0))?;
    let d_cross = s.miss(e0, a0, unit(a0 + 90.0))?;
    // 3. The layer sensitivity, toward downrange.
    let layers = layer_effects(&s, e0, a0, measured)?;
    // 4. The ballistic wind, in (downrange, crossrange) and in (east, north).
    let (sa, ca) = a0.to_radians().sin_cos();
    let bw = layers.iter().fold([0.0, 0.0], |acc, l| {
        [
            acc[0] + l.weight * l.wind_east_m_s,
            acc[1] + l.weight * l.wind_north_m_s,
        ]
    });
    let (w_range, w_cross) = (bw[0] * sa + bw[1] * ca, bw[0] * ca - bw[1] * sa);
    let predicted = [
        d_range[0] * w_range + d_cross[0] * w_cross,
        d_range[1] * w_range + d_cross[1] * w_cross,
    ];
    // 5. The launcher-tilt effect (still air), by central differences of 1 deg.
    let t_e = sub(s.miss(e0 + 0.5, a0, None)?, s.miss(e0 - 0.5, a0, None)?);
    let t_a = sub(s.miss(e0, a0 + 0.5, None)?, s.miss(e0, a0 - 0.5, None)?);
    // 6. The linear correction.
    let delta = solve(t_e, t_a, [-predicted[0], -predicted[1]])
        .ok_or("the launcher tilt does not move the impact point (singular tilt effect)")?;
    let (el, al) = (e0 + delta[0], a0 + delta[1]);
    let wind = Some(measured.clone());
    let uncorrected = s.miss(e0, a0, wind.clone())?;
    let linear = s.miss(el, al, wind.clone())?;
    // 7. Refinement through the measured wind.
    let (e, a, miss, steps) = refine(&s, (el, al), linear, &wind, limits)?;
    let (kind, components, impact_point, orbit) = describe(target);
    let corrected_apogee = match orbit {
        Some(_) => Some(insertion(&s.flight(e, a, wind.clone())?)?.apogee_m),
        None => None,
    };
    let mut out = Weighting {
        target: kind,
        miss_components: components,
        nominal_elevation_deg: e0,
        nominal_azimuth_deg: a0,
        target_geodetic_latitude_deg: impact_point.map(|p| p.0),
        target_longitude_deg: impact_point.map(|p| p.1),
        target_perigee_altitude_m: orbit.map(|o| o.0),
        target_inclination_deg: orbit.map(|o| o.1),
        target_apogee_altitude_m: orbit.map(|o| o.2),
        corrected_apogee_altitude_m: corrected_apogee,
        unit_wind_downrange_m: d_range,
        unit_wind_crossrange_m: d_cross,
        tilt_per_elevation_deg_m: t_e,
        tilt_per_azimuth_deg_m: t_a,
        layers,
        ballistic_wind_m_s: bw,
        ballistic_wind_speed_m_s: norm(bw),
        ballistic_wind_from_deg: from_of(bw[0].atan2(bw[1]).to_degrees()),
        predicted_displacement_m: predicted,
        uncorrected_miss_m: norm(uncorrected),
        linear_elevation_deg: el,
        linear_azimuth_deg: al,
        linear_miss_m: norm(linear),
        elevation_deg: e,
        azimuth_deg: a,
        residual_miss_m: norm(miss),
        refinement_steps: steps,
        go: true,
        reason: None,
    };
    judge(&mut out, limits);
    Ok(out)
}

/// The still-air flight's impact point, or its insertion orbit when it reaches one (its plane's
/// tilt direction from still-air flights 0.5 deg either side of the azimuth).
fn target_of(still: &Problem, f0: &Flight) -> Result<Target, String> {
    if f0.event("insertion").is_none() {
        let (lat, lon) = impact(f0)?;
        return Ok(Target::Impact(lat, lon));
    }
    let still_air = insertion(f0)?;
    let turned = |da: f64| {
        let mut p = still.clone();
        if let Some(l) = p.launch.as_mut() {
            l.azimuth_deg += da;
        }
        Ok::<_, String>(insertion(&fly(&p)?)?.normal)
    };
    let (plus, minus) = (turned(0.5)?, turned(-0.5)?);
    let d: Vec<f64> = (0..3).map(|k| plus[k] - minus[k]).collect();
    let size = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if size == 0.0 {
        return Err("the launcher azimuth does not turn the orbit plane".into());
    }
    Ok(Target::Orbit {
        perigee_m: still_air.perigee_m,
        inclination_deg: still_air.inclination_deg,
        apogee_m: still_air.apogee_m,
        normal: still_air.normal,
        tilt: [d[0] / size, d[1] / size, d[2] / size],
        radius_m: f0.model.env.gravity.radius_m + still_air.perigee_m,
    })
}

/// What the target is, in the result's words: its kind, the miss's components, the impact
/// point, or the orbit's perigee altitude, inclination and apogee altitude.
#[allow(clippy::type_complexity)]
fn describe(
    target: Target,
) -> (
    &'static str,
    &'static str,
    Option<(f64, f64)>,
    Option<(f64, f64, f64)>,
) {
    match target {
        Target::Impact(lat, lon) => ("impact", "east, north (m)", Some((lat, lon)), None),
        Target::Orbit {
            perigee_m,
            inclination_deg,
            apogee_m,
            ..
        } => (
            "orbit",
            "perigee altitude error (m), the orbit plane's tilt toward the azimuth's direction times the perigee radius (m)",
            None,
            Some((perigee_m, inclination_deg, apogee_m)),
        ),
    }
}

/// Go or no-go: within the launcher's limits and the tolerance.
fn judge(w: &mut Weighting, limits: Limits) {
    let (lo_e, hi_e) = limits.elevation_deg;
    let (lo_a, hi_a) = limits.azimuth_deg;
    let reason = if !(lo_e..=hi_e).contains(&w.elevation_deg) {
        Some(format!(
            "no-go: the corrected elevation {:.3} deg is outside the launcher's {lo_e} to {hi_e} deg",
            w.elevation_deg
        ))
    } else if !(lo_a..=hi_a).contains(&w.azimuth_deg) {
        Some(format!(
            "no-go: the corrected azimuth {:.3} deg is outside the launcher's {lo_a} to {hi_a} deg",
            w.azimuth_deg
        ))
    } else if w.residual_miss_m > limits.tolerance_m {
        Some(format!(
            "no-go: the residual miss {:.0} m is above the tolerance {:.0} m",
            w.residual_miss_m, limits.tolerance_m
        ))
    } else {
        None
    };
    w.go = reason.is_none();
    w.reason = reason;
}

/// The range effect of 1 m/s toward downrange in each layer, the weights, and the measured
/// wind's mean in each layer.
fn layer_effects(s: &Setup, e0: f64, a0: f64, measured: &Wind) -> Result<Vec<Layer>, String> {
    let profile = measured
        .profile()
        .ok_or("the measured wind is calm or incomplete")?;
    let h0 = s.launch_altitude_m;
    let mut out = Vec::new();
    for w in LAYERS_M.windows(2) {
        let (lo, hi) = (h0 + w[0], h0 + w[1]);
        // 1 m/s inside the layer, ramped over 1 % of its depth at each edge (the profile is C1).
        let ramp = 0.01 * (hi - lo);
        let alt = vec![lo - ramp, lo + ramp, hi - ramp, hi + ramp];
        let wind = Wind::table(alt, vec![0.0, 1.0, 1.0, 0.0], vec![from_of(a0); 4]);
        let d = s.miss(e0, a0, Some(wind))?;
        let range = s.along(d, a0);
        let n = 20;
        let (mut me, mut mn) = (0.0, 0.0);
        for k in 0..n {
            let (e, nn) = profile.at(lo + (hi - lo) * (k as f64 + 0.5) / n as f64);
            me += e / n as f64;
            mn += nn / n as f64;
        }
        out.push(Layer {
            bottom_m: w[0],
            top_m: w[1],
            range_effect_m: range,
            weight: 0.0,
            cumulative_weight: 0.0,
            wind_east_m_s: me,
            wind_north_m_s: mn,
        });
    }
    let total: f64 = out.iter().map(|l| l.range_effect_m).sum();
    if total.abs() < 1e-9 {
        return Err(
            "the wind does not move the impact point (no air, or no weathercocking)".into(),
        );
    }
    let mut cum = 0.0;
    for l in &mut out {
        l.weight = l.range_effect_m / total;
        cum += l.weight;
        l.cumulative_weight = cum;
    }
    Ok(out)
}

/// Newton steps from `start` (whose miss is `miss`) on flights through `wind`, the Jacobian
/// by differences of 0.05 deg through it, until the miss is below the tolerance (at most 8).
fn refine(
    s: &Setup,
    start: (f64, f64),
    mut miss: [f64; 2],
    wind: &Option<Wind>,
    limits: Limits,
) -> Result<(f64, f64, [f64; 2], usize), String> {
    let (mut e, mut a) = start;
    let h = 0.05;
    let mut steps = 0;
    while norm(miss) > limits.tolerance_m && steps < 8 {
        let je = sub(s.miss(e + h, a, wind.clone())?, miss).map(|x| x / h);
        let ja = sub(s.miss(e, a + h, wind.clone())?, miss).map(|x| x / h);
        let d = solve(je, ja, [-miss[0], -miss[1]]).ok_or("singular tilt effect in the wind")?;
        e += d[0];
        a += d[1];
        miss = s.miss(e, a, wind.clone())?;
        steps += 1;
    }
    Ok((e, a, miss, steps))
}
