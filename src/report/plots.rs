//! Figures of a flight (and of a Pareto sweep) as SVG and PNG, drawn with plotters.
//!
//! A [`Figure`] is a grid of [`Panel`]s, each with labelled axes (units in the labels), one or more
//! named series, a legend when there is more than one, and annotated markers (events). The same
//! figure renders to SVG (text, no fonts needed) and PNG (text from the DejaVu Sans font embedded
//! by the `dejavu` crate, so no system fonts are needed either).

use crate::flight::{Flight, Sample};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One named line.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Draw points only (no line), e.g. failed optimisation points.
    pub scatter: bool,
    /// Colour index in the palette.
    pub colour: usize,
}

/// A marked, labelled point (an event).
#[derive(Debug, Clone)]
pub struct Marker {
    /// Position.
    pub at: (f64, f64),
    /// Label.
    pub label: String,
}

/// One chart.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Caption.
    pub title: String,
    /// X axis label, with unit.
    pub x_label: String,
    /// Y axis label, with unit.
    pub y_label: String,
    /// Lines.
    pub series: Vec<Series>,
    /// Annotated points.
    pub markers: Vec<Marker>,
    /// Logarithmic x axis (pressure, density).
    pub log_x: bool,
    /// Drawn to scale: the length of one x unit in y units (1 for east and north in km; the
    /// cosine of the latitude for longitude against latitude). `None`: each axis fits its data.
    pub aspect: Option<f64>,
}

/// A grid of panels.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Caption of the whole figure.
    pub title: String,
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Columns of the grid.
    pub columns: usize,
    /// Size in pixels.
    pub size: (u32, u32),
}

/// Why a figure could not be drawn.
#[derive(Debug, Clone, thiserror::Error)]
#[error("plot: {0}")]
pub struct PlotError(pub String);

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

fn err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError(e.to_string())
}

/// A range around the data with a margin; never empty.
fn range_of(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if log { (1e-3, 1.0) } else { (0.0, 1.0) };
    }
    if log {
        return (lo / 2.0, hi * 2.0);
    }
    if hi - lo < 1e-12 * hi.abs().max(1.0) {
        let pad = hi.abs().max(1.0) * 0.05;
        return (lo - pad, hi + pad);
    }
    let pad = 0.04 * (hi - lo);
    (lo - pad, hi + pad)
}

/// A tick label: plain with at most four significant decimals, scientific for large or tiny values.
fn tick(v: f64) -> String {
    let a = v.abs();
    // A tick at zero that rounding moved off it (-2.8e-17 between -0.1 and 0.1).
    if a < 1e-12 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let text = format!("{v:.4}");
    let text = text.trim_end_matches('0').trim_end_matches('.').to_string();
    if text == "-0" {
        "0".into()
    } else {
        text
    }
}

/// Units of the quantity names' suffixes, longest first: (suffix, unit, the larger unit and its
/// factor, used from 10^4 of the unit).
/// A quantity's suffix, its unit, and the larger unit with its factor.
type Unit = (&'static str, &'static str, Option<(&'static str, f64)>);

const UNITS: [Unit; 16] = [
    ("_m_s2", "m/s^2", None),
    ("_kg_m3", "kg/m^3", None),
    ("_deg_s", "deg/s", None),
    ("_n_s", "N s", Some(("kN s", 1e-3))),
    ("_m_s", "m/s", Some(("km/s", 1e-3))),
    ("_m2", "m^2", None),
    ("_kg", "kg", Some(("t", 1e-3))),
    ("_deg", "deg", None),
    ("_rpm", "rpm", None),
    ("_pa", "Pa", Some(("kPa", 1e-3))),
    ("_calibres", "calibres", None),
    ("_n", "N", Some(("kN", 1e-3))),
    ("_g", "g", None),
    ("_s", "s", None),
    ("_k", "K", None),
    ("_m", "m", Some(("km", 1e-3))),
];

/// An axis label for a quantity named by its dotted path (`vehicle.payload_mass_kg`,
/// `apogee_altitude_m`, `montecarlo.requirements_met`): its words and unit (`payload mass
/// [kg]`; a stage's or engine's number first), in the larger unit where the values (their
/// largest magnitude `magnitude`) reach 10^4 of the smaller (`apogee altitude [km]`). Returns
/// the label and the factor the values are drawn with.
pub fn quantity_axis(path: &str, magnitude: f64) -> (String, f64) {
    let parts: Vec<&str> = path.split('.').collect();
    let last = parts.last().copied().unwrap_or(path);
    let mut context = Vec::new();
    for w in parts.windows(2) {
        if let Ok(i) = w[1].parse::<usize>() {
            match w[0] {
                "stages" => context.push(format!("stage {}", i + 1)),
                "engines" => context.push(format!("engine {}", i + 1)),
                _ => {}
            }
        }
    }
    let (words, unit, factor) = match UNITS.iter().find(|u| last.ends_with(u.0)) {
        Some(&(suffix, unit, larger)) => {
            let words = &last[..last.len() - suffix.len()];
            match larger {
                Some((big, f)) if magnitude.is_finite() && magnitude >= 1e4 => (words, big, f),
                _ => (words, unit, 1.0),
            }
        }
        None => (last, "-", 1.0),
    };
    // The field's own section names what it is of (`launch` elevation, `spin` rate), but not
    // the vehicle or a list's index.
    if let [.., parent, _] = parts.as_slice() {
        if parent.parse::<usize>().is_err() && *parent != "vehicle" {
            context.push(parent.replace('_', " "));
        }
    }
    context.push(words.replace('_', " "));
    (format!("{} [{unit}]", context.join(" ")), factor)
}

/// The largest magnitude of a set of values (0 for none).
pub fn magnitude(values: impl Iterator<Item = f64>) -> f64 {
    values
        .filter(|v| v.is_finite())
        .fold(0.0, |m: f64, v| m.max(v.abs()))
}

/// Ranges widened so that the plot is to scale in a plotting area of `pixels`: one x unit
/// `aspect` y units long.
fn to_scale(
    x: (f64, f64),
    y: (f64, f64),
    aspect: f64,
    pixels: (f64, f64),
) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (pixels.0.max(1.0), pixels.1.max(1.0));
    // Length per pixel along each axis, in y units.
    let per_x = (x.1 - x.0) * aspect / w;
    let per_y = (y.1 - y.0) / h;
    if per_x < per_y {
        let half = 0.5 * per_y * w / aspect;
        let mid = 0.5 * (x.0 + x.1);
        ((mid - half, mid + half), y)
    } else {
        let half = 0.5 * per_x * h;
        let mid = 0.5 * (y.0 + y.1);
        (x, (mid - half, mid + half))
    }
}

/// Pixels of a panel's margins: around the chart, under the x axis, left of the y axis, and the
/// caption's height.
const MARGIN_PX: u32 = 8;
const X_LABEL_AREA_PX: u32 = 36;
const Y_LABEL_AREA_PX: u32 = 64;
const CAPTION_PX: u32 = 30;

/// The legend beside the chart, outside its data: a strip on the right as wide as the longest
/// label needs (at most 40 % of the panel). `None` for a single series.
fn legend_width(area_width: u32, p: &Panel) -> Option<u32> {
    if p.series.len() < 2 {
        return None;
    }
    let longest = p.series.iter().map(|s| s.label.chars().count()).max()?;
    Some(((longest as u32) * 7 + 44).min(area_width * 2 / 5))
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let font = ("sans-serif", 13).into_font().color(&BLACK);
    for (i, s) in p.series.iter().enumerate() {
        let y = (CAPTION_PX + MARGIN_PX + 10) as i32 + 22 * i as i32;
        let colour = PALETTE[s.colour % PALETTE.len()];
        if s.scatter {
            area.draw(&Cross::new((14, y), 5, colour.stroke_width(2)))
                .map_err(err)?;
        } else {
            area.draw(&PathElement::new(
                vec![(4, y), (24, y)],
                colour.stroke_width(2),
            ))
            .map_err(err)?;
        }
        area.draw(&Text::new(s.label.clone(), (30, y - 7), font.clone()))
            .map_err(err)?;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let (width, height) = area.dim_in_pixel();
    let legend = legend_width(width, p);
    let (area, legend_area) = match legend {
        Some(w) => {
            let (a, b) = area.split_horizontally(width - w);
            (a, Some(b))
        }
        None => (area.clone(), None),
    };
    if let Some(l) = &legend_area {
        draw_legend(l, p)?;
    }
    let xs = || p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0));
    let ys = || p.series.iter().flat_map(|s| s.points.iter().map(|q| q.1));
    let (mut x0, mut x1) = range_of(xs().chain(p.markers.iter().map(|m| m.at.0)), p.log_x);
    let (mut y0, mut y1) = range_of(ys().chain(p.markers.iter().map(|m| m.at.1)), false);
    if let (Some(aspect), false) = (p.aspect, p.log_x) {
        let plot_w = width - legend.unwrap_or(0) - Y_LABEL_AREA_PX - 2 * MARGIN_PX;
        let plot_h = height - CAPTION_PX - X_LABEL_AREA_PX - 2 * MARGIN_PX;
        ((x0, x1), (y0, y1)) = to_scale(
            (x0, x1),
            (y0, y1),
            aspect,
            (f64::from(plot_w), f64::from(plot_h)),
        );
    }
    let mut builder = ChartBuilder::on(&area);
    builder
        .caption(&p.title, ("sans-serif", 18))
        .margin(MARGIN_PX)
        .x_label_area_size(X_LABEL_AREA_PX)
        .y_label_area_size(Y_LABEL_AREA_PX);
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(p.x_label.as_str())
                .y_desc(p.y_label.as_str())
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 14))
                .x_labels(6)
                .y_labels(6)
                .x_label_formatter(&|v: &f64| {
                    if p.log_x {
                        format!("{v:.0e}")
                    } else {
                        tick(*v)
                    }
                })
                .y_label_formatter(&|v: &f64| tick(*v))
                .draw()
                .map_err(err)?;
            for s in &p.series {
                let colour = PALETTE[s.colour % PALETTE.len()];
                let pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|q| q.0.is_finite() && q.1.is_finite() && (!p.log_x || q.0 > 0.0))
                    .collect();
                if s.scatter {
                    chart
                        .draw_series(
                            pts.iter()
                                .map(|&q| Cross::new(q, 5, colour.stroke_width(2))),
                        )
                        .map_err(err)?;
                } else {
                    // Segment by segment: a polyline drawn wide is one polygon to the bitmap
                    // backend, and where the curve runs over itself (ascent over descent) its
                    // overlapping parts cancel. A non-finite point breaks the line (the seam of
                    // a wrapped longitude).
                    let segments = s.points.windows(2).filter_map(|w| {
                        let ok = |q: &(f64, f64)| {
                            q.0.is_finite() && q.1.is_finite() && (!p.log_x || q.0 > 0.0)
                        };
                        (ok(&w[0]) && ok(&w[1]))
                            .then(|| PathElement::new(vec![w[0], w[1]], colour.stroke_width(2)))
                    });
                    chart.draw_series(segments).map_err(err)?;
                }
            }
            for (i, m) in p.markers.iter().enumerate() {
                // Labels step through three heights, so that neighbours do not overlap, and sit
                // to the left of points in the right part of the panel, so that they stay in it.
                // Near the top of the panel they go below the point, clear of the caption.
                let top = m.at.1 > y0 + 0.85 * (y1 - y0);
                let dy = if top {
                    [6, 20][i % 2]
                } else {
                    [-18, 4, -32][i % 3]
                };
                let right = m.at.0 > x0 + 0.6 * (x1 - x0);
                let font = ("sans-serif", 12).into_font().color(&BLACK).pos(Pos::new(
                    if right { HPos::Right } else { HPos::Left },
                    VPos::Top,
                ));
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at(m.at)
                            + Circle::new((0, 0), 4, BLACK.filled())
                            + Text::new(m.label.clone(), (if right { -6 } else { 6 }, dy), font),
                    ))
                    .map_err(err)?;
            }
        }};
    }
    if p.log_x {
        body!(builder
            .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
            .map_err(err)?);
    } else {
        body!(builder.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?);
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, f: &Figure) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(&f.title, ("sans-serif", 24)).map_err(err)?;
    let cols = f.columns.max(1);
    let rows = f.panels.len().div_ceil(cols).max(1);
    let areas = root.split_evenly((rows, cols));
    for (panel, area) in f.panels.iter().zip(areas.iter()) {
        draw_panel(area, panel)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Register the embedded font once (text layout needs it for SVG as well as PNG).
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    static RESULT: std::sync::OnceLock<Result<(), PlotError>> = std::sync::OnceLock::new();
    RESULT
        .get_or_init(|| {
            plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
                .map_err(|_| PlotError("the embedded DejaVu font did not load".into()))
        })
        .clone()
}

/// The figure as SVG text.
pub fn render_svg(f: &Figure) -> Result<String, PlotError> {
    ensure_font()?;
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, f.size).into_drawing_area();
        draw(root, f)?;
    }
    Ok(text)
}

/// The figure as PNG bytes.
pub fn render_png(f: &Figure) -> Result<Vec<u8>, PlotError> {
    ensure_font()?;
    let file = tempfile::Builder::new()
        .suffix(".png")
        .tempfile()
        .map_err(err)?;
    {
        let root = BitMapBackend::new(file.path(), f.size).into_drawing_area();
        draw(root, f)?;
    }
    std::fs::read(file.path()).map_err(err)
}

fn series(label: &str, samples: &[Sample], x: fn(&Sample) -> f64, y: fn(&Sample) -> f64) -> Series {
    Series {
        label: label.into(),
        points: samples.iter().map(|s| (x(s), y(s))).collect(),
        scatter: false,
        colour: 0,
    }
}

fn panel(title: &str, x_label: &str, y_label: &str, s: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_label: x_label.into(),
        y_label: y_label.into(),
        series: s,
        markers: Vec::new(),
        log_x: false,
        aspect: None,
    }
}

/// Event markers for a panel: events closer in time than 1 % of the flight share one marker (the
/// first event's place, the names joined); engine ignitions at lift-off and per-engine burnouts
/// that duplicate a stage burnout are left out.
fn event_markers(
    flight: &Flight,
    x: fn(&crate::flight::EventRecord) -> f64,
    y: fn(&crate::flight::EventRecord) -> f64,
) -> Vec<Marker> {
    let span = flight.final_time_s.max(1e-9);
    let mut out: Vec<(f64, Marker)> = Vec::new();
    for e in &flight.events {
        let is_engine = flight.model.vehicle.engines.iter().any(|m| {
            e.name == format!("{}_burnout", m.engine.name)
                || (e.name == format!("{}_ignition", m.engine.name) && e.time_s == 0.0)
        });
        if is_engine || e.name == "insertion" {
            continue;
        }
        let short = e
            .name
            .replace("_separation", " sep.")
            .replace("_jettison", " jett.");
        match out
            .iter_mut()
            .find(|(t, _)| (e.time_s - *t).abs() < 0.01 * span)
        {
            Some((_, m)) => m.label = format!("{}, {short}", m.label),
            None => out.push((
                e.time_s,
                Marker {
                    at: (x(e), y(e)),
                    label: short,
                },
            )),
        }
    }
    out.into_iter().map(|(_, m)| m).collect()
}

/// The ground track, geodetic latitude against longitude in (-180, 180], broken where it crosses
/// the antimeridian.
fn ground_track(samples: &[Sample]) -> Series {
    let mut points = Vec::with_capacity(samples.len());
    for (i, x) in samples.iter().enumerate() {
        if i > 0 && (x.longitude_deg - samples[i - 1].longitude_deg).abs() > 180.0 {
            points.push((f64::NAN, f64::NAN));
        }
        points.push((x.longitude_deg, x.geodetic_latitude_deg));
    }
    Series {
        label: "ground track".into(),
        points,
        scatter: false,
        colour: 0,
    }
}

/// The ground track to scale (a degree of longitude the cosine of the mean latitude of a
/// degree of latitude); on a sphere (a benchmark planet) geodetic and geocentric latitude are one.
fn ground_track_panel(flight: &Flight) -> Panel {
    let s = &flight.tracker.samples;
    let sphere = matches!(
        flight.model.env.shape,
        crate::earth::EarthShape::Sphere | crate::earth::EarthShape::SphereOf(_)
    );
    let mut p = panel(
        if sphere {
            "Ground track (a sphere: one latitude)"
        } else {
            "Ground track"
        },
        "longitude [deg]",
        if sphere {
            "latitude [deg]"
        } else {
            "geodetic latitude [deg]"
        },
        vec![ground_track(s)],
    );
    let (lo, hi) = s
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (
                a.min(x.geodetic_latitude_deg),
                b.max(x.geodetic_latitude_deg),
            )
        });
    if lo.is_finite() {
        p.aspect = Some((0.5 * (lo + hi)).to_radians().cos().max(0.05));
    }
    p
}

/// Whether any engine thrusts during the flight (an unpowered flight has no launcher figure).
pub fn has_thrust(flight: &Flight) -> bool {
    flight.tracker.samples.iter().any(|x| x.thrust_n > 0.0)
}

/// Whether the flight met any air (a vacuum case has no atmosphere, Mach number or drag to show).
pub fn has_air(flight: &Flight) -> bool {
    flight.tracker.samples.iter().any(|x| x.density_kg_m3 > 0.0)
}

/// Characteristic curves: altitude, speed, acceleration, flight-path angle and azimuth against
/// time, the ground track, and altitude against downrange with the events marked.
pub fn flight_figure(name: &str, flight: &Flight) -> Figure {
    let s = &flight.tracker.samples;
    let t = |x: &Sample| x.time_s;
    let mut altitude = panel(
        "Altitude",
        "time [s]",
        "altitude [km]",
        vec![series("altitude", s, t, |x| x.altitude_m / 1e3)],
    );
    altitude.markers = event_markers(flight, |e| e.time_s, |e| e.altitude_m / 1e3);
    let mut profile = panel(
        "Altitude against downrange",
        "downrange [km]",
        "altitude [km]",
        vec![series(
            "trajectory",
            s,
            |x| x.downrange_m / 1e3,
            |x| x.altitude_m / 1e3,
        )],
    );
    profile.markers = event_markers(flight, |e| e.downrange_m / 1e3, |e| e.altitude_m / 1e3);
    Figure {
        title: format!("{name}: flight"),
        panels: vec![
            altitude,
            panel(
                "Speed (Earth-relative)",
                "time [s]",
                "speed [m/s]",
                vec![series("speed", s, t, |x| x.speed_m_s)],
            ),
            panel(
                "Non-gravitational acceleration",
                "time [s]",
                "acceleration [m/s^2]",
                vec![series("acceleration", s, t, |x| {
                    x.non_gravitational_acceleration_m_s2
                })],
            ),
            panel(
                "Flight-path angle",
                "time [s]",
                "flight-path angle [deg]",
                vec![series("flight-path angle", s, t, |x| {
                    x.flight_path_angle_deg
                })],
            ),
            panel(
                "Azimuth (heading)",
                "time [s]",
                "azimuth [deg]",
                vec![series("azimuth", s, t, |x| x.azimuth_deg)],
            ),
            ground_track_panel(flight),
            profile,
        ],
        columns: 2,
        size: (1400, 1800),
    }
}

/// The atmosphere along the flight: pressure, temperature, density and speed of sound against
/// altitude.
pub fn atmosphere_figure(name: &str, flight: &Flight) -> Figure {
    let s: Vec<Sample> = flight
        .tracker
        .samples
        .iter()
        .copied()
        .filter(|x| x.altitude_m <= crate::atmosphere::CEILING_ALTITUDE_M)
        .collect();
    let h = |x: &Sample| x.altitude_m / 1e3;
    let mut pressure = panel(
        "Pressure",
        "pressure [Pa]",
        "altitude [km]",
        vec![series("pressure", &s, |x| x.pressure_pa, h)],
    );
    pressure.log_x = true;
    let mut density = panel(
        "Density",
        "density [kg/m^3]",
        "altitude [km]",
        vec![series("density", &s, |x| x.density_kg_m3, h)],
    );
    density.log_x = true;
    Figure {
        title: format!("{name}: atmosphere along the flight"),
        panels: vec![
            pressure,
            panel(
                "Temperature",
                "temperature [K]",
                "altitude [km]",
                vec![series("temperature", &s, |x| x.temperature_k, h)],
            ),
            density,
            panel(
                "Speed of sound",
                "speed of sound [m/s]",
                "altitude [km]",
                vec![series("speed of sound", &s, |x| x.speed_of_sound_m_s, h)],
            ),
        ],
        columns: 2,
        size: (1400, 1100),
    }
}

/// The end of the powered flight: the last burnout with a margin (10 % of the powered time, at
/// least 5 s), or the whole flight if nothing burned out.
fn powered_end_s(flight: &Flight) -> f64 {
    flight
        .events
        .iter()
        .filter(|e| e.name.ends_with("burnout"))
        .map(|e| e.time_s)
        .fold(None, |a: Option<f64>, t| Some(a.map_or(t, |a| a.max(t))))
        .map_or(flight.final_time_s, |t| {
            (t + (0.1 * t).max(5.0)).min(flight.final_time_s)
        })
}

/// The launcher over its powered flight: thrust and mass, and in air the Mach number, drag,
/// dynamic pressure and axial load, against time.
pub fn launcher_figure(name: &str, flight: &Flight) -> Figure {
    let end = powered_end_s(flight);
    let s: Vec<Sample> = flight
        .tracker
        .samples
        .iter()
        .copied()
        .filter(|x| x.time_s <= end)
        .collect();
    // (title, axis label, series label, value) of each panel against time.
    type Quantity = (&'static str, &'static str, &'static str, fn(&Sample) -> f64);
    let mut quantities: Vec<Quantity> = vec![
        ("Thrust", "thrust [kN]", "thrust", |x| x.thrust_n / 1e3),
        ("Mass", "mass [kg]", "mass", |x| x.mass_kg),
        ("Axial load", "axial load [g]", "axial load", |x| {
            x.axial_load_g
        }),
    ];
    if has_air(flight) {
        quantities.extend([
            (
                "Dynamic pressure",
                "dynamic pressure [kPa]",
                "q",
                (|x: &Sample| x.dynamic_pressure_pa / 1e3) as fn(&Sample) -> f64,
            ),
            ("Mach number", "Mach [-]", "Mach", |x| x.mach),
            ("Drag", "drag [kN]", "drag", |x| x.drag_n / 1e3),
        ]);
    }
    let panels: Vec<Panel> = quantities
        .into_iter()
        .map(|(title, axis, label, f)| {
            panel(
                title,
                "time [s]",
                axis,
                vec![series(label, &s, |x| x.time_s, f)],
            )
        })
        .collect();
    let rows = panels.len().div_ceil(2) as u32;
    Figure {
        title: format!("{name}: launcher, powered flight (to {end:.0} s)"),
        panels,
        columns: 2,
        size: (1400, 380 * rows + 60),
    }
}

/// The attitude of a 6-DOF flight (`None` for the point mass): incidence, body rates, static
/// margin and the Euler angles against time, over the ascent to the first apogee (or the whole
/// flight when it has none).
pub fn attitude_figure(name: &str, flight: &Flight) -> Option<Figure> {
    let tr = &flight.tracker;
    if !tr.six_dof || tr.attitude.len() != tr.samples.len() || tr.samples.is_empty() {
        return None;
    }
    let end = flight
        .event("apogee")
        .map_or(flight.final_time_s, |e| e.time_s);
    let rows: Vec<(f64, &crate::flight::six::AttitudeSample)> = tr
        .samples
        .iter()
        .zip(&tr.attitude)
        .filter(|(s, _)| s.time_s <= end)
        .map(|(s, a)| (s.time_s, a))
        .collect();
    type Of = fn(&crate::flight::six::AttitudeSample) -> f64;
    let line = |label: &str, colour: usize, f: Of| Series {
        label: label.into(),
        points: rows
            .iter()
            .map(|(t, a)| (*t, f(a)))
            .filter(|(_, v)| v.is_finite())
            .collect(),
        scatter: false,
        colour,
    };
    let mut panels = vec![
        panel(
            "Incidence",
            "time [s]",
            "angle [deg]",
            vec![
                line("total incidence", 0, |a| a.total_incidence_deg),
                line("angle of attack", 1, |a| a.angle_of_attack_deg),
                line("sideslip", 2, |a| a.sideslip_deg),
            ],
        ),
        panel(
            "Body rates (relative to inertial space)",
            "time [s]",
            "rate [deg/s]",
            vec![
                line("roll p", 0, |a| a.roll_rate_deg_s),
                line("pitch q", 1, |a| a.pitch_rate_deg_s),
                line("yaw r", 2, |a| a.yaw_rate_deg_s),
            ],
        ),
        panel(
            "Attitude (3-2-1 from the local geodetic north-east-down)",
            "time [s]",
            "angle [deg]",
            vec![
                line("pitch", 0, |a| a.pitch_deg),
                line("yaw", 1, |a| a.yaw_deg),
            ],
        ),
    ];
    let margin = line("static margin", 0, |a| a.static_margin_calibres);
    if !margin.points.is_empty() {
        panels.push(panel(
            "Static margin",
            "time [s]",
            "margin [calibres]",
            vec![margin],
        ));
    }
    let rows_n = panels.len().div_ceil(2) as u32;
    Some(Figure {
        title: format!("{name}: attitude, to {end:.0} s"),
        panels,
        columns: 2,
        size: (1400, 380 * rows_n + 60),
    })
}

/// One point of a sweep as a client hands it: the swept value, the verified optimum's objective
/// (`None`: no verified optimum there) and whether it is on the non-dominated front.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    /// The swept value.
    pub swept: f64,
    /// The objective of the verified optimum, if there is one.
    pub objective: Option<f64>,
    /// On the non-dominated front.
    pub non_dominated: bool,
}

/// Objective against the swept value: verified points as a line, the non-dominated ones marked,
/// the best point labelled; points without a verified optimum as crosses along the bottom of the
/// panel (no objective is drawn for them: none was found).
pub fn pareto_figure(
    title: &str,
    x_quantity: &str,
    y_quantity: &str,
    maximise: bool,
    points: &[SweepPoint],
) -> Figure {
    let (x_label, fx) = quantity_axis(x_quantity, magnitude(points.iter().map(|p| p.swept)));
    let (y_label, fy) = quantity_axis(
        y_quantity,
        magnitude(points.iter().filter_map(|p| p.objective)),
    );
    let ok: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| p.objective.map(|f| (fx * p.swept, fy * f)))
        .collect();
    let front: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.non_dominated)
        .filter_map(|p| p.objective.map(|f| (fx * p.swept, fy * f)))
        .collect();
    let floor = ok.iter().map(|q| q.1).fold(f64::INFINITY, f64::min);
    let floor = if floor.is_finite() { floor } else { 0.0 };
    let failed: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.objective.is_none())
        .map(|p| (fx * p.swept, floor))
        .collect();
    let best = ok
        .iter()
        .copied()
        .fold(None, |b: Option<(f64, f64)>, q| match b {
            Some(c) if (maximise && c.1 >= q.1) || (!maximise && c.1 <= q.1) => Some(c),
            _ => Some(q),
        });
    let mut series = vec![Series {
        label: "verified optimum".into(),
        points: ok,
        scatter: false,
        colour: 0,
    }];
    series.push(Series {
        label: "non-dominated".into(),
        points: front,
        scatter: true,
        colour: 2,
    });
    if !failed.is_empty() {
        series.push(Series {
            label: "no verified optimum (status in pareto.csv)".into(),
            points: failed,
            scatter: true,
            colour: 1,
        });
    }
    Figure {
        title: title.to_string(),
        panels: vec![Panel {
            title: "Optimum at each swept value".into(),
            x_label,
            y_label,
            series,
            markers: best
                .map(|b| {
                    vec![Marker {
                        at: b,
                        label: format!("best: {} at {}", tick(b.1), tick(b.0)),
                    }]
                })
                .unwrap_or_default(),
            log_x: false,
            aspect: None,
        }],
        columns: 1,
        size: (1200, 800),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_labels_name_the_quantity_and_its_unit() {
        let label = |p: &str, m: f64| quantity_axis(p, m);
        assert_eq!(
            label("vehicle.payload_mass_kg", 4.0),
            ("payload mass [kg]".into(), 1.0)
        );
        assert_eq!(
            label("apogee_altitude_m", 1.4e5),
            ("apogee altitude [km]".into(), 1e-3)
        );
        assert_eq!(
            label("apogee_altitude_m", 9_999.0),
            ("apogee altitude [m]".into(), 1.0)
        );
        assert_eq!(
            label("launch.elevation_deg", 80.0),
            ("launch elevation [deg]".into(), 1.0)
        );
        assert_eq!(
            label("vehicle.stages.1.engines.0.burn_time_s", 30.0),
            ("stage 2 engine 1 burn time [s]".into(), 1.0)
        );
        assert_eq!(
            label("max_dynamic_pressure_pa", 2.5e5),
            ("max dynamic pressure [kPa]".into(), 1e-3)
        );
        assert_eq!(
            label("insertion.speed_m_s", 7.8e3),
            ("insertion speed [m/s]".into(), 1.0)
        );
        assert_eq!(
            label("vehicle.stages.1.six_dof.spin.rate_rpm", 120.0),
            ("stage 2 spin rate [rpm]".into(), 1.0)
        );
        assert_eq!(
            label("montecarlo.requirements_met", 0.9),
            ("montecarlo requirements met [-]".into(), 1.0)
        );
    }

    #[test]
    fn a_panel_to_scale_shows_one_unit_as_long_on_both_axes() {
        // 10 x 10 units in 400 x 200 pixels: x widens to 20 units.
        let (x, y) = to_scale((0.0, 10.0), (0.0, 10.0), 1.0, (400.0, 200.0));
        assert_eq!((x, y), ((-5.0, 15.0), (0.0, 10.0)));
        // 40 x 10 units in the same pixels: y widens to 20 units.
        let (x, y) = to_scale((0.0, 40.0), (0.0, 10.0), 1.0, (400.0, 200.0));
        assert_eq!((x, y), ((0.0, 40.0), (-5.0, 15.0)));
        // Degrees of longitude at 60 deg are half as long: 20 of them span 10 of latitude.
        let (x, y) = to_scale((0.0, 20.0), (0.0, 10.0), 0.5, (200.0, 200.0));
        assert_eq!((x, y), ((0.0, 20.0), (0.0, 10.0)));
    }
}
