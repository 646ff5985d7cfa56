//! Horizontal wind against altitude: what the air moves at, for the air-relative velocity that
//! drag, Mach number and weathercocking act on.
//!
//! # Conventions
//! - Directions are meteorological: `from_deg` is where the wind blows **from**, clockwise from
//!   north (a 270 deg wind blows toward the east).
//! - A profile is interpolated in its east and north components (not in speed and direction,
//!   which would turn the wrong way round 0/360 and through calm layers), by the shape-preserving
//!   cubic (PCHIP, C1) of the Cd tables, so integration steps see no corners; below its first
//!   and above its last altitude the end values hold.
//! - Above [`FADE_START_M`] the wind fades smoothly (C1) to nothing at [`CEILING_M`]: no profile is
//!   measured there, and above it the air-relative direction would steer a vehicle that flies
//!   along its velocity without any air to turn it.
//! - Altitudes are the flight's: along the geocentric radius above the model's surface, m.

pub mod change;

use crate::aero::{CdCurve, CdTable, Interpolation};

/// Altitude where the wind starts to fade, m.
pub const FADE_START_M: f64 = 80_000.0;
/// Altitude above which there is no wind, m.
pub const CEILING_M: f64 = 100_000.0;

/// A wind profile ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct WindProfile {
    /// East component (the direction the air moves toward), m/s.
    east: CdCurve,
    /// North component, m/s.
    north: CdCurve,
    /// Multiplies every speed (of the nominal profile, not its change).
    scale: f64,
    /// A change added to the profile (east, north: [`change`]), not scaled.
    change: Option<Box<(CdCurve, CdCurve)>>,
}

/// The (east, north) velocity of air blowing from `from_deg` at `speed_m_s`, m/s.
pub fn components(speed_m_s: f64, from_deg: f64) -> (f64, f64) {
    let (s, c) = from_deg.to_radians().sin_cos();
    (-speed_m_s * s, -speed_m_s * c)
}

impl WindProfile {
    /// A wind of one speed and direction at every altitude (up to the fade).
    pub fn constant(speed_m_s: f64, from_deg: f64, scale: f64) -> Self {
        Self::table(&[0.0], &[speed_m_s], &[from_deg], scale)
    }

    /// A profile from its points (altitudes strictly increasing; checked by validation).
    pub fn table(altitude_m: &[f64], speed_m_s: &[f64], from_deg: &[f64], scale: f64) -> Self {
        let (east, north): (Vec<f64>, Vec<f64>) = speed_m_s
            .iter()
            .zip(from_deg)
            .map(|(&v, &d)| components(v, d))
            .unzip();
        WindProfile {
            east: curve(altitude_m, east),
            north: curve(altitude_m, north),
            scale,
            change: None,
        }
    }

    /// The same profile with a change (its east and north components at `altitude_m`, m/s,
    /// interpolated as the profile is) added at every altitude.
    pub fn with_change(self, altitude_m: &[f64], east: Vec<f64>, north: Vec<f64>) -> Self {
        WindProfile {
            change: Some(Box::new((
                curve(altitude_m, east),
                curve(altitude_m, north),
            ))),
            ..self
        }
    }

    /// The same profile with its speeds multiplied by `scale` (instead of its own factor).
    pub fn with_scale(&self, scale: f64) -> Self {
        WindProfile {
            scale,
            ..self.clone()
        }
    }

    /// The air's (east, north) velocity at `altitude_m`, m/s.
    #[inline]
    pub fn at(&self, altitude_m: f64) -> (f64, f64) {
        if altitude_m >= CEILING_M || (self.scale == 0.0 && self.change.is_none()) {
            return (0.0, 0.0);
        }
        let f = fade(altitude_m);
        let k = self.scale * f;
        let (mut e, mut n) = (k * self.east.at(altitude_m), k * self.north.at(altitude_m));
        if let Some(c) = &self.change {
            e += f * c.0.at(altitude_m);
            n += f * c.1.at(altitude_m);
        }
        (e, n)
    }
}

/// The shape-preserving cubic through a component's points.
fn curve(altitude_m: &[f64], values: Vec<f64>) -> CdCurve {
    CdCurve::new(&CdTable {
        mach: altitude_m.to_vec(),
        cd: values,
        interpolation: Interpolation::Pchip,
    })
}

/// 1 below [`FADE_START_M`], 0 above [`CEILING_M`], a smoothstep (C1) between.
#[inline]
fn fade(altitude_m: f64) -> f64 {
    if altitude_m <= FADE_START_M {
        return 1.0;
    }
    let s = ((altitude_m - FADE_START_M) / (CEILING_M - FADE_START_M)).clamp(0.0, 1.0);
    1.0 - s * s * (3.0 - 2.0 * s)
}

/// Why a wind file cannot be read: the line (1-based) where known.
#[derive(Debug, Clone, PartialEq)]
pub struct WindFileError {
    /// Line number.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

/// Read a profile CSV: a header naming `altitude_m`, `speed_m_s` and `from_deg` (in any order;
/// other columns ignored) or none (the three columns in that order), then one row per altitude,
/// strictly increasing; `#` starts a comment; commas, semicolons, tabs or spaces separate.
/// The columns (altitude, speed, direction).
pub fn read_csv(text: &str) -> Result<[Vec<f64>; 3], WindFileError> {
    let err = |line: usize, message: String| WindFileError {
        line: Some(line),
        message,
    };
    let mut columns: Option<[usize; 3]> = None;
    let mut out: [Vec<f64>; 3] = Default::default();
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields = crate::text::fields(line);
        let Some(cols) = columns else {
            let find = |name: &str| fields.iter().position(|f| f.eq_ignore_ascii_case(name));
            match (find("altitude_m"), find("speed_m_s"), find("from_deg")) {
                (Some(a), Some(s), Some(d)) => columns = Some([a, s, d]),
                // No header: altitude_m, speed_m_s, from_deg in that order; this row is data.
                _ if crate::text::numbers(&fields).is_some_and(|v| v.len() >= 3) => {
                    columns = Some([0, 1, 2]);
                    let v = crate::text::numbers(&fields).unwrap_or_default();
                    for k in 0..3 {
                        out[k].push(v[k]);
                    }
                    if v[1] < 0.0 {
                        return Err(err(line_no, format!("negative speed {}", v[1])));
                    }
                }
                _ => {
                    return Err(err(
                        line_no,
                        format!(
                        "the header \"{line}\" does not name altitude_m, speed_m_s and from_deg"
                    ),
                    ))
                }
            }
            continue;
        };
        for (k, &c) in cols.iter().enumerate() {
            let value = fields
                .get(c)
                .and_then(|f| f.parse::<f64>().ok())
                .filter(|v| v.is_finite());
            match value {
                Some(v) => out[k].push(v),
                None => {
                    return Err(err(
                        line_no,
                        format!("\"{line}\": column {} is not a number", c + 1),
                    ))
                }
            }
        }
        let n = out[0].len();
        if n > 1 && out[0][n - 1] <= out[0][n - 2] {
            return Err(err(
                line_no,
                format!(
                    "altitude {} m after {} m: altitudes must increase strictly",
                    out[0][n - 1],
                    out[0][n - 2]
                ),
            ));
        }
        if out[1][n - 1] < 0.0 {
            return Err(err(line_no, format!("negative speed {}", out[1][n - 1])));
        }
    }
    if out[0].is_empty() {
        return Err(WindFileError {
            line: None,
            message: "has no rows: allowed a header `altitude_m,speed_m_s,from_deg` and one row per altitude".into(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_west_wind_blows_east_and_a_north_wind_south() {
        let (e, n) = components(10.0, 270.0);
        assert!((e - 10.0).abs() < 1e-12 && n.abs() < 1e-12);
        let (e, n) = components(10.0, 0.0);
        assert!(e.abs() < 1e-12 && (n + 10.0).abs() < 1e-12);
    }

    #[test]
    fn a_profile_passes_through_its_points_and_fades_above_80_km() {
        let w = WindProfile::table(&[0.0, 1000.0, 5000.0], &[5.0, 10.0, 20.0], &[90.0; 3], 2.0);
        for (h, v) in [(0.0, 5.0), (1000.0, 10.0), (5000.0, 20.0), (50_000.0, 20.0)] {
            let (e, n) = w.at(h);
            assert!((e + 2.0 * v).abs() < 1e-12 && n.abs() < 1e-12, "{h}: {e}");
        }
        assert!((w.at(90_000.0).0 + 20.0).abs() < 1e-12);
        assert_eq!(w.at(100_000.0), (0.0, 0.0));
        assert_eq!(w.at(150_000.0), (0.0, 0.0));
    }

    /// `with_scale` replaces the profile's own factor (a cargo-mutants survivor).
    #[test]
    fn a_profile_rescaled_blows_in_proportion() {
        let w = WindProfile::table(&[0.0, 1000.0, 5000.0], &[5.0, 10.0, 20.0], &[90.0; 3], 2.0);
        let (one, three) = (w.with_scale(1.0), w.with_scale(3.0));
        for h in [0.0, 700.0, 5000.0] {
            let (e1, n1) = one.at(h);
            let (e3, n3) = three.at(h);
            assert!(
                (e3 - 3.0 * e1).abs() < 1e-12 && (n3 - 3.0 * n1).abs() < 1e-12,
                "{h}"
            );
            assert!((w.at(h).0 - 2.0 * e1).abs() < 1e-12, "{h}");
        }
    }

    #[test]
    fn a_csv_profile_reads_its_columns_in_any_order_and_names_bad_lines() {
        let t = "# sounding\nfrom_deg,altitude_m,speed_m_s\n270,0,3\n280,500,6\n";
        let [a, s, d] = read_csv(t).expect("reads");
        assert_eq!(
            (a, s, d),
            (vec![0.0, 500.0], vec![3.0, 6.0], vec![270.0, 280.0])
        );
        let e = read_csv("altitude_m,speed_m_s,from_deg\n0,3,270\n0,4,270\n").expect_err("e");
        assert_eq!(e.line, Some(3));
        let e = read_csv("altitude_m,speed,from_deg\n").expect_err("header");
        assert_eq!(e.line, Some(1));
        let e = read_csv("altitude_m,speed_m_s,from_deg\n0,x,270\n").expect_err("number");
        assert_eq!(e.line, Some(2));
    }
}
